#!/usr/bin/env bash
# Build whatever is missing, then serve dist/ on 127.0.0.1 and print the URL.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
source scripts/env.sh
PORT="${PORT:-8080}"
echo
echo "  CageLab Web: http://127.0.0.1:${PORT}/"
echo
exec vite preview --host 127.0.0.1 --port "$PORT" --strictPort
