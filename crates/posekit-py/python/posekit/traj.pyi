"""Trajectory evaluation (the ``posekit-traj`` crate).

Conventions: a trajectory's pose i is ``world_from_body`` at its i-th stamp (seconds);
poses are a ``posekit.RigidTransform`` (quaternions ``[x, y, z, w]``); stamps a float
array, or ``None`` for files without them (KITTI, pose tables).

The options are those of ``posekit eval`` (evo's, under posekit's names):

* ``relation``: ``"trans"``, ``"rot-part"``, ``"rot-deg"``, ``"rot-rad"``, ``"full"``,
  ``"point-distance"``, ``"point-distance-error-ratio"`` (RPE only);
* ``align``: ``"none"``, ``"se3"``, ``"sim3"``, ``"scale"``, ``"origin"``, ``"yaw"``
  (4-DoF: about z, and translation), ``"yaw-scale"``;
* ``sync``: ``"nearest"`` (evo's nearest_time), ``"interpolate"`` (evo's interpolation:
  positions linearly, rotations by slerp), ``"interpolate-se3"`` (the SE(3) geodesic);
* ``delta_unit``: ``"frames"``, ``"m"``, ``"deg"``, ``"rad"``;
* ``matrices``: ``"nearest"`` (each rotation matrix read as its nearest rotation) or
  ``"as-written"`` (evo's arithmetic on the matrices as read: evo's numbers on KITTI).

Errors: a missing file raises ``FileNotFoundError`` (other I/O errors ``OSError``); a bad
line, a bag topic that is not there, data that cannot be evaluated ``ValueError`` with
the file and line.

>>> import posekit.traj
>>> posekit.traj.ape  # doctest: +ELLIPSIS
<built-in function ape>
"""

from os import PathLike
from typing import Literal, TypedDict

import numpy as np
import numpy.typing as npt

from posekit import RigidTransform

_Array = npt.NDArray[np.float64]
_Relation = Literal["trans", "rot-part", "rot-deg", "rot-rad", "full", "point-distance",
                    "point-distance-error-ratio"]
_Align = Literal["none", "se3", "sim3", "scale", "origin", "yaw", "yaw-scale"]
_Sync = Literal["nearest", "interpolate", "interpolate-se3"]
_Matrices = Literal["nearest", "as-written"]

class Stats(TypedDict):
    rmse: float
    mean: float
    median: float
    std: float
    min: float
    max: float
    sse: float

class Alignment(TypedDict):
    rotation_xyzw: _Array
    translation: _Array
    scale: float

class Trajectory:
    """Stamps and poses. ``Trajectory(poses, stamps=None, name="trajectory")``."""

    def __init__(self, poses: RigidTransform, stamps: npt.ArrayLike | None = None,
                 name: str = "trajectory") -> None: ...
    @property
    def stamps(self) -> _Array | None: ...
    @property
    def poses(self) -> RigidTransform: ...
    @property
    def positions(self) -> _Array: ...
    @property
    def name(self) -> str: ...
    @property
    def format(self) -> str: ...
    def __len__(self) -> int: ...

class Evaluation:
    """The result of ``ape``, ``rpe`` or ``kitti``."""

    @property
    def title(self) -> str: ...
    @property
    def stats(self) -> Stats: ...
    @property
    def errors(self) -> _Array: ...
    @property
    def indices(self) -> npt.NDArray[np.uintp]: ...
    @property
    def timestamps(self) -> _Array | None: ...
    @property
    def seconds_from_start(self) -> _Array | None: ...
    @property
    def distances_from_start(self) -> _Array: ...
    @property
    def matched(self) -> int: ...
    @property
    def matching(self) -> Literal["timestamp", "id", "index"]: ...
    @property
    def pairs(self) -> _Array | None: ...
    @property
    def alignment(self) -> Alignment | None: ...
    @property
    def reference_positions(self) -> _Array: ...
    @property
    def estimate_positions(self) -> _Array: ...
    @property
    def kitti(self) -> dict | None: ...
    @property
    def warnings(self) -> list[str]: ...

def read(path: str | PathLike[str], format: str = "auto", *, degrees: bool = False,
         matrix_tolerance: float = 1e-6) -> Trajectory:
    """A pose file (format by extension or first line), or a bag topic ``"BAG:TOPIC"``."""

def write(trajectory: Trajectory, path: str | PathLike[str], format: str, *,
          topic: str = "/pose", frame_id: str = "world",
          storage: Literal["sqlite3", "mcap"] = "sqlite3", degrees: bool = False) -> int:
    """Writes a pose file, or with ``format="bag"`` a bag of PoseStamped; the pose count."""

def associate(ref_stamps: npt.ArrayLike, est_stamps: npt.ArrayLike, max_diff: float = 0.01,
              offset: float = 0.0) -> _Array:
    """evo's association by nearest stamp: (k, 2) index pairs (reference, estimate)."""

def ape(reference: Trajectory, estimate: Trajectory, *, relation: _Relation = "trans",
        align: _Align = "none", n_to_align: int | None = None, sync: _Sync = "nearest",
        t_max_diff: float = 0.01, t_offset: float = 0.0, t_start: float | None = None,
        t_end: float | None = None, downsample: int | None = None,
        motion_filter: tuple[float, float] | None = None,
        project_to_plane: Literal["xy", "xz", "yz"] | None = None,
        matrices: _Matrices = "nearest") -> Evaluation:
    """The absolute pose error, as evo_ape."""

def rpe(reference: Trajectory, estimate: Trajectory, *, relation: _Relation = "trans",
        delta: float = 1.0, delta_unit: Literal["frames", "m", "deg", "rad"] = "frames",
        delta_tol: float = 0.1, all_pairs: bool = False, pairs_from_reference: bool = False,
        align: _Align = "none", n_to_align: int | None = None, sync: _Sync = "nearest",
        t_max_diff: float = 0.01, t_offset: float = 0.0, t_start: float | None = None,
        t_end: float | None = None, downsample: int | None = None,
        motion_filter: tuple[float, float] | None = None,
        project_to_plane: Literal["xy", "xz", "yz"] | None = None,
        matrices: _Matrices = "nearest") -> Evaluation:
    """The relative pose error, as evo_rpe."""

def kitti(reference: Trajectory, estimate: Trajectory, *, lengths: list[float] | None = None,
          step: int = 10, align: _Align = "none", sync: _Sync = "nearest",
          t_max_diff: float = 0.01, t_offset: float = 0.0,
          matrices: _Matrices = "nearest") -> Evaluation:
    """The KITTI devkit's odometry metric (errors: each sub-trajectory's translational
    error in %; ``kitti``: the means in % and deg/m, per length)."""
