// The app's one undo history (app/undo.ts over store.history): pose edits and generated-cage
// replacements undo and redo in the reverse order they happened. The real undo.ts and pose.ts
// run over a real Store; the app context is a bare one (no views) and restoring a cage is what
// installCage does to the state (the cage set, its pose at rest, the old cage's pose steps gone).
import { beforeAll, describe, expect, it, vi } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { initSync } from '../pkg/cagelab_web.js';
import { initialState, Store, type CageState } from '../src/app/store';

const h = vi.hoisted(() => ({ app: null as any }));
vi.mock('../src/app/context', () => ({ app: h.app }));
vi.mock('../src/app/load', async () => {
  const { restPose } = await import('../src/app/pose');
  return {
    restoreCage: (cage: CageState | null) => {
      h.app.store.set({ cage });
      restPose('left', cage?.parsed.positions ?? null);
    },
  };
});

// The mocked context is read when undo.ts is first imported (below), after this.
h.app = {
  store: null as unknown as Store,
  viewer: null,
  viewer2: null,
  viewport: null,
  viewport2: null,
};

const { undo, redo } = await import('../src/app/undo');
const pose = await import('../src/app/pose');

beforeAll(() => {
  initSync({ module: readFileSync(join(__dirname, '..', 'pkg', 'cagelab_web_bg.wasm')) });
});

/** A cage of `n` handles at x = 0..n-1 (only what the history needs). */
const cage = (name: string, n: number): CageState =>
  ({ name, parsed: { positions: Float64Array.from({ length: 3 * n }, (_, i) => (i % 3 === 0 ? i / 3 : 0)), vertices: n } }) as any;

const s = () => h.app.store.state;
/** Load `c` as a generated cage: what loadCageBytes(…, undoable) does to the state. */
function generate(c: CageState): void {
  const prev = s().cage;
  if (prev) s().history.push({ key: 'cage', cage: prev });
  h.app.store.set({ cage: c, selection: new Uint8Array(c.parsed.vertices).fill(1) });
  pose.restPose('left', c.parsed.positions);
}
const moveAll = (dx: number) => expect(pose.nudge('left', dx, 0, 0)).toBe(true);
/** The current cage's name and the x of its handle 0. */
const where = () => `${s().cage?.name}@${s().pose[0]}`;

describe('one undo history', () => {
  it('pose edits and cage replacements undo in reverse order, and redo forward', () => {
    h.app.store = new Store(initialState());
    generate(cage('A', 4)); // the first cage: nothing to undo
    expect(s().history.canUndo).toBe(false);
    moveAll(1); // A@1
    generate(cage('B', 6)); // B@0; A's pose steps go, the replaced A is one step
    moveAll(2); // B@2
    moveAll(3); // B@5
    expect(where()).toBe('B@5');
    const back: string[] = [];
    while (undo()) back.push(where());
    // Undo takes back B's two moves, then B itself: A is back at rest (its moves left with it).
    expect(back).toEqual(['B@2', 'B@0', 'A@0']);
    // Redo brings B back (at rest: a new cage drops the pose steps of the one it replaces).
    expect(redo()?.key).toBe('cage');
    expect(where()).toBe('B@0');
    expect(redo()).toBeNull();
    // A new edit after an undo clears redo; undo still reaches the replaced cage.
    moveAll(1);
    expect(undo()?.key).toBe('pose');
    expect(undo()?.key).toBe('cage');
    expect(where()).toBe('A@0');
  });

  it('a pose edit of the right view and a cage replacement of the left keep their order', () => {
    h.app.store = new Store(initialState());
    generate(cage('A', 3));
    // Two-cages mode: the right view's own cage and pose (pose2).
    const right = cage('R', 3);
    h.app.store.set({
      compare: { ...s().compare, mode: 'cages', cage2: right, selection2: Uint8Array.of(1, 1, 1) },
      pose2: right.parsed.positions.slice(),
    });
    expect(pose.nudge('right', 4, 0, 0)).toBe(true);
    generate(cage('B', 5));
    expect(undo()?.key).toBe('cage');
    expect(where()).toBe('A@0');
    expect(s().pose2[0]).toBe(4); // the right view's edit is still there, undone next
    expect(undo()?.key).toBe('pose2');
    expect(s().pose2[0]).toBe(0);
    expect(undo()).toBeNull();
  });
});
