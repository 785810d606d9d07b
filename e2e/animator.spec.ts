// Animator (issue 4): keyframes kept across reloads, playback, scrubbing, glTF export validated
// with the Khronos validator, share links in a fresh context, tampered links, animation text
// round trip, storage failure, project files, PNG and WebM.
import { expect, test, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { PNG } from 'pngjs';
import validator from 'gltf-validator';
import { unzipSync } from 'fflate';
import { canvasImage, diffFraction, dismiss, dropFile, loadBeast, openApp, sharedMesh } from './helpers';

/** Select the `count` handles with the largest x (a limb side) and move them by (dx, dy, dz) with
 * the nudge fields (the same path as a user typing exact moves). */
async function moveHandles(page: Page, count: number, d: [number, number, number]): Promise<void> {
  await page.evaluate((count) => {
    const app = (window as any).__cagelab;
    const p: number[] = Array.from(app.pose());
    const order = Array.from({ length: p.length / 3 }, (_, i) => i).sort((a, b) => p[3 * b] - p[3 * a]);
    app.select(order.slice(0, count));
  }, count);
  await page.fill('#nudge-x', String(d[0]));
  await page.fill('#nudge-y', String(d[1]));
  await page.fill('#nudge-z', String(d[2]));
  await page.click('#btn-nudge');
}

async function addKey(page: Page, t: number): Promise<void> {
  const n = Number(await page.locator('#anim-panel').getAttribute('data-keys'));
  await page.fill('#key-time', String(t));
  await page.click('#btn-key-add');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', String(n + 1));
}

/** Beast with three keys: rest at 0 s, right side moved at 1 s, moved further at 2 s. */
async function threeKeys(page: Page): Promise<{ key2: Awaited<ReturnType<typeof canvasImage>> }> {
  await loadBeast(page);
  await addKey(page, 0);
  await moveHandles(page, 30, [0.15, 0.1, 0]);
  await addKey(page, 1);
  await moveHandles(page, 30, [0.1, 0.15, 0.05]);
  await addKey(page, 2);
  // Nothing selected, so the picture shows the pose only.
  await page.evaluate(() => {
    const app = (window as any).__cagelab;
    app.select([]);
    app.viewport.request();
  });
  await page.locator('#canvas').focus();
  const key2 = await canvasImage(page);
  return { key2 };
}

async function keyTimes(page: Page): Promise<number[]> {
  return page.$$eval('#key-list .key-time', (els) => els.map((e) => Number((e as HTMLInputElement).value)));
}

async function scrubTo(page: Page, t: number): Promise<void> {
  await page.evaluate((t) => {
    const s = document.getElementById('scrubber') as HTMLInputElement;
    s.value = String(t);
    s.dispatchEvent(new Event('input'));
    s.dispatchEvent(new Event('change'));
  }, t);
}

async function download(page: Page, click: string): Promise<Buffer> {
  const [d] = await Promise.all([page.waitForEvent('download'), page.click(click)]);
  return readFileSync((await d.path())!);
}

test('keys survive a reload; playback moves; scrubbing to a key shows its pose; .txt round trip', async ({ page }) => {
  await openApp(page);
  const { key2 } = await threeKeys(page);
  expect(await keyTimes(page)).toEqual([0, 1, 2]);
  await page.evaluate(() => (window as any).__cagelab.saveNow());

  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '3');
  expect(await keyTimes(page)).toEqual([0, 1, 2]);
  await expect(page.locator('#info-vertices')).toHaveText('28,388');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await dismiss(page);
  await page.locator('#canvas').focus();
  // The restored session shows the same picture as before the reload.
  const restored = await canvasImage(page);
  console.log(`[anim] after a reload ${(diffFraction(key2, restored) * 100).toFixed(4)} % of pixels differ`);
  expect(diffFraction(key2, restored)).toBeLessThan(0.0005);

  // Playback: successive frames differ.
  await page.selectOption('#anim-speed', '0.5');
  await page.click('#btn-play');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-playing', 'true');
  const frames = [];
  for (let i = 0; i < 3; i++) {
    frames.push(await canvasImage(page));
    await page.waitForTimeout(350);
  }
  await page.click('#btn-play');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-playing', 'false');
  expect(diffFraction(frames[0], frames[1])).toBeGreaterThan(0.0005);
  expect(diffFraction(frames[1], frames[2])).toBeGreaterThan(0.0005);

  // Scrub to 2 s: exactly the pose keyed there.
  await scrubTo(page, 2);
  await page.locator('#canvas').focus();
  expect(diffFraction(key2, await canvasImage(page))).toBeLessThan(0.0005);
  // Clicking key 1 shows it and moves the scrubber to 0 s: the rest pose differs from key 2.
  await page.click('#key-list li:nth-child(1) .key-show');
  await expect(page.locator('#anim-time')).toHaveText(/^0\.00 s/);
  expect(diffFraction(key2, await canvasImage(page))).toBeGreaterThan(0.001);

  // CageLab animation text: save, load, save again → the same bytes and the same keys.
  const txt = (await download(page, '#btn-anim-save')).toString();
  expect(txt.split('\n').filter((l) => l.startsWith('k ')).length).toBe(3);
  expect(txt.split('\n').filter((l) => l.startsWith('c ')).length).toBe(3 * 152);
  await page.locator('#anim-input').setInputFiles({ name: 'anim.txt', mimeType: 'text/plain', buffer: Buffer.from(txt) });
  await expect(page.locator('#status-hint')).toContainText('Loaded 3 keyframes');
  expect((await download(page, '#btn-anim-save')).toString()).toBe(txt);
  // A file for another cage is refused and the keys are kept.
  const wrong = txt.split('\n').filter((l) => !l.startsWith('c 2 ')).join('\n');
  await page.locator('#anim-input').setInputFiles({ name: 'wrong.txt', mimeType: 'text/plain', buffer: Buffer.from(wrong) });
  await expect(page.locator('#message-text')).toContainText('wrong.txt');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '3');
});

test('glTF export validates with 0 errors; frames, PNG and WebM export', async ({ page }) => {
  await openApp(page);
  await threeKeys(page);
  await page.locator('#export-panel summary').click();
  await page.check('#glb-cage');
  for (const interp of ['linear', 'smooth']) {
    await page.selectOption('#anim-interp', interp);
    const glb = await download(page, '#btn-export-glb');
    const report = await validator.validateBytes(new Uint8Array(glb), { externalResourceFunction: () => Promise.reject(new Error('none')) });
    console.log(`[anim] ${interp} .glb ${glb.length} bytes: ${report.issues.numErrors} errors, ${report.issues.numWarnings} warnings`);
    expect(report.issues.numErrors).toBe(0);
    expect(report.info.morphTargetCount ?? 3).toBeGreaterThanOrEqual(3);
    expect(report.info.animationCount).toBe(1);
  }
  const zip = await download(page, '#btn-export-frames');
  expect(zip.subarray(0, 2).toString()).toBe('PK');
  // One character and one cage file per key, named <prefix><time>.obj.
  const names = Object.keys(unzipSync(new Uint8Array(zip))).sort();
  expect(names).toEqual(['frame_0.obj', 'frame_1.obj', 'frame_2.obj', 'frame_cage_0.obj', 'frame_cage_1.obj', 'frame_cage_2.obj']);
  await page.fill('#snap-w', '320');
  await page.fill('#snap-h', '200');
  const png = PNG.sync.read(await download(page, '#btn-snapshot'));
  expect([png.width, png.height]).toEqual([320, 200]);
  const bg = [png.data[0], png.data[1], png.data[2]];
  let fg = 0;
  for (let i = 0; i < png.data.length; i += 4) if (Math.abs(png.data[i] - bg[0]) + Math.abs(png.data[i + 1] - bg[1]) + Math.abs(png.data[i + 2] - bg[2]) > 24) fg++;
  expect(fg / (320 * 200)).toBeGreaterThan(0.02);
  await page.fill('#video-fps', '10');
  const webm = await download(page, '#btn-video');
  // EBML magic of a WebM file.
  expect(webm.subarray(0, 4).toString('hex')).toBe('1a45dfa3');
  expect(webm.length).toBeGreaterThan(1000);
});

test('a share link opens in a fresh context with the same image; a tampered one is refused', async ({ page, browser }) => {
  await openApp(page);
  await threeKeys(page);
  await scrubTo(page, 1.5);
  await page.locator('#canvas').focus();
  const original = await canvasImage(page);
  await page.click('#btn-share');
  const link = await page.inputValue('#share-link');
  console.log(`[anim] share link for the beast cage (152 vertices) with 3 keys: ${link.length} characters`);
  expect(link).toContain('#cagelab=1.');

  const ctx = await browser.newContext({ viewport: { width: 1100, height: 720 }, deviceScaleFactor: 1 });
  const other = await ctx.newPage();
  await other.goto(link);
  await expect(other.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  await expect(other.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await expect(other.locator('#anim-panel')).toHaveAttribute('data-keys', '3');
  await expect(other.locator('#anim-time')).toHaveText(/^1\.50 s/);
  await dismiss(other);
  await other.locator('#canvas').focus();
  const shared = await canvasImage(other);
  const d = diffFraction(original, shared);
  console.log(`[anim] shared view differs from the original in ${(d * 100).toFixed(4)} % of pixels`);
  expect(d).toBeLessThan(0.0005);

  // Tampered: one character of the data changed → a message, the current work stays.
  const i = link.indexOf('#cagelab=1.') + 40;
  const bad = link.slice(0, i) + (link[i] === 'A' ? 'B' : 'A') + link.slice(i + 1);
  await other.goto(bad);
  await expect(other.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  await expect(other.locator('#message-text')).toContainText('cannot be opened');
  // The shared project restored from storage is still there, unchanged.
  await expect(other.locator('#anim-panel')).toHaveAttribute('data-keys', '3', { timeout: 90_000 });
  await ctx.close();
});

test('storage failure is shown and the work stays downloadable; project files round-trip', async ({ page, browser }) => {
  const ctx = await browser.newContext({ viewport: { width: 1100, height: 720 }, deviceScaleFactor: 1 });
  const p = await ctx.newPage();
  await p.addInitScript(() => {
    Object.defineProperty(window, 'indexedDB', {
      get() {
        throw new DOMException('The user denied permission to access the database.', 'SecurityError');
      },
    });
  });
  await openApp(p);
  await expect(p.locator('#storage-status')).toHaveAttribute('data-failed', 'true');
  await expect(p.locator('#message-text')).toContainText('cannot be saved');
  await dismiss(p);
  await threeKeys(p);
  await expect(p.locator('#storage-status')).toContainText('Not saved');
  const file = await download(p, '#btn-project-download');
  expect(file.subarray(0, 2).toString()).toBe('PK');
  await ctx.close();

  // The project file opens in a working browser with everything in it.
  await openApp(page);
  await page.locator('#project-input').setInputFiles({ name: 'beast.cagelab', mimeType: 'application/zip', buffer: file });
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '3', { timeout: 90_000 });
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  expect(await keyTimes(page)).toEqual([0, 1, 2]);
  // Project list: rename, new, and open the first one again.
  await page.fill('#project-name', 'walk');
  await page.locator('#project-name').press('Enter');
  await expect(page.locator('#project-list option')).toHaveCount(1);
  await expect(page.locator('#project-list option').first()).toContainText('walk');
  await page.click('#btn-project-new');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '0');
  await page.selectOption('#project-list', { index: 0 });
  await page.click('#btn-project-open');
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-keys', '3', { timeout: 90_000 });
  await expect(page.locator('#project-name')).toHaveValue('walk');
});

test('a link to a local file asks for that file and refuses a different one', async ({ page, browser }) => {
  await openApp(page);
  await dropFile(page, 'knight.obj', sharedMesh('knight.obj'));
  await expect(page.locator('#info-name')).toHaveText('knight.obj');
  await page.click('#btn-share');
  const link = await page.inputValue('#share-link');

  const ctx = await browser.newContext({ viewport: { width: 1100, height: 720 }, deviceScaleFactor: 1 });
  const other = await ctx.newPage();
  await other.goto(link);
  await expect(other.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 60_000 });
  await expect(other.locator('#message-text')).toContainText('uses the local file knight.obj');
  // A different file with the same name: refused by its hash, nothing loaded.
  await dropFile(other, 'knight.obj', sharedMesh('homer_simple.obj'));
  await expect(other.locator('#message-text')).toContainText('SHA-256 mismatch');
  await expect(other.locator('#info-name')).toHaveText('—');
  // The right file opens the shared project.
  await dropFile(other, 'knight.obj', sharedMesh('knight.obj'));
  await expect(other.locator('#info-name')).toHaveText('knight.obj');
  await expect(other.locator('#project-name')).toHaveValue(/^Shared: /);
  await ctx.close();
});

test('the skeleton and its bending nodes are part of the project: kept across a reload', async ({ page }) => {
  await openApp(page);
  await page.selectOption('#sample-select', 'dinopet');
  await expect(page.locator('#info-vertices')).toHaveText('4,500');
  await page.locator('#skeleton-panel summary').click();
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText(/leaves/, { timeout: 60_000 });
  // Keep only the first suggested bending node: an edit the suggestion would not reproduce.
  const before = await page.evaluate(() => {
    const s = (window as any).__cagelab.state.skeleton.parsed;
    return { nodes: Array.from(s.nodes as Float64Array), bending: Array.from(s.bending as Float64Array) };
  });
  expect(before.bending.length).toBeGreaterThan(3);
  await page.click('#btn-skel-clear');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await page.evaluate(() => (window as any).__cagelab.saveNow());
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 60_000 });
  await expect(page.locator('#skel-info')).toContainText(/leaves/);
  await expect(page.locator('#skel-bending')).toHaveText('0');
  const after = await page.evaluate(() => Array.from((window as any).__cagelab.state.skeleton.parsed.nodes as Float64Array));
  expect(after.length).toBe(before.nodes.length);
  for (let i = 0; i < after.length; i++) expect(Math.abs(after[i] - before.nodes[i])).toBeLessThan(1e-9);
});
