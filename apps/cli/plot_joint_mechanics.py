#!/usr/bin/env python3
"""Plots `raycontact joint-mechanics` results: per contact, the casting mesh's contact force
magnitude, contact area, mean (per face) and max pressure, and centre of pressure over the motion.

usage: plot_joint_mechanics.py DIR [--out FILE.png]   (DIR holds joint_mechanics.csv)
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

d = sys.argv[1]
out = sys.argv[sys.argv.index("--out") + 1] if "--out" in sys.argv else os.path.join(d, "joint_mechanics.png")
rows = list(csv.DictReader(open(os.path.join(d, "joint_mechanics.csv"))))
t = [float(r["time"]) for r in rows]
meshes = sorted({c.rsplit(".total.", 1)[0] for c in rows[0] if ".total.contact_area" in c})
fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
for m in meshes:
    f = [math.sqrt(sum(float(r[f"{m}.total.contact_force_{a}"]) ** 2 for a in "xyz")) for r in rows]
    ax[0, 0].plot(t, f, label=m)
    ax[0, 1].plot(t, [float(r[f"{m}.total.contact_area"]) * 1e6 for r in rows], label=m)
    ax[1, 0].plot(t, [float(r[f"{m}.total.max_pressure"]) * 1e-6 for r in rows], label=m + " max")
    ax[1, 0].plot(t, [float(r[f"{m}.total.mean_pressure"]) * 1e-6 for r in rows], "--", label=m + " mean")
    cop = [float(r[f"{m}.total.center_of_pressure_z"]) * 1e3 if float(r[f"{m}.total.contact_area"]) > 0
           else float("nan") for r in rows]
    ax[1, 1].plot(t, cop, label=m)
ax[0, 0].set_ylabel("|contact force| (N)")
ax[0, 1].set_ylabel("contact area (mm²)")
ax[1, 0].set_ylabel("pressure (MPa)")
ax[1, 1].set_ylabel("centre of pressure z, mesh frame (mm)")
for a in ax.flat:
    a.grid(alpha=0.3)
    a.legend(fontsize=7)
for a in ax[1]:
    a.set_xlabel("time (motion's time column)")
fig.suptitle(f"joint mechanics: {d}")
fig.tight_layout()
fig.savefig(out, dpi=110)
print("wrote", out)
