// The Skeleton edit tool (issue 6): toolbar "Skeleton" / key K. Input goes to the wasm Viewer
// (picking, drags, edits and undo live in Rust: core/web/src/skeleton_edit.rs); this module wires
// the panel, the keys, and copies the edited skeleton back into the app state after each edit.
//
// Sub-modes (keys 1 / 2, like Blender's select modes): *Bending nodes* — click a curve to add a
// bending node, click one to remove it, drag one to slide it along its branch; *Nodes* — click a
// node or a curve to select it (all nodes drawn). Both: drag a node to move it in the view plane,
// Ctrl+click a curve inserts a node, Alt+click a curve selects its branch, X / Delete deletes the
// selection, Ctrl+Z / Ctrl+Shift+Z undo / redo.

import type { Viewer } from '../pkg/cagelab_web.js';
import type { Mode, Viewport } from './viewport';

/** The skeleton as the app keeps it (`state.skeleton.parsed`). */
export type SkeletonData = {
  /** #N×3 node positions. */
  nodes: Float64Array;
  /** #E×2 node ids. */
  edges: Uint32Array;
  /** #N radii (distance to the skin), or empty. */
  radii: Float64Array;
  /** #N edge counts (1 = leaf, ≥ 3 = branching). */
  valences: Uint32Array;
  leaves: number;
  branching: number;
  /** #B×3 bending node positions. */
  bending: Float64Array;
  /** #B×2 (branch id, t = arc-length fraction along the branch), same order as `bending`. */
  bendingParams?: Float64Array;
  /** Number of nodes outside the character. */
  outside: number;
  /** Ids of the nodes outside the character. */
  outsideNodes?: Uint32Array;
};

export type SkeletonToolHooks = {
  /** The current skeleton entry of the app state (null = none). */
  skeleton(): { name: string; parsed: SkeletonData } | null;
  /** After every edit (the parsed skeleton was updated in place). */
  changed(): void;
  setMode(m: Mode): void;
  hint(text: string): void;
  message(text: string, kind?: 'error' | 'warning' | 'info'): void;
};

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

function download(text: string, name: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type: 'text/plain' }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

function isTyping(e: KeyboardEvent): boolean {
  const t = e.target as HTMLElement | null;
  return !!t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT');
}

const POSED_HINT = 'Skeleton · drawn posed with the character: Reset pose (Cage panel) to edit it · drag: rotate the view';

export class SkeletonTool {
  sub: 'bending' | 'nodes' = 'bending';
  /** Duration of the last pick on pointer down, ms (shown in the panel's title; for figures). */
  lastPickMs = 0;

  constructor(
    private v: Viewer,
    private vp: Viewport,
    private hooks: SkeletonToolHooks,
  ) {
    vp.tool = {
      down: (x, y, e) => this.down(x, y, e),
      move: (x, y) => {
        if (this.v.skelDrag(x, y, this.w(), this.h())) this.vp.request();
      },
      up: () => this.up(),
      hover: (x, y) => {
        if (this.v.skelHover(x, y, this.w(), this.h())) this.vp.request();
      },
      hint: () => this.hint(),
    };
    this.setupPanel();
    this.setupKeys();
  }

  private w(): number {
    return this.vp.canvas.clientWidth;
  }
  private h(): number {
    return this.vp.canvas.clientHeight;
  }
  private active(): boolean {
    return this.vp.mode === 'skeleton';
  }

  hint(): string {
    if (this.v.skelPosed()) return POSED_HINT;
    const both = 'drag a node: move · Ctrl+click curve: insert node · Alt+click curve: select branch · X: delete · 1/2: sub-mode · Esc: camera';
    return this.sub === 'bending'
      ? `Skeleton · bending nodes: click a curve to add, click one to remove, drag to slide · ${both}`
      : `Skeleton · nodes: click a node or a curve to select · ${both}`;
  }

  /** A new skeleton was computed or loaded: start editing it. Fills `parsed.bendingParams`. */
  load(parsed: SkeletonData): void {
    try {
      this.v.skelLoad(parsed.nodes, parsed.edges, parsed.radii ?? new Float64Array(), parsed.bending, parsed.outsideNodes ?? new Uint32Array());
      this.v.skelSetShown($<HTMLInputElement>('show-skeleton').checked);
      this.v.skelSetTool(this.active(), this.sub);
    } catch (e) {
      this.hooks.message(`Skeleton: ${e instanceof Error ? e.message : String(e)}`);
      return;
    }
    this.readBack(parsed);
    this.refresh();
  }

  /** Copy the viewer's edited skeleton into `parsed` (in place). */
  private readBack(parsed: SkeletonData): void {
    const v = this.v;
    parsed.nodes = new Float64Array(v.skelNodes());
    parsed.edges = new Uint32Array(v.skelEdges());
    parsed.radii = new Float64Array(v.skelRadii());
    parsed.valences = new Uint32Array(v.skelValences());
    let leaves = 0;
    let branching = 0;
    for (const d of parsed.valences) {
      if (d === 1) leaves++;
      else if (d >= 3) branching++;
    }
    parsed.leaves = leaves;
    parsed.branching = branching;
    parsed.bending = new Float64Array(v.skelBending());
    parsed.bendingParams = new Float64Array(v.skelBendingParams());
    parsed.outsideNodes = new Uint32Array(v.skelOutside());
    parsed.outside = parsed.outsideNodes.length;
  }

  /** After an edit: state, panel, undo buttons, redraw. */
  private edited(): void {
    const sk = this.hooks.skeleton();
    if (sk) this.readBack(sk.parsed);
    this.refresh();
    this.hooks.changed();
    this.vp.request();
  }

  /** Panel facts and button states. */
  refresh(): void {
    const sk = this.hooks.skeleton();
    const p = sk?.parsed;
    $('skel-bending').textContent = p ? String(p.bending.length / 3) : '—';
    $('skel-outside').textContent = p ? String(p.outside) : '—';
    $('skel-outside').classList.toggle('bad', !!p && p.outside > 0);
    $('skel-branches').textContent = p ? String(this.v.skelBranchCount()) : '—';
    const sel = p ? this.v.skelSelection() : '';
    $('skel-selection').textContent = sel || '—';
    for (const id of ['btn-skel-suggest', 'btn-skel-clear', 'btn-skel-save', 'btn-skel-save-bending']) $<HTMLButtonElement>(id).disabled = !p;
    $<HTMLButtonElement>('btn-skel-delete').disabled = !sel;
    $<HTMLButtonElement>('btn-skel-delete-branch').disabled = !(sel.startsWith('node') || sel.startsWith('branch'));
    if (this.active()) this.refreshUndo();
  }

  private refreshUndo(): void {
    $<HTMLButtonElement>('btn-undo').disabled = !this.v.skelCanUndo();
    $<HTMLButtonElement>('btn-redo').disabled = !this.v.skelCanRedo();
  }

  /** The app's tool changed. */
  modeChanged(m: Mode): void {
    this.v.skelSetTool(m === 'skeleton', this.sub);
    if (m === 'skeleton') this.refreshUndo();
    else {
      // back to the cage's undo (same rule as main.ts refreshUndo)
      $<HTMLButtonElement>('btn-undo').disabled = !this.v.hasCage();
      $<HTMLButtonElement>('btn-redo').disabled = !this.v.hasCage();
    }
    this.vp.request();
  }

  setSub(s: 'bending' | 'nodes'): void {
    this.sub = s;
    $<HTMLSelectElement>('skel-submode').value = s;
    this.v.skelSetTool(this.active(), s);
    this.hooks.hint(this.hint());
    this.vp.request();
  }

  /** "Draw skeleton" ticked / unticked. */
  setShown(on: boolean): void {
    this.v.skelSetShown(on);
    this.vp.request();
  }

  private down(x: number, y: number, e: PointerEvent): boolean {
    if (!this.hooks.skeleton()) return false;
    const t0 = performance.now();
    const r = this.v.skelDown(x, y, this.w(), this.h(), e.ctrlKey || e.metaKey, e.altKey);
    this.lastPickMs = performance.now() - t0;
    if (r === 'posed') {
      // The drag orbits; the hint (see hint()) says why the skeleton does not take it.
      this.hooks.hint(POSED_HINT);
      return false;
    }
    return r !== 'none';
  }

  private up(): void {
    const r = this.v.skelUp();
    const msg: Record<string, string> = {
      added: 'Bending node added.',
      removed: 'Bending node removed.',
      slid: 'Bending node moved along its branch.',
      moved: 'Node moved.',
      inserted: 'Node inserted.',
      selected: `Selected ${this.v.skelSelection()}.`,
    };
    if (r === 'moved') {
      const sk = this.hooks.skeleton();
      const out = this.v.skelOutside().length;
      if (out && sk && out > sk.parsed.outside) this.hooks.hint(`Node moved outside the character (${out} outside: drawn red).`);
      else this.hooks.hint(msg[r]);
    } else if (msg[r]) this.hooks.hint(msg[r]);
    if (r === 'selected') this.refresh();
    else if (r) this.edited();
    this.vp.request();
  }

  undo(): void {
    if (this.v.skelUndo()) this.edited();
  }
  redo(): void {
    if (this.v.skelRedo()) this.edited();
  }

  deleteSelected(): void {
    try {
      const what = this.v.skelDeleteSelected();
      if (what) {
        this.hooks.hint(`Deleted the ${what}.`);
        this.edited();
      } else this.hooks.hint('Select a node or a branch first (Nodes sub-mode, or Alt+click a curve).');
    } catch (e) {
      this.hooks.message(`Skeleton: ${e instanceof Error ? e.message : String(e)}`);
    }
  }

  private setupPanel(): void {
    $<HTMLSelectElement>('skel-submode').addEventListener('change', (e) => this.setSub((e.target as HTMLSelectElement).value as 'bending' | 'nodes'));
    $('btn-skel-suggest').addEventListener('click', () => {
      const num = (id: string, d: number) => {
        const x = Number($<HTMLInputElement>(id).value);
        return Number.isFinite(x) && x >= 0 ? x : d;
      };
      try {
        const k = this.v.skelSuggest(num('skel-smoothing', 1), num('skel-threshold', 0.15));
        this.hooks.hint(`${k} bending nodes suggested (one undo step).`);
        this.edited();
      } catch (e) {
        this.hooks.message(`Suggest bending nodes: ${e instanceof Error ? e.message : String(e)}`);
      }
    });
    $('btn-skel-clear').addEventListener('click', () => {
      if (this.v.skelClearBending()) this.edited();
    });
    $('btn-skel-delete').addEventListener('click', () => this.deleteSelected());
    $('btn-skel-delete-branch').addEventListener('click', () => {
      try {
        if (this.v.skelDeleteBranch()) {
          this.hooks.hint('Deleted the branch.');
          this.edited();
        }
      } catch (e) {
        this.hooks.message(`Skeleton: ${e instanceof Error ? e.message : String(e)}`);
      }
    });
    const base = () => (this.hooks.skeleton()?.name ?? 'skeleton').replace(/\.[^.]*$/, '');
    $('btn-skel-save').addEventListener('click', () => {
      const fmt = $<HTMLSelectElement>('skel-format').value;
      try {
        download(this.v.skelText(fmt), `${base()}.${fmt}`);
      } catch (e) {
        this.hooks.message(`Saving the skeleton failed: ${e instanceof Error ? e.message : String(e)}`);
      }
    });
    $('btn-skel-save-bending').addEventListener('click', () => download(this.v.skelBendingText(), `${base()}_bending.txt`));
    // Toolbar Undo / Redo act on the skeleton while its tool is active (capture: before the cage's).
    for (const [id, f] of [['btn-undo', () => this.undo()], ['btn-redo', () => this.redo()]] as const) {
      $(id).addEventListener(
        'click',
        (e) => {
          if (!this.active()) return;
          e.stopImmediatePropagation();
          f();
        },
        { capture: true },
      );
    }
  }

  private setupKeys(): void {
    // Capture phase on window: runs before main.ts's key handlers and hides the keys it takes.
    window.addEventListener(
      'keydown',
      (e) => {
        if (isTyping(e)) return;
        const k = e.key.toLowerCase();
        if (!this.active()) {
          if (k === 'k' && !e.ctrlKey && !e.metaKey && !e.altKey) {
            this.hooks.setMode('skeleton');
            e.stopImmediatePropagation();
          }
          return;
        }
        let done = true;
        if ((e.ctrlKey || e.metaKey) && k === 'z') {
          if (e.shiftKey) this.redo();
          else this.undo();
        } else if ((e.ctrlKey || e.metaKey) && k === 'y') this.redo();
        else if (e.ctrlKey || e.metaKey || e.altKey) done = false;
        else if (k === 'x' || k === 'delete' || k === 'backspace') this.deleteSelected();
        else if (k === '1') this.setSub('bending');
        else if (k === '2') this.setSub('nodes');
        else if (k === 'k') {
          /* already on */
        } else done = false;
        if (done) {
          e.preventDefault();
          e.stopImmediatePropagation();
        }
      },
      { capture: true },
    );
  }
}
