// Binding coordinates to the rest cage (cached per coordinates), and the split view's right side
// (same cage under other coordinates, or a second cage), with linked cameras.

import { createViewer, type Viewer } from '../../pkg/cagelab_web.js';
import { errorMessage, formatMs } from '../format';
import { COORDS_NAMES } from '../project';
import { CancelledError, type BoundKind, type CageArrays, type Weights } from '../protocol';
import { Viewport } from '../viewport';
import { app } from './context';
import { attachSelection } from './selection';
import type { WeightCache } from './store';
import { $, hints, progress, showMessage } from './ui';

const s = () => app.store.state;

/** Weights of `kind` for the rest cage `cage` (cached in `cache`); null when cancelled or failed. */
export async function weightsFor(kind: BoundKind, cage: CageArrays, cache: WeightCache): Promise<Weights | null> {
  const hit = cache[kind];
  if (hit) return hit;
  const model = s().model;
  if (!model) return null;
  const t0 = performance.now();
  const name = COORDS_NAMES[kind];
  try {
    const w = await app.pool.bind({ points: model.points, cage, kind }, { onProgress: progress });
    cache[kind] = w;
    hints.set(`${name} coordinates bound in ${formatMs(performance.now() - t0)}.`);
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
    if (!w || s().coords !== kind) return; // failed, or switched while computing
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

/** Link the other view's camera to `from`'s (split view). */
export function linkCameras(from: Viewer | null): void {
  const { viewer, viewer2 } = app;
  if (s().compare.mode === 'off' || !viewer || !viewer2 || !from) return;
  const [to, vp] = from === viewer ? [viewer2, app.viewport2] : [viewer, app.viewport];
  try {
    to.setCameraText(from.cameraText());
  } catch {
    /* same format on both sides */
  }
  vp?.request();
}

/** In two-coordinates mode the right view shows the left view's pose and selection. */
export function mirrorEdits(): void {
  const { viewer, viewer2 } = app;
  if (s().compare.mode !== 'coords' || !viewer || !viewer2 || !viewer2.hasCage()) return;
  viewer2.mirrorPose(new Float64Array(viewer.cagePositions()));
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
  vp.onCameraChange = () => linkCameras(v2);
  vp.onActivate = () => (s().compare.active = 'right');
  vp.onCageChange = () => app.store.set({ edits: s().edits + 1 });
  attachSelection(vp, 'right');
  app.viewer2 = v2;
  app.viewport2 = vp;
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
  if (mesh) viewer2.setMesh(mesh.vertices, mesh.triangles, mesh.edges, mesh.bbox, false);
  linkCameras(viewer);
  let kind: BoundKind | null = null;
  let w: Weights | null = null;
  const cage = s().cage;
  if (cmp.mode === 'coords') {
    if (cage) {
      const p = cage.parsed;
      viewer2.setCage(p);
      mirrorEdits();
      kind = cmp.coords2;
      if (!p.closedError) w = await weightsFor(kind, p, s().weights);
    } else viewer2.clearCage();
  } else if (cmp.cage2) {
    const p = cmp.cage2.parsed;
    if (!viewer2.hasCage()) viewer2.setCage(p);
    const coords = s().coords;
    kind = coords === 'none' ? null : coords;
    if (kind && !p.closedError) w = await weightsFor(kind, p, cmp.weights2);
    if (!kind) viewer2.clearWeights();
  } else viewer2.clearCage();
  s().compare.bound2 = kind && w && useWeights(viewer2, kind, w, 'Right view: ') ? kind : '';
  app.store.touch('compare');
  app.viewport2?.request();
}
