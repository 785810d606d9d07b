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
type ParsedSkeleton = {
  nodes: Float64Array;
  edges: Uint32Array;
  radii: Float64Array;
  valences: Uint32Array;
  leaves: number;
  branching: number;
  bending: Float64Array;
  outside: number;
};
type Coords = 'mvc' | 'green' | 'none';

/** The app state. */
const state = {
  /** `bytes`: a copy of the file, so the worker can be given the character again after a restart. */
  model: null as null | { name: string; info: MeshInfo; loadMs: number; bytes: ArrayBuffer; points: Float64Array },
  cage: null as null | { name: string; parsed: ParsedCage },
  coords: 'mvc' as Coords,
  skeleton: null as null | { name: string; parsed: ParsedSkeleton },
  /** Whether the worker holds a field for the current character and skeleton. */
  field: false,
  /** Weights bound to the current rest cage, per coordinates. */
  weights: {} as Partial<Record<'mvc' | 'green', Weights>>,
  samples: [] as Sample[],
  backend: '',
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
      fieldSlice: 'Slicing…',
      fieldTrace: 'Tracing…',
      parseSkeleton: 'Loading skeleton…',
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
async function loadBytes(name: string, bytes: ArrayBuffer): Promise<void> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return;
  }
  hints.set(`Loading ${name}…`);
  const t0 = performance.now();
  const keep = bytes.slice(0);
  try {
    const mesh = await worker.run<ParsedMesh>('parseMesh', { bytes, name }, {
      transfer: [bytes],
      onProgress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)),
    });
    if (viewer) viewer.setMesh(mesh.vertices, mesh.triangles, mesh.edges, mesh.bbox, true);
    lastMesh = mesh;
    compare.weights2 = {};
    state.skeleton = null;
    state.field = false;
    viewer?.clearSkeleton();
    viewer?.clearSlice();
    const loadMs = performance.now() - t0;
    state.model = { name, info: mesh.info, loadMs, bytes: keep, points: mesh.positions };
    state.weights = {};
    refreshSkeletonPanel();
    hideMessage();
    renderInfo();
    $('dropzone').hidden = true;
    viewport?.request();
    if (mesh.info.warnings.length) showMessage(`${name} loaded with warnings: ${mesh.info.warnings.join('; ')}.`, 'warning');
    hints.set(`Loaded ${name}: ${formatCount(mesh.info.vertices)} vertices, ${formatCount(mesh.info.faces)} faces in ${formatMs(loadMs)}.`);
    refreshCagePanel();
    if (state.cage) await bindCurrent();
    await refreshCompare();
  } catch (e) {
    if (e instanceof CancelledError) {
      hints.set('Loading cancelled; the previous model is kept.');
      return;
    }
    showMessage(`${name}: ${errorMessage(e)}${state.model ? ' The previous model is still loaded.' : ''}`);
    hints.idle();
  }
}

async function loadFile(file: File): Promise<void> {
  const problem = fileSizeProblem(file.size);
  if (problem) {
    showMessage(`${file.name}: ${problem}${state.model ? ' The previous model is still loaded.' : ''}`);
    return;
  }
  try {
    await loadBytes(file.name, await file.arrayBuffer());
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
    if (s.cage) {
      // Load the cage first so the character binds once, when it arrives.
      clearCage();
    }
    await loadBytes(s.file, bytes);
    if (s.cage) await loadCageBytes(s.cage, await fetchSampleFile(s.cage));
  } catch (e) {
    showMessage(`Could not fetch the sample ${s.name}: ${errorMessage(e)}`);
  }
}

// ---------- cage ----------
function clearCage(): void {
  state.cage = null;
  state.weights = {};
  viewer?.clearCage();
  refreshCagePanel();
}

async function loadCageBytes(name: string, bytes: ArrayBuffer): Promise<void> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return;
  }
  try {
    const mesh = state.model ? { meshBytes: state.model.bytes.slice(0), meshName: state.model.name } : {};
    const parsed = await worker.run<ParsedCage>('parseCage', { bytes, name, ...mesh });
    viewer?.setCage(parsed.positions, parsed.sizes, parsed.indices);
    state.cage = { name, parsed };
    state.weights = {};
    hideMessage();
    refreshCagePanel();
    viewport?.request();
    if (parsed.closedError) {
      showMessage(`${name}: ${parsed.closedError} Coordinates need a closed, manifold cage; it can still be edited.`, 'warning');
      return;
    }
    if (parsed.outside) {
      showMessage(`${name}: ${formatCount(parsed.outside)} character vertices lie outside the cage; the deformation there is an extrapolation.`, 'warning');
    }
    await bindCurrent();
    await refreshCompare();
  } catch (e) {
    if (e instanceof CancelledError) return;
    showMessage(`${name}: ${errorMessage(e)}${state.cage ? ' The previous cage is kept.' : ''}`);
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
  hints.set(viewport.idleHint());
}

function setupCagePanel(v: Viewer, vp: Viewport): void {
  const redraw = () => {
    mirrorEdits();
    refreshCagePanel();
    refreshUndo();
    vp.request();
    viewport2?.request();
  };
  vp.onCageChange = () => {
    $('cage-selected').textContent = String(v.selectedCount());
    mirrorEdits();
    refreshUndo();
    refreshLegend();
  };
  vp.onActivate = () => (active = 'left');
  vp.onCameraChange = () => linkCameras(v);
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
    void bindCurrent().then(() => (compare.mode === 'cages' ? refreshCompare() : undefined));
  });
  $('btn-bind').addEventListener('click', () => {
    if (state.coords !== 'none') delete state.weights[state.coords];
    void bindCurrent();
  });
  $('btn-rebind').addEventListener('click', () => {
    try {
      v.rebaseCage();
    } catch (e) {
      showMessage(errorMessage(e));
      return;
    }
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
  vp.onClick = async (x, y) => {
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
}

function refreshSkeletonPanel(): void {
  $<HTMLButtonElement>('btn-auto-skeleton').disabled = !state.model;
  $<HTMLButtonElement>('btn-load-skeleton').disabled = !state.model;
  $<HTMLButtonElement>('btn-field').disabled = !state.model;
  const k = state.skeleton;
  $('skel-info').textContent = k
    ? `${k.name}: ${formatCount(k.parsed.nodes.length / 3)} nodes, ${k.parsed.leaves} leaves, ${k.parsed.branching} branching, ${k.parsed.bending.length / 3} bending`
    : '—';
}

function showSkeleton(name: string, parsed: ParsedSkeleton): void {
  if (!viewer) return;
  viewer.setSkeleton(parsed.nodes, parsed.edges, parsed.valences, parsed.bending);
  state.skeleton = { name, parsed };
  state.field = false;
  viewer.clearSlice();
  $('field-info').textContent = '—';
  refreshSkeletonPanel();
  if (parsed.outside) showMessage(`${name}: ${parsed.outside} skeleton nodes lie outside the character.`, 'warning');
  viewport?.request();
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
    if (show.checked && state.skeleton) {
      const p = state.skeleton.parsed;
      v.setSkeleton(p.nodes, p.edges, p.valences, p.bending);
    } else v.clearSkeleton();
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

// ---------- start ----------
async function start(): Promise<void> {
  setupInputs();
  void setupSamples();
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
    setupFieldPanel(viewer, viewport);
    viewport.request();
  } catch (e) {
    $('status-backend').textContent = 'no GPU';
    showMessage(`3D view unavailable: ${errorMessage(e)}. Files can still be inspected.`);
  }
  document.body.dataset.ready = 'true';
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
