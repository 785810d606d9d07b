// The Cage generation panel (issue 11): the base complex of the thesis (§4.1.3–§4.1.4) from the
// current skeleton and bending nodes — sections at the control nodes, tubes, branch joints,
// symmetry — computed in the worker and loaded as the cage (the usual cage rules apply: a new
// vertex count forks a keyed project, the cage is bound right away). Cancel (the busy overlay)
// keeps the previous cage: the cage is only replaced once the result is back.

import type { WorkerClient } from './worker-client';
import { CancelledError } from './protocol';
import { errorMessage, formatMs } from './format';

export type CageGenHooks = {
  model(): { bytes: ArrayBuffer; name: string } | null;
  /** The current skeleton with its bending nodes as (branch id, t) pairs. */
  skeleton(): { nodes: Float64Array; edges: Uint32Array; radii?: Float64Array; bendingParams?: Float64Array } | null;
  loadCage(name: string, bytes: ArrayBuffer): Promise<boolean>;
  message(text: string, kind?: 'error' | 'warning' | 'info'): void;
  progress(fraction: number): void;
};

type CageBaseResult = {
  obj: string;
  vertices: number;
  faces: number;
  sides: number;
  report: string;
  fieldMs: number;
  baseMs: number;
  warnings: string[];
};

const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

export function setupCageGenPanel(worker: WorkerClient, hooks: CageGenHooks): { refresh(): void } {
  const btn = $<HTMLButtonElement>('btn-cagegen');
  const refresh = () => {
    btn.disabled = !hooks.model() || !hooks.skeleton();
  };
  btn.addEventListener('click', async () => {
    const model = hooks.model();
    const skel = hooks.skeleton();
    if (!model) return;
    if (!skel) {
      hooks.message('Cage generation needs a skeleton: compute or load one in the Skeleton panel first.', 'info');
      return;
    }
    const sides = Number($<HTMLInputElement>('cagegen-sides').value);
    if (!Number.isInteger(sides) || sides < 3 || sides > 12) {
      hooks.message('Sides must be a whole number from 3 to 12.');
      return;
    }
    const symmetry = $<HTMLSelectElement>('cagegen-symmetry').value;
    const t0 = performance.now();
    try {
      const r = await worker.run<CageBaseResult>(
        'cageBase',
        {
          meshBytes: model.bytes.slice(0),
          meshName: model.name,
          nodes: skel.nodes,
          edges: skel.edges,
          radii: skel.radii ?? new Float64Array(),
          bending: skel.bendingParams ?? new Float64Array(),
          sides,
          symmetry,
        },
        { onProgress: (f) => hooks.progress(f) },
      );
      const base = model.name.replace(/\.[^.]+$/, '');
      const name = `${base}_base_complex.obj`;
      if (!(await hooks.loadCage(name, new TextEncoder().encode(r.obj).buffer as ArrayBuffer))) return;
      const rep = JSON.parse(r.report) as Record<string, unknown>;
      $('cagegen-control').textContent = String(rep.control_nodes);
      $('cagegen-counts').textContent = `${r.vertices} vertices, ${r.faces} faces`;
      const err = rep.symmetry_error as number | null;
      $('cagegen-symmetry-info').textContent =
        symmetry === 'off' ? 'off' : `${rep.symmetry_used ? 'used' : 'not used'}${err === null ? '' : ` (error ${err.toFixed(4)})`}`;
      $('cagegen-time').textContent = `${formatMs(r.baseMs)} (field ${formatMs(r.fieldMs)}, total ${formatMs(performance.now() - t0)})`;
      $('cagegen-time').title = r.report;
      if (r.warnings.length) hooks.message(`Cage generation: ${r.warnings.join(' ')}`, 'warning');
    } catch (e) {
      if (!(e instanceof CancelledError)) hooks.message(`Cage generation: ${errorMessage(e)} The previous cage is kept.`);
    }
  });
  refresh();
  return { refresh };
}
