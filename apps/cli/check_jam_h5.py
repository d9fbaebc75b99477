#!/usr/bin/env python3
"""ctest jam_h5_layout: `raycontact joint-mechanics --h5` writes JointMechanicsTool's .h5 layout.

1. JAM's reader, re-expressed: `jam_analysis_read` below follows jam-resources'
   matlab/analysis/jam_analysis.m (commit 73306a0) step by step (its groups, the first two mesh
   groups of a contact, six datasets per regional vector group, a regional scalar's column r, the
   other datasets as they are; MATLAB's h5read transposes, so its (3, N) is h5py's (N, 3)). It must
   read JAM's own file (data/jam-resources/smith2019_walking.h5) and ours, and every dataset name
   and shape JAM's file has for a contact mesh, a ligament and a coordinate must be in ours.
2. Ours against our own .sto: the .h5's contact forces, areas and ligament forces equal the
   table's columns to its 10 printed digits; coordinates are in degrees (rotational) as JAM's.
3. raycontact.read_jam_h5 (the Python package, when importable) builds the same structure with
   the same arrays as the re-expressed reader, on both files.
4. JAM's ligaments and muscles: the smith2019 model posed by the .h5's own coordinates and given
   its activations (a states .sto written from /smith2019/coordinateset and Muscle/*/activation,
   inDegrees=yes) through `joint-mechanics --contacts none --ligaments --muscles --h5`: every
   Blankevoort1991Ligament's strain and total force against JAM's, 91 ligaments x 101 frames, and
   every muscle's actuation (44 muscles); worst differences printed and bounded (see BOUNDS).
usage: check_jam_h5.py RAYCONTACT KNEE_DIR JAM_RESOURCES_DIR WORK_DIR
"""
import os
import re
import subprocess
import sys
import xml.etree.ElementTree as ET

import h5py
import numpy as np

from vtp_read import vtp_arrays, vtp_points

exe, knee, jr, work = sys.argv[1:5]
os.makedirs(work, exist_ok=True)
failures = []
# JAM's own strains and forces against ours on the same coordinates (item 4). Straight
# ligaments: the same points through the same joints, strain to 1e-9; wrapped ones (MCL, pCAP,
# PT over their cylinders and ellipsoids): our shortest path against OpenSim's wrap solvers, 5e-4
# strain (0.04 mm on the 72 mm MCLs). Force: the spring part follows the strain (k 500-10,000 N per
# unit strain): k x the strain bound + 0.02 N, beyond our damping force c de/dt (c = 0.003 N s;
# our rate is a finite difference, JAM's from the states' speeds).
# actuation_rel: the same two doubles multiplied (activations written with repr, read back exact):
# one rounding at most
BOUNDS = {"strain_straight": 1e-9, "strain_wrapped": 5e-4, "force_N": 0.02, "actuation_rel": 2.3e-16}
def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def jam_analysis_read(path):
    """jam_analysis.m's reading loop for one file (the model group: the one beside /time, /comak
    and /States, which the script's test passes by name; the script reads the model group only)."""
    f = h5py.File(path, "r")
    obj = {"time": f["/time"][()], "forceset": {}, "coordinateset": {}, "comak": {}}
    model = [k for k in f if isinstance(f[k], h5py.Group) and k not in ("comak", "States")]
    assert len(model) == 1, f"{path}: model groups {model}"
    root = "/" + model[0]
    for grp in sorted(f[root].keys()):  # h5info lists groups by name
        if grp == "forceset":
            info = f[root + "/forceset"]
            for comp in sorted(info.keys()):
                obj["forceset"].setdefault(comp, {})
                for force in sorted(info[comp].keys()):
                    fg = info[comp][force]
                    if "Smith2018ArticularContactForce" in comp:
                        meshes = sorted(k for k in fg.keys() if isinstance(fg[k], h5py.Group))
                        assert len(meshes) >= 2, f"{fg.name}: {len(meshes)} mesh groups"
                        for mesh in meshes[:2]:
                            mg = fg[mesh]
                            d = obj["forceset"][comp].setdefault(force, {}).setdefault(mesh, {})
                            regions = lambda: d.setdefault("region", [dict() for _ in range(6)])
                            for v in sorted(k for k in mg if isinstance(mg[k], h5py.Group)):
                                sets = sorted(mg[v].keys())
                                for r in range(6):  # Datasets(r) for r = 1:6
                                    regions()[r][v] = mg[v][sets[r]][()]
                            for param in sorted(k for k in mg if isinstance(mg[k], h5py.Dataset)):
                                data = mg[param][()]
                                if "regional" in param:
                                    for r in range(6):
                                        regions()[r][param] = data[:, r]
                                else:
                                    d[param] = data
                    else:
                        obj["forceset"][comp][force] = {p: fg[p][()] for p in sorted(fg.keys())}
        elif grp == "coordinateset":
            for coord in sorted(f[root + "/coordinateset"].keys()):
                g = f[root + "/coordinateset/" + coord]
                obj["coordinateset"][coord] = {p: g[p][()] for p in sorted(g.keys())}
    if "comak" in f:
        obj["comak"] = {p: f["/comak/" + p][()] for p in sorted(f["/comak"].keys())}
    f.close()
    return obj


def shapes(d, prefix=""):
    """Every leaf of a read structure as path -> trailing shape (rows dropped)."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(shapes(v, prefix + k + "/"))
        elif isinstance(v, list):
            for r, x in enumerate(v):
                out.update(shapes(x, f"{prefix}{k}[{r}]/"))
        else:
            out[prefix + k] = np.shape(v)[1:]
    return out


def same(a, b, where=""):
    if isinstance(a, dict):
        check(isinstance(b, dict) and sorted(a) == sorted(b), f"{where}: keys {sorted(a)[:5]} vs "
              f"{sorted(b)[:5] if isinstance(b, dict) else type(b)}")
        for k in a:
            if isinstance(b, dict) and k in b:
                same(a[k], b[k], where + "/" + k)
    elif isinstance(a, list):
        check(isinstance(b, list) and len(a) == len(b), f"{where}: list lengths")
        for r, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{where}[{r}]")
    else:
        check(np.array_equal(np.asarray(a), np.asarray(b)), f"{where}: arrays differ")


def read_sto(path):
    with open(path) as f:
        lines = f.read().split("\n")
    i = next(k for k, line in enumerate(lines) if line.strip().lower() == "endheader")
    cols = lines[i + 1].split("\t")
    rows = [[float(x) for x in line.split("\t")] for line in lines[i + 2:] if line.strip()]
    return {c: np.array([r[k] for r in rows]) for k, c in enumerate(cols)}


jam_file = os.path.join(jr, "smith2019_walking.h5")
jam = jam_analysis_read(jam_file)

# 1-2. Ours on the Lenhart model along COMAK's walking solution.
out = os.path.join(work, "lenhart")
subprocess.run([exe, "joint-mechanics", os.path.join(knee, "lenhart2015.osim"),
                os.path.join(knee, "comak", "walking_values.sto"), "--out", out, "--quiet",
                "--h5", "--ligaments", "--muscles"], check=True)
ours_file = os.path.join(out, "joint_mechanics.h5")
ours = jam_analysis_read(ours_file)
js, os_ = shapes(jam), shapes(ours)
needed = [p for p in js if p.startswith(("forceset/Smith2018ArticularContactForce/tf_contact/",
                                         "forceset/Smith2018ArticularContactForce/pf_contact/"))]
needed += [p for p in js if p.startswith("forceset/Blankevoort1991Ligament/MCLs1/")]
needed += [p for p in js if p.startswith("coordinateset/knee_flex_r/") and p.endswith("value")]
missing = [p for p in needed if p not in os_]
check(not missing, f"dataset paths of JAM's file missing from ours: {missing[:6]}")
wrong = [p for p in needed if p in os_ and os_[p] != js[p]]
check(not wrong, f"shapes differ from JAM's: {[(p, js[p], os_[p]) for p in wrong[:4]]}")
print(f"jam_analysis.m's reader: JAM's file {len(js)} datasets, ours {len(os_)}; "
      f"{len(needed)} of JAM's contact, ligament and coordinate paths checked: "
      f"{len(needed) - len(missing) - len(wrong)} present with JAM's shapes")

sto = read_sto(os.path.join(out, "joint_mechanics.sto"))
n = len(ours["time"])
check(n == len(sto["time"]) and np.allclose(ours["time"], sto["time"], rtol=1e-9, atol=0),
      "the .h5's time is the table's")
tf = ours["forceset"]["Smith2018ArticularContactForce"]["tf_contact"]["tibia_cartilage"]
worst = 0.0
for a, axis in enumerate("xyz"):
    col = sto[f"tf_contact.tibia_cartilage.total.contact_force_{axis}"]
    worst = max(worst, float(np.max(np.abs(tf["total_contact_force"][:, a] - col) /
                                    np.maximum(np.abs(col), 1e-3))))
    reg = sto[f"tf_contact.tibia_cartilage.regional.contact_force_4_{axis}"]
    check(np.allclose(tf["region"][4]["regional_contact_force"][:, a], reg, rtol=1e-9, atol=1e-9),
          f"regional force 4 {axis} differs from the table")
check(worst < 1e-9, f"total contact force vs the table: {worst}")
check(np.allclose(tf["region"][2]["regional_contact_area"],
                  sto["tf_contact.tibia_cartilage.regional.contact_area_2"], rtol=1e-9, atol=1e-15),
      "regional area 2 differs from the table")
lig = ours["forceset"]["Blankevoort1991Ligament"]
check(len(lig) > 50, f"{len(lig)} ligaments in ours")
check(np.allclose(lig["MCLs1"]["total_force"], sto["MCLs1.force_total"], rtol=1e-9, atol=1e-9),
      "MCLs1 force differs from the table")
peak = float(np.max(np.linalg.norm(tf["total_contact_force"], axis=1)))
check(peak > 1000, f"the walking cycle loads the knee: peak {peak} N")
flex = ours["coordinateset"]["knee_flex_r"]["value"]
with h5py.File(ours_file, "r") as h:  # /States as JAM's h5_states_data writes it: rad, '/' as '_'
    st = h["/States/_jointset_knee_r_knee_flex_r_value"][()] if "States" in h else None
check(st is not None and np.allclose(st, np.radians(flex), rtol=1e-12, atol=1e-15),
      "/States/_jointset_knee_r_knee_flex_r_value is knee_flex_r in radians")
check(40 < float(np.max(flex)) < 80, f"knee_flex_r in degrees as JAM's: max {np.max(flex)}")
print(f"ours against our table: {n} frames, contact force to {worst:.1e} relative, peak "
      f"{peak:.0f} N, {len(lig)} ligaments, {len(ours['forceset'].get('Muscle', {}))} muscles, "
      f"knee_flex_r up to {np.max(flex):.1f} deg")

# JAM's VTP layout (--vtp-layout jam): one file per mesh and frame with every contact of the mesh.
vout = os.path.join(work, "jam_vtp")
jv = subprocess.run([exe, "joint-mechanics", os.path.join(knee, "lenhart2015.osim"),
                     os.path.join(knee, "comak", "walking_values.sto"), "--out", vout, "--quiet",
                     "--frames", "58:59", "--vtp", "--vtp-layout", "jam", "--ligaments", "--muscles",
                     "--attached-geometry", "all"], check=True, capture_output=True, text=True)


files = sorted(f for f in os.listdir(vout) if f.endswith(".vtp") and "_contact_" in f)
expect = [f"joint_mechanics_contact_{mesh}_dynamic_ground_ground_{k}.vtp"
          for mesh in ("femur_cartilage", "patella_cartilage", "tibia_cartilage") for k in (0, 1)]
check(files == sorted(expect), f"JAM-layout VTP files: {files}")
if files == sorted(expect):
    fem = vtp_arrays(os.path.join(vout, expect[0]))
    tib = vtp_arrays(os.path.join(vout, expect[4]))
    quantities = ("pressure", "proximity", "potential_energy")
    check(sorted(tib) == sorted(f"casting_triangle_{q}{c}" for q in quantities for c in ("_tf_contact", "")),
          f"tibia arrays {sorted(tib)}")
    want = [f"target_triangle_{q}{c}" for q in quantities for c in ("_tf_contact", "_pf_contact", "")]
    check(sorted(fem) == sorted(want), f"femur arrays {sorted(fem)}")
    if sorted(fem) == sorted(want):
        both = fem["target_triangle_pressure_tf_contact"] + fem["target_triangle_pressure_pf_contact"]
        check(np.allclose(fem["target_triangle_pressure"], both, rtol=1e-9, atol=1e-6),
              "the femur's combined pressure is the sum of its contacts'")
        check(fem["target_triangle_pressure_tf_contact"].max() > 1e5 and
              fem["target_triangle_pressure_pf_contact"].max() > 1e4, "both contacts load the femur")
    # JAM's linear lumped energy 1/2 A K d^2 / h is 1/2 p d A (p = K d / h), per face, against
    # the file's own pressure, proximity and areas
    if "casting_triangle_potential_energy" in tib:
        e, p_, d_ = (tib[f"casting_triangle_{q}"] for q in ("potential_energy", "pressure", "proximity"))
        text = open(os.path.join(vout, expect[4])).read()
        blocks = re.findall(r"<DataArray[^>]*>([^<]*)</DataArray>", text)
        pts = np.array([float(x) for x in blocks[0].split()]).reshape(-1, 3)  # Points, connectivity
        tri = np.array([int(x) for x in blocks[1].split()]).reshape(-1, 3)
        area = 0.5 * np.linalg.norm(np.cross(pts[tri[:, 1]] - pts[tri[:, 0]], pts[tri[:, 2]] - pts[tri[:, 0]]), axis=1)
        loaded = p_ > 0
        ratio = e[loaded] / (0.5 * p_[loaded] * d_[loaded] * area[loaded])
        check(ratio.size > 100 and np.allclose(ratio, 1, rtol=1e-9, atol=0) and np.all(e[p_ <= 0] == 0),
              "the tibia's potential energy is 1/2 p d per unit area times the face area")
        bound = 0.5 * float(d_.max()) * float(np.sum(p_ * area))  # sum 1/2 p d A <= 1/2 max(d) sum p A
        check(0 < float(e.sum()) <= bound, f"the TF contact's energy {e.sum()} J within (0, {bound}]")
        print(f"potential energy (JAM's linear law): tibia {e.sum() * 1e3:.1f} mJ at frame 58, "
              f"1/2 p d A on {ratio.size} loaded faces to {np.max(np.abs(ratio - 1)):.1e} (areas from "
              f"the file's 17-digit points)")
    print(f"--vtp-layout jam: {len(files)} files (3 meshes x 2 frames), JAM's names and arrays; "
          f"the femur's combined pressure is the sum of tf_contact's and pf_contact's")


# The rest of JAM's layout: ligament and muscle lines, attached meshes (bones) per frame.
vsto = read_sto(os.path.join(vout, "joint_mechanics.sto"))
model_root = ET.parse(os.path.join(knee, "lenhart2015.osim")).getroot()
wrapped = {l.get("name"): l.find("GeometryPath/PathWrapSet/objects/PathWrap") is not None
           for l in model_root.iter("Blankevoort1991Ligament")}
line_files = [f for f in os.listdir(vout) if "_ligament_" in f or "_muscle_" in f]
check(len(line_files) == 2 * (len(wrapped) + 44), f"{len(line_files)} line files for "
      f"{len(wrapped)} ligaments and 44 muscles x 2 frames")
worst_straight, shortest_wrapped = 0.0, 1.0
for name, w in wrapped.items():
    for k in (0, 1):
        path = os.path.join(vout, f"joint_mechanics_ligament_{name}_ground_ground_{k}.vtp")
        if not os.path.exists(path):
            check(False, f"{path} missing")
            continue
        p = vtp_points(path)
        chord = float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))
        length = vsto[f"{name}.length"][k]
        if w:  # tangent points joined straight: the chord is shorter than the arc, not by much
            shortest_wrapped = min(shortest_wrapped, chord / length)
        else:
            worst_straight = max(worst_straight, abs(chord - length) / length)
        force = vtp_arrays(path, "PointData")["total_force"]  # JAM's: the value at every point
        check(force.shape == (len(p),) and np.all(np.abs(force - vsto[f"{name}.force_total"][k]) <=
                                                  1e-9 * max(1, abs(force[0]))),
              f"{name} frame {k}: the line's total_force (point data) is the table's")
# the .sto prints 10 digits: 1e-9 relative
check(worst_straight < 1e-9, f"straight ligaments' polylines against their lengths: {worst_straight}")
check(0.97 < shortest_wrapped <= 1 + 1e-12, f"wrapped ligaments' chords / lengths: {shortest_wrapped}")
mesh_files = sorted(f for f in os.listdir(vout) if "_mesh_" in f)
want_meshes = [f"joint_mechanics_mesh_{m}_dynamic_ground_ground_{k}.vtp" for k in (0, 1) for m in
               ("femur_bone", "femur_cartilage", "patella_bone", "patella_cartilage", "tibia_bone",
                "tibia_cartilage")]
check(mesh_files == sorted(want_meshes), f"attached mesh files: {mesh_files}")
worst_pose = 0.0
for m in ("femur_cartilage", "patella_cartilage", "tibia_cartilage"):
    for k in (0, 1):  # a body's attached mesh and the contact mesh on it: placed the same way
        a = os.path.join(vout, f"joint_mechanics_mesh_{m}_dynamic_ground_ground_{k}.vtp")
        b = os.path.join(vout, f"joint_mechanics_contact_{m}_dynamic_ground_ground_{k}.vtp")
        if os.path.exists(a) and os.path.exists(b):
            pa, pb = vtp_points(a), vtp_points(b)
            worst_pose = max(worst_pose, float(np.max(np.abs(pa - pb))) if pa.shape == pb.shape else np.inf)
check(worst_pose < 1e-12, f"attached cartilage meshes against the contact files: {worst_pose} m")
unread = re.search(r"warning \[attached_mesh_unread\]: (\d+) attached meshes", jv.stderr)
check(unread is not None and int(unread.group(1)) > 0,
      "the model's display meshes that are not shipped (pelvis.vtp, ...) are one counted warning")
print(f"--vtp-layout jam lines: {len(line_files)} files; straight ligaments' polylines = their "
      f"lengths to {worst_straight:.1e}, wrapped chords >= {shortest_wrapped:.4f} of the arc length; "
      f"{len(mesh_files)} attached mesh files, cartilage placed as the contact files to "
      f"{worst_pose:.1e} m; {unread.group(1) if unread else '?'} display meshes not shipped: one warning")

# 3. The package's reader.
try:
    import raycontact
    for path, ref in ((jam_file, jam), (ours_file, ours)):
        mine = raycontact.read_jam_h5(path)
        for key in ("forceset", "coordinateset"):
            same(ref[key], mine[key], os.path.basename(path) + ":" + key)
        check(np.array_equal(ref["time"], mine["time"]), "time")
    check(raycontact.read_jam_h5(jam_file)["model"] == "smith2019", "JAM's model group")
    ours_states = raycontact.read_jam_h5(ours_file).get("states", {})
    check("_jointset_knee_r_knee_flex_r_value" in ours_states and "states" not in raycontact.read_jam_h5(jam_file),
          "read_jam_h5 gives /States as 'states' where the file has it")
    print("raycontact.read_jam_h5: the same structure and arrays as jam_analysis.m's reader, both files")
except ImportError:
    print("raycontact (Python) not importable here: item 3 skipped")

# 4. JAM's ligaments and muscles on JAM's coordinates and activations.
f = h5py.File(jam_file, "r")
coords = sorted(f["/smith2019/coordinateset"].keys())
muscles = sorted(f["/smith2019/forceset/Muscle"].keys())
time = f["/time"][()]
motion = os.path.join(work, "smith2019_states.sto")
with open(motion, "w") as m:
    m.write(f"smith2019 coordinates and activations from JAM's walking.h5\nversion=1\n"
            f"nRows={len(time)}\nnColumns={len(coords) + len(muscles) + 1}\ninDegrees=yes\nendheader\n")
    m.write("\t".join(["time"] + coords + [f"/forceset/{n}/activation" for n in muscles]) + "\n")
    for k in range(len(time)):
        m.write("\t".join(repr(float(x)) for x in
                          [time[k]] + [f[f"/smith2019/coordinateset/{c}/value"][k] for c in coords] +
                          [f[f"/smith2019/forceset/Muscle/{n}/activation"][k] for n in muscles]) + "\n")
jam_lig = {name: {p: f[f"/smith2019/forceset/Blankevoort1991Ligament/{name}/{p}"][()]
                  for p in ("strain", "total_force")}
           for name in f["/smith2019/forceset/Blankevoort1991Ligament"].keys()}
jam_msl = {n: f[f"/smith2019/forceset/Muscle/{n}/actuation"][()] for n in muscles}
f_act = {n: f[f"/smith2019/forceset/Muscle/{n}/activation"][()] for n in muscles}
f.close()
s_out = os.path.join(work, "smith2019")
subprocess.run([exe, "joint-mechanics", os.path.join(jr, "smith2019.osim"), motion, "--out", s_out,
                "--quiet", "--contacts", "none", "--ligaments", "--muscles", "--h5"], check=True)
mine_all = jam_analysis_read(os.path.join(s_out, "joint_mechanics.h5"))["forceset"]
mine = mine_all["Blankevoort1991Ligament"]
# JAM's file is COMAK's: a muscle's actuation is activation x max_isometric_force (its own arrays
# give that to the last bit); ours from the same activations and the .osim's forces must too, and
# the .sto's ForceReporter column NAME must carry it.
msl = mine_all.get("Muscle", {})
with h5py.File(os.path.join(s_out, "joint_mechanics.h5"), "r") as h:  # the states file's columns
    sa = {n: h[f"/States/_forceset_{n}_activation"][()] for n in muscles
          if f"/States/_forceset_{n}_activation" in h}
check(len(sa) == len(muscles) and all(np.array_equal(sa[n], f_act[n]) for n in sa),
      f"/States/_forceset_NAME_activation: {len(sa)} of {len(muscles)}, equal to the activations given")
check(sorted(msl) == muscles, f"muscle names: {len(msl)} vs JAM's {len(muscles)}")
s_sto = read_sto(os.path.join(s_out, "joint_mechanics.sto"))
wm = max((float(np.max(np.abs(msl[n]["actuation"] - jam_msl[n]) / np.maximum(np.abs(jam_msl[n]), 1e-9)))
          for n in muscles if n in msl), default=np.inf)
check(wm <= BOUNDS["actuation_rel"], f"muscle actuation vs JAM's: {wm}")
check(all(np.allclose(s_sto[n], msl[n]["actuation"], rtol=1e-9, atol=1e-9) for n in muscles if n in msl),
      "the .sto's muscle force columns are the .h5's actuation (to its 10 printed digits)")
check(all(np.all(np.diff(msl[n]["length"]) != 0) for n in ("vaslat_r", "gasmed_r") if n in msl),
      "the knee muscles' lengths move")
peak_msl = max(float(np.max(jam_msl[n])) for n in muscles)
print(f"smith2019 muscles on JAM's activations ({len(muscles)} muscles x {len(time)} frames): actuation "
      f"= activation x max_isometric_force to {wm:.1e} relative of JAM's (bound {BOUNDS['actuation_rel']:.0e}; "
      f"largest {peak_msl:.0f} N); the .sto's NAME columns equal it")
check(sorted(mine) == sorted(jam_lig), f"ligament names: {len(mine)} vs JAM's {len(jam_lig)}")
params = {}
for lig in ET.parse(os.path.join(jr, "smith2019.osim")).getroot().iter("Blankevoort1991Ligament"):
    params[lig.get("name")] = (float(lig.findtext("linear_stiffness")),
                               lig.find("GeometryPath/PathWrapSet/objects/PathWrap") is not None)
# JAM's frame 1 (t = 1.2706 s) is not a pose of its own coordinates: ITB1's strain there is frame
# 0's to the last digit while the knee moved, and the patellar ligaments (PT, lPFL, mPFL) jump by
# 0.1-0.2 strain for that one frame and back (a state recorded before the frame's coordinates were
# applied). It is left out of the comparison, and the evidence is checked.
stale = 1
check(jam_lig["ITB1"]["strain"][stale] == jam_lig["ITB1"]["strain"][0] and
      mine["ITB1"]["strain"][stale] != mine["ITB1"]["strain"][0],
      "JAM's frame 1 is stale (ITB1's strain equals frame 0's) while ours moved")
keep = [k for k in range(len(time)) if k != stale]
rows = []
for name in sorted(jam_lig):
    if name not in mine:
        continue
    k, wrapped = params[name]
    de = float(np.max(np.abs(mine[name]["strain"][keep] - jam_lig[name]["strain"][keep])))
    # the damping part rests on the strain rate, ours by finite differences, JAM's from the
    # states' speeds (they differ most at the ends: frame 0's one-sided difference): allowed in full
    excess = (np.abs(mine[name]["total_force"][keep] - jam_lig[name]["total_force"][keep]) -
              np.abs(mine[name]["damping_force"][keep]))
    df = float(np.max(excess))
    rows.append((de, df, name, wrapped, k, float(np.max(jam_lig[name]["total_force"]))))
rows.sort(reverse=True)
print(f"smith2019 ligaments on JAM's coordinates ({len(rows)} ligaments x {len(keep)} frames, "
      f"JAM's stale frame {stale} left out), worst first:")
print("  ligament      wrapped  |strain - JAM's|  |force - JAM's| - our damping, N  JAM's peak N")
for de, df, name, wrapped, k, fmax in rows[:8]:
    print(f"  {name:14s} {'yes' if wrapped else 'no':7s}  {de:.2e}          {df:.2e}           {fmax:8.2f}")
for wrapped in (False, True):
    sel = [r for r in rows if r[3] == wrapped]
    bound = BOUNDS["strain_wrapped" if wrapped else "strain_straight"]
    we = max(r[0] for r in sel)
    print(f"{'wrapped' if wrapped else 'straight'} ligaments ({len(sel)}): worst strain difference "
          f"{we:.2e} (bound {bound:.0e}), worst force difference beyond our damping {max(r[1] for r in sel):.2e} N")
    for de, df, name, _, k, _ in sel:
        check(de <= bound, f"{name}: strain differs from JAM's by {de}")
        check(df <= BOUNDS["force_N"] + k * bound, f"{name}: force differs from JAM's by {df} N")
if failures:
    sys.exit(f"{len(failures)} failures")
print("JointMechanicsTool .h5 layout and JAM's ligaments: ok")
