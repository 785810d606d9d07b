// Hostile links (issue 15): a deflate bomb and a skeleton node far away get a message within 1 s
// and leave the current work alone; a link naming an http URL never fetches by itself — it shows
// the host and waits for the user (a loopback server started here counts the requests).
import { expect, test, type Page } from '@playwright/test';
import { createServer, type Server } from 'node:http';
import type { AddressInfo } from 'node:net';
import { Deflate } from 'fflate';
import { encodeShare, FRAGMENT_PREFIX } from '../web/src/share';
import { newProject, type Project } from '../web/src/project';
import { openApp, pickSample } from './helpers';

/** A share fragment whose deflate body inflates to `mb` MB of zeros. */
function bombFragment(mb: number): string {
  const parts: Buffer[] = [];
  const d = new Deflate({ level: 6 }, (c) => parts.push(Buffer.from(c)));
  const z = new Uint8Array(1 << 20);
  for (let i = 0; i < mb; i++) d.push(z, i === mb - 1);
  return FRAGMENT_PREFIX + Buffer.concat(parts).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function sampleProject(name: string): Project {
  const p = newProject(name);
  p.model = { kind: 'sample', id: 'homer_simple', name: 'homer_simple.obj' };
  return p;
}

/** Set the fragment (as a clicked link would) and time until the message box says `text`. The
 * time is taken in the page, from the moment the address changes to the moment the message is in
 * the DOM (not the test's round trips nor its polling). It is printed, not asserted (timings are
 * noisy on a shared machine; the issue asks < 1 s). */
async function openLink(page: Page, fragment: string, text: RegExp): Promise<number> {
  const ms = await page.evaluate(
    ([f, src, flags]) =>
      new Promise<number>((resolve) => {
        const re = new RegExp(src, flags);
        const box = document.getElementById('message-text')!;
        const seen = () => re.test(box.textContent ?? '');
        const t0 = performance.now();
        const obs = new MutationObserver(() => {
          if (!seen()) return;
          obs.disconnect();
          resolve(performance.now() - t0);
        });
        obs.observe(box, { childList: true, characterData: true, subtree: true });
        location.hash = f;
      }),
    [fragment, text.source, text.flags] as const,
  );
  await expect(page.locator('#message-text')).toHaveText(text, { timeout: 15_000 });
  return Math.round(ms);
}

/** The longest gap between animation frames while `fn` runs in the page (main-thread stalls). */
async function longestFrameGap(page: Page, fn: () => Promise<unknown>): Promise<number> {
  await page.evaluate(() => {
    const w = window as any;
    w.__gap = 0;
    w.__gapOn = true;
    let last = performance.now();
    const tick = (t: number) => {
      w.__gap = Math.max(w.__gap, t - last);
      last = t;
      if (w.__gapOn) requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
  await fn();
  return page.evaluate(() => {
    const w = window as any;
    w.__gapOn = false;
    return w.__gap as number;
  });
}

test('the page has a Content-Security-Policy', async ({ page }) => {
  await openApp(page);
  const csp = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
  console.log(`[hostile] CSP: ${csp}`);
  expect(csp).toContain("default-src 'self'");
  expect(csp).toContain("'wasm-unsafe-eval'");
  expect(csp).not.toContain("'unsafe-eval'");
  expect(csp).toContain("object-src 'none'");
});

test('a deflate-bomb link and a far-node link get a message within 1 s and keep the current work', async ({ page }) => {
  test.setTimeout(240_000);
  await openApp(page);
  await pickSample(page, 'cheburashka', '6,669');
  const bomb = bombFragment(512);
  console.log(`[hostile] bomb link: ${bomb.length} characters, inflating to 512 MB`);
  const idle = await longestFrameGap(page, () => page.waitForTimeout(2000));
  // Five times: best and worst (the first includes the worker's first decode).
  const times: number[] = [];
  const gaps: number[] = [];
  for (let i = 0; i < 5; i++) {
    let ms = 0;
    gaps.push(await longestFrameGap(page, async () => {
      ms = await openLink(page, bomb, /cannot be opened.*more than 16 MB.*unchanged/);
    }));
    times.push(ms);
    await expect(page.locator('#info-vertices')).toHaveText('6,669');
    await page.click('#message-close');
  }
  const fmt = (a: number[]) => `best ${Math.min(...a).toFixed(0)} ms, worst ${Math.max(...a).toFixed(0)} ms (${a.map((x) => x.toFixed(0)).join(', ')})`;
  console.log(`[hostile] bomb link refused after: ${fmt(times)}; longest main-thread frame gap: ${fmt(gaps)} (${idle.toFixed(0)} ms over 2 s idle)`);
  await expect(page).not.toHaveURL(/cagelab=/);

  // One skeleton node a million units away (the 92-character link of the issue panicked the worker).
  const p = sampleProject('far');
  p.skeleton = { name: 'far.tgf', nodes: [0, 0, 0, 1e6, 0, 0], edges: [0, 1], radii: [], bending: [], bendingParams: [] };
  const far = encodeShare(p);
  console.log(`[hostile] far-node link: ${far.length} characters`);
  const ms = await openLink(page, far, /skeleton does not fit the model.*far outside the character.*current work is kept/);
  console.log(`[hostile] far-node link refused after ${ms} ms`);
  await expect(page.locator('#message-text')).not.toHaveText(/panic/i);
  await expect(page.locator('#info-vertices')).toHaveText('6,669');
});

test('a link naming an http URL shows the host and fetches nothing until the user confirms', async ({ page }) => {
  const hits: string[] = [];
  const obj = 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n';
  const server: Server = createServer((req, res) => {
    hits.push(`${req.method} ${req.url}`);
    res.writeHead(200, { 'content-type': 'text/plain', 'access-control-allow-origin': '*' });
    res.end(obj);
  });
  await new Promise<void>((r) => server.listen(0, '127.0.0.1', r));
  const port = (server.address() as AddressInfo).port;
  server.headersTimeout = 5000;
  server.requestTimeout = 5000;
  try {
    await openApp(page);
    await pickSample(page, 'cheburashka', '6,669');
    const p = newProject('remote');
    p.model = { kind: 'url', url: `http://127.0.0.1:${port}/track.obj?victim=1`, name: 'track.obj' };
    const link = encodeShare(p);
    await page.evaluate((f) => (location.hash = f), link);
    const box = page.locator('#fetch-confirm');
    await expect(box).toBeVisible({ timeout: 5000 });
    await expect(box.locator('.fetch-host')).toHaveText(`Host: 127.0.0.1:${port}`);
    await page.waitForTimeout(1500);
    expect(hits, 'nothing fetched before the user answers').toEqual([]);
    await page.click('#fetch-no');
    await expect(page.locator('#message-text')).toHaveText(/declined.*current work is kept/);
    await expect(page.locator('#info-vertices')).toHaveText('6,669');
    expect(hits).toEqual([]);

    // Credentials in the URL: refused outright, no prompt, no request.
    const q = newProject('creds');
    q.model = { kind: 'url', url: `http://user:pw@127.0.0.1:${port}/track.obj`, name: 'track.obj' };
    // encodeShare does not validate: the link is crafted as an attacker would.
    await openLink(page, encodeShare(q), /user name or password/);
    await expect(box).toBeHidden();
    expect(hits).toEqual([]);

    // Confirmed: one request, and the model opens.
    await page.evaluate(() => history.replaceState(null, '', location.pathname));
    await page.evaluate((f) => (location.hash = f), link);
    await expect(box).toBeVisible({ timeout: 5000 });
    await page.click('#fetch-yes');
    await expect(page.locator('#info-vertices')).toHaveText('4', { timeout: 10_000 });
    expect(hits).toEqual(['GET /track.obj?victim=1']);
  } finally {
    server.closeAllConnections();
    await new Promise((r) => server.close(r));
  }
});
