#!/usr/bin/env python3
"""Plots `raycontact forsim` against OpenSim JAM's ForsimTool on its examples: per example (a
column), the knee's rotations, the knee's translations, the patella's rotations and both contact
forces over time, ours as lines and JAM's shipped reports as points.

usage: plot_forsim.py KNEE_DIR EXAMPLE=OUT_DIR [EXAMPLE=OUT_DIR ...] [--out FILE.png]
  (OUT_DIR: what `check_forsim.py RAYCONTACT KNEE_DIR OUT_DIR 0 EXAMPLE` wrote)
"""
import math
import os
import sys

import matplotlib

import check_forsim  # this folder: the .sto reader the comparison uses

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_sto(path):
    """check_forsim.py's reader, as {column: values}."""
    cols, rows = check_forsim.read_sto(path)
    return {c: [r[k] for r in rows] for k, c in enumerate(cols)}


def main():
    args = [a for a in sys.argv[1:]]
    out = "forsim_vs_jam.png"
    if "--out" in args:
        out = args[args.index("--out") + 1]
        del args[args.index("--out"):args.index("--out") + 2]
    knee, pairs = args[0], [a.split("=", 1) for a in args[1:]]
    panels = [("knee rotations (deg)", ["knee_add_r", "knee_rot_r"], 180 / math.pi),
              ("knee translations (mm)", ["knee_tx_r", "knee_ty_r", "knee_tz_r"], 1e3),
              ("patella rotations (deg)", ["pf_flex_r", "pf_rot_r", "pf_tilt_r"], 180 / math.pi)]
    fig, ax = plt.subplots(4, len(pairs), figsize=(5 * len(pairs), 12), squeeze=False)
    for j, (example, d) in enumerate(pairs):
        ours_s = read_sto(os.path.join(d, example + "_states.sto"))
        ours_f = read_sto(os.path.join(d, example + "_ForceReporter_forces.sto"))
        jam_s = read_sto(os.path.join(knee, "forsim", example, example + "_states.sto"))
        jam_f = read_sto(os.path.join(knee, "forsim", example, example + "_ForceReporter_forces.sto"))
        for i, (title, coords, scale) in enumerate(panels):
            a = ax[i][j]
            for c in coords:
                key = next(k for k in ours_s if k.endswith("/" + c + "/value"))
                line, = a.plot(ours_s["time"], [v * scale for v in ours_s[key]], label=c)
                a.plot(jam_s["time"], [v * scale for v in jam_s[key]], "o", ms=3, color=line.get_color())
            a.set_title(f"{example}: {title}", fontsize=9)
            a.legend(fontsize=7)
        a = ax[3][j]
        for contact in ("tf_contact", "pf_contact"):
            cols = [f"{contact}.casting.total.contact_force_{x}" for x in "xyz"]
            if not all(c in ours_f and c in jam_f for c in cols):
                continue
            mag = lambda t: [math.sqrt(sum(t[c][k] ** 2 for c in cols)) for k in range(len(t["time"]))]
            line, = a.plot(ours_f["time"], mag(ours_f), label=contact)
            a.plot(jam_f["time"], mag(jam_f), "o", ms=3, color=line.get_color())
        a.set_title(f"{example}: contact force (N)", fontsize=9)
        a.set_xlabel("time (s)")
        a.legend(fontsize=7)
    fig.suptitle("raycontact forsim (lines) against OpenSim JAM's ForsimTool (points), Lenhart model")
    fig.tight_layout()
    fig.savefig(out, dpi=80)
    print("wrote", out)


if __name__ == "__main__":
    main()
