#!/usr/bin/env python3
"""Decodes RAYMCL_ESTIMATE from a raymcl-replay --out-log with PyPI's lcm and the generated
Python types, and checks them against the --tum-out file of the same run (issue 4).

Usage: decode_estimates.py --python-dir DIR --log OUT.lcm --tum EST.txt --frames N
"""
import argparse
import math
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--python-dir", required=True)
    ap.add_argument("--log", required=True)
    ap.add_argument("--tum", required=True)
    ap.add_argument("--frames", type=int, required=True)
    args = ap.parse_args()
    sys.path.insert(0, args.python_dir)
    import lcm  # PyPI lcm: EventLog reads the log file
    from raymcl import estimate_t, status_t

    tum = [l.split() for l in open(args.tum) if l.strip() and not l.startswith("#")]
    estimates, statuses = [], []
    for event in lcm.EventLog(args.log, "r"):
        if event.channel == "RAYMCL_ESTIMATE":
            estimates.append(estimate_t.decode(event.data))
        elif event.channel == "RAYMCL_STATUS":
            statuses.append(status_t.decode(event.data))
    assert len(estimates) == args.frames, f"{len(estimates)} estimates, expected {args.frames}"
    assert len(tum) == args.frames
    for e, line in zip(estimates, tum):
        t = float(line[0])
        assert abs(e.utime * 1e-6 - t) < 1e-6, (e.utime, t)
        for i in range(3):
            assert abs(e.pos[i] - float(line[1 + i])) < 1e-5, (e.pos, line)
        assert abs(math.sqrt(sum(q * q for q in e.orientation)) - 1.0) < 1e-9
        assert e.status in (estimate_t.INITIALIZING, estimate_t.TRACKING, estimate_t.UNCERTAIN,
                            estimate_t.LOST)
        assert len(e.covariance) == 6 and all(len(r) == 6 for r in e.covariance)
        assert e.covariance[0][0] >= 0.0
    assert estimates[-1].status == estimate_t.TRACKING, estimates[-1].status
    assert statuses and statuses[-1].frames_processed == args.frames
    print(f"decoded {len(estimates)} RAYMCL_ESTIMATE messages with the generated Python types")
    return 0


if __name__ == "__main__":
    sys.exit(main())
