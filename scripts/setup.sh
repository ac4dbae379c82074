#!/usr/bin/env bash
# Installs everything brakevib needs to build, serve and test; skips what is already
# there at the right version, so a second run takes seconds.
#   scripts/setup.sh            # build tools (wasm target, trunk, wasm-bindgen, wasm-opt)
#   scripts/setup.sh --browser  # also Chromium, ChromeDriver and playwright-core for tests
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
browser=no
[ "${1:-}" = "--browser" ] && browser=yes
say() { echo "setup: $*"; }

as_root() { if [ "$(id -u)" = 0 ]; then "$@"; else sudo "$@"; fi; }
apt_install() {
  say "installing Debian packages: $*"
  as_root apt-get update -qq
  DEBIAN_FRONTEND=noninteractive as_root apt-get install -y -qq "$@" >/dev/null
}

command -v cargo >/dev/null || { echo "setup: cargo not found (install Rust with rustup)"; exit 1; }
command -v python3 >/dev/null || apt_install python3
command -v npm >/dev/null || apt_install nodejs npm

if rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "wasm32-unknown-unknown target present"
else
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if trunk --version 2>/dev/null | grep -qx "trunk $TRUNK_VERSION"; then
  say "trunk $TRUNK_VERSION present"
else
  say "installing trunk $TRUNK_VERSION (about 9 minutes the first time)"
  # --locked: without it the build of trunk 0.21 fails on lightningcss.
  cargo install --locked "trunk@$TRUNK_VERSION"
fi

if wasm-bindgen --version 2>/dev/null | grep -qx "wasm-bindgen $WASM_BINDGEN_VERSION" \
   && command -v wasm-bindgen-test-runner >/dev/null; then
  say "wasm-bindgen-cli $WASM_BINDGEN_VERSION present"
else
  say "installing wasm-bindgen-cli $WASM_BINDGEN_VERSION (about 8 minutes the first time)"
  # Not --locked: its lockfile names a crate version the registry lacks.
  cargo install --force "wasm-bindgen-cli@$WASM_BINDGEN_VERSION"
fi

# binaryen 132 (wasm-opt) and playwright-core, pinned by scripts/package-lock.json.
if [ -x scripts/node_modules/.bin/wasm-opt ] && scripts/node_modules/.bin/wasm-opt --version | grep -q "version 132" \
   && [ -f scripts/node_modules/playwright-core/package.json ]; then
  say "wasm-opt 132 and playwright-core present"
else
  say "installing wasm-opt (binaryen 132) and playwright-core from npm"
  (cd scripts && npm ci --no-audit --no-fund --loglevel=error)
fi

if [ "$browser" = yes ]; then
  if [ -x /usr/bin/chromium ] && [ -x /usr/bin/chromedriver ]; then
    say "chromium and chromedriver present"
  else
    apt_install chromium chromium-driver
  fi
fi

say "fetching crates (the build itself runs offline)"
cargo fetch --quiet
say "done"
