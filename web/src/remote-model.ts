// Models named by a URL (share links, projects). Opening a link never contacts a host by itself:
// the user sees the host and confirms first; URLs with credentials are refused; the download is
// streamed with the same size limit as a dropped file, and redirects are not followed (a
// confirmed host must not send the browser on to one the user did not see).

import { MAX_FILE_BYTES } from './format';
import { concatBytes } from './bytes';

/** The URL if it may be offered for download, else an Error saying why not. */
export function checkModelUrl(url: string): URL {
  let u: URL;
  try {
    u = new URL(url);
  } catch {
    throw new Error('the model URL is not a valid URL');
  }
  if (u.protocol !== 'https:' && u.protocol !== 'http:') throw new Error('the model URL must be http:// or https://');
  if (u.username || u.password) throw new Error('the model URL carries a user name or password, which is refused');
  return u;
}

/** Ask the user whether to download `u` (its host shown first and prominently). Resolves true on
 * Download, false on Cancel; nothing is fetched until then. `doc` is injectable for tests. */
export function askToFetch(u: URL, purpose: string, doc: Document = document): Promise<boolean> {
  return new Promise((resolve) => {
    doc.getElementById('fetch-confirm')?.remove();
    const box = doc.createElement('div');
    box.id = 'fetch-confirm';
    box.setAttribute('role', 'alertdialog');
    box.setAttribute('aria-label', 'Download the model?');
    const line = (text: string, cls?: string) => {
      const p = doc.createElement('p');
      p.textContent = text; // never HTML: the URL comes from the link
      if (cls) p.className = cls;
      box.append(p);
      return p;
    };
    line(`${purpose} uses a model on another site. Download it?`);
    const host = line(`Host: ${u.host}`, 'fetch-host');
    host.dataset.host = u.host;
    line(`File: ${u.pathname.slice(0, 200)}${u.search ? ' (with a query)' : ''}`);
    line(`Size: unknown until the download starts (at most ${Math.round(MAX_FILE_BYTES / 1e6)} MB is accepted).`);
    const yes = doc.createElement('button');
    yes.id = 'fetch-yes';
    yes.textContent = `Download from ${u.host}`;
    const no = doc.createElement('button');
    no.id = 'fetch-no';
    no.textContent = 'Cancel';
    const done = (ok: boolean) => {
      box.remove();
      resolve(ok);
    };
    yes.addEventListener('click', () => done(true));
    no.addEventListener('click', () => done(false));
    box.append(yes, no);
    doc.body.append(box);
    no.focus();
  });
}

/** Download `u` (already confirmed) without cookies, referrer or redirects, refusing it as soon
 * as its declared or real size passes `cap`. */
export async function fetchCapped(u: URL, cap = MAX_FILE_BYTES, onProgress?: (bytes: number, total: number | null) => void): Promise<ArrayBuffer> {
  const ctl = new AbortController();
  let r: Response;
  try {
    r = await fetch(u, { credentials: 'omit', referrerPolicy: 'no-referrer', redirect: 'error', cache: 'no-store', signal: ctl.signal });
  } catch (e) {
    throw new Error(`could not download from ${u.host} (${(e as Error).message}; redirects are not followed)`);
  }
  if (!r.ok) throw new Error(`could not download from ${u.host} (HTTP ${r.status})`);
  const declared = Number(r.headers.get('content-length') ?? NaN);
  const total = Number.isFinite(declared) ? declared : null;
  const tooBig = () => new Error(`the model at ${u.host} is larger than ${Math.round(cap / 1e6)} MB; refused`);
  if (total !== null && total > cap) {
    ctl.abort();
    throw tooBig();
  }
  if (!r.body) return new ArrayBuffer(0);
  const reader = r.body.getReader();
  const parts: Uint8Array[] = [];
  let size = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    size += value.length;
    if (size > cap) {
      ctl.abort();
      throw tooBig();
    }
    parts.push(value);
    onProgress?.(size, total);
  }
  const out = concatBytes(parts, size);
  return out.buffer.byteLength === size ? (out.buffer as ArrayBuffer) : out.slice().buffer;
}
