// The geometry worker: hosts the wasm core and runs every heavy computation off the UI thread.

import init, * as wasm from '../pkg/cagelab_web.js';
import type { ArgsOf, ExportArgs, OpName, Plain, Request, ResultOf } from './protocol';
import { plain } from './plain';
import { zipSync } from 'fflate';
import { decodeShareNative, ShareLinkError } from './share';
import { readProjectFile } from './project-file';

type Ctx = { postMessage(m: unknown, transfer?: Transferable[]): void; onmessage: ((e: MessageEvent) => void) | null };
const ctx = self as unknown as Ctx;

/** The core's input for exportGlb and exportFrames. */
function exportInput(a: ExportArgs): wasm.ExportInput {
  return { ...a, meshBytes: new Uint8Array(a.meshBytes) };
}

type Progress = (f: number, label?: string) => void;
type Out<K extends OpName> = { result: ResultOf<K>; transfer?: Transferable[] };

/** Progress labelled by stage, as the cage ops (core/wasm/src/cage_gen.rs, cage_valid.rs) call it. */
const staged = (progress: Progress) => (f: number, stage: string) => progress(f, stage);
/** One handler per op of the protocol, typed by it. */
type Handlers = {
  [K in OpName]: (args: ArgsOf<K>, progress: Progress) => Out<K> | Promise<Out<K>>;
};

/** Ops that need no wasm: they start at once, not after the module has compiled (a share link
 * opened with the page is refused or read while the core is still loading). */
const WITHOUT_WASM: ReadonlySet<string> = new Set<OpName>(['decodeShare', 'readProjectFile']);

/** Buffers of the typed arrays in `o` (one level deep), to transfer instead of copy. */
function buffersOf(o: object): Transferable[] {
  return Object.values(o)
    .filter((v): v is ArrayBufferView => ArrayBuffer.isView(v))
    .map((v) => v.buffer as ArrayBuffer);
}

/** A core result as a plain object, with its typed arrays transferred. */
function out<T>(r: T): { result: Plain<T>; transfer: Transferable[] } {
  const result = plain(r);
  return { result, transfer: buffersOf(result as object) };
}

const handlers: Handlers = {
  parseMesh(args, progress) {
    progress(0, 'Parsing');
    return out(wasm.parseMesh(new Uint8Array(args.bytes), args.name));
  },
  parseCage(args) {
    const mesh = args.meshBytes ? new Uint8Array(args.meshBytes) : undefined;
    return out(wasm.parseCage(new Uint8Array(args.bytes), args.name, mesh, args.meshName));
  },
  setBindPoints(args) {
    return { result: wasm.setBindPoints(args.points) };
  },
  bindRows(args, progress) {
    return out(wasm.bindRows(args.cage, args.kind, args.start, args.end, (f: number) => progress(f, 'Binding')));
  },
  bindPicked(args, progress) {
    return out(wasm.bindPicked(args.cage, args.kind, args.rows, (f: number) => progress(f, 'Binding')));
  },
  gpuTables(args) {
    return out(wasm.gpuTables(args.cage));
  },
  weightsText(args) {
    return { result: wasm.weightsText(args.weights, args.rows, args.cols) };
  },
  parseWeights(args) {
    const w = wasm.parseWeights(args.text, args.rows, args.cols, args.kind);
    return { result: w, transfer: [w.buffer as ArrayBuffer] };
  },
  benchBind(args) {
    const r = wasm.benchBind(new Uint8Array(args.meshBytes), args.meshName, new Uint8Array(args.cageBytes), args.cageName, args.green);
    return out(r);
  },
  cageText(args) {
    return { result: wasm.cageText(args.cage, args.format) };
  },
  autoSkeleton(args, progress) {
    const p = (f: number) => progress(f, 'Skeleton');
    return out(wasm.autoSkeleton(new Uint8Array(args.meshBytes), args.meshName, args.resolution, args.prune, p));
  },
  parseSkeleton(args) {
    return out(wasm.parseSkeleton(new Uint8Array(args.bytes), args.name, new Uint8Array(args.meshBytes), args.meshName));
  },
  fieldBuild(args, progress) {
    const p = (f: number) => progress(f, 'Field');
    return out(wasm.fieldBuild(new Uint8Array(args.meshBytes), args.meshName, args.nodes, args.edges, p));
  },
  cageBase(args, progress) {
    return out(wasm.cageGen(args, staged(progress)));
  },
  cageSections(args, progress) {
    return out(wasm.cageSections(args, staged(progress)));
  },
  cageValidity(args) {
    return { result: wasm.cageValidity(args.cage, new Uint8Array(args.meshBytes), args.meshName) };
  },
  autoCage(args, progress) {
    return out(wasm.autoCage(new Uint8Array(args.meshBytes), args.meshName, staged(progress)));
  },
  fieldSlice(args) {
    return out(wasm.fieldSlice(args.axis, args.t, args.res));
  },
  fieldTrace(args) {
    return out(wasm.fieldTrace(args.p[0], args.p[1], args.p[2]));
  },
  skeletonText(args) {
    return { result: wasm.skeletonText(args.nodes, args.edges, args.format) };
  },
  skeletonFromArrays(args) {
    return out(wasm.skeletonFromArrays(args.nodes, args.edges, args.radii, new Uint8Array(args.meshBytes), args.meshName));
  },
  animText(args) {
    return { result: wasm.animText(args.times, args.offsets, args.cageVertices) };
  },
  parseAnim(args) {
    return out(wasm.parseAnim(args.text, args.cageVertices));
  },
  exportGlb(args, progress) {
    const b = wasm.exportGlb(exportInput(args), args.interp, args.withCage, (f: number) => progress(f, 'glTF'));
    return { result: b, transfer: [b.buffer as ArrayBuffer] };
  },
  exportFrames(args, progress) {
    const files = plain(wasm.exportFrames(exportInput(args), args.format, args.prefix, (f: number) => progress(f, 'Frames')));
    // Zipped here, off the UI thread (frames of a big character run to tens of MB).
    const zip = zipSync(Object.fromEntries(files.map((f) => [f.name, f.bytes])), { level: 6 });
    return { result: { zip, count: files.length }, transfer: [zip.buffer as ArrayBuffer] };
  },
  // Untrusted containers are unpacked here, off the UI thread, with their size limits.
  async decodeShare(args) {
    try {
      return { result: { project: await decodeShareNative(args.fragment) } };
    } catch (e) {
      if (e instanceof ShareLinkError) return { result: { error: e.message } };
      throw e;
    }
  },
  readProjectFile(args) {
    const f = readProjectFile(new Uint8Array(args.bytes));
    return { result: f, transfer: f.model ? [f.model.bytes.buffer as ArrayBuffer] : [] };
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
    if (!WITHOUT_WASM.has(req.op)) await ready;
  } catch {
    return;
  }
  const progress = (fraction: number, label?: string) => ctx.postMessage({ id: req.id, kind: 'progress', fraction, label });
  type Any = (a: unknown, p: Progress) => { result: unknown; transfer?: Transferable[] } | Promise<{ result: unknown; transfer?: Transferable[] }>;
  const h = Object.hasOwn(handlers, req.op) ? (handlers[req.op] as Any) : null;
  if (!h) {
    ctx.postMessage({ id: req.id, kind: 'error', error: `unknown operation ${req.op}`, panic: false });
    return;
  }
  try {
    const { result, transfer } = await h(req.args, progress);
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
