#!/usr/bin/env python3
"""A both-knees Lenhart model for tests: lenhart2015.osim with its left leg (a one-coordinate knee,
no muscles, ligaments or contact) replaced by the mirror image of its right leg, and the COMAK
settings that solve both knees along the shipped walking trial.

usage: make_bilateral.py DATA_DIR OUT_DIR

Writes OUT_DIR/lenhart2015_bilateral.osim, the left leg's contact meshes mirrored
(OUT_DIR/lenhart2015-L-*.stl: z -> -z, each triangle's winding reversed so normals stay outward)
OUT_DIR/overground_17_ik_both_knees.mot (the walking IK with its left leg's columns in the
mirrored joints' convention, see trial_conversion) and OUT_DIR/comak_settings_both_knees.xml (JAM's walking settings with the left hip, knee and
ankle among the primary coordinates, the left knee's and patella's 11 among the secondary ones
with the right ones' damping, the model above). Nothing is written to DATA_DIR.

The mirror is raycontact::opensim::mirror_model's (the ground's x-y plane, M = diag(1, 1, -1)):
points, translations and mass centres z -> -z; body-fixed XYZ orientations (a, b, c) -> (-a, -b, c)
(M Rx(a) Ry(b) Rz(c) M); inertia products xz, yz negated; a CustomJoint's rotation axis a -> -M a
and translation axis M a, so every coordinate keeps its value; wrap quadrants on z swap; names
ending in _r end in _l, and the leg's ligaments, contact meshes and contact forces (named without
a side) get _l appended. The right leg and everything else are left as they are. Standard library
only (xml.etree, struct), so any Python 3 runs it.
"""
import copy
import math
import os
import struct
import sys
import xml.etree.ElementTree as ET

RIGHT_LEG = ["femur_r", "femur_distal_r", "patella_r", "tibia_proximal_r", "tibia_r", "talus_r", "calcn_r", "toes_r"]
LEFT_LEG = ["femur_l", "patella_l", "tibia_l", "talus_l", "calcn_l", "toes_l"]
LEFT_SIDE_PRIMARY = ["/jointset/hip_l/hip_flex_l", "/jointset/hip_l/hip_add_l", "/jointset/hip_l/hip_rot_l",
                     "/jointset/knee_l/knee_flex_l", "/jointset/ankle_l/ankle_flex_l"]


def mirror_name(n, unsided):
    if n in unsided:
        return n + "_l"
    if len(n) > 2 and n[-2] == "_" and n[-1] in "rl":
        return n[:-1] + ("l" if n[-1] == "r" else "r")
    return n


def mirror_path(p, unsided):
    return "/".join(mirror_name(part, unsided) for part in p.split("/"))


def numbers(text):
    return [float(x) for x in text.split()]


def fmt(values):
    return " ".join(repr(v) for v in values)


def mirror_element(e, unsided):
    """Mirrors element e (a copy) in place: its geometry and its names."""
    for x in e.iter():
        if "name" in x.attrib:
            x.set("name", mirror_name(x.get("name"), unsided))
        tag, text = x.tag, (x.text or "").strip()
        if not text:
            continue
        if tag.startswith("socket_") or tag in ("coordinates", "coordinate", "wrap_object", "actuator"):
            x.text = " ".join(mirror_path(t, unsided) for t in text.split())
        elif tag in ("location", "translation", "mass_center"):
            v = numbers(text)
            x.text = fmt([v[0], v[1], -v[2]])
        elif tag in ("orientation", "xyz_body_rotation"):
            v = numbers(text)
            x.text = fmt([-v[0], -v[1], v[2]])
        elif tag == "inertia":
            v = numbers(text)  # xx yy zz xy xz yz
            x.text = fmt([v[0], v[1], v[2], v[3], -v[4], -v[5]])
        elif tag == "quadrant":
            x.text = {"+z": "-z", "-z": "+z", "z": "-z"}.get(text, text)
    for ta in e.iter("TransformAxis"):
        axis = ta.find("axis")
        v = numbers(axis.text)
        rotation = ta.get("name").startswith("rotation")
        axis.text = fmt([-v[0], -v[1], v[2]] if rotation else [v[0], v[1], -v[2]])


def mirror_stl(src, dst):
    """A binary STL mirrored z -> -z with each triangle's winding reversed (outward normals kept)."""
    with open(src, "rb") as fh:
        data = fh.read()
    if data[:5].lower() == b"solid" and b"facet" in data[:400]:
        raise SystemExit(f"{src}: ASCII STL (the shipped meshes are binary)")
    n = struct.unpack_from("<I", data, 80)[0]
    out = bytearray(data[:84])
    for i in range(n):
        f = struct.unpack_from("<12fH", data, 84 + 50 * i)
        v = [(p[0], p[1], -p[2]) for p in (f[3:6], f[9:12], f[6:9])]  # vertices 0, 2, 1
        out += struct.pack("<12fH", f[0], f[1], -f[2], *v[0], *v[1], *v[2], f[12])
    with open(dst, "wb") as fh:
        fh.write(bytes(out))


# The left leg's coordinates in the trial are the original left leg's, whose joints are not the
# mirror of the right ones: each primary rotation of hip_l, knee_l, ankle_l, subtalar_l and mtp_l
# turns about its axis by f(q) (a linear function, or a two-point SimmSpline: coupled, and OpenSim
# writes a coupled coordinate's value unconverted in an inDegrees=yes file, so those columns are
# radians). The both-knees model turns about the mirrored axis by c q. The same pose needs
# q_new = (f'(q) a_old . a_new / c) q_old: +-1 here, checked (the hip's adduction and rotation
# change sign: this model's hip_l turns about +x and +y like hip_r).
LEFT_JOINTS = ["hip_l", "knee_l", "ankle_l", "subtalar_l", "mtp_l"]


def rotation_gains(joint):
    """coordinate -> (slope * axis, coupled) of the first rotation TransformAxis driven by it."""
    out = {}
    for t in joint.iter("TransformAxis"):
        c = (t.findtext("coordinates") or "").strip()
        if not t.get("name").startswith("rotation") or not c or c in out:
            continue
        axis = numbers(t.findtext("axis"))
        lin, spline = t.find("LinearFunction"), t.find("SimmSpline")
        if lin is not None:
            slope, coupled = numbers(lin.findtext("coefficients"))[0], False
        elif spline is not None and len(numbers(spline.findtext("x"))) == 2:
            x, y = numbers(spline.findtext("x")), numbers(spline.findtext("y"))
            slope, coupled = (y[1] - y[0]) / (x[1] - x[0]), True
        else:
            raise SystemExit(f"{joint.get('name')}: {c}'s rotation is not linear in it")
        out[c] = ([slope * a for a in axis], coupled)
    return out


def trial_conversion(old_joints, new_joints):
    """coordinate -> (factor, radians in the file) for the left leg's primary rotations."""
    conv = {}
    for name in LEFT_JOINTS:
        old = rotation_gains(old_joints[name])
        new = rotation_gains(new_joints[name])
        for c, (a_new, _) in new.items():
            if c not in old:
                continue
            a_old, coupled = old[c]
            dot = sum(p * q for p, q in zip(a_old, a_new)) / sum(q * q for q in a_new)
            if abs(abs(dot) - 1) > 1e-9:
                raise SystemExit(f"{name}/{c}: the original and mirrored axes are not parallel ({dot})")
            conv[c] = (round(dot), coupled)
    return conv


def write_trial(src, out, conv):
    with open(src) as fh:
        lines = fh.read().split("\n")
    end = next(i for i, l in enumerate(lines) if l.strip() == "endheader")
    names = [c.strip() for c in lines[end + 1].split("\t")]
    cols = {names.index(c): f for c, f in conv.items() if c in names}
    rows = []
    for l in lines[end + 2:]:
        if not l.strip():
            continue
        v = l.split()
        for c, (factor, radians) in cols.items():
            x = float(v[c]) * factor
            v[c] = repr(math.degrees(x) if radians else x)
        rows.append("\t".join(v))
    dst = os.path.join(out, "overground_17_ik_both_knees.mot")
    with open(dst, "w") as fh:
        fh.write("\n".join(lines[:end + 2]) + "\n" + "\n".join(rows) + "\n")
    return dst


def main():
    data, out = sys.argv[1:3]
    os.makedirs(out, exist_ok=True)
    tree = ET.parse(os.path.join(data, "lenhart2015.osim"))
    model = tree.getroot().find("Model")
    bodies = model.find("BodySet").find("objects")
    joints = model.find("JointSet").find("objects")
    forces = model.find("ForceSet").find("objects")
    meshes = model.find("ContactGeometrySet").find("objects")

    def child_body(j):
        frame = j.find("socket_child_frame").text.strip()
        for f in j.iter("PhysicalOffsetFrame"):
            if f.get("name") == frame:
                return f.find("socket_parent").text.strip().split("/")[-1]
        return frame.split("/")[-1]

    # The right leg's components (before anything is mirrored).
    leg_joints = [j for j in joints if child_body(j) in RIGHT_LEG]
    leg_bodies = [b for b in bodies if b.get("name") in RIGHT_LEG]
    leg_forces = []
    for f in forces:
        text = " ".join((x.text or "") for x in f.iter())
        if f.get("name").endswith("_r") or any("/bodyset/" + b in text for b in RIGHT_LEG) or \
                f.tag == "Smith2018ArticularContactForce":
            leg_forces.append(f)
    leg_meshes = list(meshes)
    unsided = {f.get("name") for f in leg_forces if not f.get("name").endswith("_r")}
    unsided |= {c.get("name") for c in leg_meshes}

    old_left = {j.get("name"): copy.deepcopy(j) for j in joints if j.get("name") in LEFT_JOINTS}
    # Remove the left leg (its bodies and the joints that carry them).
    for j in [j for j in joints if child_body(j) in LEFT_LEG]:
        joints.remove(j)
    for b in [b for b in bodies if b.get("name") in LEFT_LEG]:
        bodies.remove(b)

    # Append the mirrored right leg.
    for src, parent in ((leg_bodies, bodies), (leg_joints, joints), (leg_forces, forces), (leg_meshes, meshes)):
        for e in src:
            c = copy.deepcopy(e)
            mirror_element(c, unsided)
            for g in c.findall("attached_geometry"):  # display meshes: not mirrored, left out
                c.remove(g)
            parent.append(c)
    for c in list(meshes)[len(leg_meshes):]:
        for tag in ("mesh_file", "mesh_back_file"):
            node = c.find(tag)
            if node is None or not (node.text or "").strip():
                continue
            name = node.text.strip()
            mirrored = name.replace("-R-", "-L-")
            mirror_stl(os.path.join(data, name), os.path.join(out, mirrored))
            node.text = mirrored
    # The right leg's meshes stay the shipped files.
    for c in list(meshes)[:len(leg_meshes)]:
        for tag in ("mesh_file", "mesh_back_file"):
            node = c.find(tag)
            if node is not None and (node.text or "").strip():
                node.text = os.path.abspath(os.path.join(data, node.text.strip()))
    tree.write(os.path.join(out, "lenhart2015_bilateral.osim"), xml_declaration=True, encoding="UTF-8")
    new_left = {j.get("name"): j for j in joints if j.get("name") in LEFT_JOINTS}
    conv = trial_conversion(old_left, new_left)

    # COMAK's walking settings for both knees.
    st = ET.parse(os.path.join(data, "comak", "comak_settings.xml"))
    tool = st.getroot().find("COMAKTool")
    comak_dir = os.path.join(data, "comak")
    node = tool.find("external_loads_file")
    node.text = os.path.abspath(os.path.join(comak_dir, node.text.strip()))
    node = tool.find("coordinates_file")
    node.text = write_trial(os.path.abspath(os.path.join(comak_dir, node.text.strip())), out, conv)
    tool.find("model_file").text = "lenhart2015_bilateral.osim"
    tool.find("results_directory").text = "results_both_knees"
    tool.find("results_prefix").text = "walking_both_knees"
    pres = tool.find("prescribed_coordinates")
    kept = [p for p in pres.text.split() if p not in LEFT_SIDE_PRIMARY and "/pf_l/" not in p]
    pres.text = " ".join(kept)
    prim = tool.find("primary_coordinates")
    prim.text = " ".join(prim.text.split() + LEFT_SIDE_PRIMARY)
    sec = tool.find("COMAKSecondaryCoordinateSet").find("objects")
    for s in list(sec):
        c = copy.deepcopy(s)
        c.set("name", mirror_name(c.get("name"), set()))
        node = c.find("coordinate")
        node.text = mirror_path(node.text.strip(), set())
        sec.append(c)
    st.write(os.path.join(out, "comak_settings_both_knees.xml"), xml_declaration=True, encoding="UTF-8")
    print("make_bilateral.py: left leg's trial columns (factor, radians in the file):", conv)
    print(f"make_bilateral.py: wrote {out}/lenhart2015_bilateral.osim ({len(leg_bodies)} bodies, "
          f"{len(leg_joints)} joints, {len(leg_forces)} forces, {len(leg_meshes)} contact meshes mirrored) "
          f"and comak_settings_both_knees.xml")


if __name__ == "__main__":
    main()
