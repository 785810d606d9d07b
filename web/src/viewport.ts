// Canvas input and the render loop. Input goes to the wasm Viewer (camera math lives in Rust);
// frames are drawn on demand, at most once per animation frame.

import type { Viewer } from '../pkg/cagelab_web.js';

export type Hints = { set(text: string): void; idle(): void };

export class Viewport {
  private dirty = false;
  private scheduled = false;
  private drag: { button: number; x: number; y: number } | null = null;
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
    canvas.addEventListener('dblclick', () => {
      this.viewer.frame();
      this.request();
    });
    canvas.addEventListener('pointerenter', () => this.hints.set(this.idleHint()));
  }

  idleHint(): string {
    return 'Left drag: rotate · Right drag: pan · Wheel: zoom to cursor · Double-click / F: frame';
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

  private onDown(e: PointerEvent): void {
    this.canvas.focus();
    this.canvas.setPointerCapture(e.pointerId);
    this.drag = { button: e.button, x: e.clientX, y: e.clientY };
    this.hints.set(e.button === 0 ? 'Rotating (turntable)…' : 'Panning…');
  }

  private onMove(e: PointerEvent): void {
    if (!this.drag) return;
    const dx = e.clientX - this.drag.x;
    const dy = e.clientY - this.drag.y;
    this.drag.x = e.clientX;
    this.drag.y = e.clientY;
    if (this.drag.button === 0 && !e.shiftKey) this.viewer.orbit(dx, dy);
    else this.viewer.pan(dx, dy, this.canvas.clientHeight);
    this.request();
  }

  private onUp(e: PointerEvent): void {
    if (this.canvas.hasPointerCapture(e.pointerId)) this.canvas.releasePointerCapture(e.pointerId);
    this.drag = null;
    this.hints.set(this.idleHint());
  }

  private onWheel(e: WheelEvent): void {
    e.preventDefault();
    const r = this.canvas.getBoundingClientRect();
    // One notch ≈ 100 px of deltaY in Chromium; trackpads give smaller deltas.
    const steps = -e.deltaY / (e.deltaMode === 1 ? 3 : 100);
    this.viewer.zoomAt(steps, e.clientX - r.left, e.clientY - r.top, r.width, r.height);
    this.request();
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
   * Render continuously for `frames` animation frames (orbiting slightly so every frame
   * differs) and return the mean interval between frames, ms. For benchmarks.
   */
  async measureFrames(frames: number): Promise<{ meanIntervalMs: number; meanCpuMs: number }> {
    let cpu = 0;
    const start = await new Promise<number>((r) => requestAnimationFrame(r));
    for (let i = 0; i < frames; i++) {
      this.viewer.orbit(1, 0);
      const t0 = performance.now();
      this.viewer.render();
      cpu += performance.now() - t0;
      await new Promise<number>((r) => requestAnimationFrame(r));
    }
    const end = performance.now();
    return { meanIntervalMs: (end - start) / frames, meanCpuMs: cpu / frames };
  }
}
