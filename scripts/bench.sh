#!/usr/bin/env bash
# Benchmarks: print figures, never assert them. Criterion benches, the per-model example
# tables (field, skeleton), then the browser bench spec (parse, frame time, bind).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --browser
source scripts/env.sh
cargo bench -p cagelab-mesh
cargo bench -p cagelab-coords
cargo run --release -p cagelab-field --example field_bench
cargo run --release -p cagelab-skeleton --example auto_bench
bash scripts/build-wasm.sh
vite build --logLevel warn
playwright test bench --reporter=list
