// Every user action as a unit (Excalidraw's actions are the model): what it does, its keys, when
// it is enabled, and which tool it belongs to (for the help overlay). ONE keydown listener for the
// whole app dispatches keys to the first enabled action that has them; buttons run actions by id.
// The help overlay (panels/help.ts) is generated from this table, so keys and help cannot drift.
// No DOM beyond the event, no wasm: unit-tested in web/tests/actions.test.ts.

import type { Mode, Store } from './store';

/** A key: `key` is KeyboardEvent.key lower-cased ("z", "escape", " "). `ctrl` means Ctrl or ⌘ and
 * must match, as must `alt`; `shift` must match when given (undefined: either). */
export type KeySpec = { key: string; ctrl?: boolean; alt?: boolean; shift?: boolean };

/** Sections of the help overlay, one per tool (and the keys that work in every tool). */
export const TOOLS = ['Every tool', 'Camera', 'Select / Deselect', 'Deform', 'Skeleton', 'Animator', 'Help'] as const;
export type Tool = (typeof TOOLS)[number];

export type Action<H> = {
  id: string;
  label: string;
  tool: Tool;
  keys?: KeySpec[];
  /** When false, the action's button is disabled and its keys fall through to the next action. */
  enabled?: (host: H) => boolean;
  perform: (host: H) => void;
};

/** What the actions act on (app/session.ts implements it over the viewer and the panels). */
export interface ActionHost {
  readonly store: Store;
  setMode(m: Mode): void;
  frame(): void;
  resetView(): void;
  /** Undo / redo the last step of the app's one history (pose, generated cage or skeleton edit). */
  undo(): void;
  redo(): void;
  canUndo(): boolean;
  canRedo(): boolean;
  /** Select all handles, or none when some are selected. */
  selectAllOrNone(): void;
  /** Constrain deform drags to camera axis 0 / 1 / 2, or free them when already on it. */
  toggleAxis(axis: number): void;
  skeletonDelete(): void;
  skeletonSubMode(s: 'bending' | 'nodes'): void;
  playPause(): void;
  /** Add a key with the current pose at the playhead time. */
  addKey(): void;
  setHelp(open: boolean): void;
  helpOpen(): boolean;
}

const inSkeleton = (h: ActionHost) => h.store.state.mode === 'skeleton';
const mode = (id: string, label: string, m: Mode, key: string, tool: Tool = 'Every tool'): Action<ActionHost> => ({
  id,
  label,
  tool,
  keys: [{ key }],
  perform: (h) => h.setMode(m),
});

/** The app's actions, in key priority order (the first enabled action with a key takes it). */
export const ACTIONS: Action<ActionHost>[] = [
  { id: 'help', label: 'Show this help', tool: 'Help', keys: [{ key: '?' }], perform: (h) => h.setHelp(!h.helpOpen()) },
  { id: 'help-close', label: 'Close the help', tool: 'Help', keys: [{ key: 'escape' }], enabled: (h) => h.helpOpen(), perform: (h) => h.setHelp(false) },
  {
    id: 'drawer-close',
    label: 'Close the panels drawer (narrow screens)',
    tool: 'Every tool',
    keys: [{ key: 'escape' }],
    enabled: (h) => h.store.state.drawer,
    perform: (h) => h.store.set({ drawer: false }),
  },
  // The Skeleton tool's keys come first: in that tool X deletes instead of constraining to x.
  {
    id: 'skeleton-delete',
    label: 'Delete the selected node or branch',
    tool: 'Skeleton',
    keys: [{ key: 'x' }, { key: 'delete' }, { key: 'backspace' }],
    enabled: inSkeleton,
    perform: (h) => h.skeletonDelete(),
  },
  { id: 'skeleton-bending', label: 'Sub-mode: bending nodes', tool: 'Skeleton', keys: [{ key: '1' }], enabled: inSkeleton, perform: (h) => h.skeletonSubMode('bending') },
  { id: 'skeleton-nodes', label: 'Sub-mode: nodes', tool: 'Skeleton', keys: [{ key: '2' }], enabled: inSkeleton, perform: (h) => h.skeletonSubMode('nodes') },
  {
    id: 'undo',
    label: 'Undo (the last pose, cage or skeleton edit)',
    tool: 'Every tool',
    keys: [{ key: 'z', ctrl: true, shift: false }],
    enabled: (h) => h.canUndo(),
    perform: (h) => h.undo(),
  },
  {
    id: 'redo',
    label: 'Redo',
    tool: 'Every tool',
    keys: [{ key: 'z', ctrl: true, shift: true }, { key: 'y', ctrl: true }],
    enabled: (h) => h.canRedo(),
    perform: (h) => h.redo(),
  },
  mode('mode-camera', 'Camera tool', 'camera', 'escape'),
  mode('mode-select', 'Select tool (or hold Shift)', 'select', 's'),
  mode('mode-deselect', 'Deselect tool (or hold Alt)', 'deselect', 'r'),
  mode('mode-deform', 'Deform tool (or hold Ctrl)', 'deform', 'd'),
  mode('mode-skeleton', 'Skeleton tool', 'skeleton', 'k'),
  { id: 'frame', label: 'Frame the model (or double-click)', tool: 'Camera', keys: [{ key: 'f' }], perform: (h) => h.frame() },
  { id: 'front-view', label: 'Front view', tool: 'Camera', keys: [{ key: 'home' }], perform: (h) => h.resetView() },
  { id: 'select-all', label: 'Select all handles / none', tool: 'Select / Deselect', keys: [{ key: 'a' }], perform: (h) => h.selectAllOrNone() },
  ...[0, 1, 2].map(
    (a): Action<ActionHost> => ({
      id: `axis-${'xyz'[a]}`,
      label: `Constrain to the camera's ${'xyz'[a]} axis (again: free)`,
      tool: 'Deform',
      keys: [{ key: 'xyz'[a] }],
      perform: (h) => h.toggleAxis(a),
    }),
  ),
  {
    id: 'play',
    label: 'Play / pause',
    tool: 'Animator',
    keys: [{ key: ' ' }],
    enabled: (h) => h.store.state.project.anim.keys.length > 1,
    perform: (h) => h.playPause(),
  },
  { id: 'add-key', label: 'Add a key at the Key at time', tool: 'Animator', keys: [{ key: 'i' }], perform: (h) => h.addKey() },
];

/** Mouse and modifier gestures per tool (the viewport implements them; listed in the help). */
export const POINTER: Partial<Record<Tool, [string, string][]>> = {
  Camera: [
    ['Left drag', 'Rotate (turntable)'],
    ['Right drag, Shift + left drag', 'Pan'],
    ['Wheel', 'Zoom to the cursor'],
    ['Double-click', 'Frame the model'],
    ['Click (Field view)', 'Trace an integral line from the slice'],
  ],
  'Select / Deselect': [
    ['Click', 'Pick one handle'],
    ['Drag', 'Rubber band'],
    ['Hold Shift / Alt', 'Select / deselect from any tool'],
  ],
  Deform: [
    ['Left drag', 'Rotate the selection about its barycentre'],
    ['Right drag', 'Move the selection'],
    ['Wheel', 'Scale the selection'],
    ['Hold Ctrl', 'Deform from any tool'],
  ],
  Skeleton: [
    ['Click a curve', 'Add a bending node (bending sub-mode) / select (nodes sub-mode)'],
    ['Drag a node', 'Move it in the view plane'],
    ['Ctrl + click a curve', 'Insert a node'],
    ['Alt + click a curve', 'Select its branch'],
  ],
};

/** The fields of a KeyboardEvent the keymap reads. */
export type KeyLike = { key: string; ctrlKey: boolean; metaKey: boolean; altKey: boolean; shiftKey: boolean; target?: unknown };

export function keyMatches(k: KeySpec, e: KeyLike): boolean {
  // "?" is Shift+/ on most layouts: a printable key other than a letter ignores Shift.
  return (
    e.key.toLowerCase() === k.key &&
    (e.ctrlKey || e.metaKey) === !!k.ctrl &&
    e.altKey === !!k.alt &&
    (k.shift === undefined || e.shiftKey === k.shift)
  );
}

/** The one guard: keys typed into a field belong to the field; Space / Enter on a button press it. */
export function keyBelongsToTarget(e: KeyLike): boolean {
  const t = e.target as { tagName?: string; isContentEditable?: boolean } | null | undefined;
  const tag = t?.tagName ?? '';
  if (tag === 'INPUT' || tag === 'TEXTAREA' || tag === 'SELECT' || t?.isContentEditable) return true;
  return tag === 'BUTTON' && (e.key === ' ' || e.key === 'Enter');
}

/** Space / Enter on a focused element that acts as a button without being one (role="button",
 * e.g. a clickable table row): the listener clicks it, as a browser does for a button. */
export function activatesTarget(e: KeyLike): boolean {
  const t = e.target as { tagName?: string; getAttribute?: (n: string) => string | null } | null | undefined;
  return (e.key === ' ' || e.key === 'Enter') && t?.tagName !== 'BUTTON' && t?.getAttribute?.('role') === 'button';
}

const KEY_NAMES: Record<string, string> = { ' ': 'Space', escape: 'Esc', home: 'Home', delete: 'Delete', backspace: 'Backspace' };

/** "Ctrl+Shift+Z", "Esc", "Space", "?". */
export function keyLabel(k: KeySpec): string {
  const name = KEY_NAMES[k.key] ?? (k.key.length === 1 ? k.key.toUpperCase() : k.key);
  return [k.ctrl ? 'Ctrl' : '', k.alt ? 'Alt' : '', k.shift ? 'Shift' : '', name].filter(Boolean).join('+');
}

export type HelpSection = { tool: Tool; keys: { keys: string[]; label: string }[]; pointer: [string, string][] };

/** The help overlay's content: per tool, every action with keys and the pointer gestures. */
export function helpSections<H>(actions: readonly Action<H>[], pointer = POINTER): HelpSection[] {
  return TOOLS.map((tool) => ({
    tool,
    keys: actions.filter((a) => a.tool === tool && a.keys?.length).map((a) => ({ keys: a.keys!.map(keyLabel), label: a.label })),
    pointer: pointer[tool] ?? [],
  })).filter((s) => s.keys.length || s.pointer.length);
}

/** The registry: run by id, enabled tests, and the keymap. */
export class Actions<H> {
  private byId = new Map<string, Action<H>>();

  constructor(
    private host: H,
    readonly list: readonly Action<H>[],
  ) {
    for (const a of list) {
      if (this.byId.has(a.id)) throw new Error(`two actions are called ${a.id}`);
      this.byId.set(a.id, a);
    }
  }

  enabled(id: string): boolean {
    const a = this.byId.get(id);
    return !!a && (a.enabled?.(this.host) ?? true);
  }

  /** Perform `id` if it is enabled; true when it ran. */
  run(id: string): boolean {
    const a = this.byId.get(id);
    if (!a || !this.enabled(id)) return false;
    a.perform(this.host);
    return true;
  }

  /** The action that a key press performs now, if any. */
  forKey(e: KeyLike): Action<H> | null {
    if (keyBelongsToTarget(e)) return null;
    for (const a of this.list) {
      if (a.keys?.some((k) => keyMatches(k, e)) && (a.enabled?.(this.host) ?? true)) return a;
    }
    return null;
  }

  /** Handle a key press; true (and the browser's default prevented) when an action took it. */
  handleKey(e: KeyLike & { preventDefault?: () => void }): boolean {
    const a = this.forKey(e);
    if (!a) return false;
    e.preventDefault?.();
    a.perform(this.host);
    return true;
  }

  /** The app's one keydown listener (it also presses role="button" elements: activatesTarget).
   * Returns a function that removes it. */
  listen(target: Pick<Window, 'addEventListener' | 'removeEventListener'>): () => void {
    const f = (e: KeyboardEvent) => {
      if (activatesTarget(e)) {
        e.preventDefault();
        (e.target as HTMLElement).click();
      } else void this.handleKey(e);
    };
    target.addEventListener('keydown', f);
    return () => target.removeEventListener('keydown', f);
  }
}
