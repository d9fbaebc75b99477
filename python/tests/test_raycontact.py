"""pytest suite of the raycontact Python module (ctest python_pytest; PYTHONPATH = the build's
python/ folder). Real knee from RAYCONTACT_KNEE_DIR; CLI from RAYCONTACT_CLI."""
import json
import math
import os
import re
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import raycontact as rc

KNEE = os.environ.get("RAYCONTACT_KNEE_DIR", os.path.join(os.path.dirname(__file__), "../../data/lenhart2015"))


def knee_file(name):
    return os.path.join(KNEE, f"lenhart2015-R-{name}.stl")


@pytest.fixture(scope="module")
def knee():
    tibia = rc.read_mesh(knee_file("tibia-cartilage"))
    femur = rc.read_mesh(knee_file("femur-cartilage"))
    cfg = rc.ContactConfig(law="linear", min_proximity=0.0, max_proximity=0.02)
    layer = rc.Layer(youngs_modulus=10e6, poissons_ratio=0.45, thickness=0.003)
    return tibia, femur, rc.ContactPair(tibia, femur, layer, layer, cfg)


def lift(dy, angle=0.0):
    """Tibia raised by dy (m) and turned by `angle` (rad) about the femur's z axis."""
    c, s = math.cos(angle), math.sin(angle)
    p = np.eye(4)
    p[:2, :2] = [[c, -s], [s, c]]
    p[1, 3] = dy
    return p


def test_python_equals_cli_on_the_real_knee(knee):
    cli = os.environ.get("RAYCONTACT_CLI")
    if not cli:
        pytest.fail("RAYCONTACT_CLI is not set (ctest sets it)")
    _, _, pair = knee
    out = subprocess.run([cli, "contact", "--casting", knee_file("tibia-cartilage"), "--target", knee_file("femur-cartilage"),
                          "--E", "10MPa", "--nu", "0.45", "--thickness", "3mm", "--law", "linear", "--min-proximity", "0",
                          "--max-proximity", "20mm", "--translate", "0", "1mm", "0", "--json"],
                         capture_output=True, text=True, check=True).stdout
    c = json.loads(out)["total"]
    p = pair.evaluate(lift(1e-3)).total
    assert p.contacting_faces == c["contacting_faces"] > 1000
    # The CLI prints 10 significant digits: agreement to 1e-9 relative is all the text carries.
    assert np.allclose(p.force, c["force_N"], rtol=1e-9, atol=1e-9 * np.linalg.norm(p.force))
    assert p.contact_area == pytest.approx(c["contact_area_m2"], rel=1e-9)
    assert p.max_pressure == pytest.approx(c["max_pressure_Pa"], rel=1e-9)
    assert np.allclose(p.center_of_pressure, c["center_of_pressure_m"], rtol=0, atol=1e-11)


def test_numpy_round_trip(knee):
    tibia, femur, pair = knee
    v, f = tibia.vertices.copy(), tibia.faces
    assert v.shape == (tibia.vertex_count, 3) and f.shape == (tibia.face_count, 3)
    again = rc.Mesh(v, f)
    assert np.array_equal(again.vertices, v) and np.array_equal(again.faces, f)
    assert np.array_equal(again.areas, tibia.areas) and np.array_equal(again.normals, tibia.normals)
    # Views are read-only and keep their mesh alive.
    with pytest.raises(ValueError):
        tibia.vertices[0, 0] = 1.0
    view = rc.Mesh(v, f).vertices
    assert view.shape == v.shape and np.array_equal(view, v)
    # A pair built from the numpy copy gives the same contact, bit for bit.
    cfg = rc.ContactConfig(law="linear", min_proximity=0.0, max_proximity=0.02)
    layer = rc.Layer(thickness=0.003)
    other = rc.ContactPair(again, rc.Mesh(femur.vertices, femur.faces), layer, layer, cfg)
    a, b = pair.evaluate(lift(1e-3)), other.evaluate(lift(1e-3))
    assert np.array_equal(a.pressure, b.pressure) and np.array_equal(a.total.force, b.total.force)


def test_per_face_arrays_are_views_that_outlive_the_report(knee):
    _, _, pair = knee
    pressure = pair.evaluate(lift(1e-3)).pressure  # the report itself is gone
    assert pressure.shape == (pair.casting.face_count,) and not pressure.flags.writeable
    assert pressure.max() > 1e6 and pressure.min() == 0.0


def test_batch_equals_a_loop_of_singles(knee):
    _, _, pair = knee
    poses = np.stack([lift(0.4e-3 + 0.1e-3 * i, 0.01 * i) for i in range(12)])
    batch = pair.evaluate_many(poses, threads=2, fields=True)
    for pose, b in zip(poses, batch):
        s = pair.evaluate(pose)
        assert b.total.contacting_faces == s.total.contacting_faces
        assert np.array_equal(b.total.force, s.total.force) and np.array_equal(b.total.moment, s.total.moment)
        assert np.array_equal(b.pressure, s.pressure) and np.array_equal(b.target_face, s.target_face)
    assert not pair.evaluate_many(poses[:2])[0]._r.has_fields  # default: summaries only
    with pytest.raises(rc.Error, match="no per-face arrays"):
        _ = pair.evaluate_many(poses[:1])[0].pressure


def test_threads_and_cache_do_not_change_results(knee):
    _, _, pair = knee
    cache = rc.Cache()
    ref = pair.evaluate(lift(1e-3))
    for threads in (0, 2):
        r = pair.evaluate(lift(1e-3), cache, threads=threads)
        assert np.array_equal(r.pressure, ref.pressure) and np.array_equal(r.total.force, ref.total.force)
    assert pair.evaluate(lift(1e-3), cache).cache_seeds > 1000


def test_regions_sum_to_the_total():
    k = rc.synthetic_knee(2.6)
    assert k.tibia_region.shape == (k.tibia_cartilage.face_count,)
    layer = rc.Layer(youngs_modulus=5e6, thickness=0.003)
    pair = rc.ContactPair(k.tibia_cartilage, k.femur_cartilage, layer, layer, rc.ContactConfig(),
                          casting_thickness=k.tibia_thickness, target_thickness=k.femur_thickness,
                          regions=k.tibia_region)
    assert pair.region_count == 2
    r = pair.evaluate(lift(1e-3))
    assert len(r.regions) == 2
    assert r.regions[0].contacting_faces + r.regions[1].contacting_faces == r.total.contacting_faces > 100
    assert np.allclose(r.regions[0].force + r.regions[1].force, r.total.force, rtol=1e-12)
    assert -r.regions[0].force[1] > -r.regions[1].force[1]  # medial (0) carries more
    d = r.to_dict()
    json.dumps(d)  # plain values
    assert d["total"]["contacting_faces"] == r.total.contacting_faces


def test_bone_thickness_matches_the_generating_field():
    k = rc.synthetic_knee(2.6)
    pair = rc.ContactPair(k.tibia_cartilage, k.femur_cartilage, casting_bone=k.tibia_bone,
                          target_bone=k.femur_bone)
    # Bone rays measure the generating thickness to 0.04 mm (the C++ test's tolerance).
    assert np.max(np.abs(pair.casting_thickness - k.tibia_thickness)) < 4e-5
    assert pair.thickness_rays["casting_missed"] == 0


def test_stiffness_matches_central_differences(knee):
    _, _, pair = knee
    pose = lift(1e-3)
    K = pair.stiffness(pose)
    assert K.shape == (6, 6)
    h = 1e-7
    up, down = pair.evaluate(lift(1e-3 + h)).total.force, pair.evaluate(lift(1e-3 - h)).total.force
    fd = (up - down) / (2 * h)  # column of a translation along y
    assert np.linalg.norm(K[:3, 1] - fd) <= 2e-3 * np.linalg.norm(fd)


def test_no_contact_reports_no_centre_of_pressure(knee):
    _, _, pair = knee
    r = pair.evaluate(lift(-0.03))
    assert r.total.contacting_faces == 0 and r.total.center_of_pressure is None
    assert np.array_equal(r.total.force, np.zeros(3))


def test_bad_input_raises_with_the_message(knee, tmp_path):
    tibia, femur, pair = knee
    with pytest.raises(rc.Error, match=r"Poisson's ratio must be in \(-1, 0.5\)"):
        rc.Layer(poissons_ratio=0.5)
    with pytest.raises(rc.Error, match="cannot open"):
        rc.read_mesh(str(tmp_path / "missing.stl"))
    trunc = tmp_path / "trunc.stl"
    trunc.write_bytes(open(knee_file("tibia-cartilage"), "rb").read()[:1000])
    with pytest.raises(rc.Error, match="trunc.stl"):
        rc.read_mesh(str(trunc))
    v = tibia.vertices.copy()
    v[5, 1] = np.nan
    with pytest.raises(rc.Error, match="vertex 5 has a non-finite"):
        rc.ContactPair(rc.Mesh(v, tibia.faces), femur)
    with pytest.raises(rc.Error, match="references vertex"):
        rc.Mesh(tibia.vertices[:10], tibia.faces)
    with pytest.raises(rc.Error, match=r"expected a \(4, 4\) array"):
        pair.evaluate(np.eye(3))
    with pytest.raises(rc.Error, match="not orthonormal"):
        pair.evaluate(np.diag([1.1, 1.0, 1.0, 1.0]))
    with pytest.raises(rc.Error, match="NaN"):
        pair.evaluate(np.full((4, 4), np.nan))
    with pytest.raises(rc.Error, match="law must be 'log' or 'linear'"):
        rc.ContactConfig(law="quadratic")
    with pytest.raises(rc.Error, match="max_proximity"):
        rc.ContactPair(tibia, femur, config=rc.ContactConfig(min_proximity=0.01, max_proximity=0.0))
    with pytest.raises(rc.Error, match="regions: expected one label per casting face"):
        rc.ContactPair(tibia, femur, regions=np.zeros(3, dtype=int))
    with pytest.raises(rc.Error, match="units must be"):
        rc.read_mesh(knee_file("tibia-cartilage"), units="inch")


def test_write_vtp_and_read_it_back(knee, tmp_path):
    tibia, _, pair = knee
    r = pair.evaluate(lift(1e-3))
    path = tmp_path / "tibia.vtp"
    rc.write_vtp(str(path), tibia, lift(1e-3), {"pressure_Pa": r.pressure, "depth_m": r.depth})
    text = path.read_text(errors="replace")
    assert 'Name="pressure_Pa"' in text and 'Name="depth_m"' in text
    back = rc.read_mesh(str(path))
    assert back.face_count == tibia.face_count
    assert np.allclose(back.vertices[:, 1], tibia.vertices[:, 1] + 1e-3, atol=1e-12)
    with pytest.raises(rc.Error, match="cell array 'short'"):
        rc.write_vtp(str(path), tibia, None, {"short": np.zeros(3)})


def test_diagnose_reports_quality_and_unit_warnings(knee):
    tibia, _, _ = knee
    d = rc.diagnose(tibia)
    assert d["faces"] == 8602 and d["boundary_edges"] == 300 and d["inconsistent_edges"] == 0
    assert 3.5 < d["density_per_mm2"] < 5.0 and 0 < d["q_min"] <= d["q_p05"] <= d["q_median"] <= 1
    mm_as_m = rc.Mesh(tibia.vertices * 1000.0, tibia.faces)
    assert any("millimetres read as metres" in w for w in rc.diagnose(mm_as_m)["warnings"])


def test_the_gil_is_released_during_a_long_evaluation(knee):
    _, _, pair = knee
    poses = np.stack([lift(1e-3)] * 400)
    ticks, stop = [0], threading.Event()

    def count():
        while not stop.is_set():
            ticks[0] += 1

    t = threading.Thread(target=count)
    t.start()
    time.sleep(0.05)
    before = ticks[0]
    t0 = time.perf_counter()
    pair.evaluate_many(poses, threads=1)
    elapsed = time.perf_counter() - t0
    during = ticks[0] - before
    stop.set()
    t.join()
    assert elapsed > 0.1  # long enough to tell
    # With the GIL held the counter could not move at all during the call; released, it counts
    # at Python speed (millions per second; 10,000 leaves a wide margin on a loaded machine).
    assert during > 10000, f"{during} ticks in {elapsed:.2f} s"


def test_every_simd_path_gives_the_same_contact(knee):
    _, _, pair = knee
    first = rc.simd_path()
    assert first in ("sse2", "avx2", "avx512")
    ref = pair.evaluate(lift(1e-3)).total
    try:
        for path in ("sse2", "avx2", "avx512"):
            try:
                rc.set_simd_path(path)
            except rc.Error as e:  # a path this CPU lacks is refused by name
                assert "asked for, but this CPU runs" in str(e)
                continue
            assert rc.simd_path() == path
            got = pair.evaluate(lift(1e-3)).total
            assert got.contacting_faces == ref.contacting_faces
            assert np.array_equal(got.force, ref.force)  # bit for bit
        with pytest.raises(rc.Error, match="unknown SIMD path 'avx9'"):
            rc.set_simd_path("avx9")
    finally:
        rc.set_simd_path(first)


def test_gpu_batch_equals_the_cpu_or_says_why_not(knee):
    _, _, pair = knee
    poses = np.stack([lift(0.5e-3 + 0.1e-3 * i) for i in range(8)])
    if not rc.cuda_available():
        # No device (CI) or no CUDA back end: a clear error naming the reason, never a silent CPU run.
        with pytest.raises(rc.Error, match=re.escape("device='cuda': " + rc.cuda_status())):
            pair.evaluate_many(poses, device="cuda")
        return
    gpu, cpu = pair.evaluate_many(poses, device="cuda"), pair.evaluate_many(poses)
    for g, c in zip(gpu, cpu):
        assert g.total.contacting_faces == c.total.contacting_faces
        assert np.allclose(g.total.force, c.total.force, rtol=1e-9, atol=1e-9 * np.linalg.norm(c.total.force))
    with pytest.raises(rc.Error, match="summaries only"):
        pair.evaluate_many(poses, device="cuda", fields=True)
    with pytest.raises(rc.Error, match="device must be"):
        pair.evaluate_many(poses, device="tpu")


@pytest.mark.skipif(not rc.opensim_available(), reason="module built without pugixml")
def test_joint_mechanics_equals_the_cli(tmp_path):
    # A short knee flexion sweep (degrees), through the Lenhart model's frame graph.
    sto = tmp_path / "sweep.sto"
    rows = [(0, 0, 0, 0, 0, 0), (10, 0.5, 1, 0.0005, -0.0004, 0), (30, 1, 2, 0.001, -0.001, 0.0005)]
    with open(sto, "w") as f:
        f.write("sweep\nversion=1\ninDegrees=yes\nendheader\n"
                "time\tknee_flex_r\tknee_add_r\tknee_rot_r\tknee_tx_r\tknee_ty_r\tknee_tz_r\n")
        for i, r in enumerate(rows):
            f.write("\t".join(map(repr, (0.1 * i,) + r)) + "\n")
    model = os.path.join(KNEE, "lenhart2015.osim")
    jm = rc.joint_mechanics(model, str(sto), contacts=["tf_contact"])
    assert list(jm["time"]) == pytest.approx([0.0, 0.1, 0.2])
    fx = jm["tf_contact.tibia_cartilage.total.contact_force_x"]
    assert fx.shape == (3,)
    assert np.max(jm["tf_contact.tibia_cartilage.total.contact_area"]) > 1e-5  # in contact
    assert any("held at their defaults" in w.message for w in jm["warnings"])
    cli = os.environ.get("RAYCONTACT_CLI")
    if cli:
        out = tmp_path / "cli"
        subprocess.run([cli, "joint-mechanics", model, str(sto), "--out", str(out), "--quiet",
                        "--contacts", "tf_contact"], check=True)
        import csv
        table = list(csv.DictReader(open(out / "joint_mechanics.csv")))
        for name in table[0]:
            got = jm[name]
            want = np.array([float(r[name]) for r in table])
            np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-12, err_msg=name)
    # frames: a slice of rows; a bad slice is refused.
    one = rc.joint_mechanics(model, str(sto), contacts=["tf_contact"], frames=slice(1, 2),
                             target_side=False)
    assert list(one["rows"]) == [1]
    assert "tf_contact.femur_cartilage.total.contact_area" not in one
    with pytest.raises(rc.Error):
        rc.joint_mechanics(model, str(sto), frames=slice(2, 1))
    with pytest.raises(rc.Error, match="no Smith2018ArticularContactForce 'nope'"):
        rc.joint_mechanics(model, str(sto), contacts=["nope"])


def test_version_is_the_one_version_string():
    # include/raycontact/core/version.hpp is the one source: the module, setup.py and CMake read it.
    import os
    import re
    header = os.path.join(os.path.dirname(__file__), "..", "..", "include", "raycontact", "core", "version.hpp")
    with open(header) as fh:
        expected = re.search(r'#define RAYCONTACT_VERSION "([0-9.]+)"', fh.read()).group(1)
    assert rc.__version__ == expected


# Issue 25: what used to pass silently is refused or warned, readable by scripts.

def test_mirror_pose_is_refused(knee):
    _, _, pair = knee
    mirror = lift(0.001)
    mirror[2, 2] = -1.0  # det -1
    with pytest.raises(rc.Error, match="determinant -1"):
        pair.evaluate(mirror)
    with pytest.raises(rc.Error, match="mirror"):
        pair.evaluate_many(np.stack([lift(0.001), mirror]))


def test_wrong_units_warn_with_the_guessed_unit():
    tibia = rc.read_mesh(knee_file("tibia-cartilage"), units="mm")  # metre files read as mm
    femur = rc.read_mesh(knee_file("femur-cartilage"), units="mm")
    with pytest.warns(rc.PlausibilityWarning, match="metres scaled as millimetres"):
        pair = rc.ContactPair(tibia, femur)
    assert [w.code for w in pair.warnings] == ["mesh_units", "mesh_units"]
    with pytest.raises(rc.PlausibilityError, match="mesh_units"):
        rc.ContactPair(tibia, femur, strict=True)


def test_layer_in_the_wrong_unit_warns_and_strict_raises(knee):
    tibia, femur, _ = knee
    with pytest.warns(rc.PlausibilityWarning, match="thickness 3 m"):
        pair = rc.ContactPair(tibia, femur, rc.Layer(thickness=3), rc.Layer())
    assert pair.warnings[0].code == "layer_units"
    with pytest.raises(rc.PlausibilityError):
        rc.ContactPair(tibia, femur, rc.Layer(youngs_modulus=10), rc.Layer(), strict=True)


def test_flipped_normals_are_counted_and_can_be_errors(knee):
    tibia, femur, _ = knee
    flipped = rc.Mesh(tibia.vertices, tibia.faces[:, ::-1].copy())
    pair = rc.ContactPair(flipped, femur)
    with pytest.warns(rc.PlausibilityWarning, match="normals_flipped"):
        r = pair.evaluate(lift(0.001))
    assert 2 * r.faces_facing_away > r.faces_with_hit
    assert "normals_flipped" in [w.code for w in r.warnings]
    with pytest.raises(rc.PlausibilityError, match="normals_flipped"):
        pair.evaluate(lift(0.001), strict=True)
    import warnings
    with warnings.catch_warnings():
        warnings.simplefilter("error", rc.PlausibilityWarning)
        with pytest.raises(rc.PlausibilityWarning):
            pair.evaluate(lift(0.001))
    # the correctly oriented pair: no warning at all
    with warnings.catch_warnings():
        warnings.simplefilter("error", rc.PlausibilityWarning)
        good = rc.ContactPair(tibia, femur).evaluate(lift(0.001))
    assert good.warnings == [] and good.faces_facing_away * 10 < good.faces_with_hit


def test_batch_warnings_are_issued_once_per_code(knee):
    tibia, femur, _ = knee
    pair = rc.ContactPair(tibia, femur)
    with pytest.warns(rc.PlausibilityWarning, match="2 of 3 poses") as record:
        pair.evaluate_many(np.stack([lift(0.008), lift(0.001), lift(0.009)]))
    codes = [str(w.message).split("]")[0] for w in record]
    assert codes.count("[beyond_thickness") == 1


def test_mesh_refuses_nan_and_fractional_indices_and_reads_paths(knee, tmp_path):
    import pathlib
    v = np.array([[0, 0, 0], [1e-3, 0, 0], [0, 1e-3, 0]], float)
    with pytest.raises(rc.Error, match="vertex 1 has a non-finite"):
        rc.Mesh(np.array([[0, 0, 0], [np.nan, 0, 0], [0, 1e-3, 0]]), np.array([[0, 1, 2]]))
    with pytest.raises(rc.Error, match="not a whole number"):
        rc.Mesh(v, np.array([[0, 1, 1.5]]))
    assert rc.Mesh(v, np.array([[0.0, 1.0, 2.0]])).face_count == 1  # whole floats are indices
    m = rc.read_mesh(pathlib.Path(knee_file("tibia-cartilage")))
    assert m.face_count == knee[0].face_count
    rc.write_vtp(tmp_path / "m.vtp", m)
    assert (tmp_path / "m.vtp").exists()


def test_joint_mechanics_warnings_are_records_and_strict_raises(tmp_path):
    model = os.path.join(KNEE, "lenhart2015.osim")
    sto = tmp_path / "no_header.sto"  # no inDegrees line, a typo in a column name
    sto.write_text("x\nendheader\ntime\tknee_flex_r\tknee_flx_r\n0\t30\t0\n0.1\t31\t0\n")
    with pytest.warns(rc.PlausibilityWarning, match="in_degrees_missing"):
        jm = rc.joint_mechanics(model, sto, contacts=["tf_contact"], target_side=False)  # a Path
    codes = [w.code for w in jm["warnings"]]
    assert "in_degrees_missing" in codes and "columns_unmatched" in codes
    with pytest.raises(rc.PlausibilityError, match="columns_unmatched"):
        rc.joint_mechanics(model, sto, contacts=["tf_contact"], target_side=False, strict=True)
    with pytest.raises(rc.Error, match="thickness_rule"):
        rc.joint_mechanics(model, sto, thickness_rule="jm")


def test_setup_names_the_interpreter_when_pybind11_is_missing(tmp_path):
    # A pybind11 that cannot be imported (as in a pyenv or conda python3 without it): one message,
    # naming the interpreter and the two ways out, not a traceback.
    fake = tmp_path / "pybind11"
    fake.mkdir()
    (fake / "__init__.py").write_text("raise ImportError('simulated: no pybind11 here')\n")
    setup = os.path.join(os.path.dirname(__file__), "..", "setup.py")
    p = subprocess.run([sys.executable, setup, "--name"], capture_output=True, text=True,
                       env=dict(os.environ, PYTHONPATH=str(tmp_path)), cwd=os.path.dirname(setup))
    assert p.returncode != 0
    assert "needs pybind11 in the interpreter that runs pip" in p.stderr
    assert sys.executable in p.stderr and "Traceback" not in p.stderr


def _read_sto(path):
    lines = open(path).read().splitlines()
    end = lines.index("endheader")
    names = lines[end + 1].split("\t")
    rows = np.array([[float(x) for x in l.split("\t")] for l in lines[end + 2:] if l.strip()])
    return {n: rows[:, i] for i, n in enumerate(names)}


@pytest.mark.skipif(not rc.opensim_available(), reason="built without pugixml")
def test_comak_inputs_reproduce_comaks_processed_kinematics():
    # JAM's walking run printed the kinematics it solved along (data/lenhart2015/comak/
    # walking_kinematics.sto, degrees): ours from the same settings file, to print precision.
    r = rc.comak_inputs(os.path.join(KNEE, "comak", "comak_settings.xml"))
    assert len(r["time"]) == 112 and r["time"][0] == pytest.approx(1.21) and not r["missing"]
    ref = _read_sto(os.path.join(KNEE, "comak", "walking_kinematics.sto"))
    k = r["coordinates"].index("knee_flex_r")
    deg = 180 / np.pi
    assert np.max(np.abs(r["q"][:, k] * deg - ref["/jointset/knee_r/knee_flex_r/value"])) < 1e-9
    assert np.max(np.abs(r["u"][:, k] * deg - ref["/jointset/knee_r/knee_flex_r/speed"])) < 1e-6
    with pytest.raises(rc.Error, match="no_such_settings.xml"):
        rc.comak_inputs("no_such_settings.xml")


@pytest.mark.skipif(not rc.opensim_available(), reason="built without pugixml")
def test_comak_inputs_inverse_dynamics_equals_opensims_file(tmp_path):
    # OpenSim's InverseDynamicsTool ran on COMAK's solution (walking_values.sto, 6 Hz): a settings
    # file naming that as its coordinates gives the same trial; the ankle has no ligament, so our
    # inverse dynamics must equal the file's ankle column (0.04 N m RMS in gait_unit).
    src = open(os.path.join(KNEE, "comak", "comak_settings.xml")).read()
    s = (src.replace("<coordinates_file>../walking/overground_17_ik.mot</coordinates_file>",
                     f"<coordinates_file>{KNEE}/comak/walking_values.sto</coordinates_file>")
            .replace("<model_file>../lenhart2015.osim</model_file>", f"<model_file>{KNEE}/lenhart2015.osim</model_file>")
            .replace("<external_loads_file>../walking/overground_17_ext_loads.xml</external_loads_file>",
                     f"<external_loads_file>{KNEE}/walking/overground_17_ext_loads.xml</external_loads_file>")
            .replace("<start_time>1.21</start_time>", "<start_time>1.27</start_time>")
            .replace("<stop_time>2.32</stop_time>", "<stop_time>2.27</stop_time>")
            .replace("<time_step>0.01</time_step>", "<time_step>-1</time_step>"))
    settings = tmp_path / "id_settings.xml"
    settings.write_text(s)
    r = rc.comak_inputs(settings, inverse_dynamics=["ankle_flex_r"])
    ref = _read_sto(os.path.join(KNEE, "walking", "walking_inverse_dynamics.sto"))
    file = np.interp(r["time"], ref["time"], ref["ankle_flex_r_moment"])
    assert np.max(np.abs(r["inverse_dynamics"][:, 0] - file)) < 0.5
    with pytest.raises(rc.Error, match="no coordinate ankle_flx_r"):
        rc.comak_inputs(settings, inverse_dynamics=["ankle_flx_r"])


@pytest.mark.skipif(not rc.opensim_available(), reason="built without pugixml")
def test_comak_solves_the_walking_settings_near_comaks_own_solution():
    # COMAK itself on JAM's walking settings: every frame converged, the prescribed coordinates
    # exactly the trial COMAK prepared (comak_inputs), and the muscles COMAK's own solution names
    # within issue 26's 20 % of its peaks (vasti, soleus: gait_real_vs_comak prints the rest).
    settings = os.path.join(KNEE, "comak", "comak_settings.xml")
    r = rc.comak(settings)
    inputs = rc.comak_inputs(settings)
    assert len(r["time"]) == 112 and bool(np.all(r["converged"])) and not r["unconverged"]
    assert np.max(np.abs(r["time"] - inputs["time"])) < 1e-12
    for name in ("knee_flex_r", "hip_flex_r", "ankle_flex_r"):
        k, i = r["coordinates"].index(name), inputs["coordinates"].index(name)
        assert np.max(np.abs(r["q"][:, k] - inputs["q"][:, i])) < 1e-12, name
    assert r["activation"].shape == (112, len(r["muscles"])) and r["muscle_force"].shape == r["activation"].shape
    assert np.all(r["activation"] >= 0.01 - 1e-12) and np.all(r["activation"] <= 1 + 1e-12)
    ref = _read_sto(os.path.join(KNEE, "comak", "walking_force.sto"))
    for group in (("vasmed", "vaslat", "vasint"), ("soleus",)):
        ours = sum(r["muscle_force"][:, r["muscles"].index(m + "_r")] for m in group).max()
        theirs = sum(ref[f"/forceset/{m}_r"] for m in group).max()
        assert abs(ours - theirs) <= 0.2 * theirs, (group, ours, theirs)
    # Push-off: the second stance peak of the tibiofemoral force, in body weights (COMAK 5.10).
    tf = np.linalg.norm(r["tf_force"], axis=1) / r["body_weight"]
    assert 4.5 < tf.max() < 5.6
    med, lat = r["tf_compartment_force"].T
    assert np.all(np.isfinite(med)) and np.all(np.isfinite(lat))  # NaN: the pair had no compartments
    loaded = tf > 1  # stance, roughly: the medial share there in the 60-75 % band of gait_real_targets
    assert 0.60 < med[loaded].sum() / (med[loaded] + lat[loaded]).sum() < 0.75
    assert r["results_prefix"] == "walking" and r["warnings"] == []


@pytest.mark.skipif(not rc.opensim_available(), reason="built without pugixml")
def test_comak_refuses_bad_input_by_name(tmp_path):
    settings = os.path.join(KNEE, "comak", "comak_settings.xml")
    assert len(rc.comak(settings, frames=12)["time"]) == 12
    with pytest.raises(rc.Error, match="frames must be an integer >= 2"):
        rc.comak(settings, frames=1)
    with pytest.raises(rc.Error, match="no_such_settings.xml"):
        rc.comak("no_such_settings.xml")
    bad = tmp_path / "energy.xml"
    bad.write_text(open(settings).read()
                   .replace("<contact_energy_weight>0</contact_energy_weight>",
                            "<contact_energy_weight>1</contact_energy_weight>")
                   .replace("<model_file>../", f"<model_file>{KNEE}/")
                   .replace("<coordinates_file>../", f"<coordinates_file>{KNEE}/")
                   .replace("<external_loads_file>../", f"<external_loads_file>{KNEE}/"))
    with pytest.raises(rc.Error, match="contact_energy_weight"):
        rc.comak(str(bad))


@pytest.mark.skipif(not rc.opensim_available(), reason="built without pugixml")
def test_comak_solves_one_knee_of_a_both_knees_file(tmp_path):
    # data/lenhart2015/make_bilateral.py: the Lenhart model with its right leg mirrored onto the
    # left, and JAM's walking settings with both knees. Either knee is solved on request; the right
    # one is the shipped model's one-knee problem (the legs are independent).
    subprocess.run([sys.executable, os.path.join(KNEE, "make_bilateral.py"), KNEE, str(tmp_path)], check=True)
    both = tmp_path / "comak_settings_both_knees.xml"
    with pytest.raises(rc.Error, match="pass knee='r' or knee='l'"):
        rc.comak(both, frames=4)
    with pytest.raises(rc.Error, match="knee must be 'r' or 'l'"):
        rc.comak(both, frames=4, knee="left")
    r = rc.comak(both, frames=4, knee="r")
    l = rc.comak(both, frames=4, knee="l")
    assert r["muscles"][0].endswith("_r") and l["muscles"][0].endswith("_l")
    assert bool(np.all(r["converged"])) and bool(np.all(l["converged"]))
    with pytest.raises(rc.Error, match="knee 'l' is not solved by this file"):
        rc.comak(os.path.join(KNEE, "comak", "comak_settings.xml"), frames=4, knee="l")
    one = rc.comak(os.path.join(KNEE, "comak", "comak_settings.xml"), frames=4)
    assert one["muscles"] == r["muscles"]
    assert np.max(np.abs(one["muscle_force"] - r["muscle_force"])) < 1e-4  # the model's bodies summed in another order


def test_read_jam_h5_reads_jams_file_and_refuses_bad_files(tmp_path):
    h5py = pytest.importorskip("h5py")
    jam_file = os.path.join(KNEE, "..", "jam-resources", "smith2019_walking.h5")
    jam = rc.read_jam_h5(jam_file)
    assert jam["model"] == "smith2019" and jam["time"].shape == (101,)
    tf = jam["forceset"]["Smith2018ArticularContactForce"]["tf_contact"]["tibia_cartilage"]
    assert tf["total_contact_force"].shape == (101, 3)
    assert len(tf["region"]) == 6 and tf["region"][4]["regional_contact_force"].shape == (101, 3)
    assert tf["region"][4]["regional_contact_area"].shape == (101,)
    with h5py.File(jam_file, "r") as f:  # region r of a scalar is column r
        area = f["smith2019/forceset/Smith2018ArticularContactForce/tf_contact/tibia_cartilage/regional_contact_area"][()]
    assert np.array_equal(tf["region"][2]["regional_contact_area"], area[:, 2])
    assert "region" not in jam["forceset"]["Smith2018ArticularContactForce"]["tf_contact"]["femur_cartilage"]
    assert jam["coordinateset"]["knee_flex_r"]["value"].max() > 40  # degrees
    assert jam["comak"]["iterations"].shape == (122,)
    with pytest.raises(rc.Error, match="no such file"):
        rc.read_jam_h5(tmp_path / "missing.h5")
    (tmp_path / "text.h5").write_text("not hdf5")
    with pytest.raises(rc.Error, match="not an HDF5 file"):
        rc.read_jam_h5(tmp_path / "text.h5")
    with h5py.File(tmp_path / "notime.h5", "w") as f:
        f["model/coordinateset/a/value"] = np.zeros(3)
    with pytest.raises(rc.Error, match="no /time"):
        rc.read_jam_h5(tmp_path / "notime.h5")
    with h5py.File(tmp_path / "two.h5", "w") as f:
        f["time"] = np.zeros(3)
        f["a/coordinateset/q/value"] = np.zeros(3)
        f["b/coordinateset/q/value"] = np.zeros(3)
    with pytest.raises(rc.Error, match="expected one model group"):
        rc.read_jam_h5(tmp_path / "two.h5")
    with h5py.File(tmp_path / "regions.h5", "w") as f:
        f["time"] = np.zeros(3)
        f["m/forceset/Smith2018ArticularContactForce/c/mesh/regional_contact_area"] = np.zeros((3, 4))
    with pytest.raises(rc.Error, match=r"expected \(N, 6\)"):
        rc.read_jam_h5(tmp_path / "regions.h5")


def test_joint_mechanics_ligaments_and_muscles():
    if not rc.opensim_available():
        pytest.skip("module built without pugixml")
    import xml.etree.ElementTree as ET
    model = os.path.join(KNEE, "lenhart2015.osim")
    states = os.path.join(KNEE, "joint_mechanics", "walking_states.sto")  # COMAK's states
    with pytest.warns(rc.PlausibilityWarning):  # COMAK's states file has no inDegrees line
        jm = rc.joint_mechanics(model, states, contacts=["none"], ligaments=True, muscles=True,
                                frames=slice(50, 60))
    assert not any(k.startswith("tf_contact") for k in jm)
    lig = {l.get("name"): l for l in ET.parse(model).getroot().iter("Blankevoort1991Ligament")}
    slack = float(lig["MCLs1"].findtext("slack_length"))
    k = float(lig["MCLs1"].findtext("linear_stiffness"))
    e = jm["MCLs1.strain"]
    assert e.shape == (10,) and e.max() > 0  # stretched: the spring law below is not all zeros
    assert np.allclose(e, jm["MCLs1.length"] / slack - 1, rtol=0, atol=1e-12)
    spring = np.where(e <= 0, 0, np.where(e < 0.06, 0.5 * k / 0.06 * e**2, k * (e - 0.03)))
    assert np.allclose(jm["MCLs1.force_spring"], spring, rtol=1e-12, atol=1e-9)
    assert np.allclose(jm["MCLs1.force_total"], np.maximum(0, spring + jm["MCLs1.force_damping"]))
    with open(states) as f:  # the activation column of rows 50-59, as written
        lines = f.read().split("\n")
    h = next(i for i, line in enumerate(lines) if line.strip() == "endheader")
    col = lines[h + 1].split("\t").index("/forceset/vasmed_r/activation")
    want = [float(lines[h + 2 + r].split("\t")[col]) for r in range(50, 60)]
    assert np.array_equal(jm["vasmed_r.activation"], want)
    assert np.all(jm["vasmed_r.length"] > 0.05)
    # the force column: COMAK's activation x max_isometric_force of the .osim
    fmax = next(float(m.findtext("max_isometric_force")) for m in ET.parse(model).getroot().iter()
                if m.get("name") == "vasmed_r" and m.find("max_isometric_force") is not None)
    assert fmax > 1000 and np.array_equal(jm["vasmed_r"], np.array(want) * fmax)
