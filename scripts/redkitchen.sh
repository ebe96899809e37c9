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

# The default configuration: only the camera of 7-Scenes, every other key at its default.
cat > "$OUT/default.yaml" <<YAML
# scripts/redkitchen.sh: the defaults with the 7-Scenes depth camera
camera:
  intrinsics: [640, 480, 585.0, 585.0, 320.0, 240.0]
YAML

replay() {  # replay NAME CONFIG LOG [PREFIX]: one localization run in the map $OUT/PREFIXmap.ply
  # with the truth $OUT/PREFIXground_truth.txt; its error line goes to $OUT/NAME.txt
  "$BIN/raymcl-replay" --config "$2" --map "$OUT/${4:-}map.ply" --log "$3" \
    --init-tum "$OUT/${4:-}ground_truth.txt" --gt "$OUT/${4:-}ground_truth.txt" \
    --tum-out "$OUT/$1_estimate.txt" --quiet | tee "$OUT/$1.txt"
}
echo "== localizing the log in the map: default configuration"
replay default "$OUT/default.yaml" "$OUT/kitchen.lcm"
echo "== localizing the log in the map: real-depth calibration (maps/redkitchen/raymcl.yaml)"
replay real "$CONFIG" "$OUT/kitchen.lcm"

median() { sed -n 's/.*median \(error \)\{0,1\}\([0-9.]*\) m.*/\2/p' "$1" | head -1; }
if [ "${REDKITCHEN_VO:-}" = icp ]; then
  echo "== the same with raymcl-vo --method icp (depth only: the recording's colour is not registered)"
  "$BIN/raymcl-import" --frames "$DATA" --intrinsics "$CAMERA" --first 150 \
    --transform "$OUT/map.transform.txt" --out-log "$OUT/kitchen_novo.lcm" --quiet > /dev/null
  "$BIN/raymcl-vo" --log "$OUT/kitchen_novo.lcm" --out-log "$OUT/kitchen_icp.lcm" --method icp \
    --intrinsics "$CAMERA" --tum-out "$OUT/icp_vo.txt"
  "$BIN/raymcl-map" transform-poses "$OUT/icp_vo.txt" "$OUT/icp_vo_anchored.txt" \
    --anchor "$OUT/ground_truth.txt" --gt "$OUT/ground_truth.txt" | tee "$OUT/icp_vo_error.txt"
  replay icp_default "$OUT/default.yaml" "$OUT/kitchen_icp.lcm"
  replay icp_real "$CONFIG" "$OUT/kitchen_icp.lcm"
fi

# The second split: the map from both ends of the sweep (frames 0-74 and 225-299), the middle
# (85-214) localized in it. Every localized frame is 0.33 s or more from every map frame, and
# the map covers what the middle looks at far better than the first half covers the second.
echo "== second split: a map of frames 0-74 and 225-299, frames 85-214 localized in it"
ENDS="$OUT/ends_frames"
rm -rf "$ENDS" && mkdir -p "$ENDS"
ln -s "$DATA/camera-intrinsics.txt" "$ENDS/"
# The 7-Scenes reader wants consecutive numbers: 225-299 become 75-149 (the poses are absolute,
# only the frame times change, and fusion does not use them).
k=0
for i in $(seq 0 74) $(seq 225 299); do
  for f in "$DATA"/frame-$(printf %06d "$i").*; do
    ln -s "$f" "$ENDS/frame-$(printf %06d "$k").${f##*/frame-??????.}"
  done
  k=$((k + 1))
done
"$BIN/raymcl-map" fuse --frames "$ENDS" --intrinsics "$CAMERA" \
  --gravity "$DATA/gravity-direction.txt" --out "$OUT/ends_map.ply" --quiet | tee "$OUT/ends_fuse.txt"
"$BIN/raymcl-import" --frames "$DATA" --intrinsics "$CAMERA" --first 85 --last 214 \
  --transform "$OUT/ends_map.transform.txt" --vo synthetic --vo-noise-trans 0.027 \
  --vo-noise-rot 1.1 --gt-tum "$OUT/ends_ground_truth.txt" --check-map "$OUT/ends_map.ply" \
  --out-log "$OUT/ends.lcm" --quiet | tee "$OUT/ends_import.txt"
replay ends_default "$OUT/default.yaml" "$OUT/ends.lcm" ends_
replay ends_real "$CONFIG" "$OUT/ends.lcm" ends_

triangles=$(sed -n 's/^[^ ]*: \([0-9]*\) triangles.*/\1/p' "$OUT/fuse.txt" | head -1)
echo
echo "== redkitchen: frames 150-299 localized in a map fused from frames 0-149 ($triangles triangles)"
echo "   synthetic VO, dead-reckoned from the first true pose: median error $(median "$OUT/import.txt") m"
echo "   localizer, default configuration:                     median error $(median "$OUT/default.txt") m"
echo "   localizer, real-depth calibration (maps/redkitchen):  median error $(median "$OUT/real.txt") m"
if [ "${REDKITCHEN_VO:-}" = icp ]; then
  echo "   raymcl-vo icp, dead-reckoned from the first true pose: median error $(median "$OUT/icp_vo_error.txt") m"
  echo "   localizer on it, default / real-depth calibration:    median error $(median "$OUT/icp_default.txt") / $(median "$OUT/icp_real.txt") m"
fi
echo "== redkitchen: frames 85-214 localized in a map fused from frames 0-74 and 225-299"
echo "   synthetic VO, dead-reckoned from the first true pose: median error $(median "$OUT/ends_import.txt") m"
echo "   localizer, default configuration:                     median error $(median "$OUT/ends_default.txt") m"
echo "   localizer, real-depth calibration (maps/redkitchen):  median error $(median "$OUT/ends_real.txt") m"
echo "   files: $OUT/"
