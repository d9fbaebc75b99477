#!/usr/bin/env python3
"""Plots the demo's sphere-on-layer forces against the closed form: DIR/sphere_force.png and .svg."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(out_dir: str) -> int:
    rows = list(csv.DictReader(open(f"{out_dir}/sphere_force.csv")))
    if not rows:
        print("plot_demo: no rows in sphere_force.csv", file=sys.stderr)
        return 1
    fig, (ax, ax_err) = plt.subplots(1, 2, figsize=(10, 4))
    for law, colour in (("linear", "tab:blue"), ("log", "tab:red")):
        r = [x for x in rows if x["law"] == law]
        d = [float(x["indentation_mm"]) for x in r]
        ax.plot(d, [float(x["force_closed_form_N"]) for x in r], "-", color=colour, label=f"{law} law, closed form")
        ax.plot(d, [float(x["force_N"]) for x in r], "o", color=colour, mfc="none", label=f"{law} law, raycontact")
        ax_err.plot(d, [100 * abs(float(x["relative_error"])) for x in r], "o-", color=colour, label=law)
    ax.set_xlabel("indentation [mm]")
    ax.set_ylabel("contact force [N]")
    ax.set_title("50 mm sphere into a 6 mm layer (E = 10 MPa, nu = 0.45)")
    ax.legend(fontsize=8)
    ax_err.set_xlabel("indentation [mm]")
    ax_err.set_ylabel("|relative force error| [%]")
    ax_err.set_yscale("log")
    ax_err.legend()
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(f"{out_dir}/sphere_force.{ext}", dpi=120)
    print(f"wrote {out_dir}/sphere_force.png and .svg")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "results"))
