// Skeletons in the app (issue 6, first part): automatic skeleton and import, drawn through the skin.
import { expect, test } from '@playwright/test';
import { canvasImage, diffFraction, openApp, pickFile, pickSample, sharedMesh, SHARED } from './helpers';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

test('automatic skeleton of a sample is computed in the worker and drawn through the skin', async ({ page }) => {
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  const before = await canvasImage(page);
  await page.locator('#skeleton-panel summary').click();
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText(/automatic: [\d,]+ nodes, \d+ leaves/, { timeout: 60_000 });
  const leaves = Number((await page.locator('#skel-info').textContent())!.match(/(\d+) leaves/)![1]);
  // Dinopet: four legs, a head and a tail.
  expect(leaves).toBeGreaterThanOrEqual(6);
  const drawn = await canvasImage(page);
  expect(diffFraction(before, drawn)).toBeGreaterThan(0.002);
  await page.uncheck('#show-skeleton');
  expect(diffFraction(before, await canvasImage(page))).toBeLessThan(0.001);
});

test('a TGF rig loads for its mesh; a malformed skeleton file gives a message', async ({ page }) => {
  await openApp(page);
  await pickFile(page, 'arm.obj', sharedMesh('arm.obj'));
  await expect(page.locator('#info-vertices')).toHaveText('8,311');
  await page.locator('#skeleton-panel summary').click();
  await page.locator('#skeleton-input').setInputFiles({
    name: 'arm.tgf',
    mimeType: 'text/plain',
    buffer: readFileSync(join(SHARED, 'skeletons', 'arm.tgf')),
  });
  await expect(page.locator('#skel-info')).toContainText(/arm\.tgf: [\d,]+ nodes, 2 leaves, 0 branching/);
  await page.locator('#skeleton-input').setInputFiles({ name: 'bad.tgf', mimeType: 'text/plain', buffer: Buffer.from('1 0 0 0\n#\n1 5\n#\n') });
  await expect(page.locator('#message-text')).toContainText('bad.tgf');
  await expect(page.locator('#message-text')).toContainText(/out of range/);
  await expect(page.locator('#skel-info')).toContainText('arm.tgf');
});
