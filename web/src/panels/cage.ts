// The Cage panel: load / save the cage, coordinates and binding, weights (show, save, load),
// lock, nudge, reset pose; the selection count and the weight legend.

import { bindCurrent, refreshCompare, weightShape } from '../app/binding';
import type { App } from '../app/context';
import { loadCageFile } from '../app/load';
import { cageEdited } from '../app/tools';
import { $, downloadText, filePicker, hideMessage, hints, showMessage, stem } from '../app/ui';
import { errorMessage, formatCount } from '../format';
import { offsetsOf, poseOf, type Coords } from '../project';
import { CancelledError, type BoundKind } from '../protocol';

export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  const v = () => app.viewer!;
  const button = (id: string) => $<HTMLButtonElement>(id);

  button('btn-save-weights').addEventListener('click', async () => {
    const kind = v().boundKind() as BoundKind;
    const w = s.weights[kind];
    if (!w) {
      showMessage('These weights were not computed here; bind them first.');
      return;
    }
    try {
      const text = await app.worker.run('weightsText', { weights: w.weights.slice(), rows: w.rows, cols: w.cols });
      downloadText(text, `${stem(s.model?.name ?? 'mesh')}_${kind}.txt`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving weights failed: ${errorMessage(e)}`);
    }
  });
  filePicker('btn-load-weights', 'weights-input', async (f) => {
    const kind = s.coords;
    if (kind === 'none') return;
    const shape = weightShape(kind);
    if (!shape) return;
    try {
      const weights = await app.worker.run('parseWeights', { text: await f.text(), ...shape, kind });
      v().setWeights(kind, shape.rows, shape.cols, weights);
      s.weights[kind] = { weights, ...shape };
      hideMessage();
      hints.set(`Loaded ${kind === 'mvc' ? 'Mean Value' : 'Green'} weights from ${f.name}.`);
      store.touch('weights');
      cageEdited();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)} The current binding is kept.`);
    }
  });
  filePicker('btn-open-cage', 'cage-input', (f) => void loadCageFile(f));
  button('btn-save-cage').addEventListener('click', async () => {
    const c = s.cage;
    if (!c) return;
    const format = $<HTMLSelectElement>('cage-format').value;
    const cage = { positions: new Float64Array(v().cagePositions()), sizes: c.parsed.sizes, indices: c.parsed.indices };
    try {
      const text = await app.worker.run('cageText', { cage, format });
      downloadText(text, `${stem(c.name)}_posed.${format}`);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Saving the cage failed: ${errorMessage(e)}`);
    }
  });
  const coords = $<HTMLSelectElement>('coords');
  coords.addEventListener('change', () => {
    store.set({ coords: coords.value as Coords });
    void bindCurrent().then(() => (s.compare.mode === 'cages' ? refreshCompare() : undefined));
  });
  button('btn-bind').addEventListener('click', () => {
    if (s.coords !== 'none') delete s.weights[s.coords];
    void bindCurrent();
  });
  button('btn-rebind').addEventListener('click', () => {
    const c = s.cage;
    if (!c) return;
    const oldRest = c.parsed.positions;
    // The posed cage becomes the rest cage.
    const newRest = new Float64Array(v().cagePositions());
    try {
      v().rebaseCage();
    } catch (e) {
      showMessage(errorMessage(e));
      return;
    }
    // Keyframes keep their absolute poses: re-express their offsets from the new rest cage.
    for (const k of s.project.anim.keys) k.offsets = offsetsOf(poseOf(k.offsets, oldRest), newRest);
    store.set({ cage: { ...c, parsed: { ...c.parsed, positions: newRest } }, weights: {}, coords: s.coords === 'none' ? 'mvc' : s.coords });
    store.touch('project');
    void bindCurrent().then(refreshCompare);
  });
  const lock = $<HTMLInputElement>('lock-cage');
  lock.addEventListener('change', () => v().setLocked(lock.checked));
  const hidden = $<HTMLInputElement>('select-hidden');
  hidden.addEventListener('change', () => {
    if (app.viewport) app.viewport.selectHidden = hidden.checked;
  });
  button('btn-nudge').addEventListener('click', () => {
    const n = (id: string) => Number($<HTMLInputElement>(id).value) || 0;
    if (!app.act().nudge(n('nudge-x'), n('nudge-y'), n('nudge-z'))) hints.set('Select handles first (or unlock the cage).');
    cageEdited();
  });
  button('btn-reset-pose').addEventListener('click', () => {
    app.act().resetPose();
    cageEdited();
  });
  // Dropping a file onto the Cage panel loads it as a cage.
  const panel = $('cage-panel');
  panel.addEventListener('dragover', (e) => e.preventDefault());
  panel.addEventListener('drop', (e) => {
    e.preventDefault();
    const f = e.dataTransfer?.files?.[0];
    if (f) void loadCageFile(f);
  });

  store.subscribe(['coords'], () => (coords.value = s.coords));
  store.subscribe(['model', 'cage', 'coords', 'weights', 'edits', 'display'], () => {
    const c = s.cage;
    const viewer = app.viewer;
    $('cage-info').textContent = c ? `${c.name}: ${formatCount(c.parsed.vertices)} vertices, ${formatCount(c.parsed.polygons)} faces` : '—';
    $('cage-outside').textContent = c && c.parsed.outside !== null ? `${formatCount(c.parsed.outside)} vertices` : '—';
    $('cage-selected').textContent = viewer ? String(viewer.selectedCount()) : '0';
    button('btn-save-cage').disabled = !c;
    button('btn-bind').disabled = !c || !s.model || s.coords === 'none';
    button('btn-rebind').disabled = !c || !s.model;
    const bound = viewer?.boundKind() ?? '';
    panel.dataset.bound = bound;
    button('btn-save-weights').disabled = !bound;
    button('btn-load-weights').disabled = !c || !s.model || s.coords === 'none';
    const r = viewer?.weightRange() ?? [];
    $('legend').hidden = r.length !== 2;
    if (r.length === 2) {
      $('legend-min').textContent = r[0].toPrecision(3);
      $('legend-max').textContent = r[1].toPrecision(3);
    }
  });
}
