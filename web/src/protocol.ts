// Messages between the UI thread and the geometry worker.

export type Request = { id: number; op: string; args: unknown };
export type Progress = { id: number; kind: 'progress'; fraction: number; label?: string };
export type Reply =
  | { id: number; kind: 'ok'; result: unknown }
  | { id: number; kind: 'error'; error: string; panic: boolean };
export type WorkerMessage = Progress | Reply | { kind: 'ready' } | { kind: 'init-error'; error: string };

/** Thrown (rejected) when the user cancels a task. */
export class CancelledError extends Error {
  constructor() {
    super('Cancelled.');
    this.name = 'CancelledError';
  }
}

/** A Rust panic or trap inside the worker; the worker is restarted afterwards. */
export class WorkerCrashError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'WorkerCrashError';
  }
}
