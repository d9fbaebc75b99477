#!/usr/bin/env python3
"""Plots the dynamic-MRI comparison (ctest simbody_dynamic_mri writes dynamic_mri_comparison.csv
in build/tests): each secondary coordinate of the knee and patella against knee flexion, the
measurement (points) and the forward simulation at the same flexion and direction (lines), one
colour per loading condition; the elastic trial's patella is absent (its measurement is unusable).

usage: plot_dynamic_mri.py CSV [--out FILE.png]
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

path = sys.argv[1]
out = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else "dynamic_mri.png"
rows = list(csv.DictReader(open(path)))
coords = [c[: -len("_measured")] for c in rows[0] if c.endswith("_measured")]
colours = {"passive": "tab:blue", "inertia": "tab:orange", "elastic": "tab:green"}
fig, axes = plt.subplots(3, 4, figsize=(15, 10))
for ax, c in zip(axes.flat, coords):
    for cond, colour in colours.items():
        if cond == "elastic" and c.startswith("pf_"):
            continue
        for phase, style in (("flexing", "-"), ("extending", "--")):
            sel = sorted((float(r["knee_flex_r"]), float(r[c + "_measured"]), float(r[c + "_simulated"]))
                         for r in rows if r["condition"] == cond and r["phase"] == phase)
            if not sel:
                continue
            x = [s[0] for s in sel]
            ax.plot(x, [s[1] for s in sel], "o", ms=3, color=colour, alpha=0.6)
            ax.plot(x, [s[2] for s in sel], style, color=colour,
                    label=f"{cond} ({phase})" if c == coords[0] else None)
    unit = "mm" if c.split("_")[1] in ("tx", "ty", "tz") else "deg"
    ax.set_title(c)
    ax.set_ylabel(unit)
    ax.set_xlabel("knee flexion (deg)")
axes.flat[-1].axis("off")
fig.legend(loc="lower right", fontsize=9, title="lines: forward simulation\npoints: dynamic MRI")
fig.suptitle("Lenhart knee, JAM's dynamic-MRI set-up: raycontact forsim against the measurement")
fig.tight_layout()
fig.savefig(out, dpi=90)
print("wrote", out)
