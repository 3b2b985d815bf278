"""Pose-graph optimization (posekit-pgo): g2o files, the sparse Levenberg–Marquardt /
Gauss–Newton solver on the manifold with chordal initialisation, and the objectives of
GTSAM (½χ²), g2o (χ²) and SE-Sync (chordal f) on any poses. See ``pgo.pyi``::

    g = posekit.pgo.read_g2o("smallGrid3D.g2o")
    result = posekit.pgo.optimize(g)          # chordal start, LM, ½χ²
    result.cost, result.poses                 # (n, 7) rows [x, y, z, qx, qy, qz, qw]
"""

from posekit._posekit import pgo as _pgo

PoseGraph = _pgo.PoseGraph
OptimizeResult = _pgo.OptimizeResult
read_g2o = _pgo.read_g2o
optimize = _pgo.optimize
evaluate = _pgo.evaluate

__all__ = ["PoseGraph", "OptimizeResult", "read_g2o", "optimize", "evaluate"]
