// CageLab Web front end, start-up only: create the views, mount the panels, restore the session.
// Layout: app/store.ts holds the one app state, app/actions.ts every user action and the keymap,
// app/{load,binding,persist,session}.ts the work, panels/*.ts one module per panel. The UI never
// computes geometry: the geometry worker (worker.ts, protocol.ts) does.

import './style.css';
import init, { createViewer } from '../pkg/cagelab_web.js';
import { app } from './app/context';
import { loadBytes, loadCageBytes } from './app/load';
import { autosave, saveNow, snapshot } from './app/persist';
import { restoreSession } from './app/session';
import { actions, attachViewport } from './app/tools';
import { $, hints, showMessage } from './app/ui';
import { errorMessage, formatMs } from './format';
import { Viewport } from './viewport';
import * as animatorPanel from './panels/animator';
import * as cagePanel from './panels/cage';
import * as cagegenPanel from './panels/cagegen';
import * as cameraPanel from './panels/camera';
import * as comparePanel from './panels/compare';
import * as displayPanel from './panels/display';
import * as exportPanel from './panels/export';
import * as fieldPanel from './panels/field';
import * as helpPanel from './panels/help';
import * as modelPanel from './panels/model';
import * as projectPanel from './panels/project';
import * as skeletonPanel from './panels/skeleton';
import * as toolbar from './panels/toolbar';

async function start(): Promise<void> {
  toolbar.mount(app, actions);
  modelPanel.mount(app);
  projectPanel.mount(app);
  helpPanel.mount(app, actions);
  actions.listen(window);
  const samples = toolbar.loadSamples(app);
  try {
    await init();
    const canvas = $<HTMLCanvasElement>('canvas');
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const viewer = await createViewer(canvas, Math.max(1, canvas.clientWidth * dpr), Math.max(1, canvas.clientHeight * dpr));
    app.viewer = viewer;
    app.store.set({ backend: viewer.backend() });
    $('status-backend').textContent = app.store.state.backend;
    const viewport = new Viewport(canvas, viewer, hints);
    app.viewport = viewport;
    hints.idleText = () => (app.store.state.model ? viewport.idleHint() : 'Drop a mesh here, or pick a sample.');
    viewport.onFrame = (ms) => ($('status-frame').textContent = `frame ${formatMs(ms)}`);
    viewport.onError = (e) => showMessage(`Drawing failed: ${errorMessage(e)}`);
    attachViewport();
    displayPanel.mount(app);
    cameraPanel.mount(app, actions);
    cagePanel.mount(app);
    comparePanel.mount(app);
    skeletonPanel.mount(app);
    fieldPanel.mount(app);
    cagegenPanel.mount(app);
    animatorPanel.mount(app);
    exportPanel.mount(app, () => animatorPanel.baseName(app));
    // Every panel draws the initial state once.
    app.store.touch('model', 'cage', 'coords', 'skeleton', 'mode', 'compare', 'project');
    autosave();
    viewport.request();
  } catch (e) {
    $('status-backend').textContent = 'no GPU';
    showMessage(`3D view unavailable: ${errorMessage(e)}. Files can still be inspected.`);
  }
  await samples;
  document.body.dataset.ready = 'true';
  if (app.viewer) await restoreSession();
  document.body.dataset.restored = 'true';
}

// Test and benchmark hooks (read-only views of state plus helpers); harmless for users.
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
    snapshot,
    saveNow,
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

window.addEventListener('error', (e) => showMessage(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showMessage(`Unexpected error: ${errorMessage(e.reason)}`));
void start();
