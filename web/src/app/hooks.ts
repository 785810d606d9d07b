// Test and benchmark hooks on window.__cagelab (read-only views of state plus helpers); harmless
// for users. e2e specs and benchmarks drive the app through them.

import { bindSettings, gpuBindRaw } from './binding';
import { currentCameraText } from './camera';
import { app } from './context';
import { loadBytes, loadCageBytes } from './load';
import { saveNow, snapshot } from './persist';
import { poseHooks } from './pose';
import { selectionHooks } from './selection';
import { skeletonHooks } from './skeleton';
import { actions } from './tools';
import { undoHooks } from './undo';

export function exposeHooks(): void {
  Object.assign(window, {
    __cagelab: {
      app,
      actions,
      state: app.store.state,
      worker: app.worker,
      pool: app.pool,
      storage: app.storage,
      loadBytes,
      loadCageBytes,
      bindSettings,
      gpuBindRaw,
      ...selectionHooks,
      ...poseHooks,
      ...undoHooks,
      /** The skeleton's points on screen, its branches, a hover (app/skeleton.ts). */
      skel: skeletonHooks,
      snapshot,
      saveNow,
      /** The app's camera as text (what projects and share links store). */
      cameraText: currentCameraText,
      get viewport() {
        return app.viewport;
      },
      get animator() {
        return app.anim;
      },
      get viewer() {
        return app.viewer;
      },
      get viewer2() {
        return app.viewer2;
      },
    },
  });
}
