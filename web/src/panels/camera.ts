// The Camera panel: frame, save / restore a view, copy / apply the camera as text.

import { linkCameras } from '../app/binding';
import type { App } from '../app/context';
import type { AppActions } from '../app/tools';
import { $, hideMessage, hints, showMessage } from '../app/ui';
import { errorMessage } from '../format';

export function mount(app: App, actions: AppActions): void {
  const v = () => app.viewer!;
  const redraw = () => {
    app.viewport?.request();
    linkCameras(app.viewer);
  };
  const camText = $<HTMLTextAreaElement>('cam-text');
  $('cam-frame').addEventListener('click', () => actions.run('frame'));
  $('cam-save').addEventListener('click', () => {
    v().saveCamera();
    $<HTMLButtonElement>('cam-restore').disabled = false;
    hints.set('View saved.');
  });
  $('cam-restore').addEventListener('click', () => {
    if (v().restoreCamera()) redraw();
  });
  $('cam-copy').addEventListener('click', async () => {
    camText.value = v().cameraText();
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
      v().setCameraText(text);
      hideMessage();
      redraw();
    } catch (e) {
      showMessage(`Camera: ${errorMessage(e)}`);
    }
  });
}
