// The bytes of a share link: the varint writer and reader, CRC-32, base64url, and inflating
// with a cap (a deflate bomb stops at MAX_BODY). Every error is a ShareLinkError with a message
// for the user. Pure: no DOM. share.ts builds the link format on these.

import { Inflate } from 'fflate';
import { concatBytes, feedInSteps } from './bytes';

/** Decompressed bodies larger than this are refused (zip-bomb guard). */
export const MAX_BODY = 16 << 20;

export class ShareLinkError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'ShareLinkError';
  }
}

export class Writer {
  private buf = new Uint8Array(1024);
  len = 0;
  private ensure(n: number) {
    if (this.len + n <= this.buf.length) return;
    const b = new Uint8Array(Math.max(this.buf.length * 2, this.len + n));
    b.set(this.buf.subarray(0, this.len));
    this.buf = b;
  }
  byte(b: number) {
    this.ensure(1);
    this.buf[this.len++] = b;
  }
  uv(v: number) {
    // Unsigned LEB128 for integers up to 2^53.
    if (!Number.isInteger(v) || v < 0) throw new Error(`cannot encode ${v}`);
    while (v >= 0x80) {
      this.byte((v % 0x80) | 0x80);
      v = Math.floor(v / 0x80);
    }
    this.byte(v);
  }
  sv(v: number) {
    this.uv(v < 0 ? -2 * v - 1 : 2 * v);
  }
  f64(v: number) {
    this.ensure(8);
    new DataView(this.buf.buffer).setFloat64(this.len, v, true);
    this.len += 8;
  }
  str(s: string) {
    const b = new TextEncoder().encode(s);
    this.uv(b.length);
    this.bytes(b);
  }
  bytes(b: Uint8Array) {
    this.ensure(b.length);
    this.buf.set(b, this.len);
    this.len += b.length;
  }
  out(): Uint8Array {
    return this.buf.slice(0, this.len);
  }
}

export class Reader {
  pos = 0;
  constructor(private buf: Uint8Array) {}
  private need(n: number) {
    if (this.pos + n > this.buf.length) throw new ShareLinkError('The link is truncated (its data ends too early).');
  }
  byte(): number {
    this.need(1);
    return this.buf[this.pos++];
  }
  uv(max = Number.MAX_SAFE_INTEGER): number {
    let v = 0;
    let m = 1;
    for (let i = 0; i < 8; i++) {
      const b = this.byte();
      v += (b & 0x7f) * m;
      if (b < 0x80) {
        if (v > max) throw new ShareLinkError(`The link holds a count or value out of range (${v} > ${max}).`);
        return v;
      }
      m *= 0x80;
    }
    throw new ShareLinkError('The link holds a malformed number.');
  }
  sv(): number {
    const u = this.uv();
    return u % 2 ? -(u + 1) / 2 : u / 2;
  }
  f64(): number {
    this.need(8);
    const v = new DataView(this.buf.buffer, this.buf.byteOffset).getFloat64(this.pos, true);
    this.pos += 8;
    if (!Number.isFinite(v)) throw new ShareLinkError('The link holds a number that is not finite.');
    return v;
  }
  str(max: number): string {
    const n = this.uv(max * 4);
    this.need(n);
    const s = new TextDecoder('utf-8', { fatal: false }).decode(this.buf.subarray(this.pos, this.pos + n));
    this.pos += n;
    if (s.length > max) throw new ShareLinkError('The link holds a text that is too long.');
    return s;
  }
  bytes(n: number): Uint8Array {
    this.need(n);
    const b = this.buf.subarray(this.pos, this.pos + n);
    this.pos += n;
    return b;
  }
  done(): boolean {
    return this.pos === this.buf.length;
  }
  /** A count (≤ max) of items that each take at least `bytesPerItem` bytes: refused when the rest
   * of the link cannot hold them, so no count allocates or loops beyond the link's own size. */
  count(max: number, bytesPerItem: number): number {
    const n = this.uv(max);
    if (n * bytesPerItem > this.buf.length - this.pos) throw new ShareLinkError('The link is truncated (it announces more data than it holds).');
    return n;
  }
}

let crcTable: Uint32Array | null = null;
export function crc32(b: Uint8Array): number {
  if (!crcTable) {
    crcTable = new Uint32Array(256);
    for (let i = 0; i < 256; i++) {
      let c = i;
      for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
      crcTable[i] = c >>> 0;
    }
  }
  let c = 0xffffffff;
  for (let i = 0; i < b.length; i++) c = crcTable[(c ^ b[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

export function toBase64Url(b: Uint8Array): string {
  let s = '';
  for (let i = 0; i < b.length; i += 0x8000) s += String.fromCharCode(...b.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}
export function fromBase64Url(s: string): Uint8Array {
  if (!/^[A-Za-z0-9_-]*$/.test(s)) throw new ShareLinkError('The link has characters that do not belong to a CageLab link (was it changed?).');
  const pad = s.length % 4 === 2 ? '==' : s.length % 4 === 3 ? '=' : s.length % 4 === 1 ? null : '';
  if (pad === null) throw new ShareLinkError('The link is truncated.');
  // Native where there is one (one pass, no intermediate strings): the link may be a MB long.
  const native = (Uint8Array as unknown as { fromBase64?: (s: string, o: object) => Uint8Array }).fromBase64;
  if (native) return native.call(Uint8Array, s, { alphabet: 'base64url' });
  const bin = atob(s.replace(/-/g, '+').replace(/_/g, '/') + pad);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
  return out;
}

/** Input bytes fed to the inflater per step: deflate expands at most ~1032×, so one step makes
 * at most ~4 MB and the cap is checked before the next one. */
const INFLATE_STEP = 4096;

/** Inflate `data`, stopping as soon as the output passes `cap` bytes (a deflate bomb is cut off
 * after at most cap + one step's output, never inflated whole). `stats.consumed` reports how many
 * input bytes were fed. Throws ShareLinkError. */
export function inflateCapped(data: Uint8Array, cap = MAX_BODY, stats: { consumed: number } = { consumed: 0 }): Uint8Array {
  const chunks: Uint8Array[] = [];
  let total = 0;
  let ended = false;
  const inf = new Inflate((chunk, final) => {
    total += chunk.length;
    if (total > cap) throw new ShareLinkError(`The link unpacks to more than ${cap >> 20} MB; refused.`);
    chunks.push(chunk);
    if (final) ended = true;
  });
  try {
    feedInSteps(data, INFLATE_STEP, (c, final) => inf.push(c, final), () => ended, (n) => (stats.consumed = n));
  } catch (e) {
    if (e instanceof ShareLinkError) throw e;
    throw new ShareLinkError('The link is damaged or truncated (its data does not unpack).');
  }
  if (!ended) throw new ShareLinkError('The link is damaged or truncated (its data does not unpack).');
  return concatBytes(chunks, total);
}

/** inflateCapped on the browser's DecompressionStream ('deflate-raw'), falling back to fflate
 * where there is none. The input goes in INFLATE_STEP bytes at a time, the next step only once the
 * stream has taken the last one, and the output is read (and counted) meanwhile, so a bomb stops at
 * the cap plus at most two steps' output, whatever the stream buffers. `stats.consumed` reports how
 * many input bytes went in. Throws ShareLinkError. */
export async function inflateCappedNative(data: Uint8Array, cap = MAX_BODY, stats = { consumed: 0 }): Promise<Uint8Array> {
  if (typeof DecompressionStream === 'undefined') return inflateCapped(data, cap, stats);
  const ds = new DecompressionStream('deflate-raw');
  const writer = ds.writable.getWriter();
  const reader = ds.readable.getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  let read = reader.read();
  let ended = false;
  /** Read until `until` settles (or the stream ends); the cap is checked on every chunk. */
  const drain = async (until: Promise<unknown>) => {
    const settled = until.then(() => null);
    while (!ended) {
      const r = await Promise.race([read, settled]);
      if (r === null) return;
      if (r.done) {
        ended = true;
        return;
      }
      total += r.value.length;
      if (total > cap) throw new ShareLinkError(`The link unpacks to more than ${cap >> 20} MB; refused.`);
      chunks.push(r.value);
      read = reader.read();
    }
  };
  try {
    for (let o = 0; o < data.length && !ended; o += INFLATE_STEP) {
      stats.consumed = Math.min(o + INFLATE_STEP, data.length);
      await drain(writer.write(data.subarray(o, o + INFLATE_STEP) as Uint8Array<ArrayBuffer>));
    }
    await drain(writer.close());
    await drain(new Promise(() => {}));
  } catch (e) {
    void read.catch(() => {});
    void reader.cancel().catch(() => {});
    if (e instanceof ShareLinkError) throw e;
    throw new ShareLinkError('The link is damaged or truncated (its data does not unpack).');
  }
  return concatBytes(chunks, total);
}
