"""SO(3) as a Lie group (posekit's ``so3::lie``; [Sola18] = J. Solà, J. Deray, D. Atchuthan,
"A micro Lie theory for state estimation in robotics", 2018, App. B).

Conventions:

* the tangent is the rotation vector φ = θu ``(..., 3)`` (SciPy's ``as_rotvec``);
* ``Exp(φ)`` is the rotation by θ about u; ``Log`` returns θ ∈ [0, π];
* right Jacobian ``Jr``: ``Exp(φ + δ) ≈ Exp(φ) ∘ Exp(Jr(φ) δ)`` (perturbation in the body
  frame), left Jacobian ``Jl``: ``Exp(φ + δ) ≈ Exp(Jl(φ) δ) ∘ Exp(φ)``; ``Jl(φ) = Jr(φ)ᵀ =
  Jr(−φ)``;
* ``R ⊕ φ = R ∘ Exp(φ)``, ``a ⊖ b = Log(b⁻¹ ∘ a)`` (the right ⊕/⊖, [Sola18] Eqs. 25–26).

Every function takes any leading batch shape; arrays out are float64. Non-finite input
raises ``ValueError`` naming the flat index of the first bad item.
"""

import numpy as np
import numpy.typing as npt

from posekit import Rotation

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

def exp(rotvec: _ArrayLike) -> Rotation:
    """The rotations ``Exp(φ)`` of rotation vectors ``(..., 3)`` ([Sola18] Eq. 132;
    = SciPy's ``Rotation.from_rotvec``).

    >>> from posekit import so3
    >>> so3.exp([0, 0, np.pi / 2]).as_matrix().round(12) + 0.0
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """

def log(rotation: Rotation) -> _Array:
    """The rotation vectors ``Log(R)`` ``(..., 3)``, angle in [0, π] ([Sola18] Eq. 133; =
    SciPy's ``as_rotvec``).

    >>> from posekit import so3
    >>> so3.log(R.from_rotvec([[0, 0, 0.5], [0, 0, 4.0]])).round(6) + 0.0  # 4 rad = −(2π − 4)
    array([[ 0.      ,  0.      ,  0.5     ],
           [ 0.      ,  0.      , -2.283185]])
    """

def hat(rotvec: _ArrayLike) -> _Array:
    """The skew-symmetric matrices ``[φ]×`` ``(..., 3, 3)`` with ``[φ]× p = φ × p``
    ([Sola18] Ex. 3).

    >>> from posekit import so3
    >>> so3.hat([1.0, 2.0, 3.0])
    array([[ 0., -3.,  2.],
           [ 3.,  0., -1.],
           [-2.,  1.,  0.]])
    """

def vee(matrix: _ArrayLike) -> _Array:
    """The inverse of :func:`hat`: the vectors ``(..., 3)`` of the skew-symmetric parts
    ``(M − Mᵀ)/2`` of matrices ``(..., 3, 3)`` (exact for skew-symmetric input).

    >>> from posekit import so3
    >>> so3.vee(so3.hat([0.1, -0.2, 0.3]))
    array([ 0.1, -0.2,  0.3])
    """

def right_jacobian(rotvec: _ArrayLike) -> _Array:
    """The right Jacobian of Exp ``Jr(φ) = I − (1 − cos θ)/θ² [φ]× + (θ − sin θ)/θ³ [φ]×²``
    ``(..., 3, 3)`` ([Sola18] Eq. 143), finite and accurate to ~1 ulp for every φ.

    >>> from posekit import so3
    >>> so3.right_jacobian([0.0, 0.0, 2.5])[:, 2]  # a step along the axis adds to the angle
    array([0., 0., 1.])
    """

def left_jacobian(rotvec: _ArrayLike) -> _Array:
    """The left Jacobian of Exp ``Jl(φ) = Jr(φ)ᵀ`` ``(..., 3, 3)`` ([Sola18] Eq. 145); also
    the ``V`` of the SE(3) exponential.

    >>> from posekit import so3
    >>> phi = [0.3, -1.2, 2.0]
    >>> bool(np.array_equal(so3.left_jacobian(phi), so3.right_jacobian(phi).T))
    True
    """

def right_jacobian_inv(rotvec: _ArrayLike) -> _Array:
    """``Jr⁻¹(φ) = I + ½[φ]× + (1/θ² − (1 + cos θ)/(2θ sin θ)) [φ]×²`` ``(..., 3, 3)``
    ([Sola18] Eq. 144); also the Jacobian of Log. Finite at θ = π; singular at θ = 2πk,
    k ≠ 0 (entries grow as 1/sin(θ/2); an overflow raises ``ValueError``).

    >>> from posekit import so3
    >>> so3.right_jacobian_inv([np.pi, 0.0, 0.0]).round(12) + 0.0
    array([[ 1.        ,  0.        ,  0.        ],
           [ 0.        ,  0.        , -1.57079633],
           [ 0.        ,  1.57079633,  0.        ]])
    """

def left_jacobian_inv(rotvec: _ArrayLike) -> _Array:
    """``Jl⁻¹(φ) = Jr⁻¹(φ)ᵀ = I − ½[φ]× + …`` ``(..., 3, 3)`` ([Sola18] Eq. 146); the ``V⁻¹``
    of the SE(3) logarithm. Singular at θ = 2πk, k ≠ 0 (as :func:`right_jacobian_inv`).

    >>> from posekit import so3
    >>> so3.left_jacobian_inv([1e-8, 0.0, 0.0])[1, 2]
    np.float64(5e-09)
    """

def adjoint(rotation: Rotation) -> _Array:
    """The adjoint ``Ad(R) = R`` ``(..., 3, 3)`` ([Sola18] Eq. 139): ``R ∘ Exp(φ) =
    Exp(Ad(R) φ) ∘ R``.

    >>> from posekit import so3
    >>> r = R.from_rotvec([0.1, 0.2, 0.3])
    >>> bool(np.allclose(so3.adjoint(r), r.as_matrix()))
    True
    """

def rplus(rotation: Rotation, rotvec: _ArrayLike) -> Rotation:
    """``R ⊕ φ = R ∘ Exp(φ)`` (batch shapes broadcast; [Sola18] Eq. 25).

    >>> from posekit import so3
    >>> r = so3.rplus(R.from_rotvec([0, 0, 1.0]), [[0, 0, 0.5], [0, 0, -1.0]])
    >>> r.magnitude().round(12)
    array([1.5, 0. ])
    """

def rminus(a: Rotation, b: Rotation) -> _Array:
    """``a ⊖ b = Log(b⁻¹ ∘ a)`` ``(..., 3)`` (batch shapes broadcast; [Sola18] Eq. 26):
    ``rplus(b, rminus(a, b)) == a``.

    >>> from posekit import so3
    >>> so3.rminus(R.from_rotvec([0, 0, 1.0]), R.from_rotvec([0, 0, 0.25]))
    array([0.  , 0.  , 0.75])
    """
