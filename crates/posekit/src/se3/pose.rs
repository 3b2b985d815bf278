//! `Pose3`: a rigid-body transform T^A_B = (R, t) ∈ SE(3) (seed §5, eq. 5.1–5.4), with its
//! frames in the type.
//!
//! | from → to | method |
//! |---|---|
//! | rotation + translation ↔ pose | [`Pose3::from_parts`], [`Pose3::from_rot3`], [`Pose3::rotation`], [`Pose3::translation`] |
//! | 4×4 homogeneous ↔ pose | [`Pose3::from_homogeneous`], [`Pose3::to_homogeneous`] (eq. 5.1) |
//! | dual quaternion ↔ pose | [`Pose3::from_dual_quat`], [`Pose3::to_dual_quat`] |

use crate::frames::{short_type_name, Any, FramePair, Point3};
use crate::linalg::Mat3;
use crate::{Error, Quat, Real, Rot3, Vector3};
use core::fmt;
use core::marker::PhantomData;
use core::ops::Mul;

/// A rigid-body transform from frame `B` to frame `A`: `p_in_a = R p_in_b + t` (seed eq. 5.2),
/// named `a_from_b` in code. `Pose3` alone is `Pose3<Any, Any, f64>`, for code without frames.
///
/// Stored as a unit quaternion and a translation.
///
/// ```
/// use posekit::{Pose3, Quat, Vector3};
/// let world_from_robot = Pose3::from_parts(
///     Quat::from_rotvec(Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2))?,
///     Vector3::new(1.0, 0.0, 0.0),
/// );
/// let p = world_from_robot * Vector3::new(1.0, 0.0, 0.0);
/// assert!((p - Vector3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
/// let back = world_from_robot.inverse() * p;
/// assert!((back - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
/// # Ok::<(), posekit::Error>(())
/// ```
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Pose3<A = Any, B = Any, T = f64> {
    rotation: Quat<T>,
    translation: Vector3<T>,
    frames: FramePair<A, B>,
}

impl<A, B, T: Real> Pose3<A, B, T> {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        rotation: Quat::IDENTITY,
        translation: Vector3::ZERO,
        frames: PhantomData,
    };

    /// The transform of a rotation and a translation (seed eq. 5.1).
    ///
    /// ```
    /// use posekit::{Pose3, Quat, Vector3};
    /// let t: Pose3 = Pose3::from_parts(Quat::IDENTITY, Vector3::new(1.0, 2.0, 3.0));
    /// assert_eq!(t.translation().z, 3.0);
    /// ```
    #[inline]
    #[must_use]
    pub const fn from_parts(rotation: Quat<T>, translation: Vector3<T>) -> Self {
        Self {
            rotation,
            translation,
            frames: PhantomData,
        }
    }

    /// The transform of a rotation matrix and a translation.
    #[inline]
    #[must_use]
    pub fn from_rot3(rotation: Rot3<T>, translation: Vector3<T>) -> Self {
        Self::from_parts(rotation.to_quat(), translation)
    }

    /// A pure translation.
    #[inline]
    #[must_use]
    pub const fn from_translation(translation: Vector3<T>) -> Self {
        Self::from_parts(Quat::IDENTITY, translation)
    }

    /// A pure rotation.
    #[inline]
    #[must_use]
    pub const fn from_rotation(rotation: Quat<T>) -> Self {
        Self::from_parts(rotation, Vector3::ZERO)
    }

    /// The rotation R^A_B.
    #[inline]
    #[must_use]
    pub const fn rotation(self) -> Quat<T> {
        self.rotation
    }

    /// The rotation as a matrix.
    #[inline]
    #[must_use]
    pub fn rot3(self) -> Rot3<T> {
        Rot3::from_quat(self.rotation)
    }

    /// The translation t^A_B: the origin of `B` expressed in `A`.
    #[inline]
    #[must_use]
    pub const fn translation(self) -> Vector3<T> {
        self.translation
    }

    /// The composition T^A_C = T^A_B T^B_C (seed eq. 5.3); also the `*` operator.
    #[inline]
    #[must_use]
    pub fn compose<C>(self, rhs: Pose3<B, C, T>) -> Pose3<A, C, T> {
        Pose3::from_parts(
            self.rotation * rhs.rotation,
            self.rotation * rhs.translation + self.translation,
        )
    }

    /// The inverse T^B_A = (Rᵀ, −Rᵀt) (seed eq. 5.4).
    ///
    /// ```
    /// use posekit::{Pose3, Quat, Vector3};
    /// let t: Pose3 = Pose3::from_parts(
    ///     Quat::from_rotvec(Vector3::new(0.1, 0.2, 0.3))?, Vector3::new(1.0, 2.0, 3.0));
    /// let i = t * t.inverse();
    /// assert!(i.rotation().angle() < 1e-15 && i.translation().norm() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(self) -> Pose3<B, A, T> {
        let r = self.rotation.inverse();
        Pose3::from_parts(r, -(r * self.translation))
    }

    /// Applies the transform to a point given by its coordinates in `B` (seed eq. 5.2).
    #[inline]
    #[must_use]
    pub fn transform_point(self, p_in_b: Vector3<T>) -> Vector3<T> {
        self.rotation * p_in_b + self.translation
    }

    /// Applies the inverse transform to a point given in `A`: `Rᵀ (p − t)`, subtracting first
    /// (more accurate than `self.inverse().transform_point(p)` when p is near t).
    ///
    /// ```
    /// use posekit::{Pose3, Vector3};
    /// let t: Pose3 = Pose3::from_translation(Vector3::new(1.0, 2.0, 3.0));
    /// assert_eq!(t.inverse_transform_point(Vector3::new(1.0, 2.0, 4.0)), Vector3::new(0.0, 0.0, 1.0));
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse_transform_point(self, p_in_a: Vector3<T>) -> Vector3<T> {
        self.rotation.inverse() * (p_in_a - self.translation)
    }

    /// Applies the rotation only: for directions, which a translation does not move.
    #[inline]
    #[must_use]
    pub fn transform_vector(self, v_in_b: Vector3<T>) -> Vector3<T> {
        self.rotation * v_in_b
    }

    /// Applies the transform to every point of `points_in_b`, writing `points_in_a`
    /// (through the rotation matrix, computed once).
    ///
    /// # Errors
    /// [`Error::WrongLength`] if the slices differ in length.
    ///
    /// ```
    /// use posekit::{Pose3, Vector3};
    /// let t: Pose3 = Pose3::from_translation(Vector3::new(0.0, 0.0, 1.0));
    /// let src = [Vector3::ZERO, Vector3::new(1.0, 0.0, 0.0)];
    /// let mut dst = [Vector3::ZERO; 2];
    /// t.transform_points(&src, &mut dst)?;
    /// assert_eq!(dst[1], Vector3::new(1.0, 0.0, 1.0));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn transform_points(
        &self,
        points_in_b: &[Vector3<T>],
        points_in_a: &mut [Vector3<T>],
    ) -> Result<(), Error> {
        if points_in_b.len() != points_in_a.len() {
            return Err(Error::WrongLength {
                expected: points_in_b.len(),
                found: points_in_a.len(),
            });
        }
        let r = self.rot3();
        for (src, dst) in points_in_b.iter().zip(points_in_a.iter_mut()) {
            *dst = r * *src + self.translation;
        }
        Ok(())
    }

    /// Applies the transform to every point in place.
    pub fn transform_points_in_place(&self, points: &mut [Vector3<T>]) {
        let r = self.rot3();
        for p in points {
            *p = r * *p + self.translation;
        }
    }

    /// The 4×4 homogeneous matrix `[[R, t], [0ᵀ, 1]]` (seed eq. 5.1), as rows.
    ///
    /// ```
    /// use posekit::{Pose3, Vector3};
    /// let m = Pose3::<posekit::frames::Any, posekit::frames::Any, f64>::from_translation(
    ///     Vector3::new(1.0, 2.0, 3.0)).to_homogeneous();
    /// assert_eq!(m[0], [1.0, 0.0, 0.0, 1.0]);
    /// assert_eq!(m[3], [0.0, 0.0, 0.0, 1.0]);
    /// ```
    #[must_use]
    pub fn to_homogeneous(self) -> [[T; 4]; 4] {
        let r = self.rot3().to_rows();
        let t = self.translation;
        let z = T::ZERO;
        [
            [r[0][0], r[0][1], r[0][2], t.x],
            [r[1][0], r[1][1], r[1][2], t.y],
            [r[2][0], r[2][1], r[2][2], t.z],
            [z, z, z, T::ONE],
        ]
    }

    /// The transform of a 4×4 homogeneous matrix (rows). The rotation block is checked as
    /// [`Rot3::from_rows`] does (and replaced by its nearest rotation within the tolerance);
    /// the last row must be `[0, 0, 0, 1]` exactly.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotHomogeneous`], and the rotation block's errors.
    ///
    /// ```
    /// use posekit::Pose3;
    /// let m = [[0.0, -1.0, 0.0, 1.0], [1.0, 0.0, 0.0, 2.0], [0.0, 0.0, 1.0, 3.0],
    ///          [0.0, 0.0, 0.0, 1.0]];
    /// let t: Pose3 = Pose3::from_homogeneous(m)?;
    /// // stored as a quaternion: the round trip is exact to an ulp, not to the bit
    /// let back = t.to_homogeneous();
    /// for i in 0..4 { for j in 0..4 { assert!((back[i][j] - m[i][j]).abs() < 4e-16); } }
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_homogeneous(m: [[T; 4]; 4]) -> Result<Self, Error> {
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                what: "homogeneous matrix",
            });
        }
        let z = T::ZERO;
        if m[3] != [z, z, z, T::ONE] {
            return Err(Error::NotHomogeneous);
        }
        let rows: Mat3<T> = [
            [m[0][0], m[0][1], m[0][2]],
            [m[1][0], m[1][1], m[1][2]],
            [m[2][0], m[2][1], m[2][2]],
        ];
        let rotation = Quat::from_matrix(rows)?;
        Ok(Self::from_parts(
            rotation,
            Vector3::new(m[0][3], m[1][3], m[2][3]),
        ))
    }

    /// The unit dual quaternion `[real, dual]` = `[q, ½ t ⊗ q]`, each part `[x, y, z, w]`
    /// (SciPy's `as_dual_quat` layout, scalar last).
    ///
    /// ```
    /// use posekit::{Pose3, Vector3};
    /// let t: Pose3 = Pose3::from_translation(Vector3::new(2.0, 0.0, 0.0));
    /// assert_eq!(t.to_dual_quat(), [0.0, 0.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0]);
    /// ```
    #[must_use]
    pub fn to_dual_quat(self) -> [T; 8] {
        let [x, y, z, w] = self.rotation.to_array();
        let t = self.translation * T::HALF;
        // ½ [t, 0] ⊗ q, expanded (Hamilton product with a pure quaternion).
        let dual = [
            t.x * w + t.y * z - t.z * y,
            t.y * w + t.z * x - t.x * z,
            t.z * w + t.x * y - t.y * x,
            -(t.x * x + t.y * y + t.z * z),
        ];
        [x, y, z, w, dual[0], dual[1], dual[2], dual[3]]
    }

    /// The transform of a dual quaternion `[real, dual]` (each `[x, y, z, w]`). Like SciPy's
    /// `from_dual_quat` it normalises: the real part to unit norm (the dual part divided by
    /// the same norm), then the dual part made orthogonal to the real part.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::ZeroNorm`] for a zero real part.
    ///
    /// ```
    /// use posekit::{Pose3, Vector3};
    /// let t: Pose3 = Pose3::from_dual_quat([0.0, 0.0, 0.0, 2.0, 0.0, 2.0, 0.0, 0.0])?;
    /// assert_eq!(t.translation(), Vector3::new(0.0, 2.0, 0.0));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_dual_quat(dq: [T; 8]) -> Result<Self, Error> {
        if !dq.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                what: "dual quaternion",
            });
        }
        let real = [dq[0], dq[1], dq[2], dq[3]];
        let q = Quat::from_array(real)?;
        // ‖real‖ from its largest component and the normalised one: no overflow.
        let r = q.to_array();
        let k = (0..4).fold(0, |k, i| if r[i].abs() > r[k].abs() { i } else { k });
        let n = real[k] / r[k];
        let d = [dq[4] / n, dq[5] / n, dq[6] / n, dq[7] / n];
        let along = r[0] * d[0] + r[1] * d[1] + r[2] * d[2] + r[3] * d[3];
        let d = [
            d[0] - along * r[0],
            d[1] - along * r[1],
            d[2] - along * r[2],
            d[3] - along * r[3],
        ];
        // t = 2 d ⊗ q*, whose scalar part vanishes once d ⊥ q.
        let (x, y, z, w) = (-r[0], -r[1], -r[2], r[3]);
        let t = Vector3::new(
            d[3] * x + d[0] * w + d[1] * z - d[2] * y,
            d[3] * y - d[0] * z + d[1] * w + d[2] * x,
            d[3] * z + d[0] * y - d[1] * x + d[2] * w,
        ) * T::TWO;
        Ok(Self::from_parts(q, t))
    }

    /// The same transform with other frame names: the explicit escape hatch from frame
    /// checking (for example to hand a pose to untyped code).
    #[inline]
    #[must_use]
    pub const fn with_frames<C, D>(self) -> Pose3<C, D, T> {
        Pose3::from_parts(self.rotation, self.translation)
    }

    /// The same transform without frames.
    #[inline]
    #[must_use]
    pub const fn untyped(self) -> Pose3<Any, Any, T> {
        self.with_frames()
    }

    /// True if the rotations are within `rotation_tolerance` radians and the translations
    /// within `translation_tolerance` (Euclidean).
    #[must_use]
    pub fn approx_eq(self, other: Self, rotation_tolerance: T, translation_tolerance: T) -> bool {
        self.rotation.angle_to(other.rotation) <= rotation_tolerance
            && (self.translation - other.translation).norm() <= translation_tolerance
    }
}

impl<A, B, T: Real> Clone for Pose3<A, B, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<A, B, T: Real> Copy for Pose3<A, B, T> {}
impl<A, B, T: Real> PartialEq for Pose3<A, B, T> {
    fn eq(&self, o: &Self) -> bool {
        self.rotation == o.rotation && self.translation == o.translation
    }
}
impl<A, B, T: Real> Default for Pose3<A, B, T> {
    fn default() -> Self {
        Self::IDENTITY
    }
}
impl<A, B, T: Real> fmt::Debug for Pose3<A, B, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Pose3<{}, {}> {{ rotation: {:?}, translation: {:?} }}",
            short_type_name::<A>(),
            short_type_name::<B>(),
            self.rotation,
            self.translation
        )
    }
}

impl<A, B, C, T: Real> Mul<Pose3<B, C, T>> for Pose3<A, B, T> {
    type Output = Pose3<A, C, T>;
    /// T^A_C = T^A_B T^B_C (seed eq. 5.3).
    #[inline]
    fn mul(self, rhs: Pose3<B, C, T>) -> Pose3<A, C, T> {
        self.compose(rhs)
    }
}

impl<A, B, T: Real> Mul<Point3<B, T>> for Pose3<A, B, T> {
    type Output = Point3<A, T>;
    /// p^A = T^A_B p^B (seed eq. 5.2).
    #[inline]
    fn mul(self, p: Point3<B, T>) -> Point3<A, T> {
        Point3::from_coords(self.transform_point(p.coords()))
    }
}

impl<T: Real> Mul<Vector3<T>> for Pose3<Any, Any, T> {
    type Output = Vector3<T>;
    /// Applies an untyped transform to a point (seed eq. 5.2). Frame-typed poses take a
    /// [`Point3`] instead.
    #[inline]
    fn mul(self, p: Vector3<T>) -> Vector3<T> {
        self.transform_point(p)
    }
}
