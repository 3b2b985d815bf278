"""Type stubs of the compiled part of posekit (``posekit._posekit``).

The classes mirror SciPy 1.17's ``scipy.spatial.transform`` (same names, arguments,
shapes, dtypes and exception types); where posekit differs it says so in the docstring.
Conventions: quaternions ``[x, y, z, w]`` (scalar last) unless ``scalar_first``; active
rotations of column vectors; radians unless ``degrees``.
"""

from collections.abc import Iterable, Iterator
from typing import Any, overload

import numpy as np
import numpy.typing as npt

__version__: str

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

class Rotation:
    """Rotations in 3D: a single one or an N-D batch, stored as float64 quaternions.

    >>> from posekit import Rotation as R
    >>> r = R.from_rotvec([0, 0, 1.5707963267948966])
    >>> r.apply([1.0, 0.0, 0.0]).round(12) + 0.0
    array([0., 1., 0.])
    >>> np.round((r * r).magnitude(), 12)
    np.float64(3.14159265359)
    """

    def __init__(
        self, quat: _ArrayLike, normalize: bool = True, copy: bool = True, scalar_first: bool = False
    ) -> None:
        """From quaternions ``(..., 4)``; prefer :meth:`from_quat`."""
    @staticmethod
    def from_quat(quat: _ArrayLike, *, scalar_first: bool = False) -> Rotation:
        """From quaternions ``(..., 4)`` of any non-zero magnitude (normalised exactly, no
        overflow or underflow). ``ValueError`` for zero-norm or non-finite input.

        >>> R.from_quat([0, 0, 1, 1]).as_quat()
        array([0.        , 0.        , 0.70710678, 0.70710678])
        """
    @staticmethod
    def from_matrix(matrix: _ArrayLike, *, assume_valid: bool = False) -> Rotation:
        """From matrices ``(..., 3, 3)``. Matrices that are not orthogonal are replaced by
        their exact nearest rotation (SciPy: an SVD projection); ``ValueError`` for a
        determinant ≤ 0. ``assume_valid`` skips the checks and the projection.

        >>> R.from_matrix([[0, -1, 0], [1, 0, 0], [0, 0, 1]]).as_rotvec()
        array([0.        , 0.        , 1.57079633])
        """
    @staticmethod
    def from_rotvec(rotvec: _ArrayLike, degrees: bool = False) -> Rotation:
        """From rotation vectors ``(..., 3)`` (angle × unit axis)."""
    @staticmethod
    def from_mrp(mrp: _ArrayLike) -> Rotation:
        """From modified Rodrigues parameters ``(..., 3)``."""
    @staticmethod
    def from_euler(seq: str, angles: _ArrayLike | float, degrees: bool = False) -> Rotation:
        """From Euler angles ``(..., len(seq))``: ``seq`` of 1–3 axes, lower case extrinsic,
        upper case intrinsic.

        >>> R.from_euler("ZYX", [90, 0, 0], degrees=True).as_euler("xyz", degrees=True).round(9) + 0.0
        array([ 0.,  0., 90.])
        """
    @staticmethod
    def from_davenport(
        axes: _ArrayLike, order: str, angles: _ArrayLike | float, degrees: bool = False
    ) -> Rotation:
        """From angles ``(..., k)`` about 1–3 axes ``(k, 3)`` (consecutive ones orthogonal),
        ``order`` ``"e"``/``"extrinsic"`` or ``"i"``/``"intrinsic"``; per-rotation axes
        ``(..., k, 3)`` broadcast against the angles, as SciPy 1.17."""
    def as_quat(self, canonical: bool = False, *, scalar_first: bool = False) -> _Array:
        """Quaternions ``(..., 4)``; ``canonical`` picks the sign with w ≥ 0."""
    def as_matrix(self) -> _Array:
        """Rotation matrices ``(..., 3, 3)``."""
    def as_rotvec(self, degrees: bool = False) -> _Array:
        """Rotation vectors ``(..., 3)``, angle in [0, π]."""
    def as_mrp(self) -> _Array:
        """Modified Rodrigues parameters ``(..., 3)``, norm ≤ 1."""
    def as_euler(self, seq: str, degrees: bool = False, *, suppress_warnings: bool = False) -> _Array:
        """Euler angles ``(..., 3)``; first and third in (−π, π] (SciPy: [−π, π)), second in
        [−π/2, π/2] or [0, π]. At gimbal lock (to the last bit, not SciPy's 1e-7 band) the
        third angle is 0 and a ``UserWarning`` is issued."""
    def as_davenport(
        self, axes: _ArrayLike, order: str, degrees: bool = False, *, suppress_warnings: bool = False
    ) -> _Array:
        """Davenport angles ``(..., 3)`` about three axes."""
    @staticmethod
    def concatenate(rotations: Rotation | Iterable[Rotation]) -> Rotation:
        """Stacks rotations along the first axis."""
    def apply(self, vectors: _ArrayLike, inverse: bool = False) -> _Array:
        """Rotates vectors ``(..., 3)`` (numpy broadcasting with the batch shape)."""
    def __mul__(self, other: Rotation) -> Rotation:
        """Composition: ``(a * b).apply(v) == a.apply(b.apply(v))``; broadcasts."""
    def __pow__(self, n: float, modulus: None = None) -> Rotation:
        """n times the rotation angle about the same axis."""
    def inv(self) -> Rotation:
        """The inverse rotations."""
    def magnitude(self) -> np.float64 | _Array:
        """Rotation angles in [0, π] (a numpy float64 for a single rotation)."""
    def approx_equal(self, other: Rotation, atol: float | None = None, degrees: bool = False) -> npt.NDArray[np.bool_]:
        """Elementwise: within ``atol`` (default 1e-8 rad). Shape ``(1,)`` for two single
        rotations, as SciPy."""
    def mean(self, weights: _ArrayLike | None = None, axis: int | tuple[int, ...] | None = None) -> Rotation:
        """Chordal L2 mean over ``axis``. ``ValueError`` where the mean is not unique (SciPy
        returns the identity for two rotations 180° apart) or all weights are zero."""
    @overload
    def reduce(self, left: Rotation | None = None, right: Rotation | None = None, return_indices: bool = False) -> Rotation: ...
    @overload
    def reduce(
        self, left: Rotation | None, right: Rotation | None, return_indices: bool
    ) -> Rotation | tuple[Rotation, npt.NDArray[np.int64] | None, npt.NDArray[np.int64] | None]: ...
    @classmethod
    def create_group(cls, group: str, axis: str = "Z") -> Rotation:
        """The finite group ``"I"``, ``"O"``, ``"T"``, ``"Dn"`` or ``"Cn"``."""
    def __getitem__(self, indexer: Any) -> Rotation:
        """numpy indexing on the batch axes (``r[0, 1]`` is one rotation of a 2-D batch;
        SciPy reads it as ``r[[0, 1]]``)."""
    def __setitem__(self, indexer: Any, value: Rotation) -> None: ...
    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None) -> Rotation: ...
    @staticmethod
    def random(
        num: int | None = None,
        *legacy_random_state: Any,
        rng: int | np.random.Generator | None = None,
        shape: int | tuple[int, ...] | None = None,
        random_state: Any = None,
    ) -> Rotation:
        """Uniform random rotations, the same numpy draws as SciPy for the same seed."""
    @overload
    @staticmethod
    def align_vectors(
        a: _ArrayLike, b: _ArrayLike, weights: _ArrayLike | None = None, *, strict: bool = False
    ) -> tuple[Rotation, np.float64]:
        """SciPy's ``align_vectors``; where the optimum is not unique (all vectors parallel),
        SciPy's ``UserWarning`` and one optimal rotation, or with ``strict=True`` a
        ``ValueError``."""
    @overload
    @staticmethod
    def align_vectors(
        a: _ArrayLike, b: _ArrayLike, weights: _ArrayLike | None, return_sensitivity: bool,
        *, strict: bool = False,
    ) -> tuple[Rotation, np.float64] | tuple[Rotation, np.float64, _Array]: ...
    @property
    def single(self) -> bool: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    def __len__(self) -> int: ...
    def __iter__(self) -> Iterator[Rotation]: ...
    def __bool__(self) -> bool: ...

class Slerp:
    """Piecewise spherical linear interpolation through key rotations (SciPy's ``Slerp``).

    >>> from posekit import Rotation as R, Slerp
    >>> s = Slerp([0, 1], R.from_rotvec([[0, 0, 0], [0, 0, 1.0]]))
    >>> s(0.25).as_rotvec()
    array([0.  , 0.  , 0.25])
    """

    times: _Array
    timedelta: _Array
    rotations: Rotation
    rotvecs: _Array
    def __init__(self, times: _ArrayLike, rotations: Rotation) -> None: ...
    def __call__(self, times: _ArrayLike | float) -> Rotation:
        """Interpolated rotations (single for a scalar time); ``ValueError`` outside the keys."""

class RotationSpline:
    """C² rotation spline through key rotations (SciPy's ``RotationSpline``)."""

    times: _Array
    rotations: Rotation
    converged: bool
    """True if SciPy's angular-rate iteration met its tolerance (posekit's addition)."""
    def __init__(self, times: _ArrayLike, rotations: Rotation) -> None: ...
    @overload
    def __call__(self, times: _ArrayLike | float) -> Rotation: ...
    @overload
    def __call__(self, times: _ArrayLike | float, order: int) -> Rotation | _Array:
        """``order`` 0: rotations, 1: angular rates, 2: angular accelerations (body frame)."""

class RigidTransform:
    """Rigid transforms ``p ↦ R p + t`` (SciPy's ``RigidTransform``), stored as quaternion
    and translation.

    >>> from posekit import RigidTransform as T, Rotation as R
    >>> t = T.from_components([1.0, 0, 0], R.from_rotvec([0, 0, 1.5707963267948966]))
    >>> t.apply([1.0, 0, 0]).round(12) + 0.0
    array([1., 1., 0.])
    """

    def __init__(self, matrix: _ArrayLike, normalize: bool = True, copy: bool = True) -> None: ...
    @staticmethod
    def from_matrix(matrix: _ArrayLike) -> RigidTransform:
        """From 4×4 matrices ``(..., 4, 4)`` with last row exactly ``[0, 0, 0, 1]``."""
    @staticmethod
    def from_rotation(rotation: Rotation) -> RigidTransform: ...
    @staticmethod
    def from_translation(translation: _ArrayLike) -> RigidTransform: ...
    @staticmethod
    def from_components(translation: _ArrayLike, rotation: Rotation) -> RigidTransform: ...
    @staticmethod
    def from_exp_coords(exp_coords: _ArrayLike) -> RigidTransform:
        """From exponential coordinates ``(..., 6)``: rotation vector first (SciPy's order)."""
    @staticmethod
    def from_dual_quat(dual_quat: _ArrayLike, *, scalar_first: bool = False) -> RigidTransform:
        """From dual quaternions ``(..., 8)``; ``ValueError`` for a zero real part (SciPy
        returns the identity)."""
    @staticmethod
    def identity(num: int | None = None, *, shape: int | tuple[int, ...] | None = None) -> RigidTransform: ...
    @staticmethod
    def concatenate(transforms: RigidTransform | Iterable[RigidTransform]) -> RigidTransform: ...
    def mean(self, weights: _ArrayLike | None = None, axis: int | tuple[int, ...] | None = None) -> RigidTransform: ...
    def as_matrix(self) -> _Array: ...
    def as_components(self) -> tuple[_Array, Rotation]: ...
    def as_exp_coords(self) -> _Array: ...
    def as_dual_quat(self, *, scalar_first: bool = False) -> _Array: ...
    def apply(self, vector: _ArrayLike, inverse: bool = False) -> _Array: ...
    def __mul__(self, other: RigidTransform) -> RigidTransform: ...
    def __pow__(self, n: float, modulus: None = None) -> RigidTransform: ...
    def inv(self) -> RigidTransform: ...
    @property
    def rotation(self) -> Rotation: ...
    @property
    def translation(self) -> _Array: ...
    @property
    def single(self) -> bool: ...
    @property
    def shape(self) -> tuple[int, ...]: ...
    def __len__(self) -> int: ...
    def __getitem__(self, indexer: Any) -> RigidTransform: ...
    def __setitem__(self, indexer: Any, value: RigidTransform) -> None: ...
    def __iter__(self) -> Iterator[RigidTransform]: ...
    def __bool__(self) -> bool: ...
