// The Cage generation panel (issue 11): the base complex of the thesis (§4.1.3–§4.1.4) from the
// current skeleton and its bending nodes — sections at the control nodes, tubes, branch joints,
// symmetry — computed in the worker and loaded as the cage (the usual cage rules apply: a new
// vertex count forks a keyed project, the cage is bound right away). Cancel (the busy overlay)
// keeps the previous cage: the cage is only replaced once the result is back. A generated cage is
// one step of the app's undo history (app/undo.ts: after the pose edits made on it, Undo brings
// back the cage it replaced, at rest; Redo the generated one).
// While the panel is open, the sections of the current settings are drawn (app/section-preview.ts),
// also while a bending node is dragged (store.skeletonDrag); Generate's progress bar names the
// stage.

import type { App } from '../app/context';
import type { SkeletonState } from '../app/store';
import { loadCageBytes } from '../app/load';
import { SectionPreview } from '../app/section-preview';
import { suggestFromPanel } from '../app/skeleton';
import { $, progress, showMessage, stem } from '../app/ui';
import { errorMessage, formatMs } from '../format';
import { CancelledError, type CageGenArgs } from '../protocol';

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
    suggest.hidden = !s.skeleton || s.skeleton.parsed.bending.length > 0;
  });
  // The generation report (counts, Auto cage verdict, time) is about the model it was made for:
  // a newly loaded mesh starts with none, rather than showing the last mesh's figures.
  let reported = s.model;
  store.subscribe(['model'], () => {
    if (s.model === reported) return;
    reported = s.model;
    for (const id of ['cagegen-counts', 'cagegen-auto', 'cagegen-time']) {
      $(id).textContent = '—';
      $(id).title = '';
    }
  });
  // Skeleton source: the current skeleton (edits included), or a copy of the last automatic
  // skeleton / loaded rig taken when it arrived (a new SkeletonState object; edits keep the object).
  const source = $<HTMLSelectElement>('cagegen-source');
  const kept: { automatic: SkeletonState | null; rig: SkeletonState | null } = { automatic: null, rig: null };
  let seen: SkeletonState | null = null;
  store.subscribe(['skeleton', 'model'], () => {
    if (!s.model) kept.automatic = kept.rig = null;
    const k = s.skeleton;
    if (k && k !== seen) kept[k.name === 'automatic' ? 'automatic' : 'rig'] = structuredClone(k);
    seen = k;
    for (const o of Array.from(source.options)) o.disabled = o.value !== 'current' && !kept[o.value as keyof typeof kept];
    if (source.selectedOptions[0]?.disabled) source.value = 'current';
  });
  /** The skeleton to build on, and whether it is the current one (so mid-drag state applies). */
  const chosen = (): { k: SkeletonState | null; current: boolean } => {
    const v = source.value;
    return v === 'automatic' || v === 'rig' ? { k: kept[v], current: false } : { k: s.skeleton, current: true };
  };
  // Settings and skeleton as the worker wants them (`live`: mid-drag state included).
  const settings = (): Pick<CageGenArgs, 'sides' | 'seeds' | 'radiusFrac' | 'symmetry'> | string => {
    const sides = Number($<HTMLInputElement>('cagegen-sides').value);
    const seeds = Number($<HTMLInputElement>('cagegen-seeds').value);
    const radiusFrac = Number($<HTMLInputElement>('cagegen-radius').value);
    if (!Number.isInteger(sides) || sides < 3 || sides > 12) return 'Sides must be a whole number from 3 to 12.';
    if (!Number.isInteger(seeds) || seeds < sides || seeds > 200) return `Seeds must be a whole number from Sides (${sides}) to 200.`;
    if (!(radiusFrac > 0 && radiusFrac < 1)) return 'The seed radius must be a fraction between 0 and 1 (thesis: 0.2).';
    const symmetry = $<HTMLSelectElement>('cagegen-symmetry').value === 'off' ? 'off' : 'auto';
    return { sides, seeds, radiusFrac, symmetry };
  };
  const genArgs = (live: boolean): CageGenArgs | string | null => {
    const { model } = s;
    const { k: skeleton, current } = chosen();
    if (!model || !skeleton) return null;
    const set = settings();
    if (typeof set === 'string') return set;
    const k = skeleton.parsed;
    const l = live && current ? s.skeletonDrag : null;
    // Mid-drag only the bending nodes are taken live: a moved skeleton node needs a new field
    // (seconds), which waits for the release.
    const sameNodes = !!l && l.nodes.length === k.nodes.length && l.nodes.every((x, i) => x === k.nodes[i]) && l.edges.length === k.edges.length;
    const bending = l && sameNodes ? l.bendingParams : k.bendingParams;
    return { meshBytes: model.bytes.slice(0), meshName: model.name, nodes: k.nodes, edges: k.edges, radii: k.radii, bending, ...set };
  };
  const panel = $<HTMLDetailsElement>('cagegen-panel');
  const previewOn = $<HTMLInputElement>('cagegen-preview-on');
  const preview = new SectionPreview({
    args: () => {
      const a = panel.open && previewOn.checked ? genArgs(true) : null;
      if (typeof a === 'string') {
        $('cagegen-preview').textContent = a;
        return null;
      }
      return a;
    },
    run: (a) => app.worker.run('cageSections', a),
    draw: (r) => {
      const v = app.viewer;
      if (!v) return;
      if (r) v.setSectionPreview(r.sections, r.sides, r.sectionIsBending);
      else v.clearSectionPreview();
      app.viewport?.request();
    },
    status: (text, bad) => {
      $('cagegen-preview').textContent = text;
      $('cagegen-preview').classList.toggle('bad', !!bad);
    },
  });
  app.cagePreview = preview;
  const refreshPreview = () => (panel.open && previewOn.checked && s.model && s.skeleton ? preview.schedule() : preview.clear());
  for (const id of ['cagegen-sides', 'cagegen-seeds', 'cagegen-radius']) $(id).addEventListener('input', refreshPreview);
  for (const id of ['cagegen-symmetry', 'cagegen-preview-on', 'cagegen-source']) $(id).addEventListener('change', refreshPreview);
  panel.addEventListener('toggle', refreshPreview);
  store.subscribe(['skeleton', 'model'], refreshPreview);
  // A drag step in the Skeleton tool: the sections of the dragged bending nodes.
  store.subscribe(['skeletonDrag'], () => s.skeletonDrag && panel.open && previewOn.checked && chosen().current && preview.schedule());
  suggest.addEventListener('click', () => {
    const k = suggestFromPanel();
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
      const rep = r.report;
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
    const args = genArgs(false);
    if (typeof args === 'string' || !args) {
      if (args) showMessage(args);
      return;
    }
    const { symmetry } = args;
    const t0 = performance.now();
    try {
      const r = await app.worker.run('cageBase', args, {
        onProgress: (f, stage) => {
          progress(f);
          if (stage) $('busy-text').textContent = `Generating cage: ${stage}…`;
        },
      });
      preview.clear();
      const name = `${stem(model.name)}_base_complex.obj`;
      if (!(await loadCageBytes(name, new TextEncoder().encode(r.obj).buffer as ArrayBuffer, true))) return;
      const rep = r.report;
      $('cagegen-control').textContent = String(rep.control_nodes);
      $('cagegen-counts').textContent = `${r.vertices} vertices, ${r.faces} faces`;
      const err = rep.symmetry_error;
      $('cagegen-symmetry-info').textContent =
        symmetry === 'off' ? 'off' : `${rep.symmetry_used ? 'used' : 'not used'}${err === null ? '' : ` (error ${err.toFixed(4)})`}`;
      $('cagegen-time').textContent = `${formatMs(r.baseMs)} (field ${formatMs(r.fieldMs)}, total ${formatMs(performance.now() - t0)})`;
      $('cagegen-time').title = JSON.stringify(rep, null, 2);
      if (r.warnings.length) showMessage(`Cage generation: ${r.warnings.join(' ')}`, 'warning');
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Cage generation: ${errorMessage(e)} The previous cage is kept.`);
    }
  });
}
