// The Cage panel: load / save the cage, coordinates and binding, weights (show, save, load),
// lock, nudge, reset pose; the selection count and the weight legend.

import { bindCurrent, bindPathText, bindSettings, refreshCompare, weightShape } from '../app/binding';
import { framePart } from '../app/camera';
import { nudge, resetPose } from '../app/pose';
import { activeSide } from '../app/selection';
import type { App } from '../app/context';
import { loadCageFile } from '../app/load';
import { selectedCount } from '../app/store';
import { cageEdited } from '../app/tools';
import { $, downloadText, filePicker, hideMessage, hints, showMessage, stem } from '../app/ui';
import { errorMessage, formatCount, formatMs } from '../format';
import { COORDS_NAMES, offsetsOf, poseOf, type Coords } from '../project';
import { CancelledError, type BoundKind, type ValidityReport } from '../protocol';

export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  const v = () => app.viewer!;
  const button = (id: string) => $<HTMLButtonElement>(id);

  button('btn-save-weights').addEventListener('click', async () => {
    const kind = s.bound;
    const w = kind ? s.weights[kind] : undefined;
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
      hints.set(`Loaded ${COORDS_NAMES[kind]} weights from ${f.name}.`);
      store.set({ bound: kind, weights: s.weights });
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
    const cage = { positions: s.pose, sizes: c.parsed.sizes, indices: c.parsed.indices };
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
  const device = $<HTMLSelectElement>('bind-device');
  device.addEventListener('change', () => (bindSettings.gpu = device.value as typeof bindSettings.gpu));
  button('btn-bind').addEventListener('click', () => {
    if (s.coords !== 'none') delete s.weights[s.coords];
    void bindCurrent();
  });
  button('btn-rebind').addEventListener('click', () => {
    const c = s.cage;
    if (!c) return;
    const oldRest = c.parsed.positions;
    // The posed cage becomes the rest cage.
    const newRest = s.pose.slice();
    try {
      v().rebaseCage();
    } catch (e) {
      showMessage(errorMessage(e));
      return;
    }
    // Keyframes keep their absolute poses: re-express their offsets from the new rest cage.
    for (const k of s.project.anim.keys) k.offsets = offsetsOf(poseOf(k.offsets, oldRest), newRest);
    store.set({ cage: { ...c, parsed: { ...c.parsed, positions: newRest } }, weights: {}, bound: '', coords: s.coords === 'none' ? 'mvc' : s.coords });
    store.touch('project');
    void bindCurrent().then(refreshCompare);
  });
  const lock = $<HTMLInputElement>('lock-cage');
  lock.addEventListener('change', () => store.set({ locked: lock.checked }));
  const hidden = $<HTMLInputElement>('select-hidden');
  hidden.addEventListener('change', () => {
    if (app.viewport) app.viewport.selectHidden = hidden.checked;
  });
  button('btn-nudge').addEventListener('click', () => {
    const n = (id: string) => Number($<HTMLInputElement>(id).value) || 0;
    if (!nudge(activeSide(), n('nudge-x'), n('nudge-y'), n('nudge-z'))) hints.set('Select handles first (or unlock the cage).');
    cageEdited();
  });
  button('btn-reset-pose').addEventListener('click', () => {
    resetPose(activeSide());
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

  // The validity report (issue 16) of every rest cage, loaded, generated or rebound: computed in the
  // worker whenever the cage or the character changes; a stale answer (the cage changed meanwhile)
  // is dropped. Its offenders are handed to the viewer (red cage faces, dots on mesh vertices) and a
  // click on a line with offenders frames the first one.
  let checked: { cage: unknown; model: unknown } = { cage: null, model: null };
  let token = 0;
  let report: ValidityReport | null = null;
  const cv = (id: string, text: string) => ($(`cv-${id}`).textContent = text);
  const highlight = $<HTMLInputElement>('cv-highlight');
  const box = $('cage-validity');
  const showOffenders = () => {
    const viewer = app.viewer;
    if (viewer) {
      const r = report;
      if (r && !r.valid) {
        const polys = [...new Set([...r.self_intersecting_polygons, ...r.polygons_crossing_mesh])];
        viewer.setOffenders(Uint32Array.from(polys), Uint32Array.from(r.outside), Uint32Array.from(r.too_close));
      } else {
        viewer.clearOffenders();
      }
      viewer.setShowOffenders(highlight.checked);
      countOffenders();
      app.viewport?.request();
    }
  };
  // What the renderer was given (for tests): red faces and dots, 0 when hidden.
  const countOffenders = () => {
    const [faces, dots] = app.viewer?.offenderCounts() ?? [0, 0];
    box.dataset.redFaces = String(faces);
    box.dataset.dots = String(dots);
  };
  highlight.addEventListener('change', showOffenders);
  // Each line with offenders → how to frame its first one.
  const lines: Record<string, (r: ValidityReport) => { what: string; polygon?: number; vertex?: number } | null> = {
    self: (r) => (r.self_intersecting_polygons.length ? { what: 'self-intersecting cage face', polygon: r.self_intersecting_polygons[0] } : null),
    crossing: (r) => (r.polygons_crossing_mesh.length ? { what: 'cage face touching the mesh', polygon: r.polygons_crossing_mesh[0] } : null),
    outside: (r) => (r.outside.length ? { what: 'mesh vertex outside the cage', vertex: r.outside[0] } : null),
    close: (r) => (r.too_close.length ? { what: 'mesh vertex too close to the cage', vertex: r.too_close[0] } : null),
  };
  const frameFirst = (key: string) => {
    const viewer = app.viewer;
    const t = report && lines[key](report);
    if (!viewer || !t) return;
    if (!framePart(t.polygon !== undefined ? viewer.cagePolygonFocus(t.polygon) : viewer.meshVertexFocus(t.vertex!))) return;
    hints.set(`Framed the first ${t.what}: ${t.polygon !== undefined ? `face ${t.polygon}` : `vertex ${t.vertex}`}. Frame (F) shows the whole character again.`);
  };
  for (const key of Object.keys(lines)) {
    const row = $(`cv-row-${key}`);
    // Enter / Space on the focused row click it (the app's keydown listener: role="button").
    row.addEventListener('click', () => frameFirst(key));
  }
  const showReport = (r: ValidityReport | null, state: string, status: string) => {
    report = r;
    $('cage-validity').dataset.state = state;
    cv('status', status);
    $('cv-status').title = r ? r.problems.join('\n') : '';
    const num = (x: number | null, d = 3) => (x === null ? '—' : x.toFixed(d));
    const exp = (x: number | null) => (x === null ? '—' : x.toExponential(2));
    cv('topology', r ? `${r.closed ? 'closed' : 'open'}, ${r.manifold ? 'manifold' : 'not manifold'}${r.oriented ? '' : ', not oriented'}` : '—');
    cv('genus', r ? String(r.genus ?? '—') : '—');
    cv('self', r ? formatCount(r.self_intersecting_pairs) : '—');
    cv('crossing', r ? formatCount(r.polygons_crossing_mesh.length) : '—');
    cv('outside', r ? formatCount(r.vertices_outside) : '—');
    cv('close', r ? formatCount(r.vertices_too_close) : '—');
    cv('clearance', r ? `min ${exp(r.min_clearance)} (required ${exp(r.clearance)})` : '—');
    cv('volume', r ? num(r.volume_ratio) : '—');
    if (!r) cv('time', '—');
    cv('distance', r ? `${num(r.mean_distance, 4)} / ${num(r.max_distance, 4)} of the diagonal` : '—');
    for (const key of Object.keys(lines)) {
      const row = $(`cv-row-${key}`);
      const go = !!(r && lines[key](r));
      row.classList.toggle('cv-go', go);
      row.tabIndex = go ? 0 : -1;
      if (go) row.setAttribute('role', 'button');
      else row.removeAttribute('role');
      row.title = go ? 'Click to frame the first one' : '';
    }
    showOffenders();
  };
  store.subscribe(['model', 'cage'], async () => {
    const { cage, model } = s;
    if (checked.cage === cage && checked.model === model) return;
    checked = { cage, model };
    const my = ++token;
    if (!cage || !model) {
      showReport(null, 'none', '—');
      return;
    }
    // The old cage's offenders are gone until the new report arrives.
    showReport(null, 'checking', 'checking…');
    const arrays = { positions: cage.parsed.positions.slice(), sizes: cage.parsed.sizes.slice(), indices: cage.parsed.indices.slice() };
    const t0 = performance.now();
    try {
      const r = await app.worker.run('cageValidity', { cage: arrays, meshBytes: model.bytes.slice(0), meshName: model.name });
      if (my !== token) return;
      showReport(r, r.valid ? 'valid' : 'invalid', r.valid ? 'VALID' : 'INVALID');
      cv('time', formatMs(performance.now() - t0));
    } catch (e) {
      if (my !== token) return;
      checked = { cage: null, model: null };
      showReport(null, 'none', e instanceof CancelledError ? 'not checked (cancelled)' : `not checked: ${errorMessage(e)}`);
    }
  });

  store.subscribe(['coords'], () => (coords.value = s.coords));
  store.subscribe(['model', 'cage', 'coords', 'weights', 'bound', 'selection', 'edits', 'display'], () => {
    const c = s.cage;
    const viewer = app.viewer;
    $('cage-info').textContent = c ? `${c.name}: ${formatCount(c.parsed.vertices)} vertices, ${formatCount(c.parsed.polygons)} faces` : '—';
    $('cage-outside').textContent = c && c.parsed.outside !== null ? `${formatCount(c.parsed.outside)} vertices` : '—';
    $('cage-selected').textContent = String(selectedCount(s.selection));
    button('btn-save-cage').disabled = !c;
    button('btn-bind').disabled = !c || !s.model || s.coords === 'none';
    button('btn-rebind').disabled = !c || !s.model;
    const bound = s.bound;
    panel.dataset.bound = bound;
    const w = bound ? s.weights[bound as BoundKind] : undefined;
    panel.dataset.bindPath = w?.bind?.path ?? '';
    $('cage-bind-path').textContent = bindPathText(w);
    button('btn-save-weights').disabled = !bound;
    button('btn-load-weights').disabled = !c || !s.model || s.coords === 'none';
    // After every subscriber has run (the Display panel applies "Show cage" in its own).
    queueMicrotask(countOffenders);
    const r = viewer?.weightRange() ?? [];
    $('legend').hidden = r.length !== 2;
    if (r.length === 2) {
      $('legend-min').textContent = r[0].toPrecision(3);
      $('legend-max').textContent = r[1].toPrecision(3);
    }
  });
}
