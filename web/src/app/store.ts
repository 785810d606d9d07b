// The one app state, as plain data, and its subscriptions. Every module that changes the state
// says which parts changed (`set` / `touch`); panels subscribe to the parts they show and redraw
// from the state, so nobody calls another module's refresh. No DOM, no wasm: unit-tested in
// web/tests/store.test.ts.

import { newProject, type Coords, type ModelRef, type Project } from '../project';
import type { BoundKind, CameraValue, MeshInfo, ParsedCage, ParsedMesh, ParsedSkeleton, SkelItem, SkelSub, Weights } from '../protocol';
import type { Sample } from '../samples';

/** Tools (thesis §5.3.2): camera, select, deselect, deform; skeleton edit (issue 6). */
export type Mode = 'camera' | 'select' | 'deselect' | 'deform' | 'skeleton';
export type CompareMode = 'off' | 'coords' | 'cages';
/** Weights bound to a rest cage, per coordinates. */
export type WeightCache = Partial<Record<BoundKind, Weights>>;

export type ModelState = {
  name: string;
  info: MeshInfo;
  loadMs: number;
  /** A copy of the file, so the worker can be given the character again after a restart. */
  bytes: ArrayBuffer;
  /** #V×3 positions (the bind pool keeps them per model: the same array object). */
  points: Float64Array;
  ref: ModelRef;
  /** SHA-256 of `bytes`, null without WebCrypto or for a sample. */
  hash: string | null;
  /** The parsed mesh, to show it again (the right view of a split). */
  mesh: ParsedMesh;
};
export type CageState = { name: string; parsed: ParsedCage };
/** A skeleton and its document (nodes, edges, radii, bending nodes, outside flags). An edit
 * replaces `parsed` and keeps the object; a new skeleton is a new object (app/skeleton.ts). */
export type SkeletonState = { name: string; parsed: ParsedSkeleton };

/** Display settings, keyed by the ids of their inputs (as projects store them). */
export type Display = {
  shading: string;
  'show-mesh': boolean;
  wireframe: boolean;
  color: string;
  opacity: string;
  'show-cage': boolean;
  'handle-size': string;
  'show-skeleton': boolean;
  'show-weights': boolean;
};

export function defaultDisplay(): Display {
  return {
    shading: 'smooth',
    'show-mesh': true,
    wireframe: false,
    color: '#ccc2b3',
    opacity: '1',
    'show-cage': true,
    'handle-size': '0.005',
    'show-skeleton': true,
    'show-weights': false,
  };
}

/** The camera before any character is framed (core/render's `Camera::default`). */
export function defaultCameraValue(): CameraValue {
  return { target: [0, 0, 0], distance: 3, yaw: 0, pitch: 0, fovY: (40 * Math.PI) / 180, sceneRadius: 1 };
}

/** Display settings from a stored project: known keys with values of the right type only. */
export function mergeDisplay(base: Display, d: unknown): Display {
  const out: Display = { ...base };
  if (!d || typeof d !== 'object') return out;
  const rec = out as Record<string, string | boolean>;
  for (const [k, v] of Object.entries(d as Record<string, unknown>)) {
    if (!(k in base)) continue;
    const want = typeof rec[k];
    if (typeof v !== want) continue;
    if (typeof v === 'string' && v.length > 32) continue;
    rec[k] = v as string | boolean;
  }
  return out;
}

export type CompareState = {
  mode: CompareMode;
  coords2: BoundKind;
  cage2: CageState | null;
  weights2: WeightCache;
  /** The view that last got pointer input; in two-cages mode edits go to it. */
  active: 'left' | 'right';
  /** The coordinates the right view is bound with ('' none). */
  bound2: string;
  /** The right view's own cage's selected handles (two-cages mode; see AppState.selection). */
  selection2: Uint8Array;
};

export type AppState = {
  model: ModelState | null;
  cage: CageState | null;
  coords: Coords;
  /** Weights bound to the current rest cage. */
  weights: WeightCache;
  /** The coordinates whose weights the left view was given ('' none): what the character is drawn
   * deformed with. Set where the viewer is given weights or loses them (new character, cage, Rebind). */
  bound: BoundKind | '';
  skeleton: SkeletonState | null;
  /** The Skeleton tool's selection (a node, a branch or a bending node of store.skeleton). */
  skeletonSelection: SkelItem | null;
  /** What the pointer is over in the Skeleton tool (drawn highlighted). */
  skeletonHover: SkelItem | null;
  /** The Skeleton tool's sub-mode (keys 1 / 2). */
  skeletonSub: SkelSub;
  /** A drag in progress in the Skeleton tool: the document as dragged (drawn, and previewed by the
   * Cage generation panel); `skeleton` keeps the one before until the release commits it. */
  skeletonDrag: ParsedSkeleton | null;
  /** Whether the worker holds a field for the current character and skeleton. */
  field: boolean;
  compare: CompareState;
  /** The project's identity and animation; the rest of a Project is the state above. */
  project: Project;
  display: Display;
  /** The one camera (both views of a split draw it); moved by the core's pure camera moves
   * (app/camera.ts), given to the viewers, never read back from them. */
  camera: CameraValue;
  /** The Camera panel's saved view. */
  savedCamera: CameraValue | null;
  mode: Mode;
  /** The selected cage handles, #C flags (1 = selected), of the cage (both views in
   * two-coordinates mode). The app's: the viewers are given it to draw and to pose with, never
   * asked for it. A new cage starts with none. */
  selection: Uint8Array;
  /** The cage as posed, #C×3 (the left view's; both views' in two-coordinates mode). The app's:
   * edits ask the core for the next pose (app/pose.ts), the viewers are given it to draw. */
  pose: Float64Array;
  /** The right view's own cage as posed (two-cages mode). */
  pose2: Float64Array;
  /** Lock cage: no pose edit starts. */
  locked: boolean;
  /** The app's one undo history (Ctrl+Z / Ctrl+Shift+Z): pose edits of either view, cage
   * replacements and skeleton edits, in the order they happened (app/undo.ts). */
  history: History<Step>;
  /** Counts cage edits and selection changes (panels that show the pose subscribe to it). */
  edits: number;
  samples: Sample[];
  backend: string;
  /** A project waiting for its local model file (from a share link or a project without it). */
  pending: Project | null;
  /** True while a project is being restored: its own steps must not be saved half-way. */
  restoring: boolean;
  /** When the project was last saved in this browser (ms), 0 never. */
  savedAt: number;
  /** The keyboard-and-mouse help overlay is open. */
  help: boolean;
  /** The panels drawer is open (narrow screens; see narrow.ts). */
  drawer: boolean;
  /** The project a load last set aside when it started a new one (the Project panel offers it). */
  forked: Fork | null;
};

/** A project kept as it was when a load started a new one; `id` empty when it could not be saved. */
export type Fork = { id: string; name: string; keys: number; cage: boolean };

export type Key = keyof AppState;
export type Listener<S> = (state: S, changed: ReadonlySet<keyof S>) => void;

export function initialState(): AppState {
  return {
    model: null,
    cage: null,
    coords: 'mvc',
    weights: {},
    bound: '',
    skeleton: null,
    skeletonSelection: null,
    skeletonHover: null,
    skeletonSub: 'bending',
    skeletonDrag: null,
    field: false,
    compare: { mode: 'off', coords2: 'green', cage2: null, weights2: {}, active: 'left', bound2: '', selection2: new Uint8Array(0) },
    project: newProject(),
    display: defaultDisplay(),
    camera: defaultCameraValue(),
    savedCamera: null,
    mode: 'camera',
    selection: new Uint8Array(0),
    pose: new Float64Array(0),
    pose2: new Float64Array(0),
    locked: false,
    history: new History<Step>(200),
    edits: 0,
    samples: [],
    backend: '',
    pending: null,
    restoring: false,
    savedAt: 0,
    help: false,
    drawer: false,
    forked: null,
  };
}

/** A pose before an edit, and whose it is (`pose`: the cage; `pose2`: the right view's own cage). */
export type PoseStep = { key: 'pose' | 'pose2'; pose: Float64Array };
/** The cage a generated one replaced (Generate, Auto cage): undo brings it back. */
export type CageStep = { key: 'cage'; cage: CageState | null };
/** The skeleton's document before an edit (the steps of a replaced skeleton are dropped). */
export type SkeletonStep = { key: 'skeleton'; parsed: ParsedSkeleton };
/** One undo step of the app's history. */
export type Step = PoseStep | CageStep | SkeletonStep;

/** What `state` has now of the kind `step` records (what undo keeps for redo, and back). */
export function stepNow(state: AppState, step: Step): Step {
  if (step.key === 'cage') return { key: 'cage', cage: state.cage };
  if (step.key === 'skeleton') return { key: 'skeleton', parsed: state.skeleton?.parsed ?? step.parsed };
  return { key: step.key, pose: state[step.key] };
}

/** Snapshot undo / redo (like core/edit's History): the state before each edit is pushed; undo
 * gives it back and keeps the current one for redo. At most `limit` undo steps. */
export class History<T> {
  private undos: T[] = [];
  private redos: T[] = [];
  constructor(readonly limit: number) {}

  /** Record the state before an edit; clears redo. */
  push(before: T): void {
    this.undos.push(before);
    this.redos = [];
    if (this.undos.length > this.limit) this.undos.shift();
  }

  /** The state to go back to, or null; `current(prev)` is the state now, of the same kind as `prev`. */
  undo(current: (prev: T) => T): T | null {
    const prev = this.undos.pop();
    if (prev === undefined) return null;
    this.redos.push(current(prev));
    return prev;
  }

  redo(current: (next: T) => T): T | null {
    const next = this.redos.pop();
    if (next === undefined) return null;
    this.undos.push(current(next));
    return next;
  }

  /** Forget the steps for which `gone` holds (e.g. the poses of a cage that was replaced). */
  drop(gone: (step: T) => boolean): void {
    this.undos = this.undos.filter((x) => !gone(x));
    this.redos = this.redos.filter((x) => !gone(x));
  }

  get canUndo(): boolean {
    return this.undos.length > 0;
  }

  get canRedo(): boolean {
    return this.redos.length > 0;
  }
}

/** `flags` with the handles `indices` selected (op 'add') or not ('remove'), as a new array;
 * indices out of range are ignored. `changed` counts the flags that changed. */
export function applySelection(flags: Uint8Array, indices: ArrayLike<number>, op: 'add' | 'remove'): { flags: Uint8Array; changed: number } {
  const out = flags.slice();
  const v = op === 'add' ? 1 : 0;
  let changed = 0;
  for (let k = 0; k < indices.length; k++) {
    const i = indices[k];
    if (Number.isInteger(i) && i >= 0 && i < out.length && out[i] !== v) {
      out[i] = v;
      changed++;
    }
  }
  return { flags: out, changed };
}

/** The A key: everything selected when nothing is, else nothing. */
export function toggleAll(flags: Uint8Array): Uint8Array {
  return new Uint8Array(flags.length).fill(selectedCount(flags) === 0 ? 1 : 0);
}

export function selectedCount(flags: Uint8Array): number {
  let n = 0;
  for (const f of flags) n += f ? 1 : 0;
  return n;
}

/** Flags for `n` handles with `indices` selected (a stored selection; bad indices dropped). */
export function selectionFrom(n: number, indices: ArrayLike<number>): Uint8Array {
  return applySelection(new Uint8Array(n), indices, 'add').flags;
}

/** The selected handles' indices, in order. */
export function selectedIndices(flags: Uint8Array): number[] {
  const out: number[] = [];
  flags.forEach((f, i) => f && out.push(i));
  return out;
}

/** A state object with subscriptions. Changes inside `batch` are announced once, at its end. */
export class Store<S extends object = AppState> {
  private listeners: { keys: ReadonlySet<keyof S> | null; fn: Listener<S> }[] = [];
  private depth = 0;
  private flushing = false;
  private changed = new Set<keyof S>();

  constructor(readonly state: S) {}

  /** Assign `patch` and announce its keys. */
  set(patch: Partial<S>): void {
    Object.assign(this.state, patch);
    this.touch(...(Object.keys(patch) as (keyof S)[]));
  }

  /** Announce that `keys` changed in place (e.g. a key added to `project.anim`). */
  touch(...keys: (keyof S)[]): void {
    for (const k of keys) this.changed.add(k);
    if (this.depth === 0 && !this.flushing) this.flush();
  }

  /** Run `f`, announcing all its changes once afterwards. */
  batch<T>(f: () => T): T {
    this.depth++;
    try {
      return f();
    } finally {
      this.depth--;
      if (this.depth === 0 && !this.flushing) this.flush();
    }
  }

  /** Call `fn` after any change to one of `keys` (every change when omitted). Returns unsubscribe. */
  subscribe(keys: (keyof S)[] | null, fn: Listener<S>): () => void {
    const entry = { keys: keys ? new Set(keys) : null, fn };
    this.listeners.push(entry);
    return () => {
      this.listeners = this.listeners.filter((l) => l !== entry);
    };
  }

  private flush(): void {
    // Listeners may change the state again: those changes are announced in further rounds (a
    // listener that always changes what it listens to is cut off after 16).
    this.flushing = true;
    try {
      for (let round = 0; this.changed.size && round < 16; round++) {
        const changed = this.changed;
        this.changed = new Set();
        for (const l of [...this.listeners]) {
          if (!l.keys || [...changed].some((k) => l.keys!.has(k))) l.fn(this.state, changed);
        }
      }
    } finally {
      this.changed.clear();
      this.flushing = false;
    }
  }
}
