// The toolbar and the canvas frame: Open…, Sample, tool buttons, Undo / Redo, Cancel, the drop
// zone and drag-and-drop of a character file, the message box's close button.

import type { App } from '../app/context';
import { cancelGpuBind } from '../app/binding';
import { loadSample } from '../app/load';
import { openFile } from '../app/session';
import type { AppActions } from '../app/tools';
import { $, filePicker, hideMessage, showMessage } from '../app/ui';
import { errorMessage, formatCount } from '../format';
import { loadSampleIndex } from '../samples';

export function mount(app: App, actions: AppActions): void {
  const { store } = app;
  filePicker('btn-open', 'file-input', (f) => void openFile(f));
  const sel = $<HTMLSelectElement>('sample-select');
  sel.addEventListener('change', () => {
    if (sel.value) void loadSample(sel.value);
  });
  const modes = document.querySelectorAll<HTMLButtonElement>('#modes button');
  for (const b of modes) b.addEventListener('click', () => actions.run(`mode-${b.dataset.mode}`));
  $('btn-undo').addEventListener('click', () => actions.run('undo'));
  $('btn-redo').addEventListener('click', () => actions.run('redo'));
  $('btn-cancel').addEventListener('click', () => {
    app.worker.cancel();
    app.pool.cancel();
    cancelGpuBind();
  });
  $('message-close').addEventListener('click', hideMessage);

  const vp = $('viewport');
  let depth = 0;
  vp.addEventListener('dragenter', (e) => {
    e.preventDefault();
    depth++;
    $('drop-hover').hidden = false;
  });
  vp.addEventListener('dragover', (e) => e.preventDefault());
  vp.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) $('drop-hover').hidden = true;
  });
  vp.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    $('drop-hover').hidden = true;
    const f = e.dataTransfer?.files?.[0];
    if (f) void openFile(f);
  });

  store.subscribe(['mode'], (s) => {
    for (const b of modes) b.classList.toggle('on', b.dataset.mode === s.mode);
  });
  store.subscribe(['mode', 'cage', 'skeleton', 'edits'], () => {
    $<HTMLButtonElement>('btn-undo').disabled = !actions.enabled('undo');
    $<HTMLButtonElement>('btn-redo').disabled = !actions.enabled('redo');
  });
  store.subscribe(['model'], (s) => {
    $('dropzone').hidden = !!s.model;
    // The Sample menu names what is loaded (nothing for a file of the user's).
    sel.value = s.model?.ref.kind === 'sample' ? s.model.ref.id : '';
  });
}

/** Fill the Sample menu from the bundled index. */
export async function loadSamples(app: App): Promise<void> {
  try {
    const samples = await loadSampleIndex(document.baseURI);
    app.store.set({ samples });
    const sel = $<HTMLSelectElement>('sample-select');
    for (const s of samples) {
      const o = document.createElement('option');
      o.value = s.id;
      o.textContent = s.faces ? `${s.name} (${formatCount(s.faces)} faces)` : s.name;
      o.title = `${s.credit} — ${s.license}`;
      sel.append(o);
    }
  } catch (e) {
    showMessage(errorMessage(e), 'warning');
  }
}
