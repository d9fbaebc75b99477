#!/usr/bin/env python3
"""End-to-end checks of `raycontact contact` input handling on the shipped real knee (tibia on
femur cartilage): every refused pose file and flag combination is refused with its reason, the
warned cases warn, --joint-zxy equals a --pose matrix computed here independently from the knee
joint's definition, --frame casting equals the target-frame result rotated into the casting frame,
and zero contact reports no centre of pressure. usage: check_cli.py RAYCONTACT_EXE KNEE_DIR TMP_DIR
"""
import json
import math
import os
import subprocess
import sys

exe, knee, tmp = sys.argv[1], sys.argv[2], sys.argv[3]
os.makedirs(tmp, exist_ok=True)
base = ["contact", "--casting", f"{knee}/lenhart2015-R-tibia-cartilage.stl",
        "--target", f"{knee}/lenhart2015-R-femur-cartilage.stl", "--E", "10MPa", "--nu", "0.45", "--law", "linear",
        "--min-proximity", "0"]
lengths = ["--thickness", "3mm", "--max-proximity", "20mm"]  # the model's settings; left out where a test sets them
failures = []


def run(*args, with_lengths=True):
    p = subprocess.run([exe, *base, *(lengths if with_lengths else []), *args], capture_output=True, text=True)
    return p.returncode, p.stdout + p.stderr


def check(name, ok, detail=""):
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else ": " + detail[-600:]))
    if not ok:
        failures.append(name)


def pose_file(name, rows):
    path = os.path.join(tmp, name)
    with open(path, "w") as f:
        f.write("\n".join(" ".join(repr(v) if isinstance(v, float) else str(v) for v in r) for r in rows) + "\n")
    return path


def refused(name, args, expect):
    rc, out = run(*args)
    check(name, rc != 0 and expect in out, f"rc {rc}, expected '{expect}' in:\n{out}")


def contact_json(*args, with_lengths=True):
    p = subprocess.run([exe, *base, *(lengths if with_lengths else []), *args, "--json"],
                       capture_output=True, text=True)
    if p.returncode != 0:
        check("json run " + " ".join(args), False, p.stdout + p.stderr)
        return None
    return json.loads(p.stdout)  # stdout is the JSON alone; warnings also go to stderr


# Refusals of pose files (tests/BAD_INPUT.md lists each).
ident = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
refused("pose: transposed (column-major) matrix",
        ["--pose", pose_file("transposed.txt", [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0.001, 0.002, 0, 1]])],
        "looks transposed")
refused("pose: bottom row not 0 0 0 1",
        ["--pose", pose_file("bottom.txt", [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.5, 1]])], "bottom row is")
refused("pose: numbers after the 16", ["--pose", pose_file("extra.txt", ident + [[7]])], "after the 16 numbers")
refused("pose: fewer than 16 numbers", ["--pose", pose_file("short.txt", ident[:3])], "expected 16 numbers")
refused("pose: a word among the numbers",
        ["--pose", pose_file("word.txt", [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, "x"], [0, 0, 0, 1]])], "is not a number")
refused("pose: mirror (det -1)",
        ["--pose", pose_file("mirror.txt", [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]])], "reflection")
refused("pose: scaled, not a rotation",
        ["--pose", pose_file("scaled.txt", [[1.1, 0, 0, 0], [0, 1.1, 0, 0], [0, 0, 1.1, 0], [0, 0, 0, 1]])],
        "not a rotation: max |R^T R - I| = 0.21")
refused("pose: --pose with --translate", ["--pose", pose_file("id.txt", ident), "--translate", "0", "0", "0"],
        "each give the whole pose")
refused("pose: --joint-zxy with --rotate-xyz", ["--joint-zxy", "0", "0", "0", "0", "0", "0", "--rotate-xyz", "0", "0", "0"],
        "each give the whole pose")
refused("--frame with an unknown frame", ["--frame", "femur"], "--frame must be target or casting")

# A rotation written with 4 decimals: re-orthonormalised with a warning, then the same contact as
# the exact rotation to the rounding of 4 decimals.
a = math.radians(5.0)
c4, s4 = round(math.cos(a), 4), round(math.sin(a), 4)
rounded = contact_json("--pose", pose_file("decimals.txt", [[c4, -s4, 0, 0], [s4, c4, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]))
exact = contact_json("--joint-zxy", "-5", "0", "0", "0", "0", "0")
if rounded and exact:
    check("pose: 4 decimals accepted with a re-orthonormalisation warning",
          any("re-orthonormalised" in w for w in rounded["warnings"]), str(rounded["warnings"]))
    fr, fe = rounded["total"]["force_N"], exact["total"]["force_N"]
    check("pose: 4 decimals give the exact rotation's force within 1 %",
          math.dist(fr, fe) <= 0.01 * math.hypot(*fe), f"{fr} vs {fe}")

# Unsuffixed lengths above 0.5 m with --units m warn.
rc, out = run("--thickness", "3", "--max-proximity", "20mm", with_lengths=False)
check("--thickness 3 (metres) warns", "--thickness 3 is read as 3 m" in out, out)
rc, out = run("--thickness", "3mm", "--max-proximity", "20", with_lengths=False)
check("--max-proximity 20 (metres) warns", "--max-proximity 20 is read as 20 m" in out, out)

# --joint-zxy equals the pose of the knee_r CustomJoint written out here: R = Rz(-f) Rx(a) Ry(r).
f, ad, ro, tx, ty, tz = 25.0, 2.0, -3.0, 0.002, 0.001, 0.0008  # about 1 kN of contact


def rz(t):
    return [[math.cos(t), -math.sin(t), 0], [math.sin(t), math.cos(t), 0], [0, 0, 1]]


def rx(t):
    return [[1, 0, 0], [0, math.cos(t), -math.sin(t)], [0, math.sin(t), math.cos(t)]]


def ry(t):
    return [[math.cos(t), 0, math.sin(t)], [0, 1, 0], [-math.sin(t), 0, math.cos(t)]]


def mul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(3)) for j in range(3)] for i in range(3)]


R = mul(mul(rz(-math.radians(f)), rx(math.radians(ad))), ry(math.radians(ro)))
T = [tx, ty, tz]
M = [R[i] + [T[i]] for i in range(3)] + [[0, 0, 0, 1]]
by_joint = contact_json("--joint-zxy", str(f), str(ad), str(ro), str(tx), str(ty), str(tz))
by_pose = contact_json("--pose", pose_file("joint.txt", M))
if by_joint and by_pose:
    j, p = by_joint["total"], by_pose["total"]
    check("--joint-zxy: contact found at 25 deg flexion", j["contacting_faces"] > 100, str(j["contacting_faces"]))
    check("--joint-zxy equals the independently computed --pose (faces)", j["contacting_faces"] == p["contacting_faces"],
          f'{j["contacting_faces"]} vs {p["contacting_faces"]}')
    check("--joint-zxy equals the independently computed --pose (force, 1e-9)",
          math.dist(j["force_N"], p["force_N"]) <= 1e-9 * math.hypot(*p["force_N"]), f'{j["force_N"]} vs {p["force_N"]}')

    # --frame casting: the same wrench expressed in the casting (tibia) frame.
    cast = contact_json("--joint-zxy", str(f), str(ad), str(ro), str(tx), str(ty), str(tz), "--frame", "casting")
    if cast:
        c = cast["total"]
        Rt = [[R[k][i] for k in range(3)] for i in range(3)]
        fc = [sum(Rt[i][k] * j["force_N"][k] for k in range(3)) for i in range(3)]
        cop = [sum(Rt[i][k] * (j["center_of_pressure_m"][k] - T[k]) for k in range(3)) for i in range(3)]
        check("--frame casting: force is R^T F", math.dist(c["force_N"], fc) <= 1e-9 * math.hypot(*fc), f'{c["force_N"]} vs {fc}')
        check("--frame casting: COP is R^T (cop - t) (1e-10 m: JSON has 10 digits)", math.dist(c["center_of_pressure_m"], cop) <= 1e-10,
              f'{c["center_of_pressure_m"]} vs {cop}')
        # The moment about the casting origin: in the target frame that point is t.
        mt = contact_json("--joint-zxy", str(f), str(ad), str(ro), str(tx), str(ty), str(tz),
                          "--moment-point", str(tx), str(ty), str(tz))
        if mt:
            mc = [sum(Rt[i][k] * mt["total"]["moment_Nm"][k] for k in range(3)) for i in range(3)]
            check("--frame casting: moment about the casting origin is R^T M(t)",
                  math.dist(c["moment_Nm"], mc) <= 1e-9 * max(1e-9, math.hypot(*mc)), f'{c["moment_Nm"]} vs {mc}')

# Zero contact: said, and no centre of pressure.
none = contact_json("--translate", "0", "-30mm", "0")
if none:
    check("no contact: zero faces", none["total"]["contacting_faces"] == 0, str(none["total"]))
    check("no contact: COP is null", none["total"]["center_of_pressure_m"] is None, str(none["total"]))
    check("no contact: a note says so (not a warning: --strict passes)",
          any(w.startswith("no contact") for w in none["notes"]) and not none["warnings"], str(none))
rc, out = run("--translate", "0", "-30mm", "0")
check("no contact: text output prints no COP", "centre of press.  none (no contact)" in out, out)

# Issue 25: implausible input warns on stderr with a code; --strict turns any warning into exit 3.
def run_split(*args, with_lengths=True):
    p = subprocess.run([exe, *base, *(lengths if with_lengths else []), *args], capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


rc, out, err = run_split("--translate", "0", "1mm", "0", "--strict")
check("clean input: no warning, --strict exits 0", rc == 0 and "warning" not in out + err, f"rc {rc}\n{out}{err}")
for name, args, code, expect, lens in [
        ("--translate 0 1 0 with --units m", ["--translate", "0", "1", "0"], "argument_units", "--translate 1 is read as 1 m", True),
        ("--casting-E 10 (Pa)", ["--casting-E", "10", "--translate", "0", "1mm", "0"], "argument_units",
         "--casting-E 10 is read as 10 Pa", True),
        ("--thickness 3 (m)", ["--thickness", "3", "--max-proximity", "20mm", "--translate", "0", "1mm", "0"],
         "argument_units", "--thickness 3 is read as 3 m", False),
        ("--regions plane:1,0,0,... (1 m)", ["--regions", "plane:1,0,0,0,0,1", "--translate", "0", "1mm", "0"],
         "argument_units", "--regions 1 is read as 1 m", True),
        ("metre files read as --units mm", ["--units", "mm", "--translate", "0", "0.001", "0"], "mesh_units",
         "metres scaled as millimetres", True),
        ("deep overlap", ["--translate", "0", "8mm", "0"], "beyond_thickness", "deeper than the layer thickness", True)]:
    rc, out, err = run_split(*args, with_lengths=lens)
    check(f"{name}: warning [{code}] on stderr, exit 0", rc == 0 and f"warning [{code}]" in err and expect in err
          and "warning" not in out, f"rc {rc}\nstdout {out}\nstderr {err}")
    rc, out, err = run_split(*args, "--strict", with_lengths=lens)
    check(f"{name}: --strict exits 3 with the results printed", rc == 3 and "contacting faces" in out
          and "--strict" in err, f"rc {rc}\n{out}{err}")
rc, out, err = run_split("--translate", "0", "8mm", "0")
check("deep overlap: warned once", err.count("deeper than the layer thickness") == 1, err)
flipped = os.path.join(tmp, "tibia_flipped.stl")
subprocess.run([sys.executable, "-c", f"""
import struct
d = open({f"{knee}/lenhart2015-R-tibia-cartilage.stl"!r}, 'rb').read()
n = struct.unpack('<I', d[80:84])[0]
out = bytearray(d[:84])
for i in range(n):
    r = d[84 + 50 * i:134 + 50 * i]
    nx, ny, nz = struct.unpack('<3f', r[:12])
    out += struct.pack('<3f', -nx, -ny, -nz) + r[12:24] + r[36:48] + r[24:36] + r[48:50]
open({flipped!r}, 'wb').write(out)
"""], check=True)
p = subprocess.run([exe, "contact", "--casting", flipped, "--target", f"{knee}/lenhart2015-R-femur-cartilage.stl",
                    "--translate", "0", "1mm", "0", "--strict"], capture_output=True, text=True)
check("flipped normals: warning [normals_flipped], --strict exits 3",
      p.returncode == 3 and "warning [normals_flipped]" in p.stderr, f"rc {p.returncode}\n{p.stdout}{p.stderr}")

print(f"{len(failures)} failed" if failures else "all CLI checks passed")
sys.exit(1 if failures else 0)
