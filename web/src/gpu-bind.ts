// Binding MVC and Green coordinates on the GPU (WebGPU compute, gpu-bind.wgsl, f32). The rows are
// cut into dispatches of about DISPATCH_WORK point × face pairs; every dispatch is submitted at
// once, each copying its rows and flags to its own read-back buffer, which are then mapped in order
// (progress per dispatch). Rows the shader flags (near the cage, or outside it for Green) are left
// to the caller, which recomputes them on the CPU (f64) — see app/binding.ts.

import shader from './gpu-bind.wgsl?raw';
import { assemble } from './bind-pool';
import { CancelledError, type Plain, type ChunkWeights } from './protocol';
import type * as core from '../pkg/cagelab_web.js';

/** A cage's tables for the shader (cagelab_coords::gpu_tables, worker op gpuTables; the type is
 * core/wasm/src/results.rs's GpuTables). */
export type GpuTables = Plain<core.GpuTables>;

export type GpuBindResult = {
  /** Column-major cols × rows (flagged rows hold garbage until recomputed). */
  weights: Float32Array;
  rows: number;
  cols: number;
  /** The flagged rows, ascending. */
  redo: Uint32Array;
  /** Flagged rows by reason (shader codes 1..5: near a vertex, near a face's plane, near an edge,
   *  sum off, outside the cage). */
  reasons: { vertex: number; plane: number; edge: number; sum: number; outside: number };
  /** Dispatches and rows per dispatch (the last may have fewer). */
  dispatches: number;
  rowsPerDispatch: number;
};

/** Point × face pairs per dispatch: ~1.2 M keeps one dispatch well under a driver's watchdog on a
 *  slow GPU, and is enough to fill a fast one. */
export const DISPATCH_WORK = 1 << 20;
const WORKGROUP = 64;
/** Flag thresholds (normalised frame: unit cage diagonal), tuned on data/ cages against the CPU
 *  (e2e/gpu-bind.spec.ts): vertex distance, MVC |det|, Green (r_a + r_b − ℓ)/ℓ. */
export const GPU_THRESHOLDS = { epsV: 1e-4, nearDet: 5e-5, nearEdge: 1e-6, graze: 3e-3 };

export type GpuBindKind = 'mvc' | 'green';

// GPUBufferUsage / GPUMapMode flags (WebGPU spec values; TypeScript's DOM library declares the
// types but not these globals).
const MAP_READ = 0x1;
const COPY_SRC = 0x4;
const COPY_DST = 0x8;
const UNIFORM = 0x40;
const STORAGE = 0x80;
const MAP_MODE_READ = 0x1;

export class GpuBinder {
  private pipes = new Map<GpuBindKind, GPUComputePipeline>();
  /** Set when the device is lost: the binder refuses further work and the caller uses the pool. */
  lost = false;
  private cancelled = false;

  private constructor(
    private device: GPUDevice,
    /** The adapter's description (vendor / architecture), for the status text. */
    readonly adapter: string,
    /** A software adapter (CPU emulation: SwiftShader, llvmpipe, WARP). */
    readonly software: boolean,
  ) {
    device.lost.then(() => (this.lost = true));
  }

  /** A binder on the default adapter, or null when WebGPU or an adapter is missing. */
  static async create(): Promise<GpuBinder | null> {
    const gpu = (navigator as Navigator & { gpu?: GPU }).gpu;
    if (!gpu) return null;
    const adapter = await gpu.requestAdapter();
    if (!adapter) return null;
    const device = await adapter.requestDevice({
      requiredLimits: {
        maxStorageBufferBindingSize: adapter.limits.maxStorageBufferBindingSize,
        maxBufferSize: adapter.limits.maxBufferSize,
      },
    });
    const i = adapter.info;
    const name = [i.vendor, i.architecture, i.description].filter(Boolean).join(' ') || 'GPU';
    const fallback = (i as GPUAdapterInfo & { isFallbackAdapter?: boolean }).isFallbackAdapter === true;
    const b = new GpuBinder(device, name, fallback || /swiftshader|llvmpipe|lavapipe|software|warp/i.test(name));
    const module = device.createShaderModule({ code: shader });
    const errors = (await module.getCompilationInfo()).messages.filter((m) => m.type === 'error');
    if (errors.length) throw new Error(`the bind shader does not compile: ${errors.map((m) => m.message).join('; ')}`);
    for (const kind of ['mvc', 'green'] as const)
      b.pipes.set(kind, await device.createComputePipelineAsync({ layout: 'auto', compute: { module, entryPoint: kind } }));
    return b;
  }

  /** Stop the running bind at its next dispatch read-back (it rejects with CancelledError). */
  cancel(): void {
    this.cancelled = true;
  }

  /** Bind `kind` for `points` (#V×3 f64, the cage's units) to the cage described by `t`. */
  async bind(
    kind: GpuBindKind,
    t: GpuTables,
    points: Float64Array,
    onProgress?: (f: number) => void,
    th: typeof GPU_THRESHOLDS = GPU_THRESHOLDS,
  ): Promise<GpuBindResult> {
    if (this.lost) throw new Error('the GPU device was lost');
    this.cancelled = false;
    const dev = this.device;
    const rows = points.length / 3;
    const nv = t.vertices.length / 8;
    const nf = t.triangles.length / 4;
    const cols = kind === 'green' ? nv + nf : nv;
    const maxRowsByMemory = Math.floor(Math.min(dev.limits.maxStorageBufferBindingSize, dev.limits.maxBufferSize) / (4 * cols));
    let per = Math.max(WORKGROUP, Math.floor(DISPATCH_WORK / Math.max(1, nf) / WORKGROUP) * WORKGROUP);
    per = Math.min(per, Math.max(1, rows), maxRowsByMemory);
    if (per < 1) throw new Error('one row of weights does not fit a GPU buffer');
    // Normalised points as f32 hi + lo (the shader's v − x then keeps f32's relative precision of |v − x|).
    const pts = new Float32Array(rows * 8);
    const s = 1 / t.diag;
    for (let i = 0; i < rows; i++)
      for (let k = 0; k < 3; k++) {
        const x = (points[3 * i + k] - t.centre[k]) * s;
        const hi = Math.fround(x);
        pts[8 * i + k] = hi;
        pts[8 * i + 4 + k] = x - hi;
      }
    const made: GPUBuffer[] = [];
    const buffer = (size: number, usage: number, data?: ArrayBufferView<ArrayBuffer>) => {
      const b = dev.createBuffer({ size: Math.max(16, Math.ceil(size / 4) * 4), usage });
      made.push(b);
      if (data) dev.queue.writeBuffer(b, 0, data);
      return b;
    };
    const S = STORAGE | COPY_DST;
    try {
      const params = buffer(48, UNIFORM | COPY_DST);
      const ptsBuf = buffer(pts.byteLength, S, pts);
      const cvBuf = buffer(t.vertices.byteLength, S, t.vertices as Float32Array<ArrayBuffer>);
      const triBuf = buffer(t.triangles.byteLength, S, t.triangles as Uint32Array<ArrayBuffer>);
      const outBytes = per * cols * 4;
      const out = buffer(outBytes, STORAGE | COPY_SRC);
      const flags = buffer(per * 4, STORAGE | COPY_SRC);
      const entries: GPUBindGroupEntry[] = [params, ptsBuf, cvBuf, triBuf, out, flags].map((b, i) => ({ binding: i, resource: { buffer: b } }));
      entries.push({ binding: 6, resource: { buffer: buffer(t.faces.byteLength, S, t.faces as Float32Array<ArrayBuffer>) } });
      const pipe = this.pipes.get(kind)!;
      const group = dev.createBindGroup({ layout: pipe.getBindGroupLayout(0), entries });
      const jobs: { start: number; count: number; back: GPUBuffer }[] = [];
      for (let start = 0; start < rows; start += per) {
        const count = Math.min(per, rows - start);
        const p = new ArrayBuffer(48);
        new Uint32Array(p, 0, 4).set([count, start, nv, nf]);
        new Float32Array(p, 16, 5).set([t.diag, th.epsV, th.nearDet, th.nearEdge, th.graze]);
        dev.queue.writeBuffer(params, 0, p);
        const back = buffer(count * cols * 4 + count * 4, MAP_READ | COPY_DST);
        const enc = dev.createCommandEncoder();
        const pass = enc.beginComputePass();
        pass.setPipeline(pipe);
        pass.setBindGroup(0, group);
        pass.dispatchWorkgroups(Math.ceil(count / WORKGROUP));
        pass.end();
        // The shader's stride is `count`: the first count·cols floats are this dispatch's rows.
        enc.copyBufferToBuffer(out, 0, back, 0, count * cols * 4);
        enc.copyBufferToBuffer(flags, 0, back, count * cols * 4, count * 4);
        dev.queue.submit([enc.finish()]);
        jobs.push({ start, count, back });
      }
      const chunks: ChunkWeights[] = [];
      const redo: number[] = [];
      const byCode = [0, 0, 0, 0, 0, 0];
      for (const [k, j] of jobs.entries()) {
        await j.back.mapAsync(MAP_MODE_READ);
        if (this.cancelled) throw new CancelledError();
        const data = j.back.getMappedRange();
        chunks.push({ weights: new Float32Array(data.slice(0, j.count * cols * 4)), start: j.start, rows: j.count, cols });
        const f = new Uint32Array(data, j.count * cols * 4, j.count);
        for (let r = 0; r < j.count; r++)
          if (f[r]) {
            redo.push(j.start + r);
            byCode[Math.min(f[r], 5)]++;
          }
        j.back.unmap();
        onProgress?.((k + 1) / jobs.length);
      }
      const [, vertex, plane, edge, sum, outside] = byCode;
      const reasons = { vertex, plane, edge, sum, outside };
      return { weights: assemble(chunks, rows, cols), rows, cols, redo: Uint32Array.from(redo), reasons, dispatches: jobs.length, rowsPerDispatch: per };
    } finally {
      for (const b of made) b.destroy();
    }
  }
}
