#!/usr/bin/env bash
# Makes docs/raymcl-web.png, the README's picture of raymcl-web: a simulated 40 s tour of the
# bundled office map, localized by raymcl-replay from a global initialisation, shown as a
# recorded run (with its depth frames) 3 s in, when three look-alike places still share the
# cloud. Usage: scripts/web_screenshot.sh [BUILD_DIR] [OUT.png]   (needs chromium)
set -euo pipefail
cd "$(dirname "$0")/.."
B="${1:-build}/bin"
OUT="${2:-docs/raymcl-web.png}"
WORK=$(mktemp -d)
trap 'kill -INT $WEB 2>/dev/null || true; rm -rf "$WORK"' EXIT
K=320,240,262.5,262.5,159.5,119.5
"$B/raymcl-sim" --map maps/office/office.ply --path tour --frames 400 --rate 10 --seed 3 \
  --intrinsics $K --no-rgb --quiet --out-log "$WORK/sim.lcm" --gt-tum "$WORK/gt.txt"
"$B/raymcl-replay" --config maps/office/raymcl.yaml --intrinsics $K --log "$WORK/sim.lcm" \
  --init-global --out-log "$WORK/out.lcm" --quiet
# One log with the frames and the localizer's outputs in time order, as the bus carried them.
python3 - "$WORK/sim.lcm" "$WORK/out.lcm" "$WORK/merged.lcm" <<'PY'
import struct, sys
def events(path):
    data, i, out = open(path, "rb").read(), 0, []
    while i + 28 <= len(data):
        _, _, t, cl, dl = struct.unpack(">IqqII", data[i:i + 28])
        out.append((t, data[i + 28:i + 28 + cl], data[i + 28 + cl:i + 28 + cl + dl]))
        i += 28 + cl + dl
    return out
merged = sorted(events(sys.argv[1]) + events(sys.argv[2]), key=lambda e: e[0])
with open(sys.argv[3], "wb") as f:
    for n, (t, channel, payload) in enumerate(merged):
        f.write(struct.pack(">IqqII", 0xEDA1DA01, n, t, len(channel), len(payload)) + channel + payload)
PY
"$B/raymcl-web" --config maps/office/raymcl.yaml --intrinsics $K --log "$WORK/merged.lcm" \
  --port 18099 --quiet &
WEB=$!
sleep 2
chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync \
  --user-data-dir="$WORK/profile" --window-size=1200,760 --virtual-time-budget=4000 \
  --screenshot="$OUT" "http://127.0.0.1:18099/?t=3" 2>/dev/null
echo "wrote $OUT"
