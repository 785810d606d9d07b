import { describe, expect, it } from 'vitest';
import { assemble, BindPool, boxCage, guidedRanges, poolSize, splitRows } from '../src/bind-pool';
import type { WorkerLike } from '../src/worker-client';
import { CancelledError, WorkerCrashError } from '../src/protocol';

const COLS = 5;
/** The weight a fake worker computes for (column, row): checks that chunks land in the right place. */
const weightOf = (c: number, r: number) => c * 100_000 + r;

/** A fake bind worker that answers asynchronously; `mode` scripts failures. */
class FakeWorker implements WorkerLike {
  onmessage: ((e: MessageEvent) => void) | null = null;
  onerror: ((e: ErrorEvent) => void) | null = null;
  terminated = false;
  points: Float64Array | null = null;
  ops: string[] = [];
  constructor(private mode: { hang?: boolean; panicAt?: number }) {}
  postMessage(m: any): void {
    this.ops.push(m.op);
    setTimeout(() => {
      if (this.terminated) return;
      const reply = (x: unknown) => this.onmessage?.({ data: x } as MessageEvent);
      if (m.op === 'setBindPoints') {
        this.points = m.args.points;
        reply({ id: m.id, kind: 'ok', result: m.args.points.length / 3 });
      } else if (m.op === 'bindRows') {
        if (!this.points) return reply({ id: m.id, kind: 'error', error: 'no points', panic: false });
        if (this.mode.hang) return;
        const { start, end } = m.args;
        if (this.mode.panicAt !== undefined && start <= this.mode.panicAt && this.mode.panicAt < end)
          return reply({ id: m.id, kind: 'error', error: 'Internal error (Rust panic): boom', panic: true });
        const n = end - start;
        const w = new Float32Array(COLS * n);
        for (let c = 0; c < COLS; c++) for (let r = 0; r < n; r++) w[c * n + r] = weightOf(c, start + r);
        reply({ id: m.id, kind: 'progress', fraction: 0.5 });
        reply({ id: m.id, kind: 'ok', result: { weights: w, start, rows: n, cols: COLS, times: new Float64Array(3) } });
      } else if (m.op === 'bindPicked') {
        const rows: Uint32Array = m.args.rows;
        const n = rows.length;
        const w = new Float32Array(COLS * n);
        for (let c = 0; c < COLS; c++) for (let j = 0; j < n; j++) w[c * n + j] = weightOf(c, rows[j]);
        reply({ id: m.id, kind: 'ok', result: { weights: w, start: 0, rows: n, cols: COLS, times: new Float64Array(3) } });
      }
    }, 0);
  }
  terminate(): void {
    this.terminated = true;
  }
}

function setup(size: number, mode: { hang?: boolean; panicAt?: number } = {}) {
  const workers: FakeWorker[] = [];
  const pool = new BindPool(() => {
    const w = new FakeWorker(mode);
    workers.push(w);
    return w;
  }, size);
  return { pool, workers };
}

const cage = { cage: { positions: new Float64Array(9), sizes: new Uint32Array([3]), indices: new Uint32Array([0, 1, 2]) }, kind: 'mvc' as const };

function check(w: { weights: Float32Array; rows: number; cols: number }, rows: number) {
  expect(w.rows).toBe(rows);
  expect(w.cols).toBe(COLS);
  for (let c = 0; c < COLS; c++)
    for (let r = 0; r < rows; r += 97) expect(w.weights[c * rows + r]).toBe(Math.fround(weightOf(c, r)));
  expect(w.weights[COLS * rows - 1]).toBe(Math.fround(weightOf(COLS - 1, rows - 1)));
}

describe('BindPool helpers', () => {
  it('pool size is hardwareConcurrency clamped to 1..8', () => {
    expect(poolSize(undefined)).toBe(1);
    expect(poolSize(0)).toBe(1);
    expect(poolSize(2)).toBe(2);
    expect(poolSize(64)).toBe(8);
  });
  it('splitRows covers every row once, in order', () => {
    for (const [rows, parts] of [[10, 3], [28388, 8], [2, 5], [1, 1]]) {
      const r = splitRows(rows, parts);
      expect(r[0][0]).toBe(0);
      expect(r[r.length - 1][1]).toBe(rows);
      for (let k = 1; k < r.length; k++) expect(r[k][0]).toBe(r[k - 1][1]);
      expect(r.every(([a, b]) => b > a)).toBe(true);
    }
  });
  it('guidedRanges covers every row once, in chunks that shrink toward the end and are never too small', () => {
    for (const [rows, workers] of [[28388, 2], [10_000, 3], [5000, 8], [1500, 2], [700, 2], [0, 2], [28388, 1]]) {
      const r = guidedRanges(rows, workers, 1024);
      expect(r[0][0]).toBe(0);
      expect(r[r.length - 1][1]).toBe(rows);
      for (let k = 1; k < r.length; k++) expect(r[k][0]).toBe(r[k - 1][1]);
      const sizes = r.map(([a, b]) => b - a);
      // Every chunk but the last holds at least 1024 rows, and none but the last is larger than the one before.
      for (let k = 0; k + 1 < sizes.length; k++) expect(sizes[k]).toBeGreaterThanOrEqual(1024);
      for (let k = 1; k + 1 < sizes.length; k++) expect(sizes[k]).toBeLessThanOrEqual(sizes[k - 1]);
      if (workers === 1 || rows <= 1024) expect(r.length).toBe(1);
    }
    // The first chunk is 1/(workers + 1) of the rows; the beast in a pool of 2: 8 chunks.
    expect(guidedRanges(28388, 2, 1024)[0]).toEqual([0, 9463]);
    expect(guidedRanges(28388, 2, 1024).length).toBe(8);
  });
  it('boxCage encloses every point in a closed box of 6 outward quads', () => {
    const pts = Float64Array.from([0, 0, 0, 1, 2, 3, -1, 0.5, 2, 0.25, -4, 1]);
    const c = boxCage(pts)!;
    expect(Array.from(c.sizes)).toEqual([4, 4, 4, 4, 4, 4]);
    const p = (k: number) => [0, 1, 2].map((i) => c.positions[3 * k + i]);
    // Every edge is used once in each direction (closed, consistently oriented).
    const dir = new Set<string>();
    for (let f = 0; f < 6; f++) for (let j = 0; j < 4; j++) dir.add(`${c.indices[4 * f + j]}-${c.indices[4 * f + ((j + 1) % 4)]}`);
    expect(dir.size).toBe(24);
    for (const e of dir) expect(dir.has(e.split('-').reverse().join('-'))).toBe(true);
    for (let f = 0; f < 6; f++) {
      const [a, b, d] = [0, 1, 3].map((j) => p(c.indices[4 * f + j]));
      const n = [0, 1, 2].map((i) => (b[(i + 1) % 3] - a[(i + 1) % 3]) * (d[(i + 2) % 3] - a[(i + 2) % 3]) - (b[(i + 2) % 3] - a[(i + 2) % 3]) * (d[(i + 1) % 3] - a[(i + 1) % 3]));
      // Outward: every point lies strictly on the inner side of every face.
      for (let i = 0; i < pts.length; i += 3) expect(n.reduce((s, ni, k) => s + ni * (pts[i + k] - a[k]), 0)).toBeLessThan(0);
    }
    expect(boxCage(new Float64Array(0))).toBeNull();
  });

  it('assemble places column-major chunks at their rows', () => {
    const a = { weights: new Float32Array([1, 2, 10, 20]), start: 0, rows: 2, cols: 2 };
    const b = { weights: new Float32Array([3, 30]), start: 2, rows: 1, cols: 2 };
    expect(Array.from(assemble([b, a], 3, 2))).toEqual([1, 2, 3, 10, 20, 30]);
  });
});

describe('BindPool', () => {
  it('spawns lazily, splits the rows over the workers and sends the points once per model', async () => {
    const { pool, workers } = setup(3);
    expect(pool.spawned).toBe(0);
    const points = new Float64Array(3 * 10_000);
    const seen: number[] = [];
    const w = await pool.bind({ points, ...cage }, { onProgress: (f) => seen.push(f) });
    check(w, 10_000);
    expect(workers.length).toBe(3);
    for (const wk of workers) expect(wk.ops.filter((o) => o === 'bindRows').length).toBeGreaterThan(0);
    expect(seen[seen.length - 1]).toBe(1);
    expect(seen.every((f, i) => i === 0 || f >= seen[i - 1])).toBe(true);
    // Same model: no new points; a new model: sent again.
    await pool.bind({ points, ...cage });
    expect(workers.map((wk) => wk.ops.filter((o) => o === 'setBindPoints').length)).toEqual([1, 1, 1]);
    check(await pool.bind({ points: new Float64Array(3 * 5000), ...cage }), 5000);
    expect(workers.map((wk) => wk.ops.filter((o) => o === 'setBindPoints').length)).toEqual([2, 2, 2]);
    // One worker only (benchmarks): one chunk.
    const before = workers[1].ops.length;
    check(await pool.bind({ points, ...cage }, { workers: 1 }), 10_000);
    expect(workers[1].ops.length).toBe(before);
  });

  it('warm spawns every worker, sends the points once and runs a warm-up bind, ahead of the bind', async () => {
    const { pool, workers } = setup(2);
    const points = new Float64Array(3 * 3000);
    await pool.warm(points);
    expect(workers.length).toBe(2);
    expect(workers.map((wk) => wk.ops)).toEqual([
      ['setBindPoints', 'bindRows'],
      ['setBindPoints', 'bindRows'],
    ]);
    check(await pool.bind({ points, ...cage }), 3000);
    expect(workers.map((wk) => wk.ops.filter((o) => o === 'setBindPoints').length)).toEqual([1, 1]);
  });

  it('bindPicked returns the listed rows in order, split over the workers', async () => {
    const { pool, workers } = setup(2);
    const points = new Float64Array(3 * 10_000);
    const rows = Uint32Array.from({ length: 300 }, (_, j) => (j * 7919) % 10_000).sort();
    const w = await pool.bindPicked({ points, ...cage }, rows);
    expect([w.rows, w.cols]).toEqual([300, COLS]);
    for (let c = 0; c < COLS; c++) for (let j = 0; j < 300; j++) expect(w.weights[c * 300 + j]).toBe(Math.fround(weightOf(c, rows[j])));
    expect(workers.map((wk) => wk.ops.filter((o) => o === 'bindPicked').length)).toEqual([1, 1]);
    expect(pool.busy).toBe(false);
  });

  it('cancel rejects the bind, restarts every worker, and the next bind works', async () => {
    const mode: { hang?: boolean } = { hang: true };
    const { pool, workers } = setup(2, mode);
    const points = new Float64Array(3 * 8000);
    const p = pool.bind({ points, ...cage });
    await new Promise((r) => setTimeout(r, 5));
    expect(pool.busy).toBe(true);
    pool.cancel();
    await expect(p).rejects.toBeInstanceOf(CancelledError);
    expect(pool.busy).toBe(false);
    expect(workers.slice(0, 2).every((w) => w.terminated)).toBe(true);
    expect(workers.length).toBe(4);
    mode.hang = false;
    check(await pool.bind({ points, ...cage }), 8000); // points re-sent to the fresh workers
  });

  it('a cancel the moment the bind starts, before any chunk reached a worker, stops it and restarts every worker', async () => {
    const { pool, workers } = setup(2);
    const points = new Float64Array(3 * 8000);
    await pool.warm(points);
    const starts = pool.starts;
    // As the Cancel button pressed when the busy overlay appears.
    pool.onBusyChange = (busy) => {
      if (busy) pool.cancel();
    };
    await expect(pool.bind({ points, ...cage })).rejects.toBeInstanceOf(CancelledError);
    expect(workers.slice(0, 2).map((w) => w.ops.filter((o) => o === 'bindRows').length)).toEqual([1, 1]); // the warm-up only
    expect(pool.starts).toBe(starts + 2);
    pool.onBusyChange = () => {};
    check(await pool.bind({ points, ...cage }), 8000);
  });

  it('a crash in one worker is a clear error, restarts the pool, and the next bind works', async () => {
    const mode: { panicAt?: number } = { panicAt: 7000 };
    const { pool, workers } = setup(2, mode);
    const points = new Float64Array(3 * 8000);
    const p = pool.bind({ points, ...cage });
    await expect(p).rejects.toBeInstanceOf(WorkerCrashError);
    await expect(p).rejects.toThrow(/Rust panic\): boom.*restarted/);
    expect(workers.slice(0, 2).every((w) => w.terminated)).toBe(true);
    mode.panicAt = undefined;
    check(await pool.bind({ points, ...cage }), 8000);
  });
});
