#!/usr/bin/env bash
# Every test: Rust (unit + integration + doc), TypeScript unit tests, type check, and Playwright
# e2e in headless Debian Chromium against the built static site.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
source scripts/env.sh

echo "== Rust tests =="
cargo test --workspace
echo "== TypeScript type check =="
bash scripts/build-wasm.sh   # the front end imports the wasm bindings' types
tsc --noEmit -p .
echo "== TypeScript unit tests =="
vitest run
echo "== e2e (Playwright, headless Chromium) =="
bash scripts/e2e.sh
