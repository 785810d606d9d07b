// The Field panel (thesis §4.1.1): compute the guiding field for the skeleton, show a slice of it
// (move it with the slider or by dragging it in the view), click the slice to trace an integral line.

import type { App } from '../app/context';
import { $, hints, progress, showMessage } from '../app/ui';
import { errorMessage, formatMs } from '../format';
import { CancelledError } from '../protocol';

export function mount(app: App): void {
  const { store } = app;
  const s = store.state;
  const v = app.viewer!;
  const vp = app.viewport!;
  const shown = () => $<HTMLInputElement>('show-slice').checked;
  const axisOf = () => Number($<HTMLSelectElement>('slice-axis').value);
  const pos = $<HTMLInputElement>('slice-pos');

  async function updateSlice(): Promise<void> {
    if (!s.field) return;
    if (!shown()) {
      v.clearSlice();
      vp.request();
      return;
    }
    try {
      const sl = await app.worker.run('fieldSlice', { axis: axisOf(), t: Number(pos.value), res: 160 });
      v.setSlice(sl.triVertices, sl.triIndices, sl.isoVertices, sl.isoIndices, sl.plane);
      vp.request();
    } catch (e) {
      if (e instanceof CancelledError) return;
      store.set({ field: false }); // e.g. the worker restarted: the field must be computed again
      showMessage(`Field: ${errorMessage(e)}`);
    }
  }

  $('btn-field').addEventListener('click', async () => {
    const { model, skeleton } = s;
    if (!model) return;
    if (!skeleton) {
      showMessage('The field needs a skeleton: compute or load one in the Skeleton panel first.', 'info');
      return;
    }
    const t0 = performance.now();
    try {
      const r = await app.worker.run('fieldBuild', {
        meshBytes: model.bytes.slice(0),
        meshName: model.name,
        nodes: skeleton.parsed.nodes,
        edges: skeleton.parsed.edges,
      }, { onProgress: progress });
      store.set({ field: true });
      $('field-info').textContent = `computed in ${formatMs(performance.now() - t0)}`;
      $('field-info').title = r.stats;
      if (r.warnings.length) showMessage(`Field: ${r.warnings.join(' ')}`, 'warning');
      await updateSlice();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Field: ${errorMessage(e)}`);
    }
  });
  // Slider drags ask for many slices: keep only the latest request in flight.
  let inFlight = false;
  let again = false;
  const reslice = async () => {
    if (inFlight) {
      again = true;
      return;
    }
    inFlight = true;
    do {
      again = false;
      await updateSlice();
    } while (again);
    inFlight = false;
  };
  pos.addEventListener('input', () => void reslice());
  $('slice-axis').addEventListener('change', () => void reslice());
  $('show-slice').addEventListener('change', () => void reslice());

  const traceAt = async (x: number, y: number) => {
    if (!s.field) return;
    const p = v.slicePoint(x, y, vp.canvas.clientWidth, vp.canvas.clientHeight);
    if (p.length !== 3) return;
    try {
      const r = await app.worker.run('fieldTrace', { p: Array.from(p) });
      v.setTrace(r.path);
      $('trace-info').textContent = `${r.status}, ${r.path.length / 3} points`;
      vp.request();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Trace: ${errorMessage(e)}`);
    }
  };
  // Dragging the slice in the view moves it along its axis (the mouse motion projected on the
  // axis' screen direction); a press on the slice without motion traces from that point.
  let grab: { x: number; y: number; t0: number; s: [number, number]; moved: boolean } | null = null;
  vp.grab = {
    down(x, y) {
      if (!s.field || !s.model || !shown()) return false;
      const w = vp.canvas.clientWidth;
      const h = vp.canvas.clientHeight;
      const p = v.slicePoint(x, y, w, h);
      if (p.length !== 3) return false;
      const axis = axisOf();
      const i = s.model.info;
      const q = [p[0], p[1], p[2]];
      q[axis] += i.bboxMax[axis] - i.bboxMin[axis];
      const a = v.projectPoint(p[0], p[1], p[2], w, h);
      const b = v.projectPoint(q[0], q[1], q[2], w, h);
      // An axis seen end-on gives no screen direction: then vertical motion moves the slice.
      const dir: [number, number] = a.length === 2 && b.length === 2 && Math.hypot(b[0] - a[0], b[1] - a[1]) > 20 ? [b[0] - a[0], b[1] - a[1]] : [0, -h];
      grab = { x, y, t0: Number(pos.value), s: dir, moved: false };
      return true;
    },
    move(x, y) {
      if (!grab) return;
      const dx = x - grab.x;
      const dy = y - grab.y;
      if (!grab.moved && Math.abs(dx) + Math.abs(dy) < 4) return;
      grab.moved = true;
      const t = grab.t0 + (dx * grab.s[0] + dy * grab.s[1]) / (grab.s[0] ** 2 + grab.s[1] ** 2);
      pos.value = String(Math.min(1, Math.max(0, t)));
      void reslice();
    },
    up(x, y) {
      const g = grab;
      grab = null;
      if (g && !g.moved) void traceAt(x, y);
      else hints.idle();
    },
    hover() {},
    hint: () => 'Moving the slice: drag along its axis · release to stop',
  };
  vp.onClick = (x, y) => void traceAt(x, y);

  store.subscribe(['model'], () => ($<HTMLButtonElement>('btn-field').disabled = !s.model));
  // A new skeleton (or character) needs a new field.
  store.subscribe(['skeleton', 'model'], (_, changed) => {
    if (!s.field && (changed.has('model') || changed.has('skeleton'))) $('field-info').textContent = '—';
  });
}
