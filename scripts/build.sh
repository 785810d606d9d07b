#!/usr/bin/env bash
# Build the static site into dist/ (relative paths; works from any static host).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
source scripts/env.sh
bash scripts/build-wasm.sh
echo "[build] vite build"
vite build --logLevel warn
echo "[build] dist/ ready ($(du -sh dist | cut -f1))"
