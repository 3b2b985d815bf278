"""SO(3) as a Lie group: Exp/Log, hat/vee, the Jacobians of Exp and their inverses, the
adjoint, and the right ⊕/⊖ (posekit's ``so3::lie``, Solà et al. 2018, App. B).

The tangent is the rotation vector φ = θu ``(..., 3)``, as SciPy's ``as_rotvec``. Every
function takes any leading batch shape and returns float64 arrays (or a
``posekit.Rotation``) of that batch shape; see ``so3.pyi`` for the formulas::

    >>> import numpy as np
    >>> from posekit import so3
    >>> r = so3.exp([0.0, 0.0, np.pi / 2])
    >>> r.apply([1.0, 0.0, 0.0]).round(12) + 0.0
    array([0., 1., 0.])
"""

from posekit._posekit import so3 as _so3

exp = _so3.exp
log = _so3.log
hat = _so3.hat
vee = _so3.vee
right_jacobian = _so3.right_jacobian
left_jacobian = _so3.left_jacobian
right_jacobian_inv = _so3.right_jacobian_inv
left_jacobian_inv = _so3.left_jacobian_inv
adjoint = _so3.adjoint
rplus = _so3.rplus
rminus = _so3.rminus

__all__ = [
    "exp", "log", "hat", "vee", "right_jacobian", "left_jacobian", "right_jacobian_inv",
    "left_jacobian_inv", "adjoint", "rplus", "rminus",
]
