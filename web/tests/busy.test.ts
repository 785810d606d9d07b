// The busy overlay (app/busy.ts) over a real WorkerClient with a fake worker: a task the user
// waits for, queued behind the background section preview, keeps the overlay (and its Cancel)
// up from the moment it is asked for until it ends — also when a bind ends in between.
import { describe, expect, it } from 'vitest';
import { busyLabel, busyShown } from '../src/app/busy';
import { CancelledError } from '../src/protocol';
import { fakeClient } from './fake-worker';

/** A client whose every busy change records whether the overlay shows (`poolBusy` read each time). */
function setup() {
  const { c, workers } = fakeClient();
  const rec = { poolBusy: false, shown: [] as boolean[], labels: [] as (string | null)[] };
  c.onBusyChange = (busy, op, queued) => {
    rec.shown.push(busyShown(c.ops, rec.poolBusy));
    rec.labels.push(busy ? busyLabel(op, queued ? c.runningOp : undefined) : null);
  };
  return { c, workers, rec };
}

describe('busy overlay', () => {
  it('Generate queued behind the section preview shows the overlay until it ends', async () => {
    const { c, workers, rec } = setup();
    const preview = c.run('cageSections', null);
    expect(rec.shown).toEqual([false]); // the preview alone: no overlay
    rec.poolBusy = true; // a bind of the previous cage is still running
    const gen = c.run('cageBase', null);
    expect(c.ops).toEqual(['cageSections', 'cageBase']);
    expect(rec.shown.at(-1)).toBe(true);
    expect(rec.labels.at(-1)).toBe('Generating cage: waiting for the section preview…');
    // the bind ends (the pool reports it through the same callback): Generate still waits
    rec.poolBusy = false;
    c.onBusyChange(false);
    expect(rec.shown.at(-1)).toBe(true);
    // the preview ends: Generate starts; at no point in between is the overlay down
    const n = rec.shown.length;
    workers[0].reply({ id: workers[0].posted[0].id, kind: 'ok', result: 'sections' });
    expect(await preview).toBe('sections');
    expect(rec.shown.slice(n)).toEqual([true, true]);
    expect(rec.labels.at(-1)).toBe('Generating cage…');
    expect(workers[0].posted.map((p) => p.op)).toEqual(['cageSections', 'cageBase']);
    workers[0].reply({ id: workers[0].posted[1].id, kind: 'ok', result: 'cage' });
    expect(await gen).toBe('cage');
    expect(rec.shown.at(-1)).toBe(false);
  });

  it('Cancel while Generate waits drops both and hides the overlay', async () => {
    const { c, rec } = setup();
    const preview = c.run('cageSections', null);
    const gen = c.run('cageBase', null);
    expect(rec.shown.at(-1)).toBe(true);
    c.cancel();
    await expect(preview).rejects.toBeInstanceOf(CancelledError);
    await expect(gen).rejects.toBeInstanceOf(CancelledError);
    expect(c.ops).toEqual([]);
    expect(rec.shown.at(-1)).toBe(false);
  });

  it('labels: a background op has none; a task behind a foreground one keeps its own label', () => {
    expect(busyLabel('cageSections')).toBeNull();
    expect(busyLabel('cageSections', 'cageSections')).toBeNull();
    expect(busyLabel('autoCage', 'cageSections')).toBe('Auto cage: waiting for the section preview…');
    expect(busyLabel('cageBase', 'parseMesh')).toBe('Generating cage…');
    expect(busyShown(['cageSections', 'cageSections'], false)).toBe(false);
    expect(busyShown([], true)).toBe(true);
  });
});
