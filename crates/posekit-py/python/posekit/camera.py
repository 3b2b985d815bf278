"""Cameras: pinhole intrinsics K, OpenCV's radial–tangential (``BrownConrady``) and fisheye
(``KannalaBrandt``) distortion, projection, unprojection, bearings and undistortion of
batches, with Jacobians (posekit's ``camera`` module). See ``camera.pyi``::

    >>> import numpy as np
    >>> from posekit.camera import BrownConrady, Camera
    >>> K = [[500.0, 0.0, 320.0], [0.0, 500.0, 240.0], [0.0, 0.0, 1.0]]
    >>> cam = Camera(K, BrownConrady(k1=-0.1))
    >>> px = cam.project([[0.0, 0.0, 2.0], [0.2, 0.1, 2.0]])
    >>> px.shape
    (2, 2)
    >>> np.allclose(cam.unproject(px, 2.0), [[0.0, 0.0, 2.0], [0.2, 0.1, 2.0]])
    True
"""

from posekit._posekit import camera as _camera

Intrinsics = _camera.Intrinsics
BrownConrady = _camera.BrownConrady
KannalaBrandt = _camera.KannalaBrandt
Camera = _camera.Camera

__all__ = ["Intrinsics", "BrownConrady", "KannalaBrandt", "Camera"]
