#!/usr/bin/env bash
# make demo: simulate a walk through the bundled office map with raymcl-sim, localize it with
# raymcl-replay (the daemon's pipeline), print the error against ground truth and draw the
# estimated and true trajectories over the map into build/demo/.
set -euo pipefail
BUILD_DIR="${1:-build}"
BIN="$BUILD_DIR/bin"
OUT="$BUILD_DIR/demo"
MAP=maps/office/office.ply
CONFIG=maps/office/raymcl.yaml
mkdir -p "$OUT"

echo "== raymcl demo: 40 x 30 m office, 30 s hand-held walk at 10 Hz, 640x480 Kinect-noise depth"
"$BIN/raymcl-sim" --map "$MAP" --path tour --frames 300 --rate 10 --seed 7 \
  --vo-noise-trans 0.032 --vo-noise-rot 0.95 --vo-dropout 0.02 \
  --out-log "$OUT/office.lcm" --gt-tum "$OUT/ground_truth.txt"

echo "== localizing with raymcl-replay (a 0.3 m / 5 deg cloud around the first true pose)"
"$BIN/raymcl-replay" --config "$CONFIG" --log "$OUT/office.lcm" \
  --init-tum "$OUT/ground_truth.txt" --gt "$OUT/ground_truth.txt" \
  --tum-out "$OUT/estimate.txt" --out-log "$OUT/raymcl_out.lcm"

echo "== drawing $OUT/trajectory.png"
"$BIN/raymcl-view" map --config "$CONFIG" --tum "$OUT/estimate.txt" --gt "$OUT/ground_truth.txt" \
  --particles-log "$OUT/raymcl_out.lcm" --out "$OUT/trajectory.png"
"$BIN/raymcl-view" depth --config "$CONFIG" --log "$OUT/office.lcm" --init-tum "$OUT/ground_truth.txt" \
  --frame 150 --out "$OUT/depth_frame150.png"
echo "== done: $OUT/trajectory.png, $OUT/depth_frame150.png, $OUT/estimate.txt"
