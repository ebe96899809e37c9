#!/usr/bin/env python3
"""Checks the generated Python LCM bindings (docs/lcm_interface.md): every module byte-compiles and imports
without the `lcm` package (lcm-gen's Python types need only struct/io), and encodes raymcl's own
types to exactly the bytes the C++ bindings produce, and decodes them back.

Usage: test_python_types.py --python-dir BUILD/lcmtypes/python --cpp-encoder PATH
Exit 0 = pass, 1 = fail, 77 = skipped (ctest SKIP_RETURN_CODE).
"""
import argparse
import compileall
import importlib
import os
import math
import subprocess
import sys

SKIP = 77


def cpp_bytes(encoder, type_name):
    out = subprocess.run([encoder, type_name], check=True, capture_output=True, text=True)
    return bytes.fromhex(out.stdout.strip())


def sample_estimate(raymcl):
    e = raymcl.estimate_t()
    e.utime = 1700000000123456
    e.frame_index = 42
    e.pos = [1.5, -2.25, 1.125]
    e.orientation = [0.5, -0.5, 0.5, -0.5]
    e.covariance = [[0.0625 * (r + 1) if r == c else 0.001953125 * (r - c) for c in range(6)]
                    for r in range(6)]
    e.status = raymcl.estimate_t.TRACKING
    e.particle_count = 1000
    e.effective_sample_size = 512.5
    e.cluster_mass = 0.875
    e.cluster_count = 2
    e.mean_pixel_log_likelihood = -1.75
    e.valid_pixels = 287
    e.predict_ms = 0.25
    e.raycast_ms = 12.5
    e.score_ms = 1.5
    e.resample_ms = 0.125
    e.estimate_ms = 0.375
    e.total_ms = 14.75
    e.latency_ms = 16.5
    return e


def sample_status(raymcl):
    s = raymcl.status_t()
    s.utime = 1700000000000000
    s.uptime_s = 12.5
    s.frames_received = 100
    s.frames_processed = 90
    s.frames_dropped = 8
    s.frames_rejected = 2
    s.odometry_received = 99
    s.odometry_rejected = 1
    s.init_received = 1
    s.init_rejected = 0
    s.messages_undecodable = 3
    s.n_reasons = 2
    s.reason = ["stale", "zlib"]
    s.reason_count = [8, 2]
    s.last_error = "KINECT_FRAME: kinect.depth_msg_t.depth_data stream truncated"
    s.filter_status = raymcl.estimate_t.UNCERTAIN
    s.particle_count = 5000
    return s


def sample_particles(raymcl):
    p = raymcl.particles_t()
    p.utime = 1700000000123456
    p.total_particles = 1000
    p.n = 3
    p.x = [0.5, 1.5, -2.25]
    p.y = [0.25, -0.75, 3.0]
    p.z = [1.0, 1.25, 1.5]
    p.yaw = [0.0, 1.5, -3.0]
    p.weight = [0.25, 0.25, 0.5]
    return p


def sample_init(raymcl):
    i = raymcl.init_t()
    i.utime = 5
    i.mode = raymcl.init_t.GLOBAL
    i.orientation = [1.0, 0.0, 0.0, 0.0]
    i.height_min = 1.0
    i.height_max = 1.75
    i.particles = 20000
    return i


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--python-dir", required=True)
    ap.add_argument("--cpp-encoder", required=True)
    args = ap.parse_args()

    if not compileall.compile_dir(args.python_dir, quiet=1, force=True):
        print("FAIL: generated Python does not byte-compile")
        return 1
    sys.path.insert(0, args.python_dir)
    modules = {}
    for pkg, types in {
        "kinect": ["image_msg_t", "depth_msg_t", "frame_msg_t"],
        "bot_core": ["image_metadata_t", "image_t", "images_t", "pose_t"],
        "fovis": ["update_t"],
        "raymcl": ["init_t", "estimate_t", "particles_t", "status_t"],
    }.items():
        try:
            modules[pkg] = importlib.import_module(pkg)
        except ImportError as e:
            if getattr(e, "name", "") == "lcm":
                print("SKIP: generated modules need the lcm package, which is not installed")
                # Under CI=true nothing may be skipped quietly (tests/README.md).
                return 1 if os.environ.get("CI") == "true" else SKIP
            raise
        for t in types:
            getattr(modules[pkg], t)  # every type is exported by its package
    raymcl = modules["raymcl"]
    if "lcm" in sys.modules:
        print("note: the lcm module got imported (not required by the bindings)")

    failures = 0
    for name, make in [("estimate_t", sample_estimate), ("status_t", sample_status),
                       ("particles_t", sample_particles), ("init_t", sample_init)]:
        msg = make(raymcl)
        py = msg.encode()
        cpp = cpp_bytes(args.cpp_encoder, name)
        if py != cpp:
            first = next((i for i in range(min(len(py), len(cpp))) if py[i] != cpp[i]),
                         min(len(py), len(cpp)))
            print(f"FAIL: raymcl.{name}: Python {len(py)} bytes != C++ {len(cpp)} bytes "
                  f"(first difference at byte {first})")
            failures += 1
            continue
        back = getattr(raymcl, name).decode(cpp)
        if back.encode() != cpp:
            print(f"FAIL: raymcl.{name}: decode/encode of the C++ bytes is not the identity")
            failures += 1
            continue
        print(f"ok: raymcl.{name} ({len(cpp)} bytes) identical in Python and C++")

    e = raymcl.estimate_t.decode(cpp_bytes(args.cpp_encoder, "estimate_t"))
    if not (e.frame_index == 42 and e.status == raymcl.estimate_t.TRACKING and
            math.isclose(e.covariance[2][2], 0.1875) and e.pos[1] == -2.25):
        print("FAIL: raymcl.estimate_t decoded fields differ")
        failures += 1
    s = raymcl.status_t.decode(cpp_bytes(args.cpp_encoder, "status_t"))
    if list(s.reason) != ["stale", "zlib"] or list(s.reason_count) != [8, 2]:
        print("FAIL: raymcl.status_t reasons decoded wrongly")
        failures += 1
    try:
        raymcl.estimate_t.decode(cpp_bytes(args.cpp_encoder, "status_t"))
        print("FAIL: estimate_t accepted a status_t fingerprint")
        failures += 1
    except ValueError:
        pass
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
