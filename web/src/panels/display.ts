// Display settings (Display panel, and the drawing switches in the Cage and Skeleton panels):
// each input writes `state.display`; the views draw what `state.display` says, whoever changed it
// (the user, or a restored project).

import type { Viewer } from '../../pkg/cagelab_web.js';
import type { App } from '../app/context';
import type { Display } from '../app/store';
import { $ } from '../app/ui';

type Field = keyof Display;
const FIELDS = ['shading', 'show-mesh', 'wireframe', 'color', 'opacity', 'show-cage', 'handle-size', 'show-skeleton', 'show-weights'] as const satisfies readonly Field[];

/** How each setting reaches the viewer. */
const APPLY: { [K in Field]: (v: Viewer, x: Display[K]) => void } = {
  shading: (v, x) => v.setShading(x),
  'show-mesh': (v, x) => v.setShowMesh(x),
  wireframe: (v, x) => v.setWireframe(x),
  color: (v, x) => v.setColor(x),
  opacity: (v, x) => v.setOpacity(Number(x)),
  'show-cage': (v, x) => v.setShowCage(x),
  'handle-size': (v, x) => v.setHandleSize(Number(x)),
  'show-weights': (v, x) => v.setShowWeights(x),
  'show-skeleton': (v, x) => v.setShowSkeleton(x),
};

/** Give viewer `v` the settings of `d` that differ from `old` (all of them without `old`). */
export function applyDisplay(v: Viewer, d: Display, old?: Display): void {
  for (const id of FIELDS) if (!old || old[id] !== d[id]) (APPLY[id] as (v: Viewer, x: unknown) => void)(v, d[id]);
}

export function mount(app: App): void {
  const { store } = app;
  let shown: Display = { ...store.state.display };
  // The viewer starts with the inputs' defaults except the colour.
  app.viewer?.setColor(shown.color);
  for (const id of FIELDS) {
    const e = $<HTMLInputElement | HTMLSelectElement>(id);
    const live = e instanceof HTMLInputElement && (e.type === 'range' || e.type === 'color');
    e.addEventListener(live ? 'input' : 'change', () => {
      const value = e instanceof HTMLInputElement && e.type === 'checkbox' ? e.checked : e.value;
      store.set({ display: { ...store.state.display, [id]: value } });
    });
  }
  store.subscribe(['display'], (s) => {
    const d = s.display;
    for (const id of FIELDS) {
      const e = $<HTMLInputElement | HTMLSelectElement>(id);
      const v = d[id];
      if (typeof v === 'boolean') (e as HTMLInputElement).checked = v;
      else if (e.value !== v) {
        e.value = v;
        // An unknown option leaves a select unchanged: the state follows the input.
        if (e.value !== v) (d as Record<string, string | boolean>)[id] = e.value;
      }
    }
    if (app.viewer) applyDisplay(app.viewer, d, shown);
    // The right view of a split shares the colour (it has its own cage and weights).
    if (app.viewer2 && d.color !== shown.color) app.viewer2.setColor(d.color);
    shown = { ...d };
    app.viewport?.request();
    app.viewport2?.request();
  });
}
