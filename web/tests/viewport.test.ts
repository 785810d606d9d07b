import { describe, expect, it } from 'vitest';
import { pinchSteps } from '../src/viewport';

describe('pinch zoom', () => {
  it('the camera distance scales inversely with the finger distance (zoomAt: × 0.9^steps)', () => {
    for (const [d0, d1] of [[100, 200], [300, 150], [80, 81], [50, 500]]) {
      const factor = 0.9 ** pinchSteps(d0, d1);
      expect(factor).toBeCloseTo(d0 / d1, 12);
    }
    expect(pinchSteps(120, 120)).toBe(0);
    // Spreading the fingers zooms in (positive steps, like a wheel notch forward).
    expect(pinchSteps(100, 150)).toBeGreaterThan(0);
    // Degenerate input never gives NaN or Infinity.
    expect(pinchSteps(0, 100)).toBe(0);
    expect(pinchSteps(100, 0)).toBe(0);
  });
});
