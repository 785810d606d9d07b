// CageLab Web front end, start-up only: create the views, mount the panels, restore the session.
// Layout: app/store.ts holds the one app state, app/actions.ts every user action and the keymap,
// app/{load,binding,persist,session}.ts the work, panels/*.ts one module per panel. The UI never
// computes geometry: the geometry worker (worker.ts, protocol.ts) does.

import './style.css';
import init, { createViewer } from '../pkg/cagelab_web.js';
import { mountCamera } from './app/camera';
import { app } from './app/context';
import { autosave } from './app/persist';
import { exposeHooks } from './app/hooks';
import { openStorage, restoreSession } from './app/session';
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
import * as nextStepPanel from './panels/next-step';
import * as modelPanel from './panels/model';
import * as projectPanel from './panels/project';
import * as skeletonPanel from './panels/skeleton';
import * as toolbar from './panels/toolbar';
import { setupNarrow } from './narrow';
import { registerOffline } from './offline';

/** Resolves once the page has been painted (first contentful paint), or after `ms`. Asking for
 * the GPU adapter earlier holds the first paint back until the GPU process has it: WebGPU on
 * SwiftShader painted the page at 1.5 s instead of 0.27 s (e2e/startup.spec.ts). */
function afterFirstPaint(ms = 600): Promise<void> {
  return new Promise((resolve) => {
    if (performance.getEntriesByName('first-contentful-paint').length) return resolve();
    let obs: PerformanceObserver | null = null;
    const done = () => {
      clearTimeout(timer);
      obs?.disconnect();
      resolve();
    };
    const timer = setTimeout(done, ms);
    try {
      obs = new PerformanceObserver(done);
      obs.observe({ type: 'paint', buffered: true });
    } catch {
      /* no paint timing: the timeout decides */
    }
  });
}

async function start(): Promise<void> {
  setupNarrow(app.store);
  toolbar.mount(app, actions);
  modelPanel.mount(app);
  projectPanel.mount(app);
  helpPanel.mount(app, actions);
  nextStepPanel.mount(app);
  actions.listen(window);
  const samples = toolbar.loadSamples(app);
  // Start-up marks (e2e/startup.spec.ts reads them): wasm compiled, GPU adapter + device ready,
  // first frame drawn, UI ready.
  $('status-backend').textContent = 'starting the 3D view…';
  try {
    // The wasm module compiles while the page paints; the GPU adapter is asked for only after
    // the first paint (see afterFirstPaint).
    await Promise.all([init().then(() => performance.mark('cagelab-wasm')), afterFirstPaint()]);
    const canvas = $<HTMLCanvasElement>('canvas');
    const dpr = Math.min(window.devicePixelRatio || 1, 2);
    const viewer = await createViewer(canvas, Math.max(1, canvas.clientWidth * dpr), Math.max(1, canvas.clientHeight * dpr));
    performance.mark('cagelab-viewer');
    app.viewer = viewer;
    app.store.set({ backend: viewer.backend() });
    $('status-backend').textContent = app.store.state.backend;
    const viewport = new Viewport(canvas, viewer, hints);
    app.viewport = viewport;
    hints.idleText = () => (app.store.state.model ? viewport.idleHint() : 'Drop a mesh here, or pick a sample.');
    viewport.onFrame = (ms) => {
      if (!performance.getEntriesByName('cagelab-first-frame').length) performance.mark('cagelab-first-frame');
      $('status-frame').textContent = `frame ${formatMs(ms)}`;
    };
    viewport.onError = (e) => showMessage(`Drawing failed: ${errorMessage(e)}`);
    attachViewport();
    mountCamera();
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
    // Say only what is missing: drawing and posing. The worker work runs without a canvas.
    $('status-backend').textContent = 'no 3D view';
    showMessage(
      `3D view unavailable (${errorMessage(e)}): characters, cages and skeletons cannot be drawn or posed in this browser. ` +
        'Meshes still load and are checked, skeletons and fields are computed, skeletons can be saved, and projects are stored.',
      'warning',
    );
    skeletonPanel.mount(app);
    fieldPanel.mount(app);
    autosave();
    app.store.touch('model', 'skeleton', 'project');
  }
  await samples;
  performance.mark('cagelab-ready');
  document.body.dataset.ready = 'true';
  registerOffline();
  if (app.viewer) await restoreSession();
  else await openStorage();
  document.body.dataset.restored = 'true';
}

exposeHooks();
window.addEventListener('error', (e) => showMessage(`Unexpected error: ${e.message}`));
window.addEventListener('unhandledrejection', (e) => showMessage(`Unexpected error: ${errorMessage(e.reason)}`));
void start();
