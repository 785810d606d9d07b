// The skeleton is app state: store.skeleton (the document: nodes, edges, radii, bending nodes,
// outside flags), store.skeletonSelection, skeletonHover and skeletonSub. Edits ask the core for
// the next document (core/wasm/src/skeleton_edit.rs over core/edit's pure edits) and are steps of
// the app's one History (app/undo.ts); the views are given the document to draw; nothing is read
// back from a view. The Skeleton tool (toolbar "Skeleton" / key K) takes the left button here.
//
// Sub-modes (keys 1 / 2, like Blender's select modes): *Bending nodes* — click a curve to add a
// bending node, click one to remove it, drag one to slide it along its branch; *Nodes* — click a
// node or a curve to select it (all nodes drawn). Both: drag a node to move it in the view plane,
// Ctrl+click a curve inserts a node, Alt+click a curve selects its branch, X / Delete deletes the
// selection, Ctrl+Z / Ctrl+Shift+Z undo / redo (the app's one history).

import {
  SkeletonCharacter,
  skelBendingText,
  skelBranchNodes,
  skelClearBending,
  skelDeleteBranch,
  skelDeleteSelected,
  skelDoc,
  skelDrag,
  skelHover,
  skelPress,
  skelRelease,
  skelScreen,
  skelSuggest,
  type SkelItem,
  type SkelMode,
  type SkelPress,
  type SkelSub,
  type SkeletonEdited,
} from '../../pkg/cagelab_web.js';
import { errorMessage } from '../format';
import { plain } from '../plain';
import type { ParsedSkeleton } from '../protocol';
import type { Viewport } from '../viewport';
import { app } from './context';
import type { ModelState, SkeletonState, SkeletonStep } from './store';
import { $, hints, showMessage } from './ui';

const s = () => app.store.state;

export const POSED_HINT = 'Skeleton · drawn posed with the character: Reset pose (Cage panel) to edit it · drag: rotate the view';

/** The character the edits test nodes against, built once per model (a cache, not state). */
let character: { model: ModelState | null; ch: SkeletonCharacter } | null = null;
function characterNow(): SkeletonCharacter {
  const m = s().model;
  if (!character || character.model !== m) {
    character?.ch.free();
    character = { model: m, ch: new SkeletonCharacter(m?.points ?? new Float64Array(), m?.mesh.triangles ?? new Uint32Array()) };
  }
  return character.ch;
}

/** The document the views draw: as dragged while a drag is in progress, else the committed one. */
const drawn = (): ParsedSkeleton | null => s().skeletonDrag ?? s().skeleton?.parsed ?? null;

const mode = (): SkelMode => ({ sub: s().skeletonSub, selected: s().skeletonSelection ?? undefined });

/** The skeleton is drawn posed (bound cage away from its rest pose): edits, which work on the rest
 * skeleton, wait until the pose is reset. */
export function skeletonPosed(): boolean {
  const rest = s().cage?.parsed.positions;
  const pose = s().pose;
  return s().bound !== '' && !!rest && rest.length === pose.length && pose.some((x, i) => x !== rest[i]);
}

/** A computed, loaded or restored skeleton: the new document (its own undo steps start here). */
export function showSkeleton(name: string, parsed: ParsedSkeleton): void {
  try {
    // Bending nodes sorted, re-addressed where their (branch, t) does not fit, counts measured.
    parsed = plain(skelDoc(parsed));
  } catch (e) {
    showMessage(`${name}: ${errorMessage(e)}`);
    return;
  }
  app.viewer?.clearSlice();
  app.store.set({ skeleton: { name, parsed }, field: false });
  if (parsed.outside) showMessage(`${name}: ${parsed.outside} skeleton nodes lie outside the character.`, 'warning');
  app.viewport?.request();
}

/** Make `parsed` the skeleton's document (no undo step); `selected` the selection after it. The
 * SkeletonState object is kept: an edit is not a new skeleton (see panels/cagegen.ts). */
function setDoc(parsed: ParsedSkeleton, selected: SkelItem | null): void {
  const sk = s().skeleton;
  if (!sk) return;
  sk.parsed = parsed;
  app.store.batch(() => {
    app.store.touch('skeleton');
    // The field was built for the skeleton before the edit.
    app.store.set({ skeletonSelection: selected, skeletonHover: null, field: false });
  });
}

/** One edit: the document before it is an undo step. */
function commit(parsed: ParsedSkeleton, selected: SkelItem | null): void {
  const sk = s().skeleton;
  if (!sk) return;
  s().history.push({ key: 'skeleton', parsed: sk.parsed });
  setDoc(parsed, selected);
}

/** Put back a document the history recorded (undo / redo). */
export function applySkeletonStep(step: SkeletonStep): void {
  setDoc(step.parsed, null);
}

/** An edit's result as plain data; null when it changed nothing. */
function docOf(r: SkeletonEdited): { doc: ParsedSkeleton | null; selected: SkelItem | null; what: string } {
  const p = plain(r);
  return { doc: p.doc, selected: p.change.selected ?? null, what: p.change.what };
}

/** Run edit `f` on the current document; a failure is shown and changes nothing. */
function tryEdit<T>(label: string, f: (doc: ParsedSkeleton) => T): T | null {
  const sk = s().skeleton;
  if (!sk) return null;
  try {
    return f(sk.parsed);
  } catch (e) {
    showMessage(`${label}: ${errorMessage(e)}`);
    return null;
  }
}

/** Replace the bending nodes by the §4.2 suggestion, one undo step. The number suggested; null:
 * it failed (the message shown, the skeleton kept). */
export function suggestBending(smoothing: number, threshold: number): number | null {
  const doc = tryEdit('Suggest bending nodes', (d) => plain(skelSuggest(characterNow(), d, smoothing, threshold)));
  if (!doc) return null;
  commit(doc, null);
  const k = doc.bending.length / 3;
  hints.set(`${k} bending nodes suggested (one undo step).`);
  return k;
}

/** The suggestion with the Skeleton panel's smoothing and threshold (its button, and the Cage
 * generation panel's offer when there are no bending nodes). */
export function suggestFromPanel(): number | null {
  const num = (id: string, d: number) => {
    const x = Number($<HTMLInputElement>(id).value);
    return Number.isFinite(x) && x >= 0 ? x : d;
  };
  return suggestBending(num('skel-smoothing', 1), num('skel-threshold', 0.15));
}

export function clearBending(): boolean {
  const r = tryEdit('Skeleton', (d) => skelClearBending(d));
  if (r) commit(plain(r), null);
  return !!r;
}

/** Delete the selected node, branch or bending node (X / Delete). */
export function deleteSelected(): void {
  const r = tryEdit('Skeleton', (d) => docOf(skelDeleteSelected(characterNow(), d, mode())));
  if (!r) return;
  if (r.doc) {
    commit(r.doc, null);
    hints.set(`Deleted the ${r.what}.`);
  } else hints.set('Select a node or a branch first (Nodes sub-mode, or Alt+click a curve).');
}

/** Delete the branch of the selection (a selected branch, or the first one through a selected node). */
export function deleteBranch(): void {
  const r = tryEdit('Skeleton', (d) => skelDeleteBranch(characterNow(), d, mode()));
  if (!r) return;
  commit(plain(r), null);
  hints.set('Deleted the branch.');
}

export function setSub(sub: SkelSub): void {
  app.store.set({ skeletonSub: sub });
  hints.set(toolHint());
}

export function toolHint(): string {
  if (skeletonPosed()) return POSED_HINT;
  const both = 'drag a node: move · Ctrl+click curve: insert node · Alt+click curve: select branch · X: delete · 1/2: sub-mode · Esc: camera';
  return s().skeletonSub === 'bending'
    ? `Skeleton · bending nodes: click a curve to add, click one to remove, drag to slide · ${both}`
    : `Skeleton · nodes: click a node or a curve to select · ${both}`;
}

/** "node 12", "branch 3", "bending node 2" or '' (ids 0-based). */
export function itemText(it: SkelItem | null): string {
  return it ? `${it.kind === 'bending' ? 'bending node' : it.kind} ${it.index}` : '';
}

/** The press in progress (a drag is computed from the committed document, store.skeleton). */
let press: SkelPress | null = null;

function pointer(vp: Viewport, x: number, y: number, e?: { ctrlKey: boolean; metaKey: boolean; altKey: boolean }) {
  return { x, y, w: vp.canvas.clientWidth, h: vp.canvas.clientHeight, ctrl: !!(e && (e.ctrlKey || e.metaKey)), alt: !!e?.altKey };
}

const RELEASED: Record<string, string> = {
  added: 'Bending node added.',
  removed: 'Bending node removed.',
  slid: 'Bending node moved along its branch.',
  moved: 'Node moved.',
  inserted: 'Node inserted.',
};

/** Left press at (x, y) of `vp`: true when the skeleton takes it (else the camera orbits). */
export function pressAt(vp: Viewport, x: number, y: number, e: PointerEvent): boolean {
  if (!s().skeleton || !s().display['show-skeleton']) return false;
  if (skeletonPosed()) {
    // The drag orbits; the hint says why the skeleton does not take it.
    hints.set(POSED_HINT);
    return false;
  }
  const p = tryEdit('Skeleton', (d) => skelPress(s().camera, d, mode(), pointer(vp, x, y, e)));
  press?.free();
  press = p ?? null;
  return !!p;
}

/** A drag step: store.skeletonDrag is the document as dragged; store.skeleton stays the one
 * before until the release commits the drag (one undo step). */
export function dragTo(vp: Viewport, x: number, y: number): void {
  const p = press;
  if (!p) return;
  const r = tryEdit('Skeleton', (d) => docOf(skelDrag(characterNow(), s().camera, d, p, mode(), pointer(vp, x, y))));
  if (r?.doc) app.store.set({ skeletonDrag: r.doc, skeletonSelection: r.selected });
}

export function release(): void {
  const p = press;
  const sk = s().skeleton;
  if (!p || !sk) return;
  press = null;
  const before = sk.parsed;
  const r = tryEdit('Skeleton', () => docOf(skelRelease(characterNow(), s().skeletonDrag ?? before, p, mode())));
  p.free();
  app.store.batch(() => {
    if (s().skeletonDrag) app.store.set({ skeletonDrag: null });
    if (!r) return;
    if (r.doc) commit(r.doc, r.selected);
    else app.store.set({ skeletonSelection: r.selected });
  });
  if (!r) return;
  const out = r.doc?.outside ?? 0;
  if (r.what === 'moved' && out > before.outside) hints.set(`Node moved outside the character (${out} outside: drawn red).`);
  else if (r.what === 'selected') hints.set(`Selected ${itemText(r.selected)}.`);
  else if (RELEASED[r.what]) hints.set(RELEASED[r.what]);
}

export function hoverAt(vp: Viewport, x: number, y: number): void {
  if (!s().skeleton || skeletonPosed()) return;
  const h = tryEdit('Skeleton', (d) => skelHover(s().camera, d, mode(), pointer(vp, x, y)).selected ?? null);
  const old = s().skeletonHover;
  if (h?.kind !== old?.kind || h?.index !== old?.index) app.store.set({ skeletonHover: h ?? null });
}

/** The views draw the store's skeleton, selection and hover. */
function drawSkeleton(): void {
  const sk = drawn();
  const look = { selected: s().skeletonSelection ?? undefined, hover: s().skeletonHover ?? undefined, allNodes: s().mode === 'skeleton' && s().skeletonSub === 'nodes' };
  try {
    app.viewer?.drawSkeleton(sk ?? undefined, look);
  } catch (e) {
    showMessage(`Skeleton: ${errorMessage(e)}`);
  }
  app.viewport?.request();
}

/** Wire the Skeleton tool to view `vp`, and keep the views drawing the skeleton. */
export function mountSkeleton(vp: Viewport | null): void {
  let shown: SkeletonState | null = null;
  app.store.subscribe(['skeleton'], () => {
    // A new skeleton (or none): the old one's steps leave the history, its selection goes.
    if (s().skeleton === shown) return;
    shown = s().skeleton;
    s().history.drop((step) => step.key === 'skeleton');
    app.store.set({ skeletonSelection: null, skeletonHover: null, skeletonDrag: null });
  });
  app.store.subscribe(['skeleton', 'skeletonDrag', 'skeletonSelection', 'skeletonHover', 'skeletonSub', 'mode'], drawSkeleton);
  app.store.subscribe(['mode'], () => s().mode !== 'skeleton' && s().skeletonHover && app.store.set({ skeletonHover: null }));
  if (!vp) return;
  vp.tool = {
    down: (x, y, e) => pressAt(vp, x, y, e),
    move: (x, y) => dragTo(vp, x, y),
    up: () => release(),
    hover: (x, y) => hoverAt(vp, x, y),
    hint: toolHint,
  };
}

/** The document drawn (mid-drag: as dragged), for the test hooks. */
const doc = () => drawn() ?? undefined;

/** Test hooks: where the skeleton's points are on screen (the app's camera), its branches, and a
 * hover as the pointer makes it. Named as the specs used them. */
export const skeletonHooks = {
  skelBranchCount: () => doc()?.branches ?? 0,
  skelBranchScreen: (b: number, t: number, w: number, h: number) => (doc() ? skelScreen(s().camera, doc()!, { kind: 'branch', index: b, t }, w, h) : []),
  skelNodeScreen: (i: number, w: number, h: number) => (doc() ? skelScreen(s().camera, doc()!, { kind: 'node', index: i }, w, h) : []),
  skelBendingScreen: (i: number, w: number, h: number) => (doc() ? skelScreen(s().camera, doc()!, { kind: 'bending', index: i }, w, h) : []),
  skelBranchNodes: (b: number) => (doc() ? skelBranchNodes(doc()!, b) : new Uint32Array()),
  skelBendingText: () => (doc() ? skelBendingText(doc()!) : ''),
  skelHover: (x: number, y: number) => app.viewport && hoverAt(app.viewport, x, y),
};
