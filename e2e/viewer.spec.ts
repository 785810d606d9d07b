// The viewer (issue 2): loading, drawing, display toggles, camera, bad input.
import { expect, test } from '@playwright/test';
import {
  canvasImage, diffFraction, dropFile, foregroundFraction, openApp, pickFile, pickSample, settle, sharedMesh,
} from './helpers';

test.beforeEach(async ({ page }) => {
  await openApp(page);
});

test('empty page shows the drop zone, the panel and the backend', async ({ page }, info) => {
  await expect(page.locator('#dropzone')).toContainText('Drop a mesh here, or pick a sample');
  await expect(page.locator('#panel')).toBeVisible();
  const backend = await page.locator('#status-backend').textContent();
  if (info.project.name === 'webgpu') expect(backend).toBe('WebGPU');
  else expect(backend).toBe('WebGL2');
  // Only the drop zone's dashed outline and text are on the canvas: no mesh.
  const img = await canvasImage(page);
  expect(foregroundFraction(img)).toBeLessThan(0.1);
});

test('sample from the picker is drawn; shading and wireframe change the pixels', async ({ page }) => {
  await pickSample(page, 'dinopet', '4,500');
  await expect(page.locator('#info-faces')).toHaveText('8,996');
  await expect(page.locator('#info-closed')).toHaveText('yes');
  await expect(page.locator('#info-genus')).toHaveText('0');
  await expect(page.locator('#dropzone')).toBeHidden();
  const smooth = await canvasImage(page);
  expect(foregroundFraction(smooth)).toBeGreaterThan(0.2);

  await page.selectOption('#shading', 'flat');
  const flat = await canvasImage(page);
  expect(diffFraction(smooth, flat, 6)).toBeGreaterThan(0.01);

  await page.selectOption('#shading', 'unlit');
  const unlit = await canvasImage(page);
  expect(diffFraction(flat, unlit)).toBeGreaterThan(0.05);

  await page.selectOption('#shading', 'smooth');
  await page.check('#wireframe');
  const wire = await canvasImage(page);
  expect(diffFraction(smooth, wire)).toBeGreaterThan(0.01);
  await page.uncheck('#wireframe');
  const back = await canvasImage(page);
  expect(diffFraction(smooth, back)).toBeLessThan(0.001);

  await page.uncheck('#show-mesh');
  const hidden = await canvasImage(page);
  expect(foregroundFraction(hidden)).toBeLessThan(0.01);
  await page.check('#show-mesh');

  await page.locator('#color').fill('#3366ff');
  const blue = await canvasImage(page);
  // Most of the model's pixels change colour.
  expect(diffFraction(smooth, blue)).toBeGreaterThan(0.8 * foregroundFraction(smooth, 1));
});

test('a file dropped on the canvas loads (synthetic drop event)', async ({ page }) => {
  await dropFile(page, 'homer_simple.obj', sharedMesh('homer_simple.obj'));
  await expect(page.locator('#info-vertices')).toHaveText('151');
  await expect(page.locator('#info-name')).toHaveText('homer_simple.obj');
  const img = await canvasImage(page);
  expect(foregroundFraction(img)).toBeGreaterThan(0.1);
});

const BAD: [string, string | Buffer, RegExp][] = [
  ['empty.obj', '', /empty/i],
  ['garbage.bin', Buffer.from(Array.from({ length: 4000 }, (_, i) => (i * 7919 + 13) % 251)), /unrecognised|could not read/i],
  ['truncated.off', 'OFF\n4 4 0\n0 0 0\n1 0 0\n', /truncated|expected|missing|could not read/i],
  ['range.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n', /vertex|does not exist|refers/i],
  ['nan.obj', 'v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n', /NaN|finite|not a number/i],
  ['inf.off', 'OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n', /NaN|Inf|finite|not a number/i],
  ['nofaces.obj', 'v 0 0 0\nv 1 0 0\nv 0 1 0\n', /no faces|empty/i],
];

test('bad files give a clear message and keep the previous model drawn', async ({ page }) => {
  await pickSample(page, 'homer_simple', '151');
  const before = await canvasImage(page);
  for (const [name, bytes, re] of BAD) {
    await pickFile(page, name, bytes);
    await expect(page.locator('#message')).toBeVisible();
    await expect(page.locator('#message-text')).toContainText(name);
    await expect(page.locator('#message-text')).toContainText(re);
    await expect(page.locator('#info-vertices')).toHaveText('151');
    await page.click('#message-close');
  }
  const after = await canvasImage(page);
  expect(diffFraction(before, after)).toBeLessThan(0.001);
});

test('an open, non-manifold mesh loads with a warning', async ({ page }) => {
  // Two triangles sharing an edge with a third: non-manifold edge, open boundary.
  const obj = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n';
  await pickFile(page, 'fin.obj', obj);
  await expect(page.locator('#info-vertices')).toHaveText('5');
  await expect(page.locator('#info-closed')).toHaveText('no');
  await expect(page.locator('#info-manifold')).toHaveText('no');
  await expect(page.locator('#message')).toHaveAttribute('data-kind', 'warning');
  await expect(page.locator('#message-text')).toContainText(/non-manifold/);
});

test('a 300 MB file is refused with a message without being read', async ({ page }) => {
  await pickSample(page, 'homer_simple', '151');
  await page.evaluate(() => {
    const mb = new Uint8Array(1 << 20);
    const parts = Array.from({ length: 300 }, () => mb);
    const dt = new DataTransfer();
    dt.items.add(new File(parts, 'huge.obj'));
    document.getElementById('viewport')!.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
  });
  await expect(page.locator('#message-text')).toContainText(/too large/);
  await expect(page.locator('#info-vertices')).toHaveText('151');
});

test('a Rust panic in the worker is reported and the app keeps working', async ({ page }) => {
  const msg = await page.evaluate(async () => {
    try {
      await (window as any).__cagelab.worker.run('debugPanic', null);
      return 'no error';
    } catch (e) {
      return String((e as Error).message);
    }
  });
  expect(msg).toMatch(/Rust panic[\s\S]*deliberate test panic/);
  await pickSample(page, 'homer_simple', '151');
});

test('camera copy / paste restores the same image', async ({ page }) => {
  await pickSample(page, 'cheburashka', '6,669');
  const box = (await page.locator('#canvas').boundingBox())!;
  // Orbit a little, so the saved view is not the default one.
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 20, { steps: 4 });
  await page.mouse.up();
  const a = await canvasImage(page);
  await page.click('#cam-copy');
  const text = await page.locator('#cam-text').inputValue();
  expect(text).toMatch(/^cagelab-camera 1 /);

  // Change the view: orbit, pan (right drag) and zoom.
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 - 150, box.y + box.height / 2 + 40, { steps: 5 });
  await page.mouse.up();
  await page.mouse.down({ button: 'right' });
  await page.mouse.move(box.x + box.width / 2 - 100, box.y + box.height / 2 + 80, { steps: 5 });
  await page.mouse.up({ button: 'right' });
  await page.mouse.wheel(0, -300);
  const b = await canvasImage(page);
  expect(diffFraction(a, b)).toBeGreaterThan(0.05);

  await page.locator('#cam-text').fill(text);
  await page.click('#cam-paste');
  const c = await canvasImage(page);
  expect(diffFraction(a, c)).toBeLessThan(0.001);

  // Save / restore view as well.
  await page.click('#cam-save');
  await page.keyboard.press('Home');
  await settle(page);
  await page.click('#cam-restore');
  const d = await canvasImage(page);
  expect(diffFraction(a, d)).toBeLessThan(0.001);

  // A malformed camera text gives a message and leaves the view alone.
  await page.locator('#cam-text').fill('not a camera');
  await page.click('#cam-paste');
  await expect(page.locator('#message-text')).toContainText(/not a CageLab camera/);
  await page.click('#message-close');
  const e = await canvasImage(page);
  expect(diffFraction(a, e)).toBeLessThan(0.001);
});

test('wheel zooms toward the cursor and F frames the model', async ({ page }) => {
  await pickSample(page, 'dinopet', '4,500');
  const framed = await canvasImage(page);
  const box = (await page.locator('#canvas').boundingBox())!;
  await page.mouse.move(box.x + box.width * 0.5, box.y + box.height * 0.5);
  await page.mouse.wheel(0, 500);
  const far = await canvasImage(page);
  expect(foregroundFraction(far)).toBeLessThan(foregroundFraction(framed));
  await page.locator('#canvas').focus();
  await page.keyboard.press('f');
  const again = await canvasImage(page);
  expect(diffFraction(framed, again)).toBeLessThan(0.01);
});
