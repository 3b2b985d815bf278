"""Pose-graph optimization (the ``posekit-pgo`` crate): g2o files, a sparse
Levenberg–Marquardt / Gauss–Newton solver on the manifold, the objectives of GTSAM, g2o and
SE-Sync evaluable on any poses.

Conventions:

* poses as arrays: 3D ``(n, 7)`` rows ``[x, y, z, qx, qy, qz, qw]`` (the order of
  ``VERTEX_SE3:QUAT``), 2D ``(n, 3)`` rows ``[x, y, θ]``; rows in vertex order (``ids``);
* an edge ``[i, j]`` measures ``T_i⁻¹ T_j``; information matrices in the file's tangent
  order ``[tx ty tz rx ry rz]`` / ``[x y θ]``;
* objectives (the command line's names; the old ``"full"``, ``"half_chi2"``, ``"chi2"``,
  ``init="spanning_tree"``/``"graph"`` still work with a ``DeprecationWarning``): ``"information"`` = GTSAM's ``graph.error`` (½χ² with the SE(3)/SE(2) log residual;
  the default), ``"g2o"`` = g2o's ``chi2()`` (no ½), ``"chordal"`` = SE-Sync's f,
  ``"geodesic"``;
* the default pipeline: gauge (``FIX`` vertices, else the first vertex of each component
  held), chordal initialisation, LM on SE-Sync's chordal objective, then LM on the
  requested objective (``continuation=False`` for the plain LM from the initialisation);
* the solver runs with the GIL released; with a ``callback`` the GIL is taken back for
  each iteration report.

Errors: a missing file raises ``FileNotFoundError`` (other I/O errors ``OSError``); a
malformed file ``ValueError`` naming the line and column; a graph the solver cannot use
(bad options, singular systems) ``ValueError``.

>>> from posekit import pgo
>>> pgo.optimize  # doctest: +ELLIPSIS
<built-in function optimize>
"""

from collections.abc import Callable
from os import PathLike
from typing import Any, Literal

import numpy as np
import numpy.typing as npt

from posekit import RigidTransform

_Array = npt.NDArray[np.float64]
_Objective = Literal["information", "g2o", "chordal", "geodesic"]

class PoseGraph:
    """A 2D or 3D pose graph as read by :func:`read_g2o` (immutable)."""

    @property
    def dim(self) -> int:
        """3 (SE(3)) or 2 (SE(2))."""
    @property
    def num_vertices(self) -> int:
        """The number of poses n."""
    @property
    def num_edges(self) -> int:
        """The number of measurements m."""
    @property
    def ids(self) -> npt.NDArray[np.uint64]:
        """The vertex ids ``(n,)``, the row order of every pose array."""
    @property
    def fixed_ids(self) -> list[int]:
        """The ids of the ``FIX`` vertices."""
    @property
    def edges(self) -> npt.NDArray[np.uint64]:
        """``(m, 2)`` vertex ids ``[from, to]``."""
    @property
    def measurements(self) -> _Array:
        """The measurements ``(m, 7)`` / ``(m, 3)``."""
    @property
    def information(self) -> _Array:
        """The information matrices ``(m, 6, 6)`` / ``(m, 3, 3)``."""
    @property
    def initial(self) -> _Array | None:
        """The initial poses of the ``VERTEX`` lines, or ``None`` if the file has none."""
    def evaluate(self, poses: npt.ArrayLike | RigidTransform, objective: _Objective = "information") -> float:
        """The value of ``objective`` at ``poses`` (``(n, 7)`` / ``(n, 3)``, or a
        ``RigidTransform`` of n transforms for a 3D graph)."""
    def write_g2o(self, path: str | PathLike[str]) -> None:
        """Writes the graph as g2o text (losslessly: reading it back gives the same graph)."""

class OptimizeResult:
    """The result of :func:`optimize`."""

    @property
    def poses(self) -> _Array:
        """The optimised poses ``(n, 7)`` / ``(n, 3)``, in vertex order."""
    def as_rigid_transform(self) -> RigidTransform:
        """The optimised poses as a ``RigidTransform`` of batch shape ``(n,)`` (3D only)."""
    @property
    def ids(self) -> npt.NDArray[np.uint64]:
        """The vertex ids, the row order of ``poses``."""
    @property
    def graph(self) -> PoseGraph:
        """The graph optimised."""
    @property
    def cost(self) -> float:
        """The requested objective at the result, without robust kernel (½χ² for
        ``"information"``)."""
    @property
    def initial_cost(self) -> float:
        """The same objective at the initialisation."""
    @property
    def objective(self) -> str:
        """The objective's name."""
    @property
    def iterations(self) -> int:
        """Iterations (factorisations) over all stages."""
    @property
    def termination(self) -> str:
        """Why the last stage stopped: ``"relative_decrease"``, ``"step_norm"``,
        ``"absolute_cost"``, ``"max_iterations"``, ``"damping_limit"``,
        ``"cost_increased"`` or ``"trivial"``."""
    @property
    def converged(self) -> bool:
        """Whether that is a convergence criterion (not a limit)."""
    @property
    def stages(self) -> list[dict[str, Any]]:
        """Per stage: ``objective``, ``initial_cost``, ``final_cost`` (the minimised
        quantity, robust if a kernel was set), ``iterations``, ``accepted``,
        ``termination``, ``time`` (s)."""
    @property
    def timings(self) -> dict[str, float]:
        """Seconds: ``setup``, ``initialization``, ``optimization``, ``total``."""
    @property
    def gauge_ids(self) -> list[int]:
        """The ids of the vertices held fixed."""
    @property
    def information_repaired(self) -> int:
        """Information matrices that were not positive definite and were repaired."""
    def summary(self) -> str:
        """The solver's multi-line summary."""
    def evaluate(self, objective: _Objective = "information") -> float:
        """The value of ``objective`` at ``poses``."""
    def write_g2o(self, path: str | PathLike[str]) -> None:
        """Writes the graph with the optimised poses as its ``VERTEX`` lines."""

def read_g2o(path: str | PathLike[str]) -> PoseGraph:
    """Reads a g2o file (``VERTEX_SE3:QUAT`` / ``EDGE_SE3:QUAT`` or ``VERTEX_SE2`` /
    ``EDGE_SE2``, ``FIX``); the space is the file's."""

def optimize(
    graph: PoseGraph,
    *,
    objective: _Objective = "information",
    method: Literal["lm", "gn"] = "lm",
    init: Literal["chordal", "odometry", "file"] = "chordal",
    continuation: bool = True,
    robust: tuple[Literal["huber", "cauchy"], float] | None = None,
    max_iterations: int = 100,
    relative_tolerance: float = 1e-8,
    continuation_tolerance: float = 1e-3,
    step_tolerance: float = 1e-12,
    absolute_tolerance: float = 0.0,
    initial_lambda: float = 1e-8,
    refinement_lambda: float = 1e-12,
    information_repair: Literal["nearest", "block_diagonal", "refuse"] = "nearest",
    callback: Callable[[dict[str, Any]], object] | None = None,
) -> OptimizeResult:
    """Optimises the graph. ``init="file"`` starts from the file's poses, ``"odometry"`` from the odometry composed along a spanning tree;
    ``max_iterations`` and the tolerances apply to each stage; ``robust`` weighs every edge
    by Huber's or Cauchy's kernel (k in standard deviations, as GTSAM and Ceres);
    ``initial_lambda`` is LM's first λ (relative to H's diagonal), ``refinement_lambda`` that
    of the stage after the continuation, which starts near the optimum.
    ``callback(report)`` gets a dict per iteration: ``stage``, ``objective``, ``iteration``,
    ``cost``, ``candidate_cost``, ``step_norm``, ``lambda``, ``accepted``, ``elapsed`` (s);
    it cannot stop the solver, and the first exception it raises is raised when the solver
    returns (later reports are not delivered)."""

def evaluate(
    graph: PoseGraph, poses: npt.ArrayLike | RigidTransform, objective: _Objective = "information"
) -> float:
    """``graph.evaluate(poses, objective)``."""
