// Binding coordinates to the rest cage (cached per coordinates), and the split view's right side
// (same cage under other coordinates, or a second cage), with linked cameras.

import { createViewer, type Viewer } from '../../pkg/cagelab_web.js';
import { errorMessage, formatCount, formatMs } from '../format';
import { GPU_THRESHOLDS, GpuBinder, type GpuBindKind, type GpuBindResult } from '../gpu-bind';
import { COORDS_NAMES } from '../project';
import { CancelledError, type BoundKind, type CageArrays, type ParsedCage, type Weights } from '../protocol';
import { Viewport } from '../viewport';
import { app } from './context';
import { frameModel, moveCamera, showCamera } from './camera';
import { beginEdit, editPose } from './pose';
import { attachSelection } from './selection';
import type { WeightCache } from './store';
import { $, hints, progress, showMessage } from './ui';

const s = () => app.store.state;

/** Where MVC and Green bind (the Cage panel's Bind on menu): 'gpu' on the GPU whenever WebGPU has an
 *  adapter, 'cpu' in the worker pool, 'auto' on the GPU unless the adapter is a software one
 *  (SwiftShader, llvmpipe: slower than the pool, e2e/gpu-bind.spec.ts prints both). */
export const bindSettings: { gpu: 'auto' | 'gpu' | 'cpu' } = { gpu: 'auto' };

let binder: Promise<GpuBinder | null> | null = null;
/** Why the GPU path is not available ('' while it may be). */
let gpuNote = '';

/** The GPU binder, created on first use; null without WebGPU (or when it failed to start). */
function gpuBinder(): Promise<GpuBinder | null> {
  binder ??= GpuBinder.create()
    .then((b) => {
      if (!b) gpuNote = 'no WebGPU adapter';
      return b;
    })
    .catch((e) => {
      gpuNote = `WebGPU failed: ${errorMessage(e)}`;
      return null;
    });
  return binder.then((b) => (b?.lost ? ((binder = null), null) : b));
}

/** Look for a WebGPU adapter ahead of the first bind (the lookup took 144 ms on a machine without
 *  one; it happens once). */
export function warmGpuBinder(): void {
  if (bindSettings.gpu !== 'cpu') void gpuBinder();
}

/** Stop a running GPU bind (the Cancel button; the pool is cancelled separately). */
export function cancelGpuBind(): void {
  void binder?.then((b) => b?.cancel());
}

/** The GPU's own result for the current character and cage (flagged rows not redone), or null
 *  without WebGPU: for tests and benchmarks. */
export async function gpuBindRaw(kind: GpuBindKind, th = GPU_THRESHOLDS): Promise<GpuBindResult | null> {
  const { model, cage } = s();
  const b = await gpuBinder();
  if (!b || !model || !cage) return null;
  const tables = await app.worker.run('gpuTables', { cage: cage.parsed });
  return b.bind(kind, tables, model.points, undefined, th);
}

/** MVC / Green on the GPU, the rows it flags (near the cage, outside it for Green) redone in the
 *  worker pool in f64, patched into the GPU's matrix. */
async function bindOnGpu(b: GpuBinder, kind: GpuBindKind, points: Float64Array, cage: CageArrays): Promise<Weights> {
  const t0 = performance.now();
  const tables = await app.worker.run('gpuTables', { cage });
  const r = await app.pool.busyWhile(() => b.bind(kind, tables, points, (f) => progress(0.8 * f)));
  const gpuMs = performance.now() - t0;
  const n = r.redo.length;
  if (n > 0) {
    const fix = await app.pool.bindPicked({ points, cage, kind }, r.redo, { onProgress: (f) => progress(0.8 + 0.2 * f) });
    for (let c = 0; c < r.cols; c++) {
      const col = r.weights.subarray(c * r.rows, (c + 1) * r.rows);
      for (let j = 0; j < n; j++) col[r.redo[j]] = fix.weights[c * n + j];
    }
  }
  const ms = performance.now() - t0;
  const bind = { path: 'gpu' as const, ms, gpuMs, cpuRows: n, dispatches: r.dispatches, rowsPerDispatch: r.rowsPerDispatch, adapter: b.adapter };
  return { weights: r.weights, rows: r.rows, cols: r.cols, bind };
}

/** How `w` was bound, in words (the Cage panel's Bind row and the status hint). */
export function bindPathText(w: Weights | undefined): string {
  const b = w?.bind;
  if (!b) return '—';
  if (b.path === 'gpu')
    return `GPU (${b.adapter}) in ${formatMs(b.ms)}: ${formatCount(w.rows - (b.cpuRows ?? 0))} rows; ${formatCount(b.cpuRows ?? 0)} near the cage on the CPU pool`;
  return `CPU pool (${app.pool.size} workers) in ${formatMs(b.ms)}${b.note ? `; ${b.note}` : ''}`;
}

/** Weights of `kind` for the rest cage `cage` (cached in `cache`); null when cancelled or failed.
 *  MVC and Green bind on the GPU when WebGPU is present, in the worker pool otherwise. */
export async function weightsFor(kind: BoundKind, cage: CageArrays, cache: WeightCache): Promise<Weights | null> {
  const hit = cache[kind];
  if (hit) return hit;
  const model = s().model;
  if (!model) return null;
  const t0 = performance.now();
  const name = COORDS_NAMES[kind];
  try {
    let w: Weights | null = null;
    let note = '';
    if (kind === 'mvc' || kind === 'green') {
      const b = bindSettings.gpu === 'cpu' ? null : await gpuBinder();
      note = bindSettings.gpu === 'cpu' ? 'GPU bind turned off' : gpuNote;
      if (b && bindSettings.gpu === 'auto' && b.software) note = `the WebGPU adapter (${b.adapter}) is a software one, slower than the pool`;
      else if (b) {
        try {
          w = await bindOnGpu(b, kind, model.points, cage);
        } catch (e) {
          if (e instanceof CancelledError) throw e;
          note = `the GPU bind failed (${errorMessage(e)})`;
        }
      }
    }
    if (!w) {
      w = await app.pool.bind({ points: model.points, cage, kind }, { onProgress: progress });
      w.bind = { path: 'cpu', ms: performance.now() - t0, note };
    }
    cache[kind] = w;
    hints.set(`${name} coordinates bound: ${bindPathText(w)}.`);
    return w;
  } catch (e) {
    if (e instanceof CancelledError) hints.set('Binding cancelled.');
    else showMessage(`Binding ${name} coordinates failed: ${errorMessage(e)}`);
    return null;
  }
}

/** Give `v` the weights `w` of `kind` (a message when it refuses them); false when refused. */
function useWeights(v: Viewer, kind: BoundKind, w: Weights, where = ''): boolean {
  try {
    v.setWeights(kind, w.rows, w.cols, w.weights);
    return true;
  } catch (e) {
    showMessage(`${where}Could not use the weights: ${errorMessage(e)}`);
    return false;
  }
}

/** Bind the active coordinates to the current rest cage (cached per coordinates). */
export async function bindCurrent(): Promise<void> {
  const v = app.viewer;
  const { model, cage } = s();
  if (!v || !model || !cage || cage.parsed.closedError) return;
  const kind = s().coords;
  if (kind === 'none') {
    v.clearWeights();
    app.store.set({ bound: '' });
  } else {
    const w = await weightsFor(kind, cage.parsed, s().weights);
    // Failed, or the coordinates or the cage changed while computing (a newer cage binds itself).
    if (!w || s().coords !== kind || s().cage !== cage) return;
    if (useWeights(v, kind, w)) app.store.set({ bound: kind });
  }
  app.store.touch('weights');
  app.viewport?.request();
}

/** Rows and columns a weight file must have for the loaded character, cage and coordinates. */
export function weightShape(kind: BoundKind): { rows: number; cols: number } | null {
  const { model, cage } = s();
  if (!model || !cage) return null;
  const p = cage.parsed;
  return { rows: model.info.vertices, cols: kind === 'green' ? p.vertices + p.triangles : p.vertices };
}

/** The cage last given to the right view (what it draws, kept here so it is never read back). */
let rightCage: ParsedCage | null = null;

/** Give the right view a cage to draw (null: none). */
export function showRightCage(v2: Viewer, p: ParsedCage | null): void {
  if (p) v2.setCage(p);
  else v2.clearCage();
  rightCage = p;
}

/** In two-coordinates mode the right view shows the left view's pose and selection. */
export function mirrorEdits(): void {
  const { viewer, viewer2 } = app;
  if (s().compare.mode !== 'coords' || !viewer || !viewer2 || !rightCage) return;
  viewer2.setPose(s().pose, true);
  viewer2.setSelection(s().selection);
  app.viewport2?.request();
}

/** The right view, created on first use. */
export async function ensureViewer2(): Promise<Viewer | null> {
  if (app.viewer2) return app.viewer2;
  const c = $<HTMLCanvasElement>('canvas2');
  c.hidden = false;
  const dpr = Math.min(window.devicePixelRatio || 1, 2);
  let v2: Viewer;
  try {
    v2 = await createViewer(c, Math.max(1, c.clientWidth * dpr), Math.max(1, c.clientHeight * dpr));
  } catch (e) {
    showMessage(`The second view could not start: ${errorMessage(e)}`);
    c.hidden = true;
    return null;
  }
  v2.setColor(s().display.color);
  const vp = new Viewport(c, v2, hints);
  vp.mode = s().mode;
  vp.onCameraMove = moveCamera;
  vp.onFrameRequest = frameModel;
  vp.onPoseBegin = () => beginEdit('right');
  vp.onPoseEdit = (input) => editPose('right', input);
  vp.onActivate = () => (s().compare.active = 'right');
  vp.showsCage = () => !!(s().compare.mode === 'cages' ? s().compare.cage2 : s().cage);
  vp.onCageChange = () => app.store.set({ edits: s().edits + 1 });
  attachSelection(vp, 'right');
  app.viewer2 = v2;
  app.viewport2 = vp;
  // Both views draw the app's one camera.
  showCamera();
  return v2;
}

/** Set up the right view for the current compare mode (after any change of mesh, cage or mode). */
export async function refreshCompare(): Promise<void> {
  const c2 = $<HTMLCanvasElement>('canvas2');
  const cmp = s().compare;
  if (cmp.mode === 'off') {
    c2.hidden = true;
    cmp.bound2 = '';
    app.store.touch('compare');
    return;
  }
  const viewer = app.viewer;
  const viewer2 = await ensureViewer2();
  if (!viewer || !viewer2) return;
  c2.hidden = false;
  const mesh = s().model?.mesh;
  if (mesh) viewer2.setMesh(mesh.vertices, mesh.triangles, mesh.edges, mesh.bbox);
  let kind: BoundKind | null = null;
  let w: Weights | null = null;
  const cage = s().cage;
  if (cmp.mode === 'coords') {
    if (cage) {
      const p = cage.parsed;
      showRightCage(viewer2, p);
      mirrorEdits();
      kind = cmp.coords2;
      if (!p.closedError) w = await weightsFor(kind, p, s().weights);
    } else showRightCage(viewer2, null);
  } else if (cmp.cage2) {
    const p = cmp.cage2.parsed;
    if (rightCage !== p) showRightCage(viewer2, p);
    viewer2.setPose(s().pose2, true);
    const coords = s().coords;
    kind = coords === 'none' ? null : coords;
    if (kind && !p.closedError) w = await weightsFor(kind, p, cmp.weights2);
    if (!kind) viewer2.clearWeights();
  } else showRightCage(viewer2, null);
  s().compare.bound2 = kind && w && useWeights(viewer2, kind, w, 'Right view: ') ? kind : '';
  app.store.touch('compare');
  app.viewport2?.request();
}
