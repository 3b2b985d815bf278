"""Drop-in means unchanged (issue 15) and what hostile input found (issue 14, items 5 and 6):
each behaviour checked against SciPy 1.17.1 run on the same input, or against the rule
written in the test."""

import warnings

import numpy as np
import pytest
from scipy.spatial import transform as st

import posekit
from posekit import RigidTransform, Rotation, so3, se3
from posekit.camera import Camera


def quats(r):
    return np.asarray(r.as_quat())


# --- align_vectors with no unique optimum: SciPy's warning and one optimal rotation -------

PARALLEL = (np.array([[1.0, 0, 0], [2, 0, 0]]), np.array([[0.0, 1, 0], [0, 3, 0]]))


def test_align_vectors_not_unique_warns_like_scipy_and_returns_an_optimum():
    a, b = PARALLEL
    with pytest.warns(UserWarning) as ours:
        r, rssd = Rotation.align_vectors(a, b)
    with pytest.warns(UserWarning) as scipy_warns:
        s, s_rssd = st.Rotation.align_vectors(a, b)
    assert [str(w.message) for w in ours] == [str(w.message) for w in scipy_warns]
    # optimal: b's direction onto a's (the cost only depends on that), the same cost as SciPy
    np.testing.assert_allclose(r.apply([0.0, 1, 0]), [1.0, 0, 0], atol=1e-15)
    np.testing.assert_allclose(rssd, s_rssd, atol=1e-15)


def test_align_vectors_strict_refuses():
    a, b = PARALLEL
    with pytest.raises(ValueError, match="not uniquely defined"):
        Rotation.align_vectors(a, b, strict=True)


def test_align_vectors_fixed_pair_degenerate_secondary_is_scipys_rotation():
    # SciPy's fixed-pair branch: no warning, φ = atan2(0, 0) = 0
    a = np.array([[1.0, 0, 0], [0, 1, 0]])
    b = np.array([[0.0, 1, 0], [0, 1, 0]])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        r, _ = Rotation.align_vectors(a, b, weights=[np.inf, 1])
        s, _ = st.Rotation.align_vectors(a, b, weights=[np.inf, 1])
    np.testing.assert_allclose(r.as_matrix(), s.as_matrix(), atol=1e-15)


def test_align_vectors_sign_is_scipys(rng):
    for _ in range(50):
        b = rng.normal(size=(4, 3))
        a = st.Rotation.random(rng=rng).apply(b) + 1e-3 * rng.normal(size=(4, 3))
        np.testing.assert_allclose(
            quats(Rotation.align_vectors(a, b)[0]), st.Rotation.align_vectors(a, b)[0].as_quat(),
            atol=1e-12,
        )


# --- messages: the exception type and the phrase SciPy's users match ----------------------

@pytest.mark.parametrize(
    "call, scipy_call, phrase",
    [
        (lambda: Rotation.identity(2, shape=(2,)), lambda: st.Rotation.identity(2, shape=(2,)),
         "Only one of `num` or `shape` can be"),
        (lambda: RigidTransform.identity(2, shape=2), lambda: st.RigidTransform.identity(2, shape=2),
         "Only one of `num` and `shape` can be"),
        (lambda: Rotation.random(1, 2, 3), lambda: st.Rotation.random(1, 2, 3),
         "takes from 0 to 2 positional arguments"),
        (lambda: Rotation.random(3, rng=5, random_state=2),
         lambda: st.Rotation.random(3, rng=5, random_state=2),
         "got multiple values for argument now known as `rng`"),
        (lambda: Rotation.random(rng=1, shape=2.5), lambda: st.Rotation.random(rng=1, shape=2.5),
         "`shape` must be an int or a tuple of ints"),
        (lambda: Rotation.identity(-1), lambda: st.Rotation.identity(-1),
         "negative dimensions are not allowed"),
        (lambda: Rotation.random(-2), lambda: st.Rotation.random(-2),
         "negative dimensions are not allowed"),
        (lambda: Rotation.identity(shape=(2, -1)), lambda: st.Rotation.identity(shape=(2, -1)),
         "negative dimensions are not allowed"),
        (lambda: RigidTransform.identity(-3), lambda: st.RigidTransform.identity(-3),
         "negative dimensions are not allowed"),
        (lambda: Rotation.concatenate([]), lambda: st.Rotation.concatenate([]),
         "list index out of range"),
        (lambda: RigidTransform.concatenate([]), lambda: st.RigidTransform.concatenate([]),
         "list index out of range"),
        (lambda: Rotation.from_quat(np.array([0, 0, 0, 1j])),
         lambda: st.Rotation.from_quat(np.array([0, 0, 0, 1j])), "Buffer dtype mismatch"),
        (lambda: Rotation.create_group("C1", None), lambda: st.Rotation.create_group("C1", None),
         "`axis` must be one of"),
        (lambda: Rotation.create_group("C1", 2), lambda: st.Rotation.create_group("C1", 2),
         "`axis` must be one of"),
        (lambda: Rotation.create_group("C1", True), lambda: st.Rotation.create_group("C1", True),
         "`axis` must be one of"),
        (lambda: Rotation.from_quat([0.0, 0, 0, 0]), lambda: st.Rotation.from_quat([0.0, 0, 0, 0]),
         "zero norm"),
        (lambda: Rotation.identity(3).mean(weights=-np.ones(3)),
         lambda: st.Rotation.identity(3).mean(weights=-np.ones(3)), "`weights` must be non-negative"),
    ],
)
def test_errors_have_scipys_type_and_key_phrase(call, scipy_call, phrase):
    with pytest.raises(Exception) as theirs:
        scipy_call()
    assert phrase in str(theirs.value)  # the phrase is SciPy's
    with pytest.raises(type(theirs.value), match=phrase.replace("(", r"\(")) as ours:
        call()
    assert type(ours.value) is type(theirs.value)


# --- random: SciPy's draws, in SciPy's order, SciPy's signs --------------------------------

@pytest.mark.parametrize(
    "args, kwargs",
    [
        ((5, 7), {}),  # positional seed: the legacy RandomState
        ((5,), {"random_state": 7}),
        ((5,), {"rng": 7}),
        ((), {"rng": 11}),
        ((), {"rng": 3, "shape": (2, 3)}),
        ((4,), {"rng": np.random.default_rng(9)}),
        ((4, np.random.RandomState(4)), {}),
    ],
)
def test_random_gives_scipys_rotations(args, kwargs):
    def fresh(v):
        if isinstance(v, np.random.Generator):
            return np.random.default_rng(9)
        if isinstance(v, np.random.RandomState):
            return np.random.RandomState(4)
        return v

    ours = Rotation.random(*args, **kwargs).as_quat()
    theirs = st.Rotation.random(*map(fresh, args), **{k: fresh(v) for k, v in kwargs.items()}).as_quat()
    assert ours.shape == theirs.shape
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=4e-16)  # same sign, ≤ 2 ulp


def test_random_without_rng_draws_from_numpys_global_state_as_scipy():
    np.random.seed(5)
    ours = Rotation.random(3).as_quat()
    np.random.seed(5)
    theirs = st.Rotation.random(3).as_quat()
    np.testing.assert_allclose(ours, theirs, rtol=0, atol=4e-16)


# --- from_dual_quat, mean, copy, davenport, object arrays: as SciPy ------------------------

@pytest.mark.parametrize(
    "dq",
    [
        np.zeros(8),
        [0, 0, 0, 1e-200, 1, 0, 0, 0],  # SciPy's norm underflows to 0: the identity
        [0, 0, 0, 2, 1, 0, 0, 0],
        [0, 0, 0, 0, 1, 2, 3, 4],
        [0.3, -0.2, 0.1, 0.9, 0.5, 0.5, -0.5, 0.25],  # not normalised, dual not orthogonal
        np.zeros((2, 3, 8)),
    ],
)
def test_from_dual_quat_normalises_as_scipy(dq):
    np.testing.assert_allclose(
        RigidTransform.from_dual_quat(dq).as_matrix(),
        st.RigidTransform.from_dual_quat(dq).as_matrix(), rtol=0, atol=1e-15,
    )


@pytest.mark.parametrize(
    "n, weights",
    [((4,), -np.ones(4)), ((), np.ones(2)), ((3,), np.ones(2)), ((3, 2, 1), np.ones((2, 1))),
     ((3,), np.zeros(3))],
)
def test_rigid_mean_invalid_weights_raise_as_scipy(n, weights):
    m = np.tile(np.eye(4), n + (1, 1))
    with pytest.raises(Exception) as theirs:
        st.RigidTransform.from_matrix(m).mean(weights=weights)
    with pytest.raises(type(theirs.value)) as ours:
        RigidTransform.from_matrix(m).mean(weights=weights)
    assert str(theirs.value).split(",")[0] in str(ours.value)


def test_copy_false_shares_the_callers_array_as_scipy():
    for cls, make in ((Rotation, lambda: np.array([[0.0, 0, 0, 1]])), (RigidTransform, lambda: np.eye(4))):
        for copy in (True, False):
            x, y = make(), make()
            ours = cls(x, normalize=False, copy=copy)
            theirs = getattr(st, cls.__name__)(y, normalize=False, copy=copy)
            x.flat[0] = y.flat[0] = 0.5
            get = (lambda r: r.as_quat()) if cls is Rotation else (lambda t: t.as_matrix())
            np.testing.assert_array_equal(get(ours), get(theirs))


def test_setitem_writes_into_a_shared_array_as_scipy():
    x = np.array([[0.0, 0, 0, 1], [0, 0, 0, 1]])
    r = Rotation(x, normalize=False, copy=False)
    r[1] = Rotation.from_rotvec([0, 0, np.pi / 2])
    np.testing.assert_allclose(x[1], [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-16)


def test_as_davenport_nd_axes_as_scipy(rng):
    q = rng.normal(size=(4, 5, 1, 4))
    axes = st.Rotation.from_quat(q).as_matrix()
    r = rng.normal(size=(4, 5, 1, 4))
    np.testing.assert_allclose(
        Rotation.from_quat(r).as_davenport(axes, "e"),
        st.Rotation.from_quat(r).as_davenport(axes, "e"), atol=1e-12,
    )


def test_rotations_inside_numpy_object_arrays_as_scipy():
    single, many = Rotation.random(rng=0), Rotation.random(3, rng=1)
    s_single, s_many = st.Rotation.random(rng=0), st.Rotation.random(3, rng=1)
    for ours, theirs in ((single, s_single), (many, s_many), ([single], [s_single]),
                         ([many, many], [s_many, s_many])):
        a, b = np.array(ours, dtype=object), np.array(theirs, dtype=object)
        assert a.shape == b.shape
    np.testing.assert_allclose(np.array(many)[2].as_quat(), many[2].as_quat(), rtol=0, atol=0)


# --- issue 14, item 5: no silent NaN or overflow -------------------------------------------

def test_from_exp_coords_that_overflow_raise():
    # the translation V(φ) ρ of a quarter-ish turn about z mixes x and y: 1.27 · 1.7e308
    with pytest.raises(ValueError, match="overflow"):
        RigidTransform.from_exp_coords([0, 0, 0.785, 1.7e308, 1.7e308, 0])
    with pytest.raises(ValueError, match="overflow"):
        se3.exp([1.7e308, 1.7e308, 0, 0, 0, 0.785])
    # and below the overflow, the value is finite and right (V = I for φ = 0)
    np.testing.assert_array_equal(RigidTransform.from_exp_coords([0, 0, 0, 1e308, 0, 0]).translation,
                                  [1e308, 0, 0])


@pytest.mark.parametrize("n", [np.nan, np.inf, -np.inf])
def test_powers_by_non_finite_exponents_raise(n):
    t = RigidTransform.from_exp_coords([0.1, 0.2, 0.3, 1, 2, 3])
    with pytest.raises(ValueError, match="finite"):
        t ** n
    with pytest.raises(ValueError, match="finite"):
        t.rotation ** n


@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_non_finite_translations_raise(bad):
    with pytest.raises(ValueError, match="non-finite"):
        RigidTransform.from_components([1.0, bad, 0], Rotation.identity())
    m = np.eye(4)
    m[1, 3] = bad
    with pytest.raises(ValueError, match="non-finite"):
        RigidTransform.from_matrix(m)
    with pytest.raises(ValueError, match="non-finite"):
        RigidTransform.from_translation([bad, 0, 0])


@pytest.mark.parametrize("k", [1, 2, 3])
def test_inverse_jacobians_at_their_poles_raise(k):
    phi = np.array([0.0, 0.0, 2 * np.pi * k])
    with pytest.raises(ValueError, match="singular"):
        so3.left_jacobian_inv(phi)
    with pytest.raises(ValueError, match="singular"):
        so3.right_jacobian_inv(-phi)
    with pytest.raises(ValueError, match="singular"):
        se3.left_jacobian_inv(np.r_[1.0, 2, 3, phi])
    # away from the pole the inverse is the inverse (checked against numpy)
    near = phi * (1 - 1e-6)
    np.testing.assert_allclose(so3.left_jacobian_inv(near) @ so3.left_jacobian(near), np.eye(3), atol=1e-6)


def test_vee_refuses_what_is_not_skew_symmetric():
    m = so3.hat([0.1, -0.2, 0.3])
    np.testing.assert_array_equal(so3.vee(m), [0.1, -0.2, 0.3])
    for i, j in ((0, 1), (2, 2), (1, 0)):
        bad = m.copy()
        bad[i, j] += 1e-3
        with pytest.raises(ValueError, match="skew"):
            so3.vee(bad)
    t = se3.hat([1.0, 2, 3, 0.1, 0.2, 0.3])
    bad = t.copy()
    bad[3, 0] = 1.0
    with pytest.raises(ValueError, match="last row"):
        se3.vee(bad)


def test_complex_input_raises_valueerror_as_scipy():
    # SciPy's from_quat raises ValueError (its from_rotvec only warns and drops the imaginary
    # part); posekit raises everywhere
    for x in (np.array([0, 0, 0, 1j]), [0, 0, 0, 1 + 0j]):
        with pytest.raises(ValueError):
            st.Rotation.from_quat(x)
        with pytest.raises(ValueError, match="complex"):
            Rotation.from_quat(x)
    for f in (Rotation.from_rotvec, so3.exp, so3.hat, lambda x: RigidTransform.from_translation(x)):
        with pytest.raises(ValueError, match="complex"):
            f(np.array([0, 0, 1j]))


# --- issue 14, item 6: refuse what should be refused, with a message that fits -------------

def test_camera_with_a_bad_K_speaks_of_K():
    K = np.array([[500.0, 0, 320], [0, 500, 240], [0, 0, 2]])
    with pytest.raises(ValueError, match=r"`K`") as e:
        Camera(K)
    assert "4×4" not in str(e.value)


def test_pgo_names_are_the_command_lines(tmp_path):
    from pathlib import Path

    from posekit import pgo

    data = Path(__file__).resolve().parents[3] / "examples" / "parking-garage.g2o"
    g = pgo.read_g2o(data)
    r = pgo.optimize(g, init="odometry", max_iterations=3)
    assert r.objective == "information"
    assert {s["objective"] for s in r.stages} <= {"chordal", "information"}
    with pytest.warns(DeprecationWarning, match="deprecated"):
        old = pgo.optimize(g, init="graph", objective="full", continuation=False, max_iterations=2)
    new = pgo.optimize(g, init="file", objective="information", continuation=False, max_iterations=2)
    assert old.cost == new.cost
    with pytest.warns(DeprecationWarning):
        assert g.evaluate(g.initial, "half_chi2") == g.evaluate(g.initial, "information")
    with pytest.raises(ValueError, match="'information', 'g2o', 'chordal' or 'geodesic'"):
        g.evaluate(g.initial, "nope")


def test_pose_graph_evaluate_refuses_to_return_nan():
    from pathlib import Path

    from posekit import pgo

    g = pgo.read_g2o(Path(__file__).resolve().parents[3] / "examples" / "parking-garage.g2o")
    poses = g.initial.copy()
    poses[:, :3] *= 1e300
    with pytest.raises(ValueError, match="overflows"):
        g.evaluate(poses)
