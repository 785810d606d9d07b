import { defineConfig } from 'vite';
import { serviceWorker } from './web/sw/plugin.ts';

// Content-Security-Policy of the built page: only what the app needs. Scripts, workers, styles and
// the wasm module come from the site itself ('wasm-unsafe-eval' lets it compile WebAssembly, not
// eval JavaScript); fetches go to the site (samples) or, after the user confirms one, to a model
// URL named by a link (any http(s) host, hence the scheme sources); downloads are blob: links
// (navigations, which CSP does not restrict). Added at build time so the dev server's HMR
// websocket keeps working.
export const CSP = [
  "default-src 'self'",
  "script-src 'self' 'wasm-unsafe-eval'",
  "worker-src 'self'",
  "connect-src 'self' https: http:",
  "img-src 'self' data: blob:",
  "style-src 'self'",
  "font-src 'self'",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

const csp = {
  name: 'cagelab-csp',
  apply: 'build' as const,
  transformIndexHtml: (html: string) => html.replace('<head>', `<head>\n  <meta http-equiv="Content-Security-Policy" content="${CSP}" />`),
};

// Static site: relative asset paths so `dist/` works from any static host or sub-folder.
export default defineConfig({
  root: 'web',
  base: './',
  publicDir: '../public',
  // sw.js: offline after the first visit (build only; `npm run dev` has no service worker).
  plugins: [csp, serviceWorker()],
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022' },
  worker: { format: 'es' },
  server: { host: '127.0.0.1', port: 5173 },
  preview: { host: '127.0.0.1', port: 4173, strictPort: false },
  test: { root: '.', include: ['web/tests/**/*.test.ts'], environment: 'node' },
} as any);
