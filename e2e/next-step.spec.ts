// First visit: one line says what to do next, and follows the user (issue 17).
import { expect, test } from '@playwright/test';
import { openApp } from './helpers';

test('the first-visit hint follows drop → cage → bind → pose, and × hides it for good', async ({ page }) => {
  test.setTimeout(180_000);
  await openApp(page);
  const hint = page.locator('#next-step-text');
  await expect(hint).toContainText('drop a mesh');
  await page.selectOption('#sample-select', 'homer_simple');
  await expect(hint).toContainText('load a cage', { timeout: 60_000 });
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 90_000 });
  await expect(hint).toContainText('pose', { timeout: 30_000 });
  await page.evaluate(() => {
    const app = (window as any).__cagelab;
    const p = Float64Array.from(app.pose());
    p[0] += 0.05;
    app.setPose(p);
    app.app.store.touch('edits');
  });
  await expect(hint).toContainText('press I', { timeout: 30_000 });
  await page.click('#next-step-close');
  await expect(page.locator('#next-step')).toBeHidden();
  await page.reload();
  await expect(page.locator('body')).toHaveAttribute('data-restored', 'true', { timeout: 60_000 });
  await expect(page.locator('#next-step')).toBeHidden();
});
