#!/usr/bin/env bash
# Sets everything up and runs every check: format, lints (native and wasm32), native
# tests (unit, closed forms, CLI, properties, doc tests), the numeric tests again in
# wasm32 under Node, the browser tests in headless Chromium, the trunk build and the
# end-to-end test of dist/ in Chromium, and a short fuzz run.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
bash scripts/setup.sh --browser

step() { echo; echo "== $*"; }
step "format";                       cargo fmt --all --check
step "clippy (native)";              cargo clippy --workspace --all-targets --quiet -- -D warnings
step "clippy (wasm32)";              cargo clippy --workspace --target wasm32-unknown-unknown --lib --bins --tests --quiet -- -D warnings
step "native tests";                 cargo test --workspace
step "numeric tests in wasm32 (Node)"; cargo test --target wasm32-unknown-unknown --test numerics --test compensator --test mode_coupling
step "browser tests (headless Chromium)"; cargo test --target wasm32-unknown-unknown --test web
step "trunk build";                  trunk build --release
step "end-to-end (dist/ in Chromium)"; node tests/e2e/e2e.mjs dist
if [ -x scripts/fuzz.sh ]; then step "fuzz smoke"; bash scripts/fuzz.sh smoke; fi
echo
echo "all checks passed"
