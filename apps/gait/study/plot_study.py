#!/usr/bin/env python3
"""Plots of a gait study: python3 plot_study.py STUDY (reads STUDY/curves.csv, sensitivity.csv).

Writes STUDY/bands.png (median and 5-95 % band over the variants of the tibiofemoral force, the
medial share and the peak pressures, per frame) and STUDY/sensitivity.png (Spearman's rho of each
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
    fig.suptitle(f"{len(variants)} variants")
    fig.tight_layout()
    fig.savefig(os.path.join(study, "bands.png"), dpi=130)

    with open(os.path.join(study, "sensitivity.csv"), newline="") as f:
        sens = list(csv.DictReader(f))
    outputs = [k for k in sens[0] if k != "input" and k not in ("frames_converged", "iterations")]
    inputs = [r["input"] for r in sens]
    grid = [[float(r[k]) if r[k] != "nan" else float("nan") for k in outputs] for r in sens]
    fig, ax = plt.subplots(figsize=(1.0 + 0.7 * len(outputs), 1.2 + 0.45 * len(inputs)))
    im = ax.imshow(grid, cmap="RdBu_r", vmin=-1, vmax=1, aspect="auto")
    ax.set_xticks(range(len(outputs)), outputs, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(len(inputs)), inputs, fontsize=8)
    for i, row in enumerate(grid):
        for j, v in enumerate(row):
            ax.text(j, i, "" if math.isnan(v) else f"{v:.2f}", ha="center", va="center", fontsize=7)
    fig.colorbar(im, ax=ax, label="Spearman's rho")
    ax.set_title("Sensitivity: rank correlation of inputs and outputs")
    fig.tight_layout()
    fig.savefig(os.path.join(study, "sensitivity.png"), dpi=130)
    print(f"plot_study: wrote bands.png, sensitivity.png in {study}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: plot_study.py STUDY")
    main(sys.argv[1])
