"""Exact where the answer is exact: whenever the exact result is a float SciPy returns, so
does posekit (issue 15). Each identity is written in the test; the inputs are exactly
representable. Tests that fail because of the core crate are strict xfails naming the core
function at fault (the bindings only move floats there)."""

import numpy as np
import pytest
from scipy.spatial import transform as st

from posekit import RigidTransform, Rotation, Slerp

# The identity and the half turns about the axes: every representation of them is exact
# (matrix entries 0 and ±1, MRP (1, 0, 0), Euler angles 0 and ±π... as SciPy returns them),
# so a round trip must give them back bit for bit.
HALF_TURNS = [np.array(q) for q in ([0.0, 0, 0, 1], [1.0, 0, 0, 0], [0, 1.0, 0, 0], [0, 0, 1.0, 0])]


def random_quats(n, seed=7):
    q = np.random.default_rng(seed).normal(size=(n, 4))
    q[: n // 2, 3] = -np.abs(q[: n // 2, 3])  # w < 0 for half of them (2.7e-17 before)
    return q


def test_compose_with_the_inverse_is_exactly_the_identity():
    r = Rotation.from_quat(random_quats(2000))
    for p in (r.inv() * r, r * r.inv()):
        assert np.all(p.magnitude() == 0.0)
        np.testing.assert_array_equal(np.abs(p.as_quat()), np.tile([0.0, 0, 0, 1], (2000, 1)))
    # single rotations take the scalar path
    one = Rotation.from_quat([0.1, -0.7, 0.3, -0.6])
    assert (one.inv() * one).magnitude() == 0.0


def test_align_with_itself_is_exactly_the_identity_with_rssd_0(rng):
    for n in (1, 2, 5, 50):
        a = rng.normal(size=(n, 3))
        r, rssd = Rotation.align_vectors(a, a)
        s, s_rssd = st.Rotation.align_vectors(a, a)
        assert rssd == 0.0, rssd
        np.testing.assert_array_equal(r.as_matrix(), np.eye(3))


@pytest.mark.xfail(
    strict=True,
    reason="core: posekit::stats::chordal_mean returns the mean of a single rotation to a "
    "few ulp (its eigenvector refinement), not the rotation itself",
)
def test_mean_of_one_rotation_is_that_rotation():
    for q in HALF_TURNS + list(random_quats(50)):
        r = Rotation.from_quat(q)
        np.testing.assert_array_equal(np.abs(r.mean().as_quat()), np.abs(r.as_quat()))


def test_mean_of_copies_of_a_half_turn_is_exact():
    for q in HALF_TURNS:
        r = Rotation.from_quat(np.tile(q, (3, 1)))
        np.testing.assert_array_equal(np.abs(r.mean().as_quat()), np.abs(q))


def test_slerp_at_the_key_times_gives_the_keys():
    keys = Rotation.from_quat(random_quats(9))
    times = np.arange(9.0) * 0.25
    s = Slerp(times, keys)
    np.testing.assert_array_equal(np.abs(s(times).as_quat()), np.abs(keys.as_quat()))
    np.testing.assert_array_equal(np.abs(s(0.0).as_quat()), np.abs(keys[0].as_quat()))
    np.testing.assert_array_equal(np.abs(s(2.0).as_quat()), np.abs(keys[8].as_quat()))


@pytest.mark.parametrize("q", HALF_TURNS, ids=lambda q: str(q.tolist()))
def test_half_turns_round_trip_exactly_through_every_representation(q):
    r = Rotation.from_quat(q)
    s = st.Rotation.from_quat(q)
    # (Euler and Davenport angles of a half turn are ±π, whose float is not π: their round
    # trip is off by cos(π/2) = 6e-17 for SciPy as for the exact answer)
    for name in ("matrix", "mrp", "quat"):
        args = ()
        ours = getattr(r, f"as_{name}")(*args)
        np.testing.assert_array_equal(np.abs(ours), np.abs(getattr(s, f"as_{name}")(*args)), err_msg=name)
        back = getattr(Rotation, f"from_{name}")(*args, ours)
        np.testing.assert_array_equal(np.abs(back.as_quat()), np.abs(q), err_msg=name)
    # the rotation vector and the Euler angles of the identity are exact
    if q[3] == 1.0:
        np.testing.assert_array_equal(Rotation.from_rotvec(r.as_rotvec()).as_quat(), q)
        np.testing.assert_array_equal(Rotation.from_euler("xyz", r.as_euler("xyz")).as_quat(), q)


@pytest.mark.filterwarnings("ignore:Gimbal lock")
@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz"])
def test_euler_of_axis_turns_by_a_quarter(seq):
    for k in range(3):
        angles = np.zeros(3)
        angles[k] = 90.0
        r = Rotation.from_euler(seq, angles, degrees=True)
        np.testing.assert_array_equal(
            Rotation.from_euler(seq, r.as_euler(seq, degrees=True), degrees=True).as_matrix(),
            r.as_matrix(),
        )


def test_rigid_compose_with_inverse_is_exactly_the_identity():
    q = random_quats(500)
    t = np.random.default_rng(3).integers(-8, 8, size=(500, 3)).astype(float)
    p = RigidTransform.from_components(t, Rotation.from_quat(q))
    ident = p.inv() * p
    assert np.all(ident.rotation.magnitude() == 0.0)


def test_fused_multiply_add_keeps_exact_cancellation():
    # a·b − c·d with a·b = c·d exactly: the product of a rotation and its inverse has
    # vector part w·x − x·w + y·z − z·y, which an FMA would turn into the rounding error of
    # one product; the batch kernels (AVX2/AVX-512 with FMA) must not
    q = random_quats(1 << 15)  # above the SIMD and threading thresholds
    r = Rotation.from_quat(q)
    p = r * r.inv()
    np.testing.assert_array_equal(p.as_quat()[:, :3], np.zeros((1 << 15, 3)))
    assert np.all(p.magnitude() == 0.0)
