#!/usr/bin/env bash
# Build the wasm module into web/pkg: cargo (size profile) → wasm-bindgen --target web → wasm-opt
# (npm binaryen; Debian's wasm-opt 108 produces a module that fails at run time).
# Skips all steps when web/pkg is newer than every Rust source and manifest.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

OUT=web/pkg
WASM="$OUT/cagelab_web_bg.wasm"
# The stamp is taken when a build starts, so sources edited during a build trigger the next one.
STAMP="$OUT/.built-from"
if [ -f "$WASM" ] && [ -f "$STAMP" ] && [ -z "$(find core .cargo Cargo.toml Cargo.lock -newer "$STAMP" -type f \( -name '*.rs' -o -name '*.toml' -o -name '*.wgsl' -o -name 'Cargo.lock' \) 2>/dev/null | head -1)" ]; then
  echo "[wasm] up to date"
else
  mkdir -p "$OUT"
  touch "$OUT/.build-started"
  echo "[wasm] cargo build (profile wasm)"
  cargo build -p cagelab-wasm --target wasm32-unknown-unknown --profile wasm
  echo "[wasm] wasm-bindgen"
  # The JS module keeps the name cagelab_web (web/pkg/cagelab_web.js), the one the front end imports.
  wasm-bindgen --target web --out-dir "$OUT" --out-name cagelab_web "$CARGO_TARGET_DIR/wasm32-unknown-unknown/wasm/cagelab_wasm.wasm"
  echo "[wasm] wasm-opt -Os"
  node_modules/.bin/wasm-opt -Os --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext \
    --enable-mutable-globals --enable-reference-types --enable-multivalue --enable-simd "$WASM" -o "$WASM.opt"
  mv "$WASM.opt" "$WASM"
  mv "$OUT/.build-started" "$STAMP"
fi
raw=$(stat -c %s "$WASM")
gz=$(gzip -9 -c "$WASM" | wc -c)
awk -v f="$WASM" -v r="$raw" -v g="$gz" 'BEGIN { printf "[wasm] %s: %.2f MB raw, %.2f MB gzipped\n", f, r / 1048576, g / 1048576 }'
