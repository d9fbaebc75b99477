#!/usr/bin/env python3
"""ctest jam_paraview_states: JAM's own ParaView state files load our JAM-layout VTP files.

OpenSim JAM's walking example ships two ParaView state files (graphics/walking_contact.pvsm and
walking_ligament.pvsm, opensim-jam fb77705) made on the results of its muscle-weights
JointMechanicsTool run (basename walking_muscle_weights, output_origin /bodyset/femur_distal_r,
otherwise the shipped joint_mechanics_settings.xml). What they load is extracted in
data/lenhart2015/joint_mechanics/paraview_state_references.json: per reader a file series, its
frames and the cell and point arrays it enables. This test writes those settings (the shipped
file with the basename and origin changed as JAM's muscle-weights file changes them, COMAK's
walking states), runs `raycontact joint-mechanics --settings` on them, and checks that
1. every file of every series the state files load exists (frames 0, 50, 100 of the cycle's 101,
   written as _0 to _2: the whole cycle is 1.3 GB of ASCII VTP), except the series of
   meshes the Lenhart model names but this repository does not ship (fibula_bone), which must be
   counted in the attached_mesh_unread warning;
2. every array each reader enables is in its first file, with its association (cell or point);
3. output_origin: positions are relative to the femur's origin (output_frame ground): every femur
   bone vertex keeps its distance to the origin over the cycle (1e-9 m) while the femur rotates
   (vertices move more than 1 mm), which ground-origin output would not (the pelvis walks 1 m).
4. bad input: an output_origin the model lacks is an error naming it; a log-law contact's energy
   is left out with the counted warning potential_energy_not_written.
usage: check_jam_paraview_states.py RAYCONTACT KNEE_DIR WORK_DIR
"""
import json
import os
import re
import subprocess
import sys

import numpy as np

from vtp_read import vtp_arrays, vtp_points

exe, knee, work = sys.argv[1:4]
knee = os.path.abspath(knee)
exe = os.path.abspath(exe) if os.sep in exe else exe
os.makedirs(work, exist_ok=True)
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


refs = json.load(open(os.path.join(knee, "joint_mechanics", "paraview_state_references.json")))
base_settings = open(os.path.join(knee, "joint_mechanics", "joint_mechanics_settings.xml")).read()
settings = base_settings
for tag, value in (("results_file_basename", "walking_muscle_weights"),
                   ("output_origin", "/bodyset/femur_distal_r"),
                   ("model_file", os.path.join(knee, "lenhart2015.osim")),
                   ("states_file", os.path.join(knee, "joint_mechanics", "walking_states.sto")),
                   ("results_directory", os.path.join(work, "results")),
                   ("write_h5_file", "false")):
    settings, n = re.subn(f"<{tag}>[^<]*</{tag}>", f"<{tag}>{value}</{tag}>", settings)
    check(n == 1, f"the shipped settings have one <{tag}>")
path = os.path.join(work, "joint_mechanics_settings_muscle_weights.xml")
open(path, "w").write(settings)
# Frames 0, 50 and 100 of the 101 the settings give (written as _0, _1, _2): the whole cycle's
# files are 1.3 GB of ASCII VTP (the femur bone alone 5 MB a frame); that the settings give 101
# frames is checked by ctest jam_plot_lookups.
run = subprocess.run([exe, "joint-mechanics", "--settings", path, "--quiet", "--frames", "0:100:50"],
                     capture_output=True, text=True)
FRAMES = 3
check(run.returncode == 0, f"joint-mechanics --settings exit {run.returncode}: {run.stderr[-500:]}")
out = os.path.join(work, "results")
unread = re.search(r"warning \[attached_mesh_unread\]: (\d+) attached meshes not written \(([^)]*)\)",
                   run.stderr)


series = loaded = 0
not_shipped = []
for state, readers in refs["states"].items():
    for r in readers:
        series += 1
        first, last, count = r["frames"]
        check((first, last, count) == (0, 100, 101), f"{state}: {r['series']} loads frames {r['frames']}")
        files = [os.path.join(out, f"{r['series']}_{k}.vtp") for k in range(FRAMES)]
        present = [f for f in files if os.path.exists(f)]
        if not present and "_mesh_fibula_bone_" in r["series"]:
            not_shipped.append(r["series"])
            continue
        check(len(present) == len(files), f"{state}: {r['series']}: {len(present)} of {FRAMES} frames")
        if not present:
            continue
        loaded += 1
        for kind, key in (("CellData", "CellArrayStatus"), ("PointData", "PointArrayStatus")):
            want = set(r.get(key, []))
            have = set(vtp_arrays(present[0], kind))
            check(want <= have, f"{state}: {r['series']}: {kind} lacks {sorted(want - have)}")
check(unread is not None and "fibula_bone" in (unread.group(2) if unread else ""),
      "the fibula mesh the Lenhart model names but the repository does not ship is counted in "
      "attached_mesh_unread")

femur = [os.path.join(out, f"walking_muscle_weights_mesh_femur_bone_dynamic_ground_femur_distal_r_{k}.vtp")
         for k in range(FRAMES)]


if all(os.path.exists(f) for f in femur):
    p = [vtp_points(f) for f in femur]
    drift = max(float(np.max(np.abs(np.linalg.norm(q, axis=1) - np.linalg.norm(p[0], axis=1)))) for q in p)
    moved = max(float(np.max(np.abs(q - p[0]))) for q in p)
    check(drift < 1e-9, f"femur vertices' distances to the femur origin drift by {drift} m")
    check(moved > 1e-3, f"the femur rotates over the cycle (vertices move {moved} m about its origin)")
    print(f"output_origin femur_distal_r: femur bone vertices keep their distance to it to {drift:.1e} m "
          f"over frames 0, 50, 100 (they move {moved * 1e3:.1f} mm about it)")
else:
    check(False, "femur bone files missing")
print(f"JAM's ParaView state files ({', '.join(refs['states'])}): {series} readers, {loaded} series "
      f"found with every frame and array they enable; not shipped: {', '.join(not_shipped) or 'none'}")
# A frame the model does not have is an error naming it, before any frame is computed.
bad = os.path.join(work, "bad_origin.xml")
open(bad, "w").write(settings.replace("<output_origin>/bodyset/femur_distal_r</output_origin>",
                                      "<output_origin>/bodyset/femur_nowhere</output_origin>"))
r = subprocess.run([exe, "joint-mechanics", "--settings", bad, "--quiet"], capture_output=True, text=True)
check(r.returncode != 0 and "output_origin: '/bodyset/femur_nowhere' names no body or frame" in r.stderr,
      f"an unknown output_origin: exit {r.returncode}, {r.stderr[-300:]}")
# The log law's energy is not modelled: its arrays are left out, counted (the model's own laws are
# linear: a copy set to nonlinear, its meshes found from the knee folder as the working directory).
osim = open(os.path.join(knee, "lenhart2015.osim")).read()
log_model = os.path.join(work, "lenhart2015_log.osim")
open(log_model, "w").write(osim.replace("<elastic_foundation_formulation>linear<",
                                        "<elastic_foundation_formulation>nonlinear<"))
log_out = os.path.join(work, "log")
r = subprocess.run([exe, "joint-mechanics", log_model, os.path.join(knee, "comak", "walking_values.sto"),
                    "--out", log_out, "--frames", "58:58", "--vtp", "--vtp-layout", "jam", "--quiet"],
                   capture_output=True, text=True, cwd=knee)
tib = os.path.join(log_out, "joint_mechanics_contact_tibia_cartilage_dynamic_ground_ground_0.vtp")
check(r.returncode == 0 and "[potential_energy_not_written]" in r.stderr and os.path.exists(tib) and
      "potential_energy" not in open(tib).read() and "casting_triangle_pressure" in open(tib).read(),
      f"the log law: pressures written, energy left out with a warning (exit {r.returncode}, {r.stderr[-300:]})")
if failures:
    sys.exit(f"{len(failures)} failures")
print("JAM's ParaView states: ok")
