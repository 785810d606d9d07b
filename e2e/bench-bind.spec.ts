// Browser bind times for the beast (28,388 vertices): MVC and Green on beast_cage.obj (152 vertices,
// 300 triangles), QMVC on beast_cage_poly.obj (135 quads + 30 triangles), through the app's worker pool
// with 2 workers (and 1, for the pool's speed-up), best of 3. Prints figures with the machine's load;
// asserts only that the weights have the right shape and that 1 and 2 workers give the same weights.
// A control line says how much parallelism the machine gave (the same JS work in 1 and 2 Node threads).
// Builds nothing: it serves the current dist/ (`bash scripts/build-wasm.sh && npx vite build` first).
//   E2E_PORT=4407 npx playwright test e2e/bench-bind.spec.ts --project=webgl2 --reporter=list
import { expect, test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { loadavg } from 'node:os';
import { Worker } from 'node:worker_threads';
import { join } from 'node:path';
import { loadBeast, openApp, SHARED } from './helpers';

const RUNS = 3;
/** BIND_KINDS=mvc,green runs only those. */
const KINDS = (process.env.BIND_KINDS ?? 'mvc,green,qmvc').split(',');

/** Control: the same fixed JS work in 1 and in 2 Node worker threads at once (best of `runs`).
 *  2 · t1 / t2 is the parallelism the machine gave at that moment (2.0 on two idle cores), to judge the
 *  pool's speed-up against. (The page's CSP allows no blob: worker, so this runs beside the browser.) */
async function parallelCapacity(runs: number): Promise<{ one: number; two: number }> {
  const src = "const { parentPort } = require('node:worker_threads'); let x = 0; " +
    'for (let i = 0; i < 5e7; i++) x += Math.sqrt(i); parentPort.postMessage(x);';
  const spin = async (n: number) => {
    const ws = Array.from({ length: n }, () => new Worker(src, { eval: true }));
    const t0 = performance.now();
    await Promise.all(ws.map((w) => new Promise((res) => w.once('message', res))));
    const ms = performance.now() - t0;
    await Promise.all(ws.map((w) => w.terminate()));
    return ms;
  };
  let one = Infinity;
  let two = Infinity;
  for (let k = 0; k < runs; k++) {
    one = Math.min(one, await spin(1));
    two = Math.min(two, await spin(2));
  }
  return { one, two };
}

test('bench: browser bind of the beast, MVC / Green / QMVC, pool of 2 workers vs 1, best of 3', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgl2', 'CPU work: once is enough');
  test.setTimeout(900_000);
  await openApp(page);
  await loadBeast(page);
  const poly = [...readFileSync(join(SHARED, 'cages', 'beast_cage_poly.obj'))];
  const load0 = loadavg();
  const r = await page.evaluate(
    async ({ poly, runs, kinds }) => {
      const app = (window as any).__cagelab;
      const bytes = new Uint8Array(poly).buffer;
      const quad = await app.worker.run('parseCage', { bytes, name: 'beast_cage_poly.obj' });
      const cages: Record<string, any> = { mvc: app.state.cage.parsed, green: app.state.cage.parsed, qmvc: quad };
      const out: Record<string, unknown>[] = [];
      for (const kind of kinds) {
        const args = { points: app.state.model.points, cage: cages[kind], kind };
        const best: Record<number, number> = {};
        const all: Record<number, number[]> = {};
        const w: Record<number, any> = {};
        const stats: Record<number, any> = {};
        for (const workers of [2, 1]) {
          best[workers] = Infinity;
          all[workers] = [];
          for (let k = 0; k < runs; k++) {
            const t0 = performance.now();
            w[workers] = await app.pool.bind(args, { workers });
            const ms = performance.now() - t0;
            all[workers].push(Math.round(ms));
            if (ms < best[workers]) stats[workers] = app.pool.lastStats;
            best[workers] = Math.min(best[workers], ms);
          }
        }
        // Fixed cost of one chunk (cage set-up, result conversion and transfer, messages): a
        // 64-row bind, best of `runs`; the 2-worker bind runs 7 chunks (guidedRanges).
        let chunk = Infinity;
        const few = Uint32Array.from({ length: 64 }, (_, i) => i * 443);
        for (let k = 0; k < runs; k++) {
          const t0 = performance.now();
          await app.pool.bindPicked(args, few, { workers: 1 });
          chunk = Math.min(chunk, performance.now() - t0);
        }
        let same = w[1].weights.length === w[2].weights.length;
        for (let i = 0; same && i < w[1].weights.length; i += 97) same = w[1].weights[i] === w[2].weights[i];
        out.push({ kind, rows: w[2].rows, cols: w[2].cols, same, best, all, chunk, stats });
      }
      return { out, size: app.pool.size, cores: navigator.hardwareConcurrency, isolated: crossOriginIsolated };
    },
    { poly, runs: RUNS, kinds: KINDS },
  );
  const load1 = loadavg();
  const cap = await parallelCapacity(RUNS);
  const cols: Record<string, number> = { mvc: 152, green: 452, qmvc: 152 };
  console.log(
    `[bench-bind] beast 28,388 vertices, pool of ${r.size} (hardwareConcurrency ${r.cores}, crossOriginIsolated ` +
      `${r.isolated}); load average before ${load0.map((x) => x.toFixed(2)).join(' ')}, after ${load1.map((x) => x.toFixed(2)).join(' ')}`,
  );
  console.log(
    `[bench-bind] control (Node, after the binds): fixed JS work in 1 thread ${cap.one.toFixed(0)} ms, in each of 2 threads at ` +
      `once ${cap.two.toFixed(0)} ms: parallel capacity ${((2 * cap.one) / cap.two).toFixed(2)} of 2`,
  );
  for (const k of r.out as any[]) {
    expect(k.rows).toBe(28388);
    expect(k.cols).toBe(cols[k.kind]);
    expect(k.same).toBe(true);
    console.log(
      `[bench-bind] ${k.kind.padEnd(5)} 2 workers ${k.best[2].toFixed(0).padStart(5)} ms (runs ${k.all[2].join(', ')}), ` +
        `1 worker ${k.best[1].toFixed(0).padStart(5)} ms (runs ${k.all[1].join(', ')}), pool ${(k.best[1] / k.best[2]).toFixed(2)}x; ` +
        `a 64-row chunk ${k.chunk.toFixed(1)} ms`,
    );
    // Stages of the best run: per worker the in-worker coordinates (f32 columns) and copy out of wasm
    // and the round trips the page saw (the rest is messages and waiting), then the page's copies.
    for (const n of [2, 1]) {
      const s = k.stats[n];
      const per = s.workers
        .map((x: any, i: number) => `w${i}: ${x.chunks} chunks, bind ${x.bind.toFixed(0)} + copy ${x.copy.toFixed(0)}, round trips ${x.roundTrip.toFixed(0)}`)
        .join('; ');
      console.log(`[bench-bind]   ${k.kind} ${n} worker(s), stages (ms): ${per}; assemble ${s.assemble.toFixed(0)}; wall ${s.wall.toFixed(0)}`);
    }
  }
});
