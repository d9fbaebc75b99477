#!/usr/bin/env python3
"""ctest jam_plot_lookups: JAM's own walking plot script finds its columns in our files.

OpenSim JAM's `examples/walking/analysis/generate_walking_results_plots.m` (opensim-jam fb77705)
reads three files with `read_opensim_mot.m` and picks columns with `find(contains(labels, NAME))`:
the COMAK values (12 knee and patella coordinates), the JointMechanicsTool ForceReporter forces
(`tf_contact.casting.total.contact_force_y`, JAM 2020's label) and the COMAK activations (six
muscles). No MATLAB here: this script re-expresses the reader's parsing rules (a name line, header
lines up to `endheader` of which nRows/datarows and nColumns/datacolumns size the table, one label
line of whitespace-separated names, rows read as numbers) and the lookups, on
- `raycontact-gait comak`'s walking_values.sto and walking_activation.sto, and
- `raycontact joint-mechanics --settings` on JAM's own joint_mechanics_settings.xml of that
  example (COMAK's states file), `--jam-labels 2020`, into walking_ForceReporter_forces.sto,
and JAM's anterior-laxity script's ACL lookup (contains 'ACL', endsWith 'force_total' / 'strain') on
the same ForceReporter file; and fails unless every lookup finds exactly one column (what the script's plots assume) of finite
numbers, the settings' time processing gives 101 frames over 1.26-2.32 s, and the 2020 force
column equals the 2021 file's tibia_cartilage column (moments negated).
usage: check_jam_plot_lookups.py RAYCONTACT KNEE_DIR GAIT_COMAK_DIR WORK_DIR
"""
import math
import os
import subprocess
import sys

exe, knee, comak_dir, work = sys.argv[1:5]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def read_opensim_mot(path):
    """read_opensim_mot.m's rules: returns (data rows, labels)."""
    with open(path) as f:
        lines = f.read().split("\n")
    i = 1  # line 0: the file name
    nr = nc = None
    while not lines[i].lower().startswith("endheader"):
        parts = lines[i].replace("=", " ").split()
        if len(parts) == 2:
            var, value = parts[0].lower(), parts[1]
            if var in ("nrows", "datarows"):
                nr = int(float(value))
            elif var in ("ncolumns", "datacolumns"):
                nc = int(float(value))
        i += 1
        if i >= len(lines):
            raise SystemExit(f"{path}: reached EOF before endheader")
    if nr is None or nc is None:
        raise SystemExit(f"{path}: the header has no nRows/nColumns (read_opensim_mot.m needs both)")
    labels = lines[i + 1].split()[:nc]
    if len(labels) != nc:
        raise SystemExit(f"{path}: nColumns={nc} but the label line has {len(labels)} names")
    data = []
    for line in lines[i + 2:i + 2 + nr]:
        data.append([float(x) for x in line.split()])
    check(len(data) == nr and all(len(r) == nc for r in data),
          f"{path}: {len(data)} rows of {nc} numbers expected {nr}")
    return data, labels


def lookup(data, labels, name, path):
    ind = [k for k, label in enumerate(labels) if name in label]  # MATLAB contains()
    check(len(ind) == 1, f"{os.path.basename(path)}: contains(labels, '{name}') finds {len(ind)} "
                         f"columns {[labels[k] for k in ind][:4]}")
    if len(ind) != 1:
        return None
    col = [r[ind[0]] for r in data]
    check(all(math.isfinite(x) for x in col), f"{name}: non-finite values")
    return col


values = os.path.join(comak_dir, "walking_values.sto")
activation = os.path.join(comak_dir, "walking_activation.sto")
vd, vl = read_opensim_mot(values)
for c in ("knee_flex_r", "knee_add_r", "knee_rot_r", "knee_tx_r", "knee_ty_r", "knee_tz_r",
          "pf_flex_r", "pf_rot_r", "pf_tilt_r", "pf_tx_r", "pf_ty_r", "pf_tz_r"):
    lookup(vd, vl, c, values)
ad, al = read_opensim_mot(activation)
for m in ("soleus", "gasmed_r", "recfem_r", "semimem_r", "glmed1_r", "glmin1_r"):
    lookup(ad, al, m, activation)
print(f"walking_values.sto: 12 coordinates found; walking_activation.sto: 6 muscles found "
      f"({len(vd)} and {len(ad)} rows)")

# The forces as JAM's example makes them: its joint_mechanics_settings.xml (data/lenhart2015/
# joint_mechanics/, paths aside unchanged: COMAK's states 1.26-2.32 s normalized to 101 frames,
# every contact, ligament and muscle, a ForceReporter, .h5 and VTP on) into
# results/joint-mechanics/walking_ForceReporter_forces.sto, the path the plot script reads.
settings = os.path.join(knee, "joint_mechanics", "joint_mechanics_settings.xml")
runs = {}
for year in ("2020", "2021"):
    out = os.path.join(work, year, "results", "joint-mechanics")
    subprocess.run([exe, "joint-mechanics", "--settings", settings, "--out", out, "--quiet",
                    "--no-vtp", "--jam-labels", year], check=True)
    runs[year] = read_opensim_mot(os.path.join(out, "walking_ForceReporter_forces.sto"))
    check(os.path.isfile(os.path.join(out, "walking.h5")) or year == "2020",
          "the settings' write_h5_file gives walking.h5")
fd, fl = runs["2020"]
t = [r[0] for r in fd]
check(len(fd) == 101 and abs(t[0] - 1.26) < 1e-9 and abs(t[-1] - 2.32) < 1e-9,
      f"normalize_to_cycle: {len(fd)} frames {t[0]}-{t[-1]} s, expected 101 over 1.26-2.32 s")
force = lookup(fd, fl, "tf_contact.casting.total.contact_force_y", "walking_ForceReporter_forces.sto")
check(not any("femur_cartilage" in label or "tibia_cartilage" in label for label in fl),
      "2020 labels name no mesh")
check(sum(1 for label in fl if label.startswith("tf_contact.")) == 35,
      "JAM 2020 writes 35 columns per contact")
d21, l21 = runs["2021"]
ref = lookup(d21, l21, "tf_contact.tibia_cartilage.total.contact_force_y", "2021")
for lig in ("MCLs1.force_total", "ACLam1.strain_rate", "PT1.lengthening_speed"):  # unique names
    lookup(fd, fl, lig, "2020 ligament")
# JAM's anterior-laxity plot script (generate_anterior_laxity_results_plots.m) picks the ACL's
# bundles from a ForceReporter file: find(and(contains(labels, 'ACL'), endsWith(labels, X))).
for suffix in ("force_total", "strain"):
    acl = [label for label in fl if "ACL" in label and label.endswith(suffix)]
    check(len(acl) == 12, f"ACL bundles ending {suffix}: {len(acl)} ({acl[:3]}...), the Lenhart "
                          f"model has 12 (ACLam1-6, ACLpl1-6)")
print("the anterior-laxity script's ACL lookups: 12 bundles' force_total and strain found")
for mus in ("vasmed_r.activation", "soleus_r.length"):
    lookup(fd, fl, mus, "2020 muscle")
if force and ref:
    worst = max(abs(a - b) for a, b in zip(force, ref))
    peak = max(abs(x) for x in ref)
    check(worst == 0 and peak > 500, f"2020 vs 2021 force_y: worst {worst}, peak {peak}")
    print(f"walking_ForceReporter_forces.sto from JAM's settings (--jam-labels 2020): "
          f"tf_contact.casting.total.contact_force_y found, {len(force)} frames "
          f"{t[0]:.2f}-{t[-1]:.2f} s, peak {peak:.1f} N, equal to the 2021 column")
    m20 = lookup(fd, fl, "tf_contact.casting.total.contact_moment_x", "2020")
    m21 = lookup(d21, l21, "tf_contact.tibia_cartilage.total.contact_moment_x", "2021")
    if m20 and m21:
        check(all(a == -b for a, b in zip(m20, m21)) and max(map(abs, m21)) > 0,
              "2020 moments are F x c, the 2021 file's c x F negated")
# `raycontact-gait comak --h5`: the solution's joint mechanics and COMAK's convergence per frame.
h5 = os.path.join(comak_dir, "joint_mechanics.h5")
try:
    import h5py
except ImportError:
    h5py = None
    print(f"h5py is not importable by {sys.executable}: the .h5 check is skipped")
if os.path.isfile(h5) and h5py:
    jd, jl = read_opensim_mot(os.path.join(comak_dir, "joint_mechanics.sto"))
    with h5py.File(h5, "r") as f:
        n = len(f["/comak/time"])
        check(n == len(jd) == len(f["/time"]), f"/comak/time has {n} frames, the table {len(jd)}")
        check(all(f["/comak/converged"][()] == 1), "every frame converged")
        its = int(sum(f["/comak/iterations"][()]))
        check(its > n, f"{its} iterations")
        fy = f["/lenhart2015/forceset/Smith2018ArticularContactForce/tf_contact/tibia_cartilage/total_contact_force"][:, 1]
        col = lookup(jd, jl, "tf_contact.tibia_cartilage.total.contact_force_y", "joint_mechanics.sto")
        if col:
            worst = max(abs(a - b) / max(abs(b), 1.0) for a, b in zip(fy, col))
            check(worst < 1e-9, f"the .h5's force vs the table: {worst}")
        print(f"raycontact-gait comak --h5: /comak over {n} frames ({its} iterations, all converged), "
              f"contact forces equal to joint_mechanics.sto")
if failures:
    sys.exit(f"{len(failures)} failures")
print("JAM's walking plot lookups: all found")
