"""Rotation operations against SciPy 1.17: composition and application with broadcasting,
inverse, power, magnitude, approx_equal, mean, reduce, groups, align_vectors, Davenport
angles, indexing, iteration, pickling, repr, identity, random, concatenate."""

import copy
import pickle
import warnings

import numpy as np
import pytest
from conftest import assert_close, assert_same_rotation, pair
from scipy.spatial.transform import Rotation as S

from posekit import Rotation as P

BATCHES = [(), (1,), (5,), (2, 3)]


@pytest.mark.parametrize("a", BATCHES)
@pytest.mark.parametrize("b", BATCHES)
def test_mul_broadcasting(rng, a, b):
    sa, pa = pair(rng.normal(size=a + (4,)))
    sb, pb = pair(rng.normal(size=b + (4,)))
    try:
        expected = sa * sb
    except ValueError:
        with pytest.raises(ValueError, match="Cannot broadcast"):
            pa * pb
        return
    got = pa * pb
    assert got.shape == expected.shape and got.single == expected.single
    assert_close(got.as_quat(), expected.as_quat())  # same sign: the plain product


def test_mul_not_rotation():
    with pytest.raises(TypeError, match="unsupported operand"):
        P.identity() * 3
    with pytest.raises(TypeError):
        3 * P.identity()


def test_composition_stays_unit(rng):
    r = P.from_quat(rng.normal(size=4))
    acc = P.identity()
    for _ in range(10000):
        acc = acc * r
    assert abs(np.linalg.norm(acc.as_quat()) - 1) < 4e-16


@pytest.mark.parametrize("rb", BATCHES)
@pytest.mark.parametrize("vb", [(), (1,), (5,), (3,), (2, 1), (2, 3)])
@pytest.mark.parametrize("inverse", [False, True])
def test_apply_broadcasting(rng, rb, vb, inverse):
    s, p = pair(rng.normal(size=rb + (4,)))
    v = rng.normal(size=vb + (3,)) * 10
    try:
        expected = s.apply(v, inverse=inverse)
    except ValueError:
        with pytest.raises(ValueError, match="broadcast"):
            p.apply(v, inverse=inverse)
        return
    assert_close(p.apply(v, inverse=inverse), expected, rtol=2e-15)


def test_apply_errors():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\), got \(2,\)"):
        P.identity().apply([1, 2])
    with pytest.raises(ValueError, match="Cannot broadcast 5 rotations to 4 vectors"):
        P.identity(5).apply(np.ones((4, 3)))


@pytest.mark.parametrize("shape", BATCHES)
def test_inv_magnitude_pow(rng, shape):
    s, p = pair(rng.normal(size=shape + (4,)))
    assert_close(p.inv().as_quat(), s.inv().as_quat())
    assert p.inv().single == s.inv().single
    m = p.magnitude()
    assert type(m) is type(s.magnitude()) and np.shape(m) == np.shape(s.magnitude())
    assert_close(m, s.magnitude())
    for n in (0, 1, -1, 2, 0.5, -2.5, np.float64(3.0), np.array([0.25])):
        assert_same_rotation((p**n).as_quat(), (s**n).as_quat(), rtol=2e-15)
    with pytest.raises(NotImplementedError):
        pow(p, 2, 3)


def test_magnitude_scalar_type():
    m = P.from_rotvec([0, 0, 0.5]).magnitude()
    assert isinstance(m, np.float64) and m == 0.5


@pytest.mark.parametrize("a", BATCHES)
@pytest.mark.parametrize("b", BATCHES)
def test_approx_equal(rng, a, b):
    sa, pa = pair(rng.normal(size=a + (4,)))
    sb = S.from_quat(sa.as_quat() * -1 if a == b else rng.normal(size=b + (4,)))
    pb = P.from_quat(sb.as_quat())
    try:
        expected = sa.approx_equal(sb)
    except ValueError:
        with pytest.raises(ValueError):
            pa.approx_equal(pb)
        return
    got = pa.approx_equal(pb)
    assert got.dtype == bool and got.shape == expected.shape
    assert (got == expected).all()
    near = P.from_rotvec([0, 0, 1e-3])
    assert pa.approx_equal(pa * near, atol=2e-3).all()
    assert not pa.approx_equal(pa * near, atol=0.05, degrees=True).any()
    with pytest.warns(UserWarning, match="atol must be set"):
        pa.approx_equal(pb, degrees=True)


def test_mean(rng):
    s, p = pair(rng.normal(size=(20, 4)))
    assert_same_rotation(p.mean().as_quat(), s.mean().as_quat(), rtol=1e-15)
    assert p.mean().single
    w = rng.uniform(0, 2, size=20)
    assert_same_rotation(p.mean(w).as_quat(), s.mean(w).as_quat(), rtol=1e-15)
    s1, p1 = pair(rng.normal(size=4))
    assert_same_rotation(p1.mean().as_quat(), s1.as_quat())
    s3, p3 = pair(rng.normal(size=(4, 3, 5, 4)))
    w3 = rng.uniform(0.1, 1, size=(4, 3, 5))
    for axis in (None, 0, 1, -1, (0, 2), (1, 2, 0)):
        a, b = p3.mean(axis=axis), s3.mean(axis=axis)
        assert a.shape == b.shape
        assert_same_rotation(a.as_quat(), b.as_quat(), rtol=2e-15)
        assert_same_rotation(p3.mean(w3, axis=axis).as_quat(), s3.mean(w3, axis=axis).as_quat(), rtol=2e-15)


def test_mean_errors():
    with pytest.raises(ValueError, match="non-negative"):
        P.identity(3).mean([1, -1, 1])
    with pytest.raises(ValueError, match="3 values and 5 rotations"):
        P.identity(5).mean([1, 1, 1])
    with pytest.raises(ValueError, match="empty rotation set"):
        P.identity(0).mean()
    with pytest.raises(ValueError, match="out of bounds"):
        P.identity(3).mean(axis=1)
    # SciPy bugs, done right: two rotations 180° apart have no unique mean (SciPy returns
    # the identity), and all-zero weights weight nothing (SciPy returns the identity).
    half = P.concatenate([P.identity(), P.from_rotvec([np.pi, 0, 0])])
    with pytest.raises(ValueError, match="not unique"):
        half.mean()
    with pytest.raises(ValueError, match="zero"):
        P.identity(3).mean(np.zeros(3))


@pytest.mark.parametrize("group", ["I", "O", "T", "C1", "C4", "D1", "D3", "D6"])
@pytest.mark.parametrize("axis", ["X", "y", "Z"])
def test_create_group(group, axis):
    a, b = P.create_group(group, axis), S.create_group(group, axis)
    assert isinstance(a, P) and a.shape == b.shape
    assert_same_rotation(a.as_quat(), b.as_quat(), rtol=2e-15)


def test_create_group_errors():
    for bad, msg in [("X", "must be one of"), ("C0", "positive"), (3, "string")]:
        with pytest.raises(ValueError, match=msg):
            P.create_group(bad)
    with pytest.raises(ValueError, match="axis"):
        P.create_group("O", "w")


def test_reduce(rng):
    s, p = pair(rng.normal(size=(30, 4)))
    g = P.create_group("O")
    gs = S.create_group("O")
    for kw in ({}, {"left": 1}, {"right": 1}, {"left": 1, "right": 1}):
        pk = {k: g for k in kw}
        sk = {k: gs for k in kw}
        a, b = p.reduce(**pk), s.reduce(**sk)
        assert a.shape == b.shape
        # ties between group elements may be broken differently; the reduced angle is unique
        assert_close(a.magnitude(), b.magnitude(), rtol=2e-15)
    r, li, ri = p.reduce(g, return_indices=True)
    assert ri is None and li.shape == (30,)
    assert_same_rotation((g[li] * p).as_quat(), r.as_quat(), rtol=2e-15)
    s1 = P.from_quat(rng.normal(size=4))
    assert s1.reduce(g).single


def test_align_vectors(rng):
    a = rng.normal(size=(10, 3))
    b = S.random(rng=3).apply(a) + 1e-3 * rng.normal(size=(10, 3))
    w = rng.uniform(0.5, 2, size=10)
    for weights in (None, w):
        rp, ep, sp = P.align_vectors(a, b, weights, return_sensitivity=True)
        rs, es, ss = S.align_vectors(a, b, weights, return_sensitivity=True)
        assert rp.single and isinstance(ep, np.float64) and sp.shape == (3, 3)
        assert_same_rotation(rp.as_quat(), rs.as_quat(), rtol=1e-13)
        # posekit's rssd is computed from the residuals (SciPy's formula cancels): check it
        # against the residuals of its own rotation
        ww = np.ones(10) if weights is None else weights
        res = np.sqrt(np.sum(ww[:, None] * (a - rp.apply(b)) ** 2))
        assert abs(ep - res) <= 1e-15 * max(res, 1)
        assert abs(ep - es) < 1e-10
        assert_close(sp, ss, rtol=1e-11)
    # one pair, primary (infinite weight) pair
    r, e = P.align_vectors([1, 0, 0], [0, 1, 0])
    assert_close(r.apply([0, 1, 0]), [1, 0, 0])
    rp, _ = P.align_vectors(a[:3], b[:3], [np.inf, 1, 1])
    rs, _ = S.align_vectors(a[:3], b[:3], [np.inf, 1, 1])
    assert_same_rotation(rp.as_quat(), rs.as_quat(), rtol=1e-12)


@pytest.mark.parametrize("args, kw, msg", [
    (([[1, 0, 0]], [[0, 1, 0], [1, 0, 0]]), {}, "same shapes"),
    (([[1, 0, 0, 0]], [[0, 1, 0, 0]]), {}, r"`a` to have shape \(3,\) or \(N, 3\)"),
    ((np.ones((2, 2, 3)), np.ones((2, 2, 3))), {}, r"shape \(3,\) or \(N, 3\)"),
    (([[1, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 0, 0]]), {"weights": [1]}, "1 values and 2 vectors"),
    (([[1, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 0, 0]]), {"weights": [1, -1]}, "negative"),
    (([[1, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 0, 0]]), {"weights": [np.inf, np.inf]}, "one infinite"),
    (([[1, 0, 0], [0, 1, 0]], [[0, 1, 0], [1, 0, 0]]), {"weights": [[1, 1]]}, "1 dimensional"),
    (([[1, 0, 0]], [[0, 1, 0]]), {"return_sensitivity": True}, "sensitivity"),
    (([0, 0, 0], [0, 1, 0]), {}, "zero length primary"),
    # SciPy warns and returns one of infinitely many rotations (so does posekit); strict=True
    # refuses
    (([[1, 0, 0], [2, 0, 0]], [[0, 1, 0], [0, 2, 0]]), {"strict": True}, "not uniquely defined"),
])
def test_align_vectors_errors(args, kw, msg):
    with pytest.raises(ValueError, match=msg):
        P.align_vectors(*args, **kw)


@pytest.mark.parametrize("order", ["e", "extrinsic", "i", "intrinsic"])
def test_davenport(rng, order):
    ax = S.random(rng=5).as_matrix()  # three orthonormal axes (rows)
    for axes in (ax, ax[[0, 1, 0]], ax[[2, 0, 2]]):
        angles = rng.uniform(-np.pi, np.pi, size=(50, 3))
        angles[:, 1] /= 2
        assert_same_rotation(P.from_davenport(axes, order, angles).as_quat(),
                             S.from_davenport(axes, order, angles).as_quat(), rtol=2e-15)
        s, p = pair(rng.normal(size=(50, 4)))
        a, b = p.as_davenport(axes, order), s.as_davenport(axes, order)
        d = np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)
        assert d.max() < 1e-13
        assert_same_rotation(P.from_davenport(axes, order, a).as_quat(), p.as_quat(), rtol=4e-15)
    for k in (1, 2):
        angles = rng.uniform(-1, 1, size=(4, k))
        assert_same_rotation(P.from_davenport(ax[:k], order, angles, degrees=True).as_quat(),
                             S.from_davenport(ax[:k], order, angles, degrees=True).as_quat())
    assert P.from_davenport(ax[0], order, 0.5).single


@pytest.mark.parametrize("order", ["e", "intrinsic"])
def test_davenport_per_rotation_axes(rng, order):
    # SciPy 1.17: axes (..., k, 3), one set per rotation, broadcast against angles (..., k)
    sets = S.random(6, rng=7).as_matrix()  # six sets of three orthonormal axes
    for k in (1, 2, 3):
        axes = sets[:, :k]
        for angles in (rng.uniform(-1, 1, size=(6, k)), rng.uniform(-1, 1, size=k),
                       rng.uniform(-1, 1, size=(4, 6, k)), rng.uniform(-1, 1, size=(1, k))):
            pk, sp = P.from_davenport(axes, order, angles), S.from_davenport(axes, order, angles)
            assert pk.as_quat().shape == sp.as_quat().shape
            assert_same_rotation(pk.as_quat(), sp.as_quat(), rtol=2e-15)
    assert_same_rotation(P.from_davenport(sets[:2].reshape(2, 1, 3, 3), order, [10, 20, 30],
                                          degrees=True).as_quat(),
                         S.from_davenport(sets[:2].reshape(2, 1, 3, 3), order, [10, 20, 30],
                                          degrees=True).as_quat(), rtol=2e-15)
    bad = sets.copy()
    bad[3, 1] = bad[3, 0]
    with pytest.raises(ValueError, match="orthogonal"):
        P.from_davenport(bad, order, np.ones((6, 3)))
    with pytest.raises(ValueError, match="match number of axes"):
        P.from_davenport(sets, order, np.ones((3, 3)))
    with pytest.raises(ValueError, match="match number of axes"):
        P.from_davenport(sets, order, np.ones((6, 2)))


def test_davenport_errors():
    with pytest.raises(ValueError, match="orthogonal"):
        P.from_davenport([[1, 0, 0], [1, 1, 0]], "e", [0.5, 0.1])
    with pytest.raises(ValueError, match="order should be"):
        P.from_davenport([[1, 0, 0], [0, 1, 0]], "x", [0.5, 0.1])
    with pytest.raises(ValueError, match="up to 3 axes"):
        P.from_davenport(np.eye(3)[[0, 1, 2, 0]], "e", [0.5, 0.1, 0, 0])
    with pytest.raises(ValueError, match="match number of axes"):
        P.from_davenport([1, 0, 0], "e", [0.5, 0.3])
    with pytest.raises(ValueError, match="Expected 3 axes"):
        P.identity().as_davenport(np.eye(3)[:2], "e")


def test_indexing(rng):
    s, p = pair(rng.normal(size=(6, 4)))
    for ix in (0, -1, 5, slice(1, 4), slice(None, None, -2), [0, 2], np.array([1, 1, 3]),
               np.array([True, False] * 3), None, np.int64(2), slice(0, 0)):
        a, b = p[ix], s[ix]
        assert a.shape == b.shape and a.single == b.single, ix
        assert_close(a.as_quat(), b.as_quat())
    with pytest.raises(IndexError):
        p[6]
    with pytest.raises(TypeError, match="not subscriptable"):
        p[0][0]
    s3, p3 = pair(rng.normal(size=(2, 3, 4)))
    assert_close(p3[1].as_quat(), s3[1].as_quat())
    assert_close(p3[-1, ::2].as_quat(), s3.as_quat()[-1, ::2])
    # numpy semantics on the batch axes (SciPy reads r[0, 1] as r[[0, 1]] and refuses
    # r[:, 1] and r[..., 1]): posekit gives the rotation at (0, 1) and the column
    assert p3[0, 1].single and p3[:, 1].shape == (2,) and p3[..., 1].shape == (2,)
    assert_close(p3[0, 1].as_quat(), s3.as_quat()[0, 1])


def test_setitem(rng):
    s, p = pair(rng.normal(size=(6, 4)))
    v_s, v_p = pair(rng.normal(size=(2, 4)))
    s[1:3] = v_s
    p[1:3] = v_p
    s[5] = v_s[0]
    p[5] = v_p[0]
    s[np.array([True, False, False, False, True, False])] = v_s[1]
    p[np.array([True, False, False, False, True, False])] = v_p[1]
    assert_close(p.as_quat(), s.as_quat())
    p[::-1] = p  # the value is read before anything is written
    s[::-1] = S.from_quat(s.as_quat())
    assert_close(p.as_quat(), s.as_quat())
    with pytest.raises(TypeError, match="Rotation object"):
        p[0] = 1
    with pytest.raises(TypeError, match="not subscriptable"):
        p[0][0] = p[0]


def test_len_iter_bool(rng):
    s, p = pair(rng.normal(size=(4, 4)))
    assert len(p) == 4 and bool(P.identity(0)) and bool(P.identity())
    assert [r.single for r in p] == [True] * 4
    assert_close(np.stack([r.as_quat() for r in p]), s.as_quat())
    with pytest.raises(TypeError, match="no len"):
        len(P.identity())
    with pytest.raises(TypeError, match="not iterable"):
        iter(P.identity())


@pytest.mark.parametrize("shape", BATCHES)
def test_pickle_copy(rng, shape):
    p = P.from_quat(rng.normal(size=shape + (4,)))
    for q in (pickle.loads(pickle.dumps(p)), copy.copy(p), copy.deepcopy(p)):
        assert q.shape == p.shape and q.single == p.single
        assert np.array_equal(q.as_quat(), p.as_quat())


@pytest.mark.parametrize("shape", BATCHES)
def test_repr(rng, shape):
    q = S.random(shape=shape, rng=3).as_quat() if shape else S.random(rng=3).as_quat()
    # the matrices agree to an ulp or two; print them rounded as repr does
    assert repr(P.from_quat(q)) == repr(S.from_quat(q))


def test_identity():
    assert P.identity().single
    for num, shape, exp in [(None, None, ()), (3, None, (3,)), (0, None, (0,)), (None, 2, (2,)), (None, (2, 3), (2, 3))]:
        p, s = P.identity(num, shape=shape), S.identity(num, shape=shape)
        assert p.shape == s.shape == exp
        assert_close(p.as_quat(), s.as_quat())
    with pytest.raises(ValueError, match="Only one of"):
        P.identity(2, shape=3)


def test_random_matches_scipy_seeds():
    # the same numpy draws as SciPy: equal up to the rounding of the normalisation
    assert_close(P.random(rng=42).as_quat(), S.random(rng=42).as_quat(), rtol=4e-16)
    assert_close(P.random(5, rng=42).as_quat(), S.random(5, rng=42).as_quat(), rtol=4e-16)
    assert_close(P.random(5, 7).as_quat(), S.random(5, 7).as_quat(), rtol=4e-16)  # legacy positional seed
    assert_close(P.random(shape=(2, 3), rng=1).as_quat(), S.random(shape=(2, 3), rng=1).as_quat(), rtol=4e-16)
    g1, g2 = np.random.default_rng(9), np.random.default_rng(9)
    assert_close(P.random(3, rng=g1).as_quat(), S.random(3, rng=g2).as_quat(), rtol=4e-16)
    assert P.random().single and P.random(4).shape == (4,)
    with pytest.raises(ValueError, match="Only one of"):
        P.random(2, shape=3)


def test_concatenate(rng):
    s1, p1 = pair(rng.normal(size=4))
    s5, p5 = pair(rng.normal(size=(5, 4)))
    for ps, ss in [([p1, p5], [s1, s5]), ([p1, p1], [s1, s1]), (p5, s5), (p1, s1)]:
        a, b = P.concatenate(ps), S.concatenate(ss)
        assert a.shape == b.shape
        assert_close(a.as_quat(), b.as_quat())
    with pytest.raises(TypeError, match="Rotation objects only"):
        P.concatenate([p1, 1])


def test_large_batches_use_the_parallel_path(rng):
    # above the rayon threshold the result is the same as item by item
    q = rng.normal(size=(50_000, 4))
    p = P.from_quat(q)
    small = np.concatenate([P.from_quat(q[i:i + 100]).as_euler("xyz") for i in range(0, 50_000, 100)])
    assert np.array_equal(p.as_euler("xyz"), small)
    with pytest.raises(ValueError, match="zero norm.*index 43210"):
        q[43210] = 0
        P.from_quat(q)
