// The camera is app state (store.camera, a plain value): input and commands ask the core's pure
// moves (cameraMove, core/render/src/camera_move.rs) for the next camera and set it; the views are
// given it to draw with (both views of a split share it, so they stay linked).

import { cameraFromText, cameraMove, cameraText, type CameraInput, type CameraValue } from '../../pkg/cagelab_web.js';
import { app } from './context';

const s = () => app.store.state;

type Vec3 = [number, number, number];

/** The size (CSS px) of the left view, which framing fits. */
function viewSize(): [number, number] {
  const c = app.viewport?.canvas;
  return [Math.max(1, c?.clientWidth ?? 1), Math.max(1, c?.clientHeight ?? 1)];
}

/** The character's box, or null without a character. */
function modelBox(): { lo: Vec3; hi: Vec3 } | null {
  const b = s().model?.mesh.bbox;
  return b && b.length === 6 ? { lo: [b[0], b[1], b[2]], hi: [b[3], b[4], b[5]] } : null;
}

/** Apply `input` from a view `w`×`h` CSS px (the left view by default). */
export function moveCamera(input: CameraInput, w?: number, h?: number): void {
  const [vw, vh] = w && h ? [w, h] : viewSize();
  app.store.set({ camera: cameraMove(s().camera, input, vw, vh) });
}

/** Fit the character (viewing direction kept); nothing without one. */
export function frameModel(): void {
  const b = modelBox();
  if (b) moveCamera({ kind: 'frame', ...b });
}

/** Front view of the character, framed. */
export function frontView(): void {
  const b = modelBox();
  if (b) moveCamera({ kind: 'frontView', ...b });
}

/** Move back until the character fits this view (a camera made on a wider screen). */
export function keepInView(): void {
  const b = modelBox();
  if (b) moveCamera({ kind: 'keepInView', ...b });
}

/** Frame the box `focus` ([lo xyz, hi xyz]) within the character; false when it is empty. */
export function framePart(focus: ArrayLike<number>): boolean {
  const b = modelBox();
  if (focus.length !== 6 || !b) return false;
  const f = Array.from(focus);
  moveCamera({ kind: 'framePart', lo: [f[0], f[1], f[2]], hi: [f[3], f[4], f[5]], sceneLo: b.lo, sceneHi: b.hi });
  return true;
}

/** The camera as `cagelab-camera 1 …` text. */
export function currentCameraText(): string {
  return cameraText(s().camera);
}

/** Set the camera from text; throws a clear message (and keeps the camera) when it is not one. */
export function setCameraText(text: string): void {
  app.store.set({ camera: cameraFromText(text) });
}

/** Give the views every new camera. */
export function mountCamera(): void {
  app.store.subscribe(['camera'], (st) => showCamera(st.camera));
  showCamera(s().camera);
}

/** Give both views `cam` and redraw (a new right view gets it too). */
export function showCamera(cam: CameraValue = s().camera): void {
  for (const [v, vp] of [[app.viewer, app.viewport], [app.viewer2, app.viewport2]] as const) {
    if (!v) continue;
    v.setCamera(cam);
    vp?.request();
  }
}
