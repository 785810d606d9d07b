// QMVC and harmonic coordinates in the app (issue 14): each kind in the coordinates menu binds, poses
// the character, writes a weight file with one column per cage vertex; QMVC on the triangle cage is MVC.
import { expect, test, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { canvasImage, diffFraction, openApp, settle, SHARED } from './helpers';

async function loadBeast(page: Page): Promise<void> {
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#info-vertices')).toHaveText('28,388');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  if (await page.locator('#message').isVisible()) await page.click('#message-close');
  await settle(page);
}

/** Move the first cage vertex by (0.05, 0.02, 0) through the app's posing path. */
async function pose(page: Page): Promise<void> {
  await page.evaluate(() => {
    const app = (window as any).__cagelab;
    const p = Float64Array.from(app.pose());
    p[0] += 0.05;
    p[1] += 0.02;
    app.setPose(p);
    app.viewport.request();
  });
  await settle(page);
}

test('QMVC on the triangle cage poses like MVC; on the quad cage it binds with one column per vertex', async ({ page }) => {
  test.setTimeout(540_000);
  await openApp(page);
  await loadBeast(page);
  await pose(page);
  const mvc = await canvasImage(page);
  await page.selectOption('#coords', 'qmvc');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'qmvc', { timeout: 120_000 });
  await settle(page);
  // Same cage pose, same weights (QMVC = MVC on triangles): the same picture.
  expect(diffFraction(mvc, await canvasImage(page))).toBeLessThan(0.001);

  // The beast's quad cage: QMVC weights, 152 columns, saved as a weight file. Both cages have 152
  // vertices, so the new cage's weights are told from the old ones by identity.
  await page.evaluate(() => ((window as any).__oldQmvc = (window as any).__cagelab.app.store.state.weights.qmvc));
  await page.locator('#cage-input').setInputFiles({
    name: 'beast_cage_poly.obj',
    mimeType: 'text/plain',
    buffer: readFileSync(join(SHARED, 'cages', 'beast_cage_poly.obj')),
  });
  await expect(page.locator('#cage-info')).toContainText('165 faces');
  // The new cage's weights (the panel still says qmvc from the previous cage while binding).
  await page.waitForFunction(
    () => {
      const q = (window as any).__cagelab.app.store.state.weights.qmvc;
      return q && q !== (window as any).__oldQmvc;
    },
    null,
    { timeout: 280_000, polling: 500 },
  );
  console.log(`[coords] quad cage: ${await page.locator('#status-hint').textContent()}`);
  if (await page.locator('#message').isVisible()) await page.click('#message-close');
  const w = await page.evaluate(() => {
    const q = (window as any).__cagelab.app.store.state.weights.qmvc;
    let worst = 0;
    for (let r = 0; r < q.rows; r += 97) {
      let sum = 0;
      for (let c = 0; c < q.cols; c++) sum += q.weights[c * q.rows + r];
      worst = Math.max(worst, Math.abs(sum - 1));
    }
    return { rows: q.rows, cols: q.cols, worst };
  });
  expect(w).toMatchObject({ rows: 28388, cols: 152 });
  expect(w.worst).toBeLessThan(1e-5); // f32 weights sum to 1
  const download = page.waitForEvent('download');
  await page.click('#btn-save-weights');
  const text = readFileSync(await (await download).path(), 'utf8');
  const first = text.split('\n').find((l) => l.trim() && !l.startsWith('#'))!;
  expect(first.trim().split(/\s+/)).toHaveLength(152);
});

test('harmonic coordinates bind in the app and pose the character', async ({ page }) => {
  test.setTimeout(300_000);
  await openApp(page);
  await loadBeast(page);
  const rest = await canvasImage(page);
  await page.selectOption('#coords', 'harmonic');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'harmonic', { timeout: 240_000 });
  console.log(`[coords] ${await page.locator('#status-hint').textContent()}`);
  if (await page.locator('#message').isVisible()) await page.click('#message-close');
  await settle(page);
  // At rest the character stays where it was (linear precision), up to the few vertices outside the cage.
  expect(diffFraction(rest, await canvasImage(page))).toBeLessThan(0.02);
  const w = await page.evaluate(() => {
    const q = (window as any).__cagelab.state.weights.harmonic;
    let lo = Infinity;
    let hi = -Infinity;
    for (let i = 0; i < q.weights.length; i += 13) {
      lo = Math.min(lo, q.weights[i]);
      hi = Math.max(hi, q.weights[i]);
    }
    return { cols: q.cols, lo, hi };
  });
  expect(w.cols).toBe(152);
  // 0 ≤ h ≤ 1 inside the cage (maximum principle); the ~2 % of the beast outside its cage get linear
  // extrapolations, slightly outside [0, 1].
  console.log(`[coords] harmonic weights in [${w.lo.toExponential(2)}, ${w.hi.toFixed(4)}]`);
  expect(w.lo).toBeGreaterThan(-0.5);
  expect(w.hi).toBeLessThan(1.5);
  await pose(page);
  expect(diffFraction(rest, await canvasImage(page))).toBeGreaterThan(0.0005);
});
