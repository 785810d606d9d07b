import { describe, expect, it } from 'vitest';
import { ACTIONS, Actions, activatesTarget, helpSections, keyBelongsToTarget, keyLabel, keyMatches, POINTER, type ActionHost, type KeyLike } from '../src/app/actions';
import { initialState, Store } from '../src/app/store';

/** A host that records what the actions asked for. */
function fakeHost() {
  const calls: string[] = [];
  const store = new Store(initialState());
  let help = false;
  let cage = false;
  const host: ActionHost = {
    store,
    setMode: (m) => {
      calls.push(`mode:${m}`);
      store.set({ mode: m });
    },
    frame: () => calls.push('frame'),
    resetView: () => calls.push('front'),
    undo: () => calls.push('undo'),
    redo: () => calls.push('redo'),
    canUndo: () => cage,
    canRedo: () => cage,
    selectAllOrNone: () => calls.push('all'),
    toggleAxis: (a) => calls.push(`axis:${a}`),
    skeletonDelete: () => calls.push('skel-delete'),
    skeletonSubMode: (s) => calls.push(`sub:${s}`),
    playPause: () => calls.push('play'),
    addKey: () => calls.push('key'),
    setHelp: (o) => {
      help = o;
      calls.push(`help:${o}`);
    },
    helpOpen: () => help,
  };
  return { host, calls, store, setCage: (c: boolean) => (cage = c) };
}

const key = (k: string, mods: Partial<KeyLike> = {}): KeyLike & { prevented: boolean; preventDefault(): void } => ({
  key: k,
  ctrlKey: false,
  metaKey: false,
  altKey: false,
  shiftKey: false,
  prevented: false,
  preventDefault() {
    this.prevented = true;
  },
  ...mods,
});

describe('keyMatches', () => {
  it('needs Ctrl/⌘ and Alt to match, Shift only when given', () => {
    expect(keyMatches({ key: 'z', ctrl: true, shift: false }, key('z', { ctrlKey: true }))).toBe(true);
    expect(keyMatches({ key: 'z', ctrl: true, shift: false }, key('z', { metaKey: true }))).toBe(true);
    expect(keyMatches({ key: 'z', ctrl: true, shift: false }, key('Z', { ctrlKey: true, shiftKey: true }))).toBe(false);
    expect(keyMatches({ key: 'z', ctrl: true, shift: true }, key('Z', { ctrlKey: true, shiftKey: true }))).toBe(true);
    expect(keyMatches({ key: 's' }, key('S', { shiftKey: true }))).toBe(true);
    expect(keyMatches({ key: 's' }, key('s', { altKey: true }))).toBe(false);
    expect(keyMatches({ key: 's' }, key('s', { ctrlKey: true }))).toBe(false);
    expect(keyMatches({ key: '?' }, key('?', { shiftKey: true }))).toBe(true);
  });
});

describe('keyBelongsToTarget (the one input guard)', () => {
  it('keys typed in fields are theirs; Space and Enter on a button press the button', () => {
    for (const tagName of ['INPUT', 'TEXTAREA', 'SELECT']) expect(keyBelongsToTarget(key('s', { target: { tagName } }))).toBe(true);
    expect(keyBelongsToTarget(key('s', { target: { tagName: 'DIV', isContentEditable: true } }))).toBe(true);
    expect(keyBelongsToTarget(key(' ', { target: { tagName: 'BUTTON' } }))).toBe(true);
    expect(keyBelongsToTarget(key('s', { target: { tagName: 'BUTTON' } }))).toBe(false);
    expect(keyBelongsToTarget(key('s', { target: { tagName: 'CANVAS' } }))).toBe(false);
    expect(keyBelongsToTarget(key('s'))).toBe(false);
  });
});

describe('activatesTarget', () => {
  it('Space and Enter press an element with role="button" that is not a button; other keys and elements do not', () => {
    const row = (role: string | null, tagName = 'TR') => ({ tagName, getAttribute: (n: string) => (n === 'role' ? role : null) });
    expect(activatesTarget(key('Enter', { target: row('button') }))).toBe(true);
    expect(activatesTarget(key(' ', { target: row('button') }))).toBe(true);
    expect(activatesTarget(key('x', { target: row('button') }))).toBe(false);
    expect(activatesTarget(key('Enter', { target: row(null) }))).toBe(false);
    // a real button is pressed by the browser itself
    expect(activatesTarget(key('Enter', { target: row('button', 'BUTTON') }))).toBe(false);
    expect(activatesTarget(key('Enter'))).toBe(false);
  });
});

describe('Actions keymap', () => {
  it('dispatches tool keys, and ignores keys typed in a field', () => {
    const { host, calls } = fakeHost();
    const a = new Actions(host, ACTIONS);
    const e = key('d');
    expect(a.handleKey(e)).toBe(true);
    expect(e.prevented).toBe(true);
    expect(a.handleKey(key('s', { target: { tagName: 'INPUT' } }))).toBe(false);
    expect(a.handleKey(key('q'))).toBe(false);
    expect(calls).toEqual(['mode:deform']);
  });

  it('X constrains to x, except in the Skeleton tool where it deletes', () => {
    const { host, calls } = fakeHost();
    const a = new Actions(host, ACTIONS);
    a.handleKey(key('x'));
    a.handleKey(key('k'));
    a.handleKey(key('x'));
    a.handleKey(key('Delete'));
    a.handleKey(key('2'));
    a.handleKey(key('Escape'));
    a.handleKey(key('2')); // not a key outside the Skeleton tool
    expect(calls).toEqual(['axis:0', 'mode:skeleton', 'skel-delete', 'skel-delete', 'sub:nodes', 'mode:camera']);
  });

  it('undo and redo need something to undo; Ctrl+Shift+Z and Ctrl+Y redo', () => {
    const { host, calls, setCage } = fakeHost();
    const a = new Actions(host, ACTIONS);
    expect(a.handleKey(key('z', { ctrlKey: true }))).toBe(false);
    setCage(true);
    a.handleKey(key('z', { ctrlKey: true }));
    a.handleKey(key('Z', { ctrlKey: true, shiftKey: true }));
    a.handleKey(key('y', { ctrlKey: true }));
    expect(calls).toEqual(['undo', 'redo', 'redo']);
    expect(a.enabled('undo')).toBe(true);
  });

  it('Space plays only with two keys or more; Esc closes the help before it changes the tool', () => {
    const { host, calls, store } = fakeHost();
    const a = new Actions(host, ACTIONS);
    expect(a.handleKey(key(' '))).toBe(false);
    store.state.project.anim.keys.push({ time: 0, offsets: [] }, { time: 1, offsets: [] });
    expect(a.handleKey(key(' '))).toBe(true);
    a.handleKey(key('?', { shiftKey: true }));
    a.handleKey(key('Escape'));
    a.handleKey(key('Escape'));
    expect(calls).toEqual(['play', 'help:true', 'help:false', 'mode:camera']);
  });

  it('Esc closes the panels drawer (narrow screens) before it changes the tool: one listener for both', () => {
    const { host, calls, store } = fakeHost();
    const a = new Actions(host, ACTIONS);
    store.set({ drawer: true, mode: 'deform' });
    expect(a.handleKey(key('Escape'))).toBe(true);
    expect(store.state.drawer).toBe(false);
    expect(calls).toEqual([]);
    a.handleKey(key('Escape'));
    expect(calls).toEqual(['mode:camera']);
  });

  it('run performs by id only when enabled', () => {
    const { host, calls } = fakeHost();
    const a = new Actions(host, ACTIONS);
    expect(a.run('redo')).toBe(false);
    expect(a.run('frame')).toBe(true);
    expect(a.run('no-such-action')).toBe(false);
    expect(calls).toEqual(['frame']);
  });

  it('refuses two actions with one id', () => {
    const { host } = fakeHost();
    expect(() => new Actions(host, [ACTIONS[0], ACTIONS[0]])).toThrow(/two actions/);
  });

  it('no two actions take the same key in the same situation unless one is ordered to win', () => {
    // Same key + modifiers in two actions is allowed only when the first has an enabled test.
    const seen = new Map<string, string>();
    for (const act of ACTIONS)
      for (const k of act.keys ?? []) {
        const id = keyLabel(k);
        const first = seen.get(id);
        if (first) expect(ACTIONS.find((x) => x.id === first)!.enabled, `${id}: ${first} and ${act.id}`).toBeDefined();
        else seen.set(id, act.id);
      }
  });
});

describe('help overlay content', () => {
  it('lists every action that has a key, with all its keys, under its tool', () => {
    const sections = helpSections(ACTIONS, POINTER);
    for (const act of ACTIONS.filter((x) => x.keys?.length)) {
      const sec = sections.find((s) => s.tool === act.tool);
      expect(sec, act.id).toBeDefined();
      const row = sec!.keys.find((r) => r.label === act.label);
      expect(row, act.id).toBeDefined();
      expect(row!.keys).toEqual(act.keys!.map(keyLabel));
    }
    const rows = sections.reduce((n, s) => n + s.keys.length, 0);
    expect(rows).toBe(ACTIONS.filter((x) => x.keys?.length).length);
  });

  it('labels keys as people write them', () => {
    expect(keyLabel({ key: 'z', ctrl: true, shift: true })).toBe('Ctrl+Shift+Z');
    expect(keyLabel({ key: ' ' })).toBe('Space');
    expect(keyLabel({ key: 'escape' })).toBe('Esc');
    expect(keyLabel({ key: '?' })).toBe('?');
  });
});
