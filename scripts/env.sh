# Sourced by the other scripts: tool paths and settings shared by set-up, build and test.
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ROOT
export PATH="$ROOT/scripts/node_modules/.bin:$HOME/.cargo/bin:$PATH"
# trunk's update check needs the network; the build is offline (Trunk.toml).
export TRUNK_SKIP_VERSION_CHECK=true
export CHROMEDRIVER="${CHROMEDRIVER:-/usr/bin/chromedriver}"
export WASM_BINDGEN_TEST_TIMEOUT="${WASM_BINDGEN_TEST_TIMEOUT:-180}"
TRUNK_VERSION=0.21.14
WASM_BINDGEN_VERSION=0.2.130
# Property tests run a fixed sample of the scenario space so CI is repeatable;
# PROPTEST_RNG_SEED=<any u64> explores another.
export PROPTEST_RNG_SEED="${PROPTEST_RNG_SEED:-20261214}"
