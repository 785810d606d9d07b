// The pose is app state (store.pose) with the app's one undo History; edits are the core's pure
// poseEdit (core/wasm/src/pose_edit.rs over core/edit/src/posing.rs), loaded here from web/pkg.
import { beforeAll, describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { cameraMove, defaultCamera, initSync, poseEdit } from '../pkg/cagelab_web.js';
import { History, initialState, stepNow, Store, type PoseStep } from '../src/app/store';

beforeAll(() => {
  initSync({ module: readFileSync(join(__dirname, '..', 'pkg', 'cagelab_web_bg.wasm')) });
});

// A unit square's corners, z = 0.
const square = () => Float64Array.of(0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0);
const at = (p: Float64Array, i: number) => Array.from(p.subarray(3 * i, 3 * i + 3));
const camera = () => cameraMove(defaultCamera(), { kind: 'frontView', lo: [0, 0, 0], hi: [1, 1, 0] }, 800, 600);

describe('History', () => {
  it('undo gives back the state before each edit, redo the one after; a new edit clears redo', () => {
    const h = new History<number>(3);
    let cur = 0;
    for (const next of [1, 2, 3, 4]) {
      h.push(cur);
      cur = next;
    }
    // Limit 3: the oldest step (0) is gone.
    const back: number[] = [];
    for (let r = h.undo(() => cur); r !== null; r = h.undo(() => cur)) back.push((cur = r));
    expect(back).toEqual([3, 2, 1]);
    expect(h.canUndo).toBe(false);
    expect(h.redo(() => cur)).toBe(2);
    cur = 2;
    h.push(cur);
    expect(h.canRedo).toBe(false);
  });

  it('drop forgets the steps of a replaced cage only', () => {
    const h = new History<PoseStep>(10);
    h.push({ key: 'pose', pose: square() });
    h.push({ key: 'pose2', pose: square() });
    h.drop((s) => s.key === 'pose2');
    expect(h.undo((p) => p)?.key).toBe('pose');
    expect(h.canUndo).toBe(false);
  });
});

describe('pose edits', () => {
  it('move only the selected handles and return a new pose; the stored one is kept for undo', () => {
    const store = new Store(initialState());
    store.set({ pose: square() });
    const sel = Uint8Array.of(0, 1, 1, 0);
    const before = store.state.pose;
    store.state.history.push({ key: 'pose', pose: before });
    const moved = new Float64Array(poseEdit(camera(), before, sel, { kind: 'nudge', d: [0.5, 0, 0.25] }));
    store.set({ pose: moved });
    expect(at(moved, 1)).toEqual([1.5, 0, 0.25]);
    expect(at(moved, 2)).toEqual([1.5, 1, 0.25]);
    expect(at(moved, 0)).toEqual([0, 0, 0]);
    expect(Array.from(before)).toEqual(Array.from(square()));
    const prev = store.state.history.undo((p) => stepNow(store.state, p));
    expect(prev).toEqual({ key: 'pose', pose: before });
    expect(prev?.key === 'pose' && prev.pose).toBe(before);
  });

  it('a right drag moves the selection along the camera right axis; scale keeps its barycentre', () => {
    const sel = Uint8Array.of(1, 1, 0, 0);
    const p = square();
    const t = new Float64Array(poseEdit(camera(), p, sel, { kind: 'translate', dx: 40, dy: 0, h: 600, axis: -1 }));
    // Front view: camera right is +x.
    expect(t[0]).toBeGreaterThan(0);
    expect(t[1]).toBeCloseTo(0, 9);
    expect(t[2]).toBeCloseTo(0, 9);
    expect(t[3] - t[0]).toBeCloseTo(1, 9);
    const sc = new Float64Array(poseEdit(camera(), p, sel, { kind: 'scale', steps: 3 }));
    expect((sc[0] + sc[3]) / 2).toBeCloseTo(0.5, 12);
    expect(sc[3] - sc[0]).toBeCloseTo(1.05 ** 3, 12);
  });

  it('nothing selected or a size mismatch leaves the pose as it is', () => {
    const p = square();
    expect(Array.from(poseEdit(camera(), p, new Uint8Array(4), { kind: 'nudge', d: [1, 1, 1] }))).toEqual(Array.from(p));
    expect(Array.from(poseEdit(camera(), p, new Uint8Array(3).fill(1), { kind: 'nudge', d: [1, 1, 1] }))).toEqual(Array.from(p));
  });
});
