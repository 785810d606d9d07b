// Narrow screens (phones, see the max-width media query in style.css): the Panels button opens
// and closes the panel drawer, and a Play button on the view mirrors the Animator's, so a share-link
// recipient can play the animation without opening the drawer.

const $ = (id: string) => document.getElementById(id) as HTMLElement;

export function setupNarrow(): void {
  const app = $('app');
  const toggle = $('btn-panels');
  const setOpen = (open: boolean) => {
    app.dataset.drawer = open ? 'open' : 'closed';
    toggle.setAttribute('aria-expanded', String(open));
    toggle.textContent = open ? 'Close panels' : 'Panels';
  };
  setOpen(false);
  toggle.addEventListener('click', () => setOpen(app.dataset.drawer !== 'open'));
  // A touch on the view closes the drawer (it covers most of a phone's screen).
  $('viewport').addEventListener('pointerdown', () => setOpen(false));
  document.addEventListener('keydown', (e) => {
    if (e.key === 'Escape' && app.dataset.drawer === 'open') setOpen(false);
  });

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
