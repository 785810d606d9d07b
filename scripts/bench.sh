#!/usr/bin/env bash
# Benchmarks: print figures (never asserted). Rust Criterion benches and examples, then the
# browser bench spec.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
source scripts/env.sh
cargo bench -p cagelab-mesh
for b in core/*/benches; do :; done
cargo bench -p cagelab-coords || true
bash scripts/build-wasm.sh
vite build --logLevel warn
playwright test bench --reporter=list
