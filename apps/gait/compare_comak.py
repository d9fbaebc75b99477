#!/usr/bin/env python3
"""ctest gait_real_vs_comak: the real knee's walking cycle (raycontact-gait --real-knee) against
OpenSim JAM's own COMAK solution of the same model and trial (data/lenhart2015/comak/: JAM's
examples/walking/results/comak, opensim-jam at fb77705).

COMAK's contact forces are not in its outputs; they are recomputed along its kinematics
(walking_values.sto) by `raycontact joint-mechanics` (which reproduces JAM's JointMechanicsTool:
ctest cli_joint_mechanics), medial = JAM region 4 (z < 0 in the tibia frame), lateral = region 5,
as the gait program splits them. Muscle forces from COMAK's walking_force.sto. Our frames are
COMAK's (the settings' 1.21, 1.22, ..., 2.32 s; another --frames count is interpolated linearly
from COMAK's). Stance: the gait's own stance flag (the right foot's ground reaction > 20 N).

Printed: tibiofemoral total, medial and lateral force RMSE over stance (BW) and correlation, the
stance medial share, the push-off peak (largest total force in stance after 30 % of the cycle),
knee rotation RMS over the cycle (deg), and the peak forces of the major muscle groups (vasti,
hamstrings, gastrocnemii, soleus, rectus). Fails outside issue 26's targets (BOUNDS); prints
each as met or NOT met.
usage: compare_comak.py RAYCONTACT KNEE_DIR GAIT_REAL_DIR WORK_DIR [--plot PNG]
                        [--comak DIR] [--prefix PREFIX]
(--plot: the curves side by side, drawn with matplotlib where it is installed; --comak: the folder
of COMAK's PREFIX_values.sto and PREFIX_force.sto, default KNEE_DIR/comak with prefix walking: the
held-back case is comak/muscle_weights with prefix walking_muscle_weights.)
"""
import csv
import math
import os
import subprocess
import sys

from sto import read_sto  # this folder

exe, knee, gait_dir, work = sys.argv[1:5]
plot = sys.argv[sys.argv.index("--plot") + 1] if "--plot" in sys.argv else None
os.makedirs(work, exist_ok=True)
comak = sys.argv[sys.argv.index("--comak") + 1] if "--comak" in sys.argv else os.path.join(knee, "comak")
run_prefix = sys.argv[sys.argv.index("--prefix") + 1] if "--prefix" in sys.argv else "walking"
# --known-miss NAME: a bound this case is known to miss (printed NOT met, not failed): for a held-back
# case, where a miss is a finding to report, not a reason to tune.
known = {sys.argv[i + 1] for i, a in enumerate(sys.argv) if a == "--known-miss"}


def interp(ts, xs, t):
    if t <= ts[0]:
        return xs[0]
    for i in range(1, len(ts)):
        if t <= ts[i]:
            w = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
            return xs[i - 1] * (1 - w) + xs[i] * w
    return xs[-1]


def mag(r, prefix):
    return math.sqrt(sum(float(r[prefix + "_" + a]) ** 2 for a in "xyz"))


# COMAK's contact along its kinematics.
jm_dir = os.path.join(work, "jm_comak")
subprocess.run([exe, "joint-mechanics", os.path.join(knee, "lenhart2015.osim"),
                os.path.join(comak, run_prefix + "_values.sto"), "--out", jm_dir, "--quiet"], check=True)
jm = list(csv.DictReader(open(os.path.join(jm_dir, "joint_mechanics.csv"))))
tf = "tf_contact.tibia_cartilage."
c_time = [float(r["time"]) for r in jm]
c_total = [mag(r, tf + "total.contact_force") for r in jm]
c_medial = [mag(r, tf + "regional.contact_force_4") for r in jm]
c_lateral = [mag(r, tf + "regional.contact_force_5") for r in jm]
values = read_sto(os.path.join(comak, run_prefix + "_values.sto"))
forces = read_sto(os.path.join(comak, run_prefix + "_force.sto"))

gait = list(csv.DictReader(open(os.path.join(gait_dir, "gait.csv"))))
bw = float(gait[0]["tf_force_N"]) / float(gait[0]["tf_force_bw"])
times = [float(g["time_s"]) for g in gait]  # the trial's time of each frame
stance = [g["stance"] in ("1", "true", "True") for g in gait]


def rmse(ours, theirs, mask):
    d = [(a - b) ** 2 for a, b, m in zip(ours, theirs, mask) if m]
    return math.sqrt(sum(d) / len(d))


def corr(xs, ys):
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxy = sum((x - mx) * (y - my) for x, y in zip(xs, ys))
    sx = math.sqrt(sum((x - mx) ** 2 for x in xs))
    sy = math.sqrt(sum((y - my) ** 2 for y in ys))
    return sxy / (sx * sy)


results, curves = {}, {}
for name, col, ref in (("total", "tf_force_N", c_total), ("medial", "tf_medial_N", c_medial),
                       ("lateral", "tf_lateral_N", c_lateral)):
    ours = [float(g[col]) / bw for g in gait]
    theirs = [interp(c_time, ref, t) / bw for t in times]
    curves[name] = (ours, theirs)
    results[f"tf_{name}_rmse_bw"] = rmse(ours, theirs, stance)
    xs = [a for a, m in zip(ours, stance) if m]
    ys = [b for b, m in zip(theirs, stance) if m]
    results[f"tf_{name}_r"] = corr(xs, ys)
    if name == "total":
        late = [i for i, g in enumerate(gait) if float(g["percent_cycle"]) >= 30 and stance[i]]
        results["push_off_peak_bw"] = max(ours[i] for i in late)
        results["comak_push_off_peak_bw"] = max(theirs[i] for i in late)
    if name == "medial":
        med_ours, med_theirs = xs, ys
    if name == "lateral":
        lat_ours, lat_theirs = xs, ys
results["medial_share_pct"] = 100 * sum(med_ours) / (sum(med_ours) + sum(lat_ours))
results["comak_medial_share_pct"] = 100 * sum(med_theirs) / (sum(med_theirs) + sum(lat_theirs))
rot = [float(g["knee_rot_r_deg"]) for g in gait]
rot_c = [interp(values["time"], values["knee_rot_r"], t) for t in times]
results["knee_rotation_rms_deg"] = math.sqrt(sum((a - b) ** 2 for a, b in zip(rot, rot_c)) / len(rot))
groups = {"vasti": ["vasint_r", "vaslat_r", "vasmed_r"],
          "hamstrings": ["bflh_r", "bfsh_r", "semimem_r", "semiten_r"],
          "gastrocnemii": ["gaslat_r", "gasmed_r"], "soleus": ["soleus_r"], "rectus": ["recfem_r"]}
for g, ms in groups.items():
    ours_c = [sum(float(r[f"mus_{m}_N"]) for m in ms) for r in gait]
    theirs_c = [sum(interp(forces["time"], forces[f"/forceset/{m}"], t) for m in ms) for t in times]
    curves[g] = (ours_c, theirs_c)
    ours, theirs = max(ours_c), max(theirs_c)
    results[f"{g}_peak_N"], results[f"comak_{g}_peak_N"] = ours, theirs
    results[f"{g}_peak_rel"] = abs(ours - theirs) / theirs

# Issue 26's targets, enforced (BOUNDS) and printed as met or not (TARGETS): the program solves
# COMAK's problem as JAM's settings file states it (volume-weighted cost, its primary
# coordinates, its secondary damping toward the previous frame).
TARGETS = {"tf_total_rmse_bw": 0.2, "tf_medial_rmse_bw": 0.2, "tf_lateral_rmse_bw": 0.2,
           "knee_rotation_rms_deg": 3.0}
BOUNDS = {**TARGETS, "medial_share_diff_points": 3.0, "push_off_peak_rel": 0.1,
          **{g + "_peak_rel": 0.2 for g in groups}}
results["medial_share_diff_points"] = abs(results["medial_share_pct"] - results["comak_medial_share_pct"])
results["push_off_peak_rel"] = abs(results["push_off_peak_bw"] / results["comak_push_off_peak_bw"] - 1)
print(f"real knee vs COMAK ({os.path.relpath(comak, knee)}/{run_prefix}_*.sto), {sum(stance)} stance frames of {len(gait)}, BW = {bw:.1f} N")
for k, v in results.items():
    print(f"  {k:28s} {v:10.4f}")
met = []
for k, t in TARGETS.items():
    met.append(f"{k} {'met' if results[k] <= t else 'NOT met'} ({results[k]:.3f} vs <= {t})")
share, pk = results["medial_share_diff_points"], results["push_off_peak_rel"]
met.append(f"medial share {'met' if share <= 3 else 'NOT met'} ({share:.1f} points vs <= 3)")
met.append(f"push-off peak {'met' if pk <= 0.1 else 'NOT met'} ({100 * pk:.1f} % vs <= 10 %)")
for g in groups:
    met.append(f"{g} peak {'met' if results[g + '_peak_rel'] <= 0.2 else 'NOT met'} "
               f"({100 * results[g + '_peak_rel']:.0f} % vs <= 20 %)")
print("issue 26 targets:\n  " + "\n  ".join(met))
if plot:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("compare_comak.py: matplotlib not installed, no plot")
    else:
        pc = [float(g["percent_cycle"]) for g in gait]
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
        for k, c in (("total", "k"), ("medial", "tab:blue"), ("lateral", "tab:red")):
            ax[0].plot(pc, curves[k][0], c, label=f"{k}, raycontact")
            ax[0].plot(pc, curves[k][1], c, ls="--", label=f"{k}, COMAK")
        ax[0].set(title="tibiofemoral contact force", xlabel="% gait cycle", ylabel="BW")
        ax[0].legend(fontsize=7)
        ax[1].plot(pc, rot, "k", label="raycontact")
        ax[1].plot(pc, rot_c, "k--", label="COMAK")
        ax[1].set(title="knee rotation (knee_rot_r)", xlabel="% gait cycle", ylabel="deg")
        ax[1].legend(fontsize=7)
        for (g, c) in zip(groups, ("tab:blue", "tab:green", "tab:red", "tab:purple", "tab:orange")):
            ax[2].plot(pc, [x / bw for x in curves[g][0]], c, label=f"{g}")
            ax[2].plot(pc, [x / bw for x in curves[g][1]], c, ls="--")
        ax[2].set(title="muscle forces (solid: raycontact, dashed: COMAK)", xlabel="% gait cycle", ylabel="BW")
        ax[2].legend(fontsize=7)
        for a in ax:
            a.axvspan(0, max(p for p, st in zip(pc, stance) if st), color="0.93", zorder=0)
        fig.suptitle(f"Lenhart 2015 walking ({run_prefix}): raycontact-gait against OpenSim JAM's COMAK "
                     f"(stance shaded; TF RMSE over stance {results['tf_total_rmse_bw']:.2f} BW)")
        fig.tight_layout()
        fig.savefig(plot, dpi=110)
        print("compare_comak.py: wrote", plot)
failures = [f"{k} = {results[k]:.4f} above its bound {b}" for k, b in BOUNDS.items()
            if not results[k] <= b and k not in known]
for k in sorted(known):
    print(f"known miss (not failed): {k} = {results[k]:.4f}, bound {BOUNDS[k]}")
# The run's COMAK-layout outputs (write_comak_outputs): COMAK's file names, COMAK's columns, and
# the same numbers as gait.csv.
prefix = os.path.join(gait_dir, run_prefix)
if os.path.exists(prefix + "_values.sto"):
    ov, of, oa = (read_sto(f"{prefix}_{k}.sto") for k in ("values", "force", "activation"))
    if list(ov) != list(values):
        failures.append("walking_values.sto: columns differ from COMAK's")
    # The comparison rests on the same input: every coordinate COMAK did not solve (prescribed and
    # primary: the processed trial) must be COMAK's own, or the reference ran on another trial.
    solved = {c for c in values if c.startswith(("knee_", "pf_")) and c.endswith("_r")
              and c != "knee_flex_r"}
    inputs = [c for c in values if c != "time" and c not in solved and c in ov]
    worst_input, worst_name = 0.0, ""
    for c in inputs:
        for i in range(min(len(ov[c]), len(values[c]))):
            d = abs(ov[c][i] - values[c][i])
            if d > worst_input:
                worst_input, worst_name = d, c
    print(f"inputs: {len(inputs)} prescribed and primary coordinates, worst difference to COMAK's "
          f"{worst_input:.1e} ({worst_name or '-'}; degrees or m)")
    if worst_input > 1e-6:
        failures.append(f"the trial differs from the one COMAK solved: {worst_name} by {worst_input:.3g} "
                        "(another coordinates file or filter)")
    muscles = [c for c in of if c.startswith("/forceset/") and not c.endswith("_reserve")]
    if sorted(muscles) != sorted(c for c in forces if c.startswith("/forceset/") and not c.endswith("_reserve")):
        failures.append("walking_force.sto: muscle columns differ from COMAK's")
    if list(of) != list(oa):
        failures.append("walking_force.sto and walking_activation.sto: different columns")
    reserves = [c for c in of if c.endswith("_reserve")]
    missing = [c for c in reserves if c not in forces]
    if missing:
        failures.append(f"walking_force.sto: reserves not in COMAK's file: {missing}")
    worst = 0.0
    for i, g in enumerate(gait):
        if abs(ov["time"][i] - times[i]) > 1e-9:
            failures.append(f"walking_values.sto: time {ov['time'][i]} at frame {i}, expected {times[i]}")
            break
        worst = max(worst, abs(ov["knee_rot_r"][i] - float(g["knee_rot_r_deg"])))
        for c in muscles:
            ref = float(g["mus_" + c[len("/forceset/"):] + "_N"])
            worst = max(worst, abs(of[c][i] - ref) / max(abs(ref), 1.0))
    # joint-mechanics reads our values file as it reads COMAK's: the same contact as the gait's.
    jm_ours = os.path.join(work, "jm_ours")
    subprocess.run([exe, "joint-mechanics", os.path.join(knee, "lenhart2015.osim"), prefix + "_values.sto",
                    "--out", jm_ours, "--quiet"], check=True)
    for r, g in zip(csv.DictReader(open(os.path.join(jm_ours, "joint_mechanics.csv"))), gait):
        ref = float(g["tf_force_N"])
        worst = max(worst, abs(mag(r, tf + "total.contact_force") - ref) / max(ref, 1.0))
    print(f"COMAK-layout outputs: {len(ov) - 1} coordinates, {len(muscles)} muscles, {len(reserves)} reserves; "
          f"worst difference to gait.csv (and of joint-mechanics along walking_values.sto) {worst:.1e}")
    if worst > 1e-6:
        failures.append(f"walking_*.sto differ from gait.csv by {worst}")
else:
    failures.append(f"{prefix}_values.sto: not written")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
