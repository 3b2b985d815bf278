"""posekit.so3 and posekit.se3 against independent references: SciPy's rotation vectors and
exponential coordinates for Exp/Log, numpy's textbook formulas for hat/vee/adjoint, and
central finite differences (through SciPy) for every Jacobian."""

import numpy as np
import pytest
from scipy.spatial.transform import RigidTransform as SRT
from scipy.spatial.transform import Rotation as SR

import posekit
from posekit import se3, so3

from conftest import assert_close, assert_same_rotation


def rotvecs(rng, n):
    # random directions with angles over (0, π) plus the special cases 0 and tiny angles
    v = rng.normal(size=(n, 3))
    v *= (rng.uniform(0.0, np.pi, size=n) / np.linalg.norm(v, axis=1))[:, None]
    return np.concatenate([v, [[0.0, 0.0, 0.0], [1e-9, -2e-9, 3e-9], [0.0, 0.0, 3.1]]])


def tangents(rng, n):
    rho = rng.normal(size=(n + 3, 3))
    return np.concatenate([rho, rotvecs(rng, n)], axis=1)


def skew(v):
    # textbook [v]×, written out
    x, y, z = v
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def scipy_se3_exp(tau):
    # SciPy's exp_coords are [φ, ρ]: rotation first
    tau = np.asarray(tau)
    return SRT.from_exp_coords(np.concatenate([tau[..., 3:], tau[..., :3]], axis=-1))


def scipy_se3_log(t):
    e = t.as_exp_coords()
    return np.concatenate([e[..., 3:], e[..., :3]], axis=-1)


H = 1e-6


def fd(f, x, h=H):
    """Central finite differences of f: R^k → R^m at x, an m×k matrix."""
    cols = []
    for k in range(len(x)):
        e = np.zeros(len(x))
        e[k] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=1)


# ---------------------------------------------------------------------------------------
# SO(3)
# ---------------------------------------------------------------------------------------


def test_so3_exp_log_match_scipy_rotvec(rng):
    v = rotvecs(rng, 50)
    r = so3.exp(v)
    assert isinstance(r, posekit.Rotation) and r.shape == (53,)
    assert_same_rotation(r.as_quat(), SR.from_rotvec(v).as_quat(), 1e-15)
    assert_close(so3.log(r), SR.from_rotvec(v).as_rotvec(), 1e-15)
    # batch shapes: (2, 5, 3) in, (2, 5) out; a single vector gives a single rotation
    b = so3.exp(v[:10].reshape(2, 5, 3))
    assert b.shape == (2, 5)
    assert so3.log(b).shape == (2, 5, 3)
    assert so3.exp([0.1, 0.2, 0.3]).single
    assert so3.log(so3.exp([0.1, 0.2, 0.3])).shape == (3,)


def test_so3_hat_vee_are_the_textbook_maps(rng):
    v = rng.normal(size=(7, 3))
    m = so3.hat(v)
    assert m.shape == (7, 3, 3) and m.dtype == np.float64
    for vi, mi in zip(v, m):
        assert np.array_equal(mi, skew(vi))
        p = rng.normal(size=3)
        assert_close(mi @ p, np.cross(vi, p), 1e-15)
    assert np.array_equal(so3.vee(m), v)
    # vee refuses a matrix that is not skew-symmetric (it used to drop the symmetric part)
    a = rng.normal(size=(4, 3, 3))
    with pytest.raises(ValueError, match="skew"):
        so3.vee(a)


def test_so3_jacobians_match_finite_differences(rng):
    for phi in rotvecs(rng, 6):
        R0 = SR.from_rotvec(phi)
        # Jr: Exp(φ + δ) = Exp(φ) Exp(Jr δ)
        jr = fd(lambda x: (R0.inv() * SR.from_rotvec(x)).as_rotvec(), phi)
        # Jl: Exp(φ + δ) = Exp(Jl δ) Exp(φ)
        jl = fd(lambda x: (SR.from_rotvec(x) * R0.inv()).as_rotvec(), phi)
        # Jr⁻¹ = d Log(Exp(φ) Exp(δ)) / dδ, Jl⁻¹ = d Log(Exp(δ) Exp(φ)) / dδ
        jri = fd(lambda d: (R0 * SR.from_rotvec(d)).as_rotvec(), np.zeros(3))
        jli = fd(lambda d: (SR.from_rotvec(d) * R0).as_rotvec(), np.zeros(3))
        assert_close(so3.right_jacobian(phi), jr, 1e-8)
        assert_close(so3.left_jacobian(phi), jl, 1e-8)
        assert_close(so3.right_jacobian_inv(phi), jri, 1e-8)
        assert_close(so3.left_jacobian_inv(phi), jli, 1e-8)


def test_so3_jacobians_batch_and_closed_forms(rng):
    v = rotvecs(rng, 20)
    for f, tail in ((so3.right_jacobian, (3, 3)), (so3.left_jacobian_inv, (3, 3))):
        out = f(v.reshape(23, 1, 3))
        assert out.shape == (23, 1) + tail
    # Sola18 Eq. 143 written in numpy (θ away from 0)
    phi = np.array([0.3, -1.2, 2.0])
    th = np.linalg.norm(phi)
    k = skew(phi)
    jr = np.eye(3) - (1 - np.cos(th)) / th**2 * k + (th - np.sin(th)) / th**3 * k @ k
    assert_close(so3.right_jacobian(phi), jr, 1e-14)
    assert_close(so3.right_jacobian_inv(phi), np.linalg.inv(jr), 1e-13)
    # at zero every Jacobian is the identity
    for f in (so3.right_jacobian, so3.left_jacobian, so3.right_jacobian_inv, so3.left_jacobian_inv):
        assert np.array_equal(f(np.zeros(3)), np.eye(3))


def test_so3_adjoint_rplus_rminus(rng):
    q = rng.normal(size=(9, 4))
    r = posekit.Rotation.from_quat(q)
    s = SR.from_quat(q)
    assert_close(so3.adjoint(r), s.as_matrix(), 1e-15)
    # R Exp(φ) R⁻¹ = Exp(Ad φ)
    phi = rng.normal(size=(9, 3))
    lhs = s * SR.from_rotvec(phi) * s.inv()
    rhs = SR.from_rotvec(np.einsum("nij,nj->ni", so3.adjoint(r), phi))
    assert_same_rotation(lhs.as_quat(), rhs.as_quat(), 1e-14)
    # ⊕ and ⊖ against SciPy's composition, with broadcasting
    p = so3.rplus(r, phi)
    assert_same_rotation(p.as_quat(), (s * SR.from_rotvec(phi)).as_quat(), 1e-15)
    one = so3.rplus(r[0], phi)
    assert one.shape == (9,)
    d = so3.rminus(r, r[0])
    assert d.shape == (9, 3)
    assert_close(d, (s[0].inv() * s).as_rotvec(), 1e-14)
    back = so3.rplus(r[0], d)
    assert_same_rotation(back.as_quat(), r.as_quat(), 1e-14)


def test_so3_errors():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\), got \(4,\)"):
        so3.exp([1.0, 2.0, 3.0, 4.0])
    with pytest.raises(ValueError, match=r"non-finite.*\(at index 1\)"):
        so3.exp([[0.0, 0.0, 0.0], [np.nan, 0.0, 0.0]])
    with pytest.raises(ValueError, match="non-finite"):
        so3.right_jacobian([np.inf, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3, 3\)"):
        so3.vee(np.zeros((3, 4)))
    with pytest.raises(TypeError, match="Rotation"):
        so3.log(np.zeros(4))
    with pytest.raises(ValueError, match="broadcast"):
        so3.rplus(posekit.Rotation.identity(3), np.zeros((2, 3)))
    # near θ = 2π, Jr⁻¹ is huge but finite and still inverts Jr
    phi = np.array([2 * np.pi - 1e-6, 0.0, 0.0])
    j = so3.right_jacobian_inv(phi)
    assert np.isfinite(j).all() and np.abs(j).max() > 1e5
    assert_close(j @ so3.right_jacobian(phi), np.eye(3), 1e-6)


# ---------------------------------------------------------------------------------------
# SE(3)
# ---------------------------------------------------------------------------------------


def test_se3_exp_log_match_scipy_exp_coords(rng):
    tau = tangents(rng, 40)
    t = se3.exp(tau)
    assert isinstance(t, posekit.RigidTransform) and t.shape == (43,)
    ref = scipy_se3_exp(tau)
    assert_close(t.as_matrix(), ref.as_matrix(), 1e-14)
    assert_close(se3.log(t), scipy_se3_log(ref), 1e-13)
    assert se3.exp(tau[:6].reshape(3, 2, 6)).shape == (3, 2)
    assert se3.log(se3.exp(tau[0])).shape == (6,)


def test_se3_hat_vee_adjoint_textbook(rng):
    tau = tangents(rng, 5)
    m = se3.hat(tau)
    assert m.shape == (8, 4, 4)
    for x, mi in zip(tau, m):
        expect = np.zeros((4, 4))
        expect[:3, :3] = skew(x[3:])
        expect[:3, 3] = x[:3]
        assert np.array_equal(mi, expect)
    assert np.array_equal(se3.vee(m), tau)
    # the matrix exponential of the twist is Exp (independent: a truncated series)
    x = tau[0] * 0.3
    a = se3.hat(x)
    series = np.eye(4)
    term = np.eye(4)
    for k in range(1, 30):
        term = term @ a / k
        series = series + term
    assert_close(se3.exp(x).as_matrix(), series, 1e-14)
    # Ad(T) = [[R, [t]× R], [0, R]] and T Exp(τ) T⁻¹ = Exp(Ad τ)
    q = rng.normal(size=(6, 4))
    tr = rng.normal(size=(6, 3))
    T = posekit.RigidTransform.from_components(tr, posekit.Rotation.from_quat(q))
    ad = se3.adjoint(T)
    assert ad.shape == (6, 6, 6)
    Rm = SR.from_quat(q).as_matrix()
    for i in range(6):
        expect = np.zeros((6, 6))
        expect[:3, :3] = Rm[i]
        expect[:3, 3:] = skew(tr[i]) @ Rm[i]
        expect[3:, 3:] = Rm[i]
        assert_close(ad[i], expect, 1e-15)
    S = SRT.from_components(tr, SR.from_quat(q))
    d = tangents(rng, 3)[:6] * 0.5
    lhs = (S * scipy_se3_exp(d) * S.inv()).as_matrix()
    rhs = scipy_se3_exp(np.einsum("nij,nj->ni", ad, d)).as_matrix()
    assert_close(lhs, rhs, 1e-13)


def test_se3_jacobians_match_finite_differences(rng):
    for tau in tangents(rng, 4):
        T0 = scipy_se3_exp(tau)
        jr = fd(lambda x: scipy_se3_log(T0.inv() * scipy_se3_exp(x)), tau)
        jl = fd(lambda x: scipy_se3_log(scipy_se3_exp(x) * T0.inv()), tau)
        jri = fd(lambda d: scipy_se3_log(T0 * scipy_se3_exp(d)), np.zeros(6))
        jli = fd(lambda d: scipy_se3_log(scipy_se3_exp(d) * T0), np.zeros(6))
        assert_close(se3.right_jacobian(tau), jr, 1e-7)
        assert_close(se3.left_jacobian(tau), jl, 1e-7)
        assert_close(se3.right_jacobian_inv(tau), jri, 1e-7)
        assert_close(se3.left_jacobian_inv(tau), jli, 1e-7)
    assert se3.right_jacobian(tangents(rng, 2).reshape(5, 1, 6)).shape == (5, 1, 6, 6)


def test_se3_rplus_rminus(rng):
    tau = tangents(rng, 5)
    d = tangents(rng, 5) * 0.3
    T = se3.exp(tau)
    p = se3.rplus(T, d)
    assert_close(p.as_matrix(), (scipy_se3_exp(tau) * scipy_se3_exp(d)).as_matrix(), 1e-13)
    m = se3.rminus(p, T)
    assert_close(m, d, 1e-12)
    # broadcasting a single transform against a batch of tangents
    assert se3.rplus(T[0], d).shape == (8,)
    assert se3.rminus(T, T[0]).shape == (8, 6)


def test_se3_errors():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 6\), got \(2, 3\)"):
        se3.exp(np.zeros((2, 3)))
    with pytest.raises(ValueError, match=r"non-finite.*\(at index 2\)"):
        se3.left_jacobian([[0.0] * 6, [0.0] * 6, [0.0, np.nan, 0, 0, 0, 0]])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 4, 4\)"):
        se3.vee(np.zeros((3, 3)))
    with pytest.raises(TypeError, match="RigidTransform"):
        se3.log(posekit.Rotation.identity())
