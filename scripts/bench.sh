#!/usr/bin/env bash
# The speed and size figures of the README, in one run:
#   1. `brakevib bench` natively (release build),
#   2. the same chain in headless Chromium (the release page's wasm),
#   3. the release wasm's size, raw and gzipped.
#   4. the page's latency after a slider move (scripts/latency.mjs),
#   5. the page's map on 1, 2 and 4 workers (scripts/map_bench.mjs).
# Usage: scripts/bench.sh [QUERY] [REPEAT]   e.g. scripts/bench.sh preset=paper-composite 300
set -euo pipefail
source "$(dirname "$0")/env.sh"
cd "$ROOT"
bash scripts/setup.sh --browser >/dev/null
query="${1:-preset=paper-cast-iron}"
repeat="${2:-300}"
args=()
IFS='&' read -ra parts <<<"$query"
for p in "${parts[@]}"; do
  case "$p" in
    preset=*) args+=(--preset "${p#preset=}") ;;
    *=*) args+=(--set "$p") ;;
  esac
done
cargo build --release --quiet
native=$(target/release/brakevib bench "${args[@]}" --repeat "$repeat")
trunk build --release >/dev/null 2>&1
wasm=$(node scripts/wasm_bench.mjs dist "$query" "$repeat")
file=$(ls dist/*_bg.wasm)
raw=$(stat -c %s "$file")
gz=$(gzip -9 -c "$file" | wc -c)
python3 - "$native" "$wasm" "$raw" "$gz" "$query" <<'PY'
import json, sys
n, w = json.loads(sys.argv[1]), json.loads(sys.argv[2])
raw, gz, q = int(sys.argv[3]), int(sys.argv[4]), sys.argv[5]
if "error" in w:
    sys.exit("wasm bench failed: " + w["error"])
print(f"scenario: {q}; {n['repeat']} runs; ODE {n['steps_accepted']} accepted / {n['steps_rejected']} rejected steps, {n['rhs_evaluations']} RHS, {n['samples']} samples")
print(f"{'median [ms]':<52}{'native':>10}{'Chromium':>10}")
rows = [("whole chain (every stage)", n["chain"], w["chain"]), ("whole chain (modal reused)", n["chain_modal_cached"], w["chain_modal_cached"])]
rows += [(f"  {k}", n["stages"][k], w["stages"][k]) for k in ["brake", "ode", "spectrum", "modal", "views", "resonance"]]
rows += [(f"move {m['key']} in {m['view']} (target {m['target_ms']:g})", m["time"], wm["time"]) for m, wm in zip(n["slider_moves"], w["slider_moves"])]
for name, a, b in rows:
    print(f"{name:<52}{a['median_ms']:>10.3f}{b['median_ms']:>10.3f}")
print(f"release wasm: {raw/1024:.0f} KiB raw, {gz/1024:.0f} KiB gzipped")
print("(Chromium's performance.now() is coarsened to 0.1 ms; medians over many runs)")
PY
# The speed suite of stick–slip, the stability map, the spectrogram and mode coupling.
native_suite=$(target/release/brakevib suite --repeat 50)
wasm_suite=$(BENCH_SUITE=1 node scripts/wasm_bench.mjs dist "" 50)
python3 - "$native_suite" "$wasm_suite" <<'PY'
import json, sys
n, w = json.loads(sys.argv[1]), json.loads(sys.argv[2])
if "error" in w:
    sys.exit("wasm suite failed: " + w["error"])
print(f"\n{'suite case':<18}{'native [ms]':>12}{'Chromium [ms]':>15}{'target':>10}  detail (native | Chromium)")
for a, b in zip(n["cases"], w["cases"]):
    tgt = a["target"]
    if a["name"] == "event-overhead":
        d = lambda c: f"overhead {dict(c['detail'])['overhead']*100:+.0f} %"
        print(f"{a['name']:<18}{a['time']['median_ms']:>12.2f}{b['time']['median_ms']:>15.2f}{'≤ +20 %':>10}  {d(a)} | {d(b)}")
        continue
    tw = b["target"]
    t = f"{tgt:g}" if tgt == tw else f"{tgt:g}/{tw:g}"
    det = lambda c: ", ".join(f"{k} {v:g}" for k, v in c["detail"])
    print(f"{a['name']:<18}{a['time']['median_ms']:>12.2f}{b['time']['median_ms']:>15.2f}{t:>10}  {det(a)} | {det(b)}")
PY
# The page's answer to a slider, as a user feels it: busy time after an input event,
# long tasks, the first result after navigation (printed, not asserted).
echo
echo "page latency (desktop 1400 × 900, stiffness slider, 40 moves):"
node scripts/latency.mjs dist 40
# The page's 32 × 32 map on its workers (1, 2 and 4), with the main thread's long tasks.
echo
echo "page map on workers (the suite's map-32x32, three runs each):"
node scripts/map_bench.mjs dist 3 1,2,4
