// Narrow screens (phones, see the max-width media query in style.css): the Panels button opens
// and closes the panel drawer, and a Play button on the view mirrors the Animator's, so a share-link
// recipient can play the animation without opening the drawer.

import type { Store } from './app/store';

const $ = (id: string) => document.getElementById(id) as HTMLElement;

/** The drawer is store.drawer (Esc closes it: the 'drawer-close' action). */
export function setupNarrow(store: Store): void {
  const app = $('app');
  const toggle = $('btn-panels');
  const show = (open: boolean) => {
    app.dataset.drawer = open ? 'open' : 'closed';
    toggle.setAttribute('aria-expanded', String(open));
    toggle.textContent = open ? 'Close panels' : 'Panels';
  };
  show(store.state.drawer);
  store.subscribe(['drawer'], (s) => show(s.drawer));
  toggle.addEventListener('click', () => store.set({ drawer: !store.state.drawer }));
  // A touch on the view closes the drawer (it covers most of a phone's screen).
  $('viewport').addEventListener('pointerdown', () => store.state.drawer && store.set({ drawer: false }));

  const play = $('btn-play') as HTMLButtonElement;
  const fab = $('fab-play') as HTMLButtonElement;
  const sync = () => {
    fab.hidden = play.disabled;
    fab.textContent = play.textContent;
    fab.setAttribute('aria-label', `${play.textContent} the animation`);
  };
  new MutationObserver(sync).observe(play, { attributes: true, attributeFilter: ['disabled'], childList: true, characterData: true, subtree: true });
  sync();
  fab.addEventListener('pointerdown', (e) => e.stopPropagation());
  fab.addEventListener('click', () => play.click());
}
