"""raycontact: cartilage contact for musculoskeletal simulation, from Python.

Numpy in, numpy out, SI units (metres, Pa, N, N m). The contact method: for each triangle of the
*casting* mesh (tibial or patellar cartilage) a ray is cast along its normal, both ways, into a
bounding-volume tree of the *target* mesh (femoral cartilage); the nearest hit in the proximity
window gives the overlap depth, and an elastic-foundation law (logarithmic or linear) turns depth
and cartilage thickness into pressure. Poses are (4, 4) arrays mapping casting-mesh coordinates
into the target frame; forces and moments act on the casting body, in the target frame.

    import numpy as np, raycontact as rc
    tibia = rc.Mesh.read("tibia-cartilage.stl")
    femur = rc.Mesh.read("femur-cartilage.stl")
    pair = rc.ContactPair(tibia, femur, rc.Layer(thickness=3e-3), rc.Layer(thickness=3e-3),
                          rc.ContactConfig(law="linear", min_proximity=0, max_proximity=0.02))
    pose = np.eye(4); pose[1, 3] = 1e-3
    report = pair.evaluate(pose)
    report.total.force, report.total.contact_area, report.pressure  # N, m^2, Pa per face

Errors from the library raise raycontact.Error with its message. Implausible input or results
(a mesh in the wrong unit, a 3 m layer, flipped normals, depth beyond the thickness) are not
errors: each report and pair has `warnings` (raycontact.WarningRecord: code, message, count), and each
is also issued through Python's warnings module as raycontact.PlausibilityWarning, so
`warnings.simplefilter("error", raycontact.PlausibilityWarning)` turns them into exceptions;
`strict=True` (ContactPair, evaluate, evaluate_many, joint_mechanics) raises
raycontact.PlausibilityError instead. The GIL is released while the C++ code runs.
"""
from __future__ import annotations

from dataclasses import dataclass, asdict
import os
import warnings as _warnings
from typing import Any, Dict, List, NamedTuple, Optional

import numpy as np

from ._core import __version__  # include/raycontact/core/version.hpp
from ._core import (Cache, ContactConfig, Error, Layer, Mesh, cuda_available, cuda_status,
                    opensim_available, set_simd_path, simd_path)
from . import _core
from .jam_h5 import read_jam_h5  # JointMechanicsTool .h5 files (h5py)

__all__ = ["Mesh", "Layer", "ContactConfig", "ContactPair", "Cache", "Report", "Summary", "Error",
           "WarningRecord", "PlausibilityWarning", "PlausibilityError", "comak",
           "read_mesh", "write_vtp", "synthetic_knee", "diagnose", "SyntheticKnee", "cuda_available",
           "cuda_status", "joint_mechanics", "opensim_available", "comak_inputs", "read_jam_h5",
           "simd_path", "set_simd_path"]


class WarningRecord(NamedTuple):
    """A counted plausibility warning (contact/plausibility.hpp): a stable `code` (tests/BAD_INPUT.md
    lists them), the message, and how many faces (or frames) it concerns."""
    code: str
    message: str
    count: int


class PlausibilityWarning(UserWarning):
    """Issued for each raycontact.WarningRecord (the warnings module can turn it into an error)."""


class PlausibilityError(Error):
    """Raised instead of warning when strict=True."""


def _issue(ws: List[WarningRecord], strict: bool, where: str) -> None:
    if strict and ws:
        raise PlausibilityError(f"{where}: " + "; ".join(f"[{w.code}] {w.message}" for w in ws))
    for w in ws:
        _warnings.warn(f"[{w.code}] {w.message}", PlausibilityWarning, stacklevel=3)


def read_mesh(path, *, units: str = "m") -> Mesh:
    """Reads an STL (binary or ASCII), OBJ or VTP file (a str or a pathlib.Path); units='mm' scales
    a millimetre file to metres."""
    scales = {"m": 1.0, "mm": 1e-3}
    if units not in scales:
        raise Error(f"units must be 'm' or 'mm', not {units!r}")
    return Mesh.read(os.fspath(path), scales[units])


@dataclass(frozen=True)
class Summary:
    """Totals of one evaluation or one region: SI units, target frame, on the casting body."""
    contacting_faces: int
    contact_area: float                      # m^2
    force: np.ndarray                        # N, (3,)
    moment: np.ndarray                       # N m about config.moment_point, (3,)
    center_of_pressure: Optional[np.ndarray]  # m, (3,); None without contact
    mean_pressure_area_weighted: float       # Pa
    mean_pressure_per_face: float            # Pa
    max_pressure: float                      # Pa
    max_depth: float                         # m
    faces_beyond_thickness: int
    faces_extrapolated: int

    def to_dict(self) -> Dict[str, Any]:
        d = asdict(self)
        for k in ("force", "moment", "center_of_pressure"):
            if d[k] is not None:
                d[k] = d[k].tolist()
        return d


class Report:
    """One evaluation: `total` and `regions` (Summary), counters, and per-casting-face arrays
    `depth` (m), `pressure` (Pa), `thickness` (m), `target_face` (-1: no hit), read-only views of
    the C++ results (no copy; present when evaluated with fields=True)."""

    __slots__ = ("_r", "total", "regions", "warnings")

    def __init__(self, r: "_core._Report"):
        self._r = r
        self.total = Summary(**r._total)
        self.regions = [Summary(**s) for s in r._regions]
        self.warnings = [WarningRecord(*w) for w in r._warnings]  # the pair's and this evaluation's

    faces_with_hit = property(lambda self: self._r.faces_with_hit)
    faces_facing_away = property(lambda self: self._r.faces_facing_away)
    degenerate_faces_skipped = property(lambda self: self._r.degenerate_faces_skipped)
    cache_seeds = property(lambda self: self._r.cache_seeds)

    def _field(self, name: str) -> np.ndarray:
        if not self._r.has_fields:
            raise Error(f"this report has no per-face arrays (evaluated with fields=False): no {name}")
        return getattr(self._r, name)

    depth = property(lambda self: self._field("depth"))
    pressure = property(lambda self: self._field("pressure"))
    thickness = property(lambda self: self._field("thickness"))
    target_face = property(lambda self: self._field("target_face"))

    def to_dict(self) -> Dict[str, Any]:
        """The summaries and counters as plain Python values (JSON-ready); no per-face arrays."""
        return {"total": self.total.to_dict(), "regions": [s.to_dict() for s in self.regions],
                "faces_with_hit": self.faces_with_hit,
                "degenerate_faces_skipped": self.degenerate_faces_skipped,
                "cache_seeds": self.cache_seeds, "faces_facing_away": self.faces_facing_away,
                "warnings": [w._asdict() for w in self.warnings]}

    def __repr__(self) -> str:
        t = self.total
        return (f"<raycontact.Report {t.contacting_faces} faces in contact, "
                f"area {t.contact_area * 1e6:.1f} mm^2, |F| {float(np.linalg.norm(t.force)):.1f} N>")


class ContactPair:
    """A casting mesh against a target mesh with its prebuilt tree, the two cartilage layers and
    optional per-face data. Thickness comes from, in this order: per-face arrays, rays to a bone
    mesh (same frame as its cartilage), or the layer's uniform thickness. `regions` labels each
    casting face (e.g. 0 medial, 1 lateral); `threads` is for building (0: all cores). The input
    checks (mesh sizes, layers, window) are in `warnings`, issued as PlausibilityWarning, or raised
    as PlausibilityError with strict=True (then evaluations are strict too)."""

    def __init__(self, casting: Mesh, target: Mesh, casting_layer: Optional[Layer] = None,
                 target_layer: Optional[Layer] = None, config: Optional[ContactConfig] = None,
                 casting_bone: Optional[Mesh] = None, target_bone: Optional[Mesh] = None, *,
                 casting_thickness=None, target_thickness=None, regions=None,
                 region_count: int = 0, threads: int = 0, strict: bool = False):
        self._p = _core._ContactPair(casting, target, casting_layer or Layer(),
                                     target_layer or Layer(), config or ContactConfig(),
                                     casting_bone, target_bone, casting_thickness, target_thickness,
                                     regions, region_count, threads)
        self.warnings = [WarningRecord(*w) for w in self._p._warnings]
        self._strict = strict
        _issue(self.warnings, strict, "ContactPair")

    casting = property(lambda self: self._p.casting)
    target = property(lambda self: self._p.target)
    region_count = property(lambda self: self._p.region_count)
    casting_thickness = property(lambda self: self._p.casting_thickness)
    target_thickness = property(lambda self: self._p.target_thickness)
    thickness_rays = property(lambda self: self._p.thickness_rays)

    def _own(self, r: Report) -> List[WarningRecord]:
        """The report's warnings that the pair has not already issued (the pair's come first)."""
        return r.warnings[len(self.warnings):]

    def evaluate(self, pose, cache: Optional[Cache] = None, *, threads: int = 1,
                 fields: bool = True, strict: Optional[bool] = None) -> Report:
        """Contact at `pose` ((4, 4) casting-to-target; a mirror or non-rigid pose raises Error).
        `cache` (a Cache, one per trajectory) seeds each face's search with its previous hit;
        results are the same without it. threads=0 uses all cores; results are identical for
        every thread count. This evaluation's warnings (normals_flipped, beyond_thickness, ...)
        are issued as PlausibilityWarning, or raised with strict (default: the pair's)."""
        r = Report(self._p._evaluate(pose, cache, threads, fields))
        _issue(self._own(r), self._strict if strict is None else strict, "evaluate")
        return r

    def evaluate_many(self, poses, *, threads: int = 0, fields: bool = False,
                      device: str = "cpu", strict: Optional[bool] = None) -> List[Report]:
        """Contact at each pose of an (N, 4, 4) array, poses spread over `threads` (0: all cores),
        each evaluated exactly as evaluate() does (no cache). device='cuda' evaluates all poses
        in one GPU launch (summaries only; the pair is uploaded on the first call; needs a module
        built with the CUDA back end and a device: see cuda_available()). Warnings are issued
        once per code, counted over the poses."""
        reports = [Report(r) for r in self._p._evaluate_many(poses, threads, fields, device)]
        seen: Dict[str, List] = {}
        for i, r in enumerate(reports):
            for w in self._own(r):
                seen.setdefault(w.code, [0, i, w])[0] += 1
        merged = [WarningRecord(code, f"{n} of {len(reports)} poses (first: pose {i}): {w.message}", n)
                  for code, (n, i, w) in seen.items()]
        _issue(merged, self._strict if strict is None else strict, "evaluate_many")
        return reports

    def stiffness(self, pose) -> np.ndarray:
        """(6, 6) derivative of the wrench on the casting body (force; moment about
        config.moment_point) with respect to a rigid twist (v, w) of the casting body, target frame
        (the analytic contact stiffness of contact/stiffness.hpp). Units N/m, N, N m/m, N m/rad."""
        return self._p._stiffness(pose)


def write_vtp(path: str, mesh: Mesh, pose=None, cell_arrays: Optional[Dict[str, Any]] = None) -> None:
    """Writes `mesh` (placed by `pose` when given) as VTK PolyData XML with per-face arrays, e.g.
    {"pressure_Pa": report.pressure}; open in ParaView. Arrays of shape (faces,) or (faces, k)."""
    _core._write_vtp(os.fspath(path), mesh, pose, dict(cell_arrays or {}))


@dataclass(frozen=True)
class SyntheticKnee:
    """The built-in synthetic right knee (metres; Lenhart 2015 frames: x anterior, y superior,
    z lateral). Thickness arrays are per cartilage face (m); tibia_region 0 medial / 1 lateral."""
    femur_cartilage: Mesh
    femur_bone: Mesh
    tibia_cartilage: Mesh
    tibia_bone: Mesh
    patella_cartilage: Mesh
    patella_bone: Mesh
    femur_thickness: np.ndarray
    tibia_thickness: np.ndarray
    patella_thickness: np.ndarray
    tibia_region: np.ndarray
    femur_region: np.ndarray
    patella_origin: np.ndarray


def synthetic_knee(density: float = 2.6) -> SyntheticKnee:
    """Generates the synthetic knee at `density` triangles/mm^2."""
    return SyntheticKnee(**_core._synthetic_knee(density))


def diagnose(mesh: Mesh) -> Dict[str, Any]:
    """Mesh diagnostics: counts of broken things (degenerate, duplicate, non-finite, boundary,
    non-manifold, inconsistently oriented) and quality (density per mm^2, edge spread, radius
    ratios), with warnings (e.g. millimetres read as metres)."""
    return _core._diagnose(mesh)


def joint_mechanics(model, motion, *, contacts: Optional[List[str]] = None,
                    frames: Optional[slice] = None, target_side: bool = True,
                    thickness_rule: str = "jam", ligaments: bool = False, muscles: bool = False,
                    strict: bool = False) -> Dict[str, Any]:
    """Every Smith2018ArticularContactForce of an OpenSim model (.osim) along a motion (.sto/.mot:
    columns named by coordinate, or state paths /jointset/J/C/value; degrees per the header), in
    OpenSim JAM's conventions, as `raycontact joint-mechanics` computes them.

    Returns a dict: one numpy array per column of the CLI's table, keyed by the ForceReporter
    label (e.g. "tf_contact.tibia_cartilage.total.contact_force_x", SI units, the mesh's own
    frame), plus "time"; "rows" (the motion rows used), "warnings" (raycontact.WarningRecord:
    coordinates held at defaults or out of range, unmatched columns, no inDegrees line, depth
    beyond the thickness per contact and frame range, ...; issued as PlausibilityWarning, or
    raised as PlausibilityError with strict=True) and "seconds". `contacts`: names (default all);
    `frames`: a slice of motion rows (step >= 1); `target_side`: also the target meshes'
    statistics (the swapped pair, JAM's flip_meshes); `thickness_rule`: "jam" (OpenSim JAM's
    variable-thickness rule, default) or "clamp" (raycontact's); `ligaments`: every
    Blankevoort1991Ligament's JAM outputs as columns "NAME.force_spring", ".force_damping",
    ".force_total", ".length", ".lengthening_speed", ".strain", ".strain_rate"; `muscles`: every
    muscle's "NAME.length" (and from a states file "NAME.activation" and "NAME": activation x
    max_isometric_force, COMAK's muscle force, not Millard's force-length-velocity); contacts=["none"]
    with either reports them alone. Needs the module built with pugixml (opensim_available())."""
    if not opensim_available():
        raise Error("joint_mechanics: this raycontact module was built without pugixml "
                    "(apt-get install libpugixml-dev and rebuild)")
    first, last, step = 0, 2**63 - 1, 1
    if frames is not None:
        if frames.step is not None and frames.step < 1:
            raise Error("joint_mechanics: frames needs a step >= 1")
        first = frames.start or 0
        last = (frames.stop - 1) if frames.stop is not None else last  # a slice's stop is exclusive
        step = frames.step or 1
        if first < 0 or last < first:
            raise Error(f"joint_mechanics: frames {frames} selects no row")
    r = _core._joint_mechanics(os.fspath(model), os.fspath(motion), list(contacts or []), first,
                               last, step, target_side, thickness_rule, ligaments, muscles)
    table = r["table"]
    out: Dict[str, Any] = {name: table[:, i].copy() for i, name in enumerate(r["columns"])}
    out["rows"] = np.asarray(r["rows"])
    out["warnings"] = [WarningRecord(c, m, 1) for c, m in zip(r["warning_codes"], r["warnings"])]
    _issue(out["warnings"], strict, "joint_mechanics")
    out["seconds"] = r["seconds"]
    return out


def comak(settings, *, frames: Optional[int] = None, knee: Optional[str] = None,
          strict: bool = False) -> Dict[str, Any]:
    """OpenSim JAM's COMAK on a COMAKTool settings file (opensim-jam fb77705), as
    `raycontact-gait comak SETTINGS.xml` solves it: the model, the trial prepared as COMAK prepares
    it, the primary coordinates, the secondary damping and the cost weights the file names
    (raycontact/opensim/comak.hpp). `frames`: resample the trial to that many frames (default: the
    trial's own, one per time_step). `knee`: "r" or "l", the knee of a both-knees settings file to
    solve (required there; the legs' problems are independent, make_problems splits them).

    Returns a dict of numpy arrays over the frames: "time" (s), "percent" (of the time range),
    "coordinates" (the model's names) and "q" (frames x coordinates, rad or m: the solved knee_r and
    pf_r coordinates, the others the processed trial), "muscles", "activation", "muscle_force" (N),
    "reserves" and "reserve" (N m), "tf_force" and "pf_force" (frames x 3, N, on the tibia and
    patella in the femur frame), "tf_compartment_force" (frames x 2: medial, lateral |F|, N),
    "converged", "iterations", "residual", "unconverged" (one line per frame that did not
    converge, with its reason), "body_weight" (N), "seconds", and "warnings" (WarningRecord: what
    the settings name that COMAK ignores, e.g. a cost weight for no muscle), each also issued as
    PlausibilityWarning, or raised as PlausibilityError with strict. What the solver does not
    model is refused by name (raycontact.Error). Needs opensim_available()."""
    if not opensim_available():
        raise Error("comak: this raycontact module was built without pugixml "
                    "(apt-get install libpugixml-dev and rebuild)")
    if frames is not None and (not isinstance(frames, (int, np.integer)) or frames < 2):
        raise Error(f"comak: frames must be an integer >= 2, not {frames!r}")
    if knee not in (None, "r", "l"):
        raise Error(f"comak: knee must be 'r' or 'l', not {knee!r}")
    r = _core._comak(os.fspath(settings), int(frames or 0), knee or "")
    for k in ("time", "percent", "converged", "iterations", "residual"):
        r[k] = np.asarray(r[k])
    r["warnings"] = [WarningRecord(*w) for w in r["warnings"]]
    _issue(r["warnings"], strict, "comak")
    return r


def comak_inputs(settings, *, inverse_dynamics: Optional[List[str]] = None) -> Dict[str, Any]:
    """The trial an OpenSim JAM COMAKTool settings file names, prepared as COMAK prepares it
    (opensim-jam fb77705): its coordinates_file resampled at time_step, padded and low-passed at
    lowpass_filter_frequency (OpenSim's zero-phase Butterworth), speeds and accelerations from
    OpenSim's SimmSpline, the frames from start_time to stop_time; a coordinate the file lacks is 0
    (as COMAK; listed in "missing").

    Returns a dict: "time" (s), "coordinates" (the model's names, in order), "q", "u", "udot"
    (frames x coordinates, rad or m, /s, /s^2), "missing", "model_file". With
    `inverse_dynamics=[names]`: also "inverse_dynamics" (frames x names, N m or N), the model's
    inverse dynamics along the trial under the settings' external loads (weights, ground
    reactions, linear and rotational inertia; no muscles, ligaments or contact), as OpenSim's
    InverseDynamicsTool reports it with all forces excluded. Bad files raise raycontact.Error
    naming them. Needs the module built with pugixml (opensim_available())."""
    if not opensim_available():
        raise Error("comak_inputs: this raycontact module was built without pugixml "
                    "(apt-get install libpugixml-dev and rebuild)")
    r = _core._comak_inputs(os.fspath(settings), list(inverse_dynamics or []))
    r["time"] = np.asarray(r["time"])
    return r
