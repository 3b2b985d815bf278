//! Davenport angles (rotations about three arbitrary axes, consecutive ones orthogonal),
//! for `Rotation.from_davenport` / `as_davenport`. posekit's core has Euler angles only;
//! this is the generalisation SciPy uses (Bernardes & Viollet 2022, §3), with posekit's
//! gimbal-lock test (the lost pair below half an ulp, not SciPy's 1e-7 band).

use crate::convert::{data, shape_of, Input};
use posekit::{AxisAngle, Error, Quat, Vector3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use std::f64::consts::PI;

/// `"e"`/`"extrinsic"` → true, `"i"`/`"intrinsic"` → false.
pub(crate) fn parse_order(order: &str) -> PyResult<bool> {
    match order {
        "e" | "extrinsic" => Ok(true),
        "i" | "intrinsic" => Ok(false),
        _ => Err(PyValueError::new_err(format!(
            "order should be 'e'/'extrinsic' for extrinsic sequences or 'i'/'intrinsic' for \
             intrinsic sequences, got {order}"
        ))),
    }
}

/// The axes `(3,)` or `(k, 3)`, normalised and checked (consecutive ones orthogonal to
/// 1e-7, as SciPy); `exactly_three` for `as_davenport`.
pub(crate) fn parse_axes(a: &Input<'_>, exactly_three: bool) -> PyResult<Vec<Vector3>> {
    let shape = shape_of(a);
    if shape.last() != Some(&3) {
        return Err(PyValueError::new_err("Axes must be vectors of length 3."));
    }
    let k = if shape.len() == 1 { 1 } else { shape[0] };
    if shape.len() > 2 {
        return Err(PyValueError::new_err(
            "Expected `axes` to be (3,) or (k, 3): one set of axes for all rotations.",
        ));
    }
    if exactly_three && k != 3 {
        return Err(PyValueError::new_err(format!(
            "Expected 3 axes, got {}.",
            crate::convert::fmt_shape(&shape)
        )));
    }
    axes_from(data(a), k)
}

/// Per-rotation axes `(..., k, 3)` (SciPy 1.17's `from_davenport`): the batch shape, `k`,
/// and every set normalised and checked, back to back (`3k` values per set).
pub(crate) fn parse_axes_batch(a: &Input<'_>) -> PyResult<(Vec<usize>, usize, Vec<f64>)> {
    let shape = shape_of(a);
    if shape.last() != Some(&3) {
        return Err(PyValueError::new_err("Axes must be vectors of length 3."));
    }
    let k = shape[shape.len() - 2];
    let mut flat = Vec::with_capacity(data(a).len());
    for set in data(a).chunks_exact(3 * k.max(1)) {
        for v in axes_from(set, k)? {
            flat.extend_from_slice(&[v.x, v.y, v.z]);
        }
    }
    Ok((shape[..shape.len() - 2].to_vec(), k, flat))
}

/// `k` axes from `3k` values: normalised, consecutive ones orthogonal.
fn axes_from(values: &[f64], k: usize) -> PyResult<Vec<Vector3>> {
    if !(1..=3).contains(&k) {
        return Err(PyValueError::new_err(format!(
            "Expected up to 3 axes, got {k}"
        )));
    }
    let axes: Vec<Vector3> = values
        .chunks_exact(3)
        .map(|x| Vector3::new(x[0], x[1], x[2]).normalized())
        .collect::<Result<_, Error>>()
        .map_err(|e| PyValueError::new_err(format!("invalid axis: {e}")))?;
    if axes.windows(2).any(|w| w[0].dot(w[1]).abs() > 1e-7) {
        return Err(PyValueError::new_err(
            "Consecutive axes must be orthogonal.",
        ));
    }
    Ok(axes)
}

/// The rotation of `angles[i] · unit` about `axes[i]`, composed in order (extrinsic: each
/// about the fixed axes, `q = q_k ⋯ q_1`; intrinsic: about the moving ones, `q = q_1 ⋯ q_k`).
pub(crate) fn to_quat(
    axes: &[Vector3],
    extrinsic: bool,
    angles: &[f64],
    unit: f64,
) -> Result<Quat, Error> {
    let mut q = Quat::IDENTITY;
    for (axis, &angle) in axes.iter().zip(angles) {
        let qi = AxisAngle::new(*axis, angle * unit)?.to_quat();
        q = if extrinsic { qi * q } else { q * qi };
    }
    Quat::from_array(q.to_array())
}

fn wrap(a: f64) -> f64 {
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

/// The three Davenport angles of `q` about `axes` (first and third in (−π, π]), and whether
/// it is at gimbal lock (third angle then 0).
pub(crate) fn from_quat(axes: &[Vector3], extrinsic: bool, q: Quat) -> ([f64; 3], bool) {
    let (mut n1, mut n2, mut n3) = (axes[0], axes[1], axes[2]);
    if !extrinsic {
        std::mem::swap(&mut n1, &mut n3);
    }
    let mut n_cross = n1.cross(n2);
    let mut lambda = n3.dot(n_cross).atan2(n3.dot(n1));
    let flipped = lambda < 0.0;
    if flipped {
        n2 = -n2;
        lambda = -lambda;
        n_cross = -n_cross;
    }
    let (s, c) = (lambda / 2.0).sin_cos();
    let ql = Quat::from_xyzw_unchecked(s * n2.x, s * n2.y, s * n2.z, c);
    let t = ql * q;
    let v = t.vector();
    let (a, b, c, d) = (t.w(), v.dot(n1), v.dot(n2), v.dot(n_cross));
    let ab = a.hypot(b);
    let cd = c.hypot(d);
    let half_sum = b.atan2(a);
    let half_diff = d.atan2(c);
    let tiny = f64::EPSILON * 0.5 * ab.hypot(cd);
    let (first, third) = if extrinsic { (0, 2) } else { (2, 0) };
    let mut angles = [0.0; 3];
    let lock = cd <= tiny || ab <= tiny;
    if cd <= tiny {
        angles[0] = 2.0 * half_sum;
    } else if ab <= tiny {
        angles[0] = 2.0 * half_diff * if extrinsic { -1.0 } else { 1.0 };
    } else {
        angles[first] = half_sum - half_diff;
        angles[third] = half_sum + half_diff;
    }
    angles[1] = 2.0 * cd.atan2(ab) - lambda;
    if flipped {
        angles[1] = -angles[1];
    }
    (angles.map(wrap), lock)
}
