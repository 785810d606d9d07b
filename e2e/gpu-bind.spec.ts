// The GPU bind (WebGPU compute, f32; flagged near-cage rows redone on the CPU pool) against the CPU
// pool's f64 bind, entry by entry, for MVC and Green on the shared cages of data/, with Bind on →
// GPU. On WebGL2 (no WebGPU adapter) the app says it bound in the CPU pool; with Bind on → Auto a
// software adapter (SwiftShader here) binds in the pool too. Figures are printed, never asserted.
import { expect, test, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { cancelGreenBind, dismiss, openApp, SHARED } from './helpers';

/** Load a character and a cage from data/ through the app's loaders (MVC binds on load). */
async function loadPair(page: Page, mesh: string, cage: string, vertices: string): Promise<void> {
  const m = readFileSync(join(SHARED, 'meshes', mesh), 'latin1');
  const c = readFileSync(join(SHARED, 'cages', cage), 'latin1');
  await page.evaluate(
    async ({ mesh, m, cage, c }) => {
      const app = (window as any).__cagelab;
      await app.loadBytes(mesh, new TextEncoder().encode(m).buffer);
      await app.loadCageBytes(cage, new TextEncoder().encode(c).buffer);
    },
    { mesh, m, cage, c },
  );
  await expect(page.locator('#info-vertices')).toHaveText(vertices);
}

type Compare = { path: string; max: number; worstRow: number; worstCol: number; rows: number; cols: number; cpuRows: number; ms: number; gpuMs: number; dispatches: number; perDispatch: number; cpuMs: number; sampled: number; sampleMax: number };

/** The bound weights of `kind` (GPU or pool, as the app chose) against a fresh CPU-pool bind:
 *  max |difference| over every entry, and over 200 sample rows spread over the character. */
function compare(page: Page, kind: string): Promise<Compare> {
  return page.evaluate(async (kind) => {
    const app = (window as any).__cagelab;
    const s = app.state;
    const got = s.weights[kind];
    const t0 = performance.now();
    const cpu = await app.pool.bind({ points: s.model.points, cage: s.cage.parsed, kind });
    const cpuMs = performance.now() - t0;
    const { rows, cols } = cpu;
    let max = 0;
    let worst = 0;
    for (let i = 0; i < cpu.weights.length; i++) {
      const d = Math.abs(got.weights[i] - cpu.weights[i]);
      if (!(d <= max)) {
        max = d;
        worst = i;
      }
    }
    let sampleMax = 0;
    let sampled = 0;
    for (let r = 0; r < rows; r += Math.floor(rows / 200)) {
      sampled++;
      for (let c = 0; c < cols; c++) sampleMax = Math.max(sampleMax, Math.abs(got.weights[c * rows + r] - cpu.weights[c * rows + r]));
    }
    const b = got.bind ?? {};
    return {
      path: b.path ?? '',
      max,
      worstRow: worst % rows,
      worstCol: Math.floor(worst / rows),
      rows,
      cols: got.cols,
      cpuRows: b.cpuRows ?? 0,
      ms: b.ms ?? 0,
      gpuMs: b.gpuMs ?? 0,
      dispatches: b.dispatches ?? 0,
      perDispatch: b.rowsPerDispatch ?? 0,
      cpuMs,
      sampled,
      sampleMax,
    };
  }, kind);
}

async function bindKind(page: Page, kind: string): Promise<void> {
  if ((await page.locator('#coords').inputValue()) !== kind) await page.selectOption('#coords', kind);
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', kind, { timeout: 120_000 });
}

for (const [mesh, cage, vertices] of [
  ['beast.obj', 'beast_cage.obj', '28,388'],
  ['ogre.obj', 'ogre_cage.obj', '26,155'],
] as const) {
  test(`GPU bind of ${mesh} in ${cage} equals the CPU pool's within 1e-4 (MVC, Green)`, async ({ page }, info) => {
    test.setTimeout(300_000);
    await openApp(page);
    const gpu = info.project.name === 'webgpu';
    await page.selectOption('#bind-device', 'gpu');
    await loadPair(page, mesh, cage, vertices);
    for (const kind of ['mvc', 'green']) {
      await bindKind(page, kind);
      await dismiss(page);
      const panel = page.locator('#cage-panel');
      await expect(panel).toHaveAttribute('data-bind-path', gpu ? 'gpu' : 'cpu');
      await expect(page.locator('#cage-bind-path')).toContainText(gpu ? 'GPU (' : 'CPU pool');
      const r = await compare(page, kind);
      console.log(
        `[gpu-bind ${info.project.name}] ${mesh}/${cage} ${kind}: ${r.path} bind ${r.ms.toFixed(0)} ms ` +
          `(GPU part ${r.gpuMs.toFixed(0)} ms, ${r.dispatches} dispatches × ${r.perDispatch} points × faces of the cage; ` +
          `${r.cpuRows} of ${r.rows} rows redone on the CPU); CPU pool ${r.cpuMs.toFixed(0)} ms; ` +
          `max |GPU − CPU| ${r.max.toExponential(2)} (row ${r.worstRow}, column ${r.worstCol} of ${r.cols}), ` +
          `${r.sampled} sample rows ${r.sampleMax.toExponential(2)}`,
      );
      expect(r.path).toBe(gpu ? 'gpu' : 'cpu');
      expect(r.max).toBeLessThanOrEqual(1e-4);
      expect(r.sampleMax).toBeLessThanOrEqual(1e-4);
      if (gpu) {
        // Most rows come from the GPU; the CPU only redoes the flagged ones.
        expect(r.cpuRows).toBeLessThan(r.rows * 0.25);
        expect(r.dispatches).toBeGreaterThan(0);
      }
    }
    // Auto: SwiftShader is a software adapter, so the pool binds (and says why).
    await page.selectOption('#bind-device', 'auto');
    await page.evaluate(() => ((window as any).__prevWeights = (window as any).__cagelab.state.weights.green));
    await page.click('#btn-bind');
    await page.waitForFunction(() => {
      const w = (window as any).__cagelab.state.weights.green;
      return w && w !== (window as any).__prevWeights;
    }, null, { timeout: 120_000 });
    await expect(page.locator('#cage-panel')).toHaveAttribute('data-bind-path', 'cpu');
    const text = (await page.locator('#cage-bind-path').textContent()) ?? '';
    console.log(`[gpu-bind ${info.project.name}] Auto: ${text}`);
    if (gpu) expect(text).toMatch(/software/);
  });
}

/** Points on and near the cage: at every face's centroid, first-edge midpoint and first corner,
 *  offset along the face normal by 0 and ±1e-2, ±1e-4, ±1e-6 of the cage's diagonal. As an OBJ whose
 *  faces are consecutive triples (only the vertices matter for binding). */
function nearCagePoints(cageObj: string): { obj: string; count: number } {
  const v: number[][] = [];
  const f: number[][] = [];
  for (const line of cageObj.split('\n')) {
    const t = line.trim().split(/\s+/);
    if (t[0] === 'v') v.push(t.slice(1, 4).map(Number));
    if (t[0] === 'f') f.push(t.slice(1).map((s) => Number(s.split('/')[0]) - 1));
  }
  const lo = [0, 1, 2].map((k) => Math.min(...v.map((p) => p[k])));
  const hi = [0, 1, 2].map((k) => Math.max(...v.map((p) => p[k])));
  const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const out: number[][] = [];
  for (const face of f) {
    const [a, b, c] = [face[0], face[1], face[2]].map((i) => v[i]);
    const e1 = [0, 1, 2].map((k) => b[k] - a[k]);
    const e2 = [0, 1, 2].map((k) => c[k] - a[k]);
    const n = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
    const ln = Math.hypot(n[0], n[1], n[2]);
    const centroid = [0, 1, 2].map((k) => (a[k] + b[k] + c[k]) / 3);
    const mid = [0, 1, 2].map((k) => (a[k] + b[k]) / 2);
    for (const base of [centroid, mid, a])
      for (const d of [0, 1e-2, -1e-2, 1e-4, -1e-4, 1e-6, -1e-6]) out.push([0, 1, 2].map((k) => base[k] + (n[k] / ln) * d * diag));
  }
  while (out.length % 3) out.push(out[0]);
  const lines = out.map((p) => `v ${p[0]} ${p[1]} ${p[2]}`);
  for (let i = 0; i < out.length; i += 3) lines.push(`f ${i + 1} ${i + 2} ${i + 3}`);
  return { obj: lines.join('\n') + '\n', count: out.length };
}

test('GPU bind of points on and near the cage (faces, edges, vertices) equals the CPU pool within 1e-4', async ({ page }, info) => {
  test.setTimeout(300_000);
  await openApp(page);
  const gpu = info.project.name === 'webgpu';
  await page.selectOption('#bind-device', 'gpu');
  const cageObj = readFileSync(join(SHARED, 'cages', 'beast_cage.obj'), 'latin1');
  const { obj, count } = nearCagePoints(cageObj);
  await page.evaluate(
    async ({ obj, cageObj }) => {
      const app = (window as any).__cagelab;
      await app.loadBytes('near-cage.obj', new TextEncoder().encode(obj).buffer);
      await app.loadCageBytes('beast_cage.obj', new TextEncoder().encode(cageObj).buffer);
    },
    { obj, cageObj },
  );
  await expect(page.locator('#info-vertices')).toHaveText(count.toLocaleString('en-US'));
  for (const kind of ['mvc', 'green']) {
    await bindKind(page, kind);
    await dismiss(page);
    await expect(page.locator('#cage-panel')).toHaveAttribute('data-bind-path', gpu ? 'gpu' : 'cpu');
    const r = await compare(page, kind);
    console.log(
      `[gpu-bind ${info.project.name}] ${count} points on/near beast_cage ${kind}: ${r.cpuRows} rows redone on the CPU, ` +
        `max |GPU − CPU| ${r.max.toExponential(2)} (row ${r.worstRow}, column ${r.worstCol})`,
    );
    expect(r.max).toBeLessThanOrEqual(1e-4);
    // The points at 1e-2·diag and farther are mostly the GPU's; those on the cage, the CPU's.
    if (gpu) expect(r.cpuRows).toBeGreaterThan(count / 7);
  }
});

test('cancelling a GPU Green bind keeps MVC; binding again works on the GPU', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgpu', 'needs a WebGPU adapter');
  test.setTimeout(180_000);
  await openApp(page);
  await page.selectOption('#bind-device', 'gpu');
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bind-path', 'gpu');
  await dismiss(page);
  // Green on SwiftShader takes seconds: cancel it while the GPU works.
  await cancelGreenBind(page);
  await page.click('#btn-bind');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'green', { timeout: 120_000 });
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bind-path', 'gpu');
  await expect(page.locator('#status-hint')).toContainText('Green coordinates bound: GPU');
});
