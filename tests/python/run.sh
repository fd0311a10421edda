#!/usr/bin/env bash
# The fmpy test suite: a venv at target/venv with the pinned requirements (created if missing),
# the FMU and the native reference helper built by fmu-build, then pytest. Exit 5 (no tests
# collected) is a failure like any other non-zero exit.
set -euo pipefail
source "$(dirname "$0")/venv.sh"
cd "$ROOT"
# The relief_valve wheel, built from this checkout into the same venv, and the valve command
# its tests compare with.
source "$ROOT/python/install.sh"
cargo build --release --bin valve

cargo build --release -p fmu-build --bins
"$TARGET/release/fmu-build" | sed 's/^/FMU: /'

set +e
"$VENV/bin/python" -m pytest -p no:cacheprovider "$ROOT/tests/python" "$@"
status=$?
set -e
if [ "$status" -eq 5 ]; then
  echo "pytest collected no tests: failing" >&2
  exit 1
fi
exit "$status"
