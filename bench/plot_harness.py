#!/usr/bin/env python3
"""Figures 6 and 7 of the paper from raycontact-harness output: plot_harness.py DIR.

Reads DIR/harness.csv; writes DIR/fig6_convergence.{png,svg} (mean pressure, contact area and
centre of pressure vs mesh density) and DIR/fig7_timing.{png,svg} (time per pose vs density,
log-log: CPU sequential / parallel / warm, the paper's OBB tree, AABB, brute force, GPU if any).
Needs python3-matplotlib (Debian package)."""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def num(s):
    try:
        x = float(s)
        return x if math.isfinite(x) else None
    except (TypeError, ValueError):
        return None


def save(fig, path):
    for ext in ("png", "svg"):
        fig.savefig(f"{path}.{ext}", dpi=130)
    plt.close(fig)


def main(out):
    with open(f"{out}/harness.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit("plot_harness.py: harness.csv has no rows")
    d = [num(r["density_requested"]) for r in rows]
    col = lambda k: [num(r[k]) for r in rows]  # noqa: E731

    # Figure 6: convergence
    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    series = [("mean_pressure_MPa", "mean pressure (MPa)", "err_mean_pressure"),
              ("contact_area_mm2", "contact area (mm$^2$)", "err_area")]
    for a, (k, label, ek) in zip(ax[:2], series):
        a.semilogx(d, col(k), "o-", color="C0")
        fin = col(k)[-1]
        a.axhspan(0.99 * fin, 1.01 * fin, color="C2", alpha=0.25, label="$\\pm$1 % of finest")
        a.set_xlabel("mesh density (triangles/mm$^2$)")
        a.set_ylabel(label)
        a.axvline(2.6, color="gray", ls=":", label="paper: 2.6")
        a.legend(fontsize=8)
    a = ax[2]
    for k, c in (("cop_x_mm", "C0"), ("cop_y_mm", "C1"), ("cop_z_mm", "C3")):
        v = col(k)
        a.semilogx(d, [x - v[-1] if x is not None else None for x in v], "o-", color=c, label=k[4] + " - finest")
    a.axvline(2.6, color="gray", ls=":")
    a.set_xlabel("mesh density (triangles/mm$^2$)")
    a.set_ylabel("centre of pressure offset (mm)")
    a.legend(fontsize=8)
    fig.suptitle("Mesh convergence at one pose (cf. paper Figure 6)")
    fig.tight_layout()
    save(fig, f"{out}/fig6_convergence")

    # Figure 7: timing
    fig, ax = plt.subplots(figsize=(7.5, 5))
    threads = rows[0].get("par_threads", "?")
    for k, label, style in (("seq_cold_ms", "CPU 1 thread (wide tree, cold)", "o-"),
                            ("seq_warm_ms", "CPU 1 thread, warm cache", "s--"),
                            ("par_cold_ms", f"CPU {threads} threads", "^-"),
                            ("obb_ms", "CPU 1 thread, paper's OBB tree", "v-"),
                            ("aabb_ms", "CPU 1 thread, binary AABB tree", "d:"),
                            ("brute_ms", "brute force (measured, capped)", "x-"),
                            ("gpu_ms", "GPU incl. transfers", "*-")):
        pts = [(x, y) for x, y in zip(d, col(k)) if x is not None and y is not None and y > 0]
        if pts:
            ax.loglog(*zip(*pts), style, label=label)
    ax.axvline(2.6, color="gray", ls=":")
    ax.set_xlabel("mesh density (triangles/mm$^2$)")
    ax.set_ylabel("time per pose (ms)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    ax.set_title("Contact evaluation time at one pose (cf. paper Figure 7)")
    fig.tight_layout()
    save(fig, f"{out}/fig7_timing")
    print(f"plot_harness.py: wrote {out}/fig6_convergence.png/.svg and {out}/fig7_timing.png/.svg")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_harness.py DIR")
    main(sys.argv[1])
