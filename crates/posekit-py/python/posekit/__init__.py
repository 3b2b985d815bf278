"""posekit: rotations and rigid transforms in 3D.

A drop-in for ``scipy.spatial.transform`` (SciPy 1.17's API) on posekit's exact
conversions, with batch loops in Rust (GIL released, multi-threaded above a few thousand
items)::

    >>> from posekit import Rotation as R
    >>> r = R.from_euler("xyz", [90, 0, 0], degrees=True)
    >>> r.apply([0.0, 1.0, 0.0]).round(12) + 0.0
    array([0., 0., 1.])

Beyond SciPy: ``posekit.so3`` and ``posekit.se3`` (Lie-group functions),
``posekit.camera`` (camera models) and ``posekit.pgo`` (pose-graph optimization).

Importing posekit loads only numpy and the compiled extension.
"""

from posekit._posekit import (
    RigidTransform,
    Rotation,
    RotationSpline,
    Slerp,
    __version__,
)
from posekit import camera, pgo, se3, so3

__all__ = [
    "Rotation", "Slerp", "RotationSpline", "RigidTransform", "so3", "se3", "camera", "pgo",
    "__version__",
]
