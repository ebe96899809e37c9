#!/usr/bin/env bash
# One vs two depth cameras on a corridor where the forward camera alone is ambiguous
# (tools/bench/PERFORMANCE.md "Several cameras"): a 16 × 2 m corridor closed at both ends, the
# body driven along its middle away from the west end, from x = 0.8 m to 5.6 m at 0.4 m/s (10 Hz,
# 120 frames) with VO 5 % long (--vo-drift 0.05). The forward camera sees the far wall never
# (beyond its 8 m range): where along the corridor it is, only VO says. A back camera sees the
# end wall behind it, 0.8 to 5.6 m away. raymcl-replay runs the log with camera 0 only and with both,
# for several seeds; per run: median error, % within 3σ, ms per filter step, and the ray-casting
# ms per step of each camera (from RAYMCL_ESTIMATE raycast_ms in --out-log).
#
# Usage: tools/bench/rig_corridor.sh [BUILD_DIR (build)] [WORK_DIR (/tmp/raymcl_rig_corridor)]
#        SEEDS="1 2 3" PARTICLES=1000 THREADS=2 to change the runs; ADAPTIVE=false keeps the
#        particle count fixed (filter.adaptive), for the ray-casting cost per camera at one count.
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$here/build}" && pwd)"
work="${2:-/tmp/raymcl_rig_corridor}"
seeds="${SEEDS:-1 2 3}"
particles="${PARTICLES:-1000}"
threads="${THREADS:-2}"
adaptive="${ADAPTIVE:-true}"
mkdir -p "$work"

# The corridor: a ROS map_server map (pgm + yaml) extruded by raymcl-map.
python3 - "$here" "$work" <<'PY'
import os, sys
sys.dont_write_bytecode = True
sys.path.insert(0, os.path.join(sys.argv[1], "maps"))
from pgm_canvas import FREE, OCCUPIED, Canvas
work = sys.argv[2]
c = Canvas(-1.0, -1.0, 17.0, 3.0, 0.05)
c.rect(-0.25, -0.25, 16.25, 2.25, OCCUPIED)  # walls
c.rect(0.0, 0.0, 16.0, 2.0, FREE)            # the corridor
c.write_pgm(os.path.join(work, "corridor.pgm"), "raymcl corridor benchmark")
with open(os.path.join(work, "corridor.yaml"), "w") as f:
    f.write("image: corridor.pgm\nresolution: 0.05\norigin: [-1.0, -1.0, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
# Camera optical poses (TUM): 1.2 m up, looking along +x (optical = default mount).
with open(os.path.join(work, "path.tum"), "w") as f:
    for k in range(120):
        t = 100.0 + 0.1 * k
        f.write("%.6f %.4f 1.0 1.2 -0.5 0.5 -0.5 0.5\n" % (t, 0.8 + 0.04 * k))
PY
"$build/bin/raymcl-map" extrude "$work/corridor.yaml" "$work/corridor.ply" > /dev/null
"$build/bin/raymcl-sim" --map "$work/corridor.ply" --trajectory "$work/path.tum" \
  --intrinsics 320,240,262.5,262.5,159.5,119.5 --no-rgb --vo-drift 0.05 --seed 1 \
  --rig front-back --rig-config "$work/rig.yaml" --out-log "$work/corridor.lcm" \
  --gt-tum "$work/gt.tum" --quiet
head -6 "$work/rig.yaml" > "$work/one.yaml"  # camera 0 alone: the back camera's frames ignored
for config in one rig; do printf 'filter: {adaptive: %s}\n' "$adaptive" >> "$work/$config.yaml"; done

python_types="$build/lcmtypes/python"
printf '| cameras | seed | median error (m) | within 3σ | ms/step | steps | raycast ms/step cam 0 | cam 1 |\n'
printf '|---|---|---|---|---|---|---|---|\n'
for config in one rig; do
  for seed in $seeds; do
    summary=$("$build/bin/raymcl-replay" --config "$work/$config.yaml" --map "$work/corridor.ply" \
      --log "$work/corridor.lcm" --init-tum "$work/gt.tum" --gt "$work/gt.tum" \
      --particles "$particles" --seed "$seed" --threads "$threads" -q \
      --out-log "$work/out_${config}_$seed.lcm")
    python3 - "$python_types" "$work/out_${config}_$seed.lcm" "$config" "$seed" "$summary" <<'PY'
import re, statistics, struct, sys
sys.path.insert(0, sys.argv[1])
from raymcl import estimate_t
path, config, seed, summary = sys.argv[2:6]
raycast = {}
with open(path, "rb") as f:
    data = f.read()
at = 0
while at + 28 <= len(data):  # LCM log events: sync, number, utime, channel and data lengths
    sync, _, _, clen, dlen = struct.unpack(">IqqII", data[at:at + 28])
    assert sync == 0xEDA1DA01
    channel = data[at + 28:at + 28 + clen].decode()
    body = data[at + 28 + clen:at + 28 + clen + dlen]
    at += 28 + clen + dlen
    if channel == "RAYMCL_ESTIMATE":
        e = estimate_t.decode(body)
        raycast.setdefault(e.camera_index, []).append(e.raycast_ms)
m = re.search(r"median ([0-9.]+) m.*?([0-9.]+)% within 3 sigma.*?([0-9.]+) ms/frame", summary)
steps = sum(len(v) for v in raycast.values())
cams = [("%.2f" % statistics.median(raycast[c])) if c in raycast else "-" for c in (0, 1)]
print("| %s | %s | %s | %s %% | %s | %d | %s | %s |" % (
    "1 (front)" if config == "one" else "2 (front+back)", seed, m.group(1), m.group(2),
    m.group(3), steps, cams[0], cams[1]))
PY
  done
done
