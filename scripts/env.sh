# Sourced by the other scripts: toolchain paths and the shared cargo target dir.
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
# A target dir outside the clone keeps rebuilds fast across fresh clones (CI) and still works when empty.
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$HOME/.cache/cagelab/target}"
export PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1
