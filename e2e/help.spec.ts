// The keyboard-and-mouse help overlay: `?` opens it, it lists every key the app answers to (from the
// action table), and Esc closes it before Esc changes the tool.
import { expect, test } from '@playwright/test';
import { openApp } from './helpers';

test('? opens the help with every keyed action per tool; Esc closes it', async ({ page }) => {
  await openApp(page);
  const help = page.locator('#help');
  await expect(help).toBeHidden();
  await page.locator('#canvas').focus();
  await page.keyboard.press('Shift+?');
  await expect(help).toBeVisible();
  // One row per action with keys, each showing all its keys, as the app's own table says.
  const table = await page.evaluate(() =>
    ((window as any).__cagelab.actions.list as { label: string; keys?: unknown[] }[])
      .filter((a) => a.keys?.length)
      .map((a) => ({ label: a.label, keys: a.keys!.length })),
  );
  expect(table.length).toBeGreaterThan(15);
  await expect(help.locator('tr[data-keys]')).toHaveCount(table.length);
  for (const a of table) {
    const row = help.locator('tr[data-keys]', { has: page.getByText(a.label, { exact: true }) });
    await expect(row.locator('kbd')).toHaveCount(a.keys);
  }
  for (const tool of ['Every tool', 'Camera', 'Select / Deselect', 'Deform', 'Skeleton', 'Animator']) {
    await expect(help.locator(`section[data-tool="${tool}"] h3`)).toHaveText(tool);
  }
  await expect(help.locator('section[data-tool="Every tool"]')).toContainText('Ctrl+Shift+Z');
  await expect(help.locator('section[data-tool="Deform"] tr.pointer').first()).toContainText('Left drag');

  // Esc closes the help and leaves the tool alone; the next Esc goes back to the camera.
  await page.keyboard.press('d');
  await expect(help).toBeVisible();
  await expect(page.locator('#mode-deform')).toHaveClass(/on/);
  await page.keyboard.press('Escape');
  await expect(help).toBeHidden();
  await expect(page.locator('#mode-deform')).toHaveClass(/on/);
  await page.keyboard.press('Escape');
  await expect(page.locator('#mode-camera')).toHaveClass(/on/);
  // The close button and a click beside the box close it too.
  await page.keyboard.press('Shift+?');
  await page.click('#help-close');
  await expect(help).toBeHidden();
  await page.keyboard.press('Shift+?');
  await page.mouse.click(5, 5);
  await expect(help).toBeHidden();
});
