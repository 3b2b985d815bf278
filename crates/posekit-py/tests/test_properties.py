"""Property tests (hypothesis) of every class against SciPy 1.17.1 and textbook formulas:
batch shapes, dtypes, memory layouts (Fortran order, negative strides, non-contiguous
views, read-only arrays), NaN and infinity, and SciPy's exception types (issue 14)."""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as hs
from hypothesis.extra import numpy as hnp
from scipy.spatial import transform as st

import posekit
from posekit import RigidTransform, Rotation, RotationSpline, Slerp, se3, so3
from posekit.camera import Camera

settings.register_profile(
    "posekit", max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow]
)
settings.load_profile("posekit")

batch_shapes = hnp.array_shapes(min_dims=0, max_dims=3, min_side=1, max_side=4)
finite = hs.floats(-1e3, 1e3, allow_nan=False, allow_infinity=False)
LAYOUTS = ["C", "F", "reversed", "strided", "readonly"]


def laid_out(x, layout, dtype):
    """The values of `x` as `dtype`, in the memory layout `layout` (same values)."""
    x = np.asarray(x).astype(dtype)
    if layout == "F":
        return np.asfortranarray(x)
    if layout == "reversed":  # negative strides on every axis
        r = x[tuple(slice(None, None, -1) for _ in x.shape)].copy()
        return r[tuple(slice(None, None, -1) for _ in x.shape)]
    if layout == "strided":  # a view of every other element of a larger array
        big = np.zeros(tuple(2 * s for s in x.shape), dtype=dtype)
        view = big[tuple(slice(None, None, 2) for _ in x.shape)]
        view[...] = x
        return view
    if layout == "readonly":
        x = x.copy()
        x.setflags(write=False)
        return x
    return np.ascontiguousarray(x)


@hs.composite
def items(draw, width, elements=finite, dtypes=(np.float64, np.float32)):
    shape = draw(batch_shapes) + (width,)
    x = draw(hnp.arrays(np.float64, shape, elements=elements))
    dtype = draw(hs.sampled_from(dtypes))
    return x, laid_out(x, draw(hs.sampled_from(LAYOUTS)), dtype)


def same_rotation(p, q, tol=1e-14):
    p, q = np.asarray(p), np.asarray(q)
    assert p.shape == q.shape
    d = np.minimum(np.abs(p - q).max(axis=-1, initial=0), np.abs(p + q).max(axis=-1, initial=0))
    assert float(np.max(d, initial=0.0)) <= tol


@given(items(4))
def test_from_quat_any_layout_and_dtype_is_scipys(arg):
    values, x = arg
    v = values.astype(x.dtype).astype(np.float64)
    if np.any(np.all(v == 0.0, axis=-1)):
        with pytest.raises(ValueError, match="zero norm"):
            st.Rotation.from_quat(x)
        with pytest.raises(ValueError, match="zero norm"):
            Rotation.from_quat(x)
        return
    r = Rotation.from_quat(x)
    # SciPy's q/‖q‖, computed without underflow (SciPy itself says "zero norm" below ~1e-154,
    # where posekit normalises exactly: a documented difference)
    big = np.max(np.abs(v), axis=-1, keepdims=True)
    expected = st.Rotation.from_quat(v / big)
    assert r.shape == expected.shape and r.single == expected.single
    same_rotation(r.as_quat(), expected.as_quat(), 4e-16 * 8)
    # the layout is the caller's business: the same values in C order give the same bits
    np.testing.assert_array_equal(r.as_quat(), Rotation.from_quat(np.ascontiguousarray(x)).as_quat())


@given(items(3, dtypes=(np.float64, np.float32, np.int64)))
def test_rotvec_euler_mrp_any_layout_are_scipys(arg):
    _, x = arg
    # SciPy's Cython refuses read-only arrays ("buffer source array is read-only"): it gets
    # a writable copy, posekit the array itself
    w = np.array(x)
    s = st.Rotation.from_rotvec(w)
    r = Rotation.from_rotvec(x)
    np.testing.assert_allclose(r.as_matrix(), s.as_matrix(), atol=1e-12)
    np.testing.assert_allclose(Rotation.from_euler("ZYX", x).as_matrix(),
                               st.Rotation.from_euler("ZYX", w).as_matrix(), atol=1e-12)
    np.testing.assert_allclose(Rotation.from_mrp(x).as_matrix(),
                               st.Rotation.from_mrp(w).as_matrix(), atol=1e-11)


@given(items(4), hs.sampled_from(LAYOUTS))
def test_from_matrix_any_layout(arg, layout):
    values, _ = arg
    assume(np.all(np.linalg.norm(values, axis=-1) > 1e-3))
    m = laid_out(st.Rotation.from_quat(values).as_matrix(), layout, np.float64)
    np.testing.assert_allclose(Rotation.from_matrix(m).as_matrix(), m, atol=1e-14)


@given(items(4), items(3))
def test_apply_and_compose_broadcast_as_scipy(q_arg, v_arg):
    (q, _), (_, v) = q_arg, v_arg
    assume(np.all(np.linalg.norm(q, axis=-1) > 1e-3))
    r, s = Rotation.from_quat(q), st.Rotation.from_quat(q)
    try:
        expected = s.apply(np.array(v))  # SciPy refuses read-only arrays
    except ValueError:
        with pytest.raises(ValueError):
            r.apply(v)
        return
    np.testing.assert_allclose(r.apply(v), expected, atol=1e-10)
    same_rotation((r * r.inv()).as_quat(), (s * s.inv()).as_quat(), 1e-15)


@given(items(6))
def test_rigid_transforms_are_scipys(arg):
    _, x = arg
    t = RigidTransform.from_exp_coords(x)
    # SciPy refuses read-only arrays, and computes float32 input in float32 (posekit in
    # float64): it gets a writable float64 copy of the same values
    s = st.RigidTransform.from_exp_coords(np.array(x, dtype=np.float64))
    np.testing.assert_allclose(t.as_matrix(), s.as_matrix(), rtol=1e-10, atol=1e-10)
    p = laid_out(np.ones(x.shape[:-1] + (3,)), "F", np.float64)
    np.testing.assert_allclose(t.apply(p), s.apply(p), rtol=1e-10, atol=1e-9)
    # se3.exp is the same map with the halves swapped ([ρ, φ])
    tau = np.concatenate([x[..., 3:], x[..., :3]], axis=-1)
    np.testing.assert_allclose(se3.exp(tau).as_matrix(), t.as_matrix(), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(so3.exp(x[..., :3]).as_matrix(), st.Rotation.from_rotvec(np.array(x[..., :3])).as_matrix(),
                               atol=1e-12)


@given(hs.integers(2, 6), hs.integers(0, 2**32 - 1), hs.sampled_from(LAYOUTS))
def test_interpolators_any_layout_are_scipys(n, seed, layout):
    rng = np.random.default_rng(seed)
    times = laid_out(np.cumsum(rng.uniform(0.1, 2.0, n)), layout, np.float64)
    q = laid_out(rng.normal(size=(n, 4)), layout, np.float64)
    t = laid_out(rng.uniform(times[0], times[-1], 5), layout, np.float64)
    w = [np.array(a) for a in (times, q, t)]  # SciPy refuses read-only arrays
    same_rotation(Slerp(times, Rotation.from_quat(q))(t).as_quat(),
                  st.Slerp(w[0], st.Rotation.from_quat(w[1]))(w[2]).as_quat(), 1e-12)
    same_rotation(RotationSpline(times, Rotation.from_quat(q))(t).as_quat(),
                  st.RotationSpline(w[0], st.Rotation.from_quat(w[1]))(w[2]).as_quat(), 1e-9)


@given(items(3, elements=hs.floats(-10, 10)), hs.sampled_from(LAYOUTS))
def test_camera_projection_is_the_pinhole_formula(arg, layout):
    values, p = arg
    assume(np.all(values[..., 2] > 0.1))
    K = laid_out(np.array([[500.0, 0.5, 320.0], [0, 480.0, 240.0], [0, 0, 1.0]]), layout, np.float64)
    px = Camera(K).project(p)
    x = values.astype(p.dtype).astype(np.float64)
    u = 500.0 * x[..., 0] / x[..., 2] + 0.5 * x[..., 1] / x[..., 2] + 320.0
    v = 480.0 * x[..., 1] / x[..., 2] + 240.0
    np.testing.assert_allclose(px, np.stack([u, v], axis=-1), rtol=1e-6 if p.dtype == np.float32 else 1e-12)


BAD = hs.sampled_from([np.nan, np.inf, -np.inf])


@given(items(4), BAD, hs.data())
def test_nan_and_inf_raise_valueerror_everywhere(arg, bad, data):
    values, _ = arg
    x = values.copy()
    x.flat[data.draw(hs.integers(0, x.size - 1))] = bad
    calls = [
        (Rotation.from_quat, 4),
        (Rotation.from_rotvec, 3),
        (lambda a: Rotation.from_euler("xyz", a), 3),
        (RigidTransform.from_translation, 3),
        (so3.exp, 3),
        (so3.right_jacobian, 3),
        (lambda a: Camera(np.eye(3)).project(a), 3),
        (lambda a: Rotation.identity().apply(a), 3),
    ]
    for f, cols in calls:
        a = x[..., :cols]
        if np.all(np.isfinite(a)):
            continue  # the bad value is in a column this call does not read
        with pytest.raises(ValueError, match="non-finite|NaN|zero norm"):
            f(a)


@given(batch_shapes, hs.integers(1, 8).filter(lambda w: w not in (3, 4)))
def test_wrong_widths_raise_scipys_valueerror(shape, width):
    x = np.ones(shape + (width,))
    for ours, theirs in ((Rotation.from_quat, st.Rotation.from_quat),
                         (Rotation.from_rotvec, st.Rotation.from_rotvec),
                         (Rotation.from_mrp, st.Rotation.from_mrp)):
        with pytest.raises(ValueError):
            theirs(x)
        with pytest.raises(ValueError):
            ours(x)


@given(hs.sampled_from([np.int8, np.uint16, np.int64, np.float16, np.float32, bool]))
def test_dtypes_convert_as_numpy_does(dtype):
    x = np.array([[1, 0, 0, 1], [0, 1, 1, 0]]).astype(dtype)
    same_rotation(Rotation.from_quat(x).as_quat(), st.Rotation.from_quat(x).as_quat(), 1e-15)
    assert Rotation.from_quat(x).as_quat().dtype == np.float64


def test_object_and_string_input_raise_as_numpy():
    for bad in ("abcd", [None, 1, 2, 3], [[1, 2], [3]]):
        with pytest.raises((TypeError, ValueError)):
            st.Rotation.from_quat(bad)
        with pytest.raises((TypeError, ValueError)):
            Rotation.from_quat(bad)


def _graph():
    from pathlib import Path

    from posekit import pgo

    return pgo.read_g2o(Path(__file__).resolve().parents[3] / "examples" / "parking-garage.g2o")


GRAPH = _graph()


@given(hs.sampled_from(LAYOUTS), hs.sampled_from(["information", "g2o", "chordal", "geodesic"]))
def test_pose_graph_evaluate_reads_any_layout(layout, objective):
    poses = laid_out(GRAPH.initial, layout, np.float64)
    assert GRAPH.evaluate(poses, objective) == GRAPH.evaluate(np.ascontiguousarray(GRAPH.initial), objective)


@given(hs.integers(0, GRAPH.num_vertices - 1), hs.integers(0, 6), BAD)
def test_pose_graph_evaluate_refuses_nan_and_inf(row, col, bad):
    poses = GRAPH.initial.copy()
    poses[row, col] = bad
    with pytest.raises(ValueError, match="non-finite"):
        GRAPH.evaluate(poses)
