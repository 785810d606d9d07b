// The Skeleton panel: compute or load a skeleton, the Skeleton tool's buttons (suggest, clear,
// delete, sub-mode) and facts, and saving. The skeleton and its edits are app state
// (app/skeleton.ts); this panel shows store.skeleton and asks for edits. Its keys are actions
// (app/actions.ts).

import type { App } from '../app/context';
import { clearBending, deleteBranch, deleteSelected, itemText, mountSkeleton, setSub, showSkeleton, suggestFromPanel } from '../app/skeleton';
import { $, downloadText, hints, progress, showMessage, stem } from '../app/ui';
import { skelBendingText } from '../../pkg/cagelab_web.js';
import { errorMessage, formatCount, formatMs } from '../format';
import { CancelledError, type SkelSub } from '../protocol';

/** The Skeleton panel and tool. */
export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  // Without a 3D view (no WebGL) skeletons are still computed, loaded, edited from the panel and
  // saved; only the Skeleton tool's picking needs the view.
  mountSkeleton(app.viewport);
  $<HTMLSelectElement>('skel-submode').addEventListener('change', (e) => setSub((e.target as HTMLSelectElement).value as SkelSub));
  $('btn-skel-suggest').addEventListener('click', () => suggestFromPanel());
  $('btn-skel-clear').addEventListener('click', () => clearBending());
  $('btn-skel-delete').addEventListener('click', () => deleteSelected());
  $('btn-skel-delete-branch').addEventListener('click', () => deleteBranch());
  const base = () => stem(s.skeleton?.name ?? 'skeleton');
  $('btn-skel-save').addEventListener('click', async () => {
    const k = s.skeleton;
    if (!k) return;
    const format = $<HTMLSelectElement>('skel-format').value;
    try {
      const text = await app.worker.run('skeletonText', { nodes: k.parsed.nodes, edges: k.parsed.edges, format });
      downloadText(text, `${base()}.${format}`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving the skeleton failed: ${errorMessage(e)}`);
    }
  });
  $('btn-skel-save-bending').addEventListener('click', () => {
    const k = s.skeleton;
    if (k) downloadText(skelBendingText(k.parsed), `${base()}_bending.txt`);
  });
  $('btn-auto-skeleton').addEventListener('click', async () => {
    const model = s.model;
    if (!model) return;
    const t0 = performance.now();
    try {
      const parsed = await app.worker.run('autoSkeleton', {
        meshBytes: model.bytes.slice(0),
        meshName: model.name,
        resolution: Math.round(Number($<HTMLInputElement>('skel-res').value) || 96),
        prune: Number($<HTMLInputElement>('skel-prune').value) || 0,
      }, { onProgress: progress });
      showSkeleton('automatic', parsed);
      hints.set(`Skeleton computed in ${formatMs(performance.now() - t0)}.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Skeleton: ${errorMessage(e)}`);
    }
  });
  const input = $<HTMLInputElement>('skeleton-input');
  $('btn-load-skeleton').addEventListener('click', () => input.click());
  input.addEventListener('change', async () => {
    const f = input.files?.[0];
    input.value = '';
    const model = s.model;
    if (!f || !model) return;
    try {
      const parsed = await app.worker.run('parseSkeleton', {
        bytes: await f.arrayBuffer(),
        name: f.name,
        meshBytes: model.bytes.slice(0),
        meshName: model.name,
      });
      showSkeleton(f.name, parsed);
      hints.set(`Loaded the skeleton ${f.name}: ${formatCount(parsed.nodes.length / 3)} nodes, ${formatCount(parsed.bending.length / 3)} bending nodes suggested.`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)}${s.skeleton ? ' The previous skeleton is kept.' : ''}`);
    }
  });
  store.subscribe(['skeletonSub'], () => ($<HTMLSelectElement>('skel-submode').value = s.skeletonSub));
  store.subscribe(['model', 'skeleton', 'skeletonSelection'], () => {
    $<HTMLButtonElement>('btn-auto-skeleton').disabled = !s.model;
    $<HTMLButtonElement>('btn-load-skeleton').disabled = !s.model;
    const k = s.skeleton;
    const p = k?.parsed;
    $('skel-info').textContent = k && p
      ? `${k.name}: ${formatCount(p.nodes.length / 3)} nodes, ${p.leaves} leaves, ${p.branching} branching, ${p.bending.length / 3} bending`
      : '—';
    $('skel-bending').textContent = p ? String(p.bending.length / 3) : '—';
    $('skel-outside').textContent = p ? String(p.outside) : '—';
    $('skel-outside').classList.toggle('bad', !!p && p.outside > 0);
    $('skel-branches').textContent = p ? String(p.branches) : '—';
    const sel = p ? s.skeletonSelection : null;
    $('skel-selection').textContent = itemText(sel) || '—';
    for (const id of ['btn-skel-suggest', 'btn-skel-clear', 'btn-skel-save', 'btn-skel-save-bending']) $<HTMLButtonElement>(id).disabled = !p;
    $<HTMLButtonElement>('btn-skel-delete').disabled = !sel;
    $<HTMLButtonElement>('btn-skel-delete-branch').disabled = !(sel && sel.kind !== 'bending');
  });
}
