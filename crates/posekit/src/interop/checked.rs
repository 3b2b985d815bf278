//! The one rule for values from sources that do not promise a rotation (the table of the
//! [`interop`](super) module), shared by every feature.
// Each feature uses some of these helpers; with all of them on, all are used.
#![cfg_attr(
    not(all(
        feature = "mint",
        feature = "nalgebra",
        feature = "glam",
        feature = "serde",
        feature = "bytemuck"
    )),
    allow(dead_code)
)]

use crate::linalg::Mat3;
use crate::{Error, Pose3, Quat, Real, Rot2, Rot3, Vector3, DEFAULT_ORTHONORMAL_TOLERANCE};

/// Below this deviation a value is a unit quaternion (a rotation matrix) up to its rounding:
/// the level of `Rot3`'s own validation.
pub(crate) fn rounding_level<T: Real>() -> T {
    T::from_f64(16.0) * T::EPSILON
}

/// The deviation `|‖v‖² − 1|` of components that should have unit norm (a quaternion, a
/// 2D rotation's `[cos, sin]`, an axis), or the error for a non-finite one. A huge input
/// overflows to an infinite deviation, which is refused like any other.
pub(crate) fn unit_deviation<T: Real>(v: &[T], what: &'static str) -> Result<T, Error> {
    if !v.iter().all(|c| c.is_finite()) {
        return Err(Error::NonFinite { what });
    }
    Ok((v.iter().fold(T::ZERO, |s, &c| s + c * c) - T::ONE).abs())
}

/// How a value of deviation `deviation` from unit norm is taken (the table of the module):
/// `Ok(true)` as it is, `Ok(false)` normalised, or [`Error::NotUnit`].
pub(crate) fn check_unit<T: Real>(deviation: T, what: &'static str) -> Result<bool, Error> {
    if deviation <= rounding_level::<T>() {
        Ok(true)
    } else if deviation <= T::from_f64(DEFAULT_ORTHONORMAL_TOLERANCE) {
        Ok(false)
    } else {
        Err(Error::NotUnit {
            what,
            deviation: deviation.to_f64(),
            tolerance: DEFAULT_ORTHONORMAL_TOLERANCE,
        })
    }
}

/// The rotation of a quaternion `[x, y, z, w]` from a source that does not promise a unit
/// norm (the table of the module).
pub(crate) fn quat_from_untrusted<T: Real>(q: [T; 4]) -> Result<Quat<T>, Error> {
    let deviation = unit_deviation(&q, "quaternion")?;
    if check_unit(deviation, "quaternion")? {
        Ok(Quat::from_xyzw_unchecked(q[0], q[1], q[2], q[3]))
    } else {
        Quat::from_array(q)
    }
}

/// The rotation of a matrix (rows) from a source that does not promise a rotation (the
/// table of the module): as it is at rounding level, else [`Rot3::from_rows`].
pub(crate) fn rot3_from_untrusted<T: Real>(rows: Mat3<T>) -> Result<Rot3<T>, Error> {
    let r = Rot3::from_rows_unchecked(rows);
    let finite = rows.iter().flatten().all(|v| v.is_finite());
    if finite && r.determinant() > T::ZERO && r.orthonormality_error() <= rounding_level::<T>() {
        Ok(r)
    } else {
        Rot3::from_rows(rows)
    }
}

/// The 2D rotation of `[cos, sin]` from a source that does not promise a unit norm.
pub(crate) fn rot2_from_untrusted<T: Real>(cos: T, sin: T) -> Result<Rot2<T>, Error> {
    let deviation = unit_deviation(&[cos, sin], "2D rotation")?;
    if check_unit(deviation, "2D rotation")? {
        Ok(Rot2::from_cos_sin_unchecked(cos, sin))
    } else {
        Rot2::from_cos_sin(cos, sin)
    }
}

/// The pose of a 3×4 matrix `[R | t]` (rows) from a source that does not promise a rigid
/// transform: `R` as [`rot3_from_untrusted`], `t` finite.
pub(crate) fn pose3_from_untrusted<A, B, T: Real>(
    rows: [[T; 4]; 3],
) -> Result<Pose3<A, B, T>, Error> {
    let r = rot3_from_untrusted(rows.map(|row| [row[0], row[1], row[2]]))?;
    let t = Vector3::new(rows[0][3], rows[1][3], rows[2][3]);
    if !t.is_finite() {
        return Err(Error::NonFinite {
            what: "translation",
        });
    }
    Ok(Pose3::from_rot3(r, t))
}

/// The pose of a homogeneous 4×4 matrix (rows): the last row must be exactly `[0, 0, 0, 1]`
/// (as [`Pose3::from_homogeneous`]), the rest as [`pose3_from_untrusted`].
pub(crate) fn pose3_from_homogeneous_untrusted<A, B, T: Real>(
    m: [[T; 4]; 4],
) -> Result<Pose3<A, B, T>, Error> {
    let (z, o) = (T::ZERO, T::ONE);
    if !m[3].iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "homogeneous matrix",
        });
    }
    if m[3] != [z, z, z, o] {
        return Err(Error::NotHomogeneous);
    }
    pose3_from_untrusted([m[0], m[1], m[2]])
}
