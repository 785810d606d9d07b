// Cage-based posing (issue 3, first part): load a character with its cage, bind MVC, select a
// handle, drag it in deform mode, switch to Green, undo.
import { expect, test, type Page } from '@playwright/test';
import { canvasImage, diffFraction, openApp, pickFile, settle, type Image } from './helpers';

/** Fraction of differing pixels inside a box (fractions of the image size). */
function regionDiff(a: Image, b: Image, x0: number, y0: number, x1: number, y1: number): number {
  let d = 0;
  let n = 0;
  for (let y = Math.floor(y0 * a.height); y < Math.floor(y1 * a.height); y++)
    for (let x = Math.floor(x0 * a.width); x < Math.floor(x1 * a.width); x++) {
      const i = (y * a.width + x) * 4;
      n++;
      if (Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]) > 12) d++;
    }
  return d / n;
}

async function loadBeast(page: Page): Promise<void> {
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#info-vertices')).toHaveText('28,388');
  await expect(page.locator('#cage-info')).toContainText('152 vertices');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  // QMVC's beast cage leaves ~2% of the vertices outside: warned, not refused.
  await expect(page.locator('#cage-outside')).toHaveText(/\d+ vertices/);
  await expect(page.locator('#message-text')).toContainText(/outside the cage/);
  await page.click('#message-close');
  await settle(page);
}

/** The handle with the largest screen x, and its position. */
async function rightmostHandle(page: Page): Promise<{ i: number; x: number; y: number }> {
  return page.evaluate(() => {
    const app = (window as any).__cagelab;
    const v = app.viewer;
    const c = document.getElementById('canvas')!;
    const n = (window as any).__cagelab.pose().length / 3;
    let best = { i: -1, x: -1, y: 0 };
    for (let i = 0; i < n; i++) {
      const p = v.handleScreen(i, c.clientWidth, c.clientHeight);
      if (p.length === 2 && p[0] > best.x) best = { i, x: p[0], y: p[1] };
    }
    return best;
  });
}

test('pose the beast: select, drag, switch coordinates, undo', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  const a = await canvasImage(page);
  await page.uncheck('#show-cage');
  const aChar = await canvasImage(page);
  await page.check('#show-cage');
  const box = (await page.locator('#canvas').boundingBox())!;
  const h = await rightmostHandle(page);
  expect(h.i).toBeGreaterThanOrEqual(0);

  // Select mode (key S), click the handle: it turns red and the count shows 1.
  await page.locator('#canvas').focus();
  await page.keyboard.press('s');
  await page.mouse.click(box.x + h.x, box.y + h.y);
  await expect(page.locator('#cage-selected')).toHaveText('1');
  const selected = await canvasImage(page);
  expect(diffFraction(a, selected)).toBeGreaterThan(0);

  // Deform mode (key D): right drag moves the handle up-left.
  await page.keyboard.press('d');
  await page.mouse.move(box.x + h.x, box.y + h.y);
  await page.mouse.down({ button: 'right' });
  await page.mouse.move(box.x + h.x - 40, box.y + h.y - 90, { steps: 6 });
  await page.mouse.up({ button: 'right' });
  const b = await canvasImage(page);
  // Compare the character alone (cage hidden): it changed near the handle, not far away.
  await page.uncheck('#show-cage');
  const bChar = await canvasImage(page);
  await page.check('#show-cage');
  const hx = h.x / box.width;
  const hy = h.y / box.height;
  const near = regionDiff(aChar, bChar, hx - 0.2, hy - 0.2, hx + 0.05, hy + 0.2);
  // MVC weights are global, so the far hand may shift by a pixel at its silhouette; it is
  // far less than near the handle.
  const far = regionDiff(aChar, bChar, 0, 0, 0.3, 1);
  console.log(`[cage] changed pixels near the handle ${(near * 100).toFixed(2)} %, far side ${(far * 100).toFixed(3)} %`);
  expect(near).toBeGreaterThan(0.01);
  expect(far).toBeLessThan(0.2 * near);

  // Green coordinates give a different image for the same cage pose.
  await page.selectOption('#coords', 'green');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'green', { timeout: 90_000 });
  const c = await canvasImage(page);
  expect(diffFraction(b, c)).toBeGreaterThan(0.001);

  // Back to MVC (cached), then undo: exactly the selected-but-unmoved image again.
  await page.selectOption('#coords', 'mvc');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc');
  await page.locator('#canvas').focus(); // keys typed into the select are not shortcuts
  await page.keyboard.press('Control+z');
  const d = await canvasImage(page);
  expect(diffFraction(selected, d, 0)).toBe(0);
  // Redo brings the pose back.
  await page.keyboard.press('Control+Shift+z');
  const e = await canvasImage(page);
  expect(diffFraction(b, e)).toBeLessThan(0.001);
});

test('a bad cage file gives a message and keeps the current cage', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  const before = await canvasImage(page);
  await page.locator('#cage-input').setInputFiles({ name: 'bad.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0 0\nf 1 2 3\n') });
  await expect(page.locator('#message-text')).toContainText('bad.obj');
  await expect(page.locator('#cage-info')).toContainText('152 vertices');
  await page.click('#message-close');
  expect(diffFraction(before, await canvasImage(page))).toBeLessThan(0.001);
});

test('an open cage loads with a warning and is not bound', async ({ page }) => {
  await openApp(page);
  await page.selectOption('#sample-select', 'homer_simple');
  await expect(page.locator('#info-vertices')).toHaveText('151');
  // A tetrahedron missing one face.
  await pickFile(page, 'x.obj', 'v 0 0 0\n'); // an invalid mesh first: previous model stays
  await expect(page.locator('#info-vertices')).toHaveText('151');
  await page.locator('#cage-input').setInputFiles({
    name: 'open.obj',
    mimeType: 'text/plain',
    buffer: Buffer.from('v -1 -1 -1\nv 3 -1 -1\nv -1 3 -1\nv -1 -1 3\nf 1 3 2\nf 1 2 4\nf 1 4 3\n'),
  });
  await expect(page.locator('#message-text')).toContainText(/open\.obj/);
  await expect(page.locator('#message-text')).toContainText(/closed/i);
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', '');
});

test('weight view shows colour; a weight file with wrong counts is refused and the binding kept', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  const box = (await page.locator('#canvas').boundingBox())!;
  const h = await rightmostHandle(page);
  await page.locator('#canvas').focus();
  await page.keyboard.press('s');
  await page.mouse.click(box.x + h.x, box.y + h.y);
  await expect(page.locator('#cage-selected')).toHaveText('1');
  await page.uncheck('#show-cage');
  const plain = await canvasImage(page);
  await page.check('#show-weights');
  await expect(page.locator('#legend')).toBeVisible();
  const weights = await canvasImage(page);
  // The character turns (mostly) grey-white with red near the handle: count strongly red pixels.
  const red = (img: typeof plain) => {
    let n = 0;
    for (let i = 0; i < img.data.length; i += 4) if (img.data[i] > 120 && img.data[i] > img.data[i + 1] + 60) n++;
    return n;
  };
  expect(red(plain)).toBe(0);
  expect(red(weights)).toBeGreaterThan(50);
  const max = Number(await page.locator('#legend-max').textContent());
  expect(max).toBeGreaterThan(0.1);
  expect(max).toBeLessThanOrEqual(1.0001);

  // A weight file with 2 rows for a 28,388-vertex character: refused, binding kept.
  await page.locator('#weights-input').setInputFiles({ name: 'w.txt', mimeType: 'text/plain', buffer: Buffer.from('0.5 0.5\n0.5 0.5\n') });
  await expect(page.locator('#message-text')).toContainText('w.txt');
  await expect(page.locator('#message-text')).toContainText(/rows|columns|row|vertices/i);
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc');
  await page.click('#message-close');
  expect(diffFraction(weights, await canvasImage(page))).toBeLessThan(0.001);
});

test('split view: two coordinates side by side, linked cameras, edits applied to both', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.locator('#compare-panel summary').click();
  await page.selectOption('#compare', 'coords');
  await expect(page.locator('#canvas2')).toBeVisible();
  await expect(page.locator('#compare-panel')).toHaveAttribute('data-bound2', 'green', { timeout: 90_000 });
  await settle(page);
  const shot = async (id: string) => {
    await settle(page);
    const { PNG } = await import('pngjs');
    const png = PNG.sync.read(await page.locator(id).screenshot());
    return { width: png.width, height: png.height, data: png.data };
  };
  const left0 = await shot('#canvas');
  const right0 = await shot('#canvas2');
  // Same camera in both views: the rest poses look alike (Green differs only where the cage
  // does not enclose the character).
  expect(diffFraction(left0, right0)).toBeLessThan(0.02);

  // Orbiting the left view moves the right one too.
  const box = (await page.locator('#canvas').boundingBox())!;
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 30, box.y + box.height / 2, { steps: 3 });
  await page.mouse.up();
  const right1 = await shot('#canvas2');
  expect(diffFraction(right0, right1)).toBeGreaterThan(0.01);
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 - 30, box.y + box.height / 2, { steps: 3 });
  await page.mouse.up();

  // Select all handles and nudge: both views' characters move.
  await page.locator('#canvas').focus();
  await page.keyboard.press('a');
  await page.locator('#nudge-y').fill('0.1');
  await page.click('#btn-nudge');
  const left2 = await shot('#canvas');
  const right2 = await shot('#canvas2');
  expect(diffFraction(left0, left2)).toBeGreaterThan(0.01);
  expect(diffFraction(right0, right2)).toBeGreaterThan(0.01);
  const pose = await page.evaluate(() => {
    const app = (window as any).__cagelab;
    return [Array.from(app.pose()), Array.from(app.pose('right'))];
  });
  expect(pose[1]).toEqual(pose[0]);
});

test('the posed cage saves as OBJ / OFF / PLY and loads back with the same pose', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.locator('#canvas').focus();
  await page.keyboard.press('a');
  await page.locator('#nudge-x').fill('0.05');
  await page.click('#btn-nudge');
  const posed = await page.evaluate(() => Array.from((window as any).__cagelab.pose() as Float64Array));
  for (const format of ['obj', 'off', 'ply']) {
    await page.selectOption('#cage-format', format);
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#btn-save-cage')]);
    expect(dl.suggestedFilename()).toMatch(new RegExp(`_posed\\.${format}$`));
    const text = await (await import('node:fs/promises')).readFile(await dl.path(), 'utf8');
    await page.locator('#cage-input').setInputFiles({ name: `back.${format}`, mimeType: 'text/plain', buffer: Buffer.from(text) });
    await expect(page.locator('#cage-info')).toContainText(`back.${format}: 152 vertices, 165 faces`);
    const back = await page.evaluate(() => Array.from((window as any).__cagelab.viewer.cageRestPositions() as Float64Array));
    expect(back).toEqual(posed);
  }
});

test('split view with two cages: each view is posed on its own', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.locator('#compare-panel summary').click();
  await page.selectOption('#compare', 'cages');
  await expect(page.locator('#canvas2')).toBeVisible();
  const { readFileSync } = await import('node:fs');
  const { join } = await import('node:path');
  const { SHARED } = await import('./helpers');
  await page.locator('#cage2-input').setInputFiles({
    name: 'beast_cage_deformed_poly.obj',
    mimeType: 'text/plain',
    buffer: readFileSync(join(SHARED, 'cages', 'beast_cage_deformed_poly.obj')),
  });
  await expect(page.locator('#cage2-info')).toContainText('beast_cage_deformed_poly.obj');
  await expect(page.locator('#compare-panel')).toHaveAttribute('data-bound2', 'mvc', { timeout: 90_000 });
  if (await page.locator('#message').isVisible()) await page.click('#message-close');
  const before = await page.evaluate(() => {
    const app = (window as any).__cagelab;
    return [Array.from(app.pose()), Array.from(app.pose('right'))];
  });
  // The two views show different cages.
  expect(before[1]).not.toEqual(before[0]);
  // Edit the right view only: select all there and nudge.
  await page.locator('#canvas2').click({ position: { x: 5, y: 5 } });
  await page.keyboard.press('a');
  await page.locator('#nudge-z').fill('0.05');
  await page.click('#btn-nudge');
  const after = await page.evaluate(() => {
    const app = (window as any).__cagelab;
    return [Array.from(app.pose()), Array.from(app.pose('right'))];
  });
  expect(after[0]).toEqual(before[0]);
  const moved = (after[1] as number[]).map((x, i) => x - (before[1] as number[])[i]);
  for (let i = 2; i < moved.length; i += 3) expect(moved[i]).toBeCloseTo(0.05, 9);
});
