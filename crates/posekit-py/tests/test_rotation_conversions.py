"""Every constructor and representation of Rotation against SciPy 1.17, single and
batched (N-D), and the error cases."""

import warnings

import numpy as np
import pytest
from conftest import assert_close, assert_same_rotation, pair
from scipy.spatial.transform import Rotation as S

from posekit import Rotation as P

SHAPES = [(), (1,), (7,), (3, 5), (2, 1, 4)]
SEQS = ["xyz", "zyx", "xzy", "yxz", "yzx", "zxy", "XYZ", "ZYX", "XZY", "YXZ", "YZX", "ZXY",
        "xyx", "xzx", "yxy", "yzy", "zxz", "zyz", "XYX", "XZX", "YXY", "YZY", "ZXZ", "ZYZ"]


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("scalar_first", [False, True])
def test_from_quat_as_quat(rng, shape, scalar_first):
    q = rng.normal(size=shape + (4,))
    s = S.from_quat(q, scalar_first=scalar_first)
    p = P.from_quat(q, scalar_first=scalar_first)
    assert p.single == s.single and p.shape == s.shape
    for canonical in (False, True):
        for sf in (False, True):
            a = p.as_quat(canonical=canonical, scalar_first=sf)
            b = s.as_quat(canonical=canonical, scalar_first=sf)
            assert a.dtype == np.float64 and a.shape == b.shape
            assert_close(a, b)  # same sign: both keep the input's sign


def test_from_quat_accepts_lists_ints_float32_and_strided(rng):
    assert_close(P.from_quat([0, 0, 1, 1]).as_quat(), S.from_quat([0, 0, 1, 1]).as_quat())
    q = rng.normal(size=(6, 4))
    assert_close(P.from_quat(q.astype(np.float32)).as_quat(), S.from_quat(q.astype(np.float32)).as_quat())
    assert_close(P.from_quat(q[::2]).as_quat(), S.from_quat(q[::2]).as_quat())
    assert_close(P.from_quat(np.asfortranarray(q)).as_quat(), S.from_quat(q).as_quat())


def test_from_quat_any_magnitude(rng):
    # SciPy squares the components: 1e-200 underflows to a "zero norm" error and 1e200
    # overflows to NaN. posekit rescales exactly: the right answer is q/|q| itself.
    q = rng.normal(size=(5, 4))
    ref = P.from_quat(q).as_quat()
    for k in (1e-200, 1e200, 1e-300, 2.0**-1000):
        assert_close(P.from_quat(q * k).as_quat(), ref, rtol=2 * 2.2e-16)


def test_constructor_normalize_flag():
    assert_close(P([0, 0, 0, 2.0], normalize=False).as_quat(), S([0, 0, 0, 2.0], normalize=False).as_quat())
    assert_close(P([2.0, 0, 0, 0], scalar_first=True).as_quat(), [0, 0, 0, 1.0])


@pytest.mark.parametrize(
    "bad, exc, msg",
    [
        ([0, 0, 0, 0], ValueError, "zero norm"),
        ([[0, 0, 0, 1], [0, 0, 0, 0]], ValueError, "zero norm"),
        ([1, 2, 3], ValueError, r"shape \(\.\.\., 4\), got \(3,\)"),
        (np.zeros((2, 3)), ValueError, r"got \(2, 3\)"),
        ([np.nan, 0, 0, 1], ValueError, "non-finite"),
        ([np.inf, 0, 0, 1], ValueError, "non-finite"),
        ("abcd", ValueError, "could not convert"),
        (5.0, ValueError, r"got \(\)"),
    ],
)
def test_from_quat_errors(bad, exc, msg):
    with pytest.raises(exc, match=msg):
        P.from_quat(bad)
    # SciPy accepts NaN/inf (NaN out) or calls them zero norm, and raises IndexError for a
    # scalar; everywhere else it raises the same exception type.
    if msg != "non-finite" and np.ndim(bad) > 0:
        with pytest.raises(exc):
            S.from_quat(bad)


@pytest.mark.parametrize("shape", SHAPES)
def test_as_matrix_from_matrix(rng, shape):
    s, p = pair(rng.normal(size=shape + (4,)))
    m = s.as_matrix()
    assert_close(p.as_matrix(), m)
    assert_same_rotation(P.from_matrix(m).as_quat(), S.from_matrix(m).as_quat())
    assert_same_rotation(P.from_matrix(m, assume_valid=True).as_quat(), S.from_matrix(m, assume_valid=True).as_quat())
    assert P.from_matrix(m).shape == S.from_matrix(m).shape


def test_from_matrix_special_matrices():
    for m in [np.eye(3), np.diag([1.0, -1, -1]), np.diag([-1.0, 1, -1]), np.diag([-1.0, -1, 1]),
              [[0, -1, 0], [1, 0, 0], [0, 0, 1.0]]]:
        assert_same_rotation(P.from_matrix(m).as_quat(), S.from_matrix(m).as_quat())


def test_from_matrix_projects_noisy_matrices(rng):
    # SciPy projects with an SVD (U Vᵀ, rounded); posekit computes the exact nearest
    # rotation. The right answer R makes Rᵀ M symmetric (M = R S, the polar decomposition):
    # check that to rounding, and agreement with SciPy to its own accuracy (~1e-13 here).
    m = S.random(50, rng=1).as_matrix() + 1e-3 * rng.normal(size=(50, 3, 3))
    p = P.from_matrix(m)
    r = p.as_matrix()
    sym = np.swapaxes(r, -1, -2) @ m
    assert np.max(np.abs(sym - np.swapaxes(sym, -1, -2))) < 8 * 2.2e-16
    assert_same_rotation(p.as_quat(), S.from_matrix(m).as_quat(), rtol=1e-12)
    # scaled rotations project to the rotation (SciPy too)
    assert_close(P.from_matrix(2 * np.eye(3)).as_matrix(), np.eye(3))


@pytest.mark.parametrize(
    "bad, msg",
    [
        (-np.eye(3), "Non-positive determinant"),
        (np.zeros((3, 3)), "Non-positive determinant"),
        (np.diag([1.0, 1, -1]), "Non-positive determinant"),
        (np.eye(4), r"shape \(3, 3\) or \(N, 3, 3\), got \(4, 4\)"),
        (np.eye(3)[0], r"got \(3,\)"),
        (np.full((3, 3), np.nan), "non-finite"),
    ],
)
def test_from_matrix_errors(bad, msg):
    with pytest.raises(ValueError, match=msg):
        P.from_matrix(bad)


@pytest.mark.parametrize("shape", SHAPES)
@pytest.mark.parametrize("degrees", [False, True])
def test_rotvec(rng, shape, degrees):
    v = rng.normal(size=shape + (3,)) * (60 if degrees else 1)
    assert_same_rotation(P.from_rotvec(v, degrees).as_quat(), S.from_rotvec(v, degrees).as_quat())
    s, p = pair(rng.normal(size=shape + (4,)))
    assert_close(p.as_rotvec(degrees=degrees), s.as_rotvec(degrees=degrees))


def test_rotvec_small_and_half_turn():
    v = np.array([[1e-12, 0, 0], [0, 1e-300, 0], [0, 0, 0], [np.pi, 0, 0], [0, 0, -np.pi]])
    assert_same_rotation(P.from_rotvec(v).as_quat(), S.from_rotvec(v).as_quat())
    assert_close(P.from_rotvec(v[:3]).as_rotvec(), v[:3])
    # at exactly π the axis is canonical (first non-zero component positive), as SciPy
    assert_close(P.from_rotvec(v[3:]).as_rotvec(), S.from_rotvec(v[3:]).as_rotvec())


@pytest.mark.parametrize("shape", SHAPES)
def test_mrp(rng, shape):
    m = rng.normal(size=shape + (3,))
    assert_same_rotation(P.from_mrp(m).as_quat(), S.from_mrp(m).as_quat())
    s, p = pair(rng.normal(size=shape + (4,)))
    assert_close(p.as_mrp(), s.as_mrp())


@pytest.mark.parametrize("f, arg, msg", [
    ("from_rotvec", [1, 2], r"shape \(3,\) or \(N, 3\), got \(2,\)"),
    ("from_mrp", [1, 2], r"shape \(3,\) or \(N, 3\), got \(2,\)"),
    ("from_rotvec", [np.nan, 0, 0], "non-finite"),
    ("from_mrp", [np.inf, 0, 0], "non-finite"),
])
def test_vector_constructor_errors(f, arg, msg):
    with pytest.raises(ValueError, match=msg):
        getattr(P, f)(arg)


@pytest.mark.parametrize("seq", SEQS)
def test_euler_all_sequences(rng, seq):
    angles = rng.uniform(-np.pi, np.pi, size=(200, 3))
    angles[:, 1] /= 2
    assert_same_rotation(P.from_euler(seq, angles).as_quat(), S.from_euler(seq, angles).as_quat(), rtol=2e-15)
    s, p = pair(rng.normal(size=(200, 4)))
    a, b = p.as_euler(seq), s.as_euler(seq)
    # ranges: posekit (−π, π], SciPy [−π, π): compare modulo 2π
    d = np.abs((a - b + np.pi) % (2 * np.pi) - np.pi)
    assert d.max() <= 4e-15, d.max()
    assert_close(p.as_euler(seq, degrees=True), np.rad2deg(a), rtol=1e-15)


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "YXY"])
def test_from_euler_batch_kernel(rng, seq):
    # Over the rayon threshold (the batch kernel in parallel chunks), large angles, degrees.
    angles = rng.uniform(-1, 1, size=(20000, 3)) * 10.0 ** rng.integers(-8, 4, size=(20000, 1))
    assert_same_rotation(P.from_euler(seq, angles).as_quat(), S.from_euler(seq, angles).as_quat(),
                         rtol=2e-15)
    deg = angles * 180
    assert_same_rotation(P.from_euler(seq, deg, degrees=True).as_quat(),
                         S.from_euler(seq, deg, degrees=True).as_quat(), rtol=2e-15)
    angles[15000, 1] = np.nan
    angles[17000, 2] = np.inf
    with pytest.raises(ValueError, match=r"non-finite.*\(at index 15000\)"):
        P.from_euler(seq, angles)


@pytest.mark.parametrize("shape", SHAPES)
def test_euler_shapes(rng, shape):
    angles = rng.uniform(-1, 1, size=shape + (3,))
    p, s = P.from_euler("zxz", angles), S.from_euler("zxz", angles)
    assert p.shape == s.shape and p.single == s.single
    assert p.as_euler("zxz").shape == s.as_euler("zxz").shape


@pytest.mark.parametrize("seq, angles", [
    ("x", 0.3), ("x", [0.3]), ("Y", [[0.3], [0.4]]), ("xy", [0.3, 0.4]), ("ZX", [[0.3, 0.4]]),
    ("z", np.linspace(0, 1, 5)[:, None]),
])
def test_euler_fewer_axes(seq, angles):
    p, s = P.from_euler(seq, angles), S.from_euler(seq, angles)
    assert p.shape == s.shape
    assert_same_rotation(p.as_quat(), s.as_quat())
    assert_same_rotation(P.from_euler(seq, angles, degrees=True).as_quat(),
                         S.from_euler(seq, angles, degrees=True).as_quat())


@pytest.mark.parametrize("seq, angles, msg", [
    ("x", [0.3, 0.4], "match number of sequence axes"),
    ("xyz", [0.3, 0.4], "match number of sequence axes"),
    ("xyz", 0.3, "match number of sequence axes"),
    ("xyzx", [1, 2, 3, 4], "upto 3 characters"),
    ("", [], "upto 3 characters"),
    ("xXz", [1, 2, 3], r"from \['x', 'y', 'z'\]"),
    ("abc", [1, 2, 3], r"from \['x', 'y', 'z'\]"),
    ("xxz", [1, 2, 3], "consecutive axes to be different"),
    ("xyz", [np.nan, 0, 0], "non-finite"),
])
def test_from_euler_errors(seq, angles, msg):
    with pytest.raises(ValueError, match=msg):
        P.from_euler(seq, angles)


@pytest.mark.parametrize("seq, msg", [("xy", "Expected 3 axes"), ("xyzz", "Expected 3 axes"),
                                      ("xYz", "from"), ("xxy", "different")])
def test_as_euler_errors(seq, msg):
    with pytest.raises(ValueError, match=msg):
        P.identity().as_euler(seq)


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "XYX"])
def test_gimbal_lock_warning_and_band(seq):
    proper = seq[0].lower() == seq[2].lower()
    middle = 0.0 if proper else np.pi / 2
    # exactly at gimbal lock: both warn, third angle zero, same rotation back
    r = P.from_euler(seq, [0.4, middle, 0.0])
    with pytest.warns(UserWarning, match="Gimbal lock detected"):
        a = r.as_euler(seq)
    assert a[2] == 0.0
    assert_same_rotation(P.from_euler(seq, a).as_quat(), r.as_quat())
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r.as_euler(seq, suppress_warnings=True)
    # 1e-9 off the lock: SciPy's 1e-7 band calls it locked and returns angles off by
    # ~1e-9 rad; posekit is not locked (no warning) and its angles rebuild the rotation to
    # rounding — the mathematically right answer, checked through from_euler.
    r = P.from_euler(seq, [0.4, middle + 1e-9, 0.3])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        a = r.as_euler(seq)
    assert_same_rotation(P.from_euler(seq, a).as_quat(), r.as_quat(), rtol=2e-15)
    with pytest.warns(UserWarning):
        b = S.from_quat(r.as_quat()).as_euler(seq)
    scipy_error = (P.from_euler(seq, b).inv() * r).magnitude()
    posekit_error = (P.from_euler(seq, a).inv() * r).magnitude()
    assert scipy_error > 1e-11 and posekit_error < 1e-15


def test_single_vs_stacked():
    assert P.from_quat([0, 0, 0, 1]).single
    assert not P.from_quat([[0, 0, 0, 1]]).single
    assert P.from_quat([[0, 0, 0, 1]]).as_quat().shape == (1, 4)
    assert P.from_quat([0, 0, 0, 1]).shape == ()
    assert P.from_quat(np.ones((2, 3, 4))).shape == (2, 3)
