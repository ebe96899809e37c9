#!/usr/bin/env bash
# make redkitchen: the README's "Getting a map" loop on real Kinect frames. Fuses a map from the
# first half of ../shared/data/redkitchen (frames 0-149, 5 s), makes an LCM log of the second
# half (frames 150-299, which are not in the map), localizes that log in the map with
# raymcl-replay, and prints the localizer's error against ground truth next to the error of the
# VO it was given, dead-reckoned from the same start. Skips (exit 0) without the shared data.
#
#   bash scripts/redkitchen.sh [BUILD_DIR]       (REDKITCHEN_VO=icp: also with raymcl-vo's VO)
#
# Why this split: the 300 frames are one hand-held sweep of about 2 m. The first half pans left
# along the counter, the second half turns back across the same counter and then further right,
# so the localized frames look at surfaces the map holds (91 % of the first localized frame's
# pixels within 5 cm of the map), less so as they go on (46 % by the last one): a real map is
# never complete either. Splitting by halves keeps every localized frame 0.3 s or more from
# every map frame; interleaving frames would localize frames that the map was fused from all
# but identical neighbours of.
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BUILD_DIR="${1:-build}"
BIN="$BUILD_DIR/bin"
DATA="${RAYMCL_SHARED_DATA_DIR:-$ROOT/../shared/data}/redkitchen"
if [ ! -f "$DATA/frame-000000.depth.png" ]; then
  echo "redkitchen: no recording at $DATA (the shared data is not on this machine); skipping"
  exit 0
fi
DATA="$(cd "$DATA" && pwd)"
OUT="$BUILD_DIR/redkitchen"
CAMERA=640,480,585,585,320,240
CONFIG="$ROOT/maps/redkitchen/raymcl.yaml"
mkdir -p "$OUT"

echo "== fusing frames 0-149 into a map (TSDF, 1.5 cm voxels; Z up from gravity, floor at z = 0)"
"$BIN/raymcl-map" fuse --frames "$DATA" --intrinsics "$CAMERA" --last 149 \
  --gravity "$DATA/gravity-direction.txt" --out "$OUT/map.ply" --quiet | tee "$OUT/fuse.txt"

echo "== frames 150-299 as a log: depth, ground truth in the map's frame, synthetic VO"
"$BIN/raymcl-import" --frames "$DATA" --intrinsics "$CAMERA" --first 150 \
  --transform "$OUT/map.transform.txt" --vo synthetic --vo-noise-trans 0.027 --vo-noise-rot 1.1 \
  --gt-tum "$OUT/ground_truth.txt" \
  --vo-tum "$OUT/vo.txt" --check-map "$OUT/map.ply" --out-log "$OUT/kitchen.lcm" --quiet \
  | tee "$OUT/import.txt"

# The reference configuration: a narrower likelihood, a fixed particle count, no recovery.
cat > "$OUT/reference.yaml" <<YAML
# scripts/redkitchen.sh: maps/redkitchen/raymcl.yaml with sigma2 0.003, recovery and adaptive off
camera:
  intrinsics: [640, 480, 585.0, 585.0, 320.0, 240.0]
likelihood:
  sigma2: 0.003
filter:
  recovery: false
  adaptive: false
YAML

replay() {  # replay NAME CONFIG LOG: one localization run; its error line goes to $OUT/NAME.txt
  "$BIN/raymcl-replay" --config "$2" --map "$OUT/map.ply" --log "$3" \
    --init-tum "$OUT/ground_truth.txt" --gt "$OUT/ground_truth.txt" \
    --tum-out "$OUT/$1_estimate.txt" --quiet | tee "$OUT/$1.txt"
}
echo "== localizing the log in the map: default configuration (maps/redkitchen/raymcl.yaml)"
replay default "$CONFIG" "$OUT/kitchen.lcm"
echo "== localizing the log in the map: reference (sigma2 0.003, recovery off, adaptive off)"
replay reference "$OUT/reference.yaml" "$OUT/kitchen.lcm"

median() { sed -n 's/.*median \(error \)\{0,1\}\([0-9.]*\) m.*/\2/p' "$1" | head -1; }
if [ "${REDKITCHEN_VO:-}" = icp ]; then
  echo "== the same with raymcl-vo --method icp (depth only: the recording's colour is not registered)"
  "$BIN/raymcl-import" --frames "$DATA" --intrinsics "$CAMERA" --first 150 \
    --transform "$OUT/map.transform.txt" --out-log "$OUT/kitchen_novo.lcm" --quiet > /dev/null
  "$BIN/raymcl-vo" --log "$OUT/kitchen_novo.lcm" --out-log "$OUT/kitchen_icp.lcm" --method icp \
    --intrinsics "$CAMERA" --tum-out "$OUT/icp_vo.txt"
  "$BIN/raymcl-map" transform-poses "$OUT/icp_vo.txt" "$OUT/icp_vo_anchored.txt" \
    --anchor "$OUT/ground_truth.txt" --gt "$OUT/ground_truth.txt" | tee "$OUT/icp_vo_error.txt"
  replay icp_default "$CONFIG" "$OUT/kitchen_icp.lcm"
  replay icp_reference "$OUT/reference.yaml" "$OUT/kitchen_icp.lcm"
fi

triangles=$(sed -n 's/^[^ ]*: \([0-9]*\) triangles.*/\1/p' "$OUT/fuse.txt" | head -1)
echo
echo "== redkitchen: frames 150-299 localized in a map fused from frames 0-149 ($triangles triangles)"
echo "   synthetic VO, dead-reckoned from the first true pose: median error $(median "$OUT/import.txt") m"
echo "   localizer, default configuration:                     median error $(median "$OUT/default.txt") m"
echo "   localizer, reference (sigma2 0.003, no recovery, fixed N): median error $(median "$OUT/reference.txt") m"
if [ "${REDKITCHEN_VO:-}" = icp ]; then
  echo "   raymcl-vo icp, dead-reckoned from the first true pose: median error $(median "$OUT/icp_vo_error.txt") m"
  echo "   localizer on it, default / reference:                 median error $(median "$OUT/icp_default.txt") / $(median "$OUT/icp_reference.txt") m"
fi
echo "   files: $OUT/"
