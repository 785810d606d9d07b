// The bind runs on a pool of workers: Cancel stops every worker and the pool still binds afterwards.
import { expect, test } from '@playwright/test';
import { cancelGreenBind, openApp } from './helpers';

test('cancelling a pooled Green bind keeps MVC; binding again works', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgl2', 'CPU work: once is enough');
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  const size = await page.evaluate(() => (window as any).__cagelab.pool.size);
  expect(size).toBeGreaterThanOrEqual(1);
  expect(await page.evaluate(() => (window as any).__cagelab.pool.spawned)).toBe(size);
  const starts = await page.evaluate(() => (window as any).__cagelab.pool.starts);
  // Green on the beast takes a while: cancel it while it runs.
  await cancelGreenBind(page);
  // Every pool worker was terminated and replaced.
  expect(await page.evaluate(() => (window as any).__cagelab.pool.starts)).toBe(starts + size);
  await page.click('#btn-bind');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'green', { timeout: 90_000 });
  await expect(page.locator('#status-hint')).toContainText('Green coordinates bound');
});
