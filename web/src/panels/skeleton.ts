// The Skeleton panel: compute or load a skeleton, and the Skeleton edit tool (issue 6): toolbar
// "Skeleton" / key K. Input goes to the wasm Viewer (picking, drags, edits and undo live in Rust:
// core/edit/src/skeleton_edit.rs); this module wires the panel and copies the edited skeleton back
// into the app state after each edit. Its keys are actions (app/actions.ts).
//
// Sub-modes (keys 1 / 2, like Blender's select modes): *Bending nodes* — click a curve to add a
// bending node, click one to remove it, drag one to slide it along its branch; *Nodes* — click a
// node or a curve to select it (all nodes drawn). Both: drag a node to move it in the view plane,
// Ctrl+click a curve inserts a node, Alt+click a curve selects its branch, X / Delete deletes the
// selection, Ctrl+Z / Ctrl+Shift+Z undo / redo.

import type { Viewer } from '../../pkg/cagelab_web.js';
import type { App } from '../app/context';
import { showSkeleton } from '../app/session';
import { $, downloadText, hints, progress, showMessage, stem } from '../app/ui';
import { errorMessage, formatCount, formatMs } from '../format';
import { CancelledError, type ParsedSkeleton } from '../protocol';
import type { Viewport } from '../viewport';

const POSED_HINT = 'Skeleton · drawn posed with the character: Reset pose (Cage panel) to edit it · drag: rotate the view';

export class SkeletonTool {
  sub: 'bending' | 'nodes' = 'bending';
  /** Duration of the last pick on pointer down, ms (shown in the panel's title; for figures). */
  lastPickMs = 0;
  onDrag: (() => void) | null = null;

  constructor(
    private v: Viewer,
    private vp: Viewport,
    private app: App,
  ) {
    vp.tool = {
      down: (x, y, e) => this.down(x, y, e),
      move: (x, y) => {
        if (this.v.skelDrag(x, y, this.w(), this.h())) {
          this.vp.request();
          this.onDrag?.();
        }
      },
      up: () => this.up(),
      hover: (x, y) => {
        if (this.v.skelHover(x, y, this.w(), this.h())) this.vp.request();
      },
      hint: () => this.hint(),
    };
    this.setupPanel();
    app.store.subscribe(['mode'], () => this.modeChanged());
  }

  private skeleton() {
    return this.app.store.state.skeleton;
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

  /** Replace the bending nodes by the §4.2 suggestion (the panel's smoothing and threshold), one
   * undo step. Returns the number suggested (null: it failed, the message shown). */
  suggest(): number | null {
    const num = (id: string, d: number) => {
      const x = Number($<HTMLInputElement>(id).value);
      return Number.isFinite(x) && x >= 0 ? x : d;
    };
    try {
      const k = this.v.skelSuggest(num('skel-smoothing', 1), num('skel-threshold', 0.15));
      hints.set(`${k} bending nodes suggested (one undo step).`);
      this.edited();
      return k;
    } catch (e) {
      showMessage(`Suggest bending nodes: ${errorMessage(e)}`);
      return null;
    }
  }

  /** A new skeleton was computed or loaded: start editing it. Fills `parsed.bendingParams`. */
  load(parsed: ParsedSkeleton): void {
    try {
      this.v.skelLoad(parsed.nodes, parsed.edges, parsed.radii ?? new Float64Array(), parsed.bending, parsed.outsideNodes ?? new Uint32Array());
      this.v.skelSetShown(this.app.store.state.display['show-skeleton']);
      this.v.skelSetTool(this.active(), this.sub);
    } catch (e) {
      showMessage(`Skeleton: ${errorMessage(e)}`);
      return;
    }
    this.readBack(parsed);
  }

  live(): { nodes: Float64Array; edges: Uint32Array; bending: Float64Array } | null {
    if (!this.skeleton()) return null;
    const v = this.v;
    return { nodes: new Float64Array(v.skelNodes()), edges: new Uint32Array(v.skelEdges()), bending: new Float64Array(v.skelBendingParams()) };
  }

  /** Copy the viewer's edited skeleton into `parsed` (in place). */
  private readBack(parsed: ParsedSkeleton): void {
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

  /** After an edit: state (the panels and undo buttons follow), redraw. */
  private edited(): void {
    const sk = this.skeleton();
    if (sk) this.readBack(sk.parsed);
    // The field was built for the skeleton before the edit.
    this.app.store.set({ skeleton: sk, field: false });
    this.vp.request();
  }

  /** Panel facts and button states. */
  refresh(): void {
    const sk = this.skeleton();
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
  }

  canUndo(): boolean {
    return this.v.skelCanUndo();
  }
  canRedo(): boolean {
    return this.v.skelCanRedo();
  }

  /** The app's tool changed. */
  private modeChanged(): void {
    this.v.skelSetTool(this.active(), this.sub);
    this.vp.request();
  }

  setSub(s: 'bending' | 'nodes'): void {
    this.sub = s;
    $<HTMLSelectElement>('skel-submode').value = s;
    this.v.skelSetTool(this.active(), s);
    hints.set(this.hint());
    this.vp.request();
  }

  private down(x: number, y: number, e: PointerEvent): boolean {
    if (!this.skeleton()) return false;
    const t0 = performance.now();
    const r = this.v.skelDown(x, y, this.w(), this.h(), e.ctrlKey || e.metaKey, e.altKey);
    this.lastPickMs = performance.now() - t0;
    if (r === 'posed') {
      // The drag orbits; the hint (see hint()) says why the skeleton does not take it.
      hints.set(POSED_HINT);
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
      const sk = this.skeleton();
      const out = this.v.skelOutside().length;
      if (out && sk && out > sk.parsed.outside) hints.set(`Node moved outside the character (${out} outside: drawn red).`);
      else hints.set(msg[r]);
    } else if (msg[r]) hints.set(msg[r]);
    if (r === 'selected') this.app.store.touch('skeleton');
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
        hints.set(`Deleted the ${what}.`);
        this.edited();
      } else hints.set('Select a node or a branch first (Nodes sub-mode, or Alt+click a curve).');
    } catch (e) {
      showMessage(`Skeleton: ${errorMessage(e)}`);
    }
  }

  private setupPanel(): void {
    $<HTMLSelectElement>('skel-submode').addEventListener('change', (e) => this.setSub((e.target as HTMLSelectElement).value as 'bending' | 'nodes'));
    $('btn-skel-suggest').addEventListener('click', () => this.suggest());
    $('btn-skel-clear').addEventListener('click', () => {
      if (this.v.skelClearBending()) this.edited();
    });
    $('btn-skel-delete').addEventListener('click', () => this.deleteSelected());
    $('btn-skel-delete-branch').addEventListener('click', () => {
      try {
        if (this.v.skelDeleteBranch()) {
          hints.set('Deleted the branch.');
          this.edited();
        }
      } catch (e) {
        showMessage(`Skeleton: ${errorMessage(e)}`);
      }
    });
    const base = () => stem(this.skeleton()?.name ?? 'skeleton');
    $('btn-skel-save').addEventListener('click', () => {
      const fmt = $<HTMLSelectElement>('skel-format').value;
      try {
        downloadText(this.v.skelText(fmt), `${base()}.${fmt}`);
      } catch (e) {
        showMessage(`Saving the skeleton failed: ${errorMessage(e)}`);
      }
    });
    $('btn-skel-save-bending').addEventListener('click', () => downloadText(this.v.skelBendingText(), `${base()}_bending.txt`));
  }
}

/** The Skeleton panel and tool. */
export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  // Without a 3D view (no WebGL) the worker still computes, loads and saves skeletons; only the
  // Skeleton tool (drawing, picking, editing) needs the view.
  const tool = app.viewer && app.viewport ? new SkeletonTool(app.viewer, app.viewport, app) : null;
  app.skeleton = tool;
  if (!tool) {
    $('btn-skel-save').addEventListener('click', async () => {
      const k = s.skeleton;
      if (!k) return;
      const format = $<HTMLSelectElement>('skel-format').value;
      try {
        const text = await app.worker.run('skeletonText', { nodes: k.parsed.nodes, edges: k.parsed.edges, format });
        downloadText(text, `${stem(k.name)}.${format}`);
      } catch (e) {
        if (!(e instanceof CancelledError)) showMessage(`Saving the skeleton failed: ${errorMessage(e)}`);
      }
    });
  }
  $('btn-auto-skeleton').addEventListener('click', async () => {
    const model = s.model;
    if (!model) return;
    const t0 = performance.now();
    try {
      const parsed = await app.worker.run('autoSkeleton', {
        meshBytes: model.bytes.slice(0),
        meshName: model.name,
        resolution: Math.round(Number($<HTMLInputElement>('skel-res').value) || 96),
        prune: Number($<HTMLInputElement>('skel-prune').value) || 0,
      }, { onProgress: progress });
      showSkeleton('automatic', parsed);
      hints.set(`Skeleton computed in ${formatMs(performance.now() - t0)}.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Skeleton: ${errorMessage(e)}`);
    }
  });
  const input = $<HTMLInputElement>('skeleton-input');
  $('btn-load-skeleton').addEventListener('click', () => input.click());
  input.addEventListener('change', async () => {
    const f = input.files?.[0];
    input.value = '';
    const model = s.model;
    if (!f || !model) return;
    try {
      const parsed = await app.worker.run('parseSkeleton', {
        bytes: await f.arrayBuffer(),
        name: f.name,
        meshBytes: model.bytes.slice(0),
        meshName: model.name,
      });
      showSkeleton(f.name, parsed);
      hints.set(`Loaded the skeleton ${f.name}: ${formatCount(parsed.nodes.length / 3)} nodes, ${formatCount(parsed.bending.length / 3)} bending nodes suggested.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)}${s.skeleton ? ' The previous skeleton is kept.' : ''}`);
    }
  });
  store.subscribe(['model', 'skeleton'], () => {
    $<HTMLButtonElement>('btn-auto-skeleton').disabled = !s.model;
    $<HTMLButtonElement>('btn-load-skeleton').disabled = !s.model;
    const k = s.skeleton;
    $('skel-info').textContent = k
      ? `${k.name}: ${formatCount(k.parsed.nodes.length / 3)} nodes, ${k.parsed.leaves} leaves, ${k.parsed.branching} branching, ${k.parsed.bending.length / 3} bending`
      : '—';
    if (tool) tool.refresh();
    else $<HTMLButtonElement>('btn-skel-save').disabled = !k;
  });
}
