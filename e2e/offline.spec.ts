// Offline (issue 17): after the first visit the service worker serves the app shell, the worker, the
// wasm module and the samples; with the network gone the app reloads, loads a sample, binds and poses.
// A new deployment shows an update notice and takes over on Reload.
import { expect, test, type Page } from '@playwright/test';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { canvasImage, diffFraction, openApp, ROOT, settle } from './helpers';

/** Wait until a service worker controls the page (first visit: installed, activated, claimed). */
async function controlled(page: Page): Promise<string[]> {
  return page.evaluate(async () => {
    const sw = navigator.serviceWorker;
    await sw.ready;
    if (!sw.controller) await new Promise((r) => sw.addEventListener('controllerchange', r, { once: true }));
    return caches.keys();
  });
}

test('offline after one visit: reload, load a sample, bind, pose', async ({ page, context }) => {
  await openApp(page);
  const names = await controlled(page);
  expect(names).toHaveLength(1);
  expect(names[0]).toMatch(/^cagelab-[0-9a-f]{16}$/);

  await context.setOffline(true);
  // The network is really gone: a file the cache does not hold fails.
  expect(await page.evaluate(() => fetch('no-such-file.txt').then(() => 'ok', () => 'failed'))).toBe('failed');
  await page.reload();
  await openApp(page);

  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#info-vertices')).toHaveText('28,388');
  await expect(page.locator('#cage-info')).toContainText('152 vertices');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await page.click('#message-close');
  await settle(page);
  const rest = await canvasImage(page);
  await page.locator('#canvas').focus();
  await page.keyboard.press('a');
  await page.locator('#nudge-y').fill('0.1');
  await page.click('#btn-nudge');
  const posed = await canvasImage(page);
  expect(diffFraction(rest, posed)).toBeGreaterThan(0.01);
  await expect(page.locator('#message')).toBeHidden();
});

test('a new version shows an update notice; Reload switches to it', async ({ page }) => {
  await openApp(page);
  const [first] = await controlled(page);
  await expect(page.locator('#update')).toBeHidden();
  // Deploy a new version: the served sw.js with another version stamp (same length, as the
  // preview server took the file sizes at start). Put back afterwards.
  const file = join(ROOT, process.env.E2E_DIST ?? 'dist', 'sw.js');
  const original = readFileSync(file, 'utf8');
  const version = first.slice('cagelab-'.length);
  const next = (version[0] === '0' ? '1' : '0') + version.slice(1);
  writeFileSync(file, original.replace(`const VERSION = "${version}"`, `const VERSION = "${next}"`));
  test.info().attach('versions', { body: `${version} -> ${next}` });
  try {
    await page.evaluate(() => navigator.serviceWorker.getRegistration().then((r) => r!.update()));
    await expect(page.locator('#update')).toBeVisible();
    await expect(page.locator('#update')).toContainText('new version');
    // Until the user agrees, the running version keeps its cache.
    expect(await page.evaluate(() => caches.keys())).toContain(first);
    await Promise.all([page.waitForEvent('framenavigated'), page.click('#btn-update')]);
    await openApp(page);
    await expect(page.locator('#update')).toBeHidden();
    await expect.poll(() => page.evaluate(() => caches.keys())).toEqual([`cagelab-${next}`]);
  } finally {
    writeFileSync(file, original);
  }
});
