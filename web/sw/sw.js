// CageLab Web service worker: after the first visit the app opens and works with no network.
// `VERSION` and `FILES` are written above this line at build time (web/sw/plugin.ts): the cache name
// changes whenever any built file changes, so a deploy installs a new cache beside the old one; the page
// shows an update notice and the new worker takes over only when the user reloads through it.
/* global VERSION, FILES */
const CACHE = `cagelab-${VERSION}`;
const scope = new URL(self.registration.scope);
const INDEX = new URL('index.html', scope).href;

self.addEventListener('install', (event) => {
  // Every file or none: a half-filled cache would open offline and then fail on the wasm module.
  event.waitUntil(caches.open(CACHE).then((c) => c.addAll(FILES.map((f) => new URL(f, scope).href))));
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches
      .keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith('cagelab-') && k !== CACHE).map((k) => caches.delete(k))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener('message', (event) => {
  if (event.data === 'skipWaiting') self.skipWaiting();
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== scope.origin || !url.href.startsWith(scope.href)) return;
  // The app page itself (any query; the share-link fragment never reaches here) is the cached index.
  const isPage = req.mode === 'navigate' && (url.pathname === scope.pathname || url.href.split('?')[0] === INDEX);
  event.respondWith(
    caches
      .open(CACHE)
      // ignoreVary: servers send `Vary: Origin`, and the precache requests had no Origin header
      // while module scripts do.
      .then((c) => c.match(isPage ? INDEX : req, { ignoreSearch: true, ignoreVary: true }))
      .then((hit) => hit ?? fetch(req)),
  );
});
