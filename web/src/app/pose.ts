// The cage's pose is app state: store.pose (#C×3; both views show it in two-coordinates mode) and
// store.pose2 (the right view's own cage, two-cages mode). Edits ask the core for the next pose
// (poseEdit: core/wasm/src/pose_edit.rs over core/edit's pure edits), the app's one History
// undoes them, and the views are given each pose to draw; nobody reads a pose back from a view.

import { poseEdit, type PoseInput } from '../../pkg/cagelab_web.js';
import { app } from './context';
import { selectionOf, type Side } from './selection';
import { selectedCount, type PoseStep } from './store';

const s = () => app.store.state;

/** The right view has a pose of its own only with its own cage. */
const own = (side: Side): 'pose' | 'pose2' => (side === 'right' && s().compare.mode === 'cages' ? 'pose2' : 'pose');

/** Whether the next pose is drawn exactly (a jump: undo, redo, reset, a key) or as a drag step. */
const exact = { pose: true, pose2: true };

export function poseOf(side: Side): Float64Array {
  return s()[own(side)];
}

type Key = 'pose' | 'pose2';

function setKey(k: Key, pose: Float64Array, jump: boolean): void {
  exact[k] = jump;
  if (k === 'pose') app.store.set({ pose });
  else app.store.set({ pose2: pose });
}

/** The rest cage of `side`'s pose. */
function restOf(side: Side): Float64Array | null {
  return (own(side) === 'pose2' ? s().compare.cage2 : s().cage)?.parsed.positions ?? null;
}

/** Make `pose` the pose of `side` (no undo step); `jump`: not a drag step (see Viewer.setPose). */
export function setPose(side: Side, pose: Float64Array, jump = true): void {
  setKey(own(side), pose, jump);
}

/** A new cage on `side`: its pose is its rest; the old cage's steps leave the history. */
export function restPose(side: Side, rest: Float64Array | null): void {
  const k = own(side);
  s().history.drop((step) => step.key === k);
  setKey(k, rest ? rest.slice() : new Float64Array(0), true);
}

/** Start a drag / wheel / nudge edit of `side` (one undo step). False when locked or nothing is selected. */
export function beginEdit(side: Side): boolean {
  if (s().locked || !selectedCount(selectionOf(side)) || !poseOf(side).length) return false;
  s().history.push({ key: own(side), pose: poseOf(side) });
  return true;
}

/** One edit step of `side`'s selection, seen with the app's camera. */
export function editPose(side: Side, input: PoseInput): void {
  if (s().locked) return;
  setPose(side, new Float64Array(poseEdit(s().camera, poseOf(side), selectionOf(side), input)), false);
}

/** Exact move of the selection by (dx, dy, dz), one undo step; false when nothing moved. */
export function nudge(side: Side, dx: number, dy: number, dz: number): boolean {
  if (!beginEdit(side)) return false;
  editPose(side, { kind: 'nudge', d: [dx, dy, dz] });
  return true;
}

/** Back to the rest pose (undoable). */
export function resetPose(side: Side): void {
  const rest = restOf(side);
  const cur = poseOf(side);
  if (!rest || rest.length !== cur.length || rest.every((x, i) => x === cur[i])) return;
  s().history.push({ key: own(side), pose: cur });
  setPose(side, rest.slice());
}

/** Put back a pose the history recorded (undo / redo: drawn exactly). */
export function applyPoseStep(step: PoseStep): void {
  setKey(step.key, step.pose, true);
}

/** The views draw the store's poses: the left view store.pose, the right one its own (two cages)
 * or the same (two coordinates). */
export function drawPoses(): void {
  const { viewer, viewer2 } = app;
  viewer?.setPose(s().pose, exact.pose);
  if (viewer2 && s().compare.mode !== 'off') {
    const k = own('right');
    viewer2.setPose(s()[k], exact[k]);
  }
  app.viewport?.request();
  app.viewport2?.request();
}

export function mountPose(): void {
  app.store.subscribe(['pose', 'pose2'], drawPoses);
}

/** Test hooks: the pose as the app has it, setting it (as a shown key would), and edits as a
 * drag makes them (undo / redo: app/undo.ts). */
export const poseHooks = {
  pose: (side: Side = 'left') => poseOf(side),
  setPose: (p: ArrayLike<number>, side: Side = 'left') => setPose(side, Float64Array.from(p)),
  beginEdit: (side: Side = 'left') => beginEdit(side),
  editPose: (input: PoseInput, side: Side = 'left') => editPose(side, input),
};
