import { describe, expect, it } from 'vitest';
import { deflateSync } from 'fflate';
import { decodeShare, encodeShare, shareQuantum, ShareLinkError, FRAGMENT_PREFIX, MAX_FRAGMENT, crc32 } from '../src/share';
import { newProject, type Project } from '../src/project';

/** Deterministic xorshift so failures reproduce. */
function rng(seed: number) {
  let s = seed >>> 0 || 1;
  return () => {
    s ^= s << 13;
    s >>>= 0;
    s ^= s >>> 17;
    s ^= s << 5;
    s >>>= 0;
    return s / 2 ** 32;
  };
}

/** A cage of `n` vertices on a sphere of radius 1 with triangle fans (topology is irrelevant to the codec). */
function project(n: number, keys: number, moved: number, seed = 7): Project {
  const r = rng(seed);
  const p = newProject('test');
  const rest: number[] = [];
  for (let i = 0; i < n; i++) {
    const z = 2 * r() - 1;
    const a = 2 * Math.PI * r();
    const s = Math.sqrt(1 - z * z);
    rest.push(s * Math.cos(a) + 3, s * Math.sin(a) - 1, z * 0.5);
  }
  const sizes: number[] = [];
  const indices: number[] = [];
  for (let i = 0; i + 2 < n; i++) {
    sizes.push(3);
    indices.push(0, i + 1, i + 2);
  }
  const pose = rest.map((x, i) => (i < 3 * moved ? x + 0.1 : x));
  p.model = { kind: 'sample', id: 'beast', name: 'beast.obj' };
  p.cage = { name: 'cage.obj', rest, sizes, indices, pose };
  p.camera = 'cagelab-camera 1 0 0 0 3 30 10 45 1';
  p.anim.interp = 'smooth';
  p.anim.time = 1.5;
  for (let k = 0; k < keys; k++) {
    // Each key moves `moved` handles (a limb) by a smooth rotation-like offset.
    const t = k * 0.5;
    p.anim.keys.push({
      time: t,
      offsets: rest.map((_, i) => (Math.floor(i / 3) < moved ? 0.2 * Math.sin(t + i) : 0)),
    });
  }
  return p;
}

describe('share links', () => {
  it('carry every coordinates kind (older links keep their indices)', () => {
    for (const coords of ['mvc', 'green', 'none', 'qmvc', 'harmonic'] as const) {
      const p = project(20, 1, 4);
      p.coords = coords;
      expect(decodeShare('#' + encodeShare(p)).coords).toBe(coords);
    }
  });

  it('round-trip: every number back within half a grid step, structure exact', () => {
    const p = project(150, 10, 40);
    const f = encodeShare(p);
    expect(f.startsWith(FRAGMENT_PREFIX)).toBe(true);
    const q = decodeShare('#' + f);
    const h = shareQuantum(p.cage!.rest) / 2 + 1e-12;
    expect(q.id).not.toBe(p.id);
    expect(q.model).toEqual(p.model);
    expect(q.coords).toBe(p.coords);
    expect(q.camera).toBe(p.camera);
    expect(q.anim.interp).toBe('smooth');
    expect(q.anim.time).toBe(1.5);
    expect(q.cage!.sizes).toEqual(p.cage!.sizes);
    expect(q.cage!.indices).toEqual(p.cage!.indices);
    const close = (a: number[], b: number[]) => {
      expect(a.length).toBe(b.length);
      for (let i = 0; i < a.length; i++) expect(Math.abs(a[i] - b[i])).toBeLessThanOrEqual(h);
    };
    close(q.cage!.rest, p.cage!.rest);
    close(q.cage!.pose, p.cage!.pose);
    expect(q.anim.keys.map((k) => k.time)).toEqual(p.anim.keys.map((k) => k.time));
    p.anim.keys.forEach((k, i) => close(q.anim.keys[i].offsets, k.offsets));
    // The grid is 2^-20 of the cage's bounding-box diagonal: far below a pixel.
    const r = p.cage!.rest;
    const ext = [0, 1, 2].map((a) => {
      const v = r.filter((_, i) => i % 3 === a);
      return Math.max(...v) - Math.min(...v);
    });
    expect(shareQuantum(r)).toBeCloseTo(Math.hypot(...ext) / 2 ** 20, 15);
  });

  it('makes no link longer than the longest it opens (refused with a message instead)', () => {
    // 100k random positions barely compress: the fragment would pass MAX_FRAGMENT.
    const big = project(100_000, 0, 0);
    expect(() => encodeShare(big)).toThrow(ShareLinkError);
    expect(() => encodeShare(big)).toThrow(/too big for a link.*at most 1024 KB.*Download project/);
    // Just under it: made, and opened.
    const ok = project(30_000, 0, 0);
    const f = encodeShare(ok);
    expect(f.length).toBeLessThanOrEqual(MAX_FRAGMENT);
    expect(decodeShare(f).cage!.rest.length).toBe(90_000);
  }, 60_000);

  it('a 150-vertex cage with 10 keyframes fits in 16 KB', () => {
    const limb = encodeShare(project(150, 10, 40)).length;
    const all = encodeShare(project(150, 10, 150)).length;
    console.log(`share link length, 150-vertex cage, 10 keys: ${limb} chars (40 handles animated), ${all} chars (all 150 animated)`);
    expect(limb).toBeLessThanOrEqual(16 * 1024);
    expect(all).toBeLessThanOrEqual(16 * 1024);
  });

  it('local model refs keep name, size and hash; skeletons round-trip', () => {
    const p = project(20, 2, 5);
    p.model = { kind: 'local', name: 'My <b>model</b>.obj', size: 12345, hash: 'ab'.repeat(32) };
    p.skeleton = { name: 'auto', nodes: [3, -1, 0, 3.5, -1, 0.1, 2.5, -1, 0], edges: [0, 1, 0, 2], radii: [0.3, 0.2, 0.1], bending: [3.2, -1, 0.05], bendingParams: [1, 0.25] };
    const q = decodeShare(encodeShare(p));
    expect(q.model).toEqual(p.model);
    expect(q.skeleton!.edges).toEqual([0, 1, 0, 2]);
    expect(q.skeleton!.bendingParams).toEqual([1, 0.25]);
    expect(Math.abs(q.skeleton!.nodes[3] - 3.5)).toBeLessThan(1e-5);
  });

  it('refuses foreign, truncated, tampered and oversized links with a message', () => {
    const f = encodeShare(project(150, 10, 40));
    const err = (s: string) => {
      try {
        decodeShare(s);
      } catch (e) {
        expect(e).toBeInstanceOf(ShareLinkError);
        return (e as Error).message;
      }
      throw new Error('accepted');
    };
    expect(err('#section-2')).toMatch(/not a CageLab share link/);
    expect(err('')).toMatch(/not a CageLab/);
    expect(err('#cagelab=9.abc')).toMatch(/newer/);
    expect(err(f.slice(0, f.length - 40))).toMatch(/truncated|damaged/);
    expect(err(f.slice(0, FRAGMENT_PREFIX.length + 3))).toMatch(/truncated|damaged/);
    // Change one character in the middle of the data.
    const i = Math.floor(f.length / 2);
    const tampered = f.slice(0, i) + (f[i] === 'A' ? 'B' : 'A') + f.slice(i + 1);
    expect(err(tampered)).toMatch(/damaged|truncated|invalid|range/);
    expect(err(f + '<script>')).toMatch(/characters/);
    expect(err(FRAGMENT_PREFIX + 'A'.repeat(2 << 20))).toMatch(/too long/);
  });

  it('refuses a well-formed link whose content is invalid (index out of range, bomb)', () => {
    const p = project(10, 1, 2);
    p.cage!.indices[4] = 99; // vertex 99 of a 10-vertex cage
    expect(() => decodeShare(encodeShare(p))).toThrow(/out of range/);
    // A correctly checksummed body of 20 MB of zeros: refused while unpacking.
    const head = new Uint8Array(8 + (20 << 20));
    head.set([0x43, 0x4c, 0x57, 1]);
    const crc = crc32(head.subarray(8));
    head.set([crc & 255, (crc >>> 8) & 255, (crc >>> 16) & 255, crc >>> 24], 4);
    const z = deflateSync(head);
    let s = '';
    for (let i = 0; i < z.length; i += 0x8000) s += String.fromCharCode(...z.subarray(i, i + 0x8000));
    const frag = FRAGMENT_PREFIX + btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
    expect(() => decodeShare(frag)).toThrow(/more than 16 MB/);
  }, 60_000);
});
