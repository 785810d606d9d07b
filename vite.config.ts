import { defineConfig } from 'vite';
import { serviceWorker } from './web/sw/plugin.ts';

// Static site: relative asset paths so `dist/` works from any static host or sub-folder.
export default defineConfig({
  root: 'web',
  base: './',
  publicDir: '../public',
  // sw.js: offline after the first visit (build only; `npm run dev` has no service worker).
  plugins: [serviceWorker()],
  build: { outDir: '../dist', emptyOutDir: true, target: 'es2022' },
  worker: { format: 'es' },
  server: { host: '127.0.0.1', port: 5173 },
  preview: { host: '127.0.0.1', port: 4173, strictPort: false },
  test: { root: '.', include: ['web/tests/**/*.test.ts'], environment: 'node' },
} as any);
