"""SE(3) as a Lie group: Exp/Log, hat/vee, the Jacobians of Exp and their inverses, the
adjoint, and the right ⊕/⊖ (posekit's ``se3::lie``, Solà et al. 2018, App. D).

The tangent is ``[ρ, φ]`` ``(..., 6)``, translation part first (SciPy's
``exp_coords`` are ``[φ, ρ]``, rotation first: ``se3.exp(np.r_[rho, phi])`` equals
``RigidTransform.from_exp_coords(np.r_[phi, rho])``). Every function takes any leading batch
shape and returns float64 arrays (or a ``posekit.RigidTransform``) of that batch shape; see
``se3.pyi`` for the formulas::

    >>> import numpy as np
    >>> from posekit import se3
    >>> t = se3.exp([np.pi, 0.0, 0.0, 0.0, 0.0, np.pi])  # half a turn while moving π along x
    >>> t.translation.round(12) + 0.0
    array([0., 2., 0.])
"""

from posekit._posekit import se3 as _se3

exp = _se3.exp
log = _se3.log
hat = _se3.hat
vee = _se3.vee
right_jacobian = _se3.right_jacobian
left_jacobian = _se3.left_jacobian
right_jacobian_inv = _se3.right_jacobian_inv
left_jacobian_inv = _se3.left_jacobian_inv
adjoint = _se3.adjoint
rplus = _se3.rplus
rminus = _se3.rminus

__all__ = [
    "exp", "log", "hat", "vee", "right_jacobian", "left_jacobian", "right_jacobian_inv",
    "left_jacobian_inv", "adjoint", "rplus", "rminus",
]
