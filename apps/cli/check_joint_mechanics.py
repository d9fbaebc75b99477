#!/usr/bin/env python3
"""ctest cli_joint_mechanics: `raycontact joint-mechanics` on the real knee's solved walking cycle.

1. The knee and patella coordinates the gait example solved (gait --real-knee writes them as
   coordinates.sto) go through the model's frame graph: every frame's tibiofemoral and
   patellofemoral force must be the gait's own (gait.csv), to 1e-6.
2. Three frames, and a generated flexion sweep in degrees and in radians, against the CLI's
   hand-posed run (`contact --joint-zxy ... --frame casting`, the
   knee_r joint composed independently): force, moment, centre of pressure, area, pressures, to
   1e-6 relative (the CLI prints 10 significant digits).
3. The .sto header (OpenSim storage), the CSV, and with --vtp the pressure maps and the .pvd.
usage: check_joint_mechanics.py RAYCONTACT KNEE_DIR GAIT_REAL_DIR WORK_DIR
"""
import csv
import json
import math
import os
import subprocess
import sys

exe, knee, gait_dir, work = sys.argv[1:5]
os.makedirs(work, exist_ok=True)
model = os.path.join(knee, "lenhart2015.osim")
motion = os.path.join(gait_dir, "coordinates.sto")
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def close(a, b, rel=1e-6, floor=1e-9):
    return abs(a - b) <= rel * max(abs(a), abs(b)) + floor


out = os.path.join(work, "jm")
subprocess.run([exe, "joint-mechanics", model, motion, "--out", out, "--quiet"], check=True)
rows = list(csv.DictReader(open(os.path.join(out, "joint_mechanics.csv"))))
gait = list(csv.DictReader(open(os.path.join(gait_dir, "gait.csv"))))
check(len(rows) == len(gait), f"{len(rows)} frames against the gait's {len(gait)}")


def vec(r, prefix):
    return [float(r[prefix + "_" + a]) for a in "xyz"]


tf = "tf_contact.tibia_cartilage.total."
pf = "pf_contact.patella_cartilage.total."
worst = 0.0
for r, g in zip(rows, gait):
    for prefix, col in ((tf, "tf_force_N"), (pf, "pf_force_N")):
        f = math.sqrt(sum(x * x for x in vec(r, prefix + "contact_force")))
        ref = float(g[col])
        worst = max(worst, abs(f - ref) / max(ref, 1.0))
        check(close(f, ref, 1e-6, 1e-3), f"t={r['time']} {col}: joint-mechanics {f} vs gait {ref}")
print(f"forces of {len(rows)} frames vs the gait's: worst relative difference {worst:.2e}")
peak = max(rows, key=lambda r: math.sqrt(sum(x * x for x in vec(r, tf + "contact_force"))))
check(float(peak[tf + "contact_area"]) > 1e-4, "the cycle is in contact (peak area > 100 mm^2)")

# 2. Hand-posed CLI runs (the model's settings: E 10 MPa, nu 0.45, 3 mm each, lumped, linear,
# window 0..20 mm).
with open(motion) as f:
    lines = f.read().split("endheader")[1].split("\n")
head = lines[1].split("\t")
data = [dict(zip(head, map(float, l.split("\t")))) for l in lines[2:] if l.strip()]
for k in (10, 45, 70):
    q = data[k]
    args = [exe, "contact", "--casting", os.path.join(knee, "lenhart2015-R-tibia-cartilage.stl"),
            "--target", os.path.join(knee, "lenhart2015-R-femur-cartilage.stl"), "--E", "10MPa",
            "--nu", "0.45", "--thickness", "3mm", "--law", "linear", "--lumped",
            "--min-proximity", "0", "--max-proximity", "20mm", "--frame", "casting", "--json",
            "--joint-zxy", *[repr(q[n]) for n in ("knee_flex_r", "knee_add_r", "knee_rot_r")],
            *[repr(q[n]) for n in ("knee_tx_r", "knee_ty_r", "knee_tz_r")]]
    j = json.loads(subprocess.run(args, check=True, capture_output=True, text=True).stdout)["total"]
    r = rows[k]
    pairs = [(j["contact_area_m2"], float(r[tf + "contact_area"]), 1e-12),
             (j["max_pressure_Pa"], float(r[tf + "max_pressure"]), 1.0),
             (j["mean_pressure_per_face_Pa"], float(r[tf + "mean_pressure"]), 1.0),
             (j["mean_pressure_area_weighted_Pa"],
              float(r["tf_contact.tibia_cartilage.total.mean_pressure_area_weighted"]), 1.0)]
    pairs += list(zip(j["force_N"], vec(r, tf + "contact_force"), [1e-6] * 3))
    pairs += list(zip(j["moment_Nm"], vec(r, tf + "contact_moment"), [1e-6] * 3))
    pairs += list(zip(j["center_of_pressure_m"], vec(r, tf + "center_of_pressure"), [1e-9] * 3))
    for a, b, floor in pairs:
        check(close(a, b, 1e-6, floor), f"frame {k}: CLI {a} vs joint-mechanics {b}")
    print(f"frame {k} ({q['knee_flex_r']:.1f} deg flexion): CLI and joint-mechanics agree, "
          f"|F| = {j['force_magnitude_N']:.1f} N")

# 2b. A generated flexion sweep, written in degrees and in radians: every frame equals the CLI's
# hand-posed run, in the casting frame (JAM's) and, rotated by the knee's R = Rz(-flex) Rx(add)
# Ry(rot) composed here, in the femur (target) frame of the CLI's default.
sweep = [(f, 0.3 * f / 10, -0.5 * f / 10, 0.0015, 0.0002, 0.0001) for f in (0, 15, 30, 60)]
for unit in ("deg", "rad"):
    path = os.path.join(work, f"sweep_{unit}.sto")
    with open(path, "w") as f:
        f.write(f"sweep\nversion=1\ninDegrees={'yes' if unit == 'deg' else 'no'}\nendheader\n"
                "time\tknee_flex_r\tknee_add_r\tknee_rot_r\tknee_tx_r\tknee_ty_r\tknee_tz_r\n")
        for i, q in enumerate(sweep):
            ang = q[:3] if unit == "deg" else tuple(math.radians(a) for a in q[:3])
            f.write("\t".join(repr(v) for v in (0.1 * i, *ang, *q[3:])) + "\n")
    o = os.path.join(work, f"sweep_{unit}")
    subprocess.run([exe, "joint-mechanics", model, path, "--out", o, "--quiet", "--casting-only",
                    "--contacts", "tf_contact"], check=True)
    srows = list(csv.DictReader(open(os.path.join(o, "joint_mechanics.csv"))))
    check(len(srows) == len(sweep), f"sweep {unit}: {len(srows)} frames")
    for q, r in zip(sweep, srows):
        base = [exe, "contact", "--casting", os.path.join(knee, "lenhart2015-R-tibia-cartilage.stl"),
                "--target", os.path.join(knee, "lenhart2015-R-femur-cartilage.stl"), "--E", "10MPa",
                "--nu", "0.45", "--thickness", "3mm", "--law", "linear", "--min-proximity", "0",
                "--max-proximity", "20mm", "--json", "--joint-zxy", *map(repr, q)]
        jc = json.loads(subprocess.run(base + ["--frame", "casting"], check=True,
                                       capture_output=True, text=True).stdout)["total"]
        jt = json.loads(subprocess.run(base, check=True, capture_output=True, text=True).stdout)["total"]
        fc = vec(r, tf + "contact_force")
        for a, b in zip(jc["force_N"], fc):
            check(close(a, b, 1e-6, 1e-6), f"sweep {unit} flex {q[0]}: casting-frame force {a} vs {b}")
        check(close(jc["contact_area_m2"], float(r[tf + "contact_area"]), 1e-6, 1e-12),
              f"sweep {unit} flex {q[0]}: area")
        fl, ad, ro = (math.radians(a) for a in q[:3])
        def rz(t): return [[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]]
        def rx(t): return [[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]]
        def ry(t): return [[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]]
        def mul(a, b): return [[sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        R = mul(mul(rz(-fl), rx(ad)), ry(ro))
        ft = [sum(R[i][k] * fc[k] for k in range(3)) for i in range(3)]
        for a, b in zip(jt["force_N"], ft):
            check(close(a, b, 1e-6, 1e-6), f"sweep {unit} flex {q[0]}: femur-frame force {a} vs R F {b}")
    forces = [math.sqrt(sum(x * x for x in vec(r, tf + "contact_force"))) for r in srows]
    check(min(forces) > 50, f"sweep {unit}: every frame in contact ({forces})")
    print(f"sweep in {unit}: {len(srows)} frames ({', '.join(f'{f:.0f}' for f in forces)} N) "
          "equal the CLI's hand-posed runs in both frames")

# 3. Files.
with open(os.path.join(out, "joint_mechanics.sto")) as f:
    sto = f.read().split("\n")
check(sto[0] == "joint_mechanics" and "inDegrees=no" in sto and "endheader" in sto,
      "the .sto has an OpenSim header")
ncol = int([l for l in sto if l.startswith("nColumns=")][0].split("=")[1])
check(ncol == len(rows[0]), f".sto nColumns {ncol} vs CSV columns {len(rows[0])}")
vtp = os.path.join(work, "jm_vtp")
subprocess.run([exe, "joint-mechanics", model, motion, "--out", vtp, "--quiet", "--vtp",
                "--frames", "40:44:2", "--contacts", "tf_contact"], check=True)
files = sorted(os.listdir(os.path.join(vtp, "vtp")))
check(len(files) == 6, f"3 frames x 2 meshes of VTP, got {files}")
check(all('Name="pressure_Pa"' in open(os.path.join(vtp, "vtp", f)).read() for f in files),
      "every VTP has pressure_Pa")
pvd = open(os.path.join(vtp, "joint_mechanics.pvd")).read()
check(pvd.count("<DataSet") == 6, "the .pvd lists the 6 files")
if failures:
    print(f"{len(failures)} checks failed")
    sys.exit(1)
print("joint-mechanics ok")
