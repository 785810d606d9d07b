// Validity report and Auto cage (issue 16, app part): every cage gets a report in the Cage panel;
// the beast's own cage is INVALID with 626 mesh vertices outside; Auto cage on a bare sample
// loads a cage with its report (VALID or INVALID, as it is); Cancel mid-way keeps the previous cage.
import { expect, test } from '@playwright/test';
import { cageVertices, dinopetForCageGen, openApp, pickSample } from './helpers';

test('the beast sample cage shows INVALID with 626 mesh vertices outside', async ({ page }) => {
  test.setTimeout(180_000);
  await openApp(page);
  await page.selectOption('#sample-select', 'beast');
  await expect(page.locator('#cage-info')).toContainText('beast_cage', { timeout: 60_000 });
  await expect(page.locator('#cv-status')).toHaveText(/^(VALID|INVALID)$/, { timeout: 120_000 });
  await expect(page.locator('#cv-status')).toHaveText('INVALID');
  await expect(page.locator('#cv-outside')).toHaveText('626');
  await expect(page.locator('#cage-validity')).toHaveAttribute('data-state', 'invalid');
  const facts = await page.locator('#cage-validity').innerText();
  console.log(`[validity] beast cage: ${facts.replace(/\s+/g, ' ')}`);
});

test('Auto cage loads a cage with its validity report; Cancel mid-way keeps the previous cage', async ({ page }) => {
  test.setTimeout(300_000);
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await page.locator('#cagegen-panel summary').click();
  await expect(page.locator('#btn-autocage')).toBeEnabled();
  const t0 = Date.now();
  await page.click('#btn-autocage');
  await expect(page.locator('#busy-text')).toContainText('Auto cage');
  await expect(page.locator('#cage-info')).toContainText('auto_cage', { timeout: 240_000 });
  const secs = (Date.now() - t0) / 1000;
  await expect(page.locator('#cagegen-auto')).toHaveText(/^(VALID|INVALID) \(/);
  await expect(page.locator('#cv-status')).toHaveText(/^(VALID|INVALID)$/, { timeout: 60_000 });
  // The panel's word and the Cage panel's independent report agree.
  const word = ((await page.locator('#cagegen-auto').textContent()) ?? '').split(' ')[0];
  await expect(page.locator('#cv-status')).toHaveText(word);
  const info = (await page.locator('#cage-info').textContent()) ?? '';
  console.log(`[auto-cage] dinopet: ${info}; ${await page.locator('#cagegen-auto').textContent()}; ` +
    `${secs.toFixed(1)} s; ${await page.locator('#cagegen-time').textContent()}; ` +
    `${(await page.locator('#cage-validity').innerText()).replace(/\s+/g, ' ')}`);
  await expect(page.locator('#cage-panel')).toHaveAttribute('data-bound', 'mvc', { timeout: 60_000 });

  // Cancel mid-way: the cage stays the one we have.
  await page.click('#btn-autocage');
  await expect(page.locator('#busy-text')).toContainText('Auto cage:', { timeout: 30_000 });
  await page.click('#btn-cancel');
  await page.waitForTimeout(1500);
  await expect(page.locator('#cage-info')).toHaveText(info);
  await expect(page.locator('#busy')).toBeHidden();
});

test('Cage generation offers Suggest without bending nodes; a generated cage is one undo step', async ({ page }) => {
  test.setTimeout(300_000);
  await dinopetForCageGen(page);
  await expect(page.locator('#btn-cagegen-suggest')).toBeHidden();
  await page.click('#btn-skel-clear');
  await expect(page.locator('#skel-bending')).toHaveText('0');
  await expect(page.locator('#btn-cagegen-suggest')).toBeVisible();
  await page.click('#btn-cagegen-suggest');
  await expect.poll(async () => Number(await page.locator('#skel-bending').textContent())).toBeGreaterThan(0);
  await expect(page.locator('#btn-cagegen-suggest')).toBeHidden();

  await page.fill('#cagegen-sides', '4');
  await page.click('#btn-cagegen');
  await expect(page.locator('#cage-info')).toContainText('base_complex', { timeout: 120_000 });
  const v4 = await cageVertices(page);
  await page.fill('#cagegen-sides', '6');
  await page.click('#btn-cagegen');
  await expect.poll(() => cageVertices(page), { timeout: 120_000 }).not.toBe(v4);
  const v6 = await cageVertices(page);
  expect(v6 * 4).toBe(v4 * 6);
  // Undo (no pose edit to undo): the n = 4 cage is back, with its own validity report.
  await page.click('#mode-camera');
  await page.click('#btn-undo');
  await expect.poll(() => cageVertices(page), { timeout: 60_000 }).toBe(v4);
  await expect(page.locator('#cv-status')).toHaveText(/^(VALID|INVALID)$/, { timeout: 60_000 });
  console.log(`[cage-gen undo] ${v6} → undo → ${v4} vertices`);
});
