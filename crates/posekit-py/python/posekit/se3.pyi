"""SE(3) as a Lie group (posekit's ``se3::lie``; [Sola18] = J. Solà, J. Deray, D. Atchuthan,
"A micro Lie theory for state estimation in robotics", 2018, §IV-D and App. D).

Conventions:

* the tangent is ``τ = [ρ, φ]`` ``(..., 6)``: **translation part first**, then the rotation
  vector (posekit's and GTSAM's Pose3 ordering of g2o files; SciPy's ``exp_coords`` are
  ``[φ, ρ]``, rotation first);
* ``Exp([ρ, φ]) = (Exp(φ), V(φ) ρ)`` with ``V = Jl_SO3(φ)`` ([Sola18] Eqs. 172–174);
* right Jacobian ``Jr``: ``Exp(τ + δ) ≈ Exp(τ) ∘ Exp(Jr(τ) δ)``; left ``Jl``: ``Exp(τ + δ) ≈
  Exp(Jl(τ) δ) ∘ Exp(τ)`` ([Sola18] Eqs. 179–180, with Barfoot's Q block);
* ``T ⊕ τ = T ∘ Exp(τ)``, ``a ⊖ b = Log(b⁻¹ ∘ a)``;
* the adjoint ``Ad(T) = [[R, [t]× R], [0, R]]`` acts on ``[ρ, φ]``: ``T ∘ Exp(τ) ∘ T⁻¹ =
  Exp(Ad(T) τ)``.

Every function takes any leading batch shape; arrays out are float64. Non-finite input
raises ``ValueError`` naming the flat index of the first bad item.
"""

import numpy as np
import numpy.typing as npt

from posekit import RigidTransform

_Array = npt.NDArray[np.float64]
_ArrayLike = npt.ArrayLike

def exp(tangent: _ArrayLike) -> RigidTransform:
    """The transforms ``Exp([ρ, φ])`` of tangents ``(..., 6)`` (= SciPy's
    ``RigidTransform.from_exp_coords`` of ``[φ, ρ]``).

    >>> from posekit import se3
    >>> t = se3.exp([np.pi, 0, 0, 0, 0, np.pi])  # half a turn while moving π along x
    >>> t.translation.round(12) + 0.0
    array([0., 2., 0.])
    """

def log(transform: RigidTransform) -> _Array:
    """The tangents ``[ρ, φ]`` ``(..., 6)`` of transforms, angle in [0, π] ([Sola18] Eq. 173).

    >>> from posekit import se3
    >>> se3.log(se3.exp([0.1, -0.2, 0.3, 0.4, 0.5, -0.6])).round(12) + 0.0
    array([ 0.1, -0.2,  0.3,  0.4,  0.5, -0.6])
    """

def hat(tangent: _ArrayLike) -> _Array:
    """The twist matrices ``[[hat(φ), ρ], [0ᵀ, 0]]`` ``(..., 4, 4)`` ([Sola18] Eq. 169).

    >>> from posekit import se3
    >>> se3.hat([1.0, 2.0, 3.0, 0.1, 0.2, 0.3])
    array([[ 0. , -0.3,  0.2,  1. ],
           [ 0.3,  0. , -0.1,  2. ],
           [-0.2,  0.1,  0. ,  3. ],
           [ 0. ,  0. ,  0. ,  0. ]])
    """

def vee(matrix: _ArrayLike) -> _Array:
    """The tangents ``[ρ, φ]`` ``(..., 6)`` of twist matrices ``(..., 4, 4)`` (the rotation
    block's skew-symmetric part is taken).

    >>> from posekit import se3
    >>> se3.vee(se3.hat([1.0, 2.0, 3.0, 0.1, 0.2, 0.3]))
    array([1. , 2. , 3. , 0.1, 0.2, 0.3])
    """

def right_jacobian(tangent: _ArrayLike) -> _Array:
    """``Jr([ρ, φ]) = [[Jr(φ), Q(−ρ, −φ)], [0, Jr(φ)]]`` ``(..., 6, 6)`` ([Sola18] Eq. 179).

    >>> from posekit import se3
    >>> se3.right_jacobian(np.zeros(6)).round(12) + 0.0 == np.eye(6)
    array([[ True,  True,  True,  True,  True,  True],
           [ True,  True,  True,  True,  True,  True],
           [ True,  True,  True,  True,  True,  True],
           [ True,  True,  True,  True,  True,  True],
           [ True,  True,  True,  True,  True,  True],
           [ True,  True,  True,  True,  True,  True]])
    """

def left_jacobian(tangent: _ArrayLike) -> _Array:
    """``Jl([ρ, φ]) = [[Jl(φ), Q(ρ, φ)], [0, Jl(φ)]]`` ``(..., 6, 6)`` ([Sola18] Eq. 180).

    >>> from posekit import se3
    >>> tau = [0.1, -0.2, 0.3, 0.4, 0.5, -0.6]
    >>> bool(np.allclose(se3.left_jacobian(tau), se3.right_jacobian(-np.array(tau))))
    True
    """

def right_jacobian_inv(tangent: _ArrayLike) -> _Array:
    """``Jr⁻¹ = [[Jr⁻¹(φ), −Jr⁻¹ Q(−ρ, −φ) Jr⁻¹], [0, Jr⁻¹(φ)]]`` ``(..., 6, 6)``; singular at
    θ = 2πk, k ≠ 0 (an overflow raises ``ValueError``).

    >>> from posekit import se3
    >>> tau = [0.1, -0.2, 0.3, 0.4, 0.5, -0.6]
    >>> bool(np.allclose(se3.right_jacobian_inv(tau) @ se3.right_jacobian(tau), np.eye(6)))
    True
    """

def left_jacobian_inv(tangent: _ArrayLike) -> _Array:
    """``Jl⁻¹ = [[Jl⁻¹(φ), −Jl⁻¹ Q(ρ, φ) Jl⁻¹], [0, Jl⁻¹(φ)]]`` ``(..., 6, 6)``; singular at
    θ = 2πk, k ≠ 0 (an overflow raises ``ValueError``).

    >>> from posekit import se3
    >>> tau = [0.1, -0.2, 0.3, 0.4, 0.5, -0.6]
    >>> bool(np.allclose(se3.left_jacobian_inv(tau) @ se3.left_jacobian(tau), np.eye(6)))
    True
    """

def adjoint(transform: RigidTransform) -> _Array:
    """The adjoint ``Ad(T) = [[R, [t]× R], [0, R]]`` ``(..., 6, 6)`` on ``[ρ, φ]``
    ([Sola18] Eq. 178).

    >>> from posekit import RigidTransform, se3
    >>> se3.adjoint(RigidTransform.from_translation([1.0, 0.0, 0.0]))[:3, 3:]
    array([[ 0.,  0.,  0.],
           [ 0.,  0., -1.],
           [ 0.,  1.,  0.]])
    """

def rplus(transform: RigidTransform, tangent: _ArrayLike) -> RigidTransform:
    """``T ⊕ τ = T ∘ Exp(τ)``: a perturbation in the body frame (batch shapes broadcast).

    >>> from posekit import RigidTransform, se3
    >>> t = RigidTransform.from_translation([1.0, 0.0, 0.0])
    >>> se3.rplus(t, [0.0, 0.5, 0.0, 0.0, 0.0, 0.0]).translation
    array([1. , 0.5, 0. ])
    """

def rminus(a: RigidTransform, b: RigidTransform) -> _Array:
    """``a ⊖ b = Log(b⁻¹ ∘ a)`` ``(..., 6)`` (batch shapes broadcast): ``rplus(b, rminus(a,
    b)) == a``.

    >>> from posekit import RigidTransform, se3
    >>> a = RigidTransform.from_translation([1.0, 2.0, 3.0])
    >>> se3.rminus(a, RigidTransform.identity())
    array([1., 2., 3., 0., 0., 0.])
    """
