// The Skeleton edit tool (issue 6 "Bending nodes", "Editing and display"): bending nodes added by
// a click on a curve, slid by a drag, removed by a click, undo / redo; a node dragged outside the
// character is flagged; a deleted branch takes its leaf with it.
import { expect, test, type Page } from '@playwright/test';
import { canvasImage, openApp, pickSample, settle, type Image } from './helpers';

type Pt = [number, number];

/** Pixels that are clearly magenta (bending nodes). */
function magenta(img: Image): number {
  let n = 0;
  for (let i = 0; i < img.data.length; i += 4) {
    const [r, g, b] = [img.data[i], img.data[i + 1], img.data[i + 2]];
    if (r > 150 && b > 130 && g < 100 && Math.abs(r - b) < 90) n++;
  }
  return n;
}

async function canvasBox(page: Page): Promise<{ x: number; y: number; w: number; h: number }> {
  const b = (await page.locator('#canvas').boundingBox())!;
  return { x: b.x, y: b.y, w: b.width, h: b.height };
}

/** Evaluate with the skeleton hooks (app/skeleton.ts: screen positions with the app's camera), the state and the canvas size. */
async function view<T, A>(page: Page, f: (a: { v: any; w: number; h: number; s: any; arg: A }) => T, arg: A): Promise<T> {
  return page.evaluate(
    ({ src, arg }) => {
      const c = (window as any).__cagelab;
      const canvas = document.getElementById('canvas')!;
      // eslint-disable-next-line no-new-func
      const fn = new Function('a', `return (${src})(a)`);
      return fn({ v: c.skel, w: canvas.clientWidth, h: canvas.clientHeight, s: c.state, arg });
    },
    { src: f.toString(), arg },
  ) as Promise<T>;
}

async function bendingCount(page: Page): Promise<number> {
  return Number(await page.locator('#skel-bending').textContent());
}

async function leaves(page: Page): Promise<number> {
  return Number((await page.locator('#skel-info').textContent())!.match(/(\d+) leaves/)![1]);
}

test('skeleton tool: bending nodes by click and drag, undo/redo, outside flag, branch delete', async ({ page }) => {
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await page.locator('#skeleton-panel summary').click();
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText(/automatic: [\d,]+ nodes, \d+ leaves/, { timeout: 60_000 });
  // The app state carries (branch, t) for every bending node.
  const params = await view(page, ({ s }) => Array.from(s.skeleton.parsed.bendingParams as Float64Array), null);
  expect(params.length).toBe((await bendingCount(page)) * 2);

  await page.keyboard.press('k');
  await expect(page.locator('#mode-skeleton')).toHaveClass(/on/);
  await page.click('#btn-skel-clear');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await page.locator('#skel-submode').blur();
  const box = await canvasBox(page);

  // The branch that is longest on screen, and its middle.
  const br = await view(page, ({ v, w, h }) => {
    let best = { b: -1, len: 0 };
    for (let b = 0; b < v.skelBranchCount(); b++) {
      let len = 0;
      let prev: number[] | null = null;
      for (let k = 0; k <= 20; k++) {
        const p = v.skelBranchScreen(b, k / 20, w, h);
        if (prev && p.length === 2) len += Math.hypot(p[0] - prev[0], p[1] - prev[1]);
        prev = p;
      }
      if (len > best.len) best = { b, len };
    }
    return best;
  }, null);
  expect(br.len).toBeGreaterThan(60);
  const at = async (t: number): Promise<Pt> => {
    const p = await view(page, ({ v, w, h, arg }) => Array.from(v.skelBranchScreen(arg.b, arg.t, w, h) as number[]), { b: br.b, t });
    return [p[0], p[1]];
  };

  // Click on the curve (3 px off it): one bending node, drawn magenta.
  const before = magenta(await canvasImage(page));
  const mid = await at(0.5);
  await page.mouse.click(box.x + mid[0], box.y + mid[1] + 3);
  await expect(page.locator('#skel-bending')).toHaveText('1');
  const added = magenta(await canvasImage(page));
  expect(added - before).toBeGreaterThan(15);
  const [b0, t0] = await view(page, ({ s }) => Array.from(s.skeleton.parsed.bendingParams as Float64Array), null);
  expect(b0).toBe(br.b);
  expect(t0).toBeGreaterThan(0.4);
  expect(t0).toBeLessThan(0.6);

  // Drag it toward t = 0.8, 5 px off the curve: it slides along its branch.
  const p0 = await view(page, ({ v, w, h }) => Array.from(v.skelBendingScreen(0, w, h) as number[]), null);
  const goal = await at(0.8);
  await page.mouse.move(box.x + p0[0], box.y + p0[1]);
  await page.mouse.down();
  for (let k = 1; k <= 8; k++) {
    const f = k / 8;
    await page.mouse.move(box.x + p0[0] + (goal[0] - p0[0]) * f + 5, box.y + p0[1] + (goal[1] - p0[1]) * f);
  }
  await page.mouse.up();
  const [b1, t1] = await view(page, ({ s }) => Array.from(s.skeleton.parsed.bendingParams as Float64Array), null);
  expect(b1).toBe(br.b);
  expect(Math.abs(t1 - 0.8)).toBeLessThan(0.08);
  const p1 = await view(page, ({ v, w, h }) => Array.from(v.skelBendingScreen(0, w, h) as number[]), null);
  expect(Math.hypot(p1[0] - p0[0], p1[1] - p0[1])).toBeGreaterThan(10);
  const onCurve = await at(t1);
  expect(Math.hypot(p1[0] - onCurve[0], p1[1] - onCurve[1])).toBeLessThan(1.5);
  await expect(page.locator('#skel-bending')).toHaveText('1');

  // Click it: removed. Undo brings it back, redo removes it; the toolbar Undo too.
  await page.mouse.click(box.x + p1[0], box.y + p1[1]);
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await page.keyboard.press('Control+z');
  await expect(page.locator('#skel-bending')).toHaveText('1');
  await page.keyboard.press('Control+Shift+z');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await page.click('#btn-undo');
  await expect(page.locator('#skel-bending')).toHaveText('1');
  const text = await view(page, ({ v }) => v.skelBendingText() as string, null);
  expect(text.trim().split('\n')).toHaveLength(1);
  expect(text.trim().split(/\s+/).map(Number)[0]).toBe(br.b);

  // Pick cost (hover = one pick + redraw of the highlight).
  const pickMs = await view(page, ({ v, w, h, arg }) => {
    const t = performance.now();
    for (let i = 0; i < 50; i++) v.skelHover(arg[0] + (i % 7), arg[1], w, h);
    return (performance.now() - t) / 50;
  }, mid);
  console.log(`skeleton pick (hover): ${pickMs.toFixed(2)} ms`);

  // Drag the leaf farthest from the centre 150 px further out: flagged outside.
  const leaf = await view(page, ({ v, w, h, s }) => {
    const val = s.skeleton.parsed.valences as Uint32Array;
    let best = { i: -1, d: 0, x: 0, y: 0 };
    for (let i = 0; i < val.length; i++) {
      if (val[i] !== 1) continue;
      const p = v.skelNodeScreen(i, w, h);
      const d = Math.hypot(p[0] - w / 2, p[1] - h / 2);
      if (d > best.d) best = { i, d, x: p[0], y: p[1] };
    }
    return best;
  }, null);
  expect(leaf.i).toBeGreaterThanOrEqual(0);
  await expect(page.locator('#skel-outside')).toHaveText('0');
  const dir: Pt = [(leaf.x - box.w / 2) / leaf.d, (leaf.y - box.h / 2) / leaf.d];
  await page.mouse.move(box.x + leaf.x, box.y + leaf.y);
  await page.mouse.down();
  for (let k = 1; k <= 6; k++) await page.mouse.move(box.x + leaf.x + dir[0] * 25 * k, box.y + leaf.y + dir[1] * 25 * k);
  await page.mouse.up();
  await expect(page.locator('#skel-outside')).toHaveText('1');
  const moved = await view(page, ({ s, arg }) => s.skeleton.parsed.outsideNodes[0] === arg, leaf.i);
  expect(moved).toBe(true);
  await page.keyboard.press('Control+z');
  await expect(page.locator('#skel-outside')).toHaveText('0');

  // Alt+click the middle of a leaf branch selects it; X deletes it: one leaf fewer.
  const n0 = await leaves(page);
  const lb = await view(page, ({ v, w, h, s }) => {
    const val = s.skeleton.parsed.valences as Uint32Array;
    for (let b = 0; b < v.skelBranchCount(); b++) {
      const nodes = v.skelBranchNodes(b) as Uint32Array;
      const ends = [nodes[0], nodes[nodes.length - 1]];
      if (!ends.some((e) => val[e] === 1) || ends.every((e) => val[e] === 1)) continue;
      const a = v.skelBranchScreen(b, 0, w, h);
      const z = v.skelBranchScreen(b, 1, w, h);
      if (Math.hypot(a[0] - z[0], a[1] - z[1]) < 40) continue;
      const m = v.skelBranchScreen(b, 0.5, w, h);
      return { b, x: m[0], y: m[1] };
    }
    return null;
  }, null);
  expect(lb).not.toBeNull();
  await page.keyboard.down('Alt');
  await page.mouse.click(box.x + lb!.x, box.y + lb!.y);
  await page.keyboard.up('Alt');
  await expect(page.locator('#skel-selection')).toHaveText(`branch ${lb!.b}`);
  await page.keyboard.press('x');
  await expect(page.locator('#skel-info')).toContainText(`${n0 - 1} leaves`);
  await page.keyboard.press('Control+z');
  await expect(page.locator('#skel-info')).toContainText(`${n0} leaves`);

  // The Nodes sub-mode draws every node; Esc goes back to the camera.
  const img1 = await canvasImage(page);
  await page.keyboard.press('2');
  await expect(page.locator('#skel-submode')).toHaveValue('nodes');
  await settle(page);
  const img2 = await canvasImage(page);
  let diff = 0;
  for (let i = 0; i < img1.data.length; i += 4) if (Math.abs(img1.data[i] - img2.data[i]) + Math.abs(img1.data[i + 1] - img2.data[i + 1]) > 30) diff++;
  expect(diff).toBeGreaterThan(50);
  await page.keyboard.press('Escape');
  await expect(page.locator('#mode-camera')).toHaveClass(/on/);
});

test('suggest bending nodes is one undoable step and the saved files reflect edits', async ({ page }) => {
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await page.locator('#skeleton-panel summary').click();
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText(/automatic: [\d,]+ nodes/, { timeout: 60_000 });
  await page.click('#mode-skeleton');
  await page.click('#btn-skel-clear');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await page.fill('#skel-threshold', '0.1');
  await page.click('#btn-skel-suggest');
  const k = await bendingCount(page);
  expect(k).toBeGreaterThan(0);
  await page.keyboard.press('Control+z');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await page.keyboard.press('Control+Shift+z');
  await expect(page.locator('#skel-bending')).toHaveText(String(k));
  // Ctrl+click on a curve inserts a node (selected); X dissolves it again.
  await page.click('#btn-skel-clear');
  const nodes = () => view(page, ({ s }) => s.skeleton.parsed.nodes.length / 3, null);
  const n0 = await nodes();
  const box = await canvasBox(page);
  const m = await view(page, ({ v, w, h }) => {
    let best = { len: 0, p: [0, 0] };
    for (let b = 0; b < v.skelBranchCount(); b++) {
      const a = v.skelBranchScreen(b, 0, w, h);
      const z = v.skelBranchScreen(b, 1, w, h);
      const len = Math.hypot(a[0] - z[0], a[1] - z[1]);
      if (len > best.len) best = { len, p: Array.from(v.skelBranchScreen(b, 0.5, w, h) as number[]) };
    }
    return best.p;
  }, null);
  await page.keyboard.down('Control');
  await page.mouse.click(box.x + m[0], box.y + m[1]);
  await page.keyboard.up('Control');
  await expect.poll(nodes).toBe(n0 + 1);
  await expect(page.locator('#skel-selection')).toHaveText(`node ${n0}`);
  await page.keyboard.press('x');
  await expect.poll(nodes).toBe(n0);
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await page.keyboard.press('Control+z');
  await expect(page.locator('#skel-bending')).toHaveText(String(k));
  // Save bending nodes: `branch_id t x y z`, one per node.
  const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#btn-skel-save-bending')]);
  const lines = (await (await import('node:fs/promises')).readFile((await dl.path())!, 'utf8')).trim().split('\n');
  expect(lines).toHaveLength(k);
  for (const l of lines) expect(l.split(/\s+/)).toHaveLength(5);
  // Save skeleton (.tgf): as many node lines as the state's nodes.
  await page.selectOption('#skel-format', 'tgf');
  const [dl2] = await Promise.all([page.waitForEvent('download'), page.click('#btn-skel-save')]);
  const tgf = await (await import('node:fs/promises')).readFile((await dl2.path())!, 'utf8');
  const nNodes = await view(page, ({ s }) => s.skeleton.parsed.nodes.length / 3, null);
  expect(tgf.split('#')[0].trim().split('\n')).toHaveLength(nNodes);
});
