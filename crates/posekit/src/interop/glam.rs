//! Conversions with [glam](https://docs.rs/glam)'s types (feature `glam`): the `f64` ones
//! (`D…`) with posekit's `f64` types, the `f32` ones with posekit's `f32` types.
//!
//! | posekit | glam (`f64` / `f32`) | posekit → glam | glam → posekit |
//! |---|---|---|---|
//! | [`Quat<T>`] | `DQuat` / `Quat` | `From`, bit for bit | `TryFrom` ([the interop rule](super)) |
//! | [`Rotation<A, B, T>`](crate::frames::Rotation) | `DQuat` / `Quat` | `From`, bit for bit | `TryFrom` |
//! | [`Rot3<T>`] | `DMat3` / `Mat3`, `Mat3A` | `From`, bit for bit | `TryFrom` ([the interop rule](super)) |
//! | [`Pose3<A, B, T>`] | `DAffine3` / `Affine3A` | `From` (the matrix of the quaternion, seed eq. 4.2) | `TryFrom` (its `matrix3` as a `DMat3`) |
//! | [`Pose3<A, B, T>`] | `DMat4` / `Mat4` (homogeneous, seed eq. 5.1) | `From` | `TryFrom` (last row exactly `[0, 0, 0, 1]`) |
//! | [`Vector3<T>`] | `DVec3` / `Vec3`, `Vec3A` | `From` | `From` |
//! | [`Point3<F, T>`](crate::frames::Point3) | `DVec3` / `Vec3`, `Vec3A` | `From` | `From` |
//!
//! glam stores quaternions scalar last (`from_xyzw`), as posekit does, and matrices by
//! columns (`from_cols`): the conversions transpose, so `DMat3::from(r) * v` is `r * v`.
//! glam does not keep its quaternions unit (a `DQuat` is any four numbers, and its products
//! drift), so the way back is a `TryFrom` under the [interop rule](super): a quaternion that is
//! unit to rounding comes back bit for bit, one within 1e-6 is normalised, anything else is
//! [`Error::NotUnit`].
//!
//! ```
//! use glam::{DQuat, DVec3};
//! use posekit::{Pose3, Quat, Vector3};
//! let q = Quat::from_rotvec(Vector3::new(0.1, -0.2, 0.3))?;
//! let g = DQuat::from(q);
//! assert_eq!(g.to_array(), q.to_array());
//! assert_eq!(Quat::try_from(g)?, q); // bit for bit
//! let v = Vector3::new(1.0, 2.0, 3.0);
//! assert!((Vector3::from(g * DVec3::from(v)) - q * v).norm() < 1e-15);
//! let pose: Pose3 = Pose3::from_parts(q, v);
//! let affine = glam::DAffine3::from(pose);
//! let p = affine.transform_point3(DVec3::new(0.5, 0.0, 0.0));
//! assert!((Vector3::from(p) - pose * Vector3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
//! // glam's quaternion has any norm: a typed error, not a wrong rotation.
//! let e = Quat::try_from(DQuat::from_xyzw(0.0, 0.0, 0.0, 2.0)).unwrap_err();
//! assert!(matches!(e, posekit::Error::NotUnit { .. }));
//! # Ok::<(), posekit::Error>(())
//! ```

use super::checked::{
    pose3_from_homogeneous_untrusted, pose3_from_untrusted, quat_from_untrusted,
    rot3_from_untrusted,
};
use crate::frames::{Point3, Rotation};
use crate::linalg::Mat3;
use crate::{Error, Pose3, Quat, Rot3, Vector3};

/// Rows ↔ columns.
#[inline]
fn transpose<T: Copy, const N: usize>(m: [[T; N]; N]) -> [[T; N]; N] {
    core::array::from_fn(|j| core::array::from_fn(|i| m[i][j]))
}

/// The rows `[R | t]` of a glam rotation block (columns) and translation.
#[inline]
fn rows_3x4<T: Copy>(cols: Mat3<T>, t: [T; 3]) -> [[T; 4]; 3] {
    core::array::from_fn(|i| [cols[0][i], cols[1][i], cols[2][i], t[i]])
}

/// Every conversion for one scalar: posekit's `$t` types with glam's of the same precision.
macro_rules! glam_conversions {
    ($t:ty, $quat:ident, $mat4:ident, $vec3:ident, $affine:ident,
     [$($mat3x:ident),*], [$($vec3x:ident),*]) => {
        // --- quaternions -------------------------------------------------------------------

        impl From<Quat<$t>> for ::glam::$quat {
            #[inline]
            fn from(q: Quat<$t>) -> Self {
                ::glam::$quat::from_array(q.to_array())
            }
        }

        impl TryFrom<::glam::$quat> for Quat<$t> {
            type Error = Error;
            /// # Errors
            /// [`Error::NonFinite`], [`Error::NotUnit`] (the [interop rule](super)).
            #[inline]
            fn try_from(q: ::glam::$quat) -> Result<Self, Error> {
                quat_from_untrusted(q.to_array())
            }
        }

        impl<A, B> From<Rotation<A, B, $t>> for ::glam::$quat {
            #[inline]
            fn from(r: Rotation<A, B, $t>) -> Self {
                r.quat().into()
            }
        }

        impl<A, B> TryFrom<::glam::$quat> for Rotation<A, B, $t> {
            type Error = Error;
            /// # Errors
            /// As `Quat::try_from`.
            #[inline]
            fn try_from(q: ::glam::$quat) -> Result<Self, Error> {
                Quat::try_from(q).map(Rotation::from_quat)
            }
        }

        // --- rotation matrices -------------------------------------------------------------

        $(
            impl From<Rot3<$t>> for ::glam::$mat3x {
                #[inline]
                fn from(r: Rot3<$t>) -> Self {
                    ::glam::$mat3x::from_cols_array_2d(&r.to_cols())
                }
            }

            impl TryFrom<::glam::$mat3x> for Rot3<$t> {
                type Error = Error;
                /// # Errors
                /// [`Error::NonFinite`], [`Error::NotRightHanded`],
                /// [`Error::NotOrthonormal`] (the [interop rule](super)).
                #[inline]
                fn try_from(m: ::glam::$mat3x) -> Result<Self, Error> {
                    rot3_from_untrusted(transpose(m.to_cols_array_2d()))
                }
            }
        )*

        // --- poses -------------------------------------------------------------------------

        impl<A, B> From<Pose3<A, B, $t>> for ::glam::$affine {
            #[inline]
            fn from(p: Pose3<A, B, $t>) -> Self {
                ::glam::$affine::from_mat3_translation(
                    p.rot3().into(),
                    ::glam::$vec3::from_array(p.translation().to_array()),
                )
            }
        }

        impl<A, B> TryFrom<::glam::$affine> for Pose3<A, B, $t> {
            type Error = Error;
            /// # Errors
            /// The rotation block's errors (the [interop rule](super)); [`Error::NonFinite`]
            /// for the translation.
            #[inline]
            fn try_from(a: ::glam::$affine) -> Result<Self, Error> {
                pose3_from_untrusted(rows_3x4(
                    a.matrix3.to_cols_array_2d(),
                    a.translation.to_array(),
                ))
            }
        }

        impl<A, B> From<Pose3<A, B, $t>> for ::glam::$mat4 {
            #[inline]
            fn from(p: Pose3<A, B, $t>) -> Self {
                ::glam::$mat4::from_cols_array_2d(&transpose(p.to_homogeneous()))
            }
        }

        impl<A, B> TryFrom<::glam::$mat4> for Pose3<A, B, $t> {
            type Error = Error;
            /// # Errors
            /// [`Error::NotHomogeneous`] unless the last row is exactly `[0, 0, 0, 1]`;
            /// [`Error::NonFinite`]; the rotation block's errors (the [interop rule](super)).
            #[inline]
            fn try_from(m: ::glam::$mat4) -> Result<Self, Error> {
                pose3_from_homogeneous_untrusted(transpose(m.to_cols_array_2d()))
            }
        }

        // --- vectors and points ------------------------------------------------------------

        $(
            impl From<Vector3<$t>> for ::glam::$vec3x {
                #[inline]
                fn from(v: Vector3<$t>) -> Self {
                    ::glam::$vec3x::from_array(v.to_array())
                }
            }

            impl From<::glam::$vec3x> for Vector3<$t> {
                #[inline]
                fn from(v: ::glam::$vec3x) -> Self {
                    Vector3::from(v.to_array())
                }
            }

            impl<F> From<Point3<F, $t>> for ::glam::$vec3x {
                #[inline]
                fn from(p: Point3<F, $t>) -> Self {
                    p.coords().into()
                }
            }

            impl<F> From<::glam::$vec3x> for Point3<F, $t> {
                #[inline]
                fn from(v: ::glam::$vec3x) -> Self {
                    Point3::from_coords(v.into())
                }
            }
        )*
    };
}

glam_conversions!(f64, DQuat, DMat4, DVec3, DAffine3, [DMat3], [DVec3]);
glam_conversions!(
    f32,
    Quat,
    Mat4,
    Vec3,
    Affine3A,
    [Mat3, Mat3A],
    [Vec3, Vec3A]
);
