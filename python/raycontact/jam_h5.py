"""Reading OpenSim JAM JointMechanicsTool .h5 files (JAM's own and raycontact's) into numpy.

The structure is the one JAM's MATLAB reader builds (jam-resources matlab/analysis/jam_analysis.m):

    jam = read_jam_h5("walking.h5")
    jam["time"]                                         # (N,) s
    jam["model"]                                        # the model group's name ("smith2019")
    jam["coordinateset"]["knee_flex_r"]["value"]        # (N,) deg or m
    c = jam["forceset"]["Smith2018ArticularContactForce"]["tf_contact"]["tibia_cartilage"]
    c["total_contact_force"]                            # (N, 3) N
    c["region"][4]["regional_contact_force"]            # (N, 3): region 4 (JAM's region(5))
    jam["forceset"]["Blankevoort1991Ligament"]["MCLs1"]["total_force"]   # (N,) N
    jam["comak"]["iterations"]                          # COMAK runs only
    jam["states"]["_jointset_knee_r_knee_flex_r_value"] # (N,) rad: with h5_states_data

Regional datasets become `region`, a list of six dicts (a scalar's column r, a vector's dataset
r); every other dataset keeps its name. Needs h5py (Debian python3-h5py).
"""
from __future__ import annotations

import os
from typing import Any, Dict

import numpy as np

from ._core import Error


def _contact_mesh(g) -> Dict[str, Any]:
    import h5py
    out: Dict[str, Any] = {}
    region = [dict() for _ in range(6)]
    for name, obj in g.items():
        if isinstance(obj, h5py.Group):  # a regional vector: datasets 0..5
            for r in range(6):
                if str(r) not in obj:
                    raise Error(f"{g.file.filename}: {obj.name} has no region {r}")
                region[r][name] = obj[str(r)][()]
        elif name.startswith("regional"):  # a regional scalar: (N, 6)
            data = obj[()]
            if data.ndim != 2 or data.shape[1] != 6:
                raise Error(f"{g.file.filename}: {obj.name} is {data.shape}, expected (N, 6)")
            for r in range(6):
                region[r][name] = data[:, r].copy()
        else:
            out[name] = obj[()]
    if any(region):
        out["region"] = region
    return out


def _datasets(g) -> Dict[str, Any]:
    import h5py
    return {name: (obj[()] if isinstance(obj, h5py.Dataset) else _datasets(obj))
            for name, obj in g.items()}


def read_jam_h5(path) -> Dict[str, Any]:
    """The file's time, model name, coordinate set, force set (contacts per mesh with their six
    regions, ligaments, muscles, any other force kind) and COMAK convergence, as numpy arrays."""
    try:
        import h5py
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise Error("read_jam_h5 needs h5py (apt-get install python3-h5py, or pip install h5py)") from e
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise Error(f"{path}: no such file")
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise Error(f"{path}: not an HDF5 file ({e})") from e
    with f:
        if "time" not in f:
            raise Error(f"{path}: no /time dataset (not a JointMechanicsTool .h5)")
        models = [k for k, v in f.items()
                  if isinstance(v, h5py.Group) and k not in ("comak", "States")]
        if len(models) != 1:
            raise Error(f"{path}: expected one model group beside /time, /comak and /States, "
                        f"found {models}")
        g = f[models[0]]
        out: Dict[str, Any] = {"time": f["time"][()], "model": models[0], "forceset": {},
                               "coordinateset": {}, "comak": {}}
        if "forceset" in g:
            for comp, cg in g["forceset"].items():
                out["forceset"][comp] = {}
                for force, fg in cg.items():
                    if comp == "Smith2018ArticularContactForce":
                        out["forceset"][comp][force] = {mesh: _contact_mesh(mg)
                                                        for mesh, mg in fg.items()}
                    else:
                        out["forceset"][comp][force] = _datasets(fg)
        if "coordinateset" in g:
            out["coordinateset"] = _datasets(g["coordinateset"])
        if "frametransformsset" in g:
            out["frametransformsset"] = _datasets(g["frametransformsset"])
        if "comak" in f:
            out["comak"] = _datasets(f["comak"])
        if "States" in f:  # JointMechanicsTool's h5_states_data: a state path's '/' as '_'
            out["states"] = _datasets(f["States"])
        n = len(out["time"])
        for coord, d in out["coordinateset"].items():
            for k, v in d.items():
                if np.shape(v)[:1] != (n,):
                    raise Error(f"{path}: coordinateset/{coord}/{k} has {np.shape(v)} rows, /time {n}")
    return out
