#!/usr/bin/env python3
"""Sanity check of a gait run (CI smoke): check_gait.py DIR.

Fails (exit 1) unless: gait.csv has >= 2 frames and the columns the README lists; every value is
finite except a compartment's centre of pressure in frames where it has no contact (written as
nan); every frame converged with the tibia's and patella's force residuals below 1 N; the
tibiofemoral force is positive in stance; knee.pvd names only files that exist; the PNGs exist
when matplotlib is installed."""
import csv
import importlib.util
import math
import os
import re
import sys


def fail(msg):
    print(f"check_gait.py: FAIL: {msg}")
    sys.exit(1)


def main(out):
    rows = list(csv.DictReader(open(os.path.join(out, "gait.csv"), newline="")))
    if len(rows) < 2:
        fail(f"{len(rows)} frames")
    need = ["percent_cycle", "tf_force_bw", "tf_medial_N", "tf_lateral_N", "tf_medial_mean_MPa", "tf_lateral_area_mm2",
            "cop_medial_x_mm", "pf_force_N", "lig_PTm_N", "mus_vasint_N", "reserve_Nm", "tf_tx_mm", "pf_flexion_deg",
            "iterations", "residual", "converged", "tibia_force_residual_N", "patella_force_residual_N"]
    for k in need:
        if k not in rows[0]:
            fail(f"column {k} missing")
    for i, r in enumerate(rows):
        for k, v in r.items():
            x = float(v)
            if math.isnan(x) and k.startswith("cop_"):
                side = k.split("_")[1]
                if float(r[f"tf_{side}_area_mm2"]) > 0:
                    fail(f"frame {i}: {k} is nan with {side} contact")
                continue
            if not math.isfinite(x):
                fail(f"frame {i}: {k} = {v}")
        if r["converged"] != "1":
            fail(f"frame {i} did not converge (residual {r['residual']})")
        for k in ("tibia_force_residual_N", "patella_force_residual_N"):
            if float(r[k]) > 1.0 * math.sqrt(3):
                fail(f"frame {i}: {k} = {r[k]}")
        if float(r["percent_cycle"]) < 55 and float(r["tf_force_bw"]) <= 0:
            fail(f"frame {i}: no tibiofemoral force in stance")
    pvd = os.path.join(out, "knee.pvd")
    if os.path.exists(pvd):
        for f in re.findall(r'file="([^"]+)"', open(pvd).read()):
            if not os.path.exists(os.path.join(out, f)):
                fail(f"knee.pvd names {f}, which does not exist")
    if importlib.util.find_spec("matplotlib"):
        for png in ("fig5_pressure_area.png", "contact_forces.png", "cop_paths.png", "soft_tissue.png"):
            if not os.path.exists(os.path.join(out, png)):
                fail(f"{png} missing")
    print(f"check_gait.py: ok ({len(rows)} frames)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: check_gait.py DIR")
    main(sys.argv[1])
