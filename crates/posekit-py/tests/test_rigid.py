"""RigidTransform against SciPy 1.17."""

import pickle

import numpy as np
import pytest
from conftest import assert_close, assert_same_rotation
from scipy.spatial.transform import RigidTransform as ST
from scipy.spatial.transform import Rotation as SR

from posekit import RigidTransform as PT
from posekit import Rotation as PR

BATCHES = [(), (1,), (5,), (2, 3)]


def pair(rng, shape):
    q = rng.normal(size=shape + (4,))
    t = rng.normal(size=shape + (3,)) * 3
    return (ST.from_components(t, SR.from_quat(q)), PT.from_components(t, PR.from_quat(q)))


@pytest.mark.parametrize("shape", BATCHES)
def test_constructors_and_representations(rng, shape):
    s, p = pair(rng, shape)
    assert p.shape == s.shape and p.single == s.single
    m = s.as_matrix()
    assert_close(p.as_matrix(), m)
    assert_close(PT.from_matrix(m).as_matrix(), m)
    assert_close(PT(m).as_matrix(), m)
    assert_close(p.translation, s.translation)
    assert_same_rotation(p.rotation.as_quat(), s.rotation.as_quat())
    t, r = p.as_components()
    assert_close(t, s.translation)
    e = s.as_exp_coords()
    assert_close(p.as_exp_coords(), e, rtol=1e-14)
    assert_close(PT.from_exp_coords(e).as_matrix(), ST.from_exp_coords(e).as_matrix(), rtol=1e-14)
    for sf in (False, True):
        d = s.as_dual_quat(scalar_first=sf)
        dp = p.as_dual_quat(scalar_first=sf)
        # the real part's sign: posekit keeps the quaternion, SciPy re-derives it from the
        # matrix; compare up to the common sign of both parts
        sign = np.sign(np.sum(d[..., :4] * dp[..., :4], axis=-1, keepdims=True))
        assert_close(dp * sign, d, rtol=2e-15)
        assert_close(PT.from_dual_quat(d, scalar_first=sf).as_matrix(),
                     ST.from_dual_quat(d, scalar_first=sf).as_matrix(), rtol=2e-15)
    assert_close(PT.from_rotation(PR.from_quat(r.as_quat())).as_matrix(),
                 ST.from_rotation(SR.from_quat(r.as_quat())).as_matrix())
    tr = rng.normal(size=shape + (3,))
    assert_close(PT.from_translation(tr).as_matrix(), ST.from_translation(tr).as_matrix())


def test_exp_coords_small_angles(rng):
    # SciPy's closed forms lose ~ε/θ below its series switch; posekit's stay at rounding.
    # The right answer for a pure translation plus a tiny rotation: exp∘log is the identity.
    e = np.concatenate([rng.normal(size=(20, 3)) * 1e-6, rng.normal(size=(20, 3))], axis=1)
    assert_close(PT.from_exp_coords(e).as_exp_coords(), e, rtol=2e-15)
    assert_close(PT.from_exp_coords(e).as_matrix(), ST.from_exp_coords(e).as_matrix(), rtol=1e-12)


@pytest.mark.parametrize("a", BATCHES)
@pytest.mark.parametrize("b", BATCHES)
def test_mul(rng, a, b):
    sa, pa = pair(rng, a)
    sb, pb = pair(rng, b)
    try:
        expected = sa * sb
    except ValueError:
        with pytest.raises(ValueError, match="broadcast"):
            pa * pb
        return
    got = pa * pb
    assert got.shape == expected.shape and got.single == expected.single
    assert_close(got.as_matrix(), expected.as_matrix(), rtol=2e-15)


@pytest.mark.parametrize("shape", BATCHES)
@pytest.mark.parametrize("vb", [(), (1,), (5,), (2, 3)])
@pytest.mark.parametrize("inverse", [False, True])
def test_apply(rng, shape, vb, inverse):
    s, p = pair(rng, shape)
    v = rng.normal(size=vb + (3,))
    try:
        expected = s.apply(v, inverse=inverse)
    except ValueError:
        with pytest.raises(ValueError):
            p.apply(v, inverse=inverse)
        return
    assert_close(p.apply(v, inverse=inverse), expected, rtol=4e-15)


@pytest.mark.parametrize("shape", BATCHES)
def test_inv_pow(rng, shape):
    s, p = pair(rng, shape)
    assert_close(p.inv().as_matrix(), s.inv().as_matrix(), rtol=2e-15)
    for n in (0, 1, -1, 2, 0.5):
        assert_close((p**n).as_matrix(), (s**n).as_matrix(), rtol=1e-13)


def test_identity_concatenate_indexing(rng):
    for num, shape in [(None, None), (3, None), (None, (2, 3))]:
        a, b = PT.identity(num, shape=shape), ST.identity(num, shape=shape)
        assert a.shape == b.shape
        assert_close(a.as_matrix(), b.as_matrix())
    s, p = pair(rng, (6,))
    s1, p1 = pair(rng, ())
    assert_close(PT.concatenate([p1, p]).as_matrix(), ST.concatenate([s1, s]).as_matrix())
    for ix in (0, -2, slice(1, 4), [0, 3], np.array([True, False] * 3)):
        assert_close(p[ix].as_matrix(), s[ix].as_matrix())
        assert p[ix].single == s[ix].single
    p[1:3] = p1
    s[1:3] = s1
    assert_close(p.as_matrix(), s.as_matrix())
    assert len(p) == 6 and [x.single for x in p] == [True] * 6
    with pytest.raises(TypeError, match="no len"):
        len(p1)
    with pytest.raises(TypeError, match="not subscriptable"):
        p1[0]
    q = pickle.loads(pickle.dumps(p))
    assert np.array_equal(q.as_matrix(), p.as_matrix())
    assert repr(PT.identity()) == repr(ST.identity())


@pytest.mark.parametrize("f, arg, exc, msg", [
    ("from_matrix", np.eye(3), ValueError, r"\(\.\.\., 4, 4\), got \(3, 3\)"),
    ("from_matrix", np.eye(4) * 2, ValueError, "last row"),
    ("from_matrix", np.diag([-1.0, 1, 1, 1]), ValueError, "determinant"),
    ("from_translation", [1, 2], ValueError, r"\(\.\.\., 3\), got \(2,\)"),
    ("from_exp_coords", [1, 2], ValueError, r"\(\.\.\., 6\), got \(2,\)"),
    ("from_dual_quat", [1, 2], ValueError, r"got \(2,\)"),
    ("from_rotation", 1, TypeError, "`Rotation` instance"),
])
def test_errors(f, arg, exc, msg):
    with pytest.raises(exc, match=msg):
        getattr(PT, f)(arg)
    with pytest.raises(TypeError):
        PT.identity() * 1


def test_mean(rng):
    s, p = pair(rng, (4, 3))
    w = rng.uniform(0.1, 1, size=(4, 3))
    for axis in (None, 0, 1, (0, 1)):
        for weights in (None, w):
            a, b = p.mean(weights, axis=axis), s.mean(weights, axis=axis)
            assert a.shape == b.shape and a.single == b.single
            assert_close(a.as_matrix(), b.as_matrix(), rtol=2e-15)
    with pytest.raises(ValueError, match="non-negative"):
        p.mean(-w)
