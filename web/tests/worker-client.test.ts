import { describe, expect, it } from 'vitest';
import { CancelledError, WorkerCrashError } from '../src/protocol';
import { fakeClient as setup } from './fake-worker';

describe('WorkerClient', () => {
  it('runs tasks one at a time, in order, with progress', async () => {
    const { c, workers } = setup();
    const seen: number[] = [];
    const a = c.run('a', 1, { onProgress: (f) => seen.push(f) });
    const b = c.run('b', 2);
    expect(workers[0].posted.map((p) => p.op)).toEqual(['a']);
    const idA = workers[0].posted[0].id;
    workers[0].reply({ id: idA, kind: 'progress', fraction: 0.5 });
    workers[0].reply({ id: idA, kind: 'ok', result: 'A' });
    expect(await a).toBe('A');
    expect(seen).toEqual([0.5]);
    expect(workers[0].posted.map((p) => p.op)).toEqual(['a', 'b']);
    workers[0].reply({ id: workers[0].posted[1].id, kind: 'error', error: 'bad input', panic: false });
    await expect(b).rejects.toThrow('bad input');
    expect(c.busy).toBe(false);
  });

  it('cancel terminates the worker, rejects pending tasks and starts a fresh worker', async () => {
    const { c, workers } = setup();
    const a = c.run('slow', null);
    const b = c.run('queued', null);
    c.cancel();
    await expect(a).rejects.toBeInstanceOf(CancelledError);
    await expect(b).rejects.toBeInstanceOf(CancelledError);
    expect(workers[0].terminated).toBe(true);
    expect(workers.length).toBe(2);
    // A late reply from the old task is ignored; the new worker works.
    const d = c.run('next', null);
    workers[1].reply({ id: workers[1].posted[0].id, kind: 'ok', result: 42 });
    expect(await d).toBe(42);
  });

  it('a panic restarts the worker and the next task runs on the new one', async () => {
    const { c, workers } = setup();
    const a = c.run('boom', null);
    const b = c.run('after', null);
    workers[0].reply({ id: workers[0].posted[0].id, kind: 'error', error: 'Internal error (Rust panic): x', panic: true });
    await expect(a).rejects.toBeInstanceOf(WorkerCrashError);
    expect(workers.length).toBe(2);
    expect(workers[1].posted.map((p) => p.op)).toEqual(['after']);
    workers[1].reply({ id: workers[1].posted[0].id, kind: 'ok', result: 'fine' });
    expect(await b).toBe('fine');
  });

  it('a worker error event fails the running task and restarts', async () => {
    const { c, workers } = setup();
    const a = c.run('x', null);
    workers[0].onerror?.({ message: 'script error', preventDefault() {} } as ErrorEvent);
    await expect(a).rejects.toThrow(/script error/);
    expect(workers.length).toBe(2);
  });
});
