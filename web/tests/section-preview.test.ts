// SectionPreview (app/section-preview.ts): debounced, one request in flight, only the newest
// settings sent after it, stale results never drawn, errors shown and the drawing cleared.
import { describe, expect, it, vi } from 'vitest';
import { SectionPreview, type PreviewHost } from '../src/app/section-preview';
import type { CageGenArgs, ResultOf } from '../src/protocol';

type R = ResultOf<'cageSections'>;

function host(setting: { sides: number }) {
  const calls: { args: CageGenArgs; resolve: (r: R) => void; reject: (e: unknown) => void }[] = [];
  const drawn: (R | null)[] = [];
  const status: string[] = [];
  const h: PreviewHost = {
    args: () => ({ sides: setting.sides }) as unknown as CageGenArgs,
    run: (args) => new Promise<R>((resolve, reject) => calls.push({ args, resolve, reject })),
    draw: (r) => drawn.push(r),
    status: (t) => status.push(t),
  };
  return { h, calls, drawn, status };
}

const result = (sides: number): R => ({
  sections: new Float64Array(2 * sides * 3),
  sectionIsBending: new Uint32Array(2),
  sides,
  warnings: [],
  fieldMs: 0,
  ms: 3,
});

describe('SectionPreview', () => {
  it('debounces, keeps one request in flight, sends only the newest settings after it', async () => {
    vi.useFakeTimers();
    const set = { sides: 4 };
    const { h, calls, drawn } = host(set);
    const p = new SectionPreview(h, 100);
    p.schedule();
    set.sides = 5;
    p.schedule();
    await vi.advanceTimersByTimeAsync(99);
    expect(calls.length).toBe(0);
    await vi.advanceTimersByTimeAsync(1);
    expect(calls.map((c) => c.args.sides)).toEqual([5]);
    // three more changes while it runs: none is sent yet
    for (const n of [6, 7, 8]) {
      set.sides = n;
      p.schedule();
      await vi.advanceTimersByTimeAsync(100);
    }
    expect(calls.length).toBe(1);
    calls[0].resolve(result(5));
    await vi.advanceTimersByTimeAsync(0);
    // the stale n = 5 answer is not drawn; the newest settings (8) go out once
    expect(drawn.length).toBe(0);
    expect(calls.map((c) => c.args.sides)).toEqual([5, 8]);
    calls[1].resolve(result(8));
    await vi.advanceTimersByTimeAsync(0);
    expect(drawn.map((r) => r?.sides)).toEqual([8]);
    expect(p.last?.length).toBe(2 * 8 * 3);
    expect(p.sent).toBe(2);
    vi.useRealTimers();
  });

  it('an error clears the drawing and says why; clear() drops a pending answer', async () => {
    vi.useFakeTimers();
    const set = { sides: 4 };
    const { h, calls, drawn, status } = host(set);
    const p = new SectionPreview(h, 10);
    p.schedule();
    await vi.advanceTimersByTimeAsync(10);
    calls[0].reject(new Error('only 3 distinct traced points reached the skin'));
    await vi.advanceTimersByTimeAsync(0);
    expect(drawn).toEqual([null]);
    expect(status.at(-1)).toContain('only 3 distinct');
    p.schedule();
    await vi.advanceTimersByTimeAsync(10);
    p.clear();
    calls[1].resolve(result(4));
    await vi.advanceTimersByTimeAsync(0);
    expect(drawn).toEqual([null, null]);
    expect(p.last).toBeNull();
    vi.useRealTimers();
  });
});
