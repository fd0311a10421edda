#!/usr/bin/env bash
# The fmpy test suite: a venv at target/venv with the pinned requirements (created if missing),
# the FMU and the native reference helper built by fmu-build, then pytest. Exit 5 (no tests
# collected) is a failure like any other non-zero exit.
set -euo pipefail
cd "$(dirname "$0")/../.."
ROOT="$PWD"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
VENV="$TARGET/venv"
REQ="$ROOT/tests/python/requirements.txt"

if [ ! -x "$VENV/bin/python" ] || ! cmp -s "$REQ" "$VENV/requirements.installed"; then
  python3 -m venv "$VENV"
  "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check -r "$REQ"
  cp "$REQ" "$VENV/requirements.installed"
fi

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
