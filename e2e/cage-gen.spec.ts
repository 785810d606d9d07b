// Cage generation (issue 11, app part): automatic skeleton → Generate → the base complex is the
// cage, with n·(control nodes) vertices; another Sides value changes the count; Cancel keeps the
// previous cage.
import { expect, test } from '@playwright/test';
import { cageVertices, cancelAsSoonAsBusy, dinopetForCageGen } from './helpers';

test('Generate makes the base complex the cage; Sides changes its vertex count; Cancel keeps it', async ({ page }) => {
  await dinopetForCageGen(page);

  await page.fill('#cagegen-sides', '4');
  await page.click('#btn-cagegen');
  await expect(page.locator('#cage-info')).toContainText('base_complex', { timeout: 120_000 });
  await expect(page.locator('#cagegen-counts')).toContainText('vertices');
  const control4 = Number(await page.locator('#cagegen-control').textContent());
  const v4 = await cageVertices(page);
  console.log(`[cage-gen] n=4: ${control4} control nodes, ${v4} vertices; ${await page.locator('#cagegen-time').textContent()}`);
  expect(control4).toBeGreaterThan(5);
  expect(v4).toBe(4 * control4);

  // Cancel while Generate runs (pressed the moment the busy overlay shows, on a fresh worker with
  // no field cached): n = 4 is kept.
  await page.evaluate(() => (window as any).__cagelab.worker.reset());
  await page.fill('#cagegen-sides', '6');
  await cancelAsSoonAsBusy(page, { click: '#btn-cagegen' });
  await page.waitForTimeout(1500);
  expect(await cageVertices(page)).toBe(v4);
  await expect(page.locator('#cagegen-counts')).toContainText(`${v4} vertices`);

  await page.click('#btn-cagegen');
  await expect(page.locator('#cagegen-counts')).not.toContainText(`${v4} vertices`, { timeout: 120_000 });
  await expect.poll(() => cageVertices(page)).not.toBe(v4);
  const control6 = Number(await page.locator('#cagegen-control').textContent());
  const v6 = await cageVertices(page);
  console.log(`[cage-gen] n=6: ${control6} control nodes, ${v6} vertices; ${await page.locator('#cagegen-time').textContent()}`);
  expect(v6).toBe(6 * control6);
  expect(v6).not.toBe(v4);
});
