// Canvas input and the render loop. Camera input and cage edits go to the app as inputs
// (`onCameraMove`, `onPoseEdit`: the app's camera or pose changes and the Viewer is given it);
// frames are drawn on demand, at most once per animation frame.

import type { CameraInput, PoseInput, Viewer } from '../pkg/cagelab_web.js';
import type { Mode } from './app/store';

export type Hints = { set(text: string): void; idle(): void; enter(text: string): void };

export type { Mode };

/** A tool that takes left-button input in its mode first (the Skeleton tool: app/skeleton.ts). */
export type PointerTool = {
  /** Press at (x, y) CSS px; true = the tool takes this drag (else the camera orbits). */
  down(x: number, y: number, e: PointerEvent): boolean;
  move(x: number, y: number, e: PointerEvent): void;
  up(x: number, y: number, e: PointerEvent): void;
  /** Pointer moving with no button down. */
  hover(x: number, y: number): void;
  hint(): string;
};

/** Mode for this event: Shift = select, Alt = deselect, Ctrl = deform, held from any mode. */
export function effectiveMode(mode: Mode, e: { shiftKey: boolean; altKey: boolean; ctrlKey: boolean; metaKey?: boolean }): Mode {
  if (e.ctrlKey || e.metaKey) return 'deform';
  if (e.shiftKey) return 'select';
  if (e.altKey) return 'deselect';
  return mode;
}

/** Wheel steps for a zoom move (distance × 0.9^steps) for a pinch whose finger distance went
 * from `d0` to `d1` px: the picture scales with the fingers (spread = closer). */
export function pinchSteps(d0: number, d1: number): number {
  return d0 > 0 && d1 > 0 ? Math.log(d1 / d0) / Math.log(1 / 0.9) : 0;
}

type Touch = { x: number; y: number };
/** Distance and midpoint of the first two touches. */
function pinchOf(t: Map<number, Touch>): { d: number; x: number; y: number } {
  const [a, b] = [...t.values()];
  return { d: Math.hypot(b.x - a.x, b.y - a.y), x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
}

export class Viewport {
  /** Touch points down on the canvas (client px); two make a pinch: zoom + pan, never an edit. */
  private touches = new Map<number, Touch>();
  private pinch: { d: number; x: number; y: number } | null = null;
  private dirty = false;
  private scheduled = false;
  private drag: { button: number; x: number; y: number; x0: number; y0: number; mode: Mode | 'grab'; editing: boolean } | null = null;
  /** The Skeleton tool's input handler (mode 'skeleton'). */
  tool: PointerTool | null = null;
  /** Whether this view shows a cage (the app's state says; cage tools need one). */
  showsCage: () => boolean = () => false;
  /** Something draggable in camera mode (the field slice): offered every left press first. */
  grab: PointerTool | null = null;
  private lastWheelEdit = 0;
  /** Current tool; see effectiveMode for the held modifiers. */
  mode: Mode = 'camera';
  /** Axis constraint in the camera frame for deform drags: -1 free, 0 x, 1 y, 2 z. */
  axis = -1;
  /** Whether a rubber band also takes handles hidden behind the character. */
  selectHidden = false;
  /** Called after any cage edit or selection change (panel refresh). */
  onCageChange: () => void = () => {};
  /** Handles picked by a click or a band, to add to the selection or remove from it (the app
   * owns the selection: see app/selection.ts). */
  onSelect: (indices: ArrayLike<number>, op: 'add' | 'remove') => void = () => {};
  /** How many handles are selected (for the hints). */
  selectedCount: () => number = () => 0;
  /** A camera input from this view (`w`×`h` CSS px): the app moves its camera. */
  onCameraMove: (input: CameraInput, w: number, h: number) => void = () => {};
  /** A deform drag / wheel burst starts: true when the app takes it (one undo step). */
  onPoseBegin: () => boolean = () => false;
  /** One deform step: the app edits its pose. */
  onPoseEdit: (input: PoseInput) => void = () => {};
  /** Double-click: frame the character. */
  onFrameRequest: () => void = () => {};
  /** Called for a left click without drag in camera mode (x, y in CSS px of the canvas). */
  onClick: (x: number, y: number) => void = () => {};
  /** Called on pointer down (to know which view is active). */
  onActivate: () => void = () => {};
  /** CPU time of the last render() call, ms. */
  lastFrameMs = 0;
  onFrame: (ms: number) => void = () => {};
  onError: (e: unknown) => void = () => {};

  constructor(
    readonly canvas: HTMLCanvasElement,
    readonly viewer: Viewer,
    private hints: Hints,
  ) {
    this.fitCanvas();
    new ResizeObserver(() => this.fitCanvas()).observe(canvas);
    canvas.addEventListener('contextmenu', (e) => e.preventDefault());
    canvas.addEventListener('pointerdown', (e) => this.onDown(e));
    canvas.addEventListener('pointermove', (e) => this.onMove(e));
    canvas.addEventListener('pointerup', (e) => this.onUp(e));
    canvas.addEventListener('pointercancel', (e) => this.onUp(e));
    canvas.addEventListener('wheel', (e) => this.onWheel(e), { passive: false });
    canvas.addEventListener('dblclick', () => this.onFrameRequest());
    canvas.addEventListener('pointerenter', () => this.hints.enter(this.idleHint()));
  }

  idleHint(): string {
    const ax = this.axis < 0 ? '' : ` · constrained to camera ${'xyz'[this.axis]}`;
    switch (this.mode) {
      case 'select':
        return 'Select: click a handle or drag a band · Right drag: pan · Esc: camera';
      case 'deselect':
        return 'Deselect: click a handle or drag a band · Esc: camera';
      case 'skeleton':
        return this.tool?.hint() ?? '';
      case 'deform':
        return `Deform: left drag rotates, right drag moves, wheel scales the selection · x/y/z: axis${ax}`;
      default:
        return 'Left drag: rotate · Right drag: pan · Wheel: zoom to cursor · Double-click / F: frame · S/R/D/K: tools';
    }
  }

  private fitCanvas(): void {
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const w = Math.max(1, Math.round(this.canvas.clientWidth * dpr));
    const h = Math.max(1, Math.round(this.canvas.clientHeight * dpr));
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
      this.viewer.resize(w, h);
      this.request();
    }
  }

  private local(e: { clientX: number; clientY: number }): [number, number] {
    const r = this.canvas.getBoundingClientRect();
    return [e.clientX - r.left, e.clientY - r.top];
  }

  private onDown(e: PointerEvent): void {
    this.canvas.focus();
    this.onActivate();
    this.canvas.setPointerCapture(e.pointerId);
    if (e.pointerType === 'touch') {
      this.touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.touches.size >= 2) {
        // A second finger: the one-finger gesture stops where it is and the pinch takes over.
        if (!this.pinch) this.pinch = pinchOf(this.touches);
        this.drag = null;
        const band = document.getElementById('band');
        if (band) band.hidden = true;
        this.hints.set('Pinch: zoom · move both fingers: pan');
        return;
      }
    }
    if (this.mode === 'skeleton' && e.button === 0 && this.tool) {
      const [x, y] = this.local(e);
      if (this.tool.down(x, y, e)) {
        this.drag = { button: 0, x: e.clientX, y: e.clientY, x0: e.clientX, y0: e.clientY, mode: 'skeleton', editing: true };
        this.request();
        return;
      }
    }
    const mode = this.mode === 'skeleton' ? 'camera' : this.showsCage() ? effectiveMode(this.mode, e) : 'camera';
    if (mode === 'camera' && e.button === 0 && this.grab) {
      const [x, y] = this.local(e);
      if (this.grab.down(x, y, e)) {
        this.drag = { button: 0, x: e.clientX, y: e.clientY, x0: e.clientX, y0: e.clientY, mode: 'grab', editing: true };
        this.hints.set(this.grab.hint());
        return;
      }
    }
    this.drag = { button: e.button, x: e.clientX, y: e.clientY, x0: e.clientX, y0: e.clientY, mode, editing: false };
    if (mode === 'deform' && e.button !== 1) {
      // The undo step starts with the first movement, so a plain click records nothing.
      this.hints.set(this.selectedCount() > 0 ? (e.button === 0 ? 'Rotating the selection…' : 'Moving the selection…')
        : 'Nothing to deform: select handles first.');
    } else if (mode === 'select' || mode === 'deselect') {
      this.hints.set(e.button === 0 ? `Click a handle or drag a band to ${mode}` : 'Panning…');
    } else this.hints.set(e.button === 0 ? 'Rotating the view (turntable)…' : 'Panning…');
  }

  private onMove(e: PointerEvent): void {
    if (e.pointerType === 'touch' && this.touches.has(e.pointerId)) {
      this.touches.set(e.pointerId, { x: e.clientX, y: e.clientY });
      if (this.pinch && this.touches.size >= 2) {
        const p = pinchOf(this.touches);
        const r = this.canvas.getBoundingClientRect();
        this.camera({ kind: 'pan', dx: p.x - this.pinch.x, dy: p.y - this.pinch.y });
        this.camera({ kind: 'zoom', steps: pinchSteps(this.pinch.d, p.d), x: p.x - r.left, y: p.y - r.top });
        this.pinch = p;
        return;
      }
    }
    if (!this.drag) {
      if (this.mode === 'skeleton' && this.tool) this.tool.hover(...this.local(e));
      return;
    }
    if (this.drag.mode === 'skeleton') {
      this.tool?.move(...this.local(e), e);
      this.request();
      return;
    }
    if (this.drag.mode === 'grab') {
      this.grab?.move(...this.local(e), e);
      return;
    }
    const dx = e.clientX - this.drag.x;
    const dy = e.clientY - this.drag.y;
    this.drag.x = e.clientX;
    this.drag.y = e.clientY;
    const d = this.drag;
    if (d.mode === 'deform' && d.button !== 1) {
      if (!d.editing) {
        if (dx === 0 && dy === 0) return;
        d.editing = this.onPoseBegin();
        if (!d.editing) return;
      }
      const axis = this.axis;
      this.onPoseEdit(d.button === 0 ? { kind: 'rotate', dx, dy, axis } : { kind: 'translate', dx, dy, h: this.canvas.clientHeight, axis });
      this.onCageChange();
    } else if ((d.mode === 'select' || d.mode === 'deselect') && d.button === 0) {
      this.showBand(d.x0, d.y0, e.clientX, e.clientY);
      return;
    } else {
      this.camera(d.button === 0 && !e.shiftKey ? { kind: 'orbit', dx, dy } : { kind: 'pan', dx, dy });
      return;
    }
    this.request();
  }

  private showBand(x0: number, y0: number, x1: number, y1: number): void {
    const band = document.getElementById('band');
    if (!band) return;
    const r = this.canvas.getBoundingClientRect();
    band.hidden = false;
    band.style.left = `${Math.min(x0, x1) - r.left}px`;
    band.style.top = `${Math.min(y0, y1) - r.top}px`;
    band.style.width = `${Math.abs(x1 - x0)}px`;
    band.style.height = `${Math.abs(y1 - y0)}px`;
  }

  private onUp(e: PointerEvent): void {
    if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
    this.touches.delete(e.pointerId);
    if (this.pinch) {
      // Lifting one finger of a pinch ends it; the other does nothing until it is lifted too.
      if (this.touches.size < 2) this.pinch = null;
      this.drag = null;
      this.hints.set(this.idleHint());
      return;
    }
    const d = this.drag;
    this.drag = null;
    const band = document.getElementById('band');
    if (band) band.hidden = true;
    if (d && d.mode === 'skeleton') {
      this.tool?.up(...this.local(e), e);
      this.request();
    } else if (d && d.mode === 'grab') {
      this.grab?.up(...this.local(e), e);
    } else if (d && (d.mode === 'select' || d.mode === 'deselect') && d.button === 0) {
      const op = d.mode === 'select' ? 'add' : 'remove';
      const [x0, y0] = this.local({ clientX: d.x0, clientY: d.y0 });
      const [x1, y1] = this.local(e);
      const w = this.canvas.clientWidth;
      const h = this.canvas.clientHeight;
      const click = Math.abs(x1 - x0) + Math.abs(y1 - y0) < 4;
      const hit = click ? this.viewer.pickHandle(x1, y1, w, h) : -1;
      this.onSelect(click ? (hit >= 0 ? [hit] : []) : this.viewer.handlesInRect(Float32Array.of(x0, y0, x1, y1), w, h, this.selectHidden), op);
      this.onCageChange();
      this.request();
    } else if (d && d.mode === 'camera' && d.button === 0 && Math.abs(e.clientX - d.x0) + Math.abs(e.clientY - d.y0) < 4) {
      const [x, y] = this.local(e);
      this.onClick(x, y);
    }
    this.hints.set(this.idleHint());
  }

  private onWheel(e: WheelEvent): void {
    e.preventDefault();
    const r = this.canvas.getBoundingClientRect();
    // One notch ≈ 100 px of deltaY in Chromium; trackpads give smaller deltas.
    const steps = -e.deltaY / (e.deltaMode === 1 ? 3 : 100);
    const mode = this.showsCage() && this.mode !== 'skeleton' ? effectiveMode(this.mode, e) : 'camera';
    if (mode === 'deform') {
      // One undo step per burst of wheel events.
      const now = performance.now();
      const fresh = now - this.lastWheelEdit > 400;
      this.lastWheelEdit = now;
      if (!fresh || this.onPoseBegin()) {
        this.onPoseEdit({ kind: 'scale', steps });
        this.onCageChange();
      }
    } else {
      this.camera({ kind: 'zoom', steps, x: e.clientX - r.left, y: e.clientY - r.top });
      return;
    }
    this.request();
  }

  private camera(input: CameraInput): void {
    this.onCameraMove(input, this.canvas.clientWidth, this.canvas.clientHeight);
  }

  /** Ask for a frame. */
  request(): void {
    this.dirty = true;
    if (this.scheduled) return;
    this.scheduled = true;
    requestAnimationFrame(() => this.draw());
  }

  private draw(): void {
    this.scheduled = false;
    if (!this.dirty) return;
    this.dirty = false;
    const t0 = performance.now();
    try {
      this.viewer.render();
    } catch (e) {
      this.onError(e);
    }
    this.lastFrameMs = performance.now() - t0;
    this.onFrame(this.lastFrameMs);
  }

  /**
   * Render continuously for `frames` animation frames (orbiting slightly, through the app, so
   * every frame differs) and return the mean interval between frames, ms. For benchmarks.
   */
  async measureFrames(frames: number): Promise<{ meanIntervalMs: number; meanCpuMs: number }> {
    let cpu = 0;
    const start = await new Promise<number>((r) => requestAnimationFrame(r));
    for (let i = 0; i < frames; i++) {
      this.camera({ kind: 'orbit', dx: 1, dy: 0 });
      // Drawn here, not again by the frame the camera change asked for.
      this.dirty = false;
      const t0 = performance.now();
      this.viewer.render();
      cpu += performance.now() - t0;
      await new Promise<number>((r) => requestAnimationFrame(r));
    }
    const end = performance.now();
    return { meanIntervalMs: (end - start) / frames, meanCpuMs: cpu / frames };
  }
}
