// The project: everything a user makes, as plain data (Excalidraw style). Stored in IndexedDB,
// written to project files and (compressed) to share links. Pure: no DOM, no wasm.

/** Coordinates a character can be bound with. */
export type BindKind = 'mvc' | 'green' | 'qmvc' | 'harmonic';
export type Coords = BindKind | 'none';
export const BIND_KINDS: readonly BindKind[] = ['mvc', 'green', 'qmvc', 'harmonic'];
/** Names for messages and menus. */
export const COORDS_NAMES: Record<BindKind, string> = { mvc: 'Mean Value', green: 'Green', qmvc: 'QMVC', harmonic: 'Harmonic' };
export type Interp = 'linear' | 'smooth';

/** Where the character comes from. A local file is identified by its SHA-256 content hash. */
export type ModelRef =
  | { kind: 'sample'; id: string; name: string }
  | { kind: 'url'; url: string; name: string }
  | { kind: 'local'; name: string; size: number; hash: string };

/** Cage: rest positions (#C×3 flat), polygon sizes (#P) and flat indices, current pose (#C×3). */
export type CageData = { name: string; rest: number[]; sizes: number[]; indices: number[]; pose: number[] };

/** A keyframe: time in seconds and the cage vertex offsets from the rest cage (#C×3 flat), as in
 * CageLab's animation files (offsets, not positions, so a file round-trips bit for bit). */
export type Keyframe = { time: number; offsets: number[] };

export type AnimData = { keys: Keyframe[]; interp: Interp; loop: boolean; speed: number; time: number };

/** Skeleton: nodes (#N×3), edges (#E×2), radii (#N, may be empty), bending nodes (#B×3) and their
 * (branch, t) parameters (#B×2, may be empty when unknown). */
export type SkeletonData = {
  name: string;
  nodes: number[];
  edges: number[];
  radii: number[];
  bending: number[];
  bendingParams: number[];
};

export type Project = {
  version: 1;
  id: string;
  name: string;
  created: number;
  modified: number;
  model: ModelRef | null;
  /** SHA-256 of the model file's bytes (kept in IndexedDB / the project file), null for none. */
  modelHash: string | null;
  cage: CageData | null;
  coords: Coords;
  /** `cagelab-camera 1 …` text (see core/render/src/camera.rs), or null for "frame the model". */
  camera: string | null;
  anim: AnimData;
  skeleton: SkeletonData | null;
  /** How the work was being looked at, restored on reopening (not part of share links). */
  view?: ViewState;
};

export const TOOLS = ['camera', 'select', 'deselect', 'deform', 'skeleton'] as const;
export type Tool = (typeof TOOLS)[number];
/** The active tool, the selected cage handles (#S indices) and the display settings (input id →
 * value). */
export type ViewState = { tool: Tool; selection: number[]; display: Record<string, string | boolean> };

export function emptyAnim(): AnimData {
  return { keys: [], interp: 'linear', loop: true, speed: 1, time: 0 };
}

export function newProject(name = 'Untitled'): Project {
  const now = Date.now();
  return {
    version: 1,
    id: newId(),
    name,
    created: now,
    modified: now,
    model: null,
    modelHash: null,
    cage: null,
    coords: 'mvc',
    camera: null,
    anim: emptyAnim(),
    skeleton: null,
  };
}

/** A file name without its extension: a project's automatic name ("beast.obj" → "beast"). */
export function fileStem(name: string): string {
  return name.replace(/\.[^.]*$/, '') || name;
}

/** The current project as far as a load is concerned. */
export type LoadTarget = { name: string; keys: number; hasCage: boolean; modelName: string | null };

/** What loading a character or a cage named `file` does to the current project `p`:
 * * `fork`: the project would lose something (its keyframes; for a new character also its cage,
 *   since a new character starts without one): it is kept as it is and a new project `name` starts;
 * * `keep`: the project goes on as `name` — its name follows its character while the user has not
 *   renamed it (it is still "Untitled" or its character's file name), so it reads the same in the
 *   Name box and the project list. */
export function projectForLoad(p: LoadTarget, what: 'character' | 'cage', file: string): { action: 'keep' | 'fork'; name: string } {
  const auto = p.name === 'Untitled' || (p.modelName !== null && p.name === fileStem(p.modelName));
  if (what === 'character') {
    const loses = p.keys > 0 || (p.hasCage && p.modelName !== null);
    return { action: loses ? 'fork' : 'keep', name: loses || auto ? fileStem(file) : p.name };
  }
  if (p.keys > 0) return { action: 'fork', name: `${p.name} · ${fileStem(file)}` };
  return { action: 'keep', name: p.name };
}

export function newId(): string {
  const b = new Uint8Array(9);
  crypto.getRandomValues(b);
  return Array.from(b, (x) => x.toString(16).padStart(2, '0')).join('');
}

/** Add a keyframe at `time` (replacing one at the same time); keys stay sorted. Returns its index. */
export function addKey(anim: AnimData, time: number, offsets: number[]): number {
  const same = anim.keys.findIndex((k) => Math.abs(k.time - time) < 1e-9);
  if (same >= 0) {
    anim.keys[same] = { time: anim.keys[same].time, offsets };
    return same;
  }
  const key = { time, offsets };
  anim.keys.push(key);
  anim.keys.sort((a, b) => a.time - b.time);
  return anim.keys.indexOf(key);
}

/** Offsets of `pose` from `rest` (#C×3 each). */
export function offsetsOf(pose: ArrayLike<number>, rest: ArrayLike<number>): number[] {
  return Array.from(pose, (x, i) => x - rest[i]);
}

/** Positions rest + offsets (#C×3). */
export function poseOf(offsets: ArrayLike<number>, rest: ArrayLike<number>): Float64Array {
  const out = new Float64Array(rest.length);
  for (let i = 0; i < out.length; i++) out[i] = rest[i] + offsets[i];
  return out;
}

/** Move key `i` to `time`; refused (false) when another key already has that time. */
export function retimeKey(anim: AnimData, i: number, time: number): boolean {
  if (!(time >= 0) || !Number.isFinite(time)) return false;
  if (anim.keys.some((k, j) => j !== i && Math.abs(k.time - time) < 1e-9)) return false;
  const k = anim.keys[i];
  k.time = time;
  anim.keys.sort((a, b) => a.time - b.time);
  return true;
}

export function duration(anim: AnimData): number {
  return anim.keys.length ? anim.keys[anim.keys.length - 1].time : 0;
}

// ---------- validation (IndexedDB, project files and share links are all untrusted input) ----------

const LIMITS = { vertices: 100_000, polygons: 200_000, polySize: 64, keys: 10_000, nodes: 100_000, string: 4096 };

function fail(what: string): never {
  throw new Error(`not a valid CageLab project: ${what}`);
}
function str(v: unknown, what: string, max = LIMITS.string): string {
  if (typeof v !== 'string' || v.length > max) fail(`${what} must be a text of at most ${max} characters`);
  return v;
}
function num(v: unknown, what: string): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) fail(`${what} must be a finite number`);
  return v;
}
function nums(v: unknown, what: string, len?: number, max = 3 * LIMITS.vertices * 4): number[] {
  if (!Array.isArray(v) && !ArrayBuffer.isView(v)) fail(`${what} must be a list of numbers`);
  const a = Array.from(v as ArrayLike<unknown>);
  if (a.length > max) fail(`${what} is too long (${a.length})`);
  if (len !== undefined && a.length !== len) fail(`${what} has ${a.length} numbers, expected ${len}`);
  for (let i = 0; i < a.length; i++) if (typeof a[i] !== 'number' || !Number.isFinite(a[i] as number)) fail(`${what}[${i}] is not a finite number`);
  return a as number[];
}
function ints(v: unknown, what: string, below: number, max?: number): number[] {
  const a = nums(v, what, undefined, max);
  for (let i = 0; i < a.length; i++) if (!Number.isInteger(a[i]) || a[i] < 0 || a[i] >= below) fail(`${what}[${i}] = ${a[i]} is out of range`);
  return a;
}

export function validateModelRef(v: unknown): ModelRef | null {
  if (v === null || v === undefined) return null;
  const m = v as Record<string, unknown>;
  const name = str(m.name, 'model name', 512);
  if (m.kind === 'sample') {
    const id = str(m.id, 'sample id', 64);
    if (!/^[\w-]+$/.test(id)) fail('sample id has unexpected characters');
    return { kind: 'sample', id, name };
  }
  if (m.kind === 'url') {
    const url = str(m.url, 'model URL', 2048);
    let u: URL;
    try {
      u = new URL(url);
    } catch {
      fail('model URL is not a URL');
    }
    if (u.protocol !== 'https:' && u.protocol !== 'http:') fail('model URL must be http(s)');
    if (u.username || u.password) fail('model URL must not carry a user name or password');
    return { kind: 'url', url: u.href, name };
  }
  if (m.kind === 'local') {
    const hash = str(m.hash, 'model hash', 64);
    if (!/^[0-9a-f]{64}$/.test(hash)) fail('model hash must be 64 hex digits (SHA-256)');
    const size = num(m.size, 'model size');
    if (!Number.isInteger(size) || size <= 0) fail('model size must be a positive integer');
    return { kind: 'local', name, size, hash };
  }
  fail('unknown model kind');
}

export function validateCage(v: unknown): CageData | null {
  if (v === null || v === undefined) return null;
  const c = v as Record<string, unknown>;
  const rest = nums(c.rest, 'cage rest positions');
  if (rest.length % 3 || rest.length < 12) fail('cage rest positions must be #C×3 with at least 4 vertices');
  const n = rest.length / 3;
  if (n > LIMITS.vertices) fail(`the cage has too many vertices (${n})`);
  const sizes = ints(c.sizes, 'cage polygon sizes', LIMITS.polySize + 1, LIMITS.polygons);
  if (sizes.some((s) => s < 3)) fail('a cage polygon has fewer than 3 vertices');
  const total = sizes.reduce((a, b) => a + b, 0);
  const indices = ints(c.indices, 'cage indices', n, LIMITS.polygons * LIMITS.polySize);
  if (indices.length !== total) fail(`cage indices: ${indices.length} given, the polygon sizes need ${total}`);
  const pose = nums(c.pose, 'cage pose', rest.length);
  return { name: str(c.name, 'cage name', 512), rest, sizes, indices, pose };
}

export function validateAnim(v: unknown, cageNumbers: number | null): AnimData {
  if (v === null || v === undefined) return emptyAnim();
  const a = v as Record<string, unknown>;
  if (!Array.isArray(a.keys)) fail('animation keys must be a list');
  if (a.keys.length > LIMITS.keys) fail(`too many keyframes (${a.keys.length})`);
  if (a.keys.length && cageNumbers === null) fail('keyframes without a cage');
  const keys = a.keys.map((k: unknown, i: number) => {
    const o = k as Record<string, unknown>;
    const time = num(o?.time, `keyframe ${i + 1} time`);
    if (time < 0) fail(`keyframe ${i + 1} has a negative time`);
    return { time, offsets: nums(o.offsets, `keyframe ${i + 1} offsets`, cageNumbers ?? 0) };
  });
  for (let i = 1; i < keys.length; i++) if (!(keys[i].time > keys[i - 1].time)) fail('keyframe times must increase');
  const interp = a.interp === 'smooth' ? 'smooth' : a.interp === 'linear' || a.interp === undefined ? 'linear' : fail('interpolation must be linear or smooth');
  const speed = a.speed === undefined ? 1 : num(a.speed, 'playback speed');
  if (speed <= 0 || speed > 100) fail('playback speed out of range');
  const time = a.time === undefined ? 0 : num(a.time, 'current time');
  if (time < 0) fail('negative current time');
  return { keys, interp, loop: a.loop !== false, speed, time };
}

export function validateSkeleton(v: unknown): SkeletonData | null {
  if (v === null || v === undefined) return null;
  const s = v as Record<string, unknown>;
  const nodes = nums(s.nodes, 'skeleton nodes');
  if (nodes.length % 3 || nodes.length === 0) fail('skeleton nodes must be #N×3');
  const n = nodes.length / 3;
  if (n > LIMITS.nodes) fail('too many skeleton nodes');
  const edges = ints(s.edges, 'skeleton edges', n);
  if (edges.length % 2) fail('skeleton edges must be pairs');
  const radii = nums(s.radii ?? [], 'skeleton radii');
  if (radii.length && radii.length !== n) fail('skeleton radii must be one per node');
  const bending = nums(s.bending ?? [], 'bending nodes');
  if (bending.length % 3) fail('bending nodes must be #B×3');
  const bendingParams = nums(s.bendingParams ?? [], 'bending node parameters');
  if (bendingParams.length && bendingParams.length !== (bending.length / 3) * 2) fail('bending parameters must be (branch, t) per bending node');
  return { name: str(s.name, 'skeleton name', 512), nodes, edges, radii, bending, bendingParams };
}

/** The view state of a stored project, cleaned: UI state never refuses a project, so what is not
 * understood is dropped (an unknown tool → camera, handle indices outside the `handles` of the
 * cage, odd display entries). */
export function validateView(v: unknown, handles: number): ViewState | undefined {
  if (typeof v !== 'object' || v === null) return undefined;
  const o = v as Record<string, unknown>;
  const tool = TOOLS.find((t) => t === o.tool) ?? 'camera';
  const sel = Array.isArray(o.selection) ? o.selection : [];
  const selection = [...new Set(sel.filter((i): i is number => Number.isInteger(i) && i >= 0 && i < handles))].sort((a, b) => a - b);
  const display: Record<string, string | boolean> = {};
  if (typeof o.display === 'object' && o.display !== null) {
    for (const [k, x] of Object.entries(o.display).slice(0, 64)) {
      if (/^[\w-]{1,32}$/.test(k) && (typeof x === 'boolean' || (typeof x === 'string' && x.length <= 32))) display[k] = x;
    }
  }
  return { tool, selection, display };
}

/** Check an untrusted object and return a clean Project (throws a readable Error). */
export function validateProject(v: unknown): Project {
  if (typeof v !== 'object' || v === null) fail('not an object');
  const p = v as Record<string, unknown>;
  if (p.version !== 1) fail(`unsupported version ${String(p.version)}`);
  const cage = validateCage(p.cage);
  const coords: Coords =
    p.coords === undefined ? 'mvc' : p.coords === 'none' || BIND_KINDS.includes(p.coords as BindKind) ? (p.coords as Coords) : fail('unknown coordinates');
  const camera = p.camera === null || p.camera === undefined ? null : str(p.camera, 'camera', 512);
  return {
    version: 1,
    id: typeof p.id === 'string' && /^[0-9a-f]{6,64}$/.test(p.id) ? p.id : newId(),
    name: str(p.name ?? 'Untitled', 'project name', 200),
    created: typeof p.created === 'number' && Number.isFinite(p.created) ? p.created : Date.now(),
    modified: typeof p.modified === 'number' && Number.isFinite(p.modified) ? p.modified : Date.now(),
    model: validateModelRef(p.model),
    modelHash: typeof p.modelHash === 'string' && /^[0-9a-f]{64}$/.test(p.modelHash) ? p.modelHash : null,
    cage,
    coords,
    camera,
    anim: validateAnim(p.anim, cage ? cage.rest.length : null),
    skeleton: validateSkeleton(p.skeleton),
    view: validateView(p.view ?? (p.display ? { display: p.display } : undefined), cage ? cage.rest.length / 3 : 0),
  };
}
