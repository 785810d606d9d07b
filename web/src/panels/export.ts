// Export panel: animation text (CageLab), per-keyframe OBJ / PLY frames (zip), glTF binary with
// morph targets, PNG snapshots and WebM video. Geometry is computed in the worker; this module
// gathers the inputs, shows progress and downloads the result.

import type { Viewer } from '../../pkg/cagelab_web.js';
import type { App } from '../app/context';
import { showOffsets } from '../app/tools';
import { $, download, hints, showMessage } from '../app/ui';
import { CancelledError, type ExportArgs } from '../protocol';
import type { WorkerClient } from '../worker-client';
import type { AnimData } from '../project';
import { errorMessage, formatMs } from '../format';

/** What an export needs from the app state (weights bound to the rest cage, or null to compute them). */
export type ExportInputs = ExportArgs;

export type ExportHost = {
  worker: WorkerClient;
  viewer(): Viewer | null;
  canvas: HTMLCanvasElement;
  inputs(): ExportInputs | null;
  anim(): AnimData;
  /** Offsets at time t and showing them (for video). */
  offsetsAt(t: number): Float64Array | null;
  showOffsets(offsets: Float64Array): void;
  baseName(): string;
  download(blob: Blob, name: string): void;
  message(text: string, kind?: 'error' | 'warning' | 'info'): void;
  hint(text: string): void;
  progress(f: number | null): void;
};

export class Exports {
  private recording: { stop: () => void } | null = null;

  constructor(private host: ExportHost) {
    $('btn-export-glb').addEventListener('click', () => void this.glb());
    $('btn-export-frames').addEventListener('click', () => void this.frames());
    $('btn-snapshot').addEventListener('click', () => void this.snapshot());
    $('btn-video').addEventListener('click', () => (this.recording ? this.recording.stop() : void this.video()));
  }

  refresh(hasKeys: boolean, hasModel: boolean): void {
    for (const id of ['btn-export-glb', 'btn-export-frames', 'btn-video']) $<HTMLButtonElement>(id).disabled = !hasKeys || !hasModel;
    $<HTMLButtonElement>('btn-snapshot').disabled = !hasModel;
    const c = this.host.canvas;
    const w = $<HTMLInputElement>('snap-w');
    const h = $<HTMLInputElement>('snap-h');
    if (!w.value) w.value = String(c.width);
    if (!h.value) h.value = String(c.height);
  }

  private need(): ExportInputs | null {
    const i = this.host.inputs();
    if (!i) this.host.message('Export needs a character, a cage and at least one keyframe.', 'info');
    return i;
  }

  async glb(): Promise<void> {
    const i = this.need();
    if (!i) return;
    const t0 = performance.now();
    try {
      const bytes = await this.host.worker.run(
        'exportGlb',
        { ...i, interp: this.host.anim().interp, withCage: $<HTMLInputElement>('glb-cage').checked },
        { onProgress: (f) => this.host.progress(f) },
      );
      this.host.download(new Blob([bytes as BlobPart], { type: 'model/gltf-binary' }), `${this.host.baseName()}.glb`);
      this.host.hint(`glTF exported: ${i.times.length} keyframes as morph targets, ${(bytes.length / 1e6).toFixed(2)} MB in ${formatMs(performance.now() - t0)}.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) this.host.message(`glTF export failed: ${errorMessage(e)}`);
    }
  }

  async frames(): Promise<void> {
    const i = this.need();
    if (!i) return;
    const format = $<HTMLSelectElement>('frames-format').value;
    const prefix = $<HTMLInputElement>('frames-prefix').value.replace(/[^\w.-]+/g, '_');
    try {
      const r = await this.host.worker.run(
        'exportFrames',
        { ...i, format, prefix },
        { onProgress: (f) => this.host.progress(f) },
      );
      this.host.download(new Blob([r.zip as BlobPart], { type: 'application/zip' }), `${prefix || this.host.baseName()}frames_${format}.zip`);
      this.host.hint(`${r.count} ${format.toUpperCase()} files exported (${(r.zip.length / 1e6).toFixed(1)} MB zip).`);
    } catch (e) {
      if (!(e instanceof CancelledError)) this.host.message(`Frame export failed: ${errorMessage(e)}`);
    }
  }

  /** Render once at w × h and return the PNG (the view goes back to its size afterwards). */
  async snapshotBlob(w: number, h: number): Promise<Blob> {
    const v = this.host.viewer();
    if (!v) throw new Error('no 3D view');
    const c = this.host.canvas;
    const [ow, oh] = [c.width, c.height];
    v.resize(w, h);
    let blob: Promise<Blob | null>;
    try {
      v.render();
      // toBlob copies the bitmap now, in the same task as the draw, before compositing clears it.
      blob = new Promise((r) => c.toBlob(r, 'image/png'));
    } finally {
      v.resize(ow, oh);
      v.render();
    }
    const b = await blob;
    if (!b) throw new Error('the browser could not encode the image');
    return b;
  }

  async snapshot(): Promise<void> {
    const w = Math.round(Number($<HTMLInputElement>('snap-w').value));
    const h = Math.round(Number($<HTMLInputElement>('snap-h').value));
    if (!(w >= 16 && w <= 8192 && h >= 16 && h <= 8192)) {
      this.host.message('The snapshot size must be between 16 and 8192 pixels per side.');
      return;
    }
    try {
      const b = await this.snapshotBlob(w, h);
      this.host.download(b, `${this.host.baseName()}_${w}x${h}.png`);
      this.host.hint(`Snapshot ${w} × ${h} saved.`);
    } catch (e) {
      this.host.message(`Snapshot failed: ${errorMessage(e)}`);
    }
  }

  /** Record the animation from its first to its last key as WebM at the chosen fps. */
  async video(): Promise<void> {
    const a = this.host.anim();
    if (a.keys.length < 2) {
      this.host.message('A video needs at least two keyframes.', 'info');
      return;
    }
    const fps = Math.round(Number($<HTMLInputElement>('video-fps').value));
    if (!(fps >= 1 && fps <= 120)) {
      this.host.message('Frames per second must be between 1 and 120.');
      return;
    }
    const v = this.host.viewer();
    if (!v || typeof MediaRecorder === 'undefined') {
      this.host.message('This browser cannot record video (no MediaRecorder).');
      return;
    }
    const type = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'].find((t) => MediaRecorder.isTypeSupported(t));
    if (!type) {
      this.host.message('This browser cannot encode WebM video.');
      return;
    }
    const stream = this.host.canvas.captureStream(0);
    const track = stream.getVideoTracks()[0] as MediaStreamTrack & { requestFrame?: () => void };
    const rec = new MediaRecorder(stream, { mimeType: type, videoBitsPerSecond: 8e6 });
    const chunks: Blob[] = [];
    rec.ondataavailable = (e) => e.data.size && chunks.push(e.data);
    const done = new Promise<void>((r) => (rec.onstop = () => r()));
    const t0 = a.keys[0].time;
    const t1 = a.keys[a.keys.length - 1].time;
    const n = Math.max(2, Math.round((t1 - t0) * fps) + 1);
    let cancelled = false;
    this.recording = { stop: () => (cancelled = true) };
    const btn = $('btn-video');
    btn.textContent = 'Stop recording';
    $('export-panel').dataset.recording = 'true';
    const saved = a.time;
    const start = performance.now();
    rec.start();
    try {
      for (let i = 0; i < n && !cancelled; i++) {
        const off = this.host.offsetsAt(t0 + i / fps);
        if (off) this.host.showOffsets(off);
        v.render();
        track.requestFrame?.();
        this.host.progress(i / n);
        // Pace frames on the wall clock so the recorder's timestamps give the chosen fps.
        const due = start + ((i + 1) * 1000) / fps;
        await new Promise((r) => setTimeout(r, Math.max(0, due - performance.now())));
      }
    } finally {
      rec.stop();
      await done;
      track.stop();
      this.recording = null;
      btn.textContent = 'Record WebM';
      $('export-panel').dataset.recording = 'false';
      this.host.progress(null);
      const p = this.host.offsetsAt(saved);
      if (p) this.host.showOffsets(p);
    }
    if (cancelled) {
      this.host.hint('Recording stopped; nothing saved.');
      return;
    }
    const blob = new Blob(chunks, { type: 'video/webm' });
    const secs = (performance.now() - start) / 1000;
    $('export-panel').dataset.videoBytes = String(blob.size);
    this.host.download(blob, `${this.host.baseName()}_${fps}fps.webm`);
    this.host.hint(`Video: ${n} frames at ${fps} fps (${(blob.size / 1e6).toFixed(2)} MB), recorded in ${secs.toFixed(1)} s.`);
  }
}

/** The Export panel over the app state; `baseName` names the files. */
export function mount(app: App, baseName: () => string): void {
  const { store } = app;
  const s = store.state;
  const exportsPanel = new Exports({
    worker: app.worker,
    viewer: () => app.viewer,
    canvas: $<HTMLCanvasElement>('canvas'),
    inputs: () => {
      const keys = app.anim?.packedKeys();
      const v = app.viewer;
      const { model, cage } = s;
      if (!model || !cage || !v || !keys) return null;
      const rest = cage.parsed.positions;
      const poses = new Float64Array(keys.offsets.length);
      for (let i = 0; i < poses.length; i++) poses[i] = rest[i % rest.length] + keys.offsets[i];
      const kind = cage.parsed.closedError ? 'none' : s.coords;
      const w = kind === 'none' ? null : s.weights[kind];
      return {
        meshBytes: model.bytes.slice(0),
        meshName: model.name,
        weights: w ? w.weights.slice() : null,
        kind,
        cage: { positions: rest, sizes: cage.parsed.sizes, indices: cage.parsed.indices },
        times: keys.times.slice(),
        poses,
      };
    },
    anim: () => s.project.anim,
    offsetsAt: (t) => app.anim?.offsetsAt(t) ?? null,
    showOffsets,
    baseName,
    download,
    message: showMessage,
    hint: (t) => hints.set(t),
    progress: (f) => {
      $('busy').hidden = f === null && !app.worker.busy;
      if (f !== null) {
        $('busy-text').textContent = 'Recording…';
        $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f));
      }
    },
  });
  store.subscribe(['project', 'cage', 'model'], () => exportsPanel.refresh(s.project.anim.keys.length > 0 && !!s.cage, !!s.model));
  exportsPanel.refresh(false, false);
}
