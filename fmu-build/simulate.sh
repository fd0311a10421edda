#!/usr/bin/env bash
# The main job: build target/fmu/ReliefValve.fmu, then simulate it with fmpy (Co-Simulation,
# the default experiment 0 → 20 with output interval 1e-3) and write the result beside it.
# Extra arguments go to the simulation: --fmi-type ModelExchange, --stop-time T, --q Q.
set -euo pipefail
source "$(dirname "$0")/../tests/python/venv.sh"
cd "$ROOT"
cargo build --release -q -p fmu-build --bins
FMU="$("$TARGET/release/fmu-build")"
"$VENV/bin/python" "$ROOT/fmu-build/simulate.py" "$FMU" "$@"
