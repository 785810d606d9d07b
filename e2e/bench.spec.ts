// Performance figures (printed, never asserted): parse + upload of a 200k-face OBJ, and frame
// times on SwiftShader for the 52k-face armadillo. Correctness of what is measured is asserted.
import { expect, test } from '@playwright/test';
import { openApp, pickSample } from './helpers';

test('bench: 200k-face OBJ parse + upload, frame time at 52k faces', async ({ page }, info) => {
  await openApp(page);
  const r = await page.evaluate(async () => {
    // A 317×317 grid of quads folded into a closed-ish sheet: 2·316² = 199,712 triangles.
    const n = 317;
    const lines: string[] = [];
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        const u = (i / (n - 1)) * Math.PI * 2;
        const v = (j / (n - 1)) * Math.PI;
        lines.push(`v ${Math.cos(u) * Math.sin(v)} ${Math.cos(v)} ${Math.sin(u) * Math.sin(v)}`);
      }
    for (let j = 0; j < n - 1; j++)
      for (let i = 0; i < n - 1; i++) {
        const a = j * n + i + 1;
        lines.push(`f ${a} ${a + 1} ${a + n + 1}`, `f ${a} ${a + n + 1} ${a + n}`);
      }
    const bytes = new TextEncoder().encode(lines.join('\n')).buffer;
    const app = (window as any).__cagelab;
    const mb = bytes.byteLength / 1e6; // read before the buffer is transferred to the worker
    const t0 = performance.now();
    await app.loadBytes('grid200k.obj', bytes);
    const ms = performance.now() - t0;
    return { ms, faces: app.state.model?.info.faces, mb };
  });
  expect(r.faces).toBe(2 * 316 * 316);
  console.log(`[bench ${info.project.name}] parse+upload ${r.faces} faces (${r.mb.toFixed(1)} MB OBJ): ${r.ms.toFixed(0)} ms`);

  await pickSample(page, 'armadillo', '26,002');
  const f = await page.evaluate(async () => (window as any).__cagelab.viewport.measureFrames(60));
  expect(f.meanIntervalMs).toBeGreaterThan(0);
  console.log(
    `[bench ${info.project.name}] armadillo 52k faces on SwiftShader: ${f.meanIntervalMs.toFixed(1)} ms/frame ` +
      `(${(1000 / f.meanIntervalMs).toFixed(1)} fps), CPU ${f.meanCpuMs.toFixed(2)} ms/frame`,
  );
});

test('bench: bind MVC (reference vs optimised, 1 vs N workers) and Green for the beast in the browser', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgl2', 'CPU work: once is enough');
  test.setTimeout(300_000);
  await openApp(page);
  const r = await page.evaluate(async () => {
    const get = async (f: string) => (await fetch(`samples/${f}`)).arrayBuffer();
    const app = (window as any).__cagelab;
    return app.worker.run('benchBind', {
      meshBytes: await get('beast.obj'),
      meshName: 'beast.obj',
      cageBytes: await get('beast_cage.obj'),
      cageName: 'beast_cage.obj',
      green: true,
    });
  });
  expect(r.rows).toBe(28388);
  console.log(
    `[bench webgl2] bind beast (28,388 vertices, 152-vertex cage) in one worker: MVC reference ${r.reference.toFixed(0)} ms, ` +
      `MVC optimised ${r.mvc.toFixed(0)} ms (${(r.reference / r.mvc).toFixed(1)}x), Green ${r.green.toFixed(0)} ms`,
  );

  // The app's bind path: the worker pool, 1 worker vs all of them (the sample load spawns the pool
  // and sends it the character, so what follows is warm). Best of two runs each.
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  const p = await page.evaluate(async () => {
    const app = (window as any).__cagelab;
    const v = app.viewer;
    const c = app.state.cage.parsed;
    const args = (kind: string) => ({
      points: app.state.model.points,
      cage: { positions: new Float64Array(v.cageRestPositions()), sizes: c.sizes, indices: c.indices },
      kind,
    });
    const time = async (kind: string, workers: number) => {
      let best = Infinity;
      let w: any = null;
      for (let k = 0; k < 2; k++) {
        const t0 = performance.now();
        w = await app.pool.bind(args(kind), { workers });
        best = Math.min(best, performance.now() - t0);
      }
      return { ms: best, w };
    };
    const n = app.pool.size;
    const m1 = await time('mvc', 1);
    const mn = await time('mvc', n);
    // The pooled result is the single-worker result (same kernel, same rows).
    let same = m1.w.weights.length === mn.w.weights.length;
    for (let i = 0; same && i < m1.w.weights.length; i += 101) same = m1.w.weights[i] === mn.w.weights[i];
    const g1 = await time('green', 1);
    const gn = await time('green', n);
    return {
      n,
      cores: navigator.hardwareConcurrency,
      isolated: crossOriginIsolated,
      rows: mn.w.rows,
      cols: [mn.w.cols, gn.w.cols],
      same,
      mvc1: m1.ms,
      mvcN: mn.ms,
      green1: g1.ms,
      greenN: gn.ms,
    };
  });
  expect(p.rows).toBe(28388);
  expect(p.cols).toEqual([152, 452]);
  expect(p.same).toBe(true);
  console.log(
    `[bench webgl2] bind beast with the worker pool (hardwareConcurrency ${p.cores}, pool ${p.n}, crossOriginIsolated ${p.isolated}): ` +
      `MVC 1 worker ${p.mvc1.toFixed(0)} ms, ${p.n} workers ${p.mvcN.toFixed(0)} ms (${(p.mvc1 / p.mvcN).toFixed(2)}x; ` +
      `${(r.reference / p.mvcN).toFixed(1)}x the scalar reference); Green 1 worker ${p.green1.toFixed(0)} ms, ` +
      `${p.n} workers ${p.greenN.toFixed(0)} ms (${(p.green1 / p.greenN).toFixed(2)}x)`,
  );
});

test('bench: GPU bind (WebGPU compute) of the beast, best of 3, beside the worker pool', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgpu', 'needs a WebGPU adapter');
  test.setTimeout(300_000);
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  const r = await page.evaluate(async () => {
    const app = (window as any).__cagelab;
    const out: Record<string, unknown>[] = [];
    for (const kind of ['mvc', 'green']) {
      let gpu = Infinity;
      let pool = Infinity;
      let raw: any = null;
      for (let k = 0; k < 3; k++) {
        let t0 = performance.now();
        raw = await app.gpuBindRaw(kind);
        gpu = Math.min(gpu, performance.now() - t0);
        t0 = performance.now();
        await app.pool.bind({ points: app.state.model.points, cage: app.state.cage.parsed, kind });
        pool = Math.min(pool, performance.now() - t0);
      }
      const t0 = performance.now();
      await app.pool.bindPicked({ points: app.state.model.points, cage: app.state.cage.parsed, kind }, raw.redo);
      const redoMs = performance.now() - t0;
      out.push({ kind, gpu, pool, redoMs, redo: raw.redo.length, dispatches: raw.dispatches, per: raw.rowsPerDispatch, cols: raw.cols });
    }
    return { out, size: app.pool.size, faces: app.state.cage.parsed.triangles };
  });
  for (const k of r.out as any[]) {
    expect(k.redo).toBeLessThan(28388 * 0.1);
    console.log(
      `[bench webgpu] ${k.kind} beast on the WebGPU adapter: GPU part ${k.gpu.toFixed(0)} ms best of 3 (${k.dispatches} dispatches × ` +
        `${k.per} points × ${r.faces} triangles = ${((k.per * r.faces) / 1e6).toFixed(2)} M point-faces each), ${k.redo} flagged rows redone ` +
        `in the pool in ${k.redoMs.toFixed(0)} ms; the ${r.size}-worker pool alone ${k.pool.toFixed(0)} ms`,
    );
  }
});

test('bench: frame time while dragging a beast handle (MVC and Green)', async ({ page }, info) => {
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  const run = () =>
    page.evaluate(async () => {
      const app = (window as any).__cagelab;
      const v = app.viewer;
      app.select([7]);
      const c = document.getElementById('canvas')!;
      app.beginEdit();
      const frames = 40;
      let cpu = 0;
      const t0 = await new Promise<number>((r) => requestAnimationFrame(r));
      for (let i = 0; i < frames; i++) {
        const t = performance.now();
        app.editPose({ kind: 'translate', dx: i % 2 ? 3 : -3, dy: 2, h: c.clientHeight, axis: -1 });
        v.render();
        cpu += performance.now() - t;
        await new Promise<number>((r) => requestAnimationFrame(r));
      }
      app.undoPose();
      return { interval: (performance.now() - t0) / frames, cpu: cpu / frames };
    });
  const mvc = await run();
  await page.selectOption('#coords', 'green');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'green', { timeout: 90_000 });
  const green = await run();
  expect(mvc.interval).toBeGreaterThan(0);
  console.log(
    `[bench ${info.project.name}] dragging one beast handle on SwiftShader: MVC ${mvc.interval.toFixed(1)} ms/frame ` +
      `(deform + draw call ${mvc.cpu.toFixed(2)} ms), Green ${green.interval.toFixed(1)} ms/frame (${green.cpu.toFixed(2)} ms)`,
  );
});

test('bench: guiding field build in the browser worker for the shared rigged models', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgl2', 'CPU work: once is enough');
  test.setTimeout(300_000);
  await openApp(page);
  const { readFileSync, existsSync } = await import('node:fs');
  const { join } = await import('node:path');
  const { SHARED } = await import('./helpers');
  for (const name of ['arm', 'cow', 'animal', 'elephant', 'cheburashka']) {
    const meshPath = join(SHARED, 'meshes', `${name}.obj`);
    if (!existsSync(meshPath)) continue;
    const mesh = readFileSync(meshPath).toString('base64');
    const tgf = readFileSync(join(SHARED, 'skeletons', `${name}.tgf`)).toString('base64');
    const r = await page.evaluate(
      async ({ name, mesh, tgf }) => {
        const bin = (b: string) => Uint8Array.from(atob(b), (c) => c.charCodeAt(0)).buffer;
        const w = (window as any).__cagelab.worker;
        const s = await w.run('parseSkeleton', { bytes: bin(tgf), name: `${name}.tgf`, meshBytes: bin(mesh), meshName: `${name}.obj` });
        const t0 = performance.now();
        const f = await w.run('fieldBuild', { meshBytes: bin(mesh), meshName: `${name}.obj`, nodes: s.nodes, edges: s.edges });
        return { ms: performance.now() - t0, stats: f.stats as string };
      },
      { name, mesh, tgf },
    );
    expect(r.ms).toBeGreaterThan(0);
    console.log(`[bench webgl2] field ${name}: ${r.ms.toFixed(0)} ms in the worker (includes re-parsing the mesh); ${r.stats}`);
  }
});

test('bench: deformation of 100k vertices × 200 handles per frame, GPU compute vs CPU path', async ({ page }, info) => {
  test.setTimeout(300_000);
  await openApp(page);
  const r = await page.evaluate(async () => {
    const app = (window as any).__cagelab;
    const v = app.viewer;
    // A 317×317 sphere grid (100,489 vertices, 199,712 triangles) and a 200-vertex cage around it.
    const n = 317;
    const rows = n * n;
    const vert = new Float32Array(rows * 6);
    for (let j = 0; j < n; j++)
      for (let i = 0; i < n; i++) {
        const u = (i / (n - 1)) * Math.PI * 2;
        const t = (j / (n - 1)) * Math.PI;
        const p = [Math.cos(u) * Math.sin(t), Math.cos(t), Math.sin(u) * Math.sin(t)];
        vert.set([...p, ...p], (j * n + i) * 6);
      }
    const tris: number[] = [];
    for (let j = 0; j < n - 1; j++)
      for (let i = 0; i < n - 1; i++) {
        const a = j * n + i;
        tris.push(a, a + 1, a + n + 1, a, a + n + 1, a + n);
      }
    v.setMesh(vert, new Uint32Array(tris), new Uint32Array(0), new Float32Array([-1, -1, -1, 1, 1, 1]));
    const around = 20;
    const rings = 10;
    const cols = around * rings;
    const cage: number[] = [];
    for (let j = 0; j < rings; j++)
      for (let i = 0; i < around; i++) {
        const u = (i / around) * Math.PI * 2;
        const t = ((j + 0.5) / rings) * Math.PI;
        cage.push(1.3 * Math.cos(u) * Math.sin(t), 1.3 * Math.cos(t), 1.3 * Math.sin(u) * Math.sin(t));
      }
    const idx: number[] = [];
    for (let j = 0; j < rings - 1; j++)
      for (let i = 0; i < around; i++) idx.push(j * around + i, j * around + ((i + 1) % around), (j + 1) * around + ((i + 1) % around), (j + 1) * around + i);
    v.setCage({ positions: new Float64Array(cage), sizes: new Uint32Array(idx.length / 4).fill(4), indices: new Uint32Array(idx) });
    // Smooth weights that sum to 1 per vertex (the values don't matter for timing).
    const wt = new Float32Array(cols * rows);
    for (let c = 0; c < cols; c++) for (let r = 0; r < rows; r++) wt[c * rows + r] = (1 + 0.5 * Math.sin(0.001 * r + c)) / cols;
    v.setWeights('mvc', rows, cols, wt);
    const limits = v.gpuStorageLimits();
    const frames = async (count: number, all: boolean) => {
      v.setSelection(new Uint8Array(cols).map((_: number, i: number) => (all || i === 7 ? 1 : 0)));
      // The viewer draws the pose it is given: a drag step moves the selected handles a little.
      const pose = Float64Array.from(cage);
      let cpu = 0;
      const t0 = await new Promise<number>((r) => requestAnimationFrame(r));
      for (let i = 0; i < count; i++) {
        const t = performance.now();
        for (let k = 0; k < cols; k++) if (all || k === 7) pose[3 * k] += i % 2 ? 0.01 : -0.01;
        v.setPose(pose, false);
        v.render();
        cpu += performance.now() - t;
        await new Promise<number>((r) => requestAnimationFrame(r));
      }
      v.setPose(Float64Array.from(cage), true);
      return { interval: (performance.now() - t0) / count, cpu: cpu / count };
    };
    const out: Record<string, unknown> = { rows, cols, limits, path: v.deformPath() };
    if (v.deformPath() === 'gpu') {
      // Dispatch time: submit the two passes, wait for onSubmittedWorkDone; minus an empty wait.
      for (let i = 0; i < 3; i++) {
        v.gpuDeformNow();
        await v.gpuIdle();
      }
      const N = 20;
      let t0 = performance.now();
      for (let i = 0; i < N; i++) await v.gpuIdle();
      const idle = (performance.now() - t0) / N;
      t0 = performance.now();
      for (let i = 0; i < N; i++) {
        v.gpuDeformNow();
        await v.gpuIdle();
      }
      out.dispatch = (performance.now() - t0) / N;
      out.idle = idle;
      // GPU time of the compute pass from timestamp queries, when the adapter has them.
      const ts: number[] = [];
      for (let i = 0; i < N; i++) {
        const ms = await v.gpuDeformTimed();
        if (typeof ms === 'number') ts.push(ms);
      }
      out.timestamps = ts.length ? ts.reduce((a, b) => a + b, 0) / ts.length : null;
      out.gpuFrames = await frames(30, true);
      out.gpuDelta = await frames(30, false);
    }
    v.setForceCpuDeform(true);
    out.cpuPath = v.deformPath();
    out.cpuFull = await frames(30, true);
    out.cpuDelta = await frames(30, false);
    return out;
  });
  const name = info.project.name;
  expect(r.rows).toBe(100489);
  expect(r.path).toBe(name === 'webgpu' ? 'gpu' : 'cpu');
  expect(r.cpuPath).toBe('cpu');
  const f = (x: any) => `${x.interval.toFixed(1)} ms/frame (CPU side ${x.cpu.toFixed(2)} ms)`;
  if (r.path === 'gpu') {
    const [bind, buf] = r.limits as number[];
    console.log(
      `[bench ${name}] deform 100k × 200 on the GPU (SwiftShader; maxStorageBufferBindingSize ${(bind / 2 ** 20).toFixed(0)} MiB, ` +
        `maxBufferSize ${(buf / 2 ** 20).toFixed(0)} MiB): dispatch + onSubmittedWorkDone ${(r.dispatch as number).toFixed(1)} ms ` +
        `(empty wait ${(r.idle as number).toFixed(2)} ms); GPU timestamps ` +
        `${r.timestamps === null ? 'not available' : `${(r.timestamps as number).toFixed(1)} ms`} per pose; dragging all handles ${f(r.gpuFrames)}, one handle (delta pass) ${f(r.gpuDelta)}`,
    );
  }
  console.log(`[bench ${name}] deform 100k × 200 on the CPU path: all handles moving (full product) ${f(r.cpuFull)}, one handle (delta) ${f(r.cpuDelta)}`);
});
