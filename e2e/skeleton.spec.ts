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

/** Dinopet's extremities, found on its mesh alone (y up, snout toward +z): the vertex farthest
 * along each direction — two feet (down, either side), two hands (forward, either side), the
 * head (snout: up and forward) and the tail (back) — and the mesh's bbox diagonal. */
function dinopetExtremities(): { ext: { name: string; at: number[] }[]; diag: number } {
  const v = readFileSync(join(SHARED, 'meshes', 'dinopet.obj'), 'utf8')
    .split('\n')
    .filter((l) => l.startsWith('v '))
    .map((l) => l.split(/\s+/).slice(1, 4).map(Number));
  const dirs: [string, number[]][] = [
    ['left foot', [-0.3, -1, 0]],
    ['right foot', [0.3, -1, 0]],
    ['left hand', [-1, 0, 1]],
    ['right hand', [1, 0, 1]],
    ['head', [0, 1, 1]],
    ['tail', [0, 0, -1]],
  ];
  const dot = (p: number[], d: number[]) => p[0] * d[0] + p[1] * d[1] + p[2] * d[2];
  const ext = dirs.map(([name, d]) => ({ name, at: v.reduce((b, p) => (dot(p, d) > dot(b, d) ? p : b)) }));
  const span = [0, 1, 2].map((a) => Math.max(...v.map((p) => p[a])) - Math.min(...v.map((p) => p[a])));
  return { ext, diag: Math.hypot(...span) };
}

test("dinopet's automatic skeleton has a leaf at each limb, the head and the tail, and none elsewhere", async ({ page }) => {
  await openApp(page);
  await pickSample(page, 'dinopet', '4,500');
  await page.locator('#skeleton-panel summary').click();
  await page.click('#btn-auto-skeleton');
  await expect(page.locator('#skel-info')).toContainText(/automatic: [\d,]+ nodes, \d+ leaves/, { timeout: 60_000 });
  const s = await page.evaluate(() => {
    const p = (window as any).__cagelab.state.skeleton.parsed;
    return { nodes: Array.from(p.nodes as Float64Array), edges: Array.from(p.edges as Uint32Array) };
  });
  // leaves from the edges (not the skeleton's own valences)
  const deg = new Array(s.nodes.length / 3).fill(0);
  for (const e of s.edges) deg[e]++;
  const leaves = deg.flatMap((d, i) => (d === 1 ? [s.nodes.slice(3 * i, 3 * i + 3)] : []));
  // an extremity's region: within 0.12 of the diagonal of its farthest vertex (a foot is ~0.1 wide)
  const { ext, diag } = dinopetExtremities();
  const dist = (a: number[], b: number[]) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
  const near = ext.map((x) => leaves.filter((l) => dist(l, x.at) <= 0.12 * diag).length);
  const elsewhere = leaves.filter((l) => ext.every((x) => dist(l, x.at) > 0.12 * diag));
  console.log(`dinopet: ${leaves.length} leaves; per extremity ${ext.map((x, k) => `${x.name} ${near[k]}`).join(', ')}`);
  for (let k = 0; k < ext.length; k++) expect(near[k], `a leaf at the ${ext[k].name}`).toBeGreaterThanOrEqual(1);
  expect(elsewhere, 'leaves away from every limb, the head and the tail').toEqual([]);
});
