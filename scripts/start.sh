#!/usr/bin/env bash
# Build whatever is missing, then serve dist/ on 127.0.0.1 and print the URL.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
source scripts/env.sh
# The first free port from 8080 unless PORT is given (a second clone serving gets 8081).
PORT="${PORT:-$(node scripts/free-port.mjs 8080)}"
echo
echo "  CageLab Web: http://127.0.0.1:${PORT}/"
echo
exec vite preview --host 127.0.0.1 --port "$PORT" --strictPort
