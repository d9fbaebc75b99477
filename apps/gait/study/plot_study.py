#!/usr/bin/env python3
"""Plots of a gait study: python3 plot_study.py STUDY (reads STUDY/curves.csv, sensitivity.csv).

Writes STUDY/bands.png (median and 5-95 % band over the variants of the tibiofemoral force, the
medial share and the peak pressures, per frame) and STUDY/sensitivity.png (PRCC, and total Sobol indices for a Saltelli design, of each
varied input against each output, over the converged variants).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def percentile(sorted_values, q):
    """Linear interpolation between closest ranks (numpy's default), on a sorted list."""
    if len(sorted_values) == 1:
        return sorted_values[0]
    x = q * (len(sorted_values) - 1)
    i = int(math.floor(x))
    j = min(i + 1, len(sorted_values) - 1)
    return sorted_values[i] + (x - i) * (sorted_values[j] - sorted_values[i])


def main(study):
    with open(os.path.join(study, "curves.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_study: {study}/curves.csv has no rows")
    variants = sorted({r["variant"] for r in rows}, key=int)
    by_pc = {}
    for r in rows:
        by_pc.setdefault(float(r["percent_cycle"]), []).append(r)
    pcs = sorted(by_pc)
    panels = [("tf_force_bw", "TF force (BW)"), ("medial_share", "medial share of TF force"),
              ("tf_max_MPa", "TF max pressure (MPa)"), ("pf_max_MPa", "PF max pressure (MPa)")]
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for ax, (key, label) in zip(axes.flat, panels):
        lo, med, hi = [], [], []
        for pc in pcs:
            v = sorted(float(r[key]) for r in by_pc[pc])
            lo.append(percentile(v, 0.05))
            med.append(percentile(v, 0.5))
            hi.append(percentile(v, 0.95))
        ax.fill_between(pcs, lo, hi, color="C0", alpha=0.25, label="5-95 %")
        ax.plot(pcs, med, "C0", label="median")
        ax.set_ylabel(label)
        ax.set_xlim(0, 100)
    for ax in axes[1]:
        ax.set_xlabel("% gait cycle")
    axes[0][0].legend(fontsize=8)
    fig.suptitle(f"Median and 5-95 % bands over {len(variants)} variants")
    fig.tight_layout()
    fig.savefig(os.path.join(study, "bands.png"), dpi=130)

    with open(os.path.join(study, "sensitivity.csv"), newline="") as f:
        sens = list(csv.DictReader(f))
    inputs = list(dict.fromkeys(r["input"] for r in sens))
    outputs = [o for o in dict.fromkeys(r["output"] for r in sens) if o not in ("frames_converged", "iterations")]
    cell = {(r["input"], r["output"]): r for r in sens}
    n = int(sens[0]["n"]) if sens else 0
    num = lambda r, k: float(r[k]) if r[k] != "nan" else float("nan")
    sobol = any(not math.isnan(num(r, "sobol_total")) for r in sens)
    panels = [("prcc", "PRCC", -1, 1, "RdBu_r")] + ([("sobol_total", "total Sobol index", 0, 1, "viridis")] if sobol else [])
    fig, axes = plt.subplots(1, len(panels), figsize=((1.0 + 0.7 * len(outputs)) * len(panels), 1.6 + 0.45 * len(inputs)),
                             squeeze=False)
    for ax, (key, label, vmin, vmax, cmap) in zip(axes[0], panels):
        grid = [[num(cell[(i, o)], key) for o in outputs] for i in inputs]
        im = ax.imshow(grid, cmap=cmap, vmin=vmin, vmax=vmax, aspect="auto")
        ax.set_xticks(range(len(outputs)), outputs, rotation=45, ha="right", fontsize=8)
        ax.set_yticks(range(len(inputs)), inputs, fontsize=8)
        for a, i in enumerate(inputs):
            for b, o in enumerate(outputs):
                v, lo, hi = num(cell[(i, o)], key), num(cell[(i, o)], key + "_low"), num(cell[(i, o)], key + "_high")
                if math.isnan(v):
                    continue
                # grey: the 95 % interval holds 0 (or is unknown): no evidence of an effect
                weak = math.isnan(lo) or (lo <= 0 <= hi)
                ax.text(b, a, f"{v:.2f}", ha="center", va="center", fontsize=7, color="0.55" if weak else "black")
        fig.colorbar(im, ax=ax, label=label)
        ax.set_title(f"{label}, n = {n}" + (" (fewer than 10 per input: a sketch)" if n < 10 * len(inputs) else ""),
                     fontsize=9)
    fig.suptitle("Sensitivity (grey: the bootstrap 95 % interval holds 0)", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(study, "sensitivity.png"), dpi=130)
    print(f"plot_study: wrote bands.png, sensitivity.png in {study}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_study.py STUDY")
    main(sys.argv[1])
