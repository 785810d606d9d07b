// CageLab Web front end: wires the DOM panels, the canvas viewport (wasm Viewer) and the
// geometry worker. One app state; the UI never computes geometry.

import './style.css';
import init, { createViewer, type Viewer } from '../pkg/cagelab_web.js';
import { CancelledError } from './protocol';
import { WorkerClient } from './worker-client';
import { BindPool, poolSize } from './bind-pool';
import { Viewport, type Mode } from './viewport';
import { errorMessage, fileSizeProblem, formatCount, formatMs, formatVec, yesNo } from './format';
import { loadSampleIndex, type Sample } from './samples';
import { newProject, offsetsOf, poseOf, validateProject, type ModelRef, type Project, type SkeletonData as ProjectSkeleton } from './project';
import { Storage, sha256Hex } from './storage';
import { decodeShare, encodeShare, ShareLinkError } from './share';
import { PROJECT_EXT, readProjectFile, writeProjectFile } from './project-file';
import { Animator } from './animator';
import { Exports } from './exports';
import { SkeletonTool, type SkeletonData } from './skeleton-edit';
import { setupCageGenPanel } from './cage-gen';

type MeshInfo = {
  vertices: number;
  faces: number;
  edges: number;
  bboxMin: number[];
  bboxMax: number[];
  closed: boolean;
  manifold: boolean;
  oriented: boolean;
  components: number;
  genus: number | null;
  warnings: string[];
};
type ParsedMesh = { vertices: Float32Array; triangles: Uint32Array; edges: Uint32Array; positions: Float64Array; bbox: Float32Array; info: MeshInfo };

type ParsedCage = {
  positions: Float64Array;
  sizes: Uint32Array;
  indices: Uint32Array;
  vertices: number;
  polygons: number;
  triangles: number;
  closedError: string | null;
  outside: number | null;
};
type Weights = { weights: Float32Array; rows: number; cols: number };
/** The skeleton (kept current by the Skeleton tool after every edit; see skeleton-edit.ts). */
type ParsedSkeleton = SkeletonData;
type Coords = 'mvc' | 'green' | 'none';

/** The app state. */
const state = {
  /** `bytes`: a copy of the file, so the worker can be given the character again after a restart. */
  model: null as null | { name: string; info: MeshInfo; loadMs: number; bytes: ArrayBuffer; points: Float64Array; ref: ModelRef; hash: string | null },
  cage: null as null | { name: string; parsed: ParsedCage },
  coords: 'mvc' as Coords,
  skeleton: null as null | { name: string; parsed: ParsedSkeleton },
  /** Whether the worker holds a field for the current character and skeleton. */
  field: false,
  /** Weights bound to the current rest cage, per coordinates. */
  weights: {} as Partial<Record<'mvc' | 'green', Weights>>,
  samples: [] as Sample[],
  backend: '',
  /** The project's identity and animation; the rest of a Project is read live (see snapshot()). */
  project: newProject(),
};

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

// ---------- messages and status ----------
function showMessage(text: string, kind: 'error' | 'warning' | 'info' = 'error'): void {
  const box = $('message');
  box.dataset.kind = kind;
  $('message-text').textContent = text;
  box.hidden = false;
}
function hideMessage(): void {
  $('message').hidden = true;
}
const hints = {
  set(text: string) {
    $('status-hint').textContent = text;
  },
  idle() {
    $('status-hint').textContent = state.model ? viewport?.idleHint() ?? '' : 'Drop a mesh here, or pick a sample.';
  },
};

// ---------- worker ----------
const spawnWorker = () => new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' }) as any;
const worker = new WorkerClient(spawnWorker);
/** Bind workers (several, so a bind uses every core). */
const pool = new BindPool(spawnWorker, poolSize(navigator.hardwareConcurrency));
worker.onBusyChange = pool.onBusyChange = (busy, op) => {
  $('busy').hidden = !(busy || worker.busy || pool.busy);
  if (busy) {
    const labels: Record<string, string> = {
      parseMesh: 'Loading mesh…',
      bindWeights: 'Binding coordinates…',
      parseCage: 'Loading cage…',
      autoSkeleton: 'Computing skeleton…',
      fieldBuild: 'Computing field…',
      cageBase: 'Generating cage…',
      fieldSlice: 'Slicing…',
      fieldTrace: 'Tracing…',
      parseSkeleton: 'Loading skeleton…',
      skeletonFromArrays: 'Restoring skeleton…',
      exportGlb: 'Exporting glTF…',
      exportFrames: 'Exporting frames…',
    };
    $('busy-text').textContent = labels[op ?? ''] ?? 'Working…';
    $<HTMLProgressElement>('busy-progress').removeAttribute('value');
  }
};
$('btn-cancel').addEventListener('click', () => {
  worker.cancel();
  pool.cancel();
});

let viewer: Viewer | null = null;
let skelTool: SkeletonTool | null = null;
let cageGen: { refresh(): void } | null = null;
let viewport: Viewport | null = null;
/** The last parsed character, to show it in the right view of a split. */
let lastMesh: ParsedMesh | null = null;

// ---------- compare (split view) ----------
type CompareMode = 'off' | 'coords' | 'cages';
const compare = {
  mode: 'off' as CompareMode,
  coords2: 'green' as 'mvc' | 'green',
  cage2: null as null | { name: string; parsed: ParsedCage },
  weights2: {} as Partial<Record<'mvc' | 'green', Weights>>,
};
let viewer2: Viewer | null = null;
let viewport2: Viewport | null = null;
/** The view that last got pointer input; in two-cages mode edits go to it. */
let active: 'left' | 'right' = 'left';
const act = (): Viewer => (active === 'right' && compare.mode === 'cages' && viewer2 ? viewer2 : viewer!);

// ---------- loading ----------
/** Load a character. `ref` says where it came from (a local file when omitted); `frame` frames the
 * camera on it. Returns false (the previous model kept, the error shown) when it fails. */
async function loadBytes(name: string, bytes: ArrayBuffer, ref?: ModelRef, frame = true): Promise<boolean> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return false;
  }
  let hash: string | null = null;
  try {
    // A local ref was checked against its hash by openProject: no second digest.
    hash = ref?.kind === 'sample' ? null : ref?.kind === 'local' ? ref.hash : await sha256Hex(bytes);
  } catch {
    /* no WebCrypto (insecure context): the model is not stored, share links use the sample/URL only */
  }
  const modelRef: ModelRef = ref ?? { kind: 'local', name, size: bytes.byteLength, hash: hash ?? '0'.repeat(64) };
  hints.set(`Loading ${name}…`);
  const t0 = performance.now();
  const keep = bytes.slice(0);
  try {
    const mesh = await worker.run<ParsedMesh>('parseMesh', { bytes, name }, {
      transfer: [bytes],
      onProgress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)),
    });
    if (viewer) viewer.setMesh(mesh.vertices, mesh.triangles, mesh.edges, mesh.bbox, frame);
    lastMesh = mesh;
    compare.weights2 = {};
    state.skeleton = null;
    state.field = false;
    viewer?.clearSkeleton();
    viewer?.clearSlice();
    const loadMs = performance.now() - t0;
    state.model = { name, info: mesh.info, loadMs, bytes: keep, points: mesh.positions, ref: modelRef, hash };
    // IndexedDB clones the bytes itself.
    if (hash && storage.available) storage.putModel({ hash, name, bytes: keep }).catch(() => storageFailed());
    state.weights = {};
    refreshSkeletonPanel();
    hideMessage();
    renderInfo();
    $('dropzone').hidden = true;
    viewport?.request();
    if (mesh.info.warnings.length) showMessage(`${name} loaded with warnings: ${mesh.info.warnings.join('; ')}.`, 'warning');
    hints.set(`Loaded ${name}: ${formatCount(mesh.info.vertices)} vertices, ${formatCount(mesh.info.faces)} faces in ${formatMs(loadMs)}.`);
    refreshCagePanel();
    refreshAnim();
    projectChanged();
    if (state.cage) await bindCurrent();
    await refreshCompare();
    return true;
  } catch (e) {
    if (e instanceof CancelledError) {
      hints.set('Loading cancelled; the previous model is kept.');
      return false;
    }
    showMessage(`${name}: ${errorMessage(e)}${state.model ? ' The previous model is still loaded.' : ''}`);
    hints.idle();
    return false;
  }
}

async function loadFile(file: File): Promise<void> {
  const problem = fileSizeProblem(file.size);
  if (problem) {
    showMessage(`${file.name}: ${problem}${state.model ? ' The previous model is still loaded.' : ''}`);
    return;
  }
  try {
    const bytes = await file.arrayBuffer();
    if (pending) {
      await offerPendingFile(bytes);
      return;
    }
    await forkIfKeyed(file.name);
    await loadBytes(file.name, bytes);
  } catch (e) {
    showMessage(`${file.name}: could not read the file (${errorMessage(e)}).`);
  }
}

async function fetchSampleFile(file: string): Promise<ArrayBuffer> {
  const r = await fetch(new URL(`samples/${file}`, document.baseURI));
  if (!r.ok) throw new Error(`HTTP ${r.status}`);
  return r.arrayBuffer();
}

async function loadSample(id: string): Promise<void> {
  const s = state.samples.find((x) => x.id === id);
  if (!s) return;
  try {
    const bytes = await fetchSampleFile(s.file);
    pending = null;
    await forkIfKeyed(s.name);
    // Drop the old cage first so the character binds once, when its own cage arrives.
    if (s.cage) clearCage();
    if (!(await loadBytes(s.file, bytes, { kind: 'sample', id: s.id, name: s.file }))) return;
    if (s.cage) await loadCageBytes(s.cage, await fetchSampleFile(s.cage));
  } catch (e) {
    showMessage(`Could not fetch the sample ${s.name}: ${errorMessage(e)}`);
  }
}

// ---------- project: persistence, project files, share links ----------
const storage = new Storage();
let saveTimer: ReturnType<typeof setTimeout> | undefined;
/** True while a project is being restored: its own steps must not be saved half-way. */
let restoring = false;
/** A project waiting for its local model file (from a share link or a project without it). */
let pending: Project | null = null;
let animator: Animator | null = null;
let exportsPanel: Exports | null = null;
/** Share fragments this tab made itself (a reload must not import them as new projects). */
const OWN_LINK_KEY = 'cagelab-own-link';

/** Inputs whose values are part of the project (display settings). */
const DISPLAY_INPUTS = ['shading', 'show-mesh', 'wireframe', 'color', 'opacity', 'show-cage', 'handle-size', 'show-skeleton', 'show-weights'];

function displaySettings(): Record<string, string | boolean> {
  const d: Record<string, string | boolean> = {};
  for (const id of DISPLAY_INPUTS) {
    const e = $<HTMLInputElement | HTMLSelectElement>(id);
    if (!e) continue;
    d[id] = e instanceof HTMLInputElement && e.type === 'checkbox' ? e.checked : e.value;
  }
  return d;
}

function applyDisplaySettings(d: unknown): void {
  if (!d || typeof d !== 'object') return;
  for (const id of DISPLAY_INPUTS) {
    const v = (d as Record<string, unknown>)[id];
    const e = $<HTMLInputElement | HTMLSelectElement>(id);
    if (!e || v === undefined) continue;
    if (e instanceof HTMLInputElement && e.type === 'checkbox') {
      if (typeof v !== 'boolean' || e.checked === v) continue;
      e.checked = v;
    } else {
      if (typeof v !== 'string' || v.length > 32 || e.value === v) continue;
      e.value = v; // an unknown option leaves the select unchanged
    }
    e.dispatchEvent(new Event(e instanceof HTMLInputElement && e.type === 'range' ? 'input' : 'change'));
    if (e.id === 'color') e.dispatchEvent(new Event('input'));
  }
}

function skeletonData(): ProjectSkeleton | null {
  const k = state.skeleton;
  if (!k) return null;
  const p = k.parsed as ParsedSkeleton & { bendingParams?: ArrayLike<number> };
  return {
    name: k.name,
    nodes: Array.from(p.nodes),
    edges: Array.from(p.edges),
    radii: Array.from(p.radii ?? []),
    bending: Array.from(p.bending ?? []),
    bendingParams: Array.from(p.bendingParams ?? []),
  };
}

/** The whole project as plain data, read from the live app state. */
function snapshot(): Project & { display: Record<string, string | boolean> } {
  const v = viewer;
  const c = state.cage;
  const cage =
    c && v && v.hasCage()
      ? { name: c.name, rest: Array.from(v.cageRestPositions()), sizes: Array.from(c.parsed.sizes), indices: Array.from(c.parsed.indices), pose: Array.from(v.cagePositions()) }
      : null;
  return {
    ...state.project,
    modified: Date.now(),
    model: state.model?.ref ?? null,
    modelHash: state.model?.hash ?? null,
    cage,
    coords: state.coords,
    camera: v && state.model ? v.cameraText() : null,
    skeleton: skeletonData(),
    display: displaySettings(),
  };
}

/** Something the user made changed: save soon (debounced; also on tab hide). */
function projectChanged(): void {
  if (restoring) return;
  clearTimeout(saveTimer);
  saveTimer = setTimeout(() => void saveNow(), 300);
}

let storageWarned = false;
function storageFailed(): void {
  const st = $('storage-status');
  st.dataset.failed = 'true';
  st.textContent = `Not saved: ${storage.failure ?? 'browser storage is unavailable'}. Your work stays in this tab; use Download project to keep it.`;
  $('btn-project-download').classList.add('attention');
  if (!storageWarned) {
    storageWarned = true;
    showMessage(`Your work cannot be saved in this browser (${storage.failure ?? 'storage unavailable'}). It is kept in this tab: use “Download project” in the Project panel to keep a copy.`, 'warning');
  }
}

async function saveNow(): Promise<boolean> {
  clearTimeout(saveTimer);
  if (restoring) return false;
  // An empty project is not worth a row in the list.
  if (!state.model && !state.cage && !state.project.anim.keys.length) return true;
  if (!storage.available) {
    storageFailed();
    return false;
  }
  const p = snapshot();
  try {
    await storage.saveProject(p);
    state.project.modified = p.modified;
    const st = $('storage-status');
    st.dataset.failed = 'false';
    st.textContent = `Saved in this browser at ${new Date(p.modified).toLocaleTimeString()}.`;
    $('btn-project-download').classList.remove('attention');
    storageWarned = false;
    // Autosave runs every few hundred ms while editing: update this project's row in place and
    // read the whole list from IndexedDB only when the row is new.
    const row = Array.from($<HTMLSelectElement>('project-list').options).find((o) => o.value === p.id);
    if (row) row.textContent = projectLabel(p, true);
    else void refreshProjectList();
    return true;
  } catch {
    storageFailed();
    return false;
  }
}

/** Before a new character or cage replaces a keyed project, keep that project and start another. */
async function forkIfKeyed(name: string): Promise<void> {
  if (!state.project.anim.keys.length) {
    if (state.project.name === 'Untitled') state.project.name = name.replace(/\.[^.]*$/, '');
    return;
  }
  await saveNow();
  const old = state.project.name;
  state.project = newProject(name.replace(/\.[^.]*$/, ''));
  refreshProjectPanel();
  hints.set(`Started a new project; “${old}” and its keyframes are kept in the project list.`);
}

function refreshAnim(): void {
  animator?.refresh();
  exportsPanel?.refresh(state.project.anim.keys.length > 0 && !!state.cage, !!state.model);
}

function refreshProjectPanel(): void {
  $<HTMLInputElement>('project-name').value = state.project.name;
  void refreshProjectList();
}

function projectLabel(p: { name: string; modified: number }, open: boolean): string {
  return `${p.name}${open ? ' (open)' : ''} · ${new Date(p.modified).toLocaleString()}`;
}

async function refreshProjectList(): Promise<void> {
  const sel = $<HTMLSelectElement>('project-list');
  if (!storage.available) {
    sel.replaceChildren();
    sel.disabled = true;
    return;
  }
  try {
    const list = await storage.listProjects();
    sel.disabled = false;
    sel.replaceChildren(
      ...list.map((p) => {
        const o = document.createElement('option');
        o.value = p.id;
        o.textContent = projectLabel(p, p.id === state.project.id);
        return o;
      }),
    );
    sel.value = state.project.id;
  } catch {
    storageFailed();
  }
}

async function modelBytesFor(p: Project): Promise<ArrayBuffer | null> {
  const m = p.model;
  if (!m) return null;
  if (m.kind === 'sample') {
    const s = state.samples.find((x) => x.id === m.id);
    if (!s) throw new Error(`the sample “${m.id}” is not bundled with this version`);
    return fetchSampleFile(s.file);
  }
  const hash = m.kind === 'local' ? m.hash : p.modelHash;
  if (hash && storage.available) {
    try {
      const stored = await storage.getModel(hash);
      if (stored) return stored.bytes;
    } catch {
      storageFailed();
    }
  }
  if (m.kind === 'url') {
    const r = await fetch(m.url);
    if (!r.ok) throw new Error(`could not fetch ${m.url} (HTTP ${r.status})`);
    return r.arrayBuffer();
  }
  return null;
}

/** Show project `p` (validated) as the current project. The model comes from `bytes`, the sample
 * list, the stored models, or its URL; a local model that is not stored makes it pending: the
 * user is asked to drop that file. Returns false when it could not be opened (current work kept). */
async function openProject(p: Project, bytes?: ArrayBuffer | null): Promise<boolean> {
  if (!viewer) return false;
  let modelBytes: ArrayBuffer | null = bytes ?? null;
  try {
    if (!modelBytes) modelBytes = await modelBytesFor(p);
  } catch (e) {
    showMessage(`Cannot open “${p.name}”: ${errorMessage(e)}. The current work is kept.`);
    return false;
  }
  if (p.model && !modelBytes) {
    const m = p.model as Extract<ModelRef, { kind: 'local' }>;
    pending = p;
    showMessage(`“${p.name}” uses the local file ${m.name} (${formatCount(m.size)} bytes). Drop that file here (or use Open…) to continue.`, 'info');
    return false;
  }
  if (modelBytes && p.model?.kind === 'local' && (await sha256Hex(modelBytes)) !== p.model.hash) {
    showMessage(`That file is not the one “${p.name}” was made with (${p.model.name}, ${formatCount(p.model.size)} bytes): the content differs (SHA-256 mismatch). Drop ${p.model.name}, or pick a sample to leave it.`);
    return false;
  }
  await saveNow();
  restoring = true;
  animator?.pause();
  try {
    pending = null;
    clearCage();
    state.skeleton = null;
    viewer.clearSkeleton();
    state.project = { ...state.project, id: p.id, name: p.name, created: p.created, modified: p.modified, anim: p.anim };
    state.coords = p.coords;
    $<HTMLSelectElement>('coords').value = p.coords;
    applyDisplaySettings((p as { display?: unknown }).display);
    if (modelBytes && p.model) {
      if (!(await loadBytes(p.model.name, modelBytes, p.model, !p.camera))) return false;
    }
    if (p.cage) {
      const c = p.cage;
      const text = await worker.run<string>('cageText', { positions: Float64Array.from(c.rest), sizes: Uint32Array.from(c.sizes), indices: Uint32Array.from(c.indices), format: 'obj' });
      if (await loadCageBytes(c.name, new TextEncoder().encode(text).buffer as ArrayBuffer)) {
        viewer.mirrorPose(Float64Array.from(c.pose));
        mirrorEdits();
      }
    }
    if (p.skeleton && state.model) await restoreSkeleton(p.skeleton);
    if (p.camera) {
      try {
        viewer.setCameraText(p.camera);
      } catch {
        viewer.frame();
      }
    }
    linkCameras(viewer);
    refreshCagePanel();
    refreshProjectPanel();
    refreshAnim();
    viewport?.request();
    hints.set(`Opened “${p.name}”${p.anim.keys.length ? ` with ${p.anim.keys.length} keyframes` : ''}.`);
  } finally {
    restoring = false;
  }
  await saveNow();
  return true;
}

async function restoreSkeleton(k: ProjectSkeleton): Promise<void> {
  if (!state.model) return;
  try {
    const parsed = await worker.run<ParsedSkeleton & { bendingParams?: Float64Array }>('skeletonFromArrays', {
      nodes: Float64Array.from(k.nodes),
      edges: Uint32Array.from(k.edges),
      radii: Float64Array.from(k.radii),
      meshBytes: state.model.bytes.slice(0),
      meshName: state.model.name,
    });
    // The user's bending nodes, not a fresh suggestion.
    parsed.bending = Float64Array.from(k.bending);
    parsed.bendingParams = Float64Array.from(k.bendingParams);
    showSkeleton(k.name, parsed);
  } catch (e) {
    if (!(e instanceof CancelledError)) showMessage(`The project's skeleton could not be restored: ${errorMessage(e)}`, 'warning');
  }
}

/** A file dropped while a project waits for its local model: accepted only if the hash matches. */
async function offerPendingFile(bytes: ArrayBuffer): Promise<void> {
  const p = pending;
  if (!p) return;
  hideMessage();
  // openProject checks the hash and keeps the project pending on a mismatch.
  await openProject(p, bytes);
}

/** Import a share link fragment as a new project. Errors leave the current work alone. */
async function openShareLink(fragment: string): Promise<boolean> {
  let p: Project;
  try {
    p = decodeShare(fragment);
  } catch (e) {
    showMessage(e instanceof ShareLinkError ? `This share link cannot be opened: ${e.message} Your current work is unchanged.` : `Share link: ${errorMessage(e)}`);
    return false;
  }
  p.name = p.name.startsWith('Shared: ') ? p.name : `Shared: ${p.name}`;
  const ok = await openProject(p);
  if (ok || pending) history.replaceState(null, '', location.pathname + location.search);
  return ok;
}

function modelForFile(): { name: string; bytes: Uint8Array } | null {
  const m = state.model;
  if (!m || m.ref.kind === 'sample') return null;
  return { name: m.name, bytes: new Uint8Array(m.bytes) };
}

function setupProjectPanel(): void {
  const nameInput = $<HTMLInputElement>('project-name');
  nameInput.addEventListener('change', () => {
    state.project.name = nameInput.value.trim().slice(0, 200) || 'Untitled';
    nameInput.value = state.project.name;
    void saveNow();
  });
  const list = $<HTMLSelectElement>('project-list');
  $('btn-project-open').addEventListener('click', async () => {
    const id = list.value;
    if (!id || id === state.project.id) return;
    try {
      const raw = await storage.loadProject(id);
      if (!raw) throw new Error('it is no longer stored');
      await openProject(validateProject(raw));
    } catch (e) {
      showMessage(`Cannot open the project: ${errorMessage(e)}`);
    }
  });
  $('btn-project-new').addEventListener('click', async () => {
    await saveNow();
    animator?.pause();
    state.project = newProject();
    pending = null;
    clearCage();
    state.skeleton = null;
    state.model = null;
    lastMesh = null;
    viewer?.clearSkeleton();
    viewer?.clearSlice();
    viewer?.clearMesh();
    $('dropzone').hidden = false;
    refreshSkeletonPanel();
    refreshProjectPanel();
    refreshAnim();
    viewport?.request();
    hints.set('New project: drop a mesh or pick a sample.');
    void saveNow();
  });
  $('btn-project-dup').addEventListener('click', async () => {
    await saveNow();
    const old = state.project.name;
    state.project = { ...snapshot(), id: newProject().id, name: `${old} copy`, created: Date.now(), anim: structuredClone(state.project.anim) };
    refreshProjectPanel();
    await saveNow();
    hints.set(`Duplicated “${old}”; you are now working in the copy.`);
  });
  $('btn-project-delete').addEventListener('click', async () => {
    const id = list.value;
    if (!id) return;
    const name = list.selectedOptions[0]?.textContent ?? id;
    if (!confirm(`Delete the project ${name}? This cannot be undone.`)) return;
    try {
      await storage.deleteProject(id);
      if (id === state.project.id) {
        // Keep showing the work, as a new unsaved-until-changed project.
        state.project = { ...state.project, id: newProject().id };
      }
      await refreshProjectList();
      hints.set('Project deleted.');
    } catch {
      storageFailed();
    }
  });
  $('btn-project-download').addEventListener('click', () => {
    const p = snapshot();
    const bytes = writeProjectFile(p, modelForFile());
    download(new Blob([bytes as BlobPart], { type: 'application/zip' }), `${p.name.replace(/[^\w.-]+/g, '_') || 'project'}${PROJECT_EXT}`);
    hints.set(`Project file saved (${(bytes.length / 1e6).toFixed(2)} MB).`);
  });
  const input = $<HTMLInputElement>('project-input');
  $('btn-project-load').addEventListener('click', () => input.click());
  input.addEventListener('change', async () => {
    const f = input.files?.[0];
    input.value = '';
    if (!f) return;
    try {
      const { project, model } = readProjectFile(new Uint8Array(await f.arrayBuffer()));
      // Opened files become new projects: they never overwrite a stored one.
      project.id = newProject().id;
      await openProject(project, model ? (model.bytes.slice().buffer as ArrayBuffer) : null);
    } catch (e) {
      showMessage(`${f.name}: ${errorMessage(e)} The current work is kept.`);
    }
  });
  $('btn-share').addEventListener('click', async () => {
    const p = snapshot();
    if (p.model?.kind === 'local' && !state.model?.hash) {
      showMessage('This browser cannot hash files here (no WebCrypto), so a link to a local file cannot be made.');
      return;
    }
    const frag = encodeShare(p);
    const url = `${location.origin}${location.pathname}${location.search}#${frag}`;
    sessionStorage.setItem(OWN_LINK_KEY, frag);
    history.replaceState(null, '', `#${frag}`);
    const box = $<HTMLInputElement>('share-link');
    box.value = url;
    $('share-info').textContent = `${(url.length / 1024).toFixed(1)} KB`;
    try {
      await navigator.clipboard.writeText(url);
      hints.set(`Link copied (${formatCount(url.length)} characters).${p.model?.kind === 'local' ? ' The recipient will be asked for the same model file.' : ''}`);
    } catch {
      box.select();
      hints.set('The link is in the box: copy it from there.');
    }
  });
  window.addEventListener('hashchange', () => {
    const h = location.hash.slice(1);
    if (h && h !== sessionStorage.getItem(OWN_LINK_KEY)) void openShareLink(h);
  });
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState === 'hidden') void saveNow();
  });
  window.addEventListener('pagehide', () => void saveNow());
}

/** Start-up: open storage, then a share link in the URL, else the last project. */
async function restoreSession(): Promise<void> {
  await storage.open();
  if (!storage.available) storageFailed();
  const h = location.hash.slice(1);
  const own = h && h === sessionStorage.getItem(OWN_LINK_KEY);
  let lastId: string | null = null;
  try {
    lastId = storage.available ? await storage.currentId() : null;
  } catch {
    storageFailed();
  }
  if (h && !own) {
    if (await openShareLink(h)) return;
    if (pending) return;
  }
  if (lastId) {
    try {
      const raw = await storage.loadProject(lastId);
      if (raw) {
        await openProject(validateProject(raw));
        return;
      }
    } catch (e) {
      showMessage(`The last project could not be restored: ${errorMessage(e)}`, 'warning');
    }
  }
  refreshProjectPanel();
}

// ---------- cage ----------
function clearCage(): void {
  state.cage = null;
  state.weights = {};
  viewer?.clearCage();
  refreshCagePanel();
}

async function loadCageBytes(name: string, bytes: ArrayBuffer): Promise<boolean> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return false;
  }
  try {
    const mesh = state.model ? { meshBytes: state.model.bytes.slice(0), meshName: state.model.name } : {};
    const parsed = await worker.run<ParsedCage>('parseCage', { bytes, name, ...mesh });
    // Keyframes hold offsets per cage vertex: they survive a cage with the same vertex count;
    // otherwise the keyed project is kept as it was and the new cage starts a new one.
    if (!restoring && state.cage?.parsed.vertices !== parsed.vertices) await forkIfKeyed(name);
    viewer?.setCage(parsed.positions, parsed.sizes, parsed.indices);
    state.cage = { name, parsed };
    state.weights = {};
    hideMessage();
    refreshCagePanel();
    refreshAnim();
    projectChanged();
    viewport?.request();
    if (parsed.closedError) {
      showMessage(`${name}: ${parsed.closedError} Coordinates need a closed, manifold cage; it can still be edited.`, 'warning');
      return true;
    }
    if (parsed.outside) {
      showMessage(`${name}: ${formatCount(parsed.outside)} character vertices lie outside the cage; the deformation there is an extrapolation.`, 'warning');
    }
    await bindCurrent();
    await refreshCompare();
    return true;
  } catch (e) {
    if (e instanceof CancelledError) return false;
    showMessage(`${name}: ${errorMessage(e)}${state.cage ? ' The previous cage is kept.' : ''}`);
    return false;
  }
}

async function loadCageFile(file: File): Promise<void> {
  try {
    await loadCageBytes(file.name, await file.arrayBuffer());
  } catch (e) {
    showMessage(`${file.name}: could not read the file (${errorMessage(e)}).`);
  }
}

/** Bind the active coordinates to the current rest cage (cached per coordinates). */
async function bindCurrent(): Promise<void> {
  const v = viewer;
  if (!v || !state.model || !state.cage || state.cage.parsed.closedError) return;
  const kind = state.coords;
  if (kind === 'none') {
    v.clearWeights();
    refreshCagePanel();
    viewport?.request();
    return;
  }
  const w = await weightsFor(kind, v, state.cage.parsed, state.weights);
  if (!w) return;
  if (state.coords !== kind) return; // switched while computing
  try {
    v.setWeights(kind, w.rows, w.cols, w.weights);
  } catch (e) {
    showMessage(`Could not use the weights: ${errorMessage(e)}`);
  }
  refreshCagePanel();
  viewport?.request();
}

/** Weights of `kind` for the rest cage of `v` (cached in `cache`); null when cancelled or failed. */
async function weightsFor(
  kind: 'mvc' | 'green',
  v: Viewer,
  cage: ParsedCage,
  cache: Partial<Record<'mvc' | 'green', Weights>>,
): Promise<Weights | null> {
  const hit = cache[kind];
  if (hit) return hit;
  if (!state.model) return null;
  const t0 = performance.now();
  const name = kind === 'mvc' ? 'Mean Value' : 'Green';
  try {
    const w = await pool.bind({
      points: state.model.points,
      positions: new Float64Array(v.cageRestPositions()),
      sizes: cage.sizes,
      indices: cage.indices,
      kind,
    }, { onProgress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)) });
    cache[kind] = w;
    hints.set(`${name} coordinates bound in ${formatMs(performance.now() - t0)}.`);
    return w;
  } catch (e) {
    if (e instanceof CancelledError) hints.set('Binding cancelled.');
    else showMessage(`Binding ${name} coordinates failed: ${errorMessage(e)}`);
    return null;
  }
}

/** Link the other view's camera to `from`'s (split view). */
function linkCameras(from: Viewer | null): void {
  if (compare.mode === 'off' || !viewer || !viewer2 || !from) return;
  const [to, vp] = from === viewer ? [viewer2, viewport2] : [viewer, viewport];
  try {
    to.setCameraText(from.cameraText());
  } catch {
    /* same format on both sides */
  }
  vp?.request();
}

/** In two-coordinates mode the right view shows the left view's pose and selection. */
function mirrorEdits(): void {
  if (compare.mode !== 'coords' || !viewer || !viewer2 || !viewer2.hasCage()) return;
  viewer2.mirrorPose(new Float64Array(viewer.cagePositions()));
  viewer2.setSelection(new Uint8Array(viewer.selection()));
  viewport2?.request();
}

async function ensureViewer2(): Promise<boolean> {
  if (viewer2) return true;
  const c = $<HTMLCanvasElement>('canvas2');
  c.hidden = false;
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  try {
    viewer2 = await createViewer(c, Math.max(1, c.clientWidth * dpr), Math.max(1, c.clientHeight * dpr));
  } catch (e) {
    showMessage(`The second view could not start: ${errorMessage(e)}`);
    c.hidden = true;
    return false;
  }
  viewer2.setColor($<HTMLInputElement>('color').value);
  viewport2 = new Viewport(c, viewer2, hints);
  viewport2.mode = viewport?.mode ?? 'camera';
  viewport2.onCameraChange = () => linkCameras(viewer2);
  viewport2.onActivate = () => (active = 'right');
  viewport2.onCageChange = () => refreshCagePanel();
  return true;
}

/** Set up the right view for the current compare mode (after any change of mesh, cage or mode). */
async function refreshCompare(): Promise<void> {
  const c2 = $<HTMLCanvasElement>('canvas2');
  $<HTMLButtonElement>('btn-open-cage2').disabled = compare.mode !== 'cages';
  if (compare.mode === 'off') {
    c2.hidden = true;
    $('compare-panel').dataset.bound2 = '';
    return;
  }
  if (!(await ensureViewer2()) || !viewer || !viewer2) return;
  c2.hidden = false;
  if (lastMesh) viewer2.setMesh(lastMesh.vertices, lastMesh.triangles, lastMesh.edges, lastMesh.bbox, false);
  linkCameras(viewer);
  let kind: 'mvc' | 'green' | null = null;
  let w: Weights | null = null;
  if (compare.mode === 'coords') {
    if (state.cage) {
      const p = state.cage.parsed;
      viewer2.setCage(new Float64Array(viewer.cageRestPositions()), p.sizes, p.indices);
      mirrorEdits();
      kind = compare.coords2;
      if (!p.closedError) w = await weightsFor(kind, viewer2, p, state.weights);
    } else viewer2.clearCage();
  } else if (compare.cage2) {
    const p = compare.cage2.parsed;
    if (!viewer2.hasCage()) viewer2.setCage(p.positions, p.sizes, p.indices);
    kind = state.coords === 'none' ? null : state.coords;
    if (kind && !p.closedError) w = await weightsFor(kind, viewer2, p, compare.weights2);
    if (!kind) viewer2.clearWeights();
  } else viewer2.clearCage();
  if (kind && w && viewer2) {
    try {
      viewer2.setWeights(kind, w.rows, w.cols, w.weights);
    } catch (e) {
      showMessage(`Right view: ${errorMessage(e)}`);
    }
  }
  $('compare-panel').dataset.bound2 = viewer2.boundKind();
  viewport2?.request();
}

function refreshCagePanel(): void {
  const v = viewer;
  const c = state.cage;
  $('cage-info').textContent = c ? `${c.name}: ${formatCount(c.parsed.vertices)} vertices, ${formatCount(c.parsed.polygons)} faces` : '—';
  $('cage-outside').textContent = c && c.parsed.outside !== null ? `${formatCount(c.parsed.outside)} vertices` : '—';
  $('cage-selected').textContent = v ? String(v.selectedCount()) : '0';
  $<HTMLButtonElement>('btn-save-cage').disabled = !c;
  $<HTMLButtonElement>('btn-bind').disabled = !c || !state.model || state.coords === 'none';
  $<HTMLButtonElement>('btn-rebind').disabled = !c || !state.model;
  const bound = v?.boundKind() ?? '';
  $('cage-panel').dataset.bound = bound;
  $<HTMLButtonElement>('btn-save-weights').disabled = !bound;
  $<HTMLButtonElement>('btn-load-weights').disabled = !c || !state.model || state.coords === 'none';
  refreshLegend();
}

function refreshLegend(): void {
  const r = viewer?.weightRange() ?? [];
  $('legend').hidden = r.length !== 2;
  if (r.length === 2) {
    $('legend-min').textContent = r[0].toPrecision(3);
    $('legend-max').textContent = r[1].toPrecision(3);
  }
}

/** Rows and columns a weight file must have for the loaded character, cage and coordinates. */
function weightShape(kind: 'mvc' | 'green'): { rows: number; cols: number } | null {
  if (!state.model || !state.cage) return null;
  const p = state.cage.parsed;
  return { rows: state.model.info.vertices, cols: kind === 'mvc' ? p.vertices : p.vertices + p.triangles };
}

function refreshUndo(): void {
  $<HTMLButtonElement>('btn-undo').disabled = !state.cage;
  $<HTMLButtonElement>('btn-redo').disabled = !state.cage;
}

function setMode(m: Mode): void {
  if (!viewport) return;
  viewport.mode = m;
  if (viewport2) viewport2.mode = m;
  for (const b of document.querySelectorAll<HTMLButtonElement>('#modes button')) b.classList.toggle('on', b.dataset.mode === m);
  skelTool?.modeChanged(m);
  hints.set(viewport.idleHint());
}

function setupCagePanel(v: Viewer, vp: Viewport): void {
  const redraw = () => {
    mirrorEdits();
    refreshCagePanel();
    refreshUndo();
    vp.request();
    viewport2?.request();
    projectChanged();
  };
  vp.onCageChange = () => {
    $('cage-selected').textContent = String(v.selectedCount());
    mirrorEdits();
    refreshUndo();
    refreshLegend();
    // Editing the cage during playback stops it (the edit would be overwritten next frame).
    animator?.pause();
    projectChanged();
  };
  vp.onActivate = () => (active = 'left');
  vp.onCameraChange = () => {
    linkCameras(v);
    projectChanged();
  };
  const compareSel = $<HTMLSelectElement>('compare');
  compareSel.addEventListener('change', () => {
    const was = compare.mode;
    compare.mode = compareSel.value as CompareMode;
    active = 'left';
    void refreshCompare().then(() => {
      if ((was === 'off') === (compare.mode === 'off')) return;
      // The views changed width: re-frame once the canvases have their new size.
      requestAnimationFrame(() =>
        requestAnimationFrame(() => {
          v.frame();
          linkCameras(v);
          vp.request();
        }),
      );
    });
  });
  const coords2 = $<HTMLSelectElement>('coords2');
  coords2.addEventListener('change', () => {
    compare.coords2 = coords2.value as 'mvc' | 'green';
    void refreshCompare();
  });
  const cage2Input = $<HTMLInputElement>('cage2-input');
  $('btn-open-cage2').addEventListener('click', () => cage2Input.click());
  cage2Input.addEventListener('change', async () => {
    const f = cage2Input.files?.[0];
    cage2Input.value = '';
    if (!f) return;
    try {
      const parsed = await worker.run<ParsedCage>('parseCage', { bytes: await f.arrayBuffer(), name: f.name });
      if (!(await ensureViewer2()) || !viewer2) return;
      viewer2.setCage(parsed.positions, parsed.sizes, parsed.indices);
      compare.cage2 = { name: f.name, parsed };
      compare.weights2 = {};
      $('cage2-info').textContent = `Right cage: ${f.name}, ${formatCount(parsed.vertices)} vertices. Each view is posed on its own.`;
      if (parsed.closedError) showMessage(`${f.name}: ${parsed.closedError}`, 'warning');
      await refreshCompare();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)}`);
    }
  });
  const showW = $<HTMLInputElement>('show-weights');
  showW.addEventListener('change', () => {
    v.setShowWeights(showW.checked);
    redraw();
  });
  $('btn-save-weights').addEventListener('click', async () => {
    const kind = v.boundKind() as 'mvc' | 'green';
    const w = state.weights[kind];
    if (!w) {
      showMessage('These weights were not computed here; bind them first.');
      return;
    }
    try {
      const text = await worker.run<string>('weightsText', { weights: w.weights.slice(), rows: w.rows, cols: w.cols });
      download(new Blob([text], { type: 'text/plain' }), `${(state.model?.name ?? 'mesh').replace(/\.[^.]*$/, '')}_${kind}.txt`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving weights failed: ${errorMessage(e)}`);
    }
  });
  const wInput = $<HTMLInputElement>('weights-input');
  $('btn-load-weights').addEventListener('click', () => wInput.click());
  wInput.addEventListener('change', async () => {
    const f = wInput.files?.[0];
    wInput.value = '';
    if (!f || state.coords === 'none') return;
    const kind = state.coords;
    const shape = weightShape(kind);
    if (!shape) return;
    try {
      const text = await f.text();
      const weights = await worker.run<Float32Array>('parseWeights', { text, ...shape, kind });
      v.setWeights(kind, shape.rows, shape.cols, weights);
      state.weights[kind] = { weights, ...shape };
      hideMessage();
      hints.set(`Loaded ${kind === 'mvc' ? 'Mean Value' : 'Green'} weights from ${f.name}.`);
      redraw();
    } catch (e) {
      if (e instanceof CancelledError) return;
      showMessage(`${f.name}: ${errorMessage(e)} The current binding is kept.`);
    }
  });
  const input = $<HTMLInputElement>('cage-input');
  $('btn-open-cage').addEventListener('click', () => input.click());
  input.addEventListener('change', () => {
    const f = input.files?.[0];
    if (f) void loadCageFile(f);
    input.value = '';
  });
  $('btn-save-cage').addEventListener('click', async () => {
    if (!state.cage) return;
    const format = $<HTMLSelectElement>('cage-format').value;
    const { sizes, indices } = state.cage.parsed;
    try {
      const text = await worker.run<string>('cageText', { positions: new Float64Array(v.cagePositions()), sizes, indices, format });
      download(new Blob([text], { type: 'text/plain' }), `${state.cage.name.replace(/\.[^.]*$/, '')}_posed.${format}`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving the cage failed: ${errorMessage(e)}`);
    }
  });
  const coords = $<HTMLSelectElement>('coords');
  coords.addEventListener('change', () => {
    state.coords = coords.value as Coords;
    projectChanged();
    void bindCurrent().then(() => (compare.mode === 'cages' ? refreshCompare() : undefined));
  });
  $('btn-bind').addEventListener('click', () => {
    if (state.coords !== 'none') delete state.weights[state.coords];
    void bindCurrent();
  });
  $('btn-rebind').addEventListener('click', () => {
    const oldRest = new Float64Array(v.cageRestPositions());
    try {
      v.rebaseCage();
    } catch (e) {
      showMessage(errorMessage(e));
      return;
    }
    // Keyframes keep their absolute poses: re-express their offsets from the new rest cage.
    const newRest = new Float64Array(v.cageRestPositions());
    for (const k of state.project.anim.keys) k.offsets = offsetsOf(poseOf(k.offsets, oldRest), newRest);
    refreshAnim();
    projectChanged();
    state.weights = {};
    if (state.coords === 'none') {
      state.coords = 'mvc';
      coords.value = 'mvc';
    }
    void bindCurrent().then(refreshCompare);
  });
  const show = $<HTMLInputElement>('show-cage');
  show.addEventListener('change', () => {
    v.setShowCage(show.checked);
    vp.request();
  });
  const lock = $<HTMLInputElement>('lock-cage');
  lock.addEventListener('change', () => v.setLocked(lock.checked));
  const hidden = $<HTMLInputElement>('select-hidden');
  hidden.addEventListener('change', () => (vp.selectHidden = hidden.checked));
  const size = $<HTMLInputElement>('handle-size');
  size.addEventListener('input', () => {
    v.setHandleSize(Number(size.value));
    vp.request();
  });
  $('btn-nudge').addEventListener('click', () => {
    const n = (id: string) => Number($<HTMLInputElement>(id).value) || 0;
    if (!act().nudge(n('nudge-x'), n('nudge-y'), n('nudge-z'))) hints.set('Select handles first (or unlock the cage).');
    redraw();
  });
  $('btn-reset-pose').addEventListener('click', () => {
    act().resetPose();
    redraw();
  });
  $('btn-undo').addEventListener('click', () => {
    act().undo();
    redraw();
  });
  $('btn-redo').addEventListener('click', () => {
    act().redo();
    redraw();
  });
  for (const b of document.querySelectorAll<HTMLButtonElement>('#modes button')) {
    b.addEventListener('click', () => setMode(b.dataset.mode as Mode));
  }
  window.addEventListener('keydown', (e) => {
    const t = e.target as HTMLElement;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT')) return;
    const k = e.key.toLowerCase();
    if ((e.ctrlKey || e.metaKey) && k === 'z') {
      e.preventDefault();
      if (e.shiftKey) act().redo();
      else act().undo();
      redraw();
    } else if ((e.ctrlKey || e.metaKey) && k === 'y') {
      e.preventDefault();
      act().redo();
      redraw();
    } else if (e.ctrlKey || e.metaKey || e.altKey) {
      return;
    } else if (k === 's') setMode('select');
    else if (k === 'r') setMode('deselect');
    else if (k === 'd') setMode('deform');
    else if (k === 'escape') setMode('camera');
    else if (k === 'a') {
      act().selectAll(act().selectedCount() === 0);
      redraw();
    } else if (k === 'x' || k === 'y' || k === 'z') {
      const a = 'xyz'.indexOf(k);
      vp.axis = vp.axis === a ? -1 : a;
      hints.set(vp.idleHint());
    }
  });
  // Dropping a file while holding C, or onto the Cage panel, loads it as a cage.
  const panel = $('cage-panel');
  panel.addEventListener('dragover', (e) => e.preventDefault());
  panel.addEventListener('drop', (e) => {
    e.preventDefault();
    const f = e.dataTransfer?.files?.[0];
    if (f) void loadCageFile(f);
  });
  refreshCagePanel();
  refreshUndo();
}

// ---------- skeleton ----------
// ---------- field view ----------
type SliceData = { triVertices: Float32Array; triIndices: Uint32Array; isoVertices: Float32Array; isoIndices: Uint32Array; plane: Float32Array };

async function updateSlice(): Promise<void> {
  const v = viewer;
  if (!v || !state.field) return;
  if (!$<HTMLInputElement>('show-slice').checked) {
    v.clearSlice();
    viewport?.request();
    return;
  }
  try {
    const s = await worker.run<SliceData>('fieldSlice', {
      axis: Number($<HTMLSelectElement>('slice-axis').value),
      t: Number($<HTMLInputElement>('slice-pos').value),
      res: 160,
    });
    v.setSlice(s.triVertices, s.triIndices, s.isoVertices, s.isoIndices, s.plane);
    viewport?.request();
  } catch (e) {
    if (e instanceof CancelledError) return;
    state.field = false; // e.g. the worker restarted: the field must be computed again
    showMessage(`Field: ${errorMessage(e)}`);
  }
}

function setupFieldPanel(v: Viewer, vp: Viewport): void {
  $('btn-field').addEventListener('click', async () => {
    if (!state.model) return;
    if (!state.skeleton) {
      showMessage('The field needs a skeleton: compute or load one in the Skeleton panel first.', 'info');
      return;
    }
    const t0 = performance.now();
    try {
      const r = await worker.run<{ stats: string; warnings: string[] }>('fieldBuild', {
        meshBytes: state.model.bytes.slice(0),
        meshName: state.model.name,
        nodes: state.skeleton.parsed.nodes,
        edges: state.skeleton.parsed.edges,
      }, { onProgress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)) });
      state.field = true;
      $('field-info').textContent = `computed in ${formatMs(performance.now() - t0)}`;
      $('field-info').title = r.stats;
      if (r.warnings.length) showMessage(`Field: ${r.warnings.join(' ')}`, 'warning');
      await updateSlice();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Field: ${errorMessage(e)}`);
    }
  });
  // Slider drags ask for many slices: keep only the latest request in flight.
  let pending = false;
  let again = false;
  const reslice = async () => {
    if (pending) {
      again = true;
      return;
    }
    pending = true;
    do {
      again = false;
      await updateSlice();
    } while (again);
    pending = false;
  };
  $('slice-pos').addEventListener('input', () => void reslice());
  $('slice-axis').addEventListener('change', () => void reslice());
  $('show-slice').addEventListener('change', () => void reslice());
  // Dragging the slice in the view moves it along its axis (the mouse motion projected on the
  // axis' screen direction); a press on the slice without motion traces from that point.
  let grab: { x: number; y: number; t0: number; s: [number, number]; moved: boolean } | null = null;
  vp.grab = {
    down(x, y) {
      if (!state.field || !state.model || !$<HTMLInputElement>('show-slice').checked) return false;
      const w = vp.canvas.clientWidth;
      const h = vp.canvas.clientHeight;
      const p = v.slicePoint(x, y, w, h);
      if (p.length !== 3) return false;
      const axis = Number($<HTMLSelectElement>('slice-axis').value);
      const i = state.model.info;
      const q = [p[0], p[1], p[2]];
      q[axis] += i.bboxMax[axis] - i.bboxMin[axis];
      const a = v.projectPoint(p[0], p[1], p[2], w, h);
      const b = v.projectPoint(q[0], q[1], q[2], w, h);
      // An axis seen end-on gives no screen direction: then vertical motion moves the slice.
      const s: [number, number] = a.length === 2 && b.length === 2 && Math.hypot(b[0] - a[0], b[1] - a[1]) > 20 ? [b[0] - a[0], b[1] - a[1]] : [0, -h];
      grab = { x, y, t0: Number($<HTMLInputElement>('slice-pos').value), s, moved: false };
      return true;
    },
    move(x, y) {
      if (!grab) return;
      const dx = x - grab.x;
      const dy = y - grab.y;
      if (!grab.moved && Math.abs(dx) + Math.abs(dy) < 4) return;
      grab.moved = true;
      const t = grab.t0 + (dx * grab.s[0] + dy * grab.s[1]) / (grab.s[0] ** 2 + grab.s[1] ** 2);
      const pos = $<HTMLInputElement>('slice-pos');
      pos.value = String(Math.min(1, Math.max(0, t)));
      void reslice();
    },
    up(x, y) {
      const g = grab;
      grab = null;
      if (g && !g.moved) void traceAt(x, y);
      else hints.idle();
    },
    hover() {},
    hint: () => 'Moving the slice: drag along its axis · release to stop',
  };
  const traceAt = async (x: number, y: number) => {
    if (!state.field) return;
    const p = v.slicePoint(x, y, vp.canvas.clientWidth, vp.canvas.clientHeight);
    if (p.length !== 3) return;
    try {
      const r = await worker.run<{ path: Float64Array; status: string }>('fieldTrace', { p: Array.from(p) });
      v.setTrace(r.path);
      $('trace-info').textContent = `${r.status}, ${r.path.length / 3} points`;
      vp.request();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Trace: ${errorMessage(e)}`);
    }
  };
  vp.onClick = (x, y) => void traceAt(x, y);
}

function refreshSkeletonPanel(): void {
  $<HTMLButtonElement>('btn-auto-skeleton').disabled = !state.model;
  $<HTMLButtonElement>('btn-load-skeleton').disabled = !state.model;
  $<HTMLButtonElement>('btn-field').disabled = !state.model;
  const k = state.skeleton;
  $('skel-info').textContent = k
    ? `${k.name}: ${formatCount(k.parsed.nodes.length / 3)} nodes, ${k.parsed.leaves} leaves, ${k.parsed.branching} branching, ${k.parsed.bending.length / 3} bending`
    : '—';
  skelTool?.refresh();
  cageGen?.refresh();
}

function showSkeleton(name: string, parsed: ParsedSkeleton): void {
  if (!viewer) return;
  state.skeleton = { name, parsed };
  skelTool?.load(parsed);
  state.field = false;
  viewer.clearSlice();
  $('field-info').textContent = '—';
  refreshSkeletonPanel();
  if (parsed.outside) showMessage(`${name}: ${parsed.outside} skeleton nodes lie outside the character.`, 'warning');
  viewport?.request();
  projectChanged();
}

function setupSkeletonPanel(v: Viewer, vp: Viewport): void {
  $('btn-auto-skeleton').addEventListener('click', async () => {
    if (!state.model) return;
    const t0 = performance.now();
    try {
      const parsed = await worker.run<ParsedSkeleton>('autoSkeleton', {
        meshBytes: state.model.bytes.slice(0),
        meshName: state.model.name,
        resolution: Math.round(Number($<HTMLInputElement>('skel-res').value) || 96),
        prune: Number($<HTMLInputElement>('skel-prune').value) || 0,
      }, { onProgress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)) });
      showSkeleton('automatic', parsed);
      hints.set(`Skeleton computed in ${formatMs(performance.now() - t0)}.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Skeleton: ${errorMessage(e)}`);
    }
  });
  const input = $<HTMLInputElement>('skeleton-input');
  $('btn-load-skeleton').addEventListener('click', () => input.click());
  input.addEventListener('change', async () => {
    const f = input.files?.[0];
    input.value = '';
    if (!f || !state.model) return;
    try {
      const parsed = await worker.run<ParsedSkeleton>('parseSkeleton', {
        bytes: await f.arrayBuffer(),
        name: f.name,
        meshBytes: state.model.bytes.slice(0),
        meshName: state.model.name,
      });
      showSkeleton(f.name, parsed);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)}${state.skeleton ? ' The previous skeleton is kept.' : ''}`);
    }
  });
  const show = $<HTMLInputElement>('show-skeleton');
  show.addEventListener('change', () => {
    if (skelTool) skelTool.setShown(show.checked);
    else if (!show.checked) v.clearSkeleton();
    vp.request();
  });
  refreshSkeletonPanel();
}

function download(blob: Blob, name: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

function renderInfo(): void {
  const m = state.model;
  if (!m) return;
  const i = m.info;
  const size = i.bboxMax.map((x, k) => x - i.bboxMin[k]);
  $('info-name').textContent = m.name;
  $('info-vertices').textContent = formatCount(i.vertices);
  $('info-faces').textContent = formatCount(i.faces);
  $('info-bbox').textContent = formatVec(size);
  $('info-bbox').title = `min ${formatVec(i.bboxMin)}\nmax ${formatVec(i.bboxMax)}`;
  $('info-closed').textContent = yesNo(i.closed);
  $('info-manifold').textContent = yesNo(i.manifold);
  $('info-oriented').textContent = yesNo(i.oriented);
  $('info-components').textContent = String(i.components);
  $('info-genus').textContent = i.genus === null ? 'n/a' : String(i.genus);
  $('info-time').textContent = formatMs(m.loadMs);
  const ul = $('info-warnings');
  ul.replaceChildren(
    ...i.warnings.map((w) => {
      const li = document.createElement('li');
      li.textContent = w;
      return li;
    }),
  );
}

// ---------- drag and drop, picker, samples ----------
function setupInputs(): void {
  const vp = $('viewport');
  let depth = 0;
  vp.addEventListener('dragenter', (e) => {
    e.preventDefault();
    depth++;
    $('drop-hover').hidden = false;
  });
  vp.addEventListener('dragover', (e) => e.preventDefault());
  vp.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) $('drop-hover').hidden = true;
  });
  vp.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    $('drop-hover').hidden = true;
    const f = e.dataTransfer?.files?.[0];
    if (f) void loadFile(f);
  });
  const input = $<HTMLInputElement>('file-input');
  $('btn-open').addEventListener('click', () => input.click());
  input.addEventListener('change', () => {
    const f = input.files?.[0];
    if (f) void loadFile(f);
    input.value = '';
  });
  const sel = $<HTMLSelectElement>('sample-select');
  sel.addEventListener('change', () => {
    if (sel.value) void loadSample(sel.value);
  });
  $('message-close').addEventListener('click', hideMessage);
}

async function setupSamples(): Promise<void> {
  try {
    state.samples = await loadSampleIndex(document.baseURI);
    const sel = $<HTMLSelectElement>('sample-select');
    for (const s of state.samples) {
      const o = document.createElement('option');
      o.value = s.id;
      o.textContent = s.faces ? `${s.name} (${formatCount(s.faces)} faces)` : s.name;
      o.title = `${s.credit} — ${s.license}`;
      sel.append(o);
    }
  } catch (e) {
    showMessage(errorMessage(e), 'warning');
  }
}

// ---------- display and camera panels ----------
function setupPanels(v: Viewer, vp: Viewport): void {
  const redraw = () => {
    vp.request();
    linkCameras(v);
  };
  const shading = $<HTMLSelectElement>('shading');
  shading.addEventListener('change', () => {
    v.setShading(shading.value);
    redraw();
  });
  const wire = $<HTMLInputElement>('wireframe');
  wire.addEventListener('change', () => {
    v.setWireframe(wire.checked);
    redraw();
  });
  const show = $<HTMLInputElement>('show-mesh');
  show.addEventListener('change', () => {
    v.setShowMesh(show.checked);
    redraw();
  });
  const color = $<HTMLInputElement>('color');
  v.setColor(color.value);
  color.addEventListener('input', () => {
    v.setColor(color.value);
    redraw();
  });
  const opacity = $<HTMLInputElement>('opacity');
  opacity.addEventListener('input', () => {
    v.setOpacity(Number(opacity.value));
    redraw();
  });
  const camText = $<HTMLTextAreaElement>('cam-text');
  $('cam-frame').addEventListener('click', () => {
    v.frame();
    redraw();
  });
  $('cam-save').addEventListener('click', () => {
    v.saveCamera();
    $<HTMLButtonElement>('cam-restore').disabled = false;
    hints.set('View saved.');
  });
  $('cam-restore').addEventListener('click', () => {
    if (v.restoreCamera()) redraw();
  });
  $('cam-copy').addEventListener('click', async () => {
    camText.value = v.cameraText();
    try {
      await navigator.clipboard.writeText(camText.value);
      hints.set('Camera copied to the clipboard.');
    } catch {
      camText.select();
      hints.set('Camera parameters are in the box: copy them from there.');
    }
  });
  $('cam-paste').addEventListener('click', async () => {
    let text = camText.value.trim();
    if (!text) {
      try {
        text = (await navigator.clipboard.readText()).trim();
        camText.value = text;
      } catch {
        /* no clipboard permission: the box is the way */
      }
    }
    try {
      v.setCameraText(text);
      hideMessage();
      redraw();
    } catch (e) {
      showMessage(`Camera: ${errorMessage(e)}`);
    }
  });
  window.addEventListener('keydown', (e) => {
    const t = e.target as HTMLElement;
    if (t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT')) return;
    if (e.key === 'f' || e.key === 'F') {
      v.frame();
      redraw();
    } else if (e.key === 'Home') {
      v.resetView();
      redraw();
    }
  });
}

// ---------- animator and exports ----------
function baseName(): string {
  return (state.project.name || state.model?.name || 'cagelab').replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_');
}

/** Show the cage at rest + offsets (playback, scrubbing, a clicked key); no undo step. */
function showOffsets(off: Float64Array): void {
  const v = viewer;
  if (!v || !v.hasCage()) return;
  const rest = v.cageRestPositions();
  if (rest.length !== off.length) return;
  v.mirrorPose(poseOf(off, rest));
  mirrorEdits();
  viewport?.request();
}

function setupAnimator(v: Viewer): void {
  animator = new Animator({
    anim: () => state.project.anim,
    currentOffsets: () => (state.cage && v.hasCage() ? offsetsOf(v.cagePositions(), v.cageRestPositions()) : null),
    showOffsets,
    changed: () => {
      exportsPanel?.refresh(state.project.anim.keys.length > 0 && !!state.cage, !!state.model);
      projectChanged();
    },
    message: showMessage,
    hint: (t) => hints.set(t),
  });
  exportsPanel = new Exports({
    worker,
    viewer: () => viewer,
    canvas: $<HTMLCanvasElement>('canvas'),
    inputs: () => {
      const keys = animator?.packedKeys();
      if (!state.model || !state.cage || !v.hasCage() || !keys) return null;
      const rest = new Float64Array(v.cageRestPositions());
      const poses = new Float64Array(keys.offsets.length);
      for (let i = 0; i < poses.length; i++) poses[i] = rest[i % rest.length] + keys.offsets[i];
      const kind = state.cage.parsed.closedError ? 'none' : state.coords;
      const w = kind === 'none' ? null : state.weights[kind];
      return {
        meshBytes: state.model.bytes.slice(0),
        meshName: state.model.name,
        weights: w ? w.weights.slice() : null,
        kind,
        rest,
        sizes: state.cage.parsed.sizes,
        indices: state.cage.parsed.indices,
        times: keys.times.slice(),
        poses,
      };
    },
    anim: () => state.project.anim,
    offsetsAt: (t) => animator?.offsetsAt(t) ?? null,
    showOffsets,
    baseName,
    download,
    message: showMessage,
    hint: (t) => hints.set(t),
    progress: (f) => {
      $('busy').hidden = f === null && !worker.busy;
      if (f !== null) {
        $('busy-text').textContent = 'Recording…';
        $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f));
      }
    },
  });
  $('btn-anim-save').addEventListener('click', async () => {
    const keys = animator?.packedKeys();
    if (!keys) return;
    try {
      const text = await worker.run<string>('animText', { times: keys.times.slice(), offsets: keys.offsets.slice(), cageVertices: keys.c });
      download(new Blob([text], { type: 'text/plain' }), `${baseName()}_anim.txt`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving the animation failed: ${errorMessage(e)}`);
    }
  });
  const input = $<HTMLInputElement>('anim-input');
  $('btn-anim-load').addEventListener('click', () => input.click());
  input.addEventListener('change', async () => {
    const f = input.files?.[0];
    input.value = '';
    if (!f || !state.cage) return;
    try {
      const c = state.cage.parsed.vertices;
      const r = await worker.run<{ times: Float64Array; offsets: Float64Array; notes: string[] }>('parseAnim', { text: await f.text(), cageVertices: c });
      const n = 3 * c;
      state.project.anim.keys = Array.from(r.times, (time, i) => ({ time, offsets: Array.from(r.offsets.subarray(i * n, (i + 1) * n)) }));
      state.project.anim.time = 0;
      animator!.selected = -1;
      refreshAnim();
      animator?.seek(0);
      projectChanged();
      hideMessage();
      if (r.notes.length) showMessage(`${f.name}: ${r.notes.join('; ')}.`, 'info');
      hints.set(`Loaded ${r.times.length} keyframes from ${f.name}.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)} The current keyframes are kept.`);
    }
  });
  refreshAnim();
}

// ---------- start ----------
async function start(): Promise<void> {
  setupInputs();
  setupProjectPanel();
  const samples = setupSamples();
  try {
    await init();
    const canvas = $<HTMLCanvasElement>('canvas');
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    viewer = await createViewer(canvas, Math.max(1, canvas.clientWidth * dpr), Math.max(1, canvas.clientHeight * dpr));
    state.backend = viewer.backend();
    $('status-backend').textContent = state.backend;
    viewport = new Viewport(canvas, viewer, hints);
    viewport.onFrame = (ms) => ($('status-frame').textContent = `frame ${formatMs(ms)}`);
    viewport.onError = (e) => showMessage(`Drawing failed: ${errorMessage(e)}`);
    setupPanels(viewer, viewport);
    setupCagePanel(viewer, viewport);
    setupSkeletonPanel(viewer, viewport);
    skelTool = new SkeletonTool(viewer, viewport, {
      skeleton: () => state.skeleton,
      changed: () => {
        state.field = false;
        refreshSkeletonPanel();
        projectChanged();
      },
      setMode,
      hint: (t) => hints.set(t),
      message: showMessage,
    });
    setupFieldPanel(viewer, viewport);
    cageGen = setupCageGenPanel(worker, {
      model: () => state.model,
      skeleton: () => state.skeleton?.parsed ?? null,
      loadCage: loadCageBytes,
      message: showMessage,
      progress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)),
    });
    setupAnimator(viewer);
    viewport.request();
  } catch (e) {
    $('status-backend').textContent = 'no GPU';
    showMessage(`3D view unavailable: ${errorMessage(e)}. Files can still be inspected.`);
  }
  await samples;
  document.body.dataset.ready = 'true';
  if (viewer) await restoreSession();
  document.body.dataset.restored = 'true';
}

// Test and benchmark hooks (read-only views of state plus helpers); harmless for users.
(window as any).__cagelab = {
  state,
  worker,
  pool,
  get viewport() {
    return viewport;
  },
  loadBytes,
  loadCageBytes,
  storage,
  snapshot,
  saveNow,
  get animator() {
    return animator;
  },
  get viewer() {
    return viewer;
  },
  get viewer2() {
    return viewer2;
  },
};

window.addEventListener('error', (e) => showMessage(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showMessage(`Unexpected error: ${errorMessage(e.reason)}`));
void start();
