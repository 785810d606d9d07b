// The cage handle selection: the store holds it (AppState.selection, and compare.selection2 for
// the right view's own cage); the views report what was picked and draw what the store says.

import type { Viewport } from '../viewport';
import { app } from './context';
import { applySelection, selectedCount, selectedIndices, selectionFrom, toggleAll } from './store';

export type Side = 'left' | 'right';
const s = () => app.store.state;

/** The flags a view shows: the right one has its own only with its own cage (two-cages mode). */
export function selectionOf(side: Side): Uint8Array {
  return side === 'right' && s().compare.mode === 'cages' ? s().compare.selection2 : s().selection;
}

/** The view edits go to (see `app.act()`). */
export function activeSide(): Side {
  return app.act() === app.viewer2 && app.viewer2 ? 'right' : 'left';
}

/** Make `flags` the selection of `side`, and announce it (the views redraw from it). */
export function setSelection(side: Side, flags: Uint8Array): void {
  if (side === 'right' && s().compare.mode === 'cages') {
    s().compare.selection2 = flags;
    app.store.touch('compare');
  } else app.store.set({ selection: flags });
}

/** Handles picked in a view (a click or a band): added or removed. Returns how many changed. */
export function pick(side: Side, indices: ArrayLike<number>, op: 'add' | 'remove'): number {
  const r = applySelection(selectionOf(side), indices, op);
  if (r.changed) setSelection(side, r.flags);
  return r.changed;
}

/** The A key on the active view. */
export function selectAllOrNone(): void {
  const side = activeSide();
  setSelection(side, toggleAll(selectionOf(side)));
}

/** A view reports its picks here and asks here how many handles are selected. */
export function attachSelection(vp: Viewport, side: Side): void {
  vp.onSelect = (indices, op) => pick(side, indices, op);
  vp.selectedCount = () => selectedCount(selectionOf(side));
}

/** The viewers draw (and pose with) the store's selection; a count that does not match the
 * viewer's cage is ignored by it. */
export function drawSelection(): void {
  const { viewer, viewer2 } = app;
  viewer?.setSelection(s().selection);
  viewer2?.setSelection(selectionOf('right'));
  app.viewport?.request();
  app.viewport2?.request();
}

export function mountSelection(): void {
  app.store.subscribe(['selection', 'compare', 'cage'], drawSelection);
}

/** Test hooks: select exactly these handles of the cage (as picks would), read the selected ones. */
export const selectionHooks = {
  select: (indices: number[]) => setSelection('left', selectionFrom(s().selection.length, indices)),
  selected: () => selectedIndices(s().selection),
};
