// GPU deformation (WebGPU): the compute path is picked automatically and draws the same image as
// the CPU path after a drag, for MVC and Green. WebGL2 keeps the CPU path.
import { expect, test, type Page } from '@playwright/test';
import { canvasImage, diffFraction, openApp } from './helpers';

/** Move handle 7 (and its neighbours in index order) by a few drag steps, then redraw. */
async function drag(page: Page): Promise<void> {
  await page.evaluate(() => {
    const app = (window as any).__cagelab;
    const c = document.getElementById('canvas')!;
    app.select([5, 6, 7, 8, 9]);
    app.beginEdit();
    for (let i = 0; i < 8; i++) app.editPose({ kind: 'translate', dx: -6, dy: -9, h: c.clientHeight, axis: -1 });
    app.editPose({ kind: 'rotate', dx: 25, dy: 10, axis: -1 });
    app.viewport.request();
  });
}

async function setForceCpu(page: Page, on: boolean): Promise<string> {
  return page.evaluate((on) => {
    const app = (window as any).__cagelab;
    app.viewer.setForceCpuDeform(on);
    app.viewport.request();
    return app.viewer.deformPath();
  }, on);
}

test('GPU deformation draws what the CPU path draws (MVC and Green)', async ({ page }, info) => {
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await page.click('#message-close');
  await page.uncheck('#show-cage');
  const gpu = info.project.name === 'webgpu';
  expect(await page.evaluate(() => (window as any).__cagelab.viewer.deformPath())).toBe(gpu ? 'gpu' : 'cpu');
  const rest = await canvasImage(page);
  await drag(page);
  for (const kind of ['mvc', 'green']) {
    if (kind === 'green') {
      await page.selectOption('#coords', 'green');
      await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'green', { timeout: 90_000 });
      expect(await page.evaluate(() => (window as any).__cagelab.viewer.deformPath())).toBe(gpu ? 'gpu' : 'cpu');
    }
    const auto = await canvasImage(page);
    expect(diffFraction(rest, auto)).toBeGreaterThan(0.005); // the drag moved the character
    expect(await setForceCpu(page, true)).toBe('cpu');
    const cpu = await canvasImage(page);
    const d = diffFraction(auto, cpu);
    console.log(`[gpu-deform ${info.project.name}] ${kind}: changed by the drag ${(diffFraction(rest, cpu) * 100).toFixed(2)} %, automatic vs CPU path ${(d * 100).toFixed(3)} % of pixels (${(diffFraction(auto, cpu, 0) * 100).toFixed(3)} % not bit-identical)`);
    expect(d).toBeLessThan(0.002);
    expect(await setForceCpu(page, false)).toBe(gpu ? 'gpu' : 'cpu');
    // Undo on the GPU path gives the rest image back.
    if (kind === 'green') {
      await page.evaluate(() => {
        const app = (window as any).__cagelab;
        app.undoPose();
        app.viewport.request();
      });
      const back = await canvasImage(page);
      await page.selectOption('#coords', 'mvc');
      await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc');
      expect(diffFraction(rest, await canvasImage(page))).toBeLessThan(0.002);
      expect(diffFraction(back, rest)).toBeLessThan(0.002); // Green reproduces the rest pose too
    }
  }
});
