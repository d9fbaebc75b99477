#!/usr/bin/env python3
"""Overhead of the Python binding, measured against the same C++ work in the same process and
run (issue 17's targets: a real-knee evaluation through Python within 5 % of C++; evaluate_many
of 1,000 poses on 2 threads within 10 % of the C++ `par` loop). Rounds alternate Python and C++
so drift of the machine hits both; medians are reported.

usage: PYTHONPATH=build/python python3 bench/python_overhead.py [--rounds 7]
"""
import argparse
import os
import platform
import statistics
import time

import numpy as np

import raycontact as rc

ap = argparse.ArgumentParser()
ap.add_argument("--rounds", type=int, default=7)
ap.add_argument("--reps", type=int, default=200)
ap.add_argument("--poses", type=int, default=1000)
ap.add_argument("--threads", type=int, default=2)
a = ap.parse_args()

here = os.path.dirname(os.path.abspath(__file__))
knee = os.environ.get("RAYCONTACT_KNEE_DIR", os.path.join(here, "..", "data", "lenhart2015"))
tibia = rc.read_mesh(f"{knee}/lenhart2015-R-tibia-cartilage.stl")
femur = rc.read_mesh(f"{knee}/lenhart2015-R-femur-cartilage.stl")
layer = rc.Layer(youngs_modulus=10e6, poissons_ratio=0.45, thickness=3e-3)
pair = rc.ContactPair(tibia, femur, layer, layer, rc.ContactConfig(law="linear"))  # window +-10 mm, as bench_core
pose = np.eye(4)
pose[1, 3] = 1e-3
rng = np.random.default_rng(1)
poses = np.repeat(pose[None], a.poses, axis=0)
poses[:, 1, 3] += rng.uniform(-2e-4, 2e-4, a.poses)

# Check before timing: contact is found, and the batch the timing calls is the loop of singles.
ref = pair.evaluate(pose)
assert ref.total.contacting_faces > 1000, ref
for p, b in zip(poses[:16], pair.evaluate_many(poses[:16], threads=a.threads, fields=True)):
    s = pair.evaluate(p)
    assert np.array_equal(b.pressure, s.pressure) and np.array_equal(b.total.force, s.total.force)

py_one, cpp_one, py_many, cpp_many = [], [], [], []
for _ in range(a.rounds):
    t = []
    for _ in range(a.reps):
        t0 = time.perf_counter()
        pair.evaluate(pose)                       # per-face arrays included, one thread
        t.append(time.perf_counter() - t0)
    py_one.append(statistics.median(t))
    cpp_one.append(pair._p._cpp_evaluate_seconds(pose, a.reps))
    t0 = time.perf_counter()
    pair.evaluate_many(poses, threads=a.threads)
    py_many.append(time.perf_counter() - t0)
    cpp_many.append(pair._p._cpp_par_loop_seconds(poses, a.threads))

m = statistics.median
print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
      f"real knee 8,602 x 29,782 faces, {a.rounds} rounds")
print(f"evaluate (one pose, 1 thread): Python {m(py_one) * 1e3:.3f} ms, C++ {m(cpp_one) * 1e3:.3f} ms: "
      f"overhead {100 * (m(py_one) / m(cpp_one) - 1):+.1f} % (target < 5 %)")
print(f"evaluate_many ({a.poses} poses, {a.threads} threads): Python {m(py_many) * 1e3:.1f} ms, "
      f"C++ par loop {m(cpp_many) * 1e3:.1f} ms: {100 * (m(py_many) / m(cpp_many) - 1):+.1f} % (target within 10 %)")
