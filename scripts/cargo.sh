#!/usr/bin/env bash
# cargo with the project's environment (shared target dir, PATH).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
exec cargo "$@"
