#!/usr/bin/env bash
# Soak test of raymcl-daemon (issue "Reliability and security"): raymcl-sim publishes a walk
# through the office live at 30 Hz (640×480 depth + VO) over UDP multicast inside a private
# network namespace; the daemon localizes it on its default particle count; lcm-logger records
# RAYMCL_ESTIMATE and RAYMCL_STATUS. Checks, and prints:
#  - the daemon ran the whole time and exited 0 on SIGINT (no crash);
#  - resident memory (VmRSS from /proc, every 5 s) is flat after warm-up: growth < 5 %;
#  - every frame is accounted for: frames_received = processed + dropped + rejected;
#  - latency from frame reception to published estimate (raymcl.estimate_t.latency_ms): p50,
#    p99, max, and p99 under one frame period after the warm-up (the first step after the
#    init weighs the whole init cloud unless budget.probe_particles is set), the first
#    estimate's latency apart; accuracy against the simulator's ground truth.
# Usage: scripts/soak.sh [--minutes M (10)] [--build-dir DIR (build)] [--out DIR] [--rate HZ (30)]
#                        [--particles N (config default)] [--warmup S (60)] [--no-vo]
#                        [--cpus LIST] [--log LOG --map MAP --config YAML --gt TUM]
# --cpus: pin the daemon to these CPUs (taskset -c LIST, e.g. 0: one core); the particle budget
# must then keep it up with the camera on what it has.
# --log: instead of the simulated walk, lcm-logplayer plays LOG (KINECT_FRAME and VO at its own
# pace) into a daemon on MAP and YAML, initialised from the first pose of TUM (the camera
# optical frame, also the truth the error is taken against); --minutes is then ignored.
# --no-vo: the simulator publishes no VO (a camera and raymcl only): the daemon must notice and
# stop waiting for it (odometry_wait_s), and still estimate at least 95 % of the frames.
# Needs root or user namespaces (unshare -n), iproute2 and liblcm-bin (lcm-logger).
# Exit 0 when every check passes, 1 otherwise, 2 for bad arguments or a missing tool.
set -uo pipefail
HERE="$(cd "$(dirname "$0")/.." && pwd)"
MINUTES=10 BUILD="$HERE/build" OUT="" RATE=30 PARTICLES="" WARMUP=60 NO_VO="" CPUS=""
LOG="" MAP="$HERE/maps/office/office.ply" CONFIG="$HERE/maps/office/raymcl.yaml" GT=""
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) MINUTES="$2"; shift 2 ;;
    --build-dir) BUILD="$(cd "$2" && pwd)"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --rate) RATE="$2"; shift 2 ;;
    --particles) PARTICLES="$2"; shift 2 ;;
    --warmup) WARMUP="$2"; shift 2 ;;
    --no-vo) NO_VO=--no-vo; shift ;;
    --cpus) CPUS="$2"; shift 2 ;;
    --log) LOG="$(realpath "$2")"; shift 2 ;;
    --map) MAP="$(realpath "$2")"; shift 2 ;;
    --config) CONFIG="$(realpath "$2")"; shift 2 ;;
    --gt) GT="$(realpath "$2")"; shift 2 ;;
    -h|--help) sed -n '2,22p' "$0"; exit 0 ;;
    *) echo "soak: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$OUT" ] || OUT="$(mktemp -d /tmp/raymcl-soak.XXXXXX)"
mkdir -p "$OUT"
OUT="$(cd "$OUT" && pwd)"
for tool in unshare ip lcm-logger python3; do
  command -v "$tool" >/dev/null || { echo "soak: $tool not found" >&2; exit 2; }
done
[ -z "$LOG" ] || command -v lcm-logplayer >/dev/null || { echo "soak: lcm-logplayer not found (liblcm-bin)" >&2; exit 2; }
[ -z "$CPUS" ] || command -v taskset >/dev/null || { echo "soak: taskset not found (util-linux)" >&2; exit 2; }
for prog in raymcl-sim raymcl-daemon; do
  [ -x "$BUILD/bin/$prog" ] || { echo "soak: $BUILD/bin/$prog not built (make build)" >&2; exit 2; }
done

if [ -z "${RAYMCL_SOAK_IN_NETNS:-}" ]; then
  # Everything below runs in a fresh network namespace: only loopback, multicast routed on it,
  # nothing leaves this machine.
  RAYMCL_SOAK_IN_NETNS=1 exec unshare -n bash "$0" --minutes "$MINUTES" --build-dir "$BUILD" --out "$OUT" \
    --rate "$RATE" --warmup "$WARMUP" ${PARTICLES:+--particles "$PARTICLES"} $NO_VO ${CPUS:+--cpus "$CPUS"} \
    --map "$MAP" --config "$CONFIG" ${LOG:+--log "$LOG"} ${GT:+--gt "$GT"}
fi

ip link set lo up && ip route add 224.0.0.0/4 dev lo || { echo "soak: cannot set up loopback multicast" >&2; exit 2; }
sysctl -q -w net.core.rmem_max=16777216 2>/dev/null || true
URL="udpm://239.255.76.67:7667?ttl=0&recv_buf_size=8388608"
SEED=7
if [ -n "$LOG" ]; then
  [ -n "$GT" ] || { echo "soak: --log needs --gt TUM (its first pose initialises the daemon)" >&2; exit 2; }
  FRAMES=$(python3 -c '
import struct, sys
data = open(sys.argv[1], "rb").read(); p = n = 0
while p + 28 <= len(data):
    sync, _, _, cl, dl = struct.unpack(">IqqII", data[p:p + 28])
    if sync != 0xEDA1DA01: break
    n += data[p + 28:p + 28 + cl] == b"KINECT_FRAME"; p += 28 + cl + dl
print(n)' "$LOG") || { echo "soak: $LOG: cannot read the log" >&2; exit 2; }
  cp "$GT" "$OUT/gt.txt" && cp "$GT" "$OUT/first.txt" || exit 2
  echo "soak: $LOG ($FRAMES frames) on $MAP${CPUS:+, daemon on CPUs $CPUS}, output in $OUT"
else
  FRAMES=$(python3 -c "print(int(round($MINUTES * 60 * $RATE)))")
  echo "soak: $MINUTES min at $RATE Hz ($FRAMES frames 640x480${NO_VO:+, no VO}${CPUS:+, daemon on CPUs $CPUS}), output in $OUT"
  # The walk's first pose, to initialise the daemon (the generated tour does not depend on its length).
  "$BUILD/bin/raymcl-sim" --map "$MAP" --path tour --frames 1 --seed $SEED --quiet --no-rgb \
    --intrinsics 64,48,52.5,52.5,31.5,23.5 --out-log /dev/null --gt-tum "$OUT/first.txt" || exit 1
fi

lcm-logger -q -f --lcm-url="$URL" -c 'RAYMCL_(ESTIMATE|STATUS)' "$OUT/daemon_out.lcm" &
LOGGER=$!
${CPUS:+taskset -c "$CPUS"} "$BUILD/bin/raymcl-daemon" --config "$CONFIG" --map "$MAP" --lcm-url "$URL" --init-tum "$OUT/first.txt" --quiet \
  ${PARTICLES:+--particles "$PARTICLES"} 2>"$OUT/daemon.err" &
DAEMON=$!
sleep 3
# Resident memory of the daemon every 5 s.
( echo "t_s,vmrss_kb"; t=0
  while kill -0 $DAEMON 2>/dev/null; do
    rss=$(awk '/^VmRSS:/ {print $2}' /proc/$DAEMON/status 2>/dev/null) || break
    [ -n "$rss" ] && echo "$t,$rss"
    sleep 5; t=$((t + 5))
  done ) >"$OUT/rss.csv" &
SAMPLER=$!
START=$(date +%s)
if [ -n "$LOG" ]; then
  lcm-logplayer --lcm-url="$URL" "$LOG" >"$OUT/sim.out" 2>&1
  SIM_RC=$?
  echo "lcm-logplayer: exit $SIM_RC" >>"$OUT/sim.out"
else
  "$BUILD/bin/raymcl-sim" --map "$MAP" --path tour --frames "$FRAMES" --rate "$RATE" --seed $SEED --no-rgb $NO_VO \
    --publish --lcm-url "$URL" --gt-tum "$OUT/gt.txt" >"$OUT/sim.out" 2>&1
  SIM_RC=$?
fi
sleep 2
ALIVE=0; kill -0 $DAEMON 2>/dev/null && ALIVE=1
kill -INT $DAEMON 2>/dev/null; wait $DAEMON; DAEMON_RC=$?
sleep 1; kill -INT $LOGGER 2>/dev/null; wait $LOGGER 2>/dev/null
kill $SAMPLER 2>/dev/null; wait $SAMPLER 2>/dev/null
ELAPSED=$(( $(date +%s) - START ))
echo "soak: sim exit $SIM_RC after ${ELAPSED}s: $(tail -1 "$OUT/sim.out")"
echo "soak: daemon alive at the end: $ALIVE, exit code on SIGINT: $DAEMON_RC"

python3 - "$OUT" "$BUILD/lcmtypes/python" "$WARMUP" "$ALIVE" "$DAEMON_RC" "$SIM_RC" "$FRAMES" "$RATE" <<'EOF'
import bisect, math, struct, sys
out, pydir, warmup, alive, daemon_rc, sim_rc = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), int(sys.argv[6])
frames_sent, rate_hz = int(sys.argv[7]), float(sys.argv[8])
sys.path.insert(0, pydir)
from raymcl import estimate_t, status_t

def events(path):  # LCM log: sync, eventnum, timestamp, channel length, data length, channel, data
    data = open(path, "rb").read(); p = 0
    while p + 28 <= len(data):
        sync, _, ts, cl, dl = struct.unpack(">IqqII", data[p:p + 28])
        if sync != 0xEDA1DA01: break
        yield ts, data[p + 28:p + 28 + cl].decode(), data[p + 28 + cl:p + 28 + cl + dl]
        p += 28 + cl + dl

est, status = [], []
for ts, ch, d in events(out + "/daemon_out.lcm"):
    if ch == "RAYMCL_ESTIMATE": est.append(estimate_t.decode(d))
    elif ch == "RAYMCL_STATUS": status.append(status_t.decode(d))
ok = True
def check(cond, what):
    global ok
    print(("  ok    " if cond else "  FAIL  ") + what)
    ok = ok and cond

rss = [tuple(map(int, l.split(","))) for l in open(out + "/rss.csv").read().split("\n")[1:] if l]
def median(v): v = sorted(v); return v[len(v) // 2] if v else float("nan")
after = [r for t, r in rss if t >= warmup]
start_mb = median([r for t, r in rss if warmup <= t < warmup + 30]) / 1024
end_mb = median([r for t, r in rss if t >= rss[-1][0] - 30]) / 1024 if rss else float("nan")
growth = (end_mb - start_mb) / start_mb * 100
lat = sorted(e.latency_ms for e in est)
pct = lambda q, v=lat: v[min(len(v) - 1, int(q * len(v)))] if v else float("nan")
# After the warm-up (log time from the first estimate's frame): the budget's steady state.
lat_steady = sorted(e.latency_ms for e in est if est and e.utime - est[0].utime >= warmup * 1e6)
s = status[-1] if status else None
print(f"soak results ({out}):")
print(f"  RSS: {rss[0][1] / 1024:.1f} MB at start, {start_mb:.1f} MB after {warmup:g} s warm-up, "
      f"{end_mb:.1f} MB at the end ({growth:+.2f} %), max {max(r for _, r in rss) / 1024:.1f} MB, {len(rss)} samples")
if s:
    reasons = ", ".join(f"{r} {c}" for r, c in zip(s.reason, s.reason_count)) or "none"
    print(f"  frames: {s.frames_received} received, {s.frames_processed} processed, {s.frames_dropped} dropped, "
          f"{s.frames_rejected} rejected; VO {s.odometry_received} received, {s.odometry_rejected} rejected; "
          f"undecodable {s.messages_undecodable}; reasons: {reasons}")
print(f"  estimates: {len(est)} of {frames_sent} frames sent ({100.0 * len(est) / max(frames_sent, 1):.1f} %); latency frame -> estimate: p50 {pct(0.5):.1f} ms, p99 {pct(0.99):.1f} ms, max {lat[-1] if lat else float('nan'):.1f} ms")
print(f"  latency after the {warmup:g} s warm-up ({len(lat_steady)} estimates): p50 {pct(0.5, lat_steady):.1f} ms, p99 {pct(0.99, lat_steady):.1f} ms, max {lat_steady[-1] if lat_steady else float('nan'):.1f} ms; first estimate {est[0].latency_ms if est else float('nan'):.1f} ms")
if est:
    counts = sorted(e.particle_count for e in est)
    print(f"  particles: median {counts[len(counts) // 2]}, max {counts[-1]}; total_ms median {median([e.total_ms for e in est]):.1f}")
    states = {}
    for e in est: states[e.status] = states.get(e.status, 0) + 1
    print("  status counts (1 TRACKING, 2 UNCERTAIN, 3 LOST): " + str(dict(sorted(states.items()))))
try:
    gt = [list(map(float, l.split())) for l in open(out + "/gt.txt") if l.strip() and not l.startswith("#")]
    times = [g[0] for g in gt]
    errs = []
    for e in est:
        i = bisect.bisect_left(times, e.utime * 1e-6)
        if i < len(gt) and abs(times[i] - e.utime * 1e-6) < 1e-3:
            errs.append(math.dist(e.camera_pos, gt[i][1:4]))  # the truth is the optical frame
    if errs:
        errs.sort()
        print(f"  error vs ground truth: median {errs[len(errs) // 2]:.3f} m, p95 {errs[int(0.95 * len(errs))]:.3f} m over {len(errs)} estimates")
except OSError:
    pass
check(sim_rc == 0, "simulator (or log player) finished")
check(alive == 1 and daemon_rc == 0, "daemon ran to the end and exited 0 on SIGINT")
check(s is not None and s.frames_received == s.frames_processed + s.frames_dropped + s.frames_rejected,
      "frames_received == processed + dropped + rejected")
check(s is not None and s.frames_received > 0.9 * len(est) and len(est) > 0, "estimates published")
check(len(est) >= 0.95 * frames_sent, "at least 95 % of the frames sent estimated")
check(bool(lat_steady) and pct(0.99, lat_steady) < 1000.0 / rate_hz,
      f"latency p99 after the warm-up under one frame period ({1000.0 / rate_hz:.1f} ms)")
check(abs(growth) < 5.0, "RSS flat after warm-up (< 5 % growth)")
sys.exit(0 if ok else 1)
EOF
