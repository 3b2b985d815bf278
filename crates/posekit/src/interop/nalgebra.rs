//! Conversions with [nalgebra](https://nalgebra.rs)'s geometry types (feature `nalgebra`).
//!
//! | posekit | nalgebra | posekit → nalgebra | nalgebra → posekit |
//! |---|---|---|---|
//! | [`Quat<T>`] | `UnitQuaternion<T>` | `From`, bit for bit | `From`, bit for bit |
//! | [`Quat<T>`] | `Quaternion<T>` | `From`, bit for bit | `TryFrom` ([the interop rule](super)) |
//! | [`Rot3<T>`] | `Rotation3<T>` | `From`, bit for bit | `From`, bit for bit |
//! | [`Rot3<T>`] | `UnitQuaternion<T>` | `From` (Shepperd/Markley, ALGORITHMS.md A.1) | `From` (seed eq. 4.2, ≤ 2 ulp) |
//! | [`Quat<T>`] | `Rotation3<T>` | `From` (seed eq. 4.2) | `From` (Shepperd/Markley) |
//! | [`Rot3<T>`] | `Matrix3<T>` | `From`, bit for bit | `TryFrom` ([the interop rule](super)) |
//! | [`Pose3<A, B, T>`] | `Isometry3<T>` | `From`, bit for bit | `From`, bit for bit |
//! | [`Pose3<A, B, T>`] | `Matrix4<T>` (homogeneous, seed eq. 5.1) | `From` | `TryFrom` (last row exactly `[0, 0, 0, 1]`) |
//! | [`Pose3<A, B, T>`] | `Translation3<T>` | — | `From` (no rotation) |
//! | [`Rotation<A, B, T>`](crate::frames::Rotation) | `UnitQuaternion<T>` | `From`, bit for bit | `From`, bit for bit |
//! | [`Vector3<T>`] | `Vector3<T>`, `Translation3<T>` | `From` | `From` |
//! | [`Point3<F, T>`](crate::frames::Point3) | `Point3<T>` | `From` | `From` |
//!
//! nalgebra writes a quaternion scalar first in `Quaternion::new(w, i, j, k)` and stores it
//! scalar last (`coords = [i, j, k, w]`), as posekit does: the conversions copy the stored
//! components, so no convention can slip. A `UnitQuaternion` or a `Rotation3` is trusted to be
//! a rotation (nalgebra's own invariant, as posekit's): its bits are kept.
//!
//! ```
//! use nalgebra::{UnitQuaternion, Vector3 as NaVector3};
//! use posekit::{Quat, Rot3, Vector3};
//! let na_q = UnitQuaternion::from_scaled_axis(NaVector3::new(0.1, -0.2, 0.3));
//! let q = Quat::from(na_q);
//! assert_eq!(q.to_array(), [na_q.i, na_q.j, na_q.k, na_q.w]); // bit for bit
//! assert_eq!(UnitQuaternion::from(q), na_q);
//! let p = q * Vector3::new(1.0, 2.0, 3.0);
//! let na_p = na_q * NaVector3::new(1.0, 2.0, 3.0);
//! assert!((p - Vector3::from(na_p)).norm() < 1e-15);
//! // A general matrix is checked.
//! let m = nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
//! assert!(matches!(Rot3::try_from(m), Err(posekit::Error::NotRightHanded { .. })));
//! ```

use super::checked::{pose3_from_homogeneous_untrusted, quat_from_untrusted, rot3_from_untrusted};
use crate::frames::{Point3, Rotation};
use crate::linalg::Mat3;
use crate::{Error, Pose3, Quat, Real, Rot3, Vector3};
use ::nalgebra as na;

#[inline]
fn na_quaternion<T: Real>(q: Quat<T>) -> na::Quaternion<T> {
    na::Quaternion::new(q.w(), q.x(), q.y(), q.z())
}

#[inline]
fn na_unit<T: Real>(q: Quat<T>) -> na::UnitQuaternion<T> {
    na::Unit::new_unchecked(na_quaternion(q))
}

#[inline]
fn from_na_unit<T: Real>(q: &na::UnitQuaternion<T>) -> Quat<T> {
    let c = &q.as_ref().coords; // [i, j, k, w]
    Quat::from_xyzw_unchecked(c[0], c[1], c[2], c[3])
}

#[inline]
fn na_matrix3<T: Real>(m: Mat3<T>) -> na::Matrix3<T> {
    na::Matrix3::from_fn(|i, j| m[i][j])
}

#[inline]
fn rows_of<T: Real>(m: &na::Matrix3<T>) -> Mat3<T> {
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}

// --- quaternions ---------------------------------------------------------------------------

impl<T: Real> From<na::UnitQuaternion<T>> for Quat<T> {
    #[inline]
    fn from(q: na::UnitQuaternion<T>) -> Self {
        from_na_unit(&q)
    }
}

impl<T: Real> From<Quat<T>> for na::UnitQuaternion<T> {
    #[inline]
    fn from(q: Quat<T>) -> Self {
        na_unit(q)
    }
}

impl<T: Real> From<Quat<T>> for na::Quaternion<T> {
    #[inline]
    fn from(q: Quat<T>) -> Self {
        na_quaternion(q)
    }
}

impl<T: Real> TryFrom<na::Quaternion<T>> for Quat<T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotUnit`] (the [interop rule](super)).
    #[inline]
    fn try_from(q: na::Quaternion<T>) -> Result<Self, Error> {
        let c = &q.coords; // [i, j, k, w]
        quat_from_untrusted([c[0], c[1], c[2], c[3]])
    }
}

impl<A, B, T: Real> From<na::UnitQuaternion<T>> for Rotation<A, B, T> {
    #[inline]
    fn from(q: na::UnitQuaternion<T>) -> Self {
        Rotation::from_quat(from_na_unit(&q))
    }
}

impl<A, B, T: Real> From<Rotation<A, B, T>> for na::UnitQuaternion<T> {
    #[inline]
    fn from(r: Rotation<A, B, T>) -> Self {
        na_unit(r.quat())
    }
}

// --- rotation matrices ---------------------------------------------------------------------

impl<T: Real> From<na::Rotation3<T>> for Rot3<T> {
    #[inline]
    fn from(r: na::Rotation3<T>) -> Self {
        Rot3::from_rows_unchecked(rows_of(r.matrix()))
    }
}

impl<T: Real> From<Rot3<T>> for na::Rotation3<T> {
    #[inline]
    fn from(r: Rot3<T>) -> Self {
        na::Rotation3::from_matrix_unchecked(na_matrix3(r.to_rows()))
    }
}

impl<T: Real> From<na::UnitQuaternion<T>> for Rot3<T> {
    /// The matrix of the quaternion (seed eq. 4.2), as [`Rot3::from_quat`].
    #[inline]
    fn from(q: na::UnitQuaternion<T>) -> Self {
        Rot3::from_quat(from_na_unit(&q))
    }
}

impl<T: Real> From<Rot3<T>> for na::UnitQuaternion<T> {
    /// The quaternion of the matrix (Shepperd/Markley), as [`Rot3::to_quat`].
    #[inline]
    fn from(r: Rot3<T>) -> Self {
        na_unit(r.to_quat())
    }
}

impl<T: Real> From<na::Rotation3<T>> for Quat<T> {
    /// The quaternion of the matrix (Shepperd/Markley), as [`Rot3::to_quat`].
    #[inline]
    fn from(r: na::Rotation3<T>) -> Self {
        Rot3::from(r).to_quat()
    }
}

impl<T: Real> From<Quat<T>> for na::Rotation3<T> {
    /// The matrix of the quaternion (seed eq. 4.2), as [`Rot3::from_quat`].
    #[inline]
    fn from(q: Quat<T>) -> Self {
        Rot3::from_quat(q).into()
    }
}

impl<T: Real> From<Rot3<T>> for na::Matrix3<T> {
    #[inline]
    fn from(r: Rot3<T>) -> Self {
        na_matrix3(r.to_rows())
    }
}

impl<T: Real> TryFrom<na::Matrix3<T>> for Rot3<T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotRightHanded`], [`Error::NotOrthonormal`] (the
    /// [interop rule](super)).
    #[inline]
    fn try_from(m: na::Matrix3<T>) -> Result<Self, Error> {
        rot3_from_untrusted(rows_of(&m))
    }
}

// --- poses ---------------------------------------------------------------------------------

impl<A, B, T: Real> From<na::Isometry3<T>> for Pose3<A, B, T> {
    #[inline]
    fn from(iso: na::Isometry3<T>) -> Self {
        Pose3::from_parts(from_na_unit(&iso.rotation), iso.translation.vector.into())
    }
}

impl<A, B, T: Real> From<Pose3<A, B, T>> for na::Isometry3<T> {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        na::Isometry {
            rotation: na_unit(p.rotation()),
            translation: p.translation().into(),
        }
    }
}

impl<A, B, T: Real> From<na::Translation3<T>> for Pose3<A, B, T> {
    #[inline]
    fn from(t: na::Translation3<T>) -> Self {
        Pose3::from_translation(t.vector.into())
    }
}

impl<A, B, T: Real> From<Pose3<A, B, T>> for na::Matrix4<T> {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        let h = p.to_homogeneous();
        na::Matrix4::from_fn(|i, j| h[i][j])
    }
}

impl<A, B, T: Real> TryFrom<na::Matrix4<T>> for Pose3<A, B, T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NotHomogeneous`] unless the last row is exactly `[0, 0, 0, 1]`;
    /// [`Error::NonFinite`]; the rotation block's errors (the [interop rule](super)).
    #[inline]
    fn try_from(m: na::Matrix4<T>) -> Result<Self, Error> {
        pose3_from_homogeneous_untrusted(core::array::from_fn(|i| {
            core::array::from_fn(|j| m[(i, j)])
        }))
    }
}

// --- vectors and points --------------------------------------------------------------------

impl<T: Real> From<na::Vector3<T>> for Vector3<T> {
    #[inline]
    fn from(v: na::Vector3<T>) -> Self {
        Vector3::new(v[0], v[1], v[2])
    }
}

impl<T: Real> From<Vector3<T>> for na::Vector3<T> {
    #[inline]
    fn from(v: Vector3<T>) -> Self {
        na::Vector3::new(v.x, v.y, v.z)
    }
}

impl<T: Real> From<na::Translation3<T>> for Vector3<T> {
    #[inline]
    fn from(t: na::Translation3<T>) -> Self {
        t.vector.into()
    }
}

impl<T: Real> From<Vector3<T>> for na::Translation3<T> {
    #[inline]
    fn from(v: Vector3<T>) -> Self {
        na::Translation { vector: v.into() }
    }
}

impl<F, T: Real> From<na::Point3<T>> for Point3<F, T> {
    #[inline]
    fn from(p: na::Point3<T>) -> Self {
        Point3::from_coords(p.coords.into())
    }
}

impl<F, T: Real> From<Point3<F, T>> for na::Point3<T> {
    #[inline]
    fn from(p: Point3<F, T>) -> Self {
        na::Point3::from(na::Vector3::from(p.coords()))
    }
}
