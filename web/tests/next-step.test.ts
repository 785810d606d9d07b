import { describe, expect, it } from 'vitest';
import { nextStep, type Progress } from '../src/app/next-step';

const none: Progress = { model: false, cage: false, bound: false, posed: false, keys: 0 };

describe('nextStep', () => {
  it('walks drop → cage → bind → pose → key, then goes away', () => {
    const steps = [
      none,
      { ...none, model: true },
      { ...none, model: true, cage: true },
      { ...none, model: true, cage: true, bound: true },
      { ...none, model: true, cage: true, bound: true, posed: true },
      { ...none, model: true, cage: true, bound: true, posed: true, keys: 1 },
      { ...none, model: true, cage: true, bound: true, posed: true, keys: 2 },
    ].map(nextStep);
    expect(steps[0]).toMatch(/drop a mesh/);
    expect(steps[1]).toMatch(/cage/);
    expect(steps[1]).toMatch(/Generate|Auto cage/);
    expect(steps[2]).toMatch(/bind/);
    expect(steps[3]).toMatch(/Deform/);
    expect(steps[4]).toMatch(/press I/);
    expect(steps[5]).toMatch(/another time/);
    expect(steps[6]).toBeNull();
    // every step before the end is a different line
    expect(new Set(steps.slice(0, 6)).size).toBe(6);
  });

  it('a keyed project that is back at rest still asks for the next key, not for a pose', () => {
    expect(nextStep({ model: true, cage: true, bound: true, posed: false, keys: 1 })).toMatch(/another time/);
  });
});
