#!/usr/bin/env bash
# The main job: build target/fmu/ReliefValve.fmu (and ReliefValve-fmi3.fmu), then simulate one
# with fmpy (Co-Simulation, the default experiment 0 → 20 with output interval 1e-3) and write
# the result beside it. `--fmi3` first picks the FMI 3.0 FMU; other arguments go to the
# simulation: --fmi-type ModelExchange, --stop-time T, --q Q.
set -euo pipefail
source "$(dirname "$0")/../tests/python/venv.sh"
cd "$ROOT"
pick=0
if [ "${1:-}" = "--fmi3" ]; then
  pick=1
  shift
fi
cargo build --release -q -p fmu-build --bins
mapfile -t fmus < <("$TARGET/release/fmu-build")
"$VENV/bin/python" "$ROOT/fmu-build/simulate.py" "${fmus[$pick]}" "$@"
