// Messages between the UI thread and the geometry workers: one typed op map. `Ops[K]` gives the
// arguments and the result of operation K, so `worker.run('parseMesh', …)` is checked at compile
// time and needs no cast; worker.ts implements exactly these ops.

import type * as core from '../pkg/cagelab_web.js';
import type { CageArrays } from '../pkg/cagelab_web.js';
import type { Coords, Interp, Project } from './project';
import type { ProjectFile } from './project-file';

/** A cage as it crosses to the core (declared in Rust: core/wasm/src/cage_arg.rs): rest positions
 * #C×3, polygon sizes #P, flat polygon indices. */
export type { CageArrays };
/** The app's camera (core/wasm/src/camera.rs), a plain value. */
export type { CameraValue, CameraInput } from '../pkg/cagelab_web.js';

/** The coordinates that bind a cage (Coords without "none"). */
export type BoundKind = Exclude<Coords, 'none'>;

/** A result class of the core (core/wasm/src/results.rs, declared in web/pkg) as the plain object
 * the worker posts (`plain()` in worker.ts): its fields, nested results plain too, Rust's None as
 * null. A field renamed or retyped in Rust changes these types, so the front end's build breaks. */
export type Plain<T> = T extends ArrayBufferView | string | number | boolean | null
  ? T
  : T extends undefined
    ? null
    : T extends readonly (infer U)[]
      ? Plain<U>[]
      : { -readonly [K in keyof T as T[K] extends (...a: never[]) => unknown ? never : K]: Plain<T[K]> };

export type MeshInfo = Plain<core.MeshInfo>;
/** A parsed character: #V×6 (position, normal) f32 for drawing, #F×3 triangles, #E×2 edges, #V×3
 * f64 positions (for binding), bbox (min xyz, max xyz). */
export type ParsedMesh = Plain<core.ParsedMesh>;
/** A parsed cage (its CageArrays and facts); `outside` counts character vertices outside it (null: no character). */
export type ParsedCage = Plain<core.ParsedCage>;

/** A validity report's figures (core/wasm/src/reports.rs, the CLI's `--report` fields; offender
 * lists capped at `lists_capped_at`, counts exact): a plain object already (tsify), None as null. */
export type { ValidityReport } from '../pkg/cagelab_web.js';

/** Column-major f32 weights (cols × rows). */
export type Weights = { weights: Float32Array; rows: number; cols: number; bind?: BindPath };
/** How a binding was computed: on the GPU (with `cpuRows` flagged rows redone in the worker pool)
 * or in the pool alone; `ms` wall time, `note` why the GPU was not used. */
export type BindPath = {
  path: 'gpu' | 'cpu';
  ms: number;
  cpuRows?: number;
  dispatches?: number;
  rowsPerDispatch?: number;
  gpuMs?: number;
  adapter?: string;
  note?: string;
};
/** A range of rows from one bind worker. */
export type WeightChunk = Plain<core.WeightChunk>;
/** A chunk's weights and place, without the worker's stage times (what `assemble` takes). */
export type ChunkWeights = Omit<WeightChunk, 'times'>;

/** A skeleton document: what the worker returns, what the app keeps (store.skeleton.parsed) and
 * what each skeleton edit returns (core/wasm/src/skeleton_edit.rs). `bendingParams`: #B×2 (branch
 * id, t = arc-length fraction along the branch), same order as `bending`. The project's stored
 * form is `SkeletonData` in project.ts (plain arrays). */
export type ParsedSkeleton = Plain<core.ParsedSkeleton>;
/** A node, a branch or a bending node of a skeleton; the Skeleton tool's sub-mode. */
export type SkelItem = core.SkelItem;
export type SkelSub = core.SkelSub;

export type SliceData = Plain<core.SliceData>;

/** The character file, for ops that need the whole mesh (the worker keeps no character). */
export type MeshFile = { meshBytes: ArrayBuffer; meshName: string };

/** What an export needs: the character, its weights (null: computed in the worker), the rest cage
 * and the keys (times #K, absolute poses K×C×3). */
export type ExportArgs = MeshFile & {
  /** Column-major cols × rows, or null to bind in the worker. */
  weights: Float32Array | null;
  kind: Coords;
  cage: CageArrays;
  times: Float64Array;
  poses: Float64Array;
};

type Op<A, R> = { args: A; result: R };

/** The Cage generation panel's inputs (declared in Rust: core/wasm/src/cage_gen.rs). */
export type CageGenArgs = core.CageGenArgs;

/** Every worker operation: its arguments and its result. */
export type Ops = {
  parseMesh: Op<{ bytes: ArrayBuffer; name: string }, ParsedMesh>;
  parseCage: Op<{ bytes: ArrayBuffer; name: string; meshBytes?: ArrayBuffer; meshName?: string }, ParsedCage>;
  setBindPoints: Op<{ points: Float64Array }, number>;
  bindRows: Op<{ cage: CageArrays; kind: BoundKind; start: number; end: number }, WeightChunk>;
  /** Only the listed rows (the ones a GPU bind flagged), column-major cols × rows.length. */
  bindPicked: Op<{ cage: CageArrays; kind: BoundKind; rows: Uint32Array }, WeightChunk>;
  /** The cage's tables for the compute-shader bind (gpu-bind.ts). */
  gpuTables: Op<{ cage: CageArrays }, Plain<core.GpuTables>>;
  weightsText: Op<Weights, string>;
  parseWeights: Op<{ text: string; rows: number; cols: number; kind: BoundKind }, Float32Array>;
  benchBind: Op<{ meshBytes: ArrayBuffer; meshName: string; cageBytes: ArrayBuffer; cageName: string; green: boolean }, Plain<core.BenchBind>>;
  cageText: Op<{ cage: CageArrays; format: string }, string>;
  autoSkeleton: Op<MeshFile & { resolution: number; prune: number }, ParsedSkeleton>;
  parseSkeleton: Op<MeshFile & { bytes: ArrayBuffer; name: string }, ParsedSkeleton>;
  skeletonFromArrays: Op<MeshFile & { nodes: Float64Array; edges: Uint32Array; radii: Float64Array }, ParsedSkeleton>;
  skeletonText: Op<{ nodes: Float64Array; edges: Uint32Array; format: string }, string>;
  fieldBuild: Op<MeshFile & { nodes: Float64Array; edges: Uint32Array }, Plain<core.FieldBuilt>>;
  fieldSlice: Op<{ axis: number; t: number; res: number }, SliceData>;
  cageBase: Op<
    CageGenArgs,
    Plain<core.CageBase>
  >;
  /** The sections cageBase would cut (the panel's preview while adjusting), without the cage. */
  cageSections: Op<
    CageGenArgs,
    Plain<core.CageSections>
  >;
  /** The validity report (core/cage/src/validity.rs) of a cage around the character. */
  cageValidity: Op<MeshFile & { cage: CageArrays }, core.ValidityReport>;
  /** Auto cage: skeleton → bending nodes → field → base complex → pre-inflation → inflation →
   * validity; progress is labelled by stage. `report` is the cage's validity report. */
  autoCage: Op<MeshFile, Plain<core.AutoCage>>;
  fieldTrace: Op<{ p: number[] }, Plain<core.FieldTrace>>;
  animText: Op<{ times: Float64Array; offsets: Float64Array; cageVertices: number }, string>;
  parseAnim: Op<{ text: string; cageVertices: number }, Plain<core.ParsedAnim>>;
  exportGlb: Op<ExportArgs & { interp: Interp; withCage: boolean }, Uint8Array>;
  exportFrames: Op<ExportArgs & { format: string; prefix: string }, { zip: Uint8Array; count: number }>;
  /** A share-link fragment inflated and checked off the UI thread (a bomb stops at the cap). */
  decodeShare: Op<{ fragment: string }, { project?: Project; error?: string }>;
  /** A .cagelab zip unpacked entry by entry against its size limits. */
  readProjectFile: Op<{ bytes: ArrayBuffer }, ProjectFile>;
  debugPanic: Op<null, null>;
};
export type OpName = keyof Ops;
export type ArgsOf<K extends OpName> = Ops[K]['args'];
export type ResultOf<K extends OpName> = Ops[K]['result'];

/** What the busy indicator says while an op runs. */
export const OP_LABELS: Partial<Record<OpName | 'bind', string>> = {
  parseMesh: 'Loading mesh…',
  bind: 'Binding coordinates…',
  parseCage: 'Loading cage…',
  autoSkeleton: 'Computing skeleton…',
  fieldBuild: 'Computing field…',
  cageBase: 'Generating cage…',
  cageSections: 'Cutting sections…',
  cageValidity: 'Checking the cage…',
  autoCage: 'Auto cage…',
  fieldSlice: 'Slicing…',
  fieldTrace: 'Tracing…',
  parseSkeleton: 'Loading skeleton…',
  skeletonFromArrays: 'Restoring skeleton…',
  exportGlb: 'Exporting glTF…',
  exportFrames: 'Exporting frames…',
  decodeShare: 'Opening link…',
  readProjectFile: 'Opening project file…',
};

export type Request<K extends OpName = OpName> = { id: number; op: K; args: ArgsOf<K> };
export type Progress = { id: number; kind: 'progress'; fraction: number; label?: string };
export type Reply =
  | { id: number; kind: 'ok'; result: unknown }
  | { id: number; kind: 'error'; error: string; panic: boolean };
export type WorkerMessage = Progress | Reply | { kind: 'ready' } | { kind: 'init-error'; error: string };

/** Thrown (rejected) when the user cancels a task. */
export class CancelledError extends Error {
  constructor() {
    super('Cancelled.');
    this.name = 'CancelledError';
  }
}

/** A Rust panic or trap inside the worker; the worker is restarted afterwards. */
export class WorkerCrashError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'WorkerCrashError';
  }
}
