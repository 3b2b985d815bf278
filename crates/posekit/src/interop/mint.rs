//! Conversions with [mint](https://docs.rs/mint)'s interchange types (feature `mint`),
//! which glam, nalgebra, cgmath and ultraviolet all accept.
//!
//! | posekit | mint | posekit → mint | mint → posekit |
//! |---|---|---|---|
//! | [`Quat<T>`] | `Quaternion<T>` (`v` = x, y, z; `s` = w) | `From`, bit for bit | `TryFrom` ([the interop rule](super)) |
//! | [`Rot3<T>`] | `RowMatrix3<T>`, `ColumnMatrix3<T>` | `From`, bit for bit | `TryFrom` ([the interop rule](super)) |
//! | [`Pose3<A, B, T>`] | `ColumnMatrix4<T>`, `RowMatrix4<T>` (homogeneous, seed eq. 5.1) | `From` | `TryFrom` (last row exactly `[0, 0, 0, 1]`) |
//! | [`Pose3<A, B, T>`] | `ColumnMatrix3x4<T>`, `RowMatrix3x4<T>` (`[R \| t]`) | `From` | `TryFrom` |
//! | [`Pose3<A, B, T>`] | `(Quaternion<T>, Vector3<T>)` (rotation, translation) | `From`, bit for bit | `TryFrom` |
//! | [`Rotation<A, B, T>`](crate::frames::Rotation) | `Quaternion<T>` | `From`, bit for bit | `TryFrom` |
//! | [`Vector3<T>`], [`Vector2<T>`] | `Vector3<T>`, `Vector2<T>` | `From` | `From` |
//! | [`Point3<F, T>`](crate::frames::Point3), [`Point2<F, T>`](crate::frames::Point2) | `Point3<T>`, `Point2<T>` | `From` | `From` |
//!
//! mint has no rigid-transform type. A pose goes to the homogeneous 4×4 matrix, which glam's
//! `DMat4`, nalgebra's `Matrix4` and cgmath's `Matrix4` all take from mint, or to the 3×4
//! `[R | t]`, or to the pair `(Quaternion, Vector3)`, the one form that keeps the rotation's
//! quaternion bit for bit (a matrix is computed from it, seed eq. 4.2, and a matrix read
//! back is converted to a quaternion, ALGORITHMS.md A.1: each to a few ulp).
//!
//! [`IntoMint`] names the mint type of each posekit type, for APIs generic
//! over it: `Quaternion` for [`Quat`], `ColumnMatrix3` for [`Rot3`] (glam's choice),
//! `ColumnMatrix4` for [`Pose3`], `Vector3`/`Point3` for vectors and points.
//!
//! ```
//! use posekit::{Quat, Rot3, Vector3};
//! let q = Quat::from_rotvec(Vector3::new(0.1, -0.2, 0.3))?;
//! let m: mint::Quaternion<f64> = q.into();
//! assert_eq!([m.v.x, m.v.y, m.v.z, m.s], q.to_array()); // scalar last, as posekit
//! assert_eq!(Quat::try_from(m)?, q);                     // bit for bit
//!
//! // Rows or columns: the mint type says which.
//! let r = Rot3::from(q);
//! let rows: mint::RowMatrix3<f64> = r.into();
//! let cols: mint::ColumnMatrix3<f64> = r.into();
//! assert_eq!(rows.x.y, r.to_rows()[0][1]);
//! assert_eq!(cols.x.y, r.to_rows()[1][0]);
//!
//! // Not a rotation: a typed error, not a wrong rotation.
//! let not_unit = mint::Quaternion { v: mint::Vector3 { x: 0.0, y: 0.0, z: 0.0 }, s: 2.0 };
//! assert!(matches!(Quat::try_from(not_unit), Err(posekit::Error::NotUnit { .. })));
//! # Ok::<(), posekit::Error>(())
//! ```

use super::checked::{
    pose3_from_homogeneous_untrusted, pose3_from_untrusted, quat_from_untrusted,
    rot3_from_untrusted,
};
use crate::frames::{Point2, Point3, Rotation};
use crate::linalg::Mat3;
use crate::{Error, Pose3, Quat, Real, Rot3, Vector2, Vector3};
use ::mint::IntoMint;

// --- quaternions ---------------------------------------------------------------------------

impl<T: Real> From<Quat<T>> for ::mint::Quaternion<T> {
    #[inline]
    fn from(q: Quat<T>) -> Self {
        q.to_array().into()
    }
}

impl<T: Real> TryFrom<::mint::Quaternion<T>> for Quat<T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotUnit`] (the [interop rule](super)).
    #[inline]
    fn try_from(q: ::mint::Quaternion<T>) -> Result<Self, Error> {
        quat_from_untrusted(q.into())
    }
}

impl<T: Real> IntoMint for Quat<T> {
    type MintType = ::mint::Quaternion<T>;
}

impl<A, B, T: Real> From<Rotation<A, B, T>> for ::mint::Quaternion<T> {
    #[inline]
    fn from(r: Rotation<A, B, T>) -> Self {
        r.quat().into()
    }
}

impl<A, B, T: Real> TryFrom<::mint::Quaternion<T>> for Rotation<A, B, T> {
    type Error = Error;
    /// # Errors
    /// As `Quat::try_from`.
    #[inline]
    fn try_from(q: ::mint::Quaternion<T>) -> Result<Self, Error> {
        Quat::try_from(q).map(Rotation::from_quat)
    }
}

// --- rotation matrices ---------------------------------------------------------------------

impl<T: Real> From<Rot3<T>> for ::mint::RowMatrix3<T> {
    #[inline]
    fn from(r: Rot3<T>) -> Self {
        r.to_rows().into()
    }
}

impl<T: Real> From<Rot3<T>> for ::mint::ColumnMatrix3<T> {
    #[inline]
    fn from(r: Rot3<T>) -> Self {
        r.to_cols().into()
    }
}

impl<T: Real> TryFrom<::mint::RowMatrix3<T>> for Rot3<T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotRightHanded`], [`Error::NotOrthonormal`] (the
    /// [interop rule](super)).
    #[inline]
    fn try_from(m: ::mint::RowMatrix3<T>) -> Result<Self, Error> {
        rot3_from_untrusted(m.into())
    }
}

impl<T: Real> TryFrom<::mint::ColumnMatrix3<T>> for Rot3<T> {
    type Error = Error;
    /// # Errors
    /// As from a `RowMatrix3`.
    #[inline]
    fn try_from(m: ::mint::ColumnMatrix3<T>) -> Result<Self, Error> {
        let cols: Mat3<T> = m.into();
        rot3_from_untrusted(transpose(cols))
    }
}

impl<T: Real> IntoMint for Rot3<T> {
    type MintType = ::mint::ColumnMatrix3<T>;
}

#[inline]
fn transpose<T: Copy, const R: usize, const C: usize>(m: [[T; C]; R]) -> [[T; R]; C] {
    core::array::from_fn(|j| core::array::from_fn(|i| m[i][j]))
}

// --- poses ---------------------------------------------------------------------------------

impl<A, B, T: Real> From<Pose3<A, B, T>> for ::mint::RowMatrix4<T> {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        p.to_homogeneous().into()
    }
}

impl<A, B, T: Real> From<Pose3<A, B, T>> for ::mint::ColumnMatrix4<T> {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        transpose(p.to_homogeneous()).into()
    }
}

impl<A, B, T: Real> TryFrom<::mint::RowMatrix4<T>> for Pose3<A, B, T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NotHomogeneous`] unless the last row is exactly `[0, 0, 0, 1]`;
    /// [`Error::NonFinite`]; the rotation block's errors (the [interop rule](super)).
    #[inline]
    fn try_from(m: ::mint::RowMatrix4<T>) -> Result<Self, Error> {
        pose3_from_homogeneous_untrusted(m.into())
    }
}

impl<A, B, T: Real> TryFrom<::mint::ColumnMatrix4<T>> for Pose3<A, B, T> {
    type Error = Error;
    /// # Errors
    /// As from a `RowMatrix4`.
    #[inline]
    fn try_from(m: ::mint::ColumnMatrix4<T>) -> Result<Self, Error> {
        let cols: [[T; 4]; 4] = m.into();
        pose3_from_homogeneous_untrusted(transpose(cols))
    }
}

/// `[R | t]` as rows.
#[inline]
fn rows_3x4<A, B, T: Real>(p: Pose3<A, B, T>) -> [[T; 4]; 3] {
    let h = p.to_homogeneous();
    [h[0], h[1], h[2]]
}

impl<A, B, T: Real> From<Pose3<A, B, T>> for ::mint::RowMatrix3x4<T> {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        rows_3x4(p).into()
    }
}

impl<A, B, T: Real> From<Pose3<A, B, T>> for ::mint::ColumnMatrix3x4<T> {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        transpose(rows_3x4(p)).into()
    }
}

impl<A, B, T: Real> TryFrom<::mint::RowMatrix3x4<T>> for Pose3<A, B, T> {
    type Error = Error;
    /// # Errors
    /// [`Error::NonFinite`]; the rotation block's errors (the [interop rule](super)).
    #[inline]
    fn try_from(m: ::mint::RowMatrix3x4<T>) -> Result<Self, Error> {
        pose3_from_untrusted(m.into())
    }
}

impl<A, B, T: Real> TryFrom<::mint::ColumnMatrix3x4<T>> for Pose3<A, B, T> {
    type Error = Error;
    /// # Errors
    /// As from a `RowMatrix3x4`.
    #[inline]
    fn try_from(m: ::mint::ColumnMatrix3x4<T>) -> Result<Self, Error> {
        let cols: [[T; 3]; 4] = m.into();
        pose3_from_untrusted(transpose(cols))
    }
}

impl<A, B, T: Real> From<Pose3<A, B, T>> for (::mint::Quaternion<T>, ::mint::Vector3<T>) {
    #[inline]
    fn from(p: Pose3<A, B, T>) -> Self {
        (p.rotation().into(), p.translation().into())
    }
}

impl<A, B, T: Real> TryFrom<(::mint::Quaternion<T>, ::mint::Vector3<T>)> for Pose3<A, B, T> {
    type Error = Error;
    /// # Errors
    /// The quaternion's errors (the [interop rule](super)); [`Error::NonFinite`] for the
    /// translation.
    #[inline]
    fn try_from((q, t): (::mint::Quaternion<T>, ::mint::Vector3<T>)) -> Result<Self, Error> {
        let t = Vector3::from(t);
        if !t.is_finite() {
            return Err(Error::NonFinite {
                what: "translation",
            });
        }
        Ok(Pose3::from_parts(Quat::try_from(q)?, t))
    }
}

impl<A, B, T: Real> IntoMint for Pose3<A, B, T> {
    type MintType = ::mint::ColumnMatrix4<T>;
}

// --- vectors and points --------------------------------------------------------------------

impl<T: Real> From<Vector3<T>> for ::mint::Vector3<T> {
    #[inline]
    fn from(v: Vector3<T>) -> Self {
        v.to_array().into()
    }
}

impl<T: Real> From<::mint::Vector3<T>> for Vector3<T> {
    #[inline]
    fn from(v: ::mint::Vector3<T>) -> Self {
        Self::new(v.x, v.y, v.z)
    }
}

impl<T: Real> IntoMint for Vector3<T> {
    type MintType = ::mint::Vector3<T>;
}

impl<T: Real> From<Vector2<T>> for ::mint::Vector2<T> {
    #[inline]
    fn from(v: Vector2<T>) -> Self {
        v.to_array().into()
    }
}

impl<T: Real> From<::mint::Vector2<T>> for Vector2<T> {
    #[inline]
    fn from(v: ::mint::Vector2<T>) -> Self {
        Self::new(v.x, v.y)
    }
}

impl<T: Real> IntoMint for Vector2<T> {
    type MintType = ::mint::Vector2<T>;
}

impl<F, T: Real> From<Point3<F, T>> for ::mint::Point3<T> {
    #[inline]
    fn from(p: Point3<F, T>) -> Self {
        p.coords().to_array().into()
    }
}

impl<F, T: Real> From<::mint::Point3<T>> for Point3<F, T> {
    #[inline]
    fn from(p: ::mint::Point3<T>) -> Self {
        Self::new(p.x, p.y, p.z)
    }
}

impl<F, T: Real> IntoMint for Point3<F, T> {
    type MintType = ::mint::Point3<T>;
}

impl<F, T: Real> From<Point2<F, T>> for ::mint::Point2<T> {
    #[inline]
    fn from(p: Point2<F, T>) -> Self {
        p.coords().to_array().into()
    }
}

impl<F, T: Real> From<::mint::Point2<T>> for Point2<F, T> {
    #[inline]
    fn from(p: ::mint::Point2<T>) -> Self {
        Self::new(p.x, p.y)
    }
}

impl<F, T: Real> IntoMint for Point2<F, T> {
    type MintType = ::mint::Point2<T>;
}
