// What the actions act on (ActionHost over the views, the skeleton and the Animator), and the
// app's one action registry.

import { ACTIONS, Actions, type ActionHost } from './actions';
import { mirrorEdits } from './binding';
import { frameModel, frontView, moveCamera } from './camera';
import { beginEdit, editPose, mountPose, setPose } from './pose';
import { redo, undo } from './undo';
import { deleteSelected, setSub } from './skeleton';
import { app } from './context';
import { poseOf } from '../project';
import { attachSelection, mountSelection, selectAllOrNone } from './selection';
import type { Mode } from './store';
import { hints } from './ui';

const s = () => app.store.state;

/** After a cage edit from a button or key: the right view follows, the panels show it. */
export function cageEdited(): void {
  mirrorEdits();
  app.store.set({ edits: s().edits + 1 });
  app.viewport?.request();
  app.viewport2?.request();
}

export const host: ActionHost = {
  store: app.store,
  setMode(m: Mode) {
    const vp = app.viewport;
    if (!vp) return;
    vp.mode = m;
    if (app.viewport2) app.viewport2.mode = m;
    app.store.set({ mode: m });
    hints.set(vp.idleHint());
  },
  frame() {
    frameModel();
  },
  resetView() {
    frontView();
  },
  // One history (app/undo.ts): the last step, whichever tool made it. A cage or skeleton step
  // announces itself; a pose step is a cage edit.
  undo() {
    const k = undo()?.key;
    if (k === 'pose' || k === 'pose2') cageEdited();
  },
  redo() {
    const k = redo()?.key;
    if (k === 'pose' || k === 'pose2') cageEdited();
  },
  // The Skeleton tool's buttons follow the history; elsewhere they stay on with a cage.
  canUndo() {
    return s().history.canUndo || (s().mode !== 'skeleton' && !!s().cage);
  },
  canRedo() {
    return s().history.canRedo || (s().mode !== 'skeleton' && !!s().cage);
  },
  selectAllOrNone() {
    if (!app.viewer) return;
    selectAllOrNone();
    cageEdited();
  },
  toggleAxis(a: number) {
    const vp = app.viewport;
    if (!vp) return;
    vp.axis = vp.axis === a ? -1 : a;
    hints.set(vp.idleHint());
  },
  skeletonDelete: () => deleteSelected(),
  skeletonSubMode: (sub) => setSub(sub),
  playPause() {
    const a = app.anim;
    if (a?.isPlaying) a.pause();
    else a?.play();
  },
  // At the Key at time, like the Add key button (README).
  addKey: () => app.anim?.addAtField(),
  setHelp: (open: boolean) => app.store.set({ help: open }),
  helpOpen: () => s().help,
};

export const actions = new Actions(host, ACTIONS);
export type AppActions = typeof actions;

/** Wire the left view's input to the app: edits, camera moves, which view is active. */
export function attachViewport(): void {
  const vp = app.viewport!;
  vp.onCageChange = () => {
    // Editing the cage during playback stops it (the edit would be overwritten next frame).
    app.anim?.pause();
    cageEdited();
  };
  vp.onActivate = () => (s().compare.active = 'left');
  vp.showsCage = () => !!s().cage;
  vp.onCameraMove = moveCamera;
  vp.onFrameRequest = frameModel;
  vp.onPoseBegin = () => beginEdit('left');
  vp.onPoseEdit = (input) => editPose('left', input);
  attachSelection(vp, 'left');
  mountSelection();
  mountPose();
}

/** Show the cage at rest + offsets (playback, scrubbing, a clicked key, video frames); no undo step. */
export function showOffsets(off: Float64Array): void {
  const rest = app.store.state.cage?.parsed.positions;
  if (!rest || rest.length !== off.length) return;
  setPose('left', poseOf(off, rest));
  mirrorEdits();
}
