# Sourced after tests/python/venv.sh: builds the relief_valve wheel (release) from this checkout
# with the pinned maturin and installs it into $VENV, replacing any older build. Sets WHEEL.
WHEELS="$TARGET/wheels"
rm -f "$WHEELS"/relief_valve-*.whl
"$VENV/bin/maturin" build --quiet --release --manifest-path "$ROOT/python/Cargo.toml" \
  --interpreter "$VENV/bin/python" --out "$WHEELS" >&2
WHEEL="$(ls "$WHEELS"/relief_valve-*.whl)"
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps \
  --force-reinstall "$WHEEL"
