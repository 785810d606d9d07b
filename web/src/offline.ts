// Offline support: registers the service worker the build writes (sw.js, see web/sw/) and shows a
// notice with a Reload button when a new version has been installed beside the running one.
// Dev server (`npm run dev`) and browsers without service workers: nothing happens.

/** Register sw.js (built sites only). Call once the page is ready, so the first visit's precache does
 * not compete with the app's own loading. */
export function registerOffline(): void {
  if (!import.meta.env.PROD || !('serviceWorker' in navigator)) return;
  const sw = navigator.serviceWorker;
  let applying = false;
  // The new worker takes over when this tab asked for it: reload so every file comes from one version.
  sw.addEventListener('controllerchange', () => {
    if (applying) location.reload();
  });
  const offer = (waiting: ServiceWorker) => {
    const box = document.getElementById('update');
    const button = document.getElementById('btn-update');
    if (!box || !button) return;
    box.hidden = false;
    button.onclick = () => {
      applying = true;
      waiting.postMessage('skipWaiting');
    };
  };
  sw.register('./sw.js')
    .then((reg) => {
      // A worker that installed while no page used it yet is the first visit: no notice.
      if (reg.waiting && sw.controller) offer(reg.waiting);
      reg.addEventListener('updatefound', () => {
        const w = reg.installing;
        w?.addEventListener('statechange', () => {
          if (w.state === 'installed' && sw.controller) offer(w);
        });
      });
    })
    .catch(() => {
      /* blocked (private mode, file://, policy): the app works online as before */
    });
}
