// The skeleton is app state (store.skeleton, skeletonSelection, skeletonDrag) and its edits are
// steps of the app's one History: the real app/skeleton.ts and app/undo.ts over a real Store and
// the built wasm core (web/pkg), a bare app context (no views) and the messages recorded instead
// of shown. Pointer input comes through the same functions the Skeleton tool's view calls.
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { cameraMove, defaultCamera, initSync, skelDoc } from '../pkg/cagelab_web.js';
import { initialState, stepNow, Store, type SkeletonState } from '../src/app/store';
import type { ParsedSkeleton } from '../src/protocol';

const h = vi.hoisted(() => ({ app: null as any, messages: [] as string[], hints: [] as string[] }));
vi.mock('../src/app/context', () => ({ app: h.app }));
vi.mock('../src/app/load', () => ({ restoreCage: () => {} }));
vi.mock('../src/app/ui', () => ({
  $: () => ({ value: '' }),
  showMessage: (t: string) => h.messages.push(t),
  hints: { set: (t: string) => h.hints.push(t), idle: () => {}, enter: () => {} },
}));
h.app = { store: null as unknown as Store, viewer: null, viewer2: null, viewport: null, viewport2: null };

const sk = await import('../src/app/skeleton');
const { undo, redo } = await import('../src/app/undo');
const { plain } = await import('../src/plain');

beforeAll(() => {
  initSync({ module: readFileSync(join(__dirname, '..', 'pkg', 'cagelab_web_bg.wasm')) });
});

const W = 800;
const H = 600;
/** A view of W×H px: all the Skeleton tool reads of it. */
const vp = { canvas: { clientWidth: W, clientHeight: H } } as any;
const ev = (o: Partial<PointerEvent> = {}) => ({ ctrlKey: false, metaKey: false, altKey: false, ...o }) as PointerEvent;

/** A "T" in the z = 0 plane (centre 0, arms to (−2, 0), (2, 0), (0, 2), nodes every 1), as the
 * worker would give it; no bending nodes. */
function tee(): ParsedSkeleton {
  const nodes = Float64Array.of(0, 0, 0, -1, 0, 0, -2, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0, 0, 2, 0);
  const edges = Uint32Array.of(0, 1, 1, 2, 0, 3, 3, 4, 0, 5, 5, 6);
  const doc = { nodes, edges, radii: new Float64Array(7).fill(0.5), bending: new Float64Array(), bendingParams: new Float64Array(), outsideNodes: new Uint32Array() };
  return plain(skelDoc(doc));
}

/** A fresh app state with the T shown, framed from the front. */
function start(): Store {
  const store = new Store(initialState());
  h.app.store = store;
  h.messages.length = 0;
  sk.mountSkeleton(vp);
  store.set({ camera: cameraMove(defaultCamera(), { kind: 'frontView', lo: [-2, 0, 0], hi: [2, 2, 0] }, W, H) });
  sk.showSkeleton('tee', tee());
  return store;
}

const doc = (store: Store) => store.state.skeleton!.parsed;
const arrays = (p: ParsedSkeleton) => [p.nodes, p.edges, p.radii, p.bending, p.bendingParams, p.outsideNodes].map((a) => Array.from(a));
/** Screen position of the point at fraction t of the branch through node `n`. */
function onBranchOf(n: number, t: number): [number, number] {
  for (let b = 0; b < sk.skeletonHooks.skelBranchCount(); b++) {
    if (Array.from(sk.skeletonHooks.skelBranchNodes(b)).includes(n)) {
      const p = sk.skeletonHooks.skelBranchScreen(b, t, W, H);
      return [p[0], p[1]];
    }
  }
  throw new Error(`no branch through node ${n}`);
}
function click(x: number, y: number, e?: Partial<PointerEvent>): boolean {
  const took = sk.pressAt(vp, x, y, ev(e));
  sk.release();
  return took;
}

describe('the skeleton slice of the store', () => {
  it('starts empty, and a skeleton step records the document now', () => {
    const s = initialState();
    expect([s.skeleton, s.skeletonSelection, s.skeletonHover, s.skeletonDrag, s.skeletonSub]).toEqual([null, null, null, null, 'bending']);
    const a = tee();
    const b = tee();
    s.skeleton = { name: 'tee', parsed: b };
    expect(stepNow(s, { key: 'skeleton', parsed: a })).toEqual({ key: 'skeleton', parsed: b });
  });

  it('a loaded document is made consistent: branch count, valences and kinds measured in the core', () => {
    const p = tee();
    expect(p.branches).toBe(3);
    expect([p.leaves, p.branching]).toEqual([3, 1]);
    expect(Array.from(p.valences)).toEqual([3, 2, 1, 2, 1, 2, 1]);
  });
});

describe('skeleton edits are steps of the one history', () => {
  it('a click on a curve adds a bending node; undo restores the exact previous skeleton, redo re-applies', () => {
    const store = start();
    const before = doc(store);
    const kept = arrays(before);
    // 3 px beside the vertical +y arm, at its middle
    const [x, y] = onBranchOf(6, 0.5);
    expect(click(x + 3, y)).toBe(true);
    const after = doc(store);
    expect(after).not.toBe(before);
    expect(after.bending.length / 3).toBe(1);
    // the node is on the +y arm at y = 1 (the branch's middle), the state's (branch, t) say so
    expect(after.bending[0]).toBeCloseTo(0, 6);
    expect(after.bending[1]).toBeCloseTo(1, 3);
    expect(store.state.skeleton!.name).toBe('tee');
    expect(arrays(before)).toEqual(kept);
    expect(undo()?.key).toBe('skeleton');
    expect(doc(store)).toBe(before);
    expect(arrays(doc(store))).toEqual(kept);
    expect(redo()?.key).toBe('skeleton');
    expect(arrays(doc(store))).toEqual(arrays(after));
    expect(store.state.history.canRedo).toBe(false);
  });

  it('a drag changes only skeletonDrag until the release commits it as one step', () => {
    const store = start();
    const [x, y] = onBranchOf(6, 0.5);
    click(x, y + 3);
    const placed = doc(store);
    const t0 = placed.bendingParams[1];
    const p = sk.skeletonHooks.skelBendingScreen(0, W, H);
    expect(sk.pressAt(vp, p[0], p[1], ev())).toBe(true);
    const [gx, gy] = onBranchOf(6, 0.8);
    for (let k = 1; k <= 4; k++) sk.dragTo(vp, p[0] + ((gx - p[0]) * k) / 4 + 4, p[1] + ((gy - p[1]) * k) / 4);
    expect(doc(store)).toBe(placed);
    expect(store.state.skeletonDrag!.bendingParams[1]).not.toBe(t0);
    sk.release();
    expect(store.state.skeletonDrag).toBeNull();
    const t1 = doc(store).bendingParams[1];
    expect(Math.abs(Math.abs(t1 - t0) - 0.3)).toBeLessThan(0.05);
    undo();
    expect(doc(store)).toBe(placed);
    undo();
    expect(doc(store).bending.length).toBe(0);
    expect(undo()).toBeNull();
  });

  it('Alt+click selects a branch; deleting it is one step that undo takes back', () => {
    const store = start();
    const [x, y] = onBranchOf(6, 0.5);
    click(x, y, { altKey: true });
    expect(store.state.skeletonSelection?.kind).toBe('branch');
    expect(sk.itemText(store.state.skeletonSelection)).toMatch(/^branch \d$/);
    const before = doc(store);
    sk.deleteSelected();
    expect(doc(store).leaves).toBe(2);
    expect(store.state.skeletonSelection).toBeNull();
    undo();
    expect(doc(store)).toBe(before);
    expect(doc(store).leaves).toBe(3);
  });

  it('an edit with a bad argument leaves the skeleton and the history unchanged, with a message', () => {
    const store = start();
    const before = doc(store);
    store.set({ skeletonSelection: { kind: 'node', index: 99 } });
    sk.deleteSelected();
    expect(doc(store)).toBe(before);
    expect(store.state.history.canUndo).toBe(false);
    expect(h.messages.at(-1)).toMatch(/^Skeleton: .*does not exist/);
    // nothing to clear: no step either
    expect(sk.clearBending()).toBe(false);
    expect(store.state.history.canUndo).toBe(false);
  });

  it("a new skeleton drops the old one's steps; pose and skeleton steps undo in the order they happened", () => {
    const store = start();
    const [x, y] = onBranchOf(6, 0.5);
    click(x, y + 3);
    expect(store.state.history.canUndo).toBe(true);
    const old: SkeletonState = store.state.skeleton!;
    sk.showSkeleton('again', tee());
    expect(store.state.skeleton).not.toBe(old);
    expect(store.state.history.canUndo).toBe(false);
    // a pose step, then a skeleton step: undo takes the skeleton's first
    store.set({ pose: Float64Array.of(1, 2, 3) });
    store.state.history.push({ key: 'pose', pose: Float64Array.of(0, 0, 0) });
    click(x, y + 3);
    expect(undo()?.key).toBe('skeleton');
    expect(doc(store).bending.length).toBe(0);
    expect(undo()?.key).toBe('pose');
    expect(Array.from(store.state.pose)).toEqual([0, 0, 0]);
  });
});
