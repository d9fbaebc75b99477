#!/usr/bin/env python3
"""ctest gait_comak_both_knees: COMAK on both knees of one model, from one settings file.

The model is data/lenhart2015/make_bilateral.py's: the Lenhart model with its left leg replaced
by the mirror image of its right leg; the settings are JAM's walking example with both legs' hip,
knee and ankle primary and both knees' 11 secondary coordinates. Checked, with the numbers
printed:
1. the mirrored leg is the right leg's mirror image: joint-mechanics along COMAK's own solution
   with the left coordinates set to the right ones gives the left contacts the right contacts'
   forces (x, y equal, z opposite) on both meshes of both pairs (bound 1e-6 N: the same
   arithmetic on mirrored numbers);
2. the right knee of the both-knees run is the one-knee run on the same model and trial, to the
   last printed digit (the two legs' problems are independent: make_problems solves each), and
   within 1e-4 N / 1e-6 deg of the one-knee run on the shipped model (gait_real: its bodies are
   summed in another order);
3. every frame of both knees converges (exit status 0), the left knee has both compartments
   loaded in every frame of its stance, and COMAK's merged tables carry each knee's solution
   (its knee rotation and muscle forces equal its own gait.csv to 1e-6 of their size, the
   csv's 7 significant digits).
usage: check_both_knees.py RAYCONTACT_GAIT RAYCONTACT KNEE_DIR GAIT_REAL_DIR WORK_DIR
"""
import csv
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

from sto import read_sto  # this folder

gait_exe, cli_exe, knee, gait_real, work = sys.argv[1:6]
os.makedirs(work, exist_ok=True)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


model_dir = os.path.join(work, "model")
subprocess.run([sys.executable, os.path.join(knee, "make_bilateral.py"), knee, model_dir], check=True)
settings = os.path.join(model_dir, "comak_settings_both_knees.xml")

# 1. The mirrored leg, posed as the right one.
values = read_sto(os.path.join(knee, "comak", "walking_values.sto"))
with open(os.path.join(knee, "comak", "walking_values.sto")) as fh:
    header = fh.read().split("endheader")[0]
legs = ("hip_", "knee_", "pf_", "ankle_", "subt_", "mtp_")
names = [c for c in values if not c.startswith("pf_l_") and not (c.endswith("_l") and c.startswith(legs))]
right = [c for c in names if c.endswith("_r") and c.startswith(legs)]
motion = os.path.join(work, "posed_alike.sto")
with open(motion, "w") as fh:
    cols = names + [c[:-2] + "_l" for c in right]
    fh.write(header.replace(f"nColumns={len(values)}", f"nColumns={len(cols)}") + "endheader\n" + "\t".join(cols) + "\n")
    for i in range(len(values["time"])):
        fh.write("\t".join(repr(values[c][i]) for c in names + right) + "\n")
jm_dir = os.path.join(work, "jm_posed_alike")
subprocess.run([cli_exe, "joint-mechanics", os.path.join(model_dir, "lenhart2015_bilateral.osim"), motion,
                "--out", jm_dir, "--quiet"], check=True)
jm = list(csv.DictReader(open(os.path.join(jm_dir, "joint_mechanics.csv"))))
worst, largest = 0.0, 0.0
for pair, meshes in (("tf_contact", ("tibia_cartilage", "femur_cartilage")),
                     ("pf_contact", ("patella_cartilage", "femur_cartilage"))):
    for mesh in meshes:
        for a, sign in (("x", 1), ("y", 1), ("z", -1)):
            r = f"{pair}.{mesh}.total.contact_force_{a}"
            l = f"{pair}_l.{mesh}_l.total.contact_force_{a}"
            for row in jm:
                worst = max(worst, abs(float(row[r]) - sign * float(row[l])))
                largest = max(largest, abs(float(row[r])))
print(f"mirrored leg posed as the right one ({len(jm)} frames of COMAK's solution): left contact forces "
      f"vs the right's mirrored, worst {worst:.1e} N (largest component {largest:.0f} N)")
check(worst <= 1e-6, f"the mirrored leg's contact differs from the right's by {worst} N")
check(largest > 100, "no contact force along COMAK's solution")

# 2. Both knees, and the right knee alone on the same model and trial.
both = os.path.join(work, "both")
rc = subprocess.run([gait_exe, "comak", settings, "--out", both, "--no-vtp", "--no-plots", "--quiet"]).returncode
check(rc == 0, f"raycontact-gait comak (both knees) exited {rc}")
st = ET.parse(settings)
tool = st.getroot().find("COMAKTool")
prim = tool.find("primary_coordinates")
prim.text = " ".join(p for p in prim.text.split() if not p.endswith("_l"))
sec = tool.find("COMAKSecondaryCoordinateSet").find("objects")
for s in list(sec):
    if s.find("coordinate").text.strip().endswith("_l"):
        sec.remove(s)
right_settings = os.path.join(model_dir, "comak_settings_right_knee.xml")
st.write(right_settings, xml_declaration=True, encoding="UTF-8")
right_dir = os.path.join(work, "right")
rc = subprocess.run([gait_exe, "comak", right_settings, "--out", right_dir, "--no-vtp", "--no-plots", "--quiet",
                     "--results-prefix", "walking_both_knees"]).returncode
check(rc == 0, f"raycontact-gait comak (right knee) exited {rc}")
bf, bv = read_sto(os.path.join(both, "walking_both_knees_force.sto")), read_sto(os.path.join(both, "walking_both_knees_values.sto"))
rf, rv = read_sto(os.path.join(right_dir, "walking_both_knees_force.sto")), read_sto(os.path.join(right_dir, "walking_both_knees_values.sto"))
diff = max(abs(a - b) for c in rf for a, b in zip(rf[c], bf[c]))
diffq = max(abs(a - b) for c in rv if c in bv and not c.endswith("_l") and not c.startswith("pf_l")
            for a, b in zip(rv[c], bv[c]))
print(f"right knee, both knees vs alone on the same model: forces {diff:.1e} N, coordinates {diffq:.1e} (deg, m) "
      f"over {len(rf['time'])} frames, {len(rf) - 1} actuators")
check(diff == 0 and diffq == 0, "the right knee differs between the both-knees run and the one-knee run")
of = read_sto(os.path.join(gait_real, "walking_force.sto"))
ov = read_sto(os.path.join(gait_real, "walking_values.sto"))
diff = max(abs(a - b) for c in of for a, b in zip(of[c], bf[c]))
diffq = max(abs(a - b) for c in ov if c in bv and not c.endswith("_l") and not c.startswith("pf_l")
            for a, b in zip(ov[c], bv[c]))
print(f"right knee, both knees vs the shipped model's one-knee run (gait_real): forces {diff:.1e} N, "
      f"coordinates {diffq:.1e} (deg, m)")
check(diff <= 1e-4 and diffq <= 1e-6, "the right knee differs from the shipped model's one-knee run")

# 3. The left knee, and the merged tables.
left = list(csv.DictReader(open(os.path.join(both, "knee_l", "gait.csv"))))
stance = [r for r in left if r["stance"] in ("1", "true", "True")]
unloaded = [r["percent_cycle"] for r in stance if not (float(r["tf_medial_N"]) > 0 and float(r["tf_lateral_N"]) > 0)]
med = sum(float(r["tf_medial_N"]) for r in stance)
lat = sum(float(r["tf_lateral_N"]) for r in stance)
peak = max(float(r["tf_force_bw"]) for r in stance)
print(f"left knee: {len(stance)} stance frames of {len(left)}, medial share {100 * med / (med + lat):.1f} %, "
      f"TF peak {peak:.2f} BW, stance frames with a compartment unloaded: {len(unloaded)}")
check(not unloaded, f"left knee: a compartment unloaded in stance at {unloaded}")
worst = 0.0
for side in ("r", "l"):
    g = list(csv.DictReader(open(os.path.join(both, "knee_" + side, "gait.csv"))))
    for i, r in enumerate(g):
        ref = float(r[f"knee_rot_{side}_deg"])  # gait.csv: 7 significant digits
        worst = max(worst, abs(bv[f"knee_rot_{side}"][i] - ref) / max(abs(ref), 1.0))
        for c in r:
            if c.startswith("mus_") and c.endswith("_N"):
                ref = float(r[c])
                worst = max(worst, abs(bf["/forceset/" + c[4:-2]][i] - ref) / max(abs(ref), 1.0))
print(f"COMAK's tables: {len(bv) - 1} coordinates, {len(bf) - 1} actuators; worst difference to each knee's gait.csv {worst:.1e}")
check(worst <= 1e-6, f"the merged tables differ from the knees' gait.csv by {worst}")
for f in failures:
    print("FAIL:", f)
sys.exit(1 if failures else 0)
