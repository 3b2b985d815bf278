"""Camera models (posekit's ``camera`` module): pinhole intrinsics K, OpenCV's
radial–tangential (``BrownConrady``) and fisheye (``KannalaBrandt``) distortion, and
``Camera`` with batched projection, unprojection, bearings and undistortion, each with
Jacobians on request.

Conventions:

* a camera-frame point ``(X, Y, Z)`` in OpenCV's axes (x right, y down, z forward)
  projects to ``x = (X/Z, Y/Z)``, ``x_d = distort(x)``, ``pixel = K (x_d, 1)``; pixel
  ``(0, 0)`` is the centre of the top-left pixel (OpenCV);
* ``frame="opengl"`` (x right, y up, looking down −z; Blender, NeRF) and ``frame="ros"``
  (x forward, y left, z up; REP 103 body) take and return points in those axes instead;
* a camera is placed by exactly one of ``world_from_cam`` (its pose ``T_wc``; Jacobians for
  ``T_wc ∘ Exp(τ)``, a perturbation in the camera frame) or ``cam_from_world`` (the
  extrinsic ``E = T_wc⁻¹``, OpenCV's rvec/tvec; Jacobians for ``E ∘ Exp(τ)``), both
  ``RigidTransform`` whose batch shape broadcasts with the points'; τ = ``[ρ, φ]``;
* ``depth`` is the OpenCV z along the optical axis, not the distance along the ray;
* Jacobians (``return_jacobians=True``) come as ``(value, {name: array})`` with arrays of
  shape ``batch + (rows, cols)``: rows are the output's coordinates, columns the input's
  (the point, the pixel, the pose ``[ρ, φ]``, the intrinsics ``[fx, fy, cx, cy, skew]``,
  the distortion coefficients in OpenCV's order);
* errors: a batch succeeds as a whole or raises ``ValueError`` with the reason (point
  behind the camera, outside the distortion model's domain, undistortion not converged,
  non-finite value) and the flat index of the first failing item. Nothing returns NaN;
  ``Camera.can_project`` gives the mask of the points that project.
"""

from typing import Literal, overload

import numpy as np
import numpy.typing as npt

from posekit import RigidTransform

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike
_Frame = Literal["opencv", "opengl", "ros"]

class Intrinsics:
    """Pinhole intrinsics ``K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]``.

    >>> from posekit.camera import Intrinsics
    >>> k = Intrinsics(500.0, 510.0, 320.0, 240.0)
    >>> k.as_matrix()
    array([[500.,   0., 320.],
           [  0., 510., 240.],
           [  0.,   0.,   1.]])
    """

    def __init__(self, fx: float, fy: float, cx: float, cy: float, skew: float = 0.0) -> None:
        """``fx``, ``fy`` > 0; ``ValueError`` otherwise or for non-finite values."""
    @staticmethod
    def from_matrix(matrix: _ArrayLike) -> Intrinsics:
        """From a 3×3 K (upper triangular, last row ``[0, 0, 1]``)."""
    @property
    def fx(self) -> float:
        """Focal length along x (pixels)."""
    @property
    def fy(self) -> float:
        """Focal length along y (pixels)."""
    @property
    def cx(self) -> float:
        """Principal point x (pixels)."""
    @property
    def cy(self) -> float:
        """Principal point y (pixels)."""
    @property
    def skew(self) -> float:
        """The skew K₀₁."""
    def as_matrix(self) -> _Array:
        """The 3×3 matrix K."""
    def as_array(self) -> _Array:
        """``[fx, fy, cx, cy, skew]``, the column order of the intrinsics Jacobians."""

class BrownConrady:
    """OpenCV's radial–tangential distortion (``distCoeffs = [k1, k2, p1, p2, k3]``)::

        r² = x² + y²,  radial = 1 + k1 r² + k2 r⁴ + k3 r⁶
        x_d = x·radial + 2 p1 x y + p2 (r² + 2x²)
        y_d = y·radial + p1 (r² + 2y²) + 2 p2 x y

    Valid domain: below the radius where ``r·radial(r)`` stops increasing (``max_radius``,
    ``None`` for most lenses) and where the Jacobian's determinant is positive; OpenCV
    projects points beyond it anyway, posekit raises ``ValueError``.

    >>> from posekit.camera import BrownConrady
    >>> BrownConrady(-0.5, 0.05).max_radius ** 2 - (3 - 5 ** 0.5) < 1e-15
    True
    """

    def __init__(
        self, k1: float = 0.0, k2: float = 0.0, p1: float = 0.0, p2: float = 0.0, k3: float = 0.0
    ) -> None:
        """OpenCV's order; ``BrownConrady(*dist_coeffs)`` for a 4- or 5-vector."""
    @property
    def coeffs(self) -> _Array:
        """``[k1, k2, p1, p2, k3]``."""
    @property
    def max_radius(self) -> float | None:
        """The radius (normalized units) of the valid domain, ``None`` if unbounded."""

class KannalaBrandt:
    """OpenCV's fisheye model (``cv2.fisheye``, ``D = [k1, k2, k3, k4]``)::

        r = ‖x‖,  θ = atan(r),  θ_d = θ (1 + k1 θ² + k2 θ⁴ + k3 θ⁶ + k4 θ⁸),  x_d = (θ_d / r) x

    Valid domain: θ < ``max_angle`` = min(π/2, first zero of dθ_d/dθ).

    >>> from posekit.camera import KannalaBrandt
    >>> round(KannalaBrandt(-0.5).max_angle, 12) == round((1 / 1.5) ** 0.5, 12)
    True
    """

    def __init__(self, k1: float = 0.0, k2: float = 0.0, k3: float = 0.0, k4: float = 0.0) -> None:
        """``cv2.fisheye``'s order."""
    @property
    def coeffs(self) -> _Array:
        """``[k1, k2, k3, k4]``."""
    @property
    def max_angle(self) -> float:
        """θ_max (radians from the optical axis, exclusive)."""

class Camera:
    """Intrinsics and a lens distortion (none, ``BrownConrady`` or ``KannalaBrandt``).

    >>> from posekit.camera import Camera
    >>> cam = Camera([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
    >>> cam.project([0.2, 0.1, 2.0])
    array([370., 265.])
    >>> cam.project([0.2, 0.1, -2.0], frame="opengl")  # OpenGL looks down −z, y up
    array([370., 215.])
    >>> cam.unproject([370.0, 265.0], 2.0)
    array([0.2, 0.1, 2. ])
    >>> cam.project([[0, 0, 1.0], [0, 0, -1.0]])
    Traceback (most recent call last):
    ...
    ValueError: point is not in front of the camera: depth -1 (it must be > 0) (at index 1)
    """

    def __init__(
        self, K: _ArrayLike | Intrinsics, distortion: BrownConrady | KannalaBrandt | None = None
    ) -> None:
        """``K`` a 3×3 matrix (OpenCV's ``cameraMatrix``) or an :class:`Intrinsics`."""
    @property
    def intrinsics(self) -> Intrinsics:
        """The intrinsics."""
    @property
    def K(self) -> _Array:
        """The 3×3 matrix K."""
    @property
    def distortion(self) -> BrownConrady | KannalaBrandt | None:
        """The distortion model, or ``None``."""
    @overload
    def project(
        self, points: _ArrayLike, *, frame: _Frame = "opencv", return_jacobians: Literal[False] = False
    ) -> _Array: ...
    @overload
    def project(
        self, points: _ArrayLike, *, frame: _Frame = "opencv", return_jacobians: Literal[True]
    ) -> tuple[_Array, dict[str, _Array]]: ...
    def project(self, points, *, frame="opencv", return_jacobians=False):
        """Pixels ``(..., 2)`` of camera-frame points ``(..., 3)``; Jacobians ``point``
        ``(..., 2, 3)``, ``intrinsics`` ``(..., 2, 5)``, ``distortion`` ``(..., 2, N)``."""
    def can_project(self, points: _ArrayLike, *, frame: _Frame = "opencv") -> npt.NDArray[np.bool_]:
        """A boolean mask ``(...)``: where :meth:`project` succeeds (finite, in front of the
        camera, inside the distortion model's domain); filter a batch with it instead of
        catching ``ValueError``.

        >>> from posekit.camera import Camera
        >>> cam = Camera([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
        >>> p = np.array([[0, 0, 1.0], [0, 0, -1.0], [np.nan, 0, 1.0]])
        >>> cam.can_project(p)
        array([ True, False, False])
        >>> cam.project(p[cam.can_project(p)])
        array([[320., 240.]])
        """
    def project_world(
        self,
        points: _ArrayLike,
        *,
        world_from_cam: RigidTransform | None = None,
        cam_from_world: RigidTransform | None = None,
        frame: _Frame = "opencv",
        return_jacobians: bool = False,
    ) -> _Array | tuple[_Array, dict[str, _Array]]:
        """Pixels ``(..., 2)`` of world points ``(..., 3)`` (OpenCV's ``projectPoints`` with
        ``cam_from_world``); Jacobians ``pose`` ``(..., 2, 6)``, ``point``, ``intrinsics``,
        ``distortion``.

        >>> from posekit import RigidTransform
        >>> from posekit.camera import Camera
        >>> cam = Camera([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]])
        >>> pose = RigidTransform.from_translation([0.0, 0.0, -2.0])  # world_from_cam
        >>> cam.project_world([0.2, 0.1, 0.0], world_from_cam=pose)
        array([370., 265.])
        >>> cam.project_world([0.2, 0.1, 0.0], cam_from_world=pose.inv())
        array([370., 265.])
        """
    def unproject(
        self,
        pixels: _ArrayLike,
        depth: _ArrayLike,
        *,
        frame: _Frame = "opencv",
        return_jacobians: bool = False,
    ) -> _Array | tuple[_Array, dict[str, _Array]]:
        """Camera-frame points ``(..., 3)`` at ``depth`` (broadcast with the pixels' batch)
        that project to ``pixels`` ``(..., 2)``; Jacobians ``pixel`` ``(..., 3, 2)``,
        ``depth`` ``(..., 3)``, ``intrinsics``, ``distortion``."""
    def unproject_world(
        self,
        pixels: _ArrayLike,
        depth: _ArrayLike,
        *,
        world_from_cam: RigidTransform | None = None,
        cam_from_world: RigidTransform | None = None,
        frame: _Frame = "opencv",
        return_jacobians: bool = False,
    ) -> _Array | tuple[_Array, dict[str, _Array]]:
        """World points ``(..., 3)`` at ``depth`` that project to ``pixels``; Jacobians
        ``pose`` ``(..., 3, 6)``, ``pixel``, ``depth``, ``intrinsics``, ``distortion``."""
    def bearing(
        self, pixels: _ArrayLike, *, frame: _Frame = "opencv", return_jacobians: bool = False
    ) -> _Array | tuple[_Array, dict[str, _Array]]:
        """Unit rays ``(..., 3)`` through ``pixels`` ``(..., 2)``; Jacobians ``pixel``
        ``(..., 3, 2)``, ``intrinsics``, ``distortion``.

        >>> from posekit.camera import Camera
        >>> Camera([[500.0, 0, 320], [0, 500, 240], [0, 0, 1]]).bearing([320.0, 240.0])
        array([0., 0., 1.])
        """
    def undistort_points(self, pixels: _ArrayLike) -> _Array:
        """The ideal normalized points ``(X/Z, Y/Z)`` ``(..., 2)`` of distorted pixels
        (OpenCV's ``undistortPoints(pixels, K, D)``), by Newton's method to ~1e-15;
        ``ValueError`` if it does not converge or leaves the model's domain."""
    def undistort_pixels(self, pixels: _ArrayLike) -> _Array:
        """The pixels with the distortion removed, in the same K (OpenCV's
        ``undistortPoints(pixels, K, D, P=K)``)."""
