"""Type stubs of raycontact._core, the compiled part of the raycontact package (pybind11)."""
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np
import numpy.typing as npt

ArrayLike = npt.ArrayLike

class Error(RuntimeError):
    """Bad input or an impossible parameter, with the library's message."""

class Mesh:
    """An indexed triangle mesh in metres (double precision)."""
    def __init__(self, vertices: ArrayLike, faces: ArrayLike) -> None: ...
    @staticmethod
    def read(path: str, scale: float = 1.0) -> "Mesh": ...
    @property
    def vertices(self) -> npt.NDArray[np.float64]: ...  # (n, 3), read-only view
    @property
    def faces(self) -> npt.NDArray[np.int64]: ...  # (m, 3), a copy
    @property
    def centroids(self) -> npt.NDArray[np.float64]: ...  # (m, 3), read-only view
    @property
    def normals(self) -> npt.NDArray[np.float64]: ...  # (m, 3) unit normals, read-only view
    @property
    def areas(self) -> npt.NDArray[np.float64]: ...  # (m,), m^2, read-only view
    @property
    def face_count(self) -> int: ...
    @property
    def vertex_count(self) -> int: ...

class Layer:
    """A cartilage layer: Young's modulus (Pa), Poisson's ratio in (-1, 0.5), thickness (m)."""
    def __init__(self, youngs_modulus: float = 10e6, poissons_ratio: float = 0.45,
                 thickness: float = 0.003) -> None: ...
    youngs_modulus: float
    poissons_ratio: float
    thickness: float

class ContactConfig:
    """law 'log' (Eq. 1) or 'linear'; layers 'lumped' or 'two_layer'; the depth window (m)."""
    def __init__(self, *, law: str = "log", layers: str = "lumped", min_proximity: float = -0.01,
                 max_proximity: float = 0.01, log_limit: float = 0.95, facing_only: bool = False,
                 moment_point: ArrayLike = (0.0, 0.0, 0.0)) -> None: ...
    law: str
    layers: str
    min_proximity: float
    max_proximity: float
    log_limit: float
    facing_only: bool
    moment_point: npt.NDArray[np.float64]

class Cache:
    """Temporal-coherence cache of one trajectory."""
    def __init__(self) -> None: ...
    def clear(self) -> None: ...

class _Report:
    _total: Dict[str, Any]
    _regions: List[Dict[str, Any]]
    faces_with_hit: int
    degenerate_faces_skipped: int
    cache_seeds: int
    faces_facing_away: int
    _warnings: List[Tuple[str, str, int]]
    has_fields: bool
    depth: npt.NDArray[np.float64]
    pressure: npt.NDArray[np.float64]
    thickness: npt.NDArray[np.float64]
    target_face: npt.NDArray[np.int32]

class _ContactPair:
    def __init__(self, casting: Mesh, target: Mesh, casting_layer: Layer, target_layer: Layer,
                 config: ContactConfig, casting_bone: Optional[Mesh], target_bone: Optional[Mesh],
                 casting_thickness: Optional[ArrayLike], target_thickness: Optional[ArrayLike],
                 regions: Optional[ArrayLike], region_count: int, threads: int) -> None: ...
    def _evaluate(self, pose: ArrayLike, cache: Optional[Cache], threads: int, fields: bool) -> _Report: ...
    def _evaluate_many(self, poses: ArrayLike, threads: int, fields: bool, device: str) -> List[_Report]: ...
    def _stiffness(self, pose: ArrayLike) -> npt.NDArray[np.float64]: ...
    def _cpp_evaluate_seconds(self, pose: ArrayLike, repeats: int) -> float: ...
    def _cpp_par_loop_seconds(self, poses: ArrayLike, threads: int) -> float: ...
    casting: Mesh
    target: Mesh
    region_count: int
    _warnings: List[Tuple[str, str, int]]
    casting_thickness: npt.NDArray[np.float64]
    target_thickness: npt.NDArray[np.float64]
    thickness_rays: Dict[str, int]

def _write_vtp(path: str, mesh: Mesh, pose: Optional[ArrayLike], cell_arrays: Dict[str, ArrayLike]) -> None: ...
def _synthetic_knee(density: float) -> Dict[str, Any]: ...
def _diagnose(mesh: Mesh) -> Dict[str, Any]: ...
def cuda_available() -> bool: ...
def cuda_status() -> str: ...

def opensim_available() -> bool: ...
def _joint_mechanics(model: str, motion: str, contacts: List[str], first: int, last: int,
                     step: int, target_side: bool, thickness_rule: str, ligaments: bool,
                     muscles: bool) -> Dict[str, Any]: ...
