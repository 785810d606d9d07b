// The Camera panel: frame, save / restore a view, copy / apply the camera as text. The camera and
// the saved view are app state (store.camera, store.savedCamera).

import type { App } from '../app/context';
import { currentCameraText, setCameraText } from '../app/camera';
import type { AppActions } from '../app/tools';
import { $, hideMessage, hints, showMessage } from '../app/ui';
import { errorMessage } from '../format';

export function mount(app: App, actions: AppActions): void {
  const camText = $<HTMLTextAreaElement>('cam-text');
  const restore = $<HTMLButtonElement>('cam-restore');
  app.store.subscribe(['savedCamera'], (st) => (restore.disabled = !st.savedCamera));
  $('cam-frame').addEventListener('click', () => actions.run('frame'));
  $('cam-save').addEventListener('click', () => {
    app.store.set({ savedCamera: app.store.state.camera });
    hints.set('View saved.');
  });
  restore.addEventListener('click', () => {
    const saved = app.store.state.savedCamera;
    if (saved) app.store.set({ camera: saved });
  });
  $('cam-copy').addEventListener('click', async () => {
    camText.value = currentCameraText();
    try {
      await navigator.clipboard.writeText(camText.value);
      hints.set('Camera copied to the clipboard.');
    } catch {
      camText.select();
      hints.set('Camera parameters are in the box: copy them from there.');
    }
  });
  $('cam-paste').addEventListener('click', async () => {
    let text = camText.value.trim();
    if (!text) {
      try {
        text = (await navigator.clipboard.readText()).trim();
        camText.value = text;
      } catch {
        /* no clipboard permission: the box is the way */
      }
    }
    try {
      setCameraText(text);
      hideMessage();
    } catch (e) {
      showMessage(`Camera: ${errorMessage(e)}`);
    }
  });
}
