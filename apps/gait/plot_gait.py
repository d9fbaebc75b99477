#!/usr/bin/env python3
"""Plots of the gait example: python3 plot_gait.py DIR (reads DIR/gait.csv, DIR/plateau_outline.csv).

Writes DIR/fig5_pressure_area.png (the paper's Figure 5: medial/lateral mean pressure and contact
area over the cycle), DIR/contact_forces.png (TF total/medial/lateral and PF force in body weights
with the in-vivo band of instrumented implants), DIR/cop_paths.png (centres of pressure on the
tibial plateau outline coloured by % cycle) and DIR/soft_tissue.png (ligament and muscle forces).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot_gait: {path} has no rows")
    return {k: [float(r[k]) for r in rows] for k in rows[0] if k != "contact_warnings"}  # text


STANCE_END = 62.0  # % cycle; replaced by the CSV's stance column (the force plate) when read


def stance(ax):
    ax.axvspan(0, STANCE_END, color="0.93", zorder=0)
    ax.text(STANCE_END / 2, 1.0, "stance", transform=ax.get_xaxis_transform(), ha="center", va="top",
            color="0.5")
    ax.set_xlim(0, 100)
    ax.set_xlabel("% gait cycle")


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=130)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_gait.py DIR")
    out = sys.argv[1]
    d = read(os.path.join(out, "gait.csv"))
    global STANCE_END
    if "stance" in d and any(d["stance"]):
        STANCE_END = max(p for p, s in zip(d["percent_cycle"], d["stance"]) if s)
    pc = d["percent_cycle"]

    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    ax[0].plot(pc, d["tf_medial_mean_MPa"], label="medial")
    ax[0].plot(pc, d["tf_lateral_mean_MPa"], label="lateral")
    ax[0].set_ylabel("mean pressure (MPa)")
    ax[0].legend()
    ax[1].plot(pc, d["tf_medial_area_mm2"], label="medial")
    ax[1].plot(pc, d["tf_lateral_area_mm2"], label="lateral")
    ax[1].set_ylabel("contact area (mm$^2$)")
    for a in ax:
        stance(a)
    ax[0].set_title("Tibial plateau: mean pressure and contact area (cf. paper Fig. 5)")
    save(fig, out, "fig5_pressure_area.png")

    fig, ax = plt.subplots(figsize=(7, 4))
    ax.axhspan(2.2, 2.6, xmin=0, xmax=STANCE_END / 100, color="tab:green", alpha=0.2,
               label="in-vivo peak, walking (2.2-2.6 BW, Kutzner 2010)")
    ax.plot(pc, d["tf_force_bw"], "k", label="TF total")
    ax.plot(pc, d["tf_medial_bw"], label="TF medial")
    ax.plot(pc, d["tf_lateral_bw"], label="TF lateral")
    ax.plot(pc, d["pf_force_bw"], "--", label="PF")
    ax.set_ylabel("contact force (BW)")
    stance(ax)
    ax.legend(fontsize=8)
    save(fig, out, "contact_forces.png")

    fig, ax = plt.subplots(figsize=(6, 5))
    outline = os.path.join(out, "plateau_outline.csv")
    if os.path.exists(outline):
        with open(outline, newline="") as f:
            rows = list(csv.DictReader(f))
        segments = {}
        for r in rows:
            segments.setdefault(r["segment"], []).append((float(r["z_mm"]), float(r["x_mm"])))
        for pts in segments.values():
            ax.plot([p[0] for p in pts], [p[1] for p in pts], color="0.4", lw=0.8)
    for side, marker in (("medial", "o"), ("lateral", "s")):
        z = d[f"cop_{side}_z_mm"]
        x = d[f"cop_{side}_x_mm"]
        keep = [i for i in range(len(pc)) if x[i] == x[i]]
        sc = ax.scatter([z[i] for i in keep], [x[i] for i in keep], c=[pc[i] for i in keep], cmap="viridis",
                        vmin=0, vmax=100, marker=marker, s=18, label=side)
    fig.colorbar(sc, ax=ax, label="% gait cycle")
    ax.set_aspect("equal")
    ax.set_xlabel("mediolateral z (mm, + lateral)")
    ax.set_ylabel("anterior-posterior x (mm, + anterior)")
    ax.set_title("Centres of pressure on the tibial plateau (tibia frame)")
    ax.legend(fontsize=8)
    save(fig, out, "cop_paths.png")

    fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
    styles = ["-", "--", ":", "-."]  # a new line style after each round of the 10 colours
    for row, prefix in enumerate(("lig_", "mus_")):
        for n, k in enumerate(k for k in d if k.startswith(prefix)):
            ax[row].plot(pc, d[k], styles[(n // 10) % 4], color=f"C{n % 10}", label=k[4:-2])
    ax[0].set_ylabel("ligament force (N)")
    ax[1].set_ylabel("muscle force (N)")
    for a in ax:
        stance(a)
        a.legend(fontsize=6, ncol=4)
    save(fig, out, "soft_tissue.png")
    print(f"plot_gait: wrote fig5_pressure_area.png, contact_forces.png, cop_paths.png, soft_tissue.png in {out}")


if __name__ == "__main__":
    main()
