#!/usr/bin/env bash
# Playwright e2e against the built site. The site is built into its own folder (dist-e2e/) and served
# by Playwright's own preview server on a free port, so `npm start` (dist/, port 8080) can keep running
# in the same clone and several clones can test side by side. Arguments go to `playwright test`
# (e.g. `bash scripts/e2e.sh e2e/viewer.spec.ts --project=webgl2`). E2E_PORT / E2E_DIST override.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
export E2E_DIST="${E2E_DIST:-dist-e2e}"
export E2E_PORT="${E2E_PORT:-$(node scripts/free-port.mjs)}"
bash scripts/build-wasm.sh
# --bypass-lock: Vite refuses a second build of the same project while one runs (e.g. npm start's);
# this one writes to its own folder, so the two cannot clash.
vite build --logLevel warn --bypass-lock --outDir "../$E2E_DIST"
echo "[e2e] $E2E_DIST/ on http://127.0.0.1:$E2E_PORT/"
playwright test "$@"
