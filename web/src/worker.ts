// The geometry worker: hosts the wasm core and runs every heavy computation off the UI thread.

import init, * as wasm from '../pkg/cagelab_web.js';
import type { Request } from './protocol';
import { zipSync } from 'fflate';

type Ctx = { postMessage(m: unknown, transfer?: Transferable[]): void; onmessage: ((e: MessageEvent) => void) | null };
const ctx = self as unknown as Ctx;

type ExportArgs = {
  meshBytes: ArrayBuffer;
  meshName: string;
  weights: Float32Array | null;
  kind: string;
  rest: Float64Array;
  sizes: Uint32Array;
  indices: Uint32Array;
  times: Float64Array;
  poses: Float64Array;
};

/** The leading arguments exportGlb and exportFrames share. */
function exportInputs(a: ExportArgs) {
  return [new Uint8Array(a.meshBytes), a.meshName, a.weights ?? undefined, a.kind, a.rest, a.sizes, a.indices, a.times, a.poses] as const;
}

type Handler = (args: any, progress: (f: number, label?: string) => void) => { result: unknown; transfer?: Transferable[] };

/** Buffers of the typed arrays in `o` (one level deep), to transfer instead of copy. */
function buffersOf(o: Record<string, unknown>): Transferable[] {
  return Object.values(o)
    .filter((v): v is ArrayBufferView => ArrayBuffer.isView(v))
    .map((v) => v.buffer as ArrayBuffer);
}

const handlers: Record<string, Handler> = {
  parseMesh(args: { bytes: ArrayBuffer; name: string }, progress) {
    progress(0, 'Parsing');
    const r = wasm.parseMesh(new Uint8Array(args.bytes), args.name) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  parseCage(args: { bytes: ArrayBuffer; name: string; meshBytes?: ArrayBuffer; meshName?: string }) {
    const r = wasm.parseCage(
      new Uint8Array(args.bytes),
      args.name,
      args.meshBytes ? new Uint8Array(args.meshBytes) : undefined,
      args.meshName,
    ) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  bindWeights(
    args: { meshBytes: ArrayBuffer; meshName: string; positions: Float64Array; sizes: Uint32Array; indices: Uint32Array; kind: string },
    progress,
  ) {
    const r = wasm.bindWeights(
      new Uint8Array(args.meshBytes),
      args.meshName,
      args.positions,
      args.sizes,
      args.indices,
      args.kind,
      (f: number) => progress(f, 'Binding'),
    ) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  setBindPoints(args: { points: Float64Array }) {
    return { result: wasm.setBindPoints(args.points) };
  },
  bindRows(
    args: { positions: Float64Array; sizes: Uint32Array; indices: Uint32Array; kind: string; start: number; end: number },
    progress,
  ) {
    const r = wasm.bindRows(args.positions, args.sizes, args.indices, args.kind, args.start, args.end, (f: number) =>
      progress(f, 'Binding'),
    ) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  weightsText(args: { weights: Float32Array; rows: number; cols: number }) {
    return { result: wasm.weightsText(args.weights, args.rows, args.cols) };
  },
  parseWeights(args: { text: string; rows: number; cols: number; kind: string }) {
    const w = wasm.parseWeights(args.text, args.rows, args.cols, args.kind);
    return { result: w, transfer: [w.buffer as ArrayBuffer] };
  },
  benchBind(args: { meshBytes: ArrayBuffer; meshName: string; cageBytes: ArrayBuffer; cageName: string; green: boolean }) {
    return {
      result: wasm.benchBind(new Uint8Array(args.meshBytes), args.meshName, new Uint8Array(args.cageBytes), args.cageName, args.green),
    };
  },
  cageText(args: { positions: Float64Array; sizes: Uint32Array; indices: Uint32Array; format: string }) {
    return { result: wasm.cageText(args.positions, args.sizes, args.indices, args.format) };
  },
  autoSkeleton(args: { meshBytes: ArrayBuffer; meshName: string; resolution: number; prune: number }, progress) {
    const r = wasm.autoSkeleton(new Uint8Array(args.meshBytes), args.meshName, args.resolution, args.prune, (f: number) =>
      progress(f, 'Skeleton'),
    ) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  parseSkeleton(args: { bytes: ArrayBuffer; name: string; meshBytes: ArrayBuffer; meshName: string }) {
    const r = wasm.parseSkeleton(new Uint8Array(args.bytes), args.name, new Uint8Array(args.meshBytes), args.meshName) as Record<
      string,
      unknown
    >;
    return { result: r, transfer: buffersOf(r) };
  },
  fieldBuild(args: { meshBytes: ArrayBuffer; meshName: string; nodes: Float64Array; edges: Uint32Array }, progress) {
    return {
      result: wasm.fieldBuild(new Uint8Array(args.meshBytes), args.meshName, args.nodes, args.edges, (f: number) => progress(f, 'Field')),
    };
  },
  cageBase(
    args: { meshBytes: ArrayBuffer; meshName: string; nodes: Float64Array; edges: Uint32Array; radii: Float64Array; bending: Float64Array; sides: number; symmetry: string },
    progress,
  ) {
    const r = wasm.cageBase(
      new Uint8Array(args.meshBytes),
      args.meshName,
      args.nodes,
      args.edges,
      args.radii,
      args.bending,
      args.sides,
      args.symmetry,
      (f: number) => progress(f, 'Cage'),
    ) as Record<string, unknown>;
    return { result: r };
  },
  fieldSlice(args: { axis: number; t: number; res: number }) {
    const r = wasm.fieldSlice(args.axis, args.t, args.res) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  fieldTrace(args: { p: number[] }) {
    const r = wasm.fieldTrace(args.p[0], args.p[1], args.p[2]) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  skeletonFromArrays(args: { nodes: Float64Array; edges: Uint32Array; radii: Float64Array; meshBytes: ArrayBuffer; meshName: string }) {
    const r = wasm.skeletonFromArrays(args.nodes, args.edges, args.radii, new Uint8Array(args.meshBytes), args.meshName) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  animText(args: { times: Float64Array; offsets: Float64Array; cageVertices: number }) {
    return { result: wasm.animText(args.times, args.offsets, args.cageVertices) };
  },
  parseAnim(args: { text: string; cageVertices: number }) {
    const r = wasm.parseAnim(args.text, args.cageVertices) as Record<string, unknown>;
    return { result: r, transfer: buffersOf(r) };
  },
  exportGlb(args: ExportArgs & { interp: string; withCage: boolean }, progress) {
    const b = wasm.exportGlb(
      ...exportInputs(args),
      args.interp,
      args.withCage,
      (f: number) => progress(f, 'glTF'),
    );
    return { result: b, transfer: [b.buffer as ArrayBuffer] };
  },
  exportFrames(args: ExportArgs & { format: string; prefix: string }, progress) {
    const files = wasm.exportFrames(
      ...exportInputs(args),
      args.format,
      args.prefix,
      (f: number) => progress(f, 'Frames'),
    ) as { name: string; bytes: Uint8Array }[];
    // Zipped here, off the UI thread (frames of a big character run to tens of MB).
    const zip = zipSync(Object.fromEntries(files.map((f) => [f.name, f.bytes])), { level: 6 });
    return { result: { zip, count: files.length }, transfer: [zip.buffer as ArrayBuffer] };
  },
  debugPanic() {
    wasm.debug_panic();
    return { result: null };
  },
};

const ready = init().then(
  () => ctx.postMessage({ kind: 'ready' }),
  (e) => {
    ctx.postMessage({ kind: 'init-error', error: String(e) });
    throw e;
  },
);

ctx.onmessage = async (e: MessageEvent) => {
  const req = e.data as Request;
  try {
    await ready;
  } catch {
    return;
  }
  const progress = (fraction: number, label?: string) => ctx.postMessage({ id: req.id, kind: 'progress', fraction, label });
  const h = handlers[req.op];
  if (!h) {
    ctx.postMessage({ id: req.id, kind: 'error', error: `unknown operation ${req.op}`, panic: false });
    return;
  }
  try {
    const { result, transfer } = h(req.args, progress);
    ctx.postMessage({ id: req.id, kind: 'ok', result }, transfer ?? []);
  } catch (err) {
    let panic: string | undefined;
    try {
      panic = wasm.last_panic() ?? undefined;
    } catch {
      /* instance unusable */
    }
    const trap = err instanceof WebAssembly.RuntimeError;
    const message = panic
      ? `Internal error (Rust panic): ${panic}`
      : trap
        ? `Internal error: ${(err as Error).message}`
        : err instanceof Error
          ? err.message
          : String(err);
    ctx.postMessage({ id: req.id, kind: 'error', error: message, panic: !!panic || trap });
  }
};
