#!/usr/bin/env python3
"""Sanity check of a raycontact-harness run (CI): check_harness.py DIR.

Fails (exit 1) unless: >= 12 density levels; no NaN/empty value in the metric and timing
columns; triangle counts strictly increase with density; densities reached are within 25 % of
those requested; the finest level carries the target load (0.5 %); a converged density was
found; brute force ran (and agreed with the trees) on at least the three coarsest levels; the
figures exist when matplotlib is installed."""
import csv
import importlib.util
import math
import os
import sys


def fail(msg):
    print(f"check_harness.py: FAIL: {msg}")
    sys.exit(1)


def main(out):
    rows = list(csv.DictReader(open(os.path.join(out, "harness.csv"), newline="")))
    summary = {r["key"]: r["value"] for r in csv.DictReader(open(os.path.join(out, "summary.csv"), newline=""))}
    if len(rows) < 12:
        fail(f"{len(rows)} density levels, need >= 12")
    numeric = ["density_requested", "casting_faces", "target_faces", "casting_density", "target_density", "force_N",
               "mean_pressure_MPa", "max_pressure_MPa", "contact_area_mm2", "cop_x_mm", "cop_y_mm", "cop_z_mm",
               "err_mean_pressure", "err_area", "err_cop", "seq_cold_ms", "seq_warm_ms", "par_cold_ms", "obb_ms", "aabb_ms",
               "build_wide_ms", "obb_census_boxes_hit", "aabb_census_false_positives"]
    for i, r in enumerate(rows):
        for k in numeric:
            try:
                x = float(r[k])
            except ValueError:
                fail(f"row {i}: {k} = {r[k]!r} is not a number")
            if not math.isfinite(x):
                fail(f"row {i}: {k} is {x}")
        for k in ("seq_cold_ms", "par_cold_ms", "obb_ms", "aabb_ms", "mean_pressure_MPa", "contact_area_mm2"):
            if float(r[k]) <= 0:
                fail(f"row {i}: {k} = {r[k]} is not positive")
        req = float(r["density_requested"])
        for k in ("casting_density", "target_density"):
            if abs(float(r[k]) / req - 1) > 0.25:
                fail(f"row {i}: {k} {r[k]} is far from the requested {req}")
    for k in ("casting_faces", "target_faces", "density_requested"):
        v = [float(r[k]) for r in rows]
        if any(b <= a for a, b in zip(v, v[1:])):
            fail(f"{k} is not strictly increasing: {v}")
    load, force = float(summary["load_N"]), float(summary["force_at_finest_N"])
    if abs(force / load - 1) > 0.005:
        fail(f"force at the finest level {force} N differs from the load {load} N")
    if not summary.get("converged_density"):
        fail("no converged density found")
    ok = [r for r in rows[:3] if r["brute_status"] == "ok" and float(r["brute_ms"]) > 0]
    if len(ok) < 3:
        fail("brute force did not run on the three coarsest levels")
    if importlib.util.find_spec("matplotlib"):
        for f in ("fig6_convergence.png", "fig6_convergence.svg", "fig7_timing.png", "fig7_timing.svg"):
            if not os.path.getsize(os.path.join(out, f)) > 1000:
                fail(f"figure {f} missing or empty")
    print(f"check_harness.py: OK: {len(rows)} levels, converged at {summary['converged_density']} triangles/mm^2, "
          f"force {force:.1f} N for a load of {load:.1f} N")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: check_harness.py DIR")
    main(sys.argv[1])
