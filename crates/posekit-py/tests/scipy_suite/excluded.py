"""The tests of SciPy 1.17.1's ``scipy/spatial/transform/tests`` that are not run against
posekit, each with why: they test SciPy's internals (its private backends and helper
functions, which posekit neither has nor replaces) or array-API backends other than NumPy.
Every other test of the suite runs, with SciPy's classes swapped for posekit's
(``posekit_swap.py``), and must pass. Keys are ``file::test`` (all parametrizations).
"""

EXCLUDED = {
    "test_rotation.py::test_cython_backend_selection":
        "SciPy internal: asserts which of SciPy's two backends (Cython or array-API) "
        "`Rotation._backend` is for 1-D and 3-D input; posekit has one Rust backend",
    "test_rotation_spline.py::test_angular_rate_to_rotvec_conversions":
        "SciPy internal: tests the private helpers _angular_rate_to_rotvec_dot_matrix and "
        "_rotvec_dot_to_angular_rate_matrix of scipy.spatial.transform._rotation_spline, "
        "not RotationSpline",
    "test_rotation_spline.py::test_angular_rate_nonlinear_term":
        "SciPy internal: tests the private helper _angular_acceleration_nonlinear_term",
    "test_rotation_spline.py::test_create_block_3_diagonal_matrix":
        "SciPy internal: tests the private helper _create_block_3_diagonal_matrix",
    "test_rigid_transform.py::test_normalize_dual_quaternion":
        "SciPy internal: tests the private helper normalize_dual_quaternion of "
        "scipy.spatial.transform._rigid_transform (posekit's normalisation is tested through "
        "RigidTransform.from_dual_quat in test_from_dual_quat)",
    "test_rotation_spline.py::test_xp_errors":
        "array-API backends other than NumPy: SciPy itself skips it for NumPy "
        "(skip_xp_backends('numpy')); it checks that non-NumPy arrays come back as NumPy",
}
