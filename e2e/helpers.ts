// Shared e2e helpers: app start, loading, and pixel statistics from canvas screenshots.
import { expect, type Page } from '@playwright/test';
import { PNG } from 'pngjs';
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { dirname, join } from 'node:path';

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), '..');
// Test data lives in the repo (data/, credits in data/SOURCES.md): a clone anywhere runs every test.
export const SHARED = join(ROOT, 'data');

export type Image = { width: number; height: number; data: Buffer };

export async function openApp(page: Page): Promise<void> {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto('./');
  await expect(page.locator('body')).toHaveAttribute('data-ready', 'true');
  await expect(page.locator('#status-backend')).toHaveText(/WebGL2|WebGPU/);
  expect(errors, 'no uncaught page errors at start').toEqual([]);
}

/** Close the message box if one is shown (it overlays the canvas in screenshots). */
export async function dismiss(page: Page): Promise<void> {
  if (await page.locator('#message').isVisible()) await page.click('#message-close');
}

/** The beast sample with its cage, Mean Value coordinates bound, message closed. */
export async function loadBeast(page: Page): Promise<void> {
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#info-vertices')).toHaveText('28,388');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await dismiss(page);
  await settle(page);
}

/** Start a task (click `click`, or set the select `select[0]` to `select[1]`) and press Cancel the
 *  moment the busy overlay shows, in the page itself: a task that ends quickly cannot finish
 *  between a Playwright check and its click (the Cancel would then hit the next task). */
export async function cancelAsSoonAsBusy(page: Page, action: { click: string } | { select: [string, string] }): Promise<void> {
  await page.evaluate(
    (a) =>
      new Promise<void>((resolve, reject) => {
        const busy = document.getElementById('busy')!;
        if (!busy.hidden) return reject(new Error('the busy overlay is already up'));
        const obs = new MutationObserver(() => {
          if (busy.hidden) return;
          obs.disconnect();
          clearTimeout(timer);
          (document.getElementById('btn-cancel') as HTMLButtonElement).click();
          resolve();
        });
        const timer = setTimeout(() => (obs.disconnect(), reject(new Error('the busy overlay never showed'))), 30_000);
        obs.observe(busy, { attributes: true, attributeFilter: ['hidden'] });
        if ('click' in a) (document.querySelector(a.click) as HTMLElement).click();
        else {
          const sel = document.querySelector(a.select[0]) as HTMLSelectElement;
          sel.value = a.select[1];
          sel.dispatchEvent(new Event('change', { bubbles: true }));
        }
      }),
    action,
  );
}

/** Switch a bound character to Green and cancel while it binds: the hint says so, the busy overlay
 *  goes, and the Mean Value binding is kept. */
export async function cancelGreenBind(page: Page): Promise<void> {
  await cancelAsSoonAsBusy(page, { select: ['#coords', 'green'] });
  await expect(page.locator('#status-hint')).toHaveText('Binding cancelled.');
  await expect(page.locator('#busy')).toBeHidden();
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc');
}

/** Dinopet with its automatic skeleton (drawn), the Skeleton panel open. */
export async function dinopetWithSkeleton(page: Page): Promise<void> {
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await page.locator('#skeleton-panel summary').click();
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText('automatic', { timeout: 60_000 });
}

export async function pickSample(page: Page, id: string, vertices: string): Promise<void> {
  await page.selectOption('#sample-select', id);
  await expect(page.locator('#info-vertices')).toHaveText(vertices);
  await settle(page);
}

/** The current cage's vertex count, read from the Cage panel (0 without a cage). */
export async function cageVertices(page: Page): Promise<number> {
  const m = ((await page.locator('#cage-info').textContent()) ?? '').match(/([\d,]+) vertices/);
  return m ? Number(m[1].replace(/,/g, '')) : 0;
}

/** Dinopet with its automatic skeleton and the Cage generation panel open. */
export async function dinopetForCageGen(page: Page): Promise<void> {
  await dinopetWithSkeleton(page);
  await page.locator('#cagegen-panel summary').click();
  await expect(page.locator('#btn-cagegen')).toBeEnabled();
}

/** Wait until two animation frames have passed (the view has redrawn). */
export async function settle(page: Page): Promise<void> {
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
  await page.waitForTimeout(100);
}

export async function canvasImage(page: Page): Promise<Image> {
  await settle(page);
  const buf = await page.locator('#canvas').screenshot();
  const png = PNG.sync.read(buf);
  return { width: png.width, height: png.height, data: png.data };
}

/** Colour at the top-left corner, taken as the background. */
export function background(img: Image): [number, number, number] {
  return [img.data[0], img.data[1], img.data[2]];
}

/** Fraction of pixels in the central box (frac of width/height) that differ from the background. */
export function foregroundFraction(img: Image, frac = 0.3): number {
  const bg = background(img);
  const x0 = Math.floor(img.width * (0.5 - frac / 2));
  const x1 = Math.floor(img.width * (0.5 + frac / 2));
  const y0 = Math.floor(img.height * (0.5 - frac / 2));
  const y1 = Math.floor(img.height * (0.5 + frac / 2));
  let n = 0;
  let fg = 0;
  for (let y = y0; y < y1; y++)
    for (let x = x0; x < x1; x++) {
      const i = (y * img.width + x) * 4;
      n++;
      const d = Math.abs(img.data[i] - bg[0]) + Math.abs(img.data[i + 1] - bg[1]) + Math.abs(img.data[i + 2] - bg[2]);
      if (d > 24) fg++;
    }
  return fg / n;
}

/** Fraction of pixels whose colour differs by more than `tol` (sum of channel differences). */
export function diffFraction(a: Image, b: Image, tol = 12): number {
  expect(a.width).toBe(b.width);
  expect(a.height).toBe(b.height);
  let d = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const s = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
    if (s > tol) d++;
  }
  return d / (a.data.length / 4);
}

export function sharedMesh(name: string): Buffer {
  return readFileSync(join(SHARED, 'meshes', name));
}

/** Drop `bytes` as a file named `name` on the viewport with a synthetic drag-and-drop event. */
export async function dropFile(page: Page, name: string, bytes: Buffer | string): Promise<void> {
  const b64 = Buffer.from(bytes).toString('base64');
  await page.evaluate(
    ({ name, b64 }) => {
      const bin = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const dt = new DataTransfer();
      dt.items.add(new File([bin], name));
      const target = document.getElementById('viewport')!;
      target.dispatchEvent(new DragEvent('dragenter', { dataTransfer: dt, bubbles: true, cancelable: true }));
      target.dispatchEvent(new DragEvent('dragover', { dataTransfer: dt, bubbles: true, cancelable: true }));
      target.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    { name, b64 },
  );
}

/** Load through the file picker. */
export async function pickFile(page: Page, name: string, bytes: Buffer | string): Promise<void> {
  await page.locator('#file-input').setInputFiles({ name, mimeType: 'application/octet-stream', buffer: Buffer.from(bytes) });
}
