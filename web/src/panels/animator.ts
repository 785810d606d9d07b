// The Animator panel (thesis §5.3.5): keyframes (add / edit / erase / show), a timeline with a
// scrubber, play / pause / loop, speed and interpolation. Poses between keys come from the core
// (`animSample`, linear or Catmull-Rom); this module only keeps the list and the clock. Its keys
// (Space, I) are actions (app/actions.ts).

import { animSample } from '../../pkg/cagelab_web.js';
import type { App } from '../app/context';
import { showOffsets } from '../app/tools';
import { $, downloadText, filePicker, hideMessage, hints, showMessage } from '../app/ui';
import { errorMessage } from '../format';
import { addKey, duration, offsetsOf, retimeKey, type AnimData, type Keyframe } from '../project';
import { CancelledError } from '../protocol';

export type AnimHost = {
  anim(): AnimData;
  /** #C×3 offsets of the posed cage from its rest cage, or null without a cage. */
  currentOffsets(): number[] | null;
  /** Show the cage at rest + offsets (no undo step). */
  showOffsets(offsets: Float64Array): void;
  /** The project changed (persist it). */
  changed(): void;
  message(text: string, kind?: 'error' | 'warning' | 'info'): void;
  hint(text: string): void;
};

/** A button for a key row (text set as text, never as HTML). */
function button(className: string, text: string, title: string, onClick: () => void): HTMLButtonElement {
  const b = document.createElement('button');
  b.className = className;
  b.textContent = text;
  b.title = title;
  b.addEventListener('click', onClick);
  return b;
}

export function formatTime(t: number): string {
  return `${t.toFixed(2)} s`;
}

export class Animator {
  private playing = false;
  private last = 0;
  private raf = 0;
  /** Flat K×C×3 poses and times for the core sampler; rebuilt when keys change. */
  private packed: { times: Float64Array; offsets: Float64Array; c: number } | null = null;
  /** Index of the key last shown or edited (highlighted), -1 none. */
  selected = -1;
  /** Called for every shown frame (the playback e2e counts them). */
  onFrame: (t: number) => void = () => {};

  constructor(private host: AnimHost) {
    $('btn-key-add').addEventListener('click', () => this.addAtField());
    $('btn-play').addEventListener('click', () => (this.playing ? this.pause() : this.play()));
    $('btn-anim-stop').addEventListener('click', () => {
      this.pause();
      this.seek(0);
    });
    const loop = $<HTMLInputElement>('anim-loop');
    loop.addEventListener('change', () => {
      this.host.anim().loop = loop.checked;
      this.host.changed();
    });
    const speed = $<HTMLSelectElement>('anim-speed');
    speed.addEventListener('change', () => {
      this.host.anim().speed = Number(speed.value) || 1;
      this.host.changed();
    });
    const interp = $<HTMLSelectElement>('anim-interp');
    interp.addEventListener('change', () => {
      this.host.anim().interp = interp.value === 'smooth' ? 'smooth' : 'linear';
      this.host.changed();
      this.seek(this.host.anim().time);
    });
    const scrub = $<HTMLInputElement>('scrubber');
    scrub.addEventListener('input', () => {
      this.pause();
      this.seek(Number(scrub.value));
    });
    scrub.addEventListener('change', () => this.host.changed());
  }

  /** Refresh the panel from the animation (after a load, restore or edit). */
  refresh(): void {
    const a = this.host.anim();
    this.packed = null;
    const hasCage = this.host.currentOffsets() !== null;
    $<HTMLButtonElement>('btn-key-add').disabled = !hasCage;
    $<HTMLButtonElement>('btn-play').disabled = a.keys.length < 2;
    $<HTMLButtonElement>('btn-anim-save').disabled = !hasCage || a.keys.length === 0;
    $<HTMLButtonElement>('btn-anim-load').disabled = !hasCage;
    $<HTMLInputElement>('anim-loop').checked = a.loop;
    $<HTMLSelectElement>('anim-speed').value = String(a.speed);
    $<HTMLSelectElement>('anim-interp').value = a.interp;
    const d = duration(a);
    const scrub = $<HTMLInputElement>('scrubber');
    scrub.max = String(d);
    scrub.disabled = a.keys.length === 0;
    scrub.value = String(Math.min(a.time, d));
    this.renderTime();
    this.renderTicks(d);
    this.renderList();
    $('anim-panel').dataset.keys = String(a.keys.length);
  }

  private renderTime(): void {
    const a = this.host.anim();
    $('anim-time').textContent = `${formatTime(a.time)} / ${formatTime(duration(a))}`;
  }

  private renderTicks(d: number): void {
    const ticks = $('timeline-ticks');
    ticks.replaceChildren(
      ...this.host.anim().keys.map((k, i) => {
        const s = document.createElement('span');
        s.className = i === this.selected ? 'tick on' : 'tick';
        s.style.left = `${d > 0 ? (100 * k.time) / d : 0}%`;
        s.title = `Key ${i + 1} at ${formatTime(k.time)}`;
        return s;
      }),
    );
  }

  private renderList(): void {
    const a = this.host.anim();
    const list = $('key-list');
    list.replaceChildren(
      ...a.keys.map((k, i) => {
        const li = document.createElement('li');
        li.className = i === this.selected ? 'key on' : 'key';
        li.dataset.index = String(i);
        const show = button('key-show', `#${i + 1}`, 'Show this keyframe', () => this.showKey(i));
        const time = document.createElement('input');
        time.type = 'number';
        time.className = 'key-time';
        time.min = '0';
        time.step = '0.1';
        time.value = String(k.time);
        time.setAttribute('aria-label', `Time of key ${i + 1} (s)`);
        time.addEventListener('change', () => this.retime(i, Number(time.value)));
        const unit = document.createElement('span');
        unit.textContent = 's';
        const replace = button('key-replace', 'Replace', 'Replace this key with the current pose', () => this.replace(i));
        const erase = button('key-erase', '×', 'Erase this key', () => this.erase(i));
        li.append(show, time, unit, replace, erase);
        return li;
      }),
    );
  }

  /** Add a key at the time in the Key at box (the button and the I key). */
  addAtField(): void {
    const f = $<HTMLInputElement>('key-time');
    const t = Number(f.value);
    if (!(t >= 0) || !Number.isFinite(t)) {
      this.host.message('The key time must be a number of seconds ≥ 0.');
      return;
    }
    this.addAt(t);
  }

  /** Capture the current pose as a key at `t` (replaces a key at the same time). */
  addAt(t: number): void {
    const off = this.host.currentOffsets();
    if (!off) {
      this.host.message('Load a cage first: keyframes hold cage poses.', 'info');
      return;
    }
    const a = this.host.anim();
    const before = a.keys.length;
    this.selected = addKey(a, t, off);
    a.time = t;
    // Next suggested time: one second after the last key.
    $<HTMLInputElement>('key-time').value = String(Math.round((duration(a) + 1) * 1000) / 1000);
    this.host.hint(
      a.keys.length === before
        ? `Key ${this.selected + 1} at ${formatTime(t)} replaced with the current pose (a key was already there).`
        : `Key ${this.selected + 1} added at ${formatTime(t)}.`,
    );
    this.refresh();
    this.host.changed();
  }

  private replace(i: number): void {
    const off = this.host.currentOffsets();
    const a = this.host.anim();
    if (!off || !a.keys[i]) return;
    a.keys[i] = { time: a.keys[i].time, offsets: off };
    this.selected = i;
    this.refresh();
    this.host.changed();
    this.host.hint(`Key ${i + 1} replaced with the current pose.`);
  }

  private retime(i: number, t: number): void {
    const a = this.host.anim();
    const k = a.keys[i];
    if (!k) return;
    if (!retimeKey(a, i, t)) {
      this.host.message(`Key ${i + 1} cannot move to ${t} s: the time must be ≥ 0 and not used by another key.`);
      this.refresh();
      return;
    }
    this.selected = a.keys.indexOf(k);
    this.refresh();
    this.host.changed();
  }

  private erase(i: number): void {
    const a = this.host.anim();
    a.keys.splice(i, 1);
    this.selected = -1;
    if (a.time > duration(a)) a.time = duration(a);
    this.refresh();
    this.host.changed();
  }

  /** Show key `i`: the scrubber goes to its time and the cage takes its pose. */
  showKey(i: number): void {
    const k = this.host.anim().keys[i];
    if (!k) return;
    this.pause();
    this.selected = i;
    this.seek(k.time);
    this.renderList();
    this.renderTicks(duration(this.host.anim()));
    this.host.changed();
  }

  private pack(): { times: Float64Array; offsets: Float64Array; c: number } | null {
    const keys: Keyframe[] = this.host.anim().keys;
    if (!keys.length) return null;
    if (this.packed) return this.packed;
    const n = keys[0].offsets.length;
    const offsets = new Float64Array(keys.length * n);
    keys.forEach((k, i) => offsets.set(k.offsets, i * n));
    this.packed = { times: Float64Array.from(keys.map((k) => k.time)), offsets, c: n / 3 };
    return this.packed;
  }

  /** Keys flattened for the core: times (#K) and offsets (K×C×3). */
  packedKeys(): { times: Float64Array; offsets: Float64Array; c: number } | null {
    return this.pack();
  }

  /** The interpolated offsets at `t` (#C×3), or null without keys. Interpolating offsets equals
   * interpolating poses: both schemes are linear in the key values. */
  offsetsAt(t: number): Float64Array | null {
    const p = this.pack();
    if (!p) return null;
    return new Float64Array(animSample(p.times, p.offsets, p.c, t, this.host.anim().interp));
  }

  /** Go to time `t` and show the interpolated pose. */
  seek(t: number): void {
    const a = this.host.anim();
    a.time = Math.max(0, Math.min(t, duration(a)));
    $<HTMLInputElement>('scrubber').value = String(a.time);
    this.renderTime();
    const off = this.offsetsAt(a.time);
    if (off) this.host.showOffsets(off);
    this.onFrame(a.time);
  }

  play(): void {
    const a = this.host.anim();
    if (a.keys.length < 2 || this.playing) return;
    if (a.time >= duration(a)) a.time = a.keys[0].time;
    this.playing = true;
    this.last = performance.now();
    $('btn-play').textContent = 'Pause';
    $('anim-panel').dataset.playing = 'true';
    const tick = (now: number) => {
      if (!this.playing) return;
      const a = this.host.anim();
      const d = duration(a);
      let t = a.time + ((now - this.last) / 1000) * a.speed;
      this.last = now;
      if (t > d) {
        if (a.loop && d > a.keys[0].time) t = a.keys[0].time + ((t - a.keys[0].time) % (d - a.keys[0].time));
        else {
          this.seek(d);
          this.pause();
          return;
        }
      }
      this.seek(t);
      this.raf = requestAnimationFrame(tick);
    };
    this.raf = requestAnimationFrame(tick);
  }

  pause(): void {
    if (!this.playing) return;
    this.playing = false;
    cancelAnimationFrame(this.raf);
    $('btn-play').textContent = 'Play';
    $('anim-panel').dataset.playing = 'false';
    this.host.changed();
  }

  get isPlaying(): boolean {
    return this.playing;
  }
}

/** The Animator panel, with CageLab animation files (save / load). */
export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  let own = false;
  const animator = new Animator({
    anim: () => s.project.anim,
    currentOffsets: () => (s.cage ? offsetsOf(s.pose, s.cage.parsed.positions) : null),
    showOffsets,
    changed: () => {
      own = true;
      store.touch('project');
      own = false;
    },
    message: showMessage,
    hint: (t) => hints.set(t),
  });
  app.anim = animator;
  // The animator's own edits redraw it already; a new project, cage or restored keys redraw it here.
  store.subscribe(['project', 'cage', 'model'], () => {
    if (!own) animator.refresh();
  });
  $('btn-anim-save').addEventListener('click', async () => {
    const keys = animator.packedKeys();
    if (!keys) return;
    try {
      const text = await app.worker.run('animText', { times: keys.times.slice(), offsets: keys.offsets.slice(), cageVertices: keys.c });
      downloadText(text, `${baseName(app)}_anim.txt`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving the animation failed: ${errorMessage(e)}`);
    }
  });
  filePicker('btn-anim-load', 'anim-input', async (f) => {
    if (!s.cage) return;
    try {
      const c = s.cage.parsed.vertices;
      const r = await app.worker.run('parseAnim', { text: await f.text(), cageVertices: c });
      const n = 3 * c;
      s.project.anim.keys = Array.from(r.times, (time, i) => ({ time, offsets: Array.from(r.offsets.subarray(i * n, (i + 1) * n)) }));
      s.project.anim.time = 0;
      animator.selected = -1;
      store.touch('project');
      animator.seek(0);
      hideMessage();
      if (r.notes.length) showMessage(`${f.name}: ${r.notes.join('; ')}.`, 'info');
      hints.set(`Loaded ${r.times.length} keyframes from ${f.name}.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)} The current keyframes are kept.`);
    }
  });
  animator.refresh();
}

/** The project's name as a file name stem. */
export function baseName(app: App): string {
  const s = app.store.state;
  return (s.project.name || s.model?.name || 'cagelab').replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_');
}
