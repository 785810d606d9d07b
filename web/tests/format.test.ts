import { describe, expect, it } from 'vitest';
import { MAX_FILE_BYTES, errorMessage, fileSizeProblem, formatCount, formatNumber, formatVec, traceSummary } from '../src/format';

describe('format', () => {
  it('file size limits', () => {
    expect(fileSizeProblem(0)).toMatch(/empty/);
    expect(fileSizeProblem(1000)).toBeNull();
    expect(fileSizeProblem(MAX_FILE_BYTES)).toBeNull();
    expect(fileSizeProblem(300e6)).toMatch(/too large \(300 MB; the limit is 268 MB\)/);
  });
  it('numbers', () => {
    expect(formatCount(52000)).toBe('52,000');
    expect(formatNumber(1.46227)).toBe('1.462');
    expect(formatNumber(145.123)).toBe('145.1');
    expect(formatNumber(0.0001234)).toBe('1.234e-4');
    expect(formatNumber(NaN)).toBe('NaN');
    expect(formatVec([1, 2.5, 3])).toBe('1 × 2.5 × 3');
  });
  it('error messages', () => {
    expect(errorMessage(new Error('boom'))).toBe('boom');
    expect(errorMessage('plain')).toBe('plain');
    expect(errorMessage({ a: 1 })).toBe('{"a":1}');
  });
});

describe('trace summary', () => {
  it('says what the line did, in words, with its length from the path', () => {
    // A 3-4-5 right angle: length 3 + 4 = 7.
    expect(traceSummary('Reached', [0, 0, 0, 3, 0, 0, 3, 4, 0])).toBe('Reached the skin: a line of 3 points, 7 long.');
    expect(traceSummary('LeftVolume', [1, 2, 3])).toMatch(/^That point is outside the character/);
    expect(traceSummary('LeftVolume', [0, 0, 0, 1, 0, 0])).toMatch(/left the character without crossing the skin .* 2 points/);
    expect(traceSummary('Stuck', [0, 0, 0, 0, 1, 0])).toMatch(/^Stopped after 2 points: .*saddle/);
    // The raw status names never reach the user.
    for (const s of ['Stuck', 'LeftVolume']) expect(traceSummary(s, [0, 0, 0, 1, 1, 1])).not.toContain(s);
  });
});
