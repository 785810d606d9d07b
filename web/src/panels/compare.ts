// The Compare panel: split view with the same cage under two coordinates, or a second cage.

import { ensureViewer2, refreshCompare, showRightCage } from '../app/binding';
import { frameModel } from '../app/camera';
import { restPose } from '../app/pose';
import type { App } from '../app/context';
import type { CompareMode } from '../app/store';
import { $, filePicker, showMessage } from '../app/ui';
import { errorMessage, formatCount } from '../format';
import { CancelledError, type BoundKind } from '../protocol';

export function mount(app: App): void {
  const cmp = () => app.store.state.compare;
  const sel = $<HTMLSelectElement>('compare');
  sel.addEventListener('change', () => {
    const was = cmp().mode;
    cmp().mode = sel.value as CompareMode;
    cmp().active = 'left';
    app.store.touch('compare');
    void refreshCompare().then(() => {
      if ((was === 'off') === (cmp().mode === 'off')) return;
      // The views changed width: re-frame once the canvases have their new size.
      requestAnimationFrame(() =>
        requestAnimationFrame(() => {
          frameModel();
        }),
      );
    });
  });
  const coords2 = $<HTMLSelectElement>('coords2');
  coords2.addEventListener('change', () => {
    cmp().coords2 = coords2.value as BoundKind;
    app.store.touch('compare');
    void refreshCompare();
  });
  filePicker('btn-open-cage2', 'cage2-input', async (f) => {
    try {
      const parsed = await app.worker.run('parseCage', { bytes: await f.arrayBuffer(), name: f.name });
      const v2 = await ensureViewer2();
      if (!v2) return;
      showRightCage(v2, parsed);
      cmp().cage2 = { name: f.name, parsed };
      cmp().weights2 = {};
      cmp().selection2 = new Uint8Array(parsed.vertices);
      app.store.touch('compare');
      restPose('right', parsed.positions);
      $('cage2-info').textContent = `Right cage: ${f.name}, ${formatCount(parsed.vertices)} vertices. Each view is posed on its own.`;
      if (parsed.closedError) showMessage(`${f.name}: ${parsed.closedError}`, 'warning');
      await refreshCompare();
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`${f.name}: ${errorMessage(e)}`);
    }
  });
  app.store.subscribe(['compare'], (s) => {
    $<HTMLButtonElement>('btn-open-cage2').disabled = s.compare.mode !== 'cages';
    $('compare-panel').dataset.bound2 = s.compare.bound2;
  });
}
