// Rough edges a new user hits (issue 17, items 1–12): each test walks the user's path and checks
// what they see — messages, names, the status bar, pixels.
import { expect, test, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { canvasImage, dinopetWithSkeleton, dismiss, loadBeast, openApp, pickFile, pickSample, SHARED, type Image } from './helpers';

const app = (page: Page, f: string) => page.evaluate(f);

async function keyTimes(page: Page): Promise<number[]> {
  return page.$$eval('#key-list .key-time', (els) => els.map((e) => Number((e as HTMLInputElement).value)));
}

/** Centroid (px) and count of the pixels that differ from the background (top-left colour). */
function blob(img: Image): { x: number; y: number; n: number } {
  const bg = [img.data[0], img.data[1], img.data[2]];
  let x = 0;
  let y = 0;
  let n = 0;
  for (let j = 0; j < img.height; j++)
    for (let i = 0; i < img.width; i++) {
      const k = (j * img.width + i) * 4;
      if (Math.abs(img.data[k] - bg[0]) + Math.abs(img.data[k + 1] - bg[1]) + Math.abs(img.data[k + 2] - bg[2]) > 40) {
        x += i;
        y += j;
        n++;
      }
    }
  return { x: x / Math.max(n, 1), y: y / Math.max(n, 1), n };
}

test('1: a damaged share link opened in a new tab beside a saved project says so; the address bar is cleaned', async ({ page, context }) => {
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await app(page, '__cagelab.saveNow()');
  await page.click('#btn-share');
  const link = await page.inputValue('#share-link');
  const at = link.indexOf('#cagelab=1.') + 11;
  const i = at + Math.floor((link.length - at) / 2);
  const bad = link.slice(0, i) + (link[i] === 'A' ? 'B' : 'A') + link.slice(i + 1);

  const tab = await context.newPage();
  await tab.goto(bad);
  await expect(tab.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  // The last project is back, and the message about the link is still there.
  await expect(tab.locator('#info-vertices')).toHaveText('4,500');
  await expect(tab.locator('#message')).toBeVisible();
  await expect(tab.locator('#message-text')).toContainText('This share link cannot be opened');
  expect(new URL(tab.url()).hash).toBe('');
});

test('2: the I key adds the key at the Key at time, like the button; a replaced key is reported', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.fill('#key-time', '0');
  await page.click('#btn-key-add');
  await expect(page.locator('#status-hint')).toHaveText('Key 1 added at 0.00 s.');
  // The playhead stays at 0 s while the box says 2.5 s: the key goes to 2.5 s.
  await page.locator('#canvas').focus();
  await page.keyboard.press('a');
  await page.fill('#nudge-x', '0.1');
  await page.click('#btn-nudge');
  await page.fill('#key-time', '2.5');
  await page.locator('#canvas').focus();
  await page.keyboard.press('i');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '2');
  expect(await keyTimes(page)).toEqual([0, 2.5]);
  await expect(page.locator('#status-hint')).toHaveText('Key 2 added at 2.50 s.');
  // Again at 0 s: key 1 is replaced, and the status says so.
  await page.fill('#key-time', '0');
  await page.locator('#canvas').focus();
  await page.keyboard.press('I');
  expect(await keyTimes(page)).toEqual([0, 2.5]);
  await expect(page.locator('#status-hint')).toContainText('Key 1 at 0.00 s replaced');
});

test('3–4: the slice moves only from a press on it inside the character, stays in the model; a missed click says so; the trace is visible', async ({ page }) => {
  await dinopetWithSkeleton(page);
  await page.uncheck('#show-skeleton');
  await page.locator('#field-panel summary').click();
  await page.selectOption('#slice-axis', '2');
  await page.click('#btn-field');
  await expect(page.locator('#field-info')).toContainText('computed', { timeout: 90_000 });
  await page.waitForTimeout(500);
  await dismiss(page);
  const box = (await page.locator('#canvas').boundingBox())!;
  const camera = () => app(page, '__cagelab.cameraText()');
  const pos = async () => Number(await page.inputValue('#slice-pos'));
  const drag = async (x: number, y: number, dx: number, dy: number) => {
    await page.mouse.move(box.x + x, box.y + y);
    await page.mouse.down();
    await page.mouse.move(box.x + x + dx / 2, box.y + y + dy / 2, { steps: 4 });
    await page.mouse.move(box.x + x + dx, box.y + y + dy, { steps: 4 });
    await page.mouse.up();
    await page.waitForTimeout(600);
  };

  // A drag from a corner (on the slice's plane, outside the character) orbits the camera.
  const cam0 = await camera();
  await drag(20, 20, 60, 0);
  expect(await pos()).toBe(0.5);
  expect(await camera()).not.toBe(cam0);
  await page.dblclick('#canvas', { position: { x: 5, y: box.height - 5 } });
  await page.keyboard.press('Home');
  await page.waitForTimeout(300);

  // A drag from the middle (on the slice, inside) moves it; a long drag stops short of the end.
  const cam1 = await camera();
  await drag(box.width / 2, box.height / 2, 0, -600);
  const p = await pos();
  console.log(`[rough] slice dragged 600 px up: 0.5 -> ${p}`);
  expect(p).toBeGreaterThan(0.5);
  expect(p).toBeLessThanOrEqual(0.95);
  expect(await camera()).toBe(cam1);

  // A click that misses the character: words, not the raw status.
  await page.locator('#slice-pos').fill('0.5');
  await page.waitForTimeout(600);
  await page.mouse.click(box.x + 15, box.y + 15);
  await expect(page.locator('#trace-info')).toContainText('outside the character');
  await expect(page.locator('#trace-info')).not.toContainText('LeftVolume');
  // A click inside: the line is drawn with beads, visible from the default view.
  const before = await canvasImage(page);
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await expect(page.locator('#trace-info')).toContainText('Reached the skin');
  const after = await canvasImage(page);
  let changed = 0;
  for (let k = 0; k < before.data.length; k += 4) {
    if (Math.abs(before.data[k] - after.data[k]) + Math.abs(before.data[k + 1] - after.data[k + 1]) + Math.abs(before.data[k + 2] - after.data[k + 2]) > 30) changed++;
  }
  console.log(`[rough] the traced line changes ${changed} pixels`);
  expect(changed).toBeGreaterThan(60);
});

test('5: the skeleton follows the posed character; the Skeleton tool says why it waits', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.locator('#skeleton-panel summary').click();
  await page.fill('#skel-res', '48');
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText('automatic', { timeout: 90_000 });
  await dismiss(page);
  // Only the skeleton drawn: its pixels' centroid, before and after moving the whole cage.
  await page.uncheck('#show-mesh');
  await page.uncheck('#show-cage');
  await page.locator('#canvas').focus();
  await page.keyboard.press('a');
  const rest = blob(await canvasImage(page));
  await page.fill('#nudge-x', '0.3');
  await page.click('#btn-nudge');
  const posed = blob(await canvasImage(page));
  // The character moved the same way (its own centroid, skeleton hidden).
  await page.check('#show-mesh');
  await page.uncheck('#show-skeleton');
  const body = blob(await canvasImage(page));
  await page.click('#btn-reset-pose');
  const bodyRest = blob(await canvasImage(page));
  console.log(`[rough] skeleton centroid moved ${(posed.x - rest.x).toFixed(1)} px, the character ${(body.x - bodyRest.x).toFixed(1)} px`);
  expect(rest.n).toBeGreaterThan(50);
  expect(posed.x - rest.x).toBeGreaterThan(20);
  expect(Math.abs(posed.x - rest.x - (body.x - bodyRest.x))).toBeLessThan(0.15 * (body.x - bodyRest.x));
  expect(Math.abs(posed.y - rest.y)).toBeLessThan(3);

  // Posed again: the Skeleton tool explains that editing waits for the rest pose.
  await page.check('#show-skeleton');
  await expect(page.locator('#cage-selected')).toHaveText('152');
  await page.click('#btn-nudge');
  await page.click('#mode-skeleton');
  const box = (await page.locator('#canvas').boundingBox())!;
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await expect(page.locator('#status-hint')).toContainText('Reset pose');
});

test('6, 12: one project name everywhere; a new character starts without the old cage; the Sample menu shows what is loaded', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  const listLabel = () => page.locator('#project-list option:checked').textContent();
  await expect(page.locator('#project-name')).toHaveValue('beast');
  await app(page, '__cagelab.saveNow()');
  expect(await listLabel()).toMatch(/^beast \(open\)/);

  // Another character: a new project, no cage (the beast keeps its own), no outside warning.
  await page.selectOption('#sample-select', 'armadillo');
  await expect(page.locator('#info-vertices')).toHaveText('26,002');
  await expect(page.locator('#cage-info')).toHaveText('—');
  await expect(page.locator('#message-text')).not.toContainText('outside the cage');
  await expect(page.locator('#message-text')).toContainText('“beast” keeps its cage');
  await expect(page.locator('#project-name')).toHaveValue('armadillo');
  await app(page, '__cagelab.saveNow()');
  expect(await listLabel()).toMatch(/^armadillo \(open\)/);
  await expect(page.locator('#project-list option')).toHaveCount(2);
  await expect(page.locator('#sample-select')).toHaveValue('armadillo');

  // A file of the user's: the menu no longer names a sample; the project (no cage, no keys) goes on
  // under the new character's name.
  await pickFile(page, 'cow.obj', readFileSync(join(SHARED, 'meshes', 'cow.obj')));
  await expect(page.locator('#info-name')).toHaveText('cow.obj');
  await expect(page.locator('#sample-select')).toHaveValue('');
  await expect(page.locator('#project-name')).toHaveValue('cow');
  await app(page, '__cagelab.saveNow()');
  expect(await listLabel()).toMatch(/^cow \(open\)/);

  // After a reload: the same name in the box and the list.
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  await expect(page.locator('#project-name')).toHaveValue('cow');
  expect(await listLabel()).toMatch(/^cow \(open\)/);
  await expect(page.locator('#cage-info')).toHaveText('—');
});

test('7: a cage with another vertex count in a keyed project says it started a new project, with a way back', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.fill('#key-time', '0');
  await page.click('#btn-key-add');
  await page.fill('#key-time', '1');
  await page.click('#btn-key-add');
  await page.locator('#cage-input').setInputFiles({ name: 'ogre_cage.obj', mimeType: 'text/plain', buffer: readFileSync(join(SHARED, 'cages', 'ogre_cage.obj')) });
  await expect(page.locator('#cage-info')).toContainText('ogre_cage.obj: 118 vertices');
  await expect(page.locator('#message-text')).toContainText('This started a new project');
  await expect(page.locator('#message-text')).toContainText('“beast” keeps 2 keyframes');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '0');
  await expect(page.locator('#message-action')).toHaveText('Back to “beast”');
  await page.click('#message-action');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '2', { timeout: 90_000 });
  await expect(page.locator('#cage-info')).toContainText('152 vertices');
  await expect(page.locator('#project-name')).toHaveValue('beast');
});

test('8: loading a skeleton or a cage reports itself in the status bar', async ({ page }) => {
  await openApp(page);
  await page.selectOption('#sample-select', 'cheburashka');
  await expect(page.locator('#info-name')).toHaveText('cheburashka.obj');
  await page.locator('#skeleton-panel summary').click();
  await page.locator('#skeleton-input').setInputFiles({ name: 'cheburashka.tgf', mimeType: 'text/plain', buffer: readFileSync(join(SHARED, 'skeletons', 'cheburashka.tgf')) });
  await expect(page.locator('#skel-info')).toContainText('cheburashka.tgf');
  await expect(page.locator('#status-hint')).toContainText(/^Loaded the skeleton cheburashka\.tgf: [\d,]+ nodes/);
  await page.locator('#cage-input').setInputFiles({ name: 'beast_cage.obj', mimeType: 'text/plain', buffer: readFileSync(join(SHARED, 'cages', 'beast_cage.obj')) });
  await expect(page.locator('#cage-info')).toContainText('beast_cage.obj');
  await expect(page.locator('#status-hint')).toContainText(/beast_cage\.obj|coordinates bound/);
});

test('9: a reload restores the selected handles and the active tool', async ({ page }) => {
  await openApp(page);
  await loadBeast(page);
  await page.evaluate(() => (window as any).__cagelab.select([3, 17, 40]));
  await page.click('#mode-deform');
  await app(page, '__cagelab.saveNow()');
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  const sel = await page.evaluate(() => (window as any).__cagelab.selected());
  expect(sel).toEqual([3, 17, 40]);
  await expect(page.locator('#mode-deform')).toHaveClass(/\bon\b/);
  await expect(page.locator('#cage-selected')).toHaveText('3');
});
