// Cage generation preview (issue 11 "Shows the sections as polygons on the model while you
// adjust"; "Moving or adding a bending node in the Skeleton tool updates the preview of its
// sections"): with the panel open the sections of the current settings are drawn through the
// character before Generate; Sides changes their polygon; dragging a bending node redraws them
// before the release; a burst of changes sends few requests and ends on the last setting;
// Generate's progress names its stages.
import { expect, test, type Page } from '@playwright/test';
import { canvasImage, dinopetForCageGen, type Image } from './helpers';

/** Pixels that are clearly the preview's cyan (leaf and middle sections). */
function cyan(img: Image): number {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const [r, g, b] = [img.data[i], img.data[i + 1], img.data[i + 2]];
    if (r < 90 && g > 160 && b > 170) n++;
  }
  return n;
}

const pv = (page: Page) =>
  page.evaluate(() => {
    const c = (window as any).__cagelab;
    const p = c.app.cagePreview;
    return { ui: p.uiMs as number, sent: p.sent as number, drawn: p.drawn as number, last: p.last ? Array.from(p.last as Float64Array) : null, count: c.viewer.sectionPreviewCount() as number };
  });

test('section preview: drawn before Generate, follows Sides, live while a bending node is dragged', async ({ page }) => {
  await dinopetForCageGen(page);
  // long tasks on the UI thread while previews run (printed, not asserted: timings are noisy)
  await page.evaluate(() => {
    (window as any).__longest = 0;
    new PerformanceObserver((l) => {
      for (const e of l.getEntries()) (window as any).__longest = Math.max((window as any).__longest, e.duration);
    }).observe({ type: 'longtask', buffered: false });
  });
  if (Number(await page.locator('#skel-bending').textContent()) === 0) await page.click('#btn-skel-suggest');
  await expect(page.locator('#cagegen-preview')).toContainText('sections (4-gons)', { timeout: 120_000 });
  const a = await pv(page);
  const sections4 = Number((await page.locator('#cagegen-preview').textContent())!.match(/(\d+) sections/)![1]);
  expect(sections4).toBeGreaterThan(5);
  expect(a.count).toBe(sections4);
  expect(a.last!.length).toBe(sections4 * 4 * 3);
  console.log(`[cage-preview] n=4: ${await page.locator('#cagegen-preview').textContent()}`);
  // nothing generated yet: the cage is not the base complex
  await expect(page.locator('#cage-info')).not.toContainText('base_complex');
  // drawn: turning the preview off removes the cyan lines
  const on = cyan(await canvasImage(page));
  await page.uncheck('#cagegen-preview-on');
  await expect.poll(async () => (await pv(page)).count).toBe(0);
  const off = cyan(await canvasImage(page));
  console.log(`[cage-preview] cyan pixels: ${on} with the preview, ${off} without`);
  expect(on - off).toBeGreaterThan(50);
  await page.check('#cagegen-preview-on');
  await expect.poll(async () => (await pv(page)).count).toBe(sections4);
  // from here on the field is cached: the longest UI-thread task is measured over the edits below
  await page.evaluate(() => ((window as any).__longest = 0));

  // Sides 6: the same sections as hexagons
  await page.fill('#cagegen-sides', '6');
  await expect(page.locator('#cagegen-preview')).toContainText('(6-gons)', { timeout: 30_000 });
  const b = await pv(page);
  expect(b.last!.length).toBe(b.count * 6 * 3);

  // A burst of changes: the debounce and the one-in-flight rule send few requests, the last wins.
  const sent0 = (await pv(page)).sent;
  for (const n of [5, 7, 8, 3, 9, 4, 10, 5]) await page.fill('#cagegen-sides', String(n));
  await expect(page.locator('#cagegen-preview')).toContainText('(5-gons)', { timeout: 30_000 });
  await page.waitForTimeout(500);
  const c = await pv(page);
  console.log(`[cage-preview] 8 changes → ${c.sent - sent0} requests`);
  expect(c.sent - sent0).toBeLessThanOrEqual(3);
  expect(c.last!.length).toBe(c.count * 5 * 3);

  // Drag bending node 0 along its branch in the Skeleton tool: the preview is redrawn before the release.
  await page.click('#mode-skeleton');
  await expect(page.locator('#mode-skeleton')).toHaveClass(/on/);
  await page.locator('#skel-submode').selectOption('bending');
  await page.locator('#skel-submode').blur();
  const box = (await page.locator('#canvas').boundingBox())!;
  const screen = await page.evaluate(() => {
    const c = (window as any).__cagelab;
    const canvas = document.getElementById('canvas')!;
    const [w, h] = [canvas.clientWidth, canvas.clientHeight];
    const bp = c.state.skeleton.parsed.bendingParams as Float64Array;
    const v = c.skel;
    return { p0: Array.from(v.skelBendingScreen(0, w, h) as number[]), a: Array.from(v.skelBranchScreen(bp[0], Math.min(0.95, bp[1] + 0.25), w, h) as number[]), t0: bp[1] };
  });
  expect(screen.p0.length).toBe(2);
  const before = await pv(page);
  await page.mouse.move(box.x + screen.p0[0], box.y + screen.p0[1]);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) {
    const f = k / 10;
    await page.mouse.move(box.x + screen.p0[0] + (screen.a[0] - screen.p0[0]) * f, box.y + screen.p0[1] + (screen.a[1] - screen.p0[1]) * f);
    await page.waitForTimeout(40);
  }
  // still pressed: a preview of the dragged node was drawn, with other sections than before
  await expect.poll(async () => (await pv(page)).drawn, { timeout: 20_000 }).toBeGreaterThan(before.drawn);
  await expect.poll(async () => JSON.stringify((await pv(page)).last) !== JSON.stringify(before.last), { timeout: 20_000 }).toBe(true);
  const t0Committed = await page.evaluate(() => (window as any).__cagelab.state.skeleton.parsed.bendingParams[1]);
  expect(t0Committed).toBe(screen.t0);
  await page.mouse.up();
  const t1 = await page.evaluate(() => (window as any).__cagelab.state.skeleton.parsed.bendingParams[1]);
  expect(t1).not.toBe(screen.t0);
  console.log(`[cage-preview] dragged bending node 0: t ${screen.t0.toFixed(3)} → ${t1.toFixed(3)}; ${await page.locator('#cagegen-preview').textContent()}`);
  console.log(
    `[cage-preview] UI thread: longest preview request (inputs + drawing) ${(await pv(page)).ui.toFixed(1)} ms; ` +
      `longest task over the Sides changes and the drag, software-GL frames included: ${await page.evaluate(() => (window as any).__longest)} ms`,
  );

  // Generate uses the previewed settings (5 sides); its progress bar names each stage
  await page.evaluate(() => {
    const seen: string[] = ((window as any).__stages = []);
    const el = document.getElementById('busy-text')!;
    new MutationObserver(() => seen.push(el.textContent ?? '')).observe(el, { childList: true, characterData: true, subtree: true });
  });
  await page.click('#btn-cagegen');
  await expect(page.locator('#cage-info')).toContainText('base_complex', { timeout: 120_000 });
  await expect(page.locator('#cagegen-counts')).toContainText('vertices');
  await expect.poll(async () => {
    const control = Number(await page.locator('#cagegen-control').textContent());
    const m = (await page.locator('#cagegen-counts').textContent())!.match(/(\d+) vertices/);
    return m ? Number(m[1]) - 5 * control : -1;
  }).toBe(0);
  const stages = (await page.evaluate(() => (window as any).__stages)) as string[];
  console.log(`[cage-preview] Generate progress: ${[...new Set(stages)].join(' | ')}`);
  for (const st of ['control nodes', 'sections', 'tubes', 'branch joints', 'assemble']) {
    expect(stages.some((t) => t.includes(`Generating cage: ${st}…`)), st).toBe(true);
  }
});

test('skeleton source: the automatic skeleton as computed, beside the current edited one', async ({ page }) => {
  await dinopetForCageGen(page);
  await expect(page.locator('#cagegen-preview')).toContainText('sections (4-gons)', { timeout: 120_000 });
  const count = async () => Number((await page.locator('#cagegen-preview').textContent())!.match(/(\d+) sections/)?.[1] ?? -1);
  const nAuto = await count();
  expect(Number(await page.locator('#skel-bending').textContent())).toBeGreaterThan(0);
  await expect(page.locator('#cagegen-source option[value="automatic"]')).toBeEnabled();
  await expect(page.locator('#cagegen-source option[value="rig"]')).toBeDisabled();
  // Edit the current skeleton: no bending nodes left, fewer sections
  await page.click('#btn-skel-clear');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await expect.poll(count, { timeout: 30_000 }).toBeLessThan(nAuto);
  const nEdited = await count();
  // The automatic skeleton as computed still has its bending nodes
  await page.selectOption('#cagegen-source', 'automatic');
  await expect.poll(count, { timeout: 30_000 }).toBe(nAuto);
  await page.click('#btn-cagegen');
  await expect(page.locator('#cage-info')).toContainText('base_complex', { timeout: 120_000 });
  await expect(page.locator('#cagegen-control')).toHaveText(String(nAuto));
  console.log(`[cage-preview] source: automatic ${nAuto} sections, current (bending nodes cleared) ${nEdited}`);
});
