#!/usr/bin/env bash
# Benchmark of the continuation (issue 10): two families of a few hundred points each, with the
# exact Jacobian at every point. Prints points, map evaluations, wall time and rates. A
# benchmark, not a test: it asserts nothing about speed.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
valve=target/release/valve
run() {
  local name=$1; shift
  "$valve" continue --doublings 0 "$@" | python3 -c "
import json, sys
d = json.load(sys.stdin)
bs = d['branches']
t = d['wall_time_s']
points = sum(b['points'] for b in bs)
evaluations = sum(b['evaluations'] for b in bs)
print(f\"$name: {points} points, {evaluations} map evaluations, {t:.2f} s, \"
      f\"{points / t:.0f} points/s, {1e3 * t / evaluations:.2f} ms/evaluation, \"
      f\"grazings {sum(b['grazings'] for b in bs)}, stop {bs[-1]['stop']['status']}\")
"
}
# Complete chatter below the border (superstable orbits, about 90 impacts at the end).
run "complete chatter, q 0.014 -> 0.020" --from 0.014 --to 0.020 --step 1e-4 --step-max 1e-4
# Incomplete chatter above the border (42 impacts per return), through the first period doubling.
run "incomplete chatter, q 0.0201 -> 0.020103" --from 0.0201 --to 0.020103 --step 3e-8 --step-max 3e-8
# Across grazings on fixed itineraries (42 -> 38 impacts per period, four nonsmooth folds).
run "across grazings, q 0.0201 -> 0.0202" --from 0.0201 --to 0.0202 --through-grazings --step 3e-8 --step-max 3e-7 --step-min 1e-13 --max-points 20000
# From complete chatter with the default steps: the plain branch to the border, handed over at the
# first change in the impacts, four located grazings, then stopped where a second flight reaches
# the seat while one is held (named; status failed).
run "from complete chatter across grazings, q 0.0195 -> 0.0202, default steps" --from 0.0195 --to 0.0202 --through-grazings || true
