// The status hint (app/ui.ts): a report stays readable when the pointer enters the canvas (the
// busy overlay over it going away counts as entering), and the tool's hint comes back after that.
import { afterEach, describe, expect, it, vi } from 'vitest';

describe('status hint', () => {
  afterEach(() => {
    vi.unstubAllGlobals();
    vi.restoreAllMocks();
  });

  it('pointer entry keeps a fresh report and replaces an old one', async () => {
    const el = { textContent: '' };
    vi.stubGlobal('document', { getElementById: () => el });
    let now = 10_000;
    vi.spyOn(performance, 'now').mockImplementation(() => now);
    const { hints } = await import('../src/app/ui');
    hints.set('Binding cancelled.');
    now += 50;
    hints.enter('Left drag: rotate');
    expect(el.textContent).toBe('Binding cancelled.');
    now += 3900;
    hints.enter('Left drag: rotate');
    expect(el.textContent).toBe('Binding cancelled.');
    now += 100;
    hints.enter('Left drag: rotate');
    expect(el.textContent).toBe('Left drag: rotate');
    // a plain set always shows at once
    hints.set('Loaded beast.');
    expect(el.textContent).toBe('Loaded beast.');
  });
});
