// The first-visit hint at the top of the side panel (so the view never changes size): what to do
// next, updated as the user goes. Hidden for good once the user has an animation or closes it
// (remembered in localStorage).

import type { App } from '../app/context';
import { nextStep } from '../app/next-step';
import { $ } from '../app/ui';

const DONE_KEY = 'cagelab-next-step-done';

function remembered(): boolean {
  try {
    return localStorage.getItem(DONE_KEY) === '1';
  } catch {
    return false;
  }
}

function remember(): void {
  try {
    localStorage.setItem(DONE_KEY, '1');
  } catch {
    // storage unavailable: the hint just comes back next time
  }
}

export function mount(app: App): void {
  const box = $('next-step');
  const text = $('next-step-text');
  let done = remembered();
  const posed = (): boolean => {
    const rest = app.store.state.cage?.parsed.positions;
    const p = app.store.state.pose;
    if (!rest || p.length !== rest.length) return false;
    for (let i = 0; i < rest.length; i++) if (p[i] !== rest[i]) return true;
    return false;
  };
  const update = (): void => {
    const s = app.store.state;
    const step = done ? null : nextStep({
      model: !!s.model,
      cage: !!s.cage,
      bound: s.coords !== 'none' && !!s.weights[s.coords],
      posed: posed(),
      keys: s.project.anim.keys.length,
    });
    if (step === null && s.project.anim.keys.length >= 2 && !done) {
      done = true;
      remember();
    }
    box.hidden = step === null;
    text.textContent = step ?? '';
  };
  $('next-step-close').addEventListener('click', () => {
    done = true;
    remember();
    update();
  });
  app.store.subscribe(['model', 'cage', 'coords', 'weights', 'edits', 'pose', 'project'], update);
  update();
}
