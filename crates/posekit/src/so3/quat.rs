//! `Quat`: the unit quaternion (seed §4), posekit's main rotation type.
//!
//! Storage is `[x, y, z, w]`, scalar last (seed eq. 4.1); the product is Hamilton's
//! (`ij = k`). Scalar-first data goes through [`Quat::from_wxyz`] and [`Quat::to_wxyz`].

use super::quat_pair::QuatPair;
use crate::exact::Pair;
use crate::{Error, Real, Vector3};
use core::ops::{Mul, MulAssign, Neg};

/// A unit quaternion `q = [x, y, z, w] = [sin(θ/2)·u, cos(θ/2)]`: a rotation by θ about the unit
/// axis u (seed eq. 4.1). `q` and `−q` are the same rotation.
///
/// Always unit up to rounding: every constructor that takes raw numbers normalises them,
/// and [`Quat::from_xyzw_unchecked`] is the one way to skip that.
///
/// ```
/// use posekit::{Quat, Vector3};
/// // 90° about z, written scalar last
/// let h = 0.5_f64.sqrt();
/// let q = Quat::from_xyzw(0.0, 0.0, h, h).unwrap();
/// let p = q * Vector3::new(1.0, 0.0, 0.0);
/// assert!((p - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
/// assert_eq!(q.to_wxyz(), [h, 0.0, 0.0, h]);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Quat<T = f64> {
    x: T,
    y: T,
    z: T,
    w: T,
}

impl<T: Real> Default for Quat<T> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<T: Real> Quat<T> {
    /// The identity rotation `[0, 0, 0, 1]`.
    pub const IDENTITY: Self = Self {
        x: T::ZERO,
        y: T::ZERO,
        z: T::ZERO,
        w: T::ONE,
    };

    /// The rotation of the quaternion `x i + y j + z k + w` (scalar last), normalised.
    ///
    /// Any magnitude is accepted (1e-300 … 1e300): the norm is computed after an exact
    /// power-of-two rescaling, so nothing overflows or underflows (ALGORITHMS.md A.11).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite component, [`Error::ZeroNorm`] for the zero
    /// quaternion.
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.0, 0.0, 0.0, 1e-300).unwrap();
    /// assert_eq!(q, Quat::IDENTITY);
    /// ```
    pub fn from_xyzw(x: T, y: T, z: T, w: T) -> Result<Self, Error> {
        let [x, y, z, w] = normalize4([x, y, z, w], "quaternion")?;
        Ok(Self { x, y, z, w })
    }

    /// The rotation of the scalar-first quaternion `w + x i + y j + z k`, normalised.
    ///
    /// # Errors
    /// As [`Quat::from_xyzw`].
    ///
    /// ```
    /// use posekit::Quat;
    /// assert_eq!(Quat::from_wxyz(2.0, 0.0, 0.0, 0.0).unwrap(), Quat::IDENTITY);
    /// ```
    pub fn from_wxyz(w: T, x: T, y: T, z: T) -> Result<Self, Error> {
        Self::from_xyzw(x, y, z, w)
    }

    /// From an array `[x, y, z, w]` (scalar last), normalised.
    ///
    /// # Errors
    /// As [`Quat::from_xyzw`].
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_array([0.0, 0.0, 0.0, 3.0]).unwrap();
    /// assert_eq!(q.to_array(), [0.0, 0.0, 0.0, 1.0]);
    /// ```
    pub fn from_array(q: [T; 4]) -> Result<Self, Error> {
        Self::from_xyzw(q[0], q[1], q[2], q[3])
    }

    /// From components that are already a unit quaternion; no check, no normalisation.
    ///
    /// For callers that hold a unit quaternion by construction. Feeding it a non-unit
    /// quaternion gives results that are not rotations.
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw_unchecked(1.0, 0.0, 0.0, 0.0);
    /// assert_eq!(q.angle(), std::f64::consts::PI);
    /// ```
    #[inline]
    #[must_use]
    pub const fn from_xyzw_unchecked(x: T, y: T, z: T, w: T) -> Self {
        Self { x, y, z, w }
    }

    /// `[x, y, z, w]`, scalar last (seed eq. 4.1).
    #[inline]
    #[must_use]
    pub const fn to_array(self) -> [T; 4] {
        [self.x, self.y, self.z, self.w]
    }

    /// `[w, x, y, z]`, scalar first.
    ///
    /// ```
    /// use posekit::Quat;
    /// assert_eq!(Quat::<f64>::IDENTITY.to_wxyz(), [1.0, 0.0, 0.0, 0.0]);
    /// ```
    #[inline]
    #[must_use]
    pub const fn to_wxyz(self) -> [T; 4] {
        [self.w, self.x, self.y, self.z]
    }

    /// The x (i) component.
    #[inline]
    #[must_use]
    pub const fn x(self) -> T {
        self.x
    }
    /// The y (j) component.
    #[inline]
    #[must_use]
    pub const fn y(self) -> T {
        self.y
    }
    /// The z (k) component.
    #[inline]
    #[must_use]
    pub const fn z(self) -> T {
        self.z
    }
    /// The scalar component.
    #[inline]
    #[must_use]
    pub const fn w(self) -> T {
        self.w
    }
    /// The vector part `[x, y, z]`.
    #[inline]
    #[must_use]
    pub const fn vector(self) -> Vector3<T> {
        Vector3 {
            x: self.x,
            y: self.y,
            z: self.z,
        }
    }

    /// The same rotation with `w ≥ 0`; at `w = 0` the first non-zero of x, y, z is made
    /// positive. Two quaternions of one rotation have the same canonical form.
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.0, -1.0, 0.0, 0.0).unwrap();
    /// assert_eq!(q.canonical().to_array(), [0.0, 1.0, 0.0, 0.0]);
    /// ```
    #[must_use]
    pub fn canonical(self) -> Self {
        if canonical_sign_is_negative([self.x, self.y, self.z, self.w]) {
            -self
        } else {
            self
        }
    }

    /// The inverse rotation: the conjugate `[−v, s]` (seed eq. 4.5).
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.1, 0.2, 0.3, 0.9).unwrap();
    /// assert!((q * q.inverse()).angle() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn inverse(self) -> Self {
        Self {
            x: -self.x,
            y: -self.y,
            z: -self.z,
            w: self.w,
        }
    }

    /// The Hamilton product `self ⊗ rhs` (seed eq. 4.4): first `rhs`, then `self`, so that
    /// `q_w_c = q_w_r * q_r_c`. Same as the `*` operator.
    #[inline]
    #[must_use]
    pub fn compose(self, rhs: Self) -> Self {
        let (a, b) = (self, rhs);
        Self {
            x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
            y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
            w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
        }
    }

    /// Ω₁(q) of seed eq. 4.4: the 4×4 matrix (rows, xyzw order) with `q ⊗ p = Ω₁(q) p`.
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.1, 0.2, 0.3, 0.9).unwrap();
    /// let p = Quat::from_xyzw(-0.4, 0.5, 0.1, 0.7).unwrap();
    /// let m = q.omega1();
    /// let pa = p.to_array();
    /// let prod: Vec<f64> = m.iter().map(|r| (0..4).map(|k| r[k] * pa[k]).sum()).collect();
    /// let expected = (q * p).to_array();
    /// for i in 0..4 { assert!((prod[i] - expected[i]).abs() < 1e-15); }
    /// ```
    #[must_use]
    pub fn omega1(self) -> [[T; 4]; 4] {
        let [q1, q2, q3, q4] = self.to_array();
        [
            [q4, -q3, q2, q1],
            [q3, q4, -q1, q2],
            [-q2, q1, q4, q3],
            [-q1, -q2, -q3, q4],
        ]
    }

    /// Ω₂(q) of seed eq. 4.4: the 4×4 matrix (rows, xyzw order) with `p ⊗ q = Ω₂(q) p`.
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.1, 0.2, 0.3, 0.9).unwrap();
    /// let p = Quat::from_xyzw(-0.4, 0.5, 0.1, 0.7).unwrap();
    /// let m = q.omega2();
    /// let pa = p.to_array();
    /// let prod: Vec<f64> = m.iter().map(|r| (0..4).map(|k| r[k] * pa[k]).sum()).collect();
    /// let expected = (p * q).to_array();
    /// for i in 0..4 { assert!((prod[i] - expected[i]).abs() < 1e-15); }
    /// ```
    #[must_use]
    pub fn omega2(self) -> [[T; 4]; 4] {
        let [q1, q2, q3, q4] = self.to_array();
        [
            [q4, q3, -q2, q1],
            [-q3, q4, q1, q2],
            [q2, -q1, q4, q3],
            [-q1, -q2, -q3, q4],
        ]
    }

    /// Rotates a vector: `q ⊗ [p, 0] ⊗ q⁻¹` (seed eq. 4.3), evaluated as
    /// `p + 2w (v × p) + 2 v × (v × p)`.
    ///
    /// ```
    /// use posekit::{Quat, Vector3};
    /// let q = Quat::from_rotvec(Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2)).unwrap();
    /// let p = q.rotate(Vector3::new(2.0, 0.0, 0.0));
    /// assert!((p - Vector3::new(0.0, 2.0, 0.0)).norm() < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn rotate(self, p: Vector3<T>) -> Vector3<T> {
        let v = self.vector();
        let t = v.cross(p) * T::TWO;
        p + t * self.w + v.cross(t)
    }

    /// The rotation angle θ ∈ [0, π]: `2·atan2(‖v‖, |w|)` (ALGORITHMS.md A.10), accurate near
    /// 0 and near π alike.
    ///
    /// ```
    /// use posekit::{Quat, Vector3};
    /// let q = Quat::from_rotvec(Vector3::new(1e-12, 0.0, 0.0)).unwrap();
    /// assert_eq!(q.angle(), 1e-12);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle(self) -> T {
        T::TWO * self.vector().norm().atan2(self.w.abs())
    }

    /// The geodesic distance to `other`: the angle of `self⁻¹ ⊗ other`, in [0, π]
    /// (invariant to the sign of either quaternion, seed §4.2).
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.1, 0.2, 0.3, 0.9).unwrap();
    /// assert!(q.angle_to(-q) < 1e-15);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle_to(self, other: Self) -> T {
        self.inverse().compose(other).angle()
    }

    /// True if `self` and `other` are the same rotation within `tolerance` radians of
    /// geodesic distance (either sign of either quaternion).
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::from_xyzw(0.1, 0.2, 0.3, 0.9).unwrap();
    /// assert!(q.approx_eq(-q, 1e-12));
    /// assert!(!q.approx_eq(Quat::IDENTITY, 1e-3));
    /// ```
    #[inline]
    #[must_use]
    pub fn approx_eq(self, other: Self, tolerance: T) -> bool {
        self.angle_to(other) <= tolerance
    }

    /// The 4-dimensional dot product `self · other`.
    #[inline]
    #[must_use]
    pub fn dot(self, other: Self) -> T {
        self.x * other.x + self.y * other.y + self.z * other.z + self.w * other.w
    }
}

impl<T: Real> Mul for Quat<T> {
    type Output = Self;
    /// The Hamilton product (seed eq. 4.4); see [`Quat::compose`].
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(rhs)
    }
}

impl<T: Real> MulAssign for Quat<T> {
    #[inline]
    fn mul_assign(&mut self, rhs: Self) {
        *self = self.compose(rhs);
    }
}

impl<T: Real> Mul<Vector3<T>> for Quat<T> {
    type Output = Vector3<T>;
    /// Rotates a vector (seed eq. 4.3); see [`Quat::rotate`].
    #[inline]
    fn mul(self, p: Vector3<T>) -> Vector3<T> {
        self.rotate(p)
    }
}

impl<T: Real> Neg for Quat<T> {
    type Output = Self;
    /// The other quaternion of the same rotation.
    #[inline]
    fn neg(self) -> Self {
        Self {
            x: -self.x,
            y: -self.y,
            z: -self.z,
            w: -self.w,
        }
    }
}

/// True if the quaternion `[x, y, z, w]` must be negated to be canonical (`w ≥ 0`, and at
/// `w = 0` the first non-zero of x, y, z positive).
#[inline]
pub(crate) fn canonical_sign_is_negative<T: Real>(q: [T; 4]) -> bool {
    if q[3] != T::ZERO {
        return q[3] < T::ZERO;
    }
    for c in &q[..3] {
        if *c != T::ZERO {
            return *c < T::ZERO;
        }
    }
    false
}

/// Normalises a 4-vector of any finite magnitude (ALGORITHMS.md A.11), each component
/// rounded once: the norm is carried at twice the precision ([`QuatPair`]), so the result is
/// within ~0.5 ulp of the exact unit quaternion.
///
/// The vector is first scaled by an exact power of two, so that no square overflows or
/// underflows whatever the input's magnitude.
#[inline]
pub(crate) fn normalize4<T: Real>(q: [T; 4], what: &'static str) -> Result<[T; 4], Error> {
    Ok(normalize4_pair(q, what)?.round().to_array())
}

/// As [`normalize4`], before the final rounding.
pub(crate) fn normalize4_pair<T: Real>(
    q: [T; 4],
    what: &'static str,
) -> Result<QuatPair<T>, Error> {
    if !q.iter().all(|c| c.is_finite()) {
        return Err(Error::NonFinite { what });
    }
    let m = q.iter().fold(T::ZERO, |m, c| m.max(c.abs()));
    if m == T::ZERO {
        return Err(Error::ZeroNorm);
    }
    let s = m.recip_pow2_scale();
    Ok(QuatPair::normalized(q.map(|c| Pair::from(c * s))))
}
