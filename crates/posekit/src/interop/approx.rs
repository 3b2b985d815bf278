//! [approx](https://docs.rs/approx) 0.5's `AbsDiffEq`, `RelativeEq` and `UlpsEq` (feature
//! `approx`), the version nalgebra and glam implement, so that `assert_relative_eq!` works on
//! posekit's types beside theirs.
//!
//! | type | compared | sign |
//! |---|---|---|
//! | [`Quat<T>`] | the components `[x, y, z, w]` | invariant: `q` and `−q` are equal (one rotation, seed §4.2) |
//! | [`Rotation<A, B, T>`](crate::frames::Rotation) | its quaternion | invariant |
//! | [`Pose3<A, B, T>`] | the quaternion's components and the translation's | invariant in the quaternion |
//! | [`Rot3<T>`] | the nine entries | — |
//! | [`Rot2<T>`] | `[cos, sin]` | — |
//! | [`Pose2<A, B, T>`] | `[cos, sin]` and the translation | — |
//! | [`SixD<T>`] | the six entries | — |
//! | [`Vector3<T>`], [`Vector2<T>`], [`Point3<F, T>`](crate::frames::Point3), [`Point2<F, T>`](crate::frames::Point2) | the components | — |
//!
//! Each component is compared by approx's rule for the scalar (absolute difference, relative
//! difference, units in the last place); two values are equal when every component is. For
//! a rotation-aware tolerance in radians use [`Quat::approx_eq`] or [`Quat::angle_to`].
//!
//! ```
//! use approx::{assert_relative_eq, assert_ulps_eq};
//! use posekit::{Quat, Vector3};
//! let q = Quat::from_rotvec(Vector3::new(0.1, -0.2, 0.3))?;
//! assert_ulps_eq!(q, -q); // the same rotation
//! let r = Quat::from_rotvec(Vector3::new(0.1, -0.2, 0.3 + 1e-13))?;
//! assert_relative_eq!(q, r, epsilon = 1e-12);
//! assert!(approx::relative_ne!(q, Quat::IDENTITY));
//! # Ok::<(), posekit::Error>(())
//! ```

use crate::frames::{Point2, Point3, Rotation};
use crate::{Pose2, Pose3, Quat, Real, Rot2, Rot3, SixD, Vector2, Vector3};
use ::approx::{AbsDiffEq, RelativeEq, UlpsEq};

/// True if every component pair is `eq`, with the first `flip` components of `b` taken as
/// they are or (for a quaternion's double cover) all negated.
#[inline]
fn components_eq<T: Real, const N: usize>(
    a: &[T; N],
    b: &[T; N],
    flip: usize,
    eq: impl Fn(&T, &T) -> bool,
) -> bool {
    let with_sign = |negate: bool| {
        a.iter().zip(b).enumerate().all(|(i, (x, y))| {
            let y = if negate && i < flip { -*y } else { *y };
            eq(x, &y)
        })
    };
    with_sign(false) || (flip > 0 && with_sign(true))
}

/// The three approx traits for `$ty`, compared by the components `$parts` (an array of
/// `$n`), the first `$flip` of which may be negated together.
macro_rules! approx_by_components {
    ($ty:ty, [$($g:ident),*], $n:literal, $flip:literal, $parts:expr) => {
        impl<$($g,)* T: Real + AbsDiffEq<Epsilon = T>> AbsDiffEq for $ty {
            type Epsilon = T;
            #[inline]
            fn default_epsilon() -> T {
                T::default_epsilon()
            }
            #[inline]
            fn abs_diff_eq(&self, other: &Self, epsilon: T) -> bool {
                let parts: fn(&Self) -> [T; $n] = $parts;
                components_eq(&parts(self), &parts(other), $flip, |a, b| {
                    a.abs_diff_eq(b, epsilon)
                })
            }
        }

        impl<$($g,)* T: Real + RelativeEq<Epsilon = T>> RelativeEq for $ty {
            #[inline]
            fn default_max_relative() -> T {
                T::default_max_relative()
            }
            #[inline]
            fn relative_eq(&self, other: &Self, epsilon: T, max_relative: T) -> bool {
                let parts: fn(&Self) -> [T; $n] = $parts;
                components_eq(&parts(self), &parts(other), $flip, |a, b| {
                    a.relative_eq(b, epsilon, max_relative)
                })
            }
        }

        impl<$($g,)* T: Real + UlpsEq<Epsilon = T>> UlpsEq for $ty {
            #[inline]
            fn default_max_ulps() -> u32 {
                T::default_max_ulps()
            }
            #[inline]
            fn ulps_eq(&self, other: &Self, epsilon: T, max_ulps: u32) -> bool {
                let parts: fn(&Self) -> [T; $n] = $parts;
                components_eq(&parts(self), &parts(other), $flip, |a, b| {
                    a.ulps_eq(b, epsilon, max_ulps)
                })
            }
        }
    };
}

/// A pose's quaternion then its translation.
#[inline]
fn pose3_parts<A, B, T: Real>(p: &Pose3<A, B, T>) -> [T; 7] {
    let ([x, y, z, w], t) = (p.rotation().to_array(), p.translation());
    [x, y, z, w, t.x, t.y, t.z]
}

#[inline]
fn pose2_parts<A, B, T: Real>(p: &Pose2<A, B, T>) -> [T; 4] {
    let (r, t) = (p.rotation(), p.translation());
    [r.cos(), r.sin(), t.x, t.y]
}

approx_by_components!(Quat<T>, [], 4, 4, |q| q.to_array());
approx_by_components!(Rotation<A, B, T>, [A, B], 4, 4, |r| r.quat().to_array());
approx_by_components!(Pose3<A, B, T>, [A, B], 7, 4, pose3_parts);
approx_by_components!(Rot3<T>, [], 9, 0, |r| {
    let m = r.to_rows();
    [
        m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2],
    ]
});
approx_by_components!(Rot2<T>, [], 2, 0, |r| [r.cos(), r.sin()]);
approx_by_components!(Pose2<A, B, T>, [A, B], 4, 0, pose2_parts);
approx_by_components!(SixD<T>, [], 6, 0, |s| s.to_array());
approx_by_components!(Vector3<T>, [], 3, 0, |v| v.to_array());
approx_by_components!(Vector2<T>, [], 2, 0, |v| v.to_array());
approx_by_components!(Point3<F, T>, [F], 3, 0, |p| p.coords().to_array());
approx_by_components!(Point2<F, T>, [F], 2, 0, |p| p.coords().to_array());
