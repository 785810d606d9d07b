// Runs tasks in the geometry worker: one at a time, with progress and cancel. Cancelling
// terminates the worker (wasm work can't be interrupted from outside) and starts a fresh one;
// so does a crash (Rust panic), so the app keeps working.

import { CancelledError, WorkerCrashError, type Ops, type Reply, type WorkerMessage } from './protocol';

export interface WorkerLike {
  postMessage(message: unknown, transfer?: Transferable[]): void;
  terminate(): void;
  onmessage: ((e: MessageEvent) => void) | null;
  onerror: ((e: ErrorEvent) => void) | null;
}

export type TaskOptions = { transfer?: Transferable[]; onProgress?: (fraction: number, label?: string) => void };

type Pending = {
  id: number;
  op: string;
  args: unknown;
  opts: TaskOptions;
  resolve: (v: unknown) => void;
  reject: (e: unknown) => void;
};

/** An op map: `O[K] = { args; result }` (the app's is `Ops` in protocol.ts). */
export type OpMap = { [K: string]: { args: unknown; result: unknown } };

export class WorkerClient<O extends OpMap = Ops> {
  private worker: WorkerLike;
  private nextId = 1;
  private queue: Pending[] = [];
  private running: Pending | null = null;
  /**
   * Called whenever a task starts or ends (for busy indicators), and when one is queued behind a
   * running task (`queued`; `op` is the queued one).
   */
  onBusyChange: (busy: boolean, op?: string, queued?: boolean) => void = () => {};
  /** Number of worker (re)starts, for diagnostics and tests. */
  starts = 0;

  constructor(private factory: () => WorkerLike) {
    this.worker = this.spawn();
  }

  private spawn(): WorkerLike {
    const w = this.factory();
    this.starts++;
    w.onmessage = (e: MessageEvent) => this.onMessage(e.data as WorkerMessage);
    w.onerror = (e: ErrorEvent) => {
      e.preventDefault?.();
      this.crash(`The geometry worker failed: ${e.message || 'unknown error'}`);
    };
    return w;
  }

  /** Run `op` in the worker. */
  run<K extends keyof O & string>(op: K, args: O[K]['args'], opts: TaskOptions = {}): Promise<O[K]['result']> {
    return new Promise((resolve, reject) => {
      const p: Pending = { id: this.nextId++, op, args, opts, resolve: resolve as (v: unknown) => void, reject };
      this.queue.push(p);
      this.pump();
      if (this.running !== p) this.onBusyChange(true, op, true);
    });
  }

  get busy(): boolean {
    return this.running !== null;
  }

  /** The op of the running task, if any. */
  get runningOp(): string | undefined {
    return this.running?.op;
  }

  /** The ops of the running task, then of the queued ones, in order. */
  get ops(): string[] {
    return [...(this.running ? [this.running.op] : []), ...this.queue.map((p) => p.op)];
  }

  /** Cancel the running task and everything queued. */
  cancel(): void {
    if (!this.running && this.queue.length === 0) return;
    const all = [...(this.running ? [this.running] : []), ...this.queue];
    this.running = null;
    this.queue = [];
    this.restart();
    for (const p of all) p.reject(new CancelledError());
    this.onBusyChange(false);
  }

  /** Terminate the worker (cancelling its tasks, if any) and start a fresh one, even when idle. */
  reset(): void {
    if (this.running || this.queue.length) this.cancel();
    else this.restart();
  }

  private restart(): void {
    this.worker.terminate();
    this.worker = this.spawn();
  }

  private crash(message: string): void {
    const p = this.running;
    this.running = null;
    this.restart();
    p?.reject(new WorkerCrashError(message));
    this.onBusyChange(false);
    this.pump();
  }

  private pump(): void {
    if (this.running || this.queue.length === 0) return;
    const p = this.queue.shift()!;
    this.running = p;
    this.onBusyChange(true, p.op);
    this.worker.postMessage({ id: p.id, op: p.op, args: p.args }, p.opts.transfer ?? []);
  }

  private onMessage(m: WorkerMessage): void {
    if (m.kind === 'ready') return;
    if (m.kind === 'init-error') {
      this.crash(`The geometry module could not start: ${m.error}`);
      return;
    }
    const p = this.running;
    if (!p || m.id !== p.id) return; // a late message from a cancelled task
    if (m.kind === 'progress') {
      p.opts.onProgress?.(m.fraction, m.label);
      return;
    }
    const r = m as Reply;
    this.running = null;
    if (r.kind === 'ok') p.resolve(r.result);
    else if (r.panic) {
      // The wasm instance may be corrupt after a trap: start a fresh worker.
      this.restart();
      p.reject(new WorkerCrashError(r.error));
    } else p.reject(new Error(r.error));
    this.onBusyChange(false);
    this.pump();
  }
}
