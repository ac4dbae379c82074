#!/usr/bin/env bash
# Fuzzes the scenario parsers (URL query, --set KEY=VALUE) with cargo fuzz.
#   scripts/fuzz.sh smoke       # 20 s, as in scripts/test.sh
#   scripts/fuzz.sh [SECONDS]   # a longer run, default 600 s
# cargo fuzz needs nightly flags; RUSTC_BOOTSTRAP=1 lets the stable toolchain take them.
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
FUZZ_VERSION=0.13.2
if ! cargo fuzz --version 2>/dev/null | grep -q "cargo-fuzz $FUZZ_VERSION"; then
  echo "fuzz: installing cargo-fuzz $FUZZ_VERSION"
  cargo install --locked "cargo-fuzz@$FUZZ_VERSION"
fi
secs="${1:-600}"
[ "$secs" = smoke ] && secs=20
mkdir -p scripts/fuzz/corpus/parse
# Seeds: a link and a few --set pairs.
printf 'preset=paper-composite&stiffness_n_m=1e6&damping_ns_m=50' > scripts/fuzz/corpus/parse/seed-query
printf 'stiffness_n_m=6.604e5\ndamping_ratio=0.02\nmaterial=composite' > scripts/fuzz/corpus/parse/seed-pairs
RUSTC_BOOTSTRAP=1 cargo fuzz run --fuzz-dir scripts/fuzz parse scripts/fuzz/corpus/parse -- \
  -max_total_time="$secs" -max_len=512 -print_final_stats=1 2>&1 | tail -n 15
echo "fuzz: ${secs} s without a crash"
