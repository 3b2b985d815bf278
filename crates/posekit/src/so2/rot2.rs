//! `Rot2`: the planar rotation as a unit complex number `cos θ + i sin θ`.
//!
//! | from → to | method |
//! |---|---|
//! | angle ↔ rotation | [`Rot2::from_angle`] (validated), [`Rot2::exp`] (in `lie.rs`), [`Rot2::angle`] ∈ (−π, π] |
//! | (cos, sin) ↔ rotation | [`Rot2::from_cos_sin`] (normalised), [`Rot2::cos`], [`Rot2::sin`] |
//! | 2×2 matrix ↔ rotation | [`Rot2::from_matrix`], [`Rot2::from_matrix_with_tolerance`], [`Rot2::nearest`], [`Rot2::to_matrix`] |

use crate::exact::Pair;
use crate::{Error, Real, Vector2, DEFAULT_ORTHONORMAL_TOLERANCE};
use core::ops::{Mul, MulAssign};

/// A 2×2 matrix as rows.
pub type Mat2<T> = [[T; 2]; 2];

/// A rotation of the plane by θ: the unit complex number `z = cos θ + i sin θ`, acting on
/// points as `p ↦ z p` (the matrix `[[cos θ, −sin θ], [sin θ, cos θ]]`, counter-clockwise for
/// θ > 0).
///
/// Always unit up to rounding: the constructors that take raw numbers normalise them.
///
/// ```
/// use posekit::so2::Rot2;
/// use posekit::Vector2;
/// let r = Rot2::from_angle(std::f64::consts::FRAC_PI_2)?;
/// let p = r * Vector2::new(1.0, 0.0);
/// assert!((p - Vector2::new(0.0, 1.0)).norm() < 1e-16);
/// assert!((r.inverse() * r).angle().abs() < 1e-16);
/// # Ok::<(), posekit::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Rot2<T = f64> {
    cos: T,
    sin: T,
}

impl<T: Real> Default for Rot2<T> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl<T: Real> Rot2<T> {
    /// The identity rotation `1 + 0i`.
    pub const IDENTITY: Self = Self {
        cos: T::ONE,
        sin: T::ZERO,
    };

    /// The rotation by `angle` radians (any finite angle): `(cos θ, sin θ)`.
    ///
    /// # Errors
    /// [`Error::NonFinite`].
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// let r = Rot2::from_angle(7.0)?; // wraps to 7 − 2π
    /// assert!((r.angle() - (7.0 - 2.0 * std::f64::consts::PI)).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_angle(angle: T) -> Result<Self, Error> {
        if !angle.is_finite() {
            return Err(Error::NonFinite { what: "angle" });
        }
        Ok(Self::exp(angle))
    }

    /// The rotation of the complex number `cos + i sin` of any magnitude, normalised (at
    /// twice the working precision, so each component is rounded once).
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::ZeroNorm`] for `(0, 0)`.
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// use posekit::Error;
    /// let r = Rot2::from_cos_sin(0.0, 2e-300)?;
    /// assert_eq!(r.angle(), std::f64::consts::FRAC_PI_2);
    /// assert_eq!(Rot2::from_cos_sin(0.0, 0.0), Err(Error::ZeroNorm));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_cos_sin(cos: T, sin: T) -> Result<Self, Error> {
        if !cos.is_finite() || !sin.is_finite() {
            return Err(Error::NonFinite {
                what: "2D rotation",
            });
        }
        let m = cos.abs().max(sin.abs());
        if m == T::ZERO {
            return Err(Error::ZeroNorm);
        }
        // An exact power-of-two scaling keeps the squares in range for any magnitude.
        let s = m.recip_pow2_scale();
        let (c, sn) = (cos * s, sin * s);
        let n = Pair::product(c, c).add(Pair::product(sn, sn)).sqrt();
        Ok(Self {
            cos: Pair::from(c).div(n).value(),
            sin: Pair::from(sn).div(n).value(),
        })
    }

    /// From `(cos θ, sin θ)` that are already of unit norm; no check, no normalisation.
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// assert_eq!(Rot2::from_cos_sin_unchecked(-1.0, 0.0).angle(), std::f64::consts::PI);
    /// ```
    #[inline]
    #[must_use]
    pub const fn from_cos_sin_unchecked(cos: T, sin: T) -> Self {
        Self { cos, sin }
    }

    /// cos θ: the real part.
    #[inline]
    #[must_use]
    pub const fn cos(self) -> T {
        self.cos
    }

    /// sin θ: the imaginary part.
    #[inline]
    #[must_use]
    pub const fn sin(self) -> T {
        self.sin
    }

    /// The angle θ ∈ (−π, π]: `atan2(sin, cos)`, with the half turn (sin = ±0, cos < 0)
    /// always `+π` and the identity `+0`.
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// let half_turn = Rot2::from_cos_sin(-1.0, -0.0)?;
    /// assert_eq!(half_turn.angle(), std::f64::consts::PI);
    /// assert!((Rot2::from_angle(-3.0_f64)?.angle() + 3.0).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn angle(self) -> T {
        if self.sin == T::ZERO {
            return if self.cos < T::ZERO { T::PI } else { T::ZERO };
        }
        self.sin.atan2(self.cos)
    }

    /// The composition `self ∘ rhs` (complex product; angles add). Same as `*`.
    #[inline]
    #[must_use]
    pub fn compose(self, rhs: Self) -> Self {
        Self {
            cos: self.cos * rhs.cos - self.sin * rhs.sin,
            sin: self.sin * rhs.cos + self.cos * rhs.sin,
        }
    }

    /// The inverse rotation: the conjugate `(cos θ, −sin θ)`.
    #[inline]
    #[must_use]
    pub fn inverse(self) -> Self {
        Self {
            cos: self.cos,
            sin: -self.sin,
        }
    }

    /// Rotates a point: `(cos θ x − sin θ y, sin θ x + cos θ y)`.
    #[inline]
    #[must_use]
    pub fn rotate(self, p: Vector2<T>) -> Vector2<T> {
        Vector2::new(
            self.cos * p.x - self.sin * p.y,
            self.sin * p.x + self.cos * p.y,
        )
    }

    /// The geodesic distance to `other`: |angle of `self⁻¹ ∘ other`| ∈ \[0, π\].
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// let a = Rot2::from_angle(3.0)?;
    /// let b = Rot2::from_angle(-3.0)?;
    /// assert!((a.angle_to(b) - (2.0 * std::f64::consts::PI - 6.0)).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[inline]
    #[must_use]
    pub fn angle_to(self, other: Self) -> T {
        self.inverse().compose(other).angle().abs()
    }

    /// True if the two rotations are within `tolerance` radians of each other.
    #[inline]
    #[must_use]
    pub fn approx_eq(self, other: Self, tolerance: T) -> bool {
        self.angle_to(other) <= tolerance
    }

    /// The rotation matrix `[[cos θ, −sin θ], [sin θ, cos θ]]` as rows.
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// let m = Rot2::from_cos_sin(0.0, 1.0)?.to_matrix();
    /// assert_eq!(m, [[0.0, -1.0], [1.0, 0.0]]);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[inline]
    #[must_use]
    pub fn to_matrix(self) -> Mat2<T> {
        [[self.cos, -self.sin], [self.sin, self.cos]]
    }

    /// The rotation of a 2×2 matrix given by rows, checked against
    /// [`DEFAULT_ORTHONORMAL_TOLERANCE`] like [`Rot3::from_rows`](crate::Rot3::from_rows):
    /// within the tolerance the matrix is replaced by its nearest rotation.
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotRightHanded`] (det ≤ 0), [`Error::NotOrthonormal`]
    /// (max |(MᵀM − I)ᵢⱼ| above the tolerance).
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// use posekit::Error;
    /// let r = Rot2::from_matrix([[0.0, -1.0], [1.0, 0.0]])?;
    /// assert_eq!(r.angle(), std::f64::consts::FRAC_PI_2);
    /// let flip = [[1.0, 0.0], [0.0, -1.0]];
    /// assert_eq!(Rot2::from_matrix(flip), Err(Error::NotRightHanded { determinant: -1.0 }));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_matrix(m: Mat2<T>) -> Result<Self, Error> {
        Self::from_matrix_with_tolerance(m, T::from_f64(DEFAULT_ORTHONORMAL_TOLERANCE))
    }

    /// As [`Rot2::from_matrix`], with the orthonormality tolerance given.
    ///
    /// # Errors
    /// As [`Rot2::from_matrix`].
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// let m = [[1.0, 1e-4], [0.0, 1.0]];
    /// assert!(Rot2::from_matrix(m).is_err());
    /// assert!(Rot2::from_matrix_with_tolerance(m, 1e-3).is_ok());
    /// ```
    pub fn from_matrix_with_tolerance(m: Mat2<T>, tolerance: T) -> Result<Self, Error> {
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                what: "rotation matrix",
            });
        }
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        if det <= T::ZERO {
            return Err(Error::NotRightHanded {
                determinant: det.to_f64(),
            });
        }
        let [[a, b], [c, d]] = m;
        // MᵀM − I
        let dev = (a * a + c * c - T::ONE)
            .abs()
            .max((b * b + d * d - T::ONE).abs())
            .max((a * b + c * d).abs());
        if dev > tolerance {
            return Err(Error::NotOrthonormal {
                deviation: dev.to_f64(),
                tolerance: tolerance.to_f64(),
            });
        }
        Self::nearest(m)
    }

    /// The nearest rotation to any 2×2 matrix in the Frobenius norm: the one maximising
    /// `tr(Rᵀ M) = cos θ (m₀₀ + m₁₁) + sin θ (m₁₀ − m₀₁)`, i.e. `(cos, sin) ∝ (m₀₀ + m₁₁,
    /// m₁₀ − m₀₁)`. No tolerance: use it for noisy input. For a rotation matrix it returns the
    /// rotation itself to rounding.
    ///
    /// # Errors
    /// [`Error::NonFinite`]; [`Error::NoUniqueNearestRotation`] when both sums are zero (for
    /// example the zero matrix or a reflection `[[1, 0], [0, −1]]`).
    ///
    /// ```
    /// use posekit::so2::Rot2;
    /// let r = Rot2::nearest([[2.0, 0.1], [-0.1, 2.0]])?;
    /// assert!((r.angle() + 0.05_f64.atan()).abs() < 1e-16);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn nearest(m: Mat2<T>) -> Result<Self, Error> {
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { what: "matrix" });
        }
        // Halved first, so that the sums cannot overflow.
        let h = |v: T| v * T::HALF;
        let cos = h(m[0][0]) + h(m[1][1]);
        let sin = h(m[1][0]) - h(m[0][1]);
        match Self::from_cos_sin(cos, sin) {
            Err(Error::ZeroNorm) => Err(Error::NoUniqueNearestRotation),
            other => other,
        }
    }
}

impl<T: Real> Mul for Rot2<T> {
    type Output = Self;
    /// Composition; see [`Rot2::compose`].
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(rhs)
    }
}

impl<T: Real> MulAssign for Rot2<T> {
    #[inline]
    fn mul_assign(&mut self, rhs: Self) {
        *self = self.compose(rhs);
    }
}

impl<T: Real> Mul<Vector2<T>> for Rot2<T> {
    type Output = Vector2<T>;
    /// Rotates a point; see [`Rot2::rotate`].
    #[inline]
    fn mul(self, p: Vector2<T>) -> Vector2<T> {
        self.rotate(p)
    }
}
