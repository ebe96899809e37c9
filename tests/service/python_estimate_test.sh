#!/usr/bin/env bash
# Python decodes RAYMCL_ESTIMATE (issue 4): a venv with PyPI's lcm is made in the build tree on
# first use; without network or pip the test is skipped (exit 77), or fails under CI=true
# (nothing is skipped quietly in CI).
set -euo pipefail
skip() { if [ "${CI:-}" = true ]; then exit 1; fi; exit 77; }
BUILD="$1"; SRC="$2"
VENV="$BUILD/venv-lcm"
if ! "$VENV/bin/python" -c "import lcm" 2>/dev/null; then
  python3 -m venv "$VENV" >/dev/null 2>&1 || { echo "SKIP: python3 -m venv unavailable"; skip; }
  timeout 300 "$VENV/bin/pip" install -q "lcm>=1.5" >/dev/null 2>&1 || { echo "SKIP: cannot pip install lcm"; skip; }
fi
DIR="$(mktemp -d)"; trap 'rm -rf "$DIR"' EXIT
INTR=320,240,262.5,262.5,159.5,119.5
"$BUILD/bin/raymcl-sim" --map "$SRC/maps/room/room.ply" --path tour --frames 30 --seed 2 \
  --intrinsics $INTR --no-rgb --quiet --out-log "$DIR/sim.lcm" --gt-tum "$DIR/gt.txt"
"$BUILD/bin/raymcl-replay" --config "$SRC/maps/room/raymcl.yaml" --intrinsics $INTR --quiet \
  --log "$DIR/sim.lcm" --init-tum "$DIR/gt.txt" --particles 300 --tum-out "$DIR/est.txt" --out-log "$DIR/out.lcm"
"$VENV/bin/python" "$SRC/tests/service/decode_estimates.py" --python-dir "$BUILD/lcmtypes/python" \
  --log "$DIR/out.lcm" --tum "$DIR/est.txt" --frames 30
