// The services every part of the app shares: the store, the geometry worker and the bind pool,
// storage, the views (wasm Viewer + canvas Viewport, left and right), and the API the Animator
// panel offers to the rest (so no panel imports another). main.ts fills the views.

import type { Viewer } from '../../pkg/cagelab_web.js';
import { BindPool, poolSize } from '../bind-pool';
import { Storage } from '../storage';
import type { Viewport } from '../viewport';
import { WorkerClient, type WorkerLike } from '../worker-client';
import { busyLabel, busyShown, isBackground } from './busy';
import { initialState, Store } from './store';
import { $ } from './ui';

/** The Animator panel's clock, for persistence, exports and the keymap. */
export type AnimApi = {
  pause(): void;
  play(): void;
  readonly isPlaying: boolean;
  seek(t: number): void;
  /** Capture the current pose as a key at `t`. */
  addAt(t: number): void;
  /** Capture it at the time in the Key at box (the Add key button and the I key). */
  addAtField(): void;
  /** Keys flattened for the core: times (#K) and offsets (K×C×3). */
  packedKeys(): { times: Float64Array; offsets: Float64Array; c: number } | null;
  offsetsAt(t: number): Float64Array | null;
  selected: number;
  onFrame: (t: number) => void;
};

const spawnWorker = () => new Worker(new URL('../worker.ts', import.meta.url), { type: 'module' }) as WorkerLike;

export function createApp() {
  const worker = new WorkerClient(spawnWorker);
  const pool = new BindPool(spawnWorker, poolSize(navigator.hardwareConcurrency));
  const app = {
    store: new Store(initialState()),
    worker,
    /** Bind workers (several, so a bind uses every core). */
    pool,
    storage: new Storage(),
    viewer: null as Viewer | null,
    viewport: null as Viewport | null,
    viewer2: null as Viewer | null,
    viewport2: null as Viewport | null,
    anim: null as AnimApi | null,
    /** The Cage generation panel's section preview (its counters are read by tests). */
    cagePreview: null as import('./section-preview').SectionPreview | null,
    /** The viewer edits go to: the right one in two-cages mode when it was used last. */
    act(): Viewer {
      const c = app.store.state.compare;
      return c.active === 'right' && c.mode === 'cages' && app.viewer2 ? app.viewer2 : app.viewer!;
    },
  };
  // `queued`: the task waits behind the running one; it labels the overlay only when it is the
  // first task waited for (behind background ones), else the running task keeps its label.
  worker.onBusyChange = pool.onBusyChange = (busy: boolean, op?: string, queued?: boolean) => {
    $('busy').hidden = !busyShown(worker.ops, pool.busy);
    const label = busy ? busyLabel(op, queued ? worker.runningOp : undefined) : null;
    if (label === null || (queued && worker.ops.find((o) => !isBackground(o)) !== op)) return;
    $('busy-text').textContent = label;
    // A bind reports its progress: start the bar at 0 rather than indeterminate, whose animation
    // repaints every frame (25 ms of the two cores per 170 ms bind of the beast on SwiftShader).
    const bar = $<HTMLProgressElement>('busy-progress');
    if (op === 'bind') bar.setAttribute('value', '0');
    else bar.removeAttribute('value');
  };
  return app;
}

export type App = ReturnType<typeof createApp>;

/** The app (one per page). */
export const app: App = createApp();
