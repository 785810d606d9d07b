// A browser without WebGL (issue 17, item 13): the page says only what is missing (drawing and
// posing); meshes load, the worker computes a skeleton and a field, the skeleton is saved, and the
// project is stored (no false storage warning).
import { expect, test } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { sharedMesh } from './helpers';

test('without WebGL: honest warning, worker work runs, skeleton saved, storage works', async ({ playwright }, info) => {
  const browser = await playwright.chromium.launch({
    executablePath: '/usr/bin/chromium',
    // No SwiftShader and no 3D APIs: WebGL2 (and so wgpu) cannot start.
    args: ['--no-sandbox', '--no-first-run', '--disable-background-networking', '--disable-3d-apis', '--disable-gpu'],
  });
  try {
    const page = await browser.newPage({ baseURL: info.project.use.baseURL, viewport: { width: 1100, height: 720 } });
    const errors: string[] = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto('./');
    await expect(page.locator('body')).toHaveAttribute('data-ready', 'true', { timeout: 60_000 });
    await expect(page.locator('#status-backend')).toHaveText('no 3D view');
    await expect(page.locator('#message-text')).toContainText('3D view unavailable');
    await expect(page.locator('#message-text')).toContainText('skeletons and fields are computed');
    await page.click('#message-close');

    await page.locator('#file-input').setInputFiles({ name: 'dinopet.obj', mimeType: 'text/plain', buffer: sharedMesh('dinopet.obj') });
    await expect(page.locator('#info-vertices')).toHaveText('4,500');
    await page.locator('#skeleton-panel summary').click();
    await page.click('#btn-auto-skeleton');
    await expect(page.locator('#skel-info')).toContainText(/automatic: [\d,]+ nodes/, { timeout: 90_000 });
    const [dl] = await Promise.all([page.waitForEvent('download'), page.click('#btn-skel-save')]);
    expect(dl.suggestedFilename()).toBe('automatic.skel');
    const text = readFileSync((await dl.path())!, 'utf8');
    expect(text.split('\n').filter((l) => l.trim()).length).toBeGreaterThan(10);

    await page.locator('#field-panel summary').click();
    await page.click('#btn-field');
    await expect(page.locator('#field-info')).toContainText('computed', { timeout: 90_000 });
    await expect(page.locator('#field-info')).toContainText('no 3D view');

    // IndexedDB works here: the project is saved, and no message claims otherwise.
    expect(await page.evaluate(() => (window as any).__cagelab.saveNow())).toBe(true);
    await expect(page.locator('#storage-status')).toContainText('Saved in this browser');
    await expect(page.locator('#storage-status')).toHaveAttribute('data-failed', 'false');
    if (await page.locator('#message').isVisible()) await expect(page.locator('#message-text')).not.toContainText('cannot be saved');
    expect(errors).toEqual([]);
  } finally {
    await browser.close();
  }
});
