"""Type stubs of graspscore._graspscore (the C++ core)."""
from typing import Any, Optional, Sequence

import numpy as np
import numpy.typing as npt

class InputError(ValueError): ...

class Object:
    name: str
    source: str
    friction: float
    mass_kg: float
    com_O: npt.NDArray[np.float64]  # (3,) [m]
    X_WO: npt.NDArray[np.float64]   # (4, 4)
    mass_properties: str            # geometry, urdf_inertial or object_file
    part_count: int

class Gripper:
    name: str
    max_opening_m: float
    grip_force_N: float
    model: str
    tau_max_Nm: npt.NDArray[np.float64]  # (3,) [N·m]
    tau_max_source: str

class Analysis:
    object_name: str
    model: str
    ids: list[str]
    lift_torques: npt.NDArray[np.float64]   # (N, 3) [N·m]
    lift_margins: npt.NDArray[np.float64]   # (N,)
    lift_stable: npt.NDArray[np.bool_]      # (N,)
    slide_torques: npt.NDArray[np.float64]  # (N, 3) [N·m]
    slide_margins: npt.NDArray[np.float64]  # (N,)
    slide_stable: npt.NDArray[np.bool_]     # (N,)
    tau_max: npt.NDArray[np.float64]        # (N, 3) [N·m]
    pivots: npt.NDArray[np.float64]         # (N, 3) [m]
    clusters: npt.NDArray[np.int32]
    rank_lift: npt.NDArray[np.int32]
    rank_slide: npt.NDArray[np.int32]
    recommended_lift: npt.NDArray[np.bool_]
    recommended_slide: npt.NDArray[np.bool_]
    def __len__(self) -> int: ...
    def to_dict(self) -> dict[str, Any]: ...
    def write(self, path: str) -> None: ...

def load_object(spec: str, mass_kg: Optional[float] = None, mass_properties: str = "file") -> Object: ...
def builtin_objects() -> list[str]: ...
def load_gripper(spec: Optional[str] = None, limits: Optional[str] = None) -> Gripper: ...
def propose(obj: Object, gripper: Optional[Gripper] = None, count: int = 100, seed: int = 1,
            friction: float = 0.5) -> dict[str, Any]: ...
def analyze(obj: Object, poses: npt.ArrayLike, widths: Sequence[float] = ..., ids: Sequence[str] = ...,
            gripper: Optional[Gripper] = None, model: Optional[str] = None, table_friction: float = 0.5,
            slide_directions: int = 16, per_direction: bool = False) -> Analysis: ...
def read_analysis(path: str) -> Analysis: ...
def calibrate(analyses: Sequence[str], rollouts: Sequence[str], model: Optional[str] = None, prior: str = "",
              folds: int = 5, bootstrap: int = 100, recall_floor: float = 0.5, exclude_slipped: bool = False,
              out: Optional[str] = None) -> dict[str, Any]: ...
def validate(obj: Object, poses: npt.ArrayLike, widths: Sequence[float] = ..., ids: Sequence[str] = ...,
             gripper: Optional[Gripper] = None, tests: str = "lift,hold,slide", slide_directions: int = 8,
             threads: int = 1, seed: int = 0, out: Optional[str] = None, resume: bool = False,
             pad_model: str = "dome", table_friction: float = 0.5,
             params: Optional[dict[str, Any]] = None) -> list[dict[str, Any]]: ...
def probe(obj: Object, poses: npt.ArrayLike, widths: Sequence[float] = ..., ids: Sequence[str] = ...,
          gripper: Optional[Gripper] = None, threads: int = 1, seed: int = 0, pad_model: str = "dome",
          params: Optional[dict[str, Any]] = None) -> dict[str, Any]: ...
def report(analysis: str, out: str, rollouts: str = "", limits: str = "", object: str = "",
           images: bool = True) -> dict[str, Any]: ...
def data_dir() -> str: ...
def set_data_dir(path: str) -> None: ...
