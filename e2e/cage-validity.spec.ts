// Validity report and Auto cage (issue 16, app part): every cage gets a report in the Cage panel;
// the beast's own cage is INVALID with 626 mesh vertices outside; Auto cage on a bare sample
// loads a cage with its report (VALID or INVALID, as it is); Cancel mid-way keeps the previous cage.
import { expect, test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { cageVertices, canvasImage, diffFraction, dinopetForCageGen, openApp, pickSample, SHARED, type Image } from './helpers';

type V3 = [number, number, number];
/** Vertices and polygons of an OBJ file (1-based `f a b c`, `a/b/c` tokens allowed). */
function readObj(path: string): { v: V3[]; f: number[][] } {
  const v: V3[] = [];
  const f: number[][] = [];
  for (const line of readFileSync(path, 'utf8').split('\n')) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'v') v.push([Number(t[1]), Number(t[2]), Number(t[3])]);
    if (t[0] === 'f') f.push(t.slice(1).map((x) => Number(x.split('/')[0]) - 1));
  }
  return { v, f };
}
const sub = (a: V3, b: V3): V3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const len = (a: V3) => Math.hypot(a[0], a[1], a[2]);
/** Winding number of p for the polygons (fan-triangulated): Σ solid angles / 4π (Van Oosterom &
 * Strackee), written here independently of the app. */
function winding(cage: { v: V3[]; f: number[][] }, p: V3): number {
  let w = 0;
  for (const poly of cage.f)
    for (let k = 1; k + 1 < poly.length; k++) {
      const [a, b, c] = [cage.v[poly[0]], cage.v[poly[k]], cage.v[poly[k + 1]]].map((q) => sub(q, p));
      const [la, lb, lc] = [len(a), len(b), len(c)];
      const det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
      const dot = (x: V3, y: V3) => x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
      w += 2 * Math.atan2(det, la * lb * lc + dot(a, b) * lc + dot(b, c) * la + dot(c, a) * lb);
    }
  return w / (4 * Math.PI);
}
/** The camera's target and distance from the viewer's `cagelab-camera 1 tx ty tz d …` text. */
async function camera(page: import('@playwright/test').Page): Promise<{ target: V3; distance: number }> {
  const t = (await page.evaluate(() => (window as any).__cagelab.cameraText())) as string;
  const n = t.split(/\s+/).slice(2).map(Number);
  return { target: [n[0], n[1], n[2]], distance: n[3] };
}
/** Pixels in the highlight's colours: red faces (sRGB ≈ 239, 40, 40) and magenta / amber dots. */
function highlightPixels(img: Image): number {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const [r, g, b] = [img.data[i], img.data[i + 1], img.data[i + 2]];
    if (r > 200 && g < 90 && (b < 90 || b > 180)) n++;
  }
  return n;
}

test('the beast sample cage shows INVALID with 626 mesh vertices outside', async ({ page }) => {
  test.setTimeout(180_000);
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-info')).toContainText('beast_cage', { timeout: 60_000 });
  await expect(page.locator('#cv-status')).toHaveText(/^(VALID|INVALID)$/, { timeout: 120_000 });
  await expect(page.locator('#cv-status')).toHaveText('INVALID');
  await expect(page.locator('#cv-outside')).toHaveText('626');
  await expect(page.locator('#cage-validity')).toHaveAttribute('data-state', 'invalid');
  const facts = await page.locator('#cage-validity').innerText();
  console.log(`[validity] beast cage: ${facts.replace(/\s+/g, ' ')}`);
});

test("the beast cage's offenders are drawn (red faces, dots) and a report line frames the first one", async ({ page }) => {
  test.setTimeout(180_000);
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cv-status')).toHaveText('INVALID', { timeout: 120_000 });
  await expect(page.locator('#cv-outside')).toHaveText('626');
  const box = page.locator('#cage-validity');
  const count = async (id: string) => Number(((await page.locator(id).textContent()) ?? '').replace(/,/g, ''));
  const [self, crossing, close] = [await count('#cv-self'), await count('#cv-crossing'), await count('#cv-close')];
  // What the viewer handed to the renderer: one red face per offending polygon, one dot per
  // offending mesh vertex (outside + too close).
  expect(crossing).toBeGreaterThan(0);
  if (self === 0) await expect(box).toHaveAttribute('data-red-faces', String(crossing));
  await expect(box).toHaveAttribute('data-dots', String(626 + close));
  // The highlight is on the screen: its colours appear with it and go without it (polled: the
  // frame that draws it may come a little after the attributes change).
  const shown = () => canvasImage(page).then(highlightPixels);
  await expect.poll(shown, { timeout: 15_000 }).toBeGreaterThan(50);
  const on = await shown();
  await page.uncheck('#cv-highlight');
  await expect(box).toHaveAttribute('data-red-faces', '0');
  await expect(box).toHaveAttribute('data-dots', '0');
  await expect.poll(shown, { timeout: 15_000 }).toBeLessThan(on - 50);
  const off = await shown();
  await page.check('#cv-highlight');
  await expect(box).toHaveAttribute('data-dots', String(626 + close));
  // Hiding the cage hides its problems too.
  await page.uncheck('#show-cage');
  await expect(box).toHaveAttribute('data-dots', '0');
  await page.check('#show-cage');
  await expect(box).toHaveAttribute('data-dots', String(626 + close));

  // The dots follow the posed character (the skin's coordinates): the whole cage moved right by
  // 0.3 takes their centroid with it; Reset pose brings it back.
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 60_000 });
  const magenta = (img: Image) => {
    let [n, x] = [0, 0];
    for (let i = 0; i < img.data.length; i += 4)
      if (img.data[i] > 200 && img.data[i + 1] < 90 && img.data[i + 2] > 180) [n, x] = [n + 1, x + ((i / 4) % img.width)];
    return { n, x: x / Math.max(n, 1) };
  };
  const restDots = magenta(await canvasImage(page));
  await page.locator('#canvas').focus();
  await page.keyboard.press('a');
  await page.fill('#nudge-x', '0.3');
  await page.click('#btn-nudge');
  const posedDots = magenta(await canvasImage(page));
  await page.click('#btn-reset-pose');
  await page.keyboard.press('a'); // select none again
  expect(restDots.n).toBeGreaterThan(50);
  expect(posedDots.x - restDots.x).toBeGreaterThan(20);
  expect(Math.abs(magenta(await canvasImage(page)).x - restDots.x)).toBeLessThan(2);

  // Click "Mesh vertices outside": the camera moves onto a mesh vertex that the test finds outside
  // the cage by its own winding number, closer than before.
  const mesh = readObj(join(SHARED, 'meshes', 'beast.obj'));
  const cage = readObj(join(SHARED, 'cages', 'beast_cage_poly.obj')) // the sample's cage, byte for byte;
  const before = await camera(page);
  await expect(page.locator('#cv-row-outside')).toHaveClass(/cv-go/);
  await page.click('#cv-row-outside');
  const after = await camera(page);
  const near = mesh.v.map((p, i) => [len(sub(p, after.target)), i]).sort((a, b) => a[0] - b[0])[0];
  expect(near[0]).toBeLessThan(1e-4);
  expect(Math.abs(winding(cage, mesh.v[near[1]]))).toBeLessThan(0.5);
  expect(len(sub(after.target, before.target))).toBeGreaterThan(1e-3);
  expect(after.distance).toBeLessThan(before.distance / 3);
  await expect(page.locator('#status-hint')).toContainText(`vertex ${near[1]}`);

  // Click "Faces touching the mesh": the camera centres on one of the cage's faces.
  await page.click('#cv-row-crossing');
  const onFace = await camera(page);
  const centre = (poly: number[]) =>
    [0, 1, 2].map((k) => (Math.min(...poly.map((i) => cage.v[i][k])) + Math.max(...poly.map((i) => cage.v[i][k]))) / 2) as V3;
  const nearest = Math.min(...cage.f.map((poly) => len(sub(centre(poly), onFace.target))));
  expect(nearest).toBeLessThan(1e-4);
  console.log(`[validity] beast highlight: ${crossing} red faces, ${626 + close} dots, ${on} vs ${off} highlight px; ` +
    `dots moved ${(posedDots.x - restDots.x).toFixed(1)} px with the pose; ` +
    `outside → vertex ${near[1]}, distance ${before.distance.toFixed(3)} → ${after.distance.toFixed(3)}`);
});

test('Auto cage loads a cage with its validity report; Cancel mid-way keeps the previous cage', async ({ page }) => {
  test.setTimeout(300_000);
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await page.locator('#cagegen-panel summary').click();
  await expect(page.locator('#btn-autocage')).toBeEnabled();
  const t0 = Date.now();
  await page.click('#btn-autocage');
  await expect(page.locator('#busy-text')).toContainText('Auto cage');
  await expect(page.locator('#cage-info')).toContainText('auto_cage', { timeout: 240_000 });
  const secs = (Date.now() - t0) / 1000;
  await expect(page.locator('#cagegen-auto')).toHaveText(/^(VALID|INVALID) \(/);
  await expect(page.locator('#cv-status')).toHaveText(/^(VALID|INVALID)$/, { timeout: 60_000 });
  // The panel's word and the Cage panel's independent report agree.
  const word = ((await page.locator('#cagegen-auto').textContent()) ?? '').split(' ')[0];
  await expect(page.locator('#cv-status')).toHaveText(word);
  const info = (await page.locator('#cage-info').textContent()) ?? '';
  console.log(`[auto-cage] dinopet: ${info}; ${await page.locator('#cagegen-auto').textContent()}; ` +
    `${secs.toFixed(1)} s; ${await page.locator('#cagegen-time').textContent()}; ` +
    `${(await page.locator('#cage-validity').innerText()).replace(/\s+/g, ' ')}`);
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 60_000 });
  // The highlight is the new report's: nothing for a VALID cage, its offenders for an INVALID one.
  const box = page.locator('#cage-validity');
  const drawn = Number(await box.getAttribute('data-red-faces')) + Number(await box.getAttribute('data-dots'));
  if (word === 'VALID') expect(drawn).toBe(0);
  else expect(drawn).toBeGreaterThan(0);

  // Cancel mid-way: the cage stays the one we have, with its report and highlight.
  await page.click('#btn-autocage');
  await expect(page.locator('#busy-text')).toContainText('Auto cage:', { timeout: 30_000 });
  await page.click('#btn-cancel');
  await page.waitForTimeout(1500);
  await expect(page.locator('#cage-info')).toHaveText(info);
  await expect(page.locator('#busy')).toBeHidden();
  await expect(page.locator('#cv-status')).toHaveText(word);
  expect(Number(await box.getAttribute('data-red-faces')) + Number(await box.getAttribute('data-dots'))).toBe(drawn);

  // Dinopet's Auto cage is VALID (core/cage/tests/pipeline.rs asserts it natively) and poses:
  // a right drag on its rightmost handle in deform mode changes the character.
  expect(word).toBe('VALID');
  const canvas = (await page.locator('#canvas').boundingBox())!;
  const h = await page.evaluate(() => {
    const v = (window as any).__cagelab.viewer;
    const c = document.getElementById('canvas') as HTMLCanvasElement;
    const n = (window as any).__cagelab.pose().length / 3;
    let best = { i: -1, x: -1, y: 0 };
    for (let i = 0; i < n; i++) {
      const p = v.handleScreen(i, c.clientWidth, c.clientHeight);
      if (p.length === 2 && p[0] > best.x) best = { i, x: p[0], y: p[1] };
    }
    return best;
  });
  expect(h.i).toBeGreaterThanOrEqual(0);
  await page.uncheck('#show-cage');
  const before = await canvasImage(page);
  await page.check('#show-cage');
  await page.locator('#canvas').focus();
  await page.keyboard.press('s');
  await page.mouse.click(canvas.x + h.x, canvas.y + h.y);
  await expect(page.locator('#cage-selected')).toHaveText('1');
  await page.keyboard.press('d');
  await page.mouse.move(canvas.x + h.x, canvas.y + h.y);
  await page.mouse.down({ button: 'right' });
  await page.mouse.move(canvas.x + h.x + 40, canvas.y + h.y - 60, { steps: 6 });
  await page.mouse.up({ button: 'right' });
  await page.uncheck('#show-cage');
  const after = await canvasImage(page);
  const changed = diffFraction(before, after);
  console.log(`[auto-cage] dinopet posed on its Auto cage: ${(changed * 100).toFixed(2)} % of the character's pixels changed`);
  expect(changed).toBeGreaterThan(0.001);
});

test('Cage generation offers Suggest without bending nodes; a generated cage is one undo / redo step', async ({ page }) => {
  test.setTimeout(300_000);
  await dinopetForCageGen(page);
  await expect(page.locator('#btn-cagegen-suggest')).toBeHidden();
  await page.click('#btn-skel-clear');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await expect(page.locator('#btn-cagegen-suggest')).toBeVisible();
  await page.click('#btn-cagegen-suggest');
  await expect.poll(async () => Number(await page.locator('#skel-bending').textContent())).toBeGreaterThan(0);
  await expect(page.locator('#btn-cagegen-suggest')).toBeHidden();

  await page.fill('#cagegen-sides', '4');
  await page.click('#btn-cagegen');
  await expect(page.locator('#cage-info')).toContainText('base_complex', { timeout: 120_000 });
  const v4 = await cageVertices(page);
  await page.fill('#cagegen-sides', '6');
  await page.click('#btn-cagegen');
  await expect.poll(() => cageVertices(page), { timeout: 120_000 }).not.toBe(v4);
  const v6 = await cageVertices(page);
  expect(v6 * 4).toBe(v4 * 6);
  // Undo (no pose edit to undo): the n = 4 cage is back, with its own validity report.
  await page.click('#mode-camera');
  await page.click('#btn-undo');
  await expect.poll(() => cageVertices(page), { timeout: 60_000 }).toBe(v4);
  await expect(page.locator('#cv-status')).toHaveText(/^(VALID|INVALID)$/, { timeout: 60_000 });
  // Redo (the app's one history kept the generated cage for it): the n = 6 cage again; Undo: n = 4.
  await page.click('#btn-redo');
  await expect.poll(() => cageVertices(page), { timeout: 60_000 }).toBe(v6);
  await page.click('#btn-undo');
  await expect.poll(() => cageVertices(page), { timeout: 60_000 }).toBe(v4);
  console.log(`[cage-gen undo] ${v6} → undo → ${v4} → redo → ${v6} → undo → ${v4} vertices`);
});
