#!/usr/bin/env bash
# Every check of the project, as CI runs it: formatting, lints, the Rust tests, and the
# fmpy tests of the built FMU (which set up their own Python environment).
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets --release -- -D warnings
echo "== cargo test"
cargo test --workspace --release
if [ -f tests/python/run.sh ]; then
  echo "== fmpy tests"
  bash tests/python/run.sh
fi
