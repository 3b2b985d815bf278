//! `Pose2`: a rigid-body transform of the plane, (R, t) ∈ SE(2), with its frames in the type.
//!
//! | from → to | method |
//! |---|---|
//! | rotation + translation ↔ pose | [`Pose2::from_parts`], [`Pose2::rotation`], [`Pose2::translation`] |
//! | (x, y, θ) ↔ pose | [`Pose2::from_xy_theta`], [`Pose2::to_xy_theta`] (the g2o `VERTEX_SE2` layout) |
//! | 3×3 homogeneous ↔ pose | [`Pose2::from_homogeneous`], [`Pose2::to_homogeneous`] |

use crate::frames::{short_type_name, Any, FramePair, Point2};
use crate::so2::Rot2;
use crate::{Error, Real, Vector2};
use core::fmt;
use core::marker::PhantomData;
use core::ops::Mul;

/// A planar rigid-body transform from frame `B` to frame `A`: `p_in_a = R p_in_b + t`.
/// `Pose2` alone is `Pose2<Any, Any, f64>`.
///
/// ```
/// use posekit::{Pose2, Vector2};
/// let a: Pose2 = Pose2::from_xy_theta(1.0, 0.0, std::f64::consts::FRAC_PI_2)?;
/// let p = a * Vector2::new(1.0, 0.0);
/// assert!((p - Vector2::new(1.0, 1.0)).norm() < 1e-15);
/// # Ok::<(), posekit::Error>(())
/// ```
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Pose2<A = Any, B = Any, T = f64> {
    rotation: Rot2<T>,
    translation: Vector2<T>,
    frames: FramePair<A, B>,
}

impl<A, B, T: Real> Pose2<A, B, T> {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        rotation: Rot2::IDENTITY,
        translation: Vector2::ZERO,
        frames: PhantomData,
    };

    /// The transform of a rotation and a translation.
    #[inline]
    #[must_use]
    pub const fn from_parts(rotation: Rot2<T>, translation: Vector2<T>) -> Self {
        Self {
            rotation,
            translation,
            frames: PhantomData,
        }
    }

    /// The transform with translation (x, y) and rotation angle θ.
    ///
    /// # Errors
    /// [`Error::NonFinite`].
    pub fn from_xy_theta(x: T, y: T, theta: T) -> Result<Self, Error> {
        if !x.is_finite() || !y.is_finite() {
            return Err(Error::NonFinite {
                what: "planar pose",
            });
        }
        Ok(Self::from_parts(
            Rot2::from_angle(theta)?,
            Vector2::new(x, y),
        ))
    }

    /// `[x, y, θ]` with θ ∈ (−π, π].
    #[must_use]
    pub fn to_xy_theta(self) -> [T; 3] {
        [
            self.translation.x,
            self.translation.y,
            self.rotation.angle(),
        ]
    }

    /// The rotation.
    #[inline]
    #[must_use]
    pub const fn rotation(self) -> Rot2<T> {
        self.rotation
    }

    /// The translation: the origin of `B` in `A`.
    #[inline]
    #[must_use]
    pub const fn translation(self) -> Vector2<T> {
        self.translation
    }

    /// The composition T^A_C = T^A_B T^B_C; also the `*` operator.
    #[inline]
    #[must_use]
    pub fn compose<C>(self, rhs: Pose2<B, C, T>) -> Pose2<A, C, T> {
        Pose2::from_parts(
            self.rotation * rhs.rotation,
            self.rotation * rhs.translation + self.translation,
        )
    }

    /// The inverse T^B_A = (Rᵀ, −Rᵀt).
    #[inline]
    #[must_use]
    pub fn inverse(self) -> Pose2<B, A, T> {
        let r = self.rotation.inverse();
        Pose2::from_parts(r, -(r * self.translation))
    }

    /// Applies the transform to a point given in `B`.
    #[inline]
    #[must_use]
    pub fn transform_point(self, p_in_b: Vector2<T>) -> Vector2<T> {
        self.rotation * p_in_b + self.translation
    }

    /// Applies the transform to every point of `points_in_b`, writing `points_in_a`.
    ///
    /// # Errors
    /// [`Error::WrongLength`] if the slices differ in length.
    ///
    /// ```
    /// use posekit::{Pose2, Vector2};
    /// let t: Pose2 = Pose2::from_xy_theta(0.0, 1.0, 0.0)?;
    /// let mut out = [Vector2::ZERO; 2];
    /// t.transform_points(&[Vector2::ZERO, Vector2::new(1.0, 0.0)], &mut out)?;
    /// assert_eq!(out[1], Vector2::new(1.0, 1.0));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn transform_points(
        self,
        points_in_b: &[Vector2<T>],
        points_in_a: &mut [Vector2<T>],
    ) -> Result<(), Error> {
        if points_in_b.len() != points_in_a.len() {
            return Err(Error::WrongLength {
                expected: points_in_b.len(),
                found: points_in_a.len(),
            });
        }
        for (src, dst) in points_in_b.iter().zip(points_in_a.iter_mut()) {
            *dst = self.transform_point(*src);
        }
        Ok(())
    }

    /// The 3×3 homogeneous matrix `[[R, t], [0ᵀ, 1]]`, as rows.
    #[must_use]
    pub fn to_homogeneous(self) -> [[T; 3]; 3] {
        let r = self.rotation.to_matrix();
        let t = self.translation;
        [
            [r[0][0], r[0][1], t.x],
            [r[1][0], r[1][1], t.y],
            [T::ZERO, T::ZERO, T::ONE],
        ]
    }

    /// The transform of a 3×3 homogeneous matrix (rows); the rotation block is checked as
    /// [`Rot2::from_matrix`] does, the last row must be `[0, 0, 1]` exactly.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotHomogeneous`], and the rotation block's errors.
    ///
    /// ```
    /// use posekit::Pose2;
    /// let t: Pose2 = Pose2::from_homogeneous([[0.0, -1.0, 2.0], [1.0, 0.0, 3.0], [0.0, 0.0, 1.0]])?;
    /// assert!((t.to_xy_theta()[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_homogeneous(m: [[T; 3]; 3]) -> Result<Self, Error> {
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                what: "homogeneous matrix",
            });
        }
        if m[2] != [T::ZERO, T::ZERO, T::ONE] {
            return Err(Error::NotHomogeneous);
        }
        let rotation = Rot2::from_matrix([[m[0][0], m[0][1]], [m[1][0], m[1][1]]])?;
        Ok(Self::from_parts(rotation, Vector2::new(m[0][2], m[1][2])))
    }

    /// The same transform with other frame names (the explicit escape hatch).
    #[inline]
    #[must_use]
    pub const fn with_frames<C, D>(self) -> Pose2<C, D, T> {
        Pose2::from_parts(self.rotation, self.translation)
    }

    /// True if the rotations are within `rotation_tolerance` radians and the translations
    /// within `translation_tolerance`.
    #[must_use]
    pub fn approx_eq(self, other: Self, rotation_tolerance: T, translation_tolerance: T) -> bool {
        self.rotation.angle_to(other.rotation) <= rotation_tolerance
            && (self.translation - other.translation).norm() <= translation_tolerance
    }
}

impl<A, B, T: Real> Clone for Pose2<A, B, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<A, B, T: Real> Copy for Pose2<A, B, T> {}
impl<A, B, T: Real> PartialEq for Pose2<A, B, T> {
    fn eq(&self, o: &Self) -> bool {
        self.rotation == o.rotation && self.translation == o.translation
    }
}
impl<A, B, T: Real> Default for Pose2<A, B, T> {
    fn default() -> Self {
        Self::IDENTITY
    }
}
impl<A, B, T: Real> fmt::Debug for Pose2<A, B, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Pose2<{}, {}> {{ rotation: {:?}, translation: {:?} }}",
            short_type_name::<A>(),
            short_type_name::<B>(),
            self.rotation,
            self.translation
        )
    }
}

impl<A, B, C, T: Real> Mul<Pose2<B, C, T>> for Pose2<A, B, T> {
    type Output = Pose2<A, C, T>;
    #[inline]
    fn mul(self, rhs: Pose2<B, C, T>) -> Pose2<A, C, T> {
        self.compose(rhs)
    }
}

impl<A, B, T: Real> Mul<Point2<B, T>> for Pose2<A, B, T> {
    type Output = Point2<A, T>;
    /// p^A = T^A_B p^B.
    #[inline]
    fn mul(self, p: Point2<B, T>) -> Point2<A, T> {
        Point2::from_coords(self.transform_point(p.coords()))
    }
}

impl<T: Real> Mul<Vector2<T>> for Pose2<Any, Any, T> {
    type Output = Vector2<T>;
    /// Applies an untyped transform to a point.
    #[inline]
    fn mul(self, p: Vector2<T>) -> Vector2<T> {
        self.transform_point(p)
    }
}
