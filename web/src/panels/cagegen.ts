// The Cage generation panel (issue 11): the base complex of the thesis (§4.1.3–§4.1.4) from the
// current skeleton and its bending nodes — sections at the control nodes, tubes, branch joints,
// symmetry — computed in the worker and loaded as the cage (the usual cage rules apply: a new
// vertex count forks a keyed project, the cage is bound right away). Cancel (the busy overlay)
// keeps the previous cage: the cage is only replaced once the result is back. A generated cage is
// one undo step (Undo, once the pose has nothing left to undo, brings back the cage it replaced).

import type { App } from '../app/context';
import { loadCageBytes } from '../app/load';
import { $, progress, showMessage, stem } from '../app/ui';
import { errorMessage, formatMs } from '../format';
import { CancelledError, type ValidityReport } from '../protocol';

export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  const btn = $<HTMLButtonElement>('btn-cagegen');
  const auto = $<HTMLButtonElement>('btn-autocage');
  const suggest = $<HTMLButtonElement>('btn-cagegen-suggest');
  store.subscribe(['skeleton', 'model'], () => {
    btn.disabled = !s.model || !s.skeleton;
    auto.disabled = !s.model;
    // Without bending nodes only the leaves (and branch middles) get sections: offer the suggestion.
    suggest.hidden = !s.skeleton || s.skeleton.parsed.bending.length > 0 || !app.skeleton;
  });
  suggest.addEventListener('click', () => {
    const k = app.skeleton?.suggest();
    if (k === 0) showMessage('Cage generation: no bending node was suggested for this skeleton (no bend above the threshold).', 'info');
  });
  // Auto cage (issue 16): the whole pipeline from the bare mesh in one worker task, progress
  // labelled by stage; Cancel (the busy overlay) keeps the previous cage. The result is bound
  // with Mean Value coordinates; its validity report is shown whatever it says.
  auto.addEventListener('click', async () => {
    const { model } = s;
    if (!model) return;
    const t0 = performance.now();
    try {
      const r = await app.worker.run(
        'autoCage',
        { meshBytes: model.bytes.slice(0), meshName: model.name },
        {
          onProgress: (f, stage) => {
            progress(f);
            if (stage) $('busy-text').textContent = `Auto cage: ${stage}…`;
          },
        },
      );
      store.set({ coords: 'mvc' });
      const name = `${stem(model.name)}_auto_cage.obj`;
      if (!(await loadCageBytes(name, new TextEncoder().encode(r.obj).buffer as ArrayBuffer, true))) return;
      const rep = JSON.parse(r.report) as ValidityReport;
      $('cagegen-counts').textContent = `${r.vertices} vertices, ${r.faces} faces`;
      $('cagegen-auto').textContent = `${rep.valid ? 'VALID' : 'INVALID'} (${r.path})`;
      $('cagegen-auto').title = rep.problems.join('\n');
      $('cagegen-time').textContent = `${formatMs(performance.now() - t0)} (${r.stages})`;
      if (!rep.valid) showMessage(`Auto cage: the cage is INVALID — ${rep.problems.join('; ')}.`, 'warning');
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Auto cage: ${errorMessage(e)} The previous cage is kept.`);
    }
  });
  btn.addEventListener('click', async () => {
    const { model, skeleton } = s;
    if (!model) return;
    if (!skeleton) {
      showMessage('Cage generation needs a skeleton: compute or load one in the Skeleton panel first.', 'info');
      return;
    }
    const sides = Number($<HTMLInputElement>('cagegen-sides').value);
    if (!Number.isInteger(sides) || sides < 3 || sides > 12) {
      showMessage('Sides must be a whole number from 3 to 12.');
      return;
    }
    const symmetry = $<HTMLSelectElement>('cagegen-symmetry').value;
    const k = skeleton.parsed;
    const t0 = performance.now();
    try {
      const r = await app.worker.run(
        'cageBase',
        {
          meshBytes: model.bytes.slice(0),
          meshName: model.name,
          nodes: k.nodes,
          edges: k.edges,
          radii: k.radii,
          bending: k.bendingParams ?? new Float64Array(),
          sides,
          symmetry,
        },
        { onProgress: progress },
      );
      const name = `${stem(model.name)}_base_complex.obj`;
      if (!(await loadCageBytes(name, new TextEncoder().encode(r.obj).buffer as ArrayBuffer, true))) return;
      const rep = JSON.parse(r.report) as { control_nodes: number; symmetry_used: boolean; symmetry_error: number | null };
      $('cagegen-control').textContent = String(rep.control_nodes);
      $('cagegen-counts').textContent = `${r.vertices} vertices, ${r.faces} faces`;
      const err = rep.symmetry_error;
      $('cagegen-symmetry-info').textContent =
        symmetry === 'off' ? 'off' : `${rep.symmetry_used ? 'used' : 'not used'}${err === null ? '' : ` (error ${err.toFixed(4)})`}`;
      $('cagegen-time').textContent = `${formatMs(r.baseMs)} (field ${formatMs(r.fieldMs)}, total ${formatMs(performance.now() - t0)})`;
      $('cagegen-time').title = r.report;
      if (r.warnings.length) showMessage(`Cage generation: ${r.warnings.join(' ')}`, 'warning');
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Cage generation: ${errorMessage(e)} The previous cage is kept.`);
    }
  });
}
