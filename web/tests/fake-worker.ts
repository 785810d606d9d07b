// A fake geometry worker for WorkerClient tests: records posts; the test answers through `reply`.
import { WorkerClient, type WorkerLike } from '../src/worker-client';

export class FakeWorker implements WorkerLike {
  onmessage: ((e: MessageEvent) => void) | null = null;
  onerror: ((e: ErrorEvent) => void) | null = null;
  posted: any[] = [];
  terminated = false;
  postMessage(m: unknown): void {
    this.posted.push(m);
  }
  terminate(): void {
    this.terminated = true;
  }
  reply(m: unknown): void {
    this.onmessage?.({ data: m } as MessageEvent);
  }
}

/** Any op name, any arguments: the client does not look inside them. */
type TestOps = Record<string, { args: unknown; result: unknown }>;

/** A client over fake workers (a new one per (re)start, all kept in `workers`). */
export function fakeClient() {
  const workers: FakeWorker[] = [];
  const c = new WorkerClient<TestOps>(() => {
    const w = new FakeWorker();
    workers.push(w);
    return w;
  });
  return { c, workers };
}
