// The Field view (issue 5, app part): slice coloured by f with isolines, draggable; click traces.
import { expect, test } from '@playwright/test';
import { canvasImage, diffFraction, dinopetWithSkeleton } from './helpers';

test('field slice shows f, follows the slider and a drag in the view, and a click traces an integral line', async ({ page }) => {
  await dinopetWithSkeleton(page);
  await page.uncheck('#show-skeleton');
  const plain = await canvasImage(page);
  await page.locator('#field-panel summary').click();
  // Z slice: faces the default front camera.
  await page.selectOption('#slice-axis', '2');
  await page.click('#btn-field');
  await expect(page.locator('#field-info')).toContainText('computed', { timeout: 90_000 });
  await page.waitForTimeout(500);
  if (await page.locator('#message').isVisible()) await page.click('#message-close'); // e.g. a resolution warning
  const sliced = await canvasImage(page);
  // Field colours: yellow near the skin (f → 1), dark blue near the skeleton (f → 0).
  const count = (img: typeof plain, test: (r: number, g: number, b: number) => boolean) => {
    let n = 0;
    for (let i = 0; i < img.data.length; i += 4) if (test(img.data[i], img.data[i + 1], img.data[i + 2])) n++;
    return n;
  };
  const yellow = (r: number, g: number, b: number) => r > 180 && g > 160 && b < 90;
  const blue = (r: number, g: number, b: number) => b > r + 30 && b > g + 10 && r < 60;
  expect(count(plain, yellow)).toBe(0);
  expect(count(sliced, yellow)).toBeGreaterThan(100);
  expect(count(sliced, blue)).toBeGreaterThan(20);

  await page.locator('#slice-pos').fill('0.3');
  await page.waitForTimeout(800);
  const moved = await canvasImage(page);
  expect(diffFraction(sliced, moved)).toBeGreaterThan(0.005);

  // Click the middle of the view (on the slice): an integral line is traced to the skin.
  const box = (await page.locator('#canvas').boundingBox())!;
  await page.locator('#slice-pos').fill('0.5');
  await page.waitForTimeout(800);
  const before = await canvasImage(page);
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await expect(page.locator('#trace-info')).toContainText(/Reached|Stopped|outside|left the character/);
  await expect(page.locator('#trace-info')).toContainText('Reached');
  const traced = await canvasImage(page);
  expect(diffFraction(before, traced)).toBeGreaterThan(0);

  // Dragging the slice in the view moves it (the Z axis faces the camera: vertical motion does),
  // and the camera stays where it was.
  const cam = await page.evaluate(() => (window as any).__cagelab.cameraText());
  const cx = box.x + box.width / 2;
  const cy = box.y + box.height / 2;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx, cy - 40, { steps: 5 });
  await page.mouse.move(cx, cy - 80, { steps: 5 });
  await page.mouse.up();
  await page.waitForTimeout(800);
  const pos = Number(await page.inputValue('#slice-pos'));
  console.log(`[field] slice dragged 80 px up: position 0.5 -> ${pos.toFixed(3)}`);
  expect(pos).toBeGreaterThan(0.55);
  expect(await page.evaluate(() => (window as any).__cagelab.cameraText())).toBe(cam);
  expect(diffFraction(traced, await canvasImage(page))).toBeGreaterThan(0.005);
});
