#!/usr/bin/env bash
# Check that `npm start` and `npm test`'s e2e part run at the same time, in this clone and in a
# second clone beside it: two app servers (scripts/start.sh) and two Playwright runs
# (scripts/e2e.sh, one small spec each) started together; every server must answer and every
# e2e run must pass. The second clone is a temporary git worktree of HEAD that borrows this
# clone's node_modules and built wasm (web/pkg), so nothing is rebuilt from scratch.
# Usage: bash scripts/check-side-by-side.sh [spec] (default e2e/viewer.spec.ts, webgl2 project).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/env.sh
export NO_COLOR=1   # plain URLs in the servers' output
SPEC="${1:-e2e/viewer.spec.ts}"
ROOT_A="$PWD"
ROOT_B="$(mktemp -d)/clone-b"
LOGS="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -- "-$p" 2>/dev/null || kill "$p" 2>/dev/null || true; done
  git -C "$ROOT_A" worktree remove --force "$ROOT_B" 2>/dev/null || true
}
trap cleanup EXIT

[ -f web/pkg/cagelab_web_bg.wasm ] || bash scripts/build-wasm.sh
git worktree add --detach -q "$ROOT_B" HEAD
# A hard-linked copy of node_modules (never a symlink: an npm ci in the copy would empty this
# clone's), and the lock file's time, so setup sees node_modules as current and installs nothing.
cp -al "$ROOT_A/node_modules" "$ROOT_B/node_modules"
touch -r "$ROOT_A/package-lock.json" "$ROOT_B/package-lock.json"
cp -a web/pkg "$ROOT_B/web/pkg"
touch "$ROOT_B/web/pkg/.built-from"   # the same sources: no wasm rebuild in the copy

for r in "$ROOT_A" "$ROOT_B"; do
  n=$(basename "$r")
  # Own process groups, so cleanup stops each server with its children.
  setsid bash "$r/scripts/start.sh" > "$LOGS/start-$n.log" 2>&1 &
  pids+=($!)
  setsid bash "$r/scripts/e2e.sh" "$SPEC" --project=webgl2 > "$LOGS/e2e-$n.log" 2>&1 &
  pids+=($!)
done

status=0
seen=""
for r in "$ROOT_A" "$ROOT_B"; do
  n=$(basename "$r")
  url=""
  for _ in $(seq 1 240); do
    url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$LOGS/start-$n.log" | head -1 || true)
    [ -n "$url" ] && curl -sf "$url" > /dev/null && break
    url=""
    sleep 1
  done
  if [ -n "$url" ] && [ "$url" = "$seen" ]; then
    echo "[check] npm start in $n claims $url, which the other clone serves" >&2; status=1
  elif [ -n "$url" ] && ! kill -0 "${pids[$([ "$r" = "$ROOT_A" ] && echo 0 || echo 2)]}" 2>/dev/null; then
    echo "[check] npm start in $n exited:" >&2; tail -5 "$LOGS/start-$n.log" >&2; status=1
  elif [ -n "$url" ]; then echo "[check] npm start in $n answers at $url"; seen="$url"; else echo "[check] npm start in $n did not answer" >&2; tail -5 "$LOGS/start-$n.log" >&2; status=1; fi
done
names=("$(basename "$ROOT_A")" "$(basename "$ROOT_B")")
for k in 0 1; do
  n="${names[$k]}"
  if wait "${pids[$((2 * k + 1))]}"; then
    echo "[check] e2e in $n passed ($(grep -Eo '[0-9]+ passed' "$LOGS/e2e-$n.log" | tail -1), $(grep -o 'http://127.0.0.1:[0-9]*/' "$LOGS/e2e-$n.log" | head -1))"
  else
    echo "[check] e2e in $n failed:" >&2
    tail -20 "$LOGS/e2e-$n.log" >&2
    status=1
  fi
done
exit $status
