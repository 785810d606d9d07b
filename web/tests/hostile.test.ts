// Hostile links and project files (issue 15): a deflate bomb is cut off at the cap instead of
// inflated whole; project-file entries are checked against declared and real sizes while they
// stream and unknown entries are never inflated; model URLs with credentials are refused.
import { describe, expect, it, vi } from 'vitest';
import { Deflate, strToU8, zipSync } from 'fflate';
import { decodeShare, decodeShareNative, encodeShare, inflateCapped, inflateCappedNative, FRAGMENT_PREFIX, MAX_BODY, ShareLinkError } from '../src/share';
import { readProjectFile, writeProjectFile, type ReadStats } from '../src/project-file';
import { checkModelUrl } from '../src/remote-model';
import { newProject } from '../src/project';

// Building the bombs (tens of MB of zeros to deflate) takes seconds on a loaded machine.
vi.setConfig({ testTimeout: 60_000 });

/** Deflate `mb` MB of zeros (raw deflate, as share links use). */
function zeros(mb: number): Uint8Array {
  const parts: Uint8Array[] = [];
  const d = new Deflate({ level: 6 }, (c) => parts.push(c));
  const z = new Uint8Array(1 << 20);
  for (let i = 0; i < mb; i++) d.push(z, i === mb - 1);
  const out = new Uint8Array(parts.reduce((n, p) => n + p.length, 0));
  let o = 0;
  for (const p of parts) out.set(p, o), (o += p.length);
  return out;
}

function b64url(b: Uint8Array): string {
  return Buffer.from(b).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

describe('share link deflate bomb', () => {
  const bomb = zeros(64); // 64 KB that inflate to 64 MB, 4× the cap
  it('stops inflating at the cap', () => {
    const stats = { consumed: 0 };
    const t0 = performance.now();
    expect(() => inflateCapped(bomb, MAX_BODY, stats)).toThrow(/more than 16 MB/);
    const ms = performance.now() - t0;
    // Before: the whole input was inflated (64 MB) and only then measured.
    expect(stats.consumed).toBeGreaterThan(0);
    expect(stats.consumed).toBeLessThan(bomb.length / 2);
    console.log(`bomb of ${bomb.length} bytes → 64 MB: refused after ${stats.consumed} input bytes, ${ms.toFixed(0)} ms`);
  });
  it('is refused as a link with a message', () => {
    const frag = FRAGMENT_PREFIX + b64url(bomb);
    expect(() => decodeShare(frag)).toThrow(ShareLinkError);
    expect(() => decodeShare(frag)).toThrow(/unpacks to more than/);
  });
  it('still opens links right under the cap and ordinary ones', () => {
    const p = newProject('plain');
    p.model = { kind: 'sample', id: 'beast', name: 'beast.obj' };
    expect(decodeShare(encodeShare(p)).name).toBe('plain');
    const out = inflateCapped(zeros(16).subarray(0), MAX_BODY);
    expect(out.length).toBe(16 << 20);
  });
  it('the native inflater (DecompressionStream) stops at the cap too, and unpacks what fflate unpacks', async () => {
    expect(typeof DecompressionStream).toBe('function');
    const big = zeros(128); // 8× the cap
    const stats = { consumed: 0 };
    const t0 = performance.now();
    await expect(inflateCappedNative(big, MAX_BODY, stats)).rejects.toThrow(/more than 16 MB/);
    const ms = performance.now() - t0;
    // Input is fed a step at a time while the output is counted: not all at once.
    expect(stats.consumed).toBeGreaterThan(0);
    expect(stats.consumed).toBeLessThan(big.length / 2);
    console.log(`native: bomb of ${big.length} bytes → 128 MB refused after ${stats.consumed} input bytes, ${ms.toFixed(0)} ms`);
    expect((await inflateCappedNative(zeros(16), MAX_BODY)).length).toBe(16 << 20);
    const frag = FRAGMENT_PREFIX + b64url(bomb);
    await expect(decodeShareNative(frag)).rejects.toThrow(ShareLinkError);
    const p = newProject('plain');
    p.model = { kind: 'sample', id: 'beast', name: 'beast.obj' };
    p.camera = 'cagelab-camera 1 0 0 0 3 30 10 45 1';
    p.skeleton = { name: 's', nodes: [0, 0, 0, 1, 2, 3], edges: [0, 1], radii: [], bending: [], bendingParams: [] };
    const f = encodeShare(p);
    const a = decodeShare(f);
    const b = await decodeShareNative(f);
    expect({ ...b, id: a.id, created: a.created, modified: a.modified }).toEqual(a);
    // Damaged data: the same kind of refusal from both inflaters.
    for (const bad of [f.slice(0, f.length - 5), f.slice(0, FRAGMENT_PREFIX.length + 3), f.slice(0, -1) + '*', FRAGMENT_PREFIX + 'A'.repeat(2 << 20)]) {
      const e1 = (() => {
        try {
          decodeShare(bad);
        } catch (e) {
          return e;
        }
      })();
      const e2 = await decodeShareNative(bad).catch((e) => e);
      expect(e1).toBeInstanceOf(ShareLinkError);
      expect(e2).toBeInstanceOf(ShareLinkError);
    }
  });
  it('refuses model URLs with credentials, in links and before any fetch', () => {
    const p = newProject('creds');
    p.model = { kind: 'url', url: 'http://user:pw@127.0.0.1:8766/track.obj', name: 'track.obj' };
    expect(() => decodeShare(encodeShare(p))).toThrow(/user name or password/);
    expect(() => checkModelUrl('http://a:b@example.com/x.obj')).toThrow(/user name or password/);
    expect(() => checkModelUrl('file:///etc/passwd')).toThrow(/http/);
    expect(checkModelUrl('http://169.254.169.254/latest').host).toBe('169.254.169.254');
  });
});

/** Set the declared uncompressed size of every entry named `name` (local and central headers). */
function declare(zip: Uint8Array, name: string, size: number): Uint8Array {
  const z = zip.slice();
  const dv = new DataView(z.buffer);
  const n = strToU8(name);
  const named = (at: number) => n.every((b, i) => z[at + i] === b);
  for (let i = 0; i + 46 < z.length; i++) {
    const sig = dv.getUint32(i, true);
    if (sig === 0x04034b50 && dv.getUint16(i + 26, true) === n.length && named(i + 30)) dv.setUint32(i + 22, size, true);
    if (sig === 0x02014b50 && dv.getUint16(i + 28, true) === n.length && named(i + 46)) dv.setUint32(i + 24, size, true);
  }
  return z;
}

describe('project file bombs', () => {
  const p = newProject('bomb');
  p.model = { kind: 'local', name: 'm.obj', size: 5, hash: 'ab'.repeat(32) };
  const json = strToU8(JSON.stringify({ format: 'cagelab-web-project', ...p }));
  const MB = 1 << 20;
  const big = new Uint8Array(8 * MB); // deflates to ~8 KB

  it('skips unknown entries without inflating them', () => {
    const zip = zipSync({ 'project.json': json, 'junk/a.bin': big, 'junk/b.bin': big, 'model/m.obj': strToU8('v 0 0 0\n') });
    const stats: ReadStats = { fed: 0, inflated: 0, skipped: [] };
    const f = readProjectFile(zip, {}, stats);
    expect(f.model!.name).toBe('m.obj');
    expect(stats.skipped).toEqual(['junk/a.bin', 'junk/b.bin']);
    expect(stats.inflated).toBeLessThan(MB); // before: all 16 MB of junk was inflated
  });
  it('refuses a model whose declared size passes the limit before inflating it', () => {
    const zip = declare(zipSync({ 'project.json': json, 'model/m.obj': big }), 'model/m.obj', 1 << 30);
    const stats: ReadStats = { fed: 0, inflated: 0, skipped: [] };
    expect(() => readProjectFile(zip, { maxModel: 4 * MB }, stats)).toThrow(/would unpack to 1074 MB/);
    expect(stats.inflated).toBeLessThan(MB);
  });
  it('stops a model that inflates past its declared size or the limit', () => {
    // 64 MB of zeros declared as 1000 bytes: cut off one unzip step (≤ 16 KB in, ≤ ~16 MB out) past it.
    const forged = declare(zipSync({ 'project.json': json, 'model/m.obj': new Uint8Array(64 * MB) }), 'model/m.obj', 1000);
    const s1: ReadStats = { fed: 0, inflated: 0, skipped: [] };
    expect(() => readProjectFile(forged, {}, s1)).toThrow(/its zip header declares/);
    expect(s1.inflated).toBeLessThan(20 * MB); // before: all 64 MB
    expect(s1.fed).toBeLessThan(forged.length / 2);
    expect(() => readProjectFile(writeProjectFile(p, { name: 'm.obj', bytes: big }), { maxModel: 4 * MB })).toThrow(/would unpack to 8 MB, more than the 4 MB allowed/);
  });
});

import { createServer } from 'node:http';
import type { AddressInfo } from 'node:net';
import { fetchCapped } from '../src/remote-model';

describe('confirmed model download', () => {
  it('is streamed with a size cap, without redirects', async () => {
    let sent = 0;
    const server = createServer((req, res) => {
      if (req.url === '/redirect') {
        res.writeHead(302, { location: '/small' });
        return res.end();
      }
      if (req.url === '/declared') {
        res.writeHead(200, { 'content-length': String(10 << 20) });
        return res.end(); // the header alone must refuse it
      }
      if (req.url === '/endless') {
        // No length: 64 KB chunks until the client goes away.
        res.writeHead(200);
        const chunk = Buffer.alloc(64 << 10);
        const tick = () => {
          if (res.destroyed || sent > 64 << 20) return res.end();
          sent += chunk.length;
          res.write(chunk, tick);
        };
        return tick();
      }
      res.writeHead(200);
      res.end('v 0 0 0\n');
    });
    await new Promise<void>((r) => server.listen(0, '127.0.0.1', r));
    const base = `http://127.0.0.1:${(server.address() as AddressInfo).port}`;
    try {
      const ok = await fetchCapped(new URL(`${base}/small`), 1 << 20);
      expect(new TextDecoder().decode(ok)).toBe('v 0 0 0\n');
      await expect(fetchCapped(new URL(`${base}/declared`), 1 << 20)).rejects.toThrow(/larger than 1 MB/);
      await expect(fetchCapped(new URL(`${base}/endless`), 1 << 20)).rejects.toThrow(/larger than 1 MB/);
      expect(sent).toBeLessThan(16 << 20); // stopped soon after the cap, not at the server's 64 MB
      await expect(fetchCapped(new URL(`${base}/redirect`), 1 << 20)).rejects.toThrow(/redirects are not followed/);
    } finally {
      server.closeAllConnections();
      await new Promise((r) => server.close(r));
    }
  });
});
