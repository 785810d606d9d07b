// Share links: the project as data in the URL fragment, `#cagelab=1.<base64url(deflate(body))>`.
//
// Body (little endian, varints are LEB128, signed ones zigzag): magic "CLW", version, CRC-32 of the
// rest, then the model reference, coordinates, camera text, animation settings, the cage (rest
// positions quantised on a grid of 2^-20 of the cage's bounding-box diagonal, polygons, the current
// pose and the keyframe offsets as integers on the same grid, each keyframe delta-coded against the
// previous one) and the skeleton on the same grid. Decoding treats the link as untrusted data: every count,
// index and number is checked, nothing from it is ever parsed as HTML or code, and a bad link
// throws a ShareLinkError with a message for the user. Pure: no DOM.

import { deflateSync } from 'fflate';
import { validateProject, type Project, type ModelRef, type SkeletonData } from './project';
import { crc32, fromBase64Url, inflateCapped, inflateCappedNative, MAX_BODY, Reader, ShareLinkError, toBase64Url, Writer } from './share-bytes';

export { crc32, inflateCapped, inflateCappedNative, MAX_BODY, ShareLinkError };

export const FRAGMENT_PREFIX = 'cagelab=1.';
/** Fragments longer than this are refused before decoding. */
export const MAX_FRAGMENT = 1 << 20;
const QUANT_BITS = 20;

// ---------- quantisation ----------
type Grid = { origin: [number, number, number]; q: number };

function gridFor(rest: number[]): Grid {
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < rest.length; i++) {
    lo[i % 3] = Math.min(lo[i % 3], rest[i]);
    hi[i % 3] = Math.max(hi[i % 3], rest[i]);
  }
  const diag = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) || 1;
  return { origin: [lo[0], lo[1], lo[2]], q: diag / 2 ** QUANT_BITS };
}
const quant = (x: number, g: Grid, axis: number) => Math.round((x - g.origin[axis]) / g.q);
const dequant = (n: number, g: Grid, axis: number) => g.origin[axis] + n * g.q;

/** The grid step share links use for `rest` (cage diagonal × 2^-20), for callers and tests. */
export function shareQuantum(rest: number[]): number {
  return gridFor(rest).q;
}

// ---------- encode ----------
// Appended kinds keep older links' indices.
const COORDS = ['mvc', 'green', 'none', 'qmvc', 'harmonic'] as const;

/** Encode a project into a URL fragment (without '#'). Throws ShareLinkError for a project too big
 * for a link that can be opened (body over MAX_BODY, fragment over MAX_FRAGMENT): no link the app
 * makes is longer than MAX_FRAGMENT, so a longer one is refused before any decoding. */
export function encodeShare(p: Project): string {
  const w = new Writer();
  w.str(p.name.slice(0, 200));
  writeModel(w, p.model);
  w.byte(COORDS.indexOf(p.coords));
  w.str(p.camera ?? '');
  w.byte((p.anim.interp === 'smooth' ? 1 : 0) | (p.anim.loop ? 2 : 0));
  w.f64(p.anim.speed);
  w.f64(p.anim.time);
  const c = p.cage;
  // Skeleton-only projects share the skeleton's grid.
  const g = gridFor(c ? c.rest : p.skeleton ? p.skeleton.nodes : [0, 0, 0]);
  w.f64(g.origin[0]);
  w.f64(g.origin[1]);
  w.f64(g.origin[2]);
  w.f64(g.q);
  if (c) {
    w.byte(1);
    w.str(c.name.slice(0, 512));
    const n = c.rest.length / 3;
    w.uv(n);
    const rq = c.rest.map((x, i) => quant(x, g, i % 3));
    for (let i = 0; i < rq.length; i++) w.uv(rq[i]);
    w.uv(c.sizes.length);
    for (const s of c.sizes) w.uv(s);
    let prev = 0;
    for (const i of c.indices) {
      w.sv(i - prev);
      prev = i;
    }
    for (let i = 0; i < rq.length; i++) w.sv(quant(c.pose[i], g, i % 3) - rq[i]);
    w.uv(p.anim.keys.length);
    let last = new Array(rq.length).fill(0);
    for (const k of p.anim.keys) {
      w.f64(k.time);
      const o = k.offsets.map((d) => Math.round(d / g.q));
      for (let i = 0; i < o.length; i++) w.sv(o[i] - last[i]);
      last = o;
    }
  } else w.byte(0);
  writeSkeleton(w, p.skeleton, g);
  const body = w.out();
  const head = new Writer();
  head.bytes(new TextEncoder().encode('CLW'));
  head.byte(1);
  const crc = crc32(body);
  head.byte(crc & 0xff);
  head.byte((crc >>> 8) & 0xff);
  head.byte((crc >>> 16) & 0xff);
  head.byte((crc >>> 24) & 0xff);
  head.bytes(body);
  const tooBig = (kb: number, max: number) =>
    new ShareLinkError(`This project is too big for a link (${kb} KB; at most ${max} KB): use Download project instead.`);
  if (head.len > MAX_BODY) throw tooBig(Math.ceil(head.len / 1024), MAX_BODY >> 10);
  const f = FRAGMENT_PREFIX + toBase64Url(deflateSync(head.out(), { level: 9 }));
  if (f.length > MAX_FRAGMENT) throw tooBig(Math.ceil(f.length / 1024), MAX_FRAGMENT >> 10);
  return f;
}

function writeModel(w: Writer, m: ModelRef | null): void {
  if (!m) return w.byte(0);
  if (m.kind === 'sample') {
    w.byte(1);
    w.str(m.id);
    w.str(m.name);
  } else if (m.kind === 'url') {
    w.byte(2);
    w.str(m.url);
    w.str(m.name);
  } else {
    w.byte(3);
    w.str(m.name);
    w.uv(m.size);
    for (let i = 0; i < 32; i++) w.byte(parseInt(m.hash.slice(2 * i, 2 * i + 2), 16));
  }
}

function writeSkeleton(w: Writer, s: SkeletonData | null, g: Grid): void {
  if (!s) return w.byte(0);
  w.byte(1);
  w.str(s.name.slice(0, 512));
  w.uv(s.nodes.length / 3);
  for (let i = 0; i < s.nodes.length; i++) w.sv(quant(s.nodes[i], g, i % 3));
  w.uv(s.edges.length / 2);
  for (const e of s.edges) w.uv(e);
  w.byte(s.radii.length ? 1 : 0);
  for (const r of s.radii) w.uv(Math.max(0, Math.round(r / g.q)));
  w.uv(s.bending.length / 3);
  for (let i = 0; i < s.bending.length; i++) w.sv(quant(s.bending[i], g, i % 3));
  w.byte(s.bendingParams.length ? 1 : 0);
  for (let i = 0; i < s.bendingParams.length; i += 2) {
    w.uv(s.bendingParams[i]);
    w.f64(s.bendingParams[i + 1]);
  }
}

// ---------- decode ----------
/** The deflate bytes of a fragment (with or without '#'), after the checks that need no
 * inflating (prefix, length, alphabet); throws ShareLinkError. */
function fragmentBytes(fragment: string): Uint8Array {
  const f = checkFragment(fragment);
  return fromBase64Url(f.slice(FRAGMENT_PREFIX.length));
}

/** The checks on a fragment that cost nothing (prefix, length), for the UI thread to make before it
 * hands a link to the worker: returns the fragment without '#'; throws ShareLinkError. */
export function checkFragment(fragment: string): string {
  const f = fragment.startsWith('#') ? fragment.slice(1) : fragment;
  if (!f.startsWith(FRAGMENT_PREFIX)) {
    if (f.startsWith('cagelab=')) throw new ShareLinkError('This link was made by a newer CageLab Web version; it cannot be opened here.');
    throw new ShareLinkError('This is not a CageLab share link.');
  }
  if (f.length > MAX_FRAGMENT) throw new ShareLinkError(`The link is too long (${Math.round(f.length / 1024)} KB; at most ${MAX_FRAGMENT >> 10} KB).`);
  return f;
}

/** Decode a fragment (with or without '#'); throws ShareLinkError. The result is a validated
 * project with a fresh id (a shared link never overwrites an existing project). */
export function decodeShare(fragment: string): Project {
  return readBody(inflateCapped(fragmentBytes(fragment)));
}

/** decodeShare with the browser's own inflater where it has one (DecompressionStream, native
 * code: a bomb reaches the cap in a few ms, where fflate takes hundreds); same checks, same errors. */
export async function decodeShareNative(fragment: string): Promise<Project> {
  return readBody(await inflateCappedNative(fragmentBytes(fragment)));
}

/** The project in an inflated link body (magic, version, CRC-32, then the fields). */
function readBody(raw: Uint8Array): Project {
  if (raw.length < 8 || raw[0] !== 0x43 || raw[1] !== 0x4c || raw[2] !== 0x57) throw new ShareLinkError('This is not a CageLab share link.');
  if (raw[3] !== 1) throw new ShareLinkError(`Unsupported share link version ${raw[3]}.`);
  const crc = (raw[4] | (raw[5] << 8) | (raw[6] << 16) | (raw[7] << 24)) >>> 0;
  const body = raw.subarray(8);
  if (crc32(body) !== crc) throw new ShareLinkError('The link is damaged: its checksum does not match (was it changed or cut?).');
  const r = new Reader(body);
  const name = r.str(200);
  const model = readModel(r);
  const ci = r.byte();
  if (ci >= COORDS.length) throw new ShareLinkError('The link names unknown coordinates.');
  const camera = r.str(512) || null;
  const flags = r.byte();
  const speed = r.f64();
  const time = r.f64();
  const g: Grid = { origin: [r.f64(), r.f64(), r.f64()], q: r.f64() };
  if (!(g.q > 0)) throw new ShareLinkError('The link holds a bad grid step.');
  let cage: Project['cage'] = null;
  const keys: Project['anim']['keys'] = [];
  const hasCage = r.byte();
  if (hasCage > 1) throw new ShareLinkError('The link is malformed (cage flag).');
  if (hasCage) {
    const cname = r.str(512);
    const n = r.count(100_000, 3);
    const rq: number[] = new Array(n * 3);
    for (let i = 0; i < n * 3; i++) rq[i] = r.uv(1 << (QUANT_BITS + 2));
    const rest = rq.map((v, i) => dequant(v, g, i % 3));
    const np = r.count(200_000, 1);
    const sizes: number[] = [];
    let total = 0;
    for (let i = 0; i < np; i++) {
      const s = r.uv(64);
      sizes.push(s);
      total += s;
    }
    if (total > body.length - r.pos) throw new ShareLinkError('The link is truncated (it announces more data than it holds).');
    const indices: number[] = [];
    let prev = 0;
    for (let i = 0; i < total; i++) {
      prev += r.sv();
      indices.push(prev);
    }
    const pose = rq.map((v, i) => dequant(v + r.sv(), g, i % 3));
    // Each key: its time (8 bytes) and one value (≥ 1 byte) per coordinate.
    const nk = r.count(10_000, 8 + rq.length);
    let last = new Array(rq.length).fill(0);
    for (let k = 0; k < nk; k++) {
      const t = r.f64();
      const o = last.map((x) => x + r.sv());
      keys.push({ time: t, offsets: o.map((d) => d * g.q) });
      last = o;
    }
    cage = { name: cname, rest, sizes, indices, pose };
  }
  const skeleton = readSkeleton(r, g);
  if (!r.done()) throw new ShareLinkError('The link has unexpected data at its end.');
  try {
    return validateProject({
      version: 1,
      name,
      model,
      cage,
      coords: COORDS[ci],
      camera,
      anim: { keys, interp: flags & 1 ? 'smooth' : 'linear', loop: !!(flags & 2), speed, time },
      skeleton,
    });
  } catch (e) {
    throw new ShareLinkError(`The link's content is invalid: ${(e as Error).message.replace(/^not a valid CageLab project: /, '')}.`);
  }
}

function readModel(r: Reader): ModelRef | null {
  const k = r.byte();
  if (k === 0) return null;
  if (k === 1) return { kind: 'sample', id: r.str(64), name: r.str(512) };
  if (k === 2) return { kind: 'url', url: r.str(2048), name: r.str(512) };
  if (k === 3) {
    const name = r.str(512);
    const size = r.uv();
    const hash = Array.from(r.bytes(32), (b) => b.toString(16).padStart(2, '0')).join('');
    return { kind: 'local', name, size, hash };
  }
  throw new ShareLinkError('The link names an unknown kind of model.');
}

function readSkeleton(r: Reader, g: Grid): SkeletonData | null {
  const has = r.byte();
  if (has === 0) return null;
  if (has !== 1) throw new ShareLinkError('The link is malformed (skeleton flag).');
  const name = r.str(512);
  const n = r.count(100_000, 3);
  const nodes: number[] = [];
  for (let i = 0; i < n * 3; i++) nodes.push(dequant(r.sv(), g, i % 3));
  const ne = r.count(400_000, 2);
  const edges: number[] = [];
  for (let i = 0; i < ne * 2; i++) edges.push(r.uv(n - 1));
  const radii: number[] = [];
  if (r.byte()) for (let i = 0; i < n; i++) radii.push(r.uv() * g.q);
  const nb = r.count(100_000, 3);
  const bending: number[] = [];
  for (let i = 0; i < nb * 3; i++) bending.push(dequant(r.sv(), g, i % 3));
  const bendingParams: number[] = [];
  if (r.byte()) for (let i = 0; i < nb; i++) bendingParams.push(r.uv(1_000_000), r.f64());
  return { name, nodes, edges, radii, bending, bendingParams };
}
