// Binding with several workers. The character's rows are cut into chunks that a pool of geometry
// workers takes in turn (a worker that finishes early takes the next chunk, so a core busy with
// something else slows the bind less); chunks shrink toward the end (guidedRanges), so the first
// ones keep the per-chunk cost low and the last ones balance the workers. Each chunk comes back as
// column-major f32 (cols × chunk rows, transferred, no SharedArrayBuffer) and is copied into the full
// cols × rows matrix the viewer takes as soon as it arrives, while the workers compute the others;
// a single chunk is the matrix itself. Workers are spawned on `warm` (when a model loads) or the
// first bind and kept; each gets the character's positions once per model. Cancel cancels every
// worker; a crash in one is reported and restarts them all.

import { CancelledError, WorkerCrashError, type BoundKind, type CageArrays, type ChunkWeights, type WeightChunk, type Weights } from './protocol';
import { WorkerClient, type WorkerLike } from './worker-client';

export type BindArgs = {
  /** Character positions #V×3 f64 (the same array object for the same model: sent once per worker). */
  points: Float64Array;
  /** The rest cage. */
  cage: CageArrays;
  kind: BoundKind;
};
/** Where the last bind's time went (benchmarks): per worker, its chunks, the sum of their
 *  in-worker stages (coordinates in f32 columns, copy out of wasm memory) and of their round trips
 *  as the page saw them; the page's copies of the chunks into the matrix; the whole bind. */
export type BindStats = {
  workers: { chunks: number; bind: number; copy: number; roundTrip: number }[];
  assemble: number;
  wall: number;
};
export type BindOptions = {
  onProgress?: (fraction: number) => void;
  /** Use only this many of the pool's workers (benchmarks); default all. */
  workers?: number;
};

/** Pool size: one worker per logical core, at most 8, at least 1. */
export function poolSize(hardwareConcurrency: number | undefined): number {
  const n = Math.floor(hardwareConcurrency ?? 1);
  return Math.max(1, Math.min(8, Number.isFinite(n) ? n : 1));
}

/** Split 0..rows into `parts` contiguous ranges [start, end) of near-equal size (no empty range
 *  unless rows < parts, in which case there are `rows` ranges). */
export function splitRows(rows: number, parts: number): [number, number][] {
  const n = Math.max(1, Math.min(parts, rows));
  const out: [number, number][] = [];
  for (let k = 0; k < n; k++) out.push([Math.floor((k * rows) / n), Math.floor(((k + 1) * rows) / n)]);
  return rows === 0 ? [[0, 0]] : out;
}

/** Rows of the warm-up bind (see `BindPool.warm`). */
const WARM_ROWS = 4096;

/** A box cage (8 corners, 6 quads) 10 % larger than the bounding box of `points` (#P×3), or null
 *  for no points or a non-finite box. */
export function boxCage(points: Float64Array): CageArrays | null {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < points.length; i += 3)
    for (let c = 0; c < 3; c++) [lo[c], hi[c]] = [Math.min(lo[c], points[i + c]), Math.max(hi[c], points[i + c])];
  const pad = 0.1 * Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) + 1e-3;
  if (!(pad < Infinity)) return null;
  const positions = new Float64Array(24);
  for (let k = 0; k < 8; k++) for (let c = 0; c < 3; c++) positions[3 * k + c] = k & (1 << c) ? hi[c] + pad : lo[c] - pad;
  // Outward quads of the box whose corner k has bit c set for the +c side.
  const indices = Uint32Array.from([0, 2, 3, 1, 4, 5, 7, 6, 0, 1, 5, 4, 2, 6, 7, 3, 0, 4, 6, 2, 1, 3, 7, 5]);
  return { positions, sizes: new Uint32Array(6).fill(4), indices };
}

/** The smallest chunk (but the last): its fixed cost (messages, cage set-up) stays a few % of it. */
const MIN_CHUNK_ROWS = 1024;

/** Chunks of 0..rows for `workers` workers: each a 1/(workers + 1) share of the rows left, at
 *  least `min` rows (the last takes what is left when less than `min` would remain), so sizes
 *  shrink toward the end. One worker: one chunk. */
export function guidedRanges(rows: number, workers: number, min = MIN_CHUNK_ROWS): [number, number][] {
  if (workers <= 1 || rows <= min) return [[0, rows]];
  const out: [number, number][] = [];
  for (let start = 0; start < rows; ) {
    const left = rows - start;
    let n = Math.max(min, Math.ceil(left / (workers + 1)));
    if (left - n < min) n = left;
    out.push([start, start + n]);
    start += n;
  }
  return out;
}

/** Copy a chunk (column-major cols × chunk.rows, starting at row chunk.start) into `out`, the
 *  column-major cols × rows matrix. */
export function place(out: Float32Array, ch: ChunkWeights, rows: number, cols: number): void {
  checkChunk(ch, rows, cols);
  if (out.length !== rows * cols) throw new Error('the weight matrix has the wrong size');
  for (let c = 0; c < cols; c++) out.set(ch.weights.subarray(c * ch.rows, (c + 1) * ch.rows), c * rows + ch.start);
}

function checkChunk(ch: ChunkWeights, rows: number, cols: number): void {
  if (ch.cols !== cols || ch.start + ch.rows > rows || ch.weights.length !== ch.rows * cols)
    throw new Error('a bind worker returned a chunk of the wrong size');
}

/** Copy chunks into one column-major cols × rows matrix. */
export function assemble(chunks: ChunkWeights[], rows: number, cols: number): Float32Array {
  const out = new Float32Array(rows * cols);
  for (const ch of chunks) place(out, ch, rows, cols);
  return out;
}

export class BindPool {
  private clients: WorkerClient[] = [];
  /** Per client: the positions array its worker holds, and the worker start count it was sent to. */
  private held: { points: Float64Array | null; starts: number }[] = [];
  /** Binds run one after the other. */
  private tail: Promise<unknown> = Promise.resolve();
  private running = 0;
  /** The last bind's stage times (ms). */
  lastStats: BindStats | null = null;
  /** Cancels so far (a bind stops when the count changes under it). */
  private cancels = 0;
  /** Called when a bind starts or ends (busy indicator). */
  onBusyChange: (busy: boolean, op?: string) => void = () => {};

  constructor(
    private factory: () => WorkerLike,
    readonly size: number,
  ) {}

  get busy(): boolean {
    return this.running > 0;
  }

  /** Workers spawned so far (lazily, on the first bind that needs them). */
  get spawned(): number {
    return this.clients.length;
  }

  /** Total worker (re)starts, for tests. */
  get starts(): number {
    return this.clients.reduce((s, c) => s + c.starts, 0);
  }

  /** Bind `args.kind` coordinates for every row of the character. Rejects with CancelledError
   *  on cancel, WorkerCrashError when a worker crashed (all restarted), Error on bad input. */
  bind(args: BindArgs, opts: BindOptions = {}): Promise<Weights> {
    return this.queue(() => this.bindNow(args, opts));
  }

  /** Bind only the rows `rows` (indices into the character, e.g. the ones a GPU bind flagged):
   *  column-major cols × rows.length, in `rows` order. Same errors as `bind`. */
  bindPicked(args: BindArgs, rows: Uint32Array, opts: BindOptions = {}): Promise<Weights> {
    return this.queue(() => {
      const nw = Math.max(1, Math.min(opts.workers ?? this.size, this.size));
      const ranges = splitRows(rows.length, Math.min(nw, Math.ceil(rows.length / 64)));
      return this.runChunks(args, opts, ranges, rows.length, async (c, start, end, onProgress) => {
        const ch = await c.run('bindPicked', { cage: args.cage, kind: args.kind, rows: rows.slice(start, end) }, { onProgress });
        return { ...ch, start };
      });
    });
  }

  /** Spawn every worker (the wasm module compiles and instantiates) and give each the character's
   *  positions, ahead of the first bind; runs before the binds asked for after it. Rejects like a
   *  bind when a worker fails to start. */
  warm(points: Float64Array): Promise<void> {
    return this.queue(async () => {
      const rows = Math.min(points.length / 3, WARM_ROWS);
      const cage = boxCage(points);
      await Promise.all(
        Array.from({ length: this.size }, async (_, k) => {
          await this.ensurePoints(k, points);
          // A small bind on a box cage, so the engine has compiled the kernel at full speed before
          // the first real bind (its first run is in the baseline tier: dinopet's first MVC bind
          // took 107 ms of worker time instead of ~20).
          if (rows > 0 && cage) await this.client(k).run('bindRows', { cage, kind: 'mvc', start: 0, end: rows });
        }),
      );
    });
  }

  private queue<T>(f: () => Promise<T>): Promise<T> {
    const run = this.tail.then(f, f);
    this.tail = run.catch(() => undefined);
    return run;
  }

  /** Cancel the running bind: every worker is terminated and restarted, and a bind whose chunks
   *  have not all been handed out yet stops before the next one (a Cancel pressed the moment the
   *  bind starts comes before any chunk reached a worker). */
  cancel(): void {
    this.cancels++;
    for (const c of this.clients) {
      if (this.running > 0) c.reset();
      else c.cancel();
    }
  }

  private client(k: number): WorkerClient {
    while (this.clients.length <= k) {
      this.clients.push(new WorkerClient(this.factory));
      this.held.push({ points: null, starts: -1 });
    }
    return this.clients[k];
  }

  private async ensurePoints(k: number, points: Float64Array): Promise<void> {
    const c = this.client(k);
    const h = this.held[k];
    if (h.points === points && h.starts === c.starts) return;
    const starts = c.starts;
    await c.run('setBindPoints', { points });
    this.held[k] = { points, starts };
  }

  private bindNow(args: BindArgs, opts: BindOptions): Promise<Weights> {
    const rows = args.points.length / 3;
    const nw = Math.max(1, Math.min(opts.workers ?? this.size, this.size));
    // Harmonic coordinates solve on the whole cage whatever the rows: one chunk.
    const ranges = guidedRanges(rows, args.kind === 'harmonic' ? 1 : nw);
    const { cage, kind } = args;
    return this.runChunks(args, opts, ranges, rows, (c, start, end, onProgress) => c.run('bindRows', { cage, kind, start, end }, { onProgress }));
  }

  /** Run the chunks `ranges` (of 0..rows) on the pool's workers, each taking the next when done;
   *  `op` computes one chunk on a client. Returns the assembled cols × rows matrix. */
  private async runChunks(
    args: BindArgs,
    opts: BindOptions,
    ranges: [number, number][],
    rows: number,
    op: (c: WorkerClient, start: number, end: number, onProgress: (f: number) => void) => Promise<WeightChunk>,
  ): Promise<Weights> {
    const nw = Math.max(1, Math.min(opts.workers ?? this.size, this.size));
    const workers = Math.min(nw, ranges.length);
    const done = new Array<number>(ranges.length).fill(0);
    const t0 = performance.now();
    const stats: BindStats = { workers: [], assemble: 0, wall: 0 };
    // The matrix, filled as chunks arrive (a single chunk is the matrix).
    let out: Float32Array | null = null;
    let cols = 0;
    const take = (ch: WeightChunk) => {
      const t = performance.now();
      if (ranges.length === 1) {
        checkChunk(ch, ch.rows, ch.cols);
        if (ch.rows !== rows) throw new Error('a bind worker returned a chunk of the wrong size');
        [out, cols] = [ch.weights, ch.cols];
        return;
      }
      if (!out) [out, cols] = [new Float32Array(rows * ch.cols), ch.cols];
      place(out, ch, rows, cols);
      stats.assemble += performance.now() - t;
    };
    let next = 0;
    let stop = false;
    let lastReport = -1;
    const report = () => {
      let s = 0;
      for (let i = 0; i < ranges.length; i++) s += done[i] * (ranges[i][1] - ranges[i][0]);
      const f = rows > 0 ? s / rows : 1;
      if (f - lastReport >= 0.01 || f >= 1) {
        lastReport = f;
        opts.onProgress?.(f);
      }
    };
    const epoch = this.cancels;
    const loop = async (k: number) => {
      if (this.cancels !== epoch) throw new CancelledError();
      await this.ensurePoints(k, args.points);
      const c = this.client(k);
      const st = (stats.workers[k] = { chunks: 0, bind: 0, copy: 0, roundTrip: 0 });
      while (!stop && next < ranges.length) {
        if (this.cancels !== epoch) throw new CancelledError();
        const i = next++;
        const [start, end] = ranges[i];
        const t = performance.now();
        const r = await op(c, start, end, (f) => {
          done[i] = f;
          report();
        });
        st.roundTrip += performance.now() - t;
        st.chunks++;
        [st.bind, st.copy] = [st.bind + r.times[0], st.copy + r.times[1]];
        take(r);
        done[i] = 1;
        report();
      }
    };
    return this.busyWhile(async () => {
      try {
        await Promise.all(Array.from({ length: workers }, (_, k) => loop(k)));
        stats.wall = performance.now() - t0;
        this.lastStats = stats;
        return { weights: out ?? new Float32Array(0), rows, cols };
      } catch (e) {
        stop = true;
        // Stop the others (terminate + fresh worker); their rejections are already handled by Promise.all.
        if (e instanceof WorkerCrashError) {
          for (const c of this.clients) c.reset();
          throw new WorkerCrashError(`${e.message} (the bind workers were restarted)`);
        }
        for (const c of this.clients) c.cancel();
        throw e;
      }
    });
  }

  /** Count `f` as a bind for the busy indicator while it runs (a GPU bind, which may call back
   *  into the pool for its flagged rows). */
  async busyWhile<T>(f: () => Promise<T>): Promise<T> {
    this.running++;
    if (this.running === 1) this.onBusyChange(true, 'bind');
    try {
      return await f();
    } finally {
      this.running--;
      if (this.running === 0) this.onBusyChange(false);
    }
  }
}
