#!/usr/bin/env bash
# Build whatever is missing, then serve dist/ on 127.0.0.1 and print the URL.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
source scripts/env.sh
if [ -n "${PORT:-}" ]; then
  echo
  echo "  CageLab Web: http://127.0.0.1:${PORT}/"
  echo
  exec vite preview --host 127.0.0.1 --port "$PORT" --strictPort
fi
# No PORT: 8080, or the next free port (Vite moves on when one is taken, also when two clones start
# at the same moment); Vite prints the URL.
exec vite preview --host 127.0.0.1 --port 8080
