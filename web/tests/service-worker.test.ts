import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { runInNewContext } from 'node:vm';
import { serviceWorkerSource, type BuiltFile } from '../sw/plugin';

const enc = (s: string) => new TextEncoder().encode(s);
const site = (): BuiltFile[] => [
  { path: 'index.html', bytes: enc('<html>') },
  { path: 'assets/index-abc.js', bytes: enc('js') },
  { path: 'assets/cagelab_web_bg-1.wasm', bytes: enc('\0asm') },
  { path: 'assets/index-abc.js.map', bytes: enc('{}') },
  { path: 'samples/beast.obj', bytes: enc('v 0 0 0') },
  { path: 'sw.js', bytes: enc('old worker') },
  { path: '.vite/manifest.json', bytes: enc('{}') },
];

describe('service worker file list and version', () => {
  it('lists every built file but itself, maps and dot files, sorted', () => {
    const { files } = serviceWorkerSource(site(), '');
    expect(files).toEqual(['assets/cagelab_web_bg-1.wasm', 'assets/index-abc.js', 'index.html', 'samples/beast.obj']);
  });
  it('the version depends on every content byte and path, not on listing order or skipped files', () => {
    const v = serviceWorkerSource(site(), '').version;
    expect(v).toMatch(/^[0-9a-f]{16}$/);
    expect(serviceWorkerSource(site().reverse(), '').version).toBe(v);
    const skippedChanged = site().map((f) => (f.path === 'sw.js' ? { ...f, bytes: enc('another') } : f));
    expect(serviceWorkerSource(skippedChanged, '').version).toBe(v);
    for (let i = 0; i < 5; i++) {
      if (site()[i].path.endsWith('.map')) continue;
      const changed = site();
      const b = new Uint8Array(changed[i].bytes);
      b[b.length - 1] ^= 1;
      changed[i] = { ...changed[i], bytes: b };
      expect(serviceWorkerSource(changed, '').version, changed[i].path).not.toBe(v);
      const renamed = site();
      renamed[i] = { ...renamed[i], path: renamed[i].path.replace(/\./, '2.') };
      expect(serviceWorkerSource(renamed, '').version, renamed[i].path).not.toBe(v);
    }
  });
});

/** Runs the real sw.js in a sandbox with an in-memory Cache Storage; returns its event handlers. */
function sandbox(scope: string, preset: Record<string, string[]> = {}) {
  const stores = new Map<string, Map<string, string>>(Object.entries(preset).map(([k, v]) => [k, new Map(v.map((u) => [u, u]))]));
  const handlers: Record<string, (e: any) => void> = {};
  const fetched: string[] = [];
  let claimed = false;
  let skipped = false;
  const cacheOf = (name: string) => {
    if (!stores.has(name)) stores.set(name, new Map());
    const m = stores.get(name)!;
    return {
      addAll: async (urls: string[]) => urls.forEach((u) => m.set(u, `cached ${u}`)),
      match: async (req: string | { url: string }, opt?: { ignoreSearch?: boolean; ignoreVary?: boolean }) => {
        // Precached responses carry `Vary: Origin`: only a match that ignores Vary finds them.
        if (!opt?.ignoreVary) return undefined;
        let u = typeof req === 'string' ? req : req.url;
        if (opt?.ignoreSearch) u = u.split('?')[0];
        return m.get(u);
      },
    };
  };
  const self = {
    registration: { scope },
    addEventListener: (t: string, f: (e: any) => void) => (handlers[t] = f),
    clients: { claim: async () => void (claimed = true) },
    skipWaiting: () => void (skipped = true),
  };
  const caches = {
    open: async (n: string) => cacheOf(n),
    keys: async () => [...stores.keys()],
    delete: async (n: string) => stores.delete(n),
  };
  const fetch = async (req: { url: string }) => (fetched.push(req.url), `network ${req.url}`);
  const { source } = serviceWorkerSource(site(), readFileSync('web/sw/sw.js', 'utf8'));
  runInNewContext(source, { self, caches, fetch, URL, Promise });
  /** Dispatch an event; resolves with what waitUntil / respondWith got (undefined: not handled). */
  const fire = async (type: string, extra: object = {}) => {
    let p: Promise<unknown> | undefined;
    handlers[type]({ ...extra, waitUntil: (x: Promise<unknown>) => (p = x), respondWith: (x: Promise<unknown>) => (p = x) });
    return p === undefined ? undefined : await p;
  };
  return { fire, stores, fetched, state: () => ({ claimed, skipped }) };
}

describe('service worker behaviour', () => {
  const scope = 'https://host.example/app/';
  const get = (url: string, mode = 'no-cors') => ({ request: { method: 'GET', url, mode } });

  it('install caches every listed file under the versioned name; activate drops older app caches only', async () => {
    const sw = sandbox(scope, { 'cagelab-old': ['x'], 'other-app': ['y'] });
    await sw.fire('install');
    const mine = [...sw.stores.keys()].find((k) => k.startsWith('cagelab-') && k !== 'cagelab-old')!;
    expect(mine).toMatch(/^cagelab-[0-9a-f]{16}$/);
    expect([...sw.stores.get(mine)!.keys()].sort()).toEqual(
      ['assets/cagelab_web_bg-1.wasm', 'assets/index-abc.js', 'index.html', 'samples/beast.obj'].map((f) => scope + f),
    );
    await sw.fire('activate');
    expect([...sw.stores.keys()].sort()).toEqual([mine, 'other-app'].sort());
    expect(sw.state().claimed).toBe(true);
  });

  it('serves the app page, assets and samples from the cache; the rest from the network', async () => {
    const sw = sandbox(scope);
    await sw.fire('install');
    expect(await sw.fire('fetch', get(scope, 'navigate'))).toBe(`cached ${scope}index.html`);
    expect(await sw.fire('fetch', get(`${scope}?x=1`, 'navigate'))).toBe(`cached ${scope}index.html`);
    expect(await sw.fire('fetch', get(`${scope}index.html`, 'navigate'))).toBe(`cached ${scope}index.html`);
    expect(await sw.fire('fetch', get(`${scope}samples/beast.obj`))).toBe(`cached ${scope}samples/beast.obj`);
    expect(await sw.fire('fetch', get(`${scope}assets/cagelab_web_bg-1.wasm`))).toBe(`cached ${scope}assets/cagelab_web_bg-1.wasm`);
    expect(sw.fetched).toEqual([]);
    expect(await sw.fire('fetch', get(`${scope}samples/unknown.obj`))).toBe(`network ${scope}samples/unknown.obj`);
    // Other origins, pages outside the scope and non-GET requests are left to the browser.
    expect(await sw.fire('fetch', get('https://models.example/a.obj'))).toBeUndefined();
    expect(await sw.fire('fetch', get('https://host.example/other/index.html', 'navigate'))).toBeUndefined();
    expect(await sw.fire('fetch', { request: { method: 'POST', url: `${scope}index.html`, mode: 'cors' } })).toBeUndefined();
  });

  it('takes over only when the page asks (the update notice)', async () => {
    const sw = sandbox(scope);
    await sw.fire('message', { data: 'hello' });
    expect(sw.state().skipped).toBe(false);
    await sw.fire('message', { data: 'skipWaiting' });
    expect(sw.state().skipped).toBe(true);
  });
});
