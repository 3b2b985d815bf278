//! `posekit.so3` and `posekit.se3`: the Lie-group functions of SO(3) and SE(3) (posekit's
//! `so3::lie` and `se3::lie`, \[Sola18\]) on batches of numpy arrays.
//!
//! Every function takes arrays with any leading batch shape, `(..., 3)` / `(..., 6)`
//! tangents and `(..., 3, 3)` / `(..., 4, 4)` matrices, and returns float64 arrays of the same
//! batch shape (or a `Rotation` / `RigidTransform` of it). The SE(3) tangent is posekit's
//! `[ρ, φ]`, translation part first (SciPy's `exp_coords` are `[φ, ρ]`). Non-finite input
//! raises `ValueError` naming the (flat) index of the first bad item.

use crate::convert::{
    broadcast_shapes, check_finite, data, data_mut, f64_array, fmt_shape, map_infallible,
    map_items, new_array, shape_of, try_map_broadcast, type_error, value_error, with_tail, Input,
};
use crate::rigid::{finite_pose, pose, put_pose, RigidTransform};
use crate::rotation::{put_quat, quat, Rotation};
use numpy::PyArrayDyn;
use posekit::so3::lie as so3;
use posekit::{Error, Pose3, Quat, Vector3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

// ---------------------------------------------------------------------------------------
// Arguments
// ---------------------------------------------------------------------------------------

/// A float64 array whose shape ends with `tail`, and its batch shape (the rest).
fn read_items<'py>(
    obj: &Bound<'py, PyAny>,
    tail: &[usize],
    name: &str,
) -> PyResult<(Input<'py>, Vec<usize>)> {
    let a = f64_array(obj)?;
    let shape = shape_of(&a);
    let k = tail.len();
    if shape.len() < k || shape[shape.len() - k..] != *tail {
        let want: Vec<String> = tail.iter().map(usize::to_string).collect();
        return Err(PyValueError::new_err(format!(
            "Expected `{name}` to have shape (..., {}), got {}.",
            want.join(", "),
            fmt_shape(&shape)
        )));
    }
    Ok((a, shape[..shape.len() - k].to_vec()))
}

/// `obj` as a `Rotation`, or a `TypeError` naming the argument.
pub(crate) fn rotation_arg<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
    name: &str,
) -> PyResult<&'a Bound<'py, Rotation>> {
    obj.cast::<Rotation>().map_err(|_| {
        type_error(format!(
            "Expected `{name}` to be a `Rotation` instance, got {}.",
            type_name(obj)
        ))
    })
}

/// `obj` as a `RigidTransform`, or a `TypeError` naming the argument.
pub(crate) fn transform_arg<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
    name: &str,
) -> PyResult<&'a Bound<'py, RigidTransform>> {
    obj.cast::<RigidTransform>().map_err(|_| {
        type_error(format!(
            "Expected `{name}` to be a `RigidTransform` instance, got {}.",
            type_name(obj)
        ))
    })
}

/// The type of `obj` as Python prints it.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .str()
        .map(|s| s.to_string())
        .unwrap_or_default()
}

/// Runs a fallible map from `(..., iw)` items to a new array of `batch + tail`.
fn map_new<'py, F>(
    py: Python<'py>,
    input: &[f64],
    iw: usize,
    batch: &[usize],
    tail: &[usize],
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(&[f64], &mut [f64]) -> Result<(), Error> + Sync + Send,
{
    let mut out = new_array(py, &with_tail(batch, tail));
    let count = batch.iter().product();
    map_items(py, input, iw, data_mut(&mut out), tail.iter().product(), f)
        .map_err(|(i, e)| value_error(e, i, count))?;
    Ok(out)
}

/// Copies a row-major R×C matrix into an output item.
fn put_matrix<const R: usize, const C: usize>(m: &[[f64; C]; R], o: &mut [f64]) {
    o.copy_from_slice(m.as_flattened());
}

/// The error of an inverse Jacobian that overflowed: θ at (or rounding-close to) 2πk.
const SINGULAR: Error = Error::Degenerate {
    what: "the inverse Jacobian is singular at rotation angles 2πk, k ≠ 0",
};

/// `Err(SINGULAR)` where the rotation angle θ = |φ| is within rounding of 2πk, k ≥ 1
/// (cot(θ/2) has a pole there: what the formula returns is rounding noise of size
/// 1/(θ − 2πk), e.g. −2.6e16 at θ = 2π), or where an entry is not finite.
fn check_singular(phi: Vector3, o: &[f64]) -> Result<(), Error> {
    let theta = phi.norm();
    let k = (theta / std::f64::consts::TAU).round();
    if k >= 1.0 && (theta - k * std::f64::consts::TAU).abs() <= 64.0 * f64::EPSILON * theta {
        return Err(SINGULAR);
    }
    if o.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SINGULAR)
    }
}

/// `Err` unless the 3×3 block (row-major, row stride `stride`) is skew-symmetric to
/// rounding: |Mᵢⱼ + Mⱼᵢ| and |Mᵢᵢ| ≤ 64 ε max|M| (vee of anything else would silently drop
/// its symmetric part).
fn check_skew(m: &[f64], stride: usize) -> Result<(), Error> {
    let at = |i: usize, j: usize| m[i * stride + j];
    let scale = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| at(i, j).abs())
        .fold(0.0, f64::max);
    let tol = 64.0 * f64::EPSILON * scale;
    for i in 0..3 {
        for j in i..3 {
            if (at(i, j) + at(j, i)).abs() > tol {
                return Err(Error::Degenerate {
                    what: "the matrix is not skew-symmetric (M + Mᵀ ≠ 0): not the hat of a \
                           tangent vector",
                });
            }
        }
    }
    Ok(())
}

#[inline]
fn vec3(s: &[f64]) -> Vector3 {
    Vector3::new(s[0], s[1], s[2])
}

#[inline]
fn tau6(s: &[f64]) -> [f64; 6] {
    [s[0], s[1], s[2], s[3], s[4], s[5]]
}

/// A 3-vector function of a tangent `(..., 3)`, as a `(..., 3, 3)` array (finite input
/// checked first; with `singular` the output is checked too).
fn so3_matrix_fn<'py>(
    py: Python<'py>,
    phi: &Bound<'py, PyAny>,
    singular: bool,
    f: fn(Vector3) -> [[f64; 3]; 3],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = read_items(phi, &[3], "rotvec")?;
    check_finite(data(&a), 3, "rotation vector")?;
    map_new(py, data(&a), 3, &batch, &[3, 3], move |x, o| {
        put_matrix(&f(vec3(x)), o);
        if singular {
            check_singular(vec3(x), o)
        } else {
            Ok(())
        }
    })
}

/// The SE(3) analogue of [`so3_matrix_fn`]: `(..., 6)` → `(..., 6, 6)`.
fn se3_matrix_fn<'py>(
    py: Python<'py>,
    tau: &Bound<'py, PyAny>,
    singular: bool,
    f: fn([f64; 6]) -> [[f64; 6]; 6],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = read_items(tau, &[6], "tangent")?;
    check_finite(data(&a), 6, "tangent")?;
    map_new(py, data(&a), 6, &batch, &[6, 6], move |x, o| {
        put_matrix(&f(tau6(x)), o);
        if singular {
            check_singular(vec3(&x[3..]), o)
        } else {
            Ok(())
        }
    })
}

// ---------------------------------------------------------------------------------------
// SO(3)
// ---------------------------------------------------------------------------------------

/// `so3.exp(rotvec)`: the rotations `Exp(φ)` of rotation vectors `(..., 3)`.
#[pyfunction]
#[pyo3(name = "exp")]
fn so3_exp(py: Python<'_>, rotvec: &Bound<'_, PyAny>) -> PyResult<Rotation> {
    let (a, batch) = read_items(rotvec, &[3], "rotvec")?;
    check_finite(data(&a), 3, "rotation vector")?;
    Rotation::build(py, &batch, data(&a), 3, |x, o| {
        put_quat(Quat::exp(vec3(x)), o);
        Ok(())
    })
}

/// `so3.log(rotation)`: the rotation vectors `Log(R)` `(..., 3)`, angle in [0, π].
#[pyfunction]
#[pyo3(name = "log")]
fn so3_log<'py>(
    py: Python<'py>,
    rotation: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let r = rotation_arg(rotation, "rotation")?.get();
    let mut out = new_array(py, &with_tail(&r.batch(py), &[3]));
    map_infallible(py, &r.quats(py), 4, data_mut(&mut out), 3, |x, o| {
        let v = quat(x).log();
        o.copy_from_slice(&[v.x, v.y, v.z]);
    });
    Ok(out)
}

/// `so3.hat(rotvec)`: the skew-symmetric matrices `[φ]×` `(..., 3, 3)`.
#[pyfunction]
#[pyo3(name = "hat")]
fn so3_hat<'py>(
    py: Python<'py>,
    rotvec: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    so3_matrix_fn(py, rotvec, false, so3::hat)
}

/// `so3.vee(matrix)`: the vectors of the skew-symmetric parts of `(..., 3, 3)` matrices.
#[pyfunction]
#[pyo3(name = "vee")]
fn so3_vee<'py>(
    py: Python<'py>,
    matrix: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = read_items(matrix, &[3, 3], "matrix")?;
    check_finite(data(&a), 9, "matrix")?;
    map_new(py, data(&a), 9, &batch, &[3], |x, o| {
        check_skew(x, 3)?;
        let v = so3::vee([[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]]);
        o.copy_from_slice(&[v.x, v.y, v.z]);
        Ok(())
    })
}

/// `so3.right_jacobian(rotvec)`: `Jr(φ)` `(..., 3, 3)`.
#[pyfunction]
#[pyo3(name = "right_jacobian")]
fn so3_right_jacobian<'py>(
    py: Python<'py>,
    rotvec: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    so3_matrix_fn(py, rotvec, false, so3::right_jacobian)
}

/// `so3.left_jacobian(rotvec)`: `Jl(φ)` `(..., 3, 3)`.
#[pyfunction]
#[pyo3(name = "left_jacobian")]
fn so3_left_jacobian<'py>(
    py: Python<'py>,
    rotvec: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    so3_matrix_fn(py, rotvec, false, so3::left_jacobian)
}

/// `so3.right_jacobian_inv(rotvec)`: `Jr⁻¹(φ)` `(..., 3, 3)`.
#[pyfunction]
#[pyo3(name = "right_jacobian_inv")]
fn so3_right_jacobian_inv<'py>(
    py: Python<'py>,
    rotvec: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    so3_matrix_fn(py, rotvec, true, so3::right_jacobian_inv)
}

/// `so3.left_jacobian_inv(rotvec)`: `Jl⁻¹(φ)` `(..., 3, 3)`.
#[pyfunction]
#[pyo3(name = "left_jacobian_inv")]
fn so3_left_jacobian_inv<'py>(
    py: Python<'py>,
    rotvec: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    so3_matrix_fn(py, rotvec, true, so3::left_jacobian_inv)
}

/// `so3.adjoint(rotation)`: `Ad(R) = R` `(..., 3, 3)`.
#[pyfunction]
#[pyo3(name = "adjoint")]
fn so3_adjoint<'py>(
    py: Python<'py>,
    rotation: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let r = rotation_arg(rotation, "rotation")?.get();
    let mut out = new_array(py, &with_tail(&r.batch(py), &[3, 3]));
    map_infallible(py, &r.quats(py), 4, data_mut(&mut out), 9, |x, o| {
        put_matrix(&quat(x).adjoint(), o);
    });
    Ok(out)
}

/// `so3.rplus(rotation, rotvec)`: `R ∘ Exp(φ)` (batch shapes broadcast).
#[pyfunction]
#[pyo3(name = "rplus")]
fn so3_rplus(
    py: Python<'_>,
    rotation: &Bound<'_, PyAny>,
    rotvec: &Bound<'_, PyAny>,
) -> PyResult<Rotation> {
    let r = rotation_arg(rotation, "rotation")?.get();
    let (a, tb) = read_items(rotvec, &[3], "rotvec")?;
    check_finite(data(&a), 3, "rotation vector")?;
    let rb = r.batch(py);
    let batch = broadcast(&rb, &tb)?;
    let mut out = new_array(py, &with_tail(&batch, &[4]));
    let _ = try_map_broadcast::<std::convert::Infallible, _>(
        py,
        (&r.quats(py), &rb, 4),
        (data(&a), &tb, 3),
        data_mut(&mut out),
        &batch,
        4,
        |q, v, o| {
            put_quat(quat(q).rplus(vec3(v)), o);
            Ok(())
        },
    );
    Ok(Rotation::wrap(out))
}

/// `so3.rminus(a, b)`: `a ⊖ b = Log(b⁻¹ ∘ a)` `(..., 3)` (batch shapes broadcast).
#[pyfunction]
#[pyo3(name = "rminus")]
fn so3_rminus<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let ra = rotation_arg(a, "a")?.get();
    let rb = rotation_arg(b, "b")?.get();
    let (sa, sb) = (ra.batch(py), rb.batch(py));
    let batch = broadcast(&sa, &sb)?;
    let mut out = new_array(py, &with_tail(&batch, &[3]));
    let _ = try_map_broadcast::<std::convert::Infallible, _>(
        py,
        (&ra.quats(py), &sa, 4),
        (&rb.quats(py), &sb, 4),
        data_mut(&mut out),
        &batch,
        3,
        |x, y, o| {
            let v = quat(x).rminus(quat(y));
            o.copy_from_slice(&[v.x, v.y, v.z]);
            Ok(())
        },
    );
    Ok(out)
}

/// The broadcast batch shape, or numpy's error.
fn broadcast(a: &[usize], b: &[usize]) -> PyResult<Vec<usize>> {
    broadcast_shapes(a, b).ok_or_else(|| {
        PyValueError::new_err(format!(
            "shape mismatch: batch shapes {} and {} cannot be broadcast to a single shape.",
            fmt_shape(a),
            fmt_shape(b)
        ))
    })
}

// ---------------------------------------------------------------------------------------
// SE(3)
// ---------------------------------------------------------------------------------------

/// `se3.exp(tangent)`: the transforms `Exp([ρ, φ])` of tangents `(..., 6)`.
#[pyfunction]
#[pyo3(name = "exp")]
fn se3_exp(py: Python<'_>, tangent: &Bound<'_, PyAny>) -> PyResult<RigidTransform> {
    let (a, batch) = read_items(tangent, &[6], "tangent")?;
    check_finite(data(&a), 6, "tangent")?;
    RigidTransform::build(py, &batch, data(&a), 6, |x, o| {
        put_pose(finite_pose(Pose3::exp(tau6(x)))?, o);
        Ok(())
    })
}

/// `se3.log(transform)`: the tangents `[ρ, φ]` `(..., 6)`.
#[pyfunction]
#[pyo3(name = "log")]
fn se3_log<'py>(
    py: Python<'py>,
    transform: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let t = transform_arg(transform, "transform")?.get();
    let mut out = new_array(py, &with_tail(&t.batch(py), &[6]));
    map_infallible(py, &t.items(py), 7, data_mut(&mut out), 6, |x, o| {
        o.copy_from_slice(&pose(x).log());
    });
    Ok(out)
}

/// `se3.hat(tangent)`: the twist matrices `[[hat(φ), ρ], [0, 0]]` `(..., 4, 4)`.
#[pyfunction]
#[pyo3(name = "hat")]
fn se3_hat<'py>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = read_items(tangent, &[6], "tangent")?;
    check_finite(data(&a), 6, "tangent")?;
    map_new(py, data(&a), 6, &batch, &[4, 4], |x, o| {
        put_matrix(&posekit::se3::hat(tau6(x)), o);
        Ok(())
    })
}

/// `se3.vee(matrix)`: the tangents `[ρ, φ]` `(..., 6)` of `(..., 4, 4)` twist matrices.
#[pyfunction]
#[pyo3(name = "vee")]
fn se3_vee<'py>(
    py: Python<'py>,
    matrix: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = read_items(matrix, &[4, 4], "matrix")?;
    check_finite(data(&a), 16, "matrix")?;
    map_new(py, data(&a), 16, &batch, &[6], |x, o| {
        check_skew(x, 4)?;
        if x[12..] != [0.0; 4] {
            return Err(Error::Degenerate {
                what: "the last row of a twist matrix must be [0, 0, 0, 0]",
            });
        }
        let m = [
            [x[0], x[1], x[2], x[3]],
            [x[4], x[5], x[6], x[7]],
            [x[8], x[9], x[10], x[11]],
            [x[12], x[13], x[14], x[15]],
        ];
        o.copy_from_slice(&posekit::se3::vee(m));
        Ok(())
    })
}

/// `se3.right_jacobian(tangent)`: `Jr([ρ, φ])` `(..., 6, 6)`.
#[pyfunction]
#[pyo3(name = "right_jacobian")]
fn se3_right_jacobian<'py>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    se3_matrix_fn(py, tangent, false, <Pose3>::right_jacobian)
}

/// `se3.left_jacobian(tangent)`: `Jl([ρ, φ])` `(..., 6, 6)`.
#[pyfunction]
#[pyo3(name = "left_jacobian")]
fn se3_left_jacobian<'py>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    se3_matrix_fn(py, tangent, false, <Pose3>::left_jacobian)
}

/// `se3.right_jacobian_inv(tangent)`: `Jr⁻¹([ρ, φ])` `(..., 6, 6)`.
#[pyfunction]
#[pyo3(name = "right_jacobian_inv")]
fn se3_right_jacobian_inv<'py>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    se3_matrix_fn(py, tangent, true, <Pose3>::right_jacobian_inv)
}

/// `se3.left_jacobian_inv(tangent)`: `Jl⁻¹([ρ, φ])` `(..., 6, 6)`.
#[pyfunction]
#[pyo3(name = "left_jacobian_inv")]
fn se3_left_jacobian_inv<'py>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    se3_matrix_fn(py, tangent, true, <Pose3>::left_jacobian_inv)
}

/// `se3.adjoint(transform)`: `Ad(T) = [[R, [t]× R], [0, R]]` `(..., 6, 6)`.
#[pyfunction]
#[pyo3(name = "adjoint")]
fn se3_adjoint<'py>(
    py: Python<'py>,
    transform: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let t = transform_arg(transform, "transform")?.get();
    let mut out = new_array(py, &with_tail(&t.batch(py), &[6, 6]));
    map_infallible(py, &t.items(py), 7, data_mut(&mut out), 36, |x, o| {
        put_matrix(&pose(x).adjoint(), o);
    });
    Ok(out)
}

/// `se3.rplus(transform, tangent)`: `T ∘ Exp([ρ, φ])` (batch shapes broadcast).
#[pyfunction]
#[pyo3(name = "rplus")]
fn se3_rplus(
    py: Python<'_>,
    transform: &Bound<'_, PyAny>,
    tangent: &Bound<'_, PyAny>,
) -> PyResult<RigidTransform> {
    let t = transform_arg(transform, "transform")?.get();
    let (a, ab) = read_items(tangent, &[6], "tangent")?;
    check_finite(data(&a), 6, "tangent")?;
    let tb = t.batch(py);
    let batch = broadcast(&tb, &ab)?;
    let mut out = new_array(py, &with_tail(&batch, &[7]));
    let _ = try_map_broadcast::<std::convert::Infallible, _>(
        py,
        (&t.items(py), &tb, 7),
        (data(&a), &ab, 6),
        data_mut(&mut out),
        &batch,
        7,
        |p, v, o| {
            put_pose(pose(p).rplus(tau6(v)), o);
            Ok(())
        },
    );
    Ok(RigidTransform::wrap(out))
}

/// `se3.rminus(a, b)`: `a ⊖ b = Log(b⁻¹ ∘ a)` `(..., 6)` (batch shapes broadcast).
#[pyfunction]
#[pyo3(name = "rminus")]
fn se3_rminus<'py>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let ta = transform_arg(a, "a")?.get();
    let tb = transform_arg(b, "b")?.get();
    let (sa, sb) = (ta.batch(py), tb.batch(py));
    let batch = broadcast(&sa, &sb)?;
    let mut out = new_array(py, &with_tail(&batch, &[6]));
    let _ = try_map_broadcast::<std::convert::Infallible, _>(
        py,
        (&ta.items(py), &sa, 7),
        (&tb.items(py), &sb, 7),
        data_mut(&mut out),
        &batch,
        6,
        |x, y, o| {
            o.copy_from_slice(&pose(x).rminus(pose(y)));
            Ok(())
        },
    );
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Registration
// ---------------------------------------------------------------------------------------

/// The submodules `_posekit.so3` and `_posekit.se3` (re-exported as `posekit.so3` and
/// `posekit.se3` by the pure-Python modules of those names).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    let so3m = PyModule::new(py, "so3")?;
    so3m.add_function(wrap_pyfunction!(so3_exp, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_log, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_hat, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_vee, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_right_jacobian, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_left_jacobian, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_right_jacobian_inv, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_left_jacobian_inv, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_adjoint, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_rplus, &so3m)?)?;
    so3m.add_function(wrap_pyfunction!(so3_rminus, &so3m)?)?;
    m.add_submodule(&so3m)?;

    let se3m = PyModule::new(py, "se3")?;
    se3m.add_function(wrap_pyfunction!(se3_exp, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_log, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_hat, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_vee, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_right_jacobian, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_left_jacobian, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_right_jacobian_inv, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_left_jacobian_inv, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_adjoint, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_rplus, &se3m)?)?;
    se3m.add_function(wrap_pyfunction!(se3_rminus, &se3m)?)?;
    m.add_submodule(&se3m)?;
    Ok(())
}
