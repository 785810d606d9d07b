// A share link opened on a phone (issue 17, item 11): 412 px wide, touch. The page fits the screen,
// the character is whole, one finger orbits, a pinch zooms, the animation plays; panels in a drawer.
import { expect, test, type CDPSession, type Page } from '@playwright/test';
import { canvasImage, openApp, settle } from './helpers';

test.use({ viewport: { width: 412, height: 800 }, hasTouch: true, isMobile: true, deviceScaleFactor: 1 });

/** A share link of the beast with two keys, made on a desktop-sized page. */
async function desktopLink(page: Page): Promise<string> {
  const desk = await page.context().browser()!.newContext({ viewport: { width: 1100, height: 720 }, deviceScaleFactor: 1 });
  const p = await desk.newPage();
  await openApp(p);
  await p.selectOption('#sample-select', 'beast');
  await expect(p.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await p.fill('#key-time', '0');
  await p.click('#btn-key-add');
  await p.locator('#canvas').focus();
  await p.keyboard.press('a');
  await p.fill('#nudge-y', '0.2');
  await p.click('#btn-nudge');
  await p.fill('#key-time', '1');
  await p.click('#btn-key-add');
  await p.click('#btn-share');
  const link = await p.inputValue('#share-link');
  await desk.close();
  return link;
}

type Pt = { x: number; y: number };
async function touch(cdp: CDPSession, type: 'touchStart' | 'touchMove' | 'touchEnd', pts: Pt[]): Promise<void> {
  await cdp.send('Input.dispatchTouchEvent', { type, touchPoints: pts.map((p, id) => ({ x: p.x, y: p.y, id })) });
}

/** `cagelab-camera 1 tx ty tz distance yaw pitch fov radius` → numbers. */
const camera = async (page: Page) => (await page.evaluate(() => (window as any).__cagelab.cameraText() as string)).split(/\s+/).slice(2).map(Number);

test('a share link on a phone: fits the screen, whole character, touch orbit and pinch, play, panels drawer', async ({ page }) => {
  const link = await desktopLink(page);
  await page.goto(link);
  await expect(page.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 90_000 });
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  if (await page.locator('#message').isVisible()) await page.click('#message-close');

  // Nothing wider than the screen; toolbar and view on it.
  expect(await page.evaluate(() => document.documentElement.scrollWidth)).toBeLessThanOrEqual(412);
  for (const sel of ['#canvas', '#btn-panels', '#toolbar']) {
    const b = (await page.locator(sel).boundingBox())!;
    expect(b.x, sel).toBeGreaterThanOrEqual(0);
    expect(b.x + b.width, sel).toBeLessThanOrEqual(412.5);
  }
  const c = (await page.locator('#canvas').boundingBox())!;
  expect(c.width).toBeGreaterThan(400);
  expect(c.height).toBeGreaterThan(400);
  // The panels are a closed drawer: off the screen until asked for.
  await expect(page.locator('#panel')).toBeHidden();

  // The character (and its cage) whole: nothing drawn in the outer columns of the view.
  await settle(page);
  const img = await canvasImage(page);
  const bg = [img.data[0], img.data[1], img.data[2]];
  let edge = 0;
  let inside = 0;
  for (let y = 0; y < img.height; y++)
    for (let x = 0; x < img.width; x++) {
      const i = (y * img.width + x) * 4;
      const fg = Math.abs(img.data[i] - bg[0]) + Math.abs(img.data[i + 1] - bg[1]) + Math.abs(img.data[i + 2] - bg[2]) > 40;
      if (!fg) continue;
      if (x < 3 || x >= img.width - 3) edge++;
      else inside++;
    }
  console.log(`[phone] ${inside} character pixels, ${edge} on the left/right edges`);
  expect(edge).toBe(0);
  expect(inside / (img.width * img.height)).toBeGreaterThan(0.03);

  // One finger orbits.
  const cdp = await page.context().newCDPSession(page);
  const mid = { x: c.x + c.width / 2, y: c.y + c.height / 2 };
  const cam0 = await camera(page);
  await touch(cdp, 'touchStart', [mid]);
  for (let k = 1; k <= 5; k++) await touch(cdp, 'touchMove', [{ x: mid.x + 16 * k, y: mid.y }]);
  await touch(cdp, 'touchEnd', []);
  const cam1 = await camera(page);
  expect(cam1[4]).not.toBeCloseTo(cam0[4], 3); // yaw
  expect(cam1[3]).toBeCloseTo(cam0[3], 5); // same distance

  // A pinch (fingers spreading from 80 to 240 px apart) zooms in by about that ratio.
  const at = (d: number): Pt[] => [{ x: mid.x - d / 2, y: mid.y }, { x: mid.x + d / 2, y: mid.y }];
  await touch(cdp, 'touchStart', at(80));
  for (let d = 100; d <= 240; d += 20) await touch(cdp, 'touchMove', at(d));
  await touch(cdp, 'touchEnd', []);
  const cam2 = await camera(page);
  console.log(`[phone] pinch 80 → 240 px: distance ${cam1[3].toFixed(3)} → ${cam2[3].toFixed(3)}`);
  expect(cam2[3] / cam1[3]).toBeCloseTo(80 / 240, 1);
  expect(cam2[4]).toBeCloseTo(cam1[4], 5); // a pinch does not orbit

  // Play from the button on the view.
  await expect(page.locator('#fab-play')).toBeVisible();
  await page.locator('#fab-play').tap();
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-playing', 'true');
  await expect(page.locator('#fab-play')).toHaveText('Pause');
  await page.locator('#fab-play').tap();
  await expect(page.locator('#anim-panel')).toHaveAttribute('data-playing', 'false');

  // The drawer opens over the view, on the screen, and closes.
  await page.locator('#btn-panels').tap();
  await expect(page.locator('#panel')).toBeVisible();
  // The drawer slides in (a CSS transition, slow on a loaded machine): wait for it to come to rest.
  await expect
    .poll(async () => {
      const b = (await page.locator('#panel').boundingBox())!;
      return b.x + b.width;
    }, { timeout: 10_000 })
    .toBeLessThanOrEqual(412.5);
  const p = (await page.locator('#panel').boundingBox())!;
  expect(p.x).toBeGreaterThanOrEqual(0);
  expect(p.x + p.width).toBeLessThanOrEqual(412.5);
  await page.locator('#btn-panels').tap();
  await expect(page.locator('#panel')).toBeHidden();
});
