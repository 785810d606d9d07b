// Start-up timeline (issue 17, item 10): first contentful paint of the page against the wasm module,
// the GPU adapter and device, the first frame and the ready UI, per backend. Prints figures (best of
// three loads); asserts only the order: the page is painted before the 3D view is ready.
import { expect, test } from '@playwright/test';

test('start-up: the page paints before the GPU adapter is ready; figures per backend', async ({ page }, info) => {
  const runs: Record<string, number>[] = [];
  for (let k = 0; k < 3; k++) {
    await page.goto(`./?run=${k}`);
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 60_000 });
    await page.waitForFunction(() => performance.getEntriesByName('cagelab-first-frame').length > 0);
    runs.push(
      await page.evaluate(() => {
        const at = (n: string) => performance.getEntriesByName(n)[0]?.startTime ?? NaN;
        return {
          fcp: at('first-contentful-paint'),
          wasm: at('cagelab-wasm'),
          viewer: at('cagelab-viewer'),
          frame: at('cagelab-first-frame'),
          ready: at('cagelab-ready'),
        };
      }),
    );
  }
  const best = Object.fromEntries(Object.keys(runs[0]).map((k) => [k, Math.min(...runs.map((r) => r[k]))]));
  const fmt = (x: number) => `${Math.round(x)} ms`;
  console.log(
    `[startup ${info.project.name}] best of 3: first paint ${fmt(best.fcp)}, wasm ${fmt(best.wasm)}, adapter+device ${fmt(best.viewer)} ` +
      `(${fmt(best.viewer - best.wasm)} after wasm), first frame ${fmt(best.frame)}, UI ready ${fmt(best.ready)}`,
  );
  for (const r of runs) {
    expect(r.fcp).toBeLessThan(r.viewer);
    expect(r.wasm).toBeLessThanOrEqual(r.viewer);
    expect(r.viewer).toBeLessThanOrEqual(r.frame);
  }
});
