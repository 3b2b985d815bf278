"""posekit.camera against closed forms written here: the pinhole model, OpenCV's
radial–tangential (Brown–Conrady) formula, the Kannala–Brandt fisheye formula, rigid
transforms in numpy, and central finite differences for every Jacobian."""

import numpy as np
import pytest
from scipy.spatial.transform import RigidTransform as SRT
from scipy.spatial.transform import Rotation as SR

import posekit
from posekit.camera import BrownConrady, Camera, Intrinsics, KannalaBrandt

from conftest import assert_close

FX, FY, CX, CY, SKEW = 600.0, 580.0, 320.0, 240.0, 1.5
BC = [-0.2, 0.05, 1e-3, -2e-3, 0.01]
KB = [0.1, -0.02, 0.003, -0.0004]


# ---------------------------------------------------------------------------------------
# The closed forms
# ---------------------------------------------------------------------------------------


def ref_bc(x, k):
    """OpenCV's distortion of normalized points x (..., 2), k = [k1, k2, p1, p2, k3]."""
    k1, k2, p1, p2, k3 = k
    u, v = x[..., 0], x[..., 1]
    r2 = u * u + v * v
    radial = 1 + k1 * r2 + k2 * r2**2 + k3 * r2**3
    return np.stack(
        [u * radial + 2 * p1 * u * v + p2 * (r2 + 2 * u * u), v * radial + p1 * (r2 + 2 * v * v) + 2 * p2 * u * v],
        axis=-1,
    )


def ref_kb(x, k):
    """The fisheye model: θ = atan r, θ_d = θ(1 + k1θ² + k2θ⁴ + k3θ⁶ + k4θ⁸), x_d = θ_d/r x."""
    r = np.linalg.norm(x, axis=-1)
    t = np.arctan(r)
    td = t * (1 + k[0] * t**2 + k[1] * t**4 + k[2] * t**6 + k[3] * t**8)
    return x * (td / r)[..., None]


def ref_project(p, intr=(FX, FY, CX, CY, SKEW), dist=None, k=None):
    fx, fy, cx, cy, s = intr
    x = p[..., :2] / p[..., 2:3]
    if dist == "bc":
        x = ref_bc(x, k)
    elif dist == "kb":
        x = ref_kb(x, k)
    return np.stack([fx * x[..., 0] + s * x[..., 1] + cx, fy * x[..., 1] + cy], axis=-1)


def K(intr=(FX, FY, CX, CY, SKEW)):
    fx, fy, cx, cy, s = intr
    return np.array([[fx, s, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def cameras():
    return [
        (Camera(K()), None, None),
        (Camera(K(), BrownConrady(*BC)), "bc", BC),
        (Camera(Intrinsics(FX, FY, CX, CY, SKEW), KannalaBrandt(*KB)), "kb", KB),
    ]


def points(rng, n):
    p = rng.uniform(-0.5, 0.5, size=(n, 3))
    p[:, 2] = rng.uniform(1.0, 4.0, size=n)
    return p


def fd(f, x, h=1e-6):
    x = np.asarray(x, dtype=float)
    cols = []
    for k in range(x.size):
        e = np.zeros_like(x)
        e.flat[k] = h
        cols.append((f(x + e) - f(x - e)) / (2 * h))
    return np.stack(cols, axis=-1)


# ---------------------------------------------------------------------------------------
# Values
# ---------------------------------------------------------------------------------------


def test_classes():
    k = Intrinsics.from_matrix(K())
    assert (k.fx, k.fy, k.cx, k.cy, k.skew) == (FX, FY, CX, CY, SKEW)
    assert np.array_equal(k.as_matrix(), K())
    assert np.array_equal(k.as_array(), [FX, FY, CX, CY, SKEW])
    assert np.array_equal(BrownConrady(*BC).coeffs, BC)
    assert np.array_equal(KannalaBrandt(*KB).coeffs, KB)
    assert BrownConrady(0.1, 0.01).max_radius is None
    # 1 − 1.5 s + 0.25 s² = 0 at s = r² = 3 − √5 for k1 = −0.5, k2 = 0.05
    assert abs(BrownConrady(-0.5, 0.05).max_radius ** 2 - (3 - np.sqrt(5))) < 1e-15
    assert abs(KannalaBrandt(-0.5).max_angle - np.sqrt(1 / 1.5)) < 1e-15
    assert KannalaBrandt().max_angle == np.pi / 2
    cam = Camera(K(), BrownConrady(*BC))
    assert np.array_equal(cam.K, K())
    assert isinstance(cam.distortion, BrownConrady) and Camera(K()).distortion is None
    assert "BrownConrady(k1=-0.2" in repr(cam)


def test_project_matches_the_closed_forms(rng):
    p = points(rng, 200)
    for cam, dist, k in cameras():
        px = cam.project(p)
        assert px.shape == (200, 2) and px.dtype == np.float64
        assert_close(px, ref_project(p, dist=dist, k=k), 1e-13)
        # batch shapes
        assert cam.project(p.reshape(10, 20, 3)).shape == (10, 20, 2)
        assert cam.project(p[0]).shape == (2,)


def test_opencv_ignores_skew_posekit_uses_it(rng):
    # with skew = 0 the model is exactly OpenCV's projectPoints formula
    p = points(rng, 20)
    intr = (FX, FY, CX, CY, 0.0)
    cam = Camera(K(intr), BrownConrady(*BC))
    assert_close(cam.project(p), ref_project(p, intr, "bc", BC), 1e-13)


def test_frames(rng):
    p = points(rng, 30)
    cam = Camera(K(), BrownConrady(*BC))
    px = cam.project(p)
    gl = p * [1, -1, -1]  # OpenGL: y up, looking down −z
    ros = np.stack([p[:, 2], -p[:, 0], -p[:, 1]], axis=1)  # ROS body: x forward, y left, z up
    assert_close(cam.project(gl, frame="opengl"), px, 1e-13)
    assert_close(cam.project(ros, frame="ros"), px, 1e-13)
    assert_close(cam.unproject(px, p[:, 2], frame="opengl"), gl, 1e-12)
    b = cam.bearing(px, frame="ros")
    assert_close(b, ros / np.linalg.norm(ros, axis=1, keepdims=True), 1e-12)


def test_unproject_bearing_undistort_invert_the_closed_forms(rng):
    p = points(rng, 100)
    for cam, dist, k in cameras():
        px = ref_project(p, dist=dist, k=k)
        assert_close(cam.unproject(px, p[:, 2]), p, 1e-12)
        b = cam.bearing(px)
        assert_close(b, p / np.linalg.norm(p, axis=1, keepdims=True), 1e-12)
        assert_close(cam.undistort_points(px), p[:, :2] / p[:, 2:], 1e-12)
        assert_close(cam.undistort_pixels(px), ref_project(p), 1e-9)
    # depth broadcasts: one depth for all pixels, or a (n, 1) grid against (m,) pixels
    cam = Camera(K())
    px = ref_project(p[:5])
    assert cam.unproject(px, 2.0).shape == (5, 3)
    assert_close(cam.unproject(px, 2.0)[:, 2], np.full(5, 2.0), 0)
    grid = cam.unproject(px, np.array([[1.0], [2.0], [3.0]]))
    assert grid.shape == (3, 5, 3)
    assert_close(grid[2, :, 2], np.full(5, 3.0), 0)


def test_project_world_both_placements(rng):
    p_w = rng.normal(size=(50, 3))
    rot = SR.from_rotvec([0.1, -0.2, 0.05])
    center = np.array([0.0, 0.0, -6.0])
    world_from_cam = posekit.RigidTransform.from_components(center, posekit.Rotation.from_quat(rot.as_quat()))
    cam_from_world = world_from_cam.inv()
    p_c = (p_w - center) @ rot.as_matrix()  # Rᵀ (p − t), row vectors
    for cam, dist, k in cameras():
        expect = ref_project(p_c, dist=dist, k=k)
        assert_close(cam.project_world(p_w, world_from_cam=world_from_cam), expect, 1e-12)
        assert_close(cam.project_world(p_w, cam_from_world=cam_from_world), expect, 1e-12)
        back = cam.unproject_world(expect, p_c[:, 2], world_from_cam=world_from_cam)
        assert_close(back, p_w, 1e-11)
        back = cam.unproject_world(expect, p_c[:, 2], cam_from_world=cam_from_world)
        assert_close(back, p_w, 1e-11)
    # a batch of poses broadcasts against the points: (3, 1) poses × (50,) points
    poses = posekit.RigidTransform.from_translation(np.array([[[0, 0, -5.0]], [[0, 0, -6.0]], [[0, 0, -7.0]]]))
    out = Camera(K()).project_world(p_w, world_from_cam=poses)
    assert out.shape == (3, 50, 2)
    assert_close(out[1], ref_project(p_w - [0, 0, -6.0]), 1e-12)


# ---------------------------------------------------------------------------------------
# Jacobians
# ---------------------------------------------------------------------------------------


def test_project_jacobians_match_finite_differences(rng):
    p = points(rng, 4)
    for cam, dist, k in cameras():
        px, j = cam.project(p, return_jacobians=True)
        n = 0 if k is None else len(k)
        assert set(j) == {"point", "intrinsics", "distortion"}
        assert j["point"].shape == (4, 2, 3) and j["intrinsics"].shape == (4, 2, 5)
        assert j["distortion"].shape == (4, 2, n)
        assert_close(px, cam.project(p), 0)
        for i in range(4):
            jp = fd(lambda x: ref_project(x, dist=dist, k=k), p[i])
            assert_close(j["point"][i], jp, 1e-6)
            ji = fd(lambda q: ref_project(p[i], tuple(q), dist, k), [FX, FY, CX, CY, SKEW])
            assert_close(j["intrinsics"][i], ji, 1e-7)
            if n:
                jd = fd(lambda c: ref_project(p[i], dist=dist, k=c), k, h=1e-7)
                assert_close(j["distortion"][i], jd, 1e-6)


def scipy_exp(tau):
    tau = np.asarray(tau)
    return SRT.from_exp_coords(np.concatenate([tau[3:], tau[:3]]))


def test_project_world_pose_jacobians_are_right_perturbations(rng):
    p_w = rng.normal(size=(3, 3)) * 0.5
    q = SR.from_rotvec([0.2, 0.1, -0.3])
    t = np.array([0.1, -0.2, -5.0])
    T = SRT.from_components(t, q)
    world_from_cam = posekit.RigidTransform.from_components(t, posekit.Rotation.from_quat(q.as_quat()))
    for cam, dist, k in cameras():
        _, j = cam.project_world(p_w, world_from_cam=world_from_cam, return_jacobians=True)
        _, je = cam.project_world(p_w, cam_from_world=world_from_cam.inv(), return_jacobians=True)
        assert j["pose"].shape == (3, 2, 6)
        for i in range(3):
            # world_from_cam ∘ Exp(τ)
            def f(tau):
                p_c = (T * scipy_exp(tau)).inv().apply(p_w[i])
                return ref_project(p_c, dist=dist, k=k)

            assert_close(j["pose"][i], fd(f, np.zeros(6)), 1e-6)

            # cam_from_world ∘ Exp(τ)
            def g(tau):
                p_c = (T.inv() * scipy_exp(tau)).apply(p_w[i])
                return ref_project(p_c, dist=dist, k=k)

            assert_close(je["pose"][i], fd(g, np.zeros(6)), 1e-6)

            def h(x):
                return ref_project(T.inv().apply(x), dist=dist, k=k)

            assert_close(j["point"][i], fd(h, p_w[i]), 1e-6)


def test_unproject_and_bearing_jacobians_match_finite_differences(rng):
    p = points(rng, 3)
    for cam, dist, k in cameras():
        px = ref_project(p, dist=dist, k=k)
        pt, j = cam.unproject(px, p[:, 2], return_jacobians=True)
        ray, jb = cam.bearing(px, return_jacobians=True)
        assert_close(pt, p, 1e-12)
        assert j["pixel"].shape == (3, 3, 2) and j["depth"].shape == (3, 3)
        for i in range(3):
            assert_close(j["pixel"][i], fd(lambda u: cam.unproject(u, p[i, 2]), px[i], 1e-4), 1e-7)
            d = np.array([p[i, 2]])
            assert_close(j["depth"][i], fd(lambda z: cam.unproject(px[i], z[0]), d)[:, 0], 1e-7)
            assert_close(jb["pixel"][i], fd(lambda u: cam.bearing(u), px[i], 1e-4), 1e-7)
            # the forward model's inverse: d point / d pixel ∘ d pixel / d point = I on x, y
            jf = fd(lambda x: ref_project(x, dist=dist, k=k), p[i])
            assert_close(jf @ j["pixel"][i], np.eye(2), 1e-6)


# ---------------------------------------------------------------------------------------
# Errors
# ---------------------------------------------------------------------------------------


def test_can_project_is_the_mask_of_what_projects(rng):
    cam = Camera(K(), BrownConrady(-0.5, 0.05))
    r_max = cam.distortion.max_radius
    p = points(rng, 50)
    p[::3, 2] *= -1  # behind
    p[1::7, :2] = [r_max * 1.05, 0.0]  # outside the domain at z = 1 …
    p[1::7, 2] = 1.0
    p[5] = np.nan
    mask = cam.can_project(p)
    x = p[:, :2] / p[:, 2:]
    expect = (p[:, 2] > 0) & (np.linalg.norm(x, axis=1) < r_max) & np.isfinite(p).all(axis=1)
    assert mask.dtype == bool and np.array_equal(mask, expect)
    assert_close(cam.project(p[mask]), ref_project(p[mask], dist="bc", k=[-0.5, 0.05, 0, 0, 0]), 1e-13)
    assert cam.can_project(p.reshape(5, 10, 3)).shape == (5, 10)
    assert np.array_equal(cam.can_project(p * [1, -1, -1], frame="opengl"), mask)


def test_errors():
    cam = Camera(K(), BrownConrady(-0.5, 0.05))
    with pytest.raises(ValueError, match=r"not in front of the camera: depth -2 .*\(at index 2\)"):
        cam.project([[0, 0, 1.0], [0, 0, 2.0], [0, 0, -2.0]])
    with pytest.raises(ValueError, match=r"outside the valid domain"):
        cam.project([0.9, 0.0, 1.0])  # r = 0.9 > r_max ≈ 0.874
    with pytest.raises(ValueError, match=r"outside the valid domain"):
        Camera(K(), KannalaBrandt(-0.5)).project([3.0, 4.0, 1.0])
    with pytest.raises(ValueError, match=r"non-finite.*\(at index 1\)"):
        cam.project([[0, 0, 1.0], [np.nan, 0, 1.0]])
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        cam.project([[1.0, 2.0]])
    with pytest.raises(ValueError, match="depth"):
        cam.unproject([320.0, 240.0], -1.0)
    with pytest.raises(ValueError, match="frame"):
        cam.project([0, 0, 1.0], frame="blender")
    with pytest.raises(ValueError, match="exactly one"):
        cam.project_world([0, 0, 1.0])
    with pytest.raises(ValueError, match="exactly one"):
        t = posekit.RigidTransform.identity()
        cam.project_world([0, 0, 1.0], world_from_cam=t, cam_from_world=t)
    with pytest.raises(TypeError, match="RigidTransform"):
        cam.project_world([0, 0, 1.0], world_from_cam=np.eye(4))
    with pytest.raises(ValueError, match="fx = 0"):
        Intrinsics(0.0, 500.0, 320.0, 240.0)
    with pytest.raises(ValueError, match="non-finite"):
        BrownConrady(np.inf)
    with pytest.raises(ValueError):
        Camera([[500.0, 0, 320], [1.0, 500, 240], [0, 0, 1]])  # K₁₀ ≠ 0
    with pytest.raises(TypeError, match="BrownConrady"):
        Camera(K(), [0.1, 0.0, 0.0, 0.0])
