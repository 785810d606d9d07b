// CageLab Web front end: wires the DOM panels, the canvas viewport (wasm Viewer) and the
// geometry worker. One app state; the UI never computes geometry.

import './style.css';
import init, { createViewer, type Viewer } from '../pkg/cagelab_web.js';
import { CancelledError } from './protocol';
import { WorkerClient } from './worker-client';
import { Viewport } from './viewport';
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
type ParsedMesh = { vertices: Float32Array; triangles: Uint32Array; edges: Uint32Array; bbox: Float32Array; info: MeshInfo };

/** The app state. */
const state = {
  model: null as null | { name: string; info: MeshInfo; loadMs: number },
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
const worker = new WorkerClient(() => new Worker(new URL('./worker.ts', import.meta.url), { type: 'module' }) as any);
worker.onBusyChange = (busy, op) => {
  $('busy').hidden = !busy;
  if (busy) {
    $('busy-text').textContent = op === 'parseMesh' ? 'Loading mesh…' : 'Working…';
    $<HTMLProgressElement>('busy-progress').removeAttribute('value');
  }
};
$('btn-cancel').addEventListener('click', () => worker.cancel());

let viewer: Viewer | null = null;
let viewport: Viewport | null = null;

// ---------- loading ----------
async function loadBytes(name: string, bytes: ArrayBuffer): Promise<void> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return;
  }
  hints.set(`Loading ${name}…`);
  const t0 = performance.now();
  try {
    const mesh = await worker.run<ParsedMesh>('parseMesh', { bytes, name }, {
      transfer: [bytes],
      onProgress: (f) => $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f)),
    });
    if (viewer) viewer.setMesh(mesh.vertices, mesh.triangles, mesh.edges, mesh.bbox, true);
    const loadMs = performance.now() - t0;
    state.model = { name, info: mesh.info, loadMs };
    hideMessage();
    renderInfo();
    $('dropzone').hidden = true;
    viewport?.request();
    if (mesh.info.warnings.length) showMessage(`${name} loaded with warnings: ${mesh.info.warnings.join('; ')}.`, 'warning');
    hints.set(`Loaded ${name}: ${formatCount(mesh.info.vertices)} vertices, ${formatCount(mesh.info.faces)} faces in ${formatMs(loadMs)}.`);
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

async function loadSample(id: string): Promise<void> {
  const s = state.samples.find((x) => x.id === id);
  if (!s) return;
  try {
    const r = await fetch(new URL(`samples/${s.file}`, document.baseURI));
    if (!r.ok) throw new Error(`HTTP ${r.status}`);
    await loadBytes(s.file, await r.arrayBuffer());
  } catch (e) {
    showMessage(`Could not fetch the sample ${s.name}: ${errorMessage(e)}`);
  }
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
  const redraw = () => vp.request();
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
  get viewport() {
    return viewport;
  },
  loadBytes,
};

window.addEventListener('error', (e) => showMessage(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showMessage(`Unexpected error: ${errorMessage(e.reason)}`));
void start();
