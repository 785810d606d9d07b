import { describe, expect, it } from 'vitest';
import { readFileSync, existsSync } from 'node:fs';
import { parseSampleIndex } from '../src/samples';

describe('sample index', () => {
  it('the bundled index is valid and every file exists with a credit', () => {
    const list = parseSampleIndex(JSON.parse(readFileSync('public/samples/index.json', 'utf8')));
    expect(list.length).toBeGreaterThanOrEqual(3);
    const credits = readFileSync('public/samples/CREDITS.md', 'utf8');
    for (const s of list) {
      expect(existsSync(`public/samples/${s.file}`)).toBe(true);
      expect(credits).toContain(s.file);
      if (s.cage) {
        expect(existsSync(`public/samples/${s.cage}`)).toBe(true);
        expect(credits).toContain(s.cage);
      }
    }
  });
  it('rejects malformed entries', () => {
    expect(() => parseSampleIndex({})).toThrow(/not a list/);
    expect(() => parseSampleIndex([{ id: 'a', name: 'A', file: '../x.obj', credit: 'c', license: 'l' }])).toThrow(/bad file/);
    expect(() => parseSampleIndex([{ id: 'a', name: 'A', file: 'x.obj', credit: 'c' }])).toThrow(/license/);
    expect(() => parseSampleIndex([{ id: 'a', name: 'A', file: 'x.obj', credit: 'c', license: 'l', cage: '/etc/x' }])).toThrow(/cage/);
  });
});
