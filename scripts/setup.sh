#!/usr/bin/env bash
# Idempotent setup: installs only what is missing. `setup.sh --browser` also installs Chromium
# for the e2e tests. Safe to run again; each step is skipped when already satisfied.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh

step() { printf '\033[1m[setup]\033[0m %s\n' "$*"; }
as_root() { if [ "$(id -u)" = 0 ]; then "$@"; elif command -v sudo >/dev/null; then sudo "$@"; else "$@"; fi; }

# One setup at a time per clone: `npm start` and `npm test` started together must not both run npm ci.
exec 8>"${TMPDIR:-/tmp}/cagelab-setup-$(printf %s "$PWD" | cksum | cut -d' ' -f1).lock"
flock 8

command -v cargo >/dev/null || { echo "Rust (cargo) is required: https://rustup.rs" >&2; exit 1; }
command -v npm >/dev/null || { echo "Node.js 20+ with npm is required" >&2; exit 1; }

if ! rustup target list --installed 2>/dev/null | grep -q '^wasm32-unknown-unknown$'; then
  step "rustup target add wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

WB_VERSION=0.2.130
if ! wasm-bindgen --version 2>/dev/null | grep -q "$WB_VERSION"; then
  step "cargo install wasm-bindgen-cli $WB_VERSION (takes ~5 min once)"
  cargo install wasm-bindgen-cli --version "$WB_VERSION"
fi

# npm ci when node_modules is missing or older than the lock file.
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  step "npm ci"
  npm ci --no-audit --no-fund
fi

if [ "${1:-}" = "--browser" ]; then
  if [ ! -x /usr/bin/chromium ]; then
    step "apt-get install chromium chromium-driver"
    as_root apt-get update -qq
    DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq chromium chromium-driver >/dev/null
  fi
fi
step "ready"
