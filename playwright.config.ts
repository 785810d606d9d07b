import { defineConfig } from '@playwright/test';

// Headless Debian Chromium (never a downloaded browser). Two projects: WebGL2 on SwiftShader,
// and WebGPU on SwiftShader's Vulkan ICD.
const base = [
  '--no-sandbox',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
  '--disable-quic',
];
const PORT = Number(process.env.E2E_PORT ?? 4317);
// The built site to serve: scripts/e2e.sh (npm test) builds into dist-e2e/ so a running `npm start`
// keeps its dist/; a plain `vite build && playwright test` serves dist/.
const DIST = process.env.E2E_DIST ?? 'dist';

export default defineConfig({
  testDir: 'e2e',
  timeout: 120_000,
  expect: { timeout: 30_000 },
  fullyParallel: false,
  workers: 1,
  retries: 0,
  reporter: [['list']],
  use: {
    baseURL: `http://127.0.0.1:${PORT}/`,
    viewport: { width: 1100, height: 720 },
    deviceScaleFactor: 1,
  },
  webServer: {
    // --bypass-lock: Vite allows one preview per project; this one has its own port (and folder), so it
    // runs beside `npm start`'s.
    command: `node_modules/.bin/vite preview --bypass-lock --outDir ../${DIST} --host 127.0.0.1 --port ${PORT} --strictPort`,
    url: `http://127.0.0.1:${PORT}/`,
    reuseExistingServer: false,
    timeout: 60_000,
  },
  projects: [
    {
      name: 'webgl2',
      use: {
        browserName: 'chromium',
        launchOptions: { executablePath: '/usr/bin/chromium', args: [...base, '--enable-unsafe-swiftshader'] },
      },
    },
    {
      name: 'webgpu',
      use: {
        browserName: 'chromium',
        launchOptions: {
          executablePath: '/usr/bin/chromium',
          args: [...base, '--enable-unsafe-webgpu', '--use-angle=vulkan', '--enable-features=Vulkan'],
          env: { ...process.env, VK_ICD_FILENAMES: '/usr/lib/chromium/vk_swiftshader_icd.json' } as Record<string, string>,
        },
      },
    },
  ],
});
