// Browser *Auto cage* times (issue 16's goal: ≤ 2 s end to end for 20k–50k faces): each mesh is
// dropped on the page, then Auto cage runs from the bare mesh until the cage is loaded and bound.
// Prints the page-side total (pipeline, loading the cage, its MVC bind), the worker's pipeline
// stages, the path and the verdict, with the machine's load; asserts only that a cage came back
// with a verdict. AUTO_MODELS=animal,cat,… picks the shared meshes (default: dinopet, animal —
// the directly VALID one with 20k–50k faces — and lion).
//   bash scripts/e2e.sh e2e/bench-autocage.spec.ts --project=webgl2 --reporter=list
import { expect, test } from '@playwright/test';
import { loadavg } from 'node:os';
import { dismiss, dropFile, openApp, sharedMesh } from './helpers';

const MODELS = (process.env.AUTO_MODELS ?? 'dinopet,animal,lion').split(',');

test('bench: Auto cage from a bare mesh in the browser, per model', async ({ page }, info) => {
  test.skip(info.project.name !== 'webgl2', 'CPU work: once is enough');
  test.setTimeout(120_000 * MODELS.length);
  await openApp(page);
  for (const name of MODELS) {
    const load0 = loadavg()[0];
    await dropFile(page, `${name}.obj`, sharedMesh(`${name}.obj`));
    await page.waitForFunction((n) => (window as any).__cagelab.state.model?.name === n, `${name}.obj`, { timeout: 60_000 });
    await dismiss(page);
    // A new mesh has no generation report yet (the last mesh's figures are not shown as its own).
    await expect(page.locator('#cagegen-auto')).toHaveText('—');
    await expect(page.locator('#cagegen-time')).toHaveText('—');
    if (!(await page.locator('#cagegen-panel').evaluate((d) => (d as HTMLDetailsElement).open))) await page.locator('#cagegen-panel summary').click();
    await expect(page.locator('#btn-autocage')).toBeEnabled();
    // The bind workers warm up after a load; let them finish as a user looking at the model would.
    await page.waitForTimeout(1500);
    await page.click('#btn-autocage');
    await expect(page.locator('#cage-info')).toContainText(`${name}_auto_cage`, { timeout: 110_000 });
    await expect(page.locator('#cagegen-auto')).toHaveText(/^(VALID|INVALID) \(/);
    console.log(
      `[bench-autocage] ${name}: ${await page.locator('#cagegen-auto').textContent()}; ${await page.locator('#cagegen-time').textContent()}; ` +
        `${await page.locator('#cage-info').textContent()}; load ${load0.toFixed(2)}`,
    );
  }
});
