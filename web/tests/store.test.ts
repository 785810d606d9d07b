import { describe, expect, it } from 'vitest';
import { applySelection, defaultDisplay, initialState, mergeDisplay, selectedCount, selectedIndices, selectionFrom, Store, toggleAll } from '../src/app/store';

describe('Store', () => {
  it('set assigns and tells the listeners of the changed keys only', () => {
    const st = new Store(initialState());
    const seen: string[][] = [];
    st.subscribe(['coords'], (_s, changed) => seen.push([...changed].map(String)));
    let all = 0;
    st.subscribe(null, () => all++);
    st.set({ mode: 'deform' });
    expect(st.state.mode).toBe('deform');
    expect(seen).toEqual([]);
    expect(all).toBe(1);
    st.set({ coords: 'green' });
    expect(st.state.coords).toBe('green');
    expect(seen).toEqual([['coords']]);
    expect(all).toBe(2);
  });

  it('touch announces in-place changes; unsubscribe stops the calls', () => {
    const st = new Store(initialState());
    let n = 0;
    const off = st.subscribe(['project'], (s) => (n += s.project.anim.keys.length));
    st.state.project.anim.keys.push({ time: 1, offsets: [0, 0, 0] });
    st.touch('project');
    expect(n).toBe(1);
    off();
    st.touch('project');
    expect(n).toBe(1);
  });

  it('batch announces once, with every changed key', () => {
    const st = new Store(initialState());
    const calls: string[][] = [];
    st.subscribe(null, (_s, changed) => calls.push([...changed].map(String).sort()));
    st.batch(() => {
      st.set({ mode: 'select' });
      st.set({ field: true });
      st.touch('mode');
    });
    expect(calls).toEqual([['field', 'mode']]);
  });

  it('changes made by a listener are announced in a further round', () => {
    const st = new Store(initialState());
    st.subscribe(['skeleton'], () => st.set({ field: false }));
    const fields: boolean[] = [];
    st.subscribe(['field'], (s) => fields.push(s.field));
    st.set({ field: true });
    st.set({ skeleton: null });
    expect(fields).toEqual([true, false]);
  });

  it('a listener that keeps changing the state stops after a bounded number of rounds', () => {
    const st = new Store(initialState());
    let n = 0;
    st.subscribe(['edits'], (s) => {
      n++;
      st.set({ edits: s.edits + 1 });
    });
    st.set({ edits: 1 });
    expect(n).toBeLessThanOrEqual(16);
    expect(n).toBeGreaterThan(1);
  });

  it('the initial state is plain data (structured-cloneable)', () => {
    const s = initialState();
    expect(structuredClone(s)).toEqual(s);
    expect(s.model).toBeNull();
    expect(s.mode).toBe('camera');
    expect(s.project.anim.keys).toEqual([]);
  });
});

describe('mergeDisplay', () => {
  it('keeps known keys with the right type, ignores the rest', () => {
    const d = mergeDisplay(defaultDisplay(), {
      shading: 'flat',
      wireframe: true,
      opacity: 0.5, // wrong type: ignored
      'show-cage': 'yes', // wrong type: ignored
      color: 'x'.repeat(40), // too long: ignored
      unknown: 'z',
    });
    expect(d.shading).toBe('flat');
    expect(d.wireframe).toBe(true);
    expect(d.opacity).toBe('1');
    expect(d['show-cage']).toBe(true);
    expect(d.color).toBe('#ccc2b3');
    expect('unknown' in d).toBe(false);
  });

  it('a missing or malformed display gives the base', () => {
    expect(mergeDisplay(defaultDisplay(), null)).toEqual(defaultDisplay());
    expect(mergeDisplay(defaultDisplay(), 'flat')).toEqual(defaultDisplay());
  });
});

describe('cage handle selection (the store owns it; views only draw it)', () => {
  it('picks add and remove handles, ignore bad indices, and count what changed', () => {
    const a = new Uint8Array(6);
    const r1 = applySelection(a, [1, 3, 3, 9, -1, 2.5], 'add');
    expect(Array.from(r1.flags)).toEqual([0, 1, 0, 1, 0, 0]);
    expect(r1.changed).toBe(2);
    expect(Array.from(a), 'the old flags are left alone').toEqual([0, 0, 0, 0, 0, 0]);
    const r2 = applySelection(r1.flags, [3, 4], 'remove');
    expect(selectedIndices(r2.flags)).toEqual([1]);
    expect(r2.changed).toBe(1);
    expect(selectedCount(r2.flags)).toBe(1);
  });
  it('A selects all when none is selected, else none; a stored selection is rebuilt for its cage', () => {
    expect(selectedCount(toggleAll(new Uint8Array(4)))).toBe(4);
    expect(selectedCount(toggleAll(selectionFrom(4, [2])))).toBe(0);
    expect(selectedIndices(selectionFrom(5, [4, 0, 7]))).toEqual([0, 4]);
  });
  it('is announced to subscribers of selection, starting empty', () => {
    const st = new Store(initialState());
    expect(st.state.selection.length).toBe(0);
    const seen: number[] = [];
    st.subscribe(['selection'], (s) => seen.push(selectedCount(s.selection)));
    st.set({ selection: selectionFrom(3, [0, 2]) });
    expect(seen).toEqual([2]);
  });
});
