//! `Rot3`: the rotation matrix (seed §1), and the exact conversions between matrices and
//! quaternions.
//!
//! | from → to | method | algorithm |
//! |---|---|---|
//! | quaternion → matrix | [`Rot3::from_quat`], `From<Quat>` | seed eq. 4.2 on the unit quaternion |
//! | matrix → quaternion | [`Quat::from_matrix`], [`Rot3::to_quat`] | Shepperd/Markley pivot (ALGORITHMS.md A.1) |
//! | noisy matrix → nearest rotation | [`Rot3::nearest`], [`Quat::nearest_to_matrix`] | Bar-Itzhack's 4×4 eigenvector (A.7) |

use super::quat_pair::QuatPair;
use crate::linalg::{self, Mat3};
use crate::{Error, Quat, Real, Vector3};
use core::ops::{Mul, MulAssign};

/// The default orthonormality tolerance of [`Rot3::from_rows`] and [`Quat::from_matrix`]:
/// inputs with max |(MᵀM − I)ᵢⱼ| up to this are taken as their nearest rotation.
pub const DEFAULT_ORTHONORMAL_TOLERANCE: f64 = 1e-6;

/// A rotation matrix R ∈ SO(3) (seed eq. 1.1): orthonormal columns (the axes of the rotated
/// frame, seed §1) and determinant +1. Stored as rows.
///
/// Constructors validate: a matrix within the tolerance of SO(3) is replaced by its nearest
/// rotation (exactly, not by a closed form that is merely close), anything else is an error.
///
/// ```
/// use posekit::{Rot3, Vector3};
/// // 90° about z: the columns are the images of x, y, z.
/// let r = Rot3::from_rows([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).unwrap();
/// assert_eq!(r * Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
/// assert_eq!(r.inverse() * r, Rot3::IDENTITY);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Rot3<T = f64> {
    rows: Mat3<T>,
}

impl<T: Real> Default for Rot3<T> {
    fn default() -> Self {
        Self::IDENTITY
    }
}

/// Below this deviation from orthonormality a matrix is a rotation up to its rounding, and
/// the Shepperd pivot alone is as accurate as the projection.
#[inline]
fn rounding_level<T: Real>() -> T {
    T::from_f64(16.0) * T::EPSILON
}

/// Checks a matrix: finite, right-handed, within `tolerance` of orthonormal. Returns whether
/// it is orthonormal to rounding (`true`) or needs projecting (`false`).
fn validate<T: Real>(m: &Mat3<T>, tolerance: T) -> Result<bool, Error> {
    if tolerance.is_nan() {
        return Err(Error::NonFinite {
            what: "orthonormality tolerance",
        });
    }
    if !m.iter().flatten().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            what: "rotation matrix",
        });
    }
    let det = linalg::mat3_det(m);
    if det <= T::ZERO {
        return Err(Error::NotRightHanded {
            determinant: det.to_f64(),
        });
    }
    let dev = linalg::orthonormality_deviation(m);
    if dev <= rounding_level::<T>() {
        return Ok(true);
    }
    if dev > tolerance {
        return Err(Error::NotOrthonormal {
            deviation: dev.to_f64(),
            tolerance: tolerance.to_f64(),
        });
    }
    Ok(false)
}

impl<T: Real> Rot3<T> {
    /// The identity matrix.
    pub const IDENTITY: Self = Self {
        rows: [
            [T::ONE, T::ZERO, T::ZERO],
            [T::ZERO, T::ONE, T::ZERO],
            [T::ZERO, T::ZERO, T::ONE],
        ],
    };

    /// A rotation from its rows, checked against [`DEFAULT_ORTHONORMAL_TOLERANCE`].
    ///
    /// The matrix is replaced by its nearest rotation in the Frobenius norm (for one that is
    /// orthonormal to rounding that changes only the last bits, and makes it exact).
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NotRightHanded`] (det ≤ 0), [`Error::NotOrthonormal`].
    ///
    /// ```
    /// use posekit::{Error, Rot3};
    /// let flip = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]];
    /// assert_eq!(Rot3::from_rows(flip), Err(Error::NotRightHanded { determinant: -1.0 }));
    /// ```
    pub fn from_rows(rows: Mat3<T>) -> Result<Self, Error> {
        Self::from_rows_with_tolerance(rows, T::from_f64(DEFAULT_ORTHONORMAL_TOLERANCE))
    }

    /// As [`Rot3::from_rows`], with the orthonormality tolerance given (max |(MᵀM − I)ᵢⱼ|).
    ///
    /// # Errors
    /// As [`Rot3::from_rows`].
    ///
    /// ```
    /// use posekit::Rot3;
    /// let m = [[1.0_f64, 1e-4, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    /// assert!(Rot3::from_rows(m).is_err());
    /// let r = Rot3::from_rows_with_tolerance(m, 1e-3).unwrap();
    /// assert!((r.to_rows()[0][1] - 5e-5).abs() < 1e-12);
    /// ```
    pub fn from_rows_with_tolerance(rows: Mat3<T>, tolerance: T) -> Result<Self, Error> {
        validate(&rows, tolerance)?;
        Ok(Self {
            rows: nearest_rows(&rows)?,
        })
    }

    /// A rotation from its columns (the rotated axes, seed §1), checked as
    /// [`Rot3::from_rows`].
    ///
    /// # Errors
    /// As [`Rot3::from_rows`].
    ///
    /// ```
    /// use posekit::Rot3;
    /// let r = Rot3::from_cols([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]).unwrap();
    /// assert_eq!(r.to_rows()[1][0], 1.0);
    /// ```
    pub fn from_cols(cols: Mat3<T>) -> Result<Self, Error> {
        Self::from_rows(linalg::mat3_transpose(&cols))
    }

    /// The nearest rotation to any 3×3 matrix in the Frobenius norm (the orthogonal polar
    /// factor with the determinant fixed), through the quaternion eigenvector of
    /// Bar-Itzhack (ALGORITHMS.md A.1, A.7). No tolerance: use it for noisy input.
    ///
    /// # Errors
    /// [`Error::NonFinite`]; [`Error::NoUniqueNearestRotation`] for degenerate matrices (for
    /// example the zero matrix).
    ///
    /// ```
    /// use posekit::Rot3;
    /// let noisy = [[1.0, 0.01, 0.0], [-0.01, 1.0, 0.02], [0.0, 0.0, 0.98]];
    /// let r = Rot3::nearest(noisy).unwrap();
    /// assert!(r.orthonormality_error() < 1e-15);
    /// ```
    pub fn nearest(m: Mat3<T>) -> Result<Self, Error> {
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { what: "matrix" });
        }
        Ok(Self {
            rows: nearest_rows(&m)?,
        })
    }

    /// From rows that are already a rotation; no check.
    ///
    /// ```
    /// use posekit::Rot3;
    /// let r: Rot3 = Rot3::from_rows_unchecked([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    /// assert_eq!(r, Rot3::IDENTITY);
    /// ```
    #[inline]
    #[must_use]
    pub const fn from_rows_unchecked(rows: Mat3<T>) -> Self {
        Self { rows }
    }

    /// The rows.
    #[inline]
    #[must_use]
    pub const fn to_rows(self) -> Mat3<T> {
        self.rows
    }

    /// The columns: the rotated x, y and z axes.
    ///
    /// ```
    /// use posekit::Rot3;
    /// assert_eq!(Rot3::<f64>::IDENTITY.to_cols()[2], [0.0, 0.0, 1.0]);
    /// ```
    #[inline]
    #[must_use]
    pub fn to_cols(self) -> Mat3<T> {
        linalg::mat3_transpose(&self.rows)
    }

    /// Column `j` (0, 1 or 2) as a vector: the rotated axis.
    ///
    /// # Panics
    /// If `j > 2`.
    #[inline]
    #[must_use]
    pub fn col(self, j: usize) -> Vector3<T> {
        Vector3::new(self.rows[0][j], self.rows[1][j], self.rows[2][j])
    }

    /// The rotation matrix of a unit quaternion (seed eq. 4.2).
    ///
    /// ```
    /// use posekit::{Quat, Rot3};
    /// let r = Rot3::from_quat(Quat::from_xyzw(1.0, 0.0, 0.0, 0.0).unwrap());
    /// assert_eq!(r.to_rows(), [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]);
    /// ```
    ///
    /// Each diagonal entry takes the better conditioned of the two forms of eq. 4.2:
    /// `1 − 2(y² + z²)` while the subtracted part is small (near the identity, where it keeps
    /// the exact 1), `w² + x² − y² − z²` otherwise (where `2(y² + z²)` would round at the
    /// magnitude of 2). Measured ≤ 2 ulp against mpmath (tests/accuracy.rs).
    #[must_use]
    pub fn from_quat(q: Quat<T>) -> Self {
        let [x, y, z, w] = q.to_array();
        let (xx, yy, zz, ww) = (x * x, y * y, z * z, w * w);
        let diag = |a: T, b: T, c: T, d: T| {
            // a = the square on this axis, b + c = the other two, d = w².
            if b + c <= T::HALF * T::HALF {
                T::ONE - T::TWO * (b + c)
            } else {
                (d + a) - (b + c)
            }
        };
        let (xy, xz, yz) = (x * y, x * z, y * z);
        let (wx, wy, wz) = (w * x, w * y, w * z);
        let two = T::TWO;
        Self {
            rows: [
                [diag(xx, yy, zz, ww), two * (xy - wz), two * (xz + wy)],
                [two * (xy + wz), diag(yy, xx, zz, ww), two * (yz - wx)],
                [two * (xz - wy), two * (yz + wx), diag(zz, xx, yy, ww)],
            ],
        }
    }

    /// The unit quaternion of this rotation (Shepperd/Markley pivot, few ulp everywhere).
    #[inline]
    #[must_use]
    pub fn to_quat(self) -> Quat<T> {
        shepperd(&self.rows)
    }

    /// The inverse rotation: the transpose (seed eq. 1.4).
    #[inline]
    #[must_use]
    pub fn inverse(self) -> Self {
        Self {
            rows: linalg::mat3_transpose(&self.rows),
        }
    }

    /// The matrix product `self · rhs` (seed eq. 1.3): `R_w_c = R_w_r * R_r_c`.
    #[inline]
    #[must_use]
    pub fn compose(self, rhs: Self) -> Self {
        Self {
            rows: linalg::mat3_mul(&self.rows, &rhs.rows),
        }
    }

    /// `R p` (seed eq. 1.2): `p_in_w = R_w_r * p_in_r`.
    #[inline]
    #[must_use]
    pub fn rotate(self, p: Vector3<T>) -> Vector3<T> {
        let r = &self.rows;
        Vector3::new(
            r[0][0] * p.x + r[0][1] * p.y + r[0][2] * p.z,
            r[1][0] * p.x + r[1][1] * p.y + r[1][2] * p.z,
            r[2][0] * p.x + r[2][1] * p.y + r[2][2] * p.z,
        )
    }

    /// The rotation angle θ ∈ [0, π], through the pivoted quaternion (never the
    /// `acos((tr R − 1)/2)` of seed eq. 3.3, which loses all digits near 0).
    ///
    /// ```
    /// use posekit::{Rot3, Vector3};
    /// let r = Rot3::from_rotvec(Vector3::new(0.0, 1e-10_f64, 0.0)).unwrap();
    /// assert!((r.angle() - 1e-10).abs() < 1e-25);
    /// ```
    #[inline]
    #[must_use]
    pub fn angle(self) -> T {
        self.to_quat().angle()
    }

    /// The geodesic distance to `other` in radians.
    #[inline]
    #[must_use]
    pub fn angle_to(self, other: Self) -> T {
        self.to_quat().angle_to(other.to_quat())
    }

    /// True if the two rotations are within `tolerance` radians of each other.
    ///
    /// ```
    /// use posekit::{Rot3, Vector3};
    /// let a = Rot3::from_rotvec(Vector3::new(0.0, 0.0, 1.0)).unwrap();
    /// let b = Rot3::from_rotvec(Vector3::new(0.0, 0.0, 1.0 + 1e-13)).unwrap();
    /// assert!(a.approx_eq(b, 1e-12));
    /// ```
    #[inline]
    #[must_use]
    pub fn approx_eq(self, other: Self, tolerance: T) -> bool {
        self.angle_to(other) <= tolerance
    }

    /// max |(RᵀR − I)ᵢⱼ|: rounding drift, for example after many compositions.
    #[inline]
    #[must_use]
    pub fn orthonormality_error(self) -> T {
        linalg::orthonormality_deviation(&self.rows)
    }

    /// The determinant (+1 up to rounding).
    #[inline]
    #[must_use]
    pub fn determinant(self) -> T {
        linalg::mat3_det(&self.rows)
    }
}

impl<T: Real> Quat<T> {
    /// The quaternion of a rotation matrix given by rows, checked against
    /// [`DEFAULT_ORTHONORMAL_TOLERANCE`]: Shepperd/Markley pivoting for matrices that are
    /// orthonormal to rounding, the exact nearest rotation for noisier ones.
    ///
    /// # Errors
    /// As [`Rot3::from_rows`].
    ///
    /// ```
    /// use posekit::Quat;
    /// // 180° about x: the trace-only formula divides by w = 0 here.
    /// let q = Quat::from_matrix([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]]).unwrap();
    /// assert_eq!(q.to_array(), [1.0, 0.0, 0.0, 0.0]);
    /// ```
    pub fn from_matrix(rows: Mat3<T>) -> Result<Self, Error> {
        Self::from_matrix_with_tolerance(rows, T::from_f64(DEFAULT_ORTHONORMAL_TOLERANCE))
    }

    /// As [`Quat::from_matrix`] with the orthonormality tolerance given.
    ///
    /// # Errors
    /// As [`Rot3::from_rows`].
    pub fn from_matrix_with_tolerance(rows: Mat3<T>, tolerance: T) -> Result<Self, Error> {
        matrix_quat_pair(&rows, tolerance).map(QuatPair::round)
    }

    /// The quaternion of the nearest rotation to any 3×3 matrix (Frobenius norm); see
    /// [`Rot3::nearest`].
    ///
    /// # Errors
    /// [`Error::NonFinite`], [`Error::NoUniqueNearestRotation`].
    ///
    /// ```
    /// use posekit::Quat;
    /// let q = Quat::nearest_to_matrix([[2.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.0, 0.0, 2.0]]).unwrap();
    /// assert_eq!(q.canonical(), Quat::IDENTITY);
    /// ```
    pub fn nearest_to_matrix(m: Mat3<T>) -> Result<Self, Error> {
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { what: "matrix" });
        }
        Ok(shepperd(&nearest_rows(&m)?))
    }

    /// The rotation matrix of this quaternion (seed eq. 4.2).
    #[inline]
    #[must_use]
    pub fn to_rot3(self) -> Rot3<T> {
        Rot3::from_quat(self)
    }

    /// The rotation matrix as rows (seed eq. 4.2).
    ///
    /// ```
    /// use posekit::Quat;
    /// assert_eq!(Quat::<f64>::IDENTITY.to_matrix()[1], [0.0, 1.0, 0.0]);
    /// ```
    #[inline]
    #[must_use]
    pub fn to_matrix(self) -> Mat3<T> {
        Rot3::from_quat(self).to_rows()
    }
}

/// The quaternion of a validated matrix: Shepperd's pivot on the matrix itself when it is
/// orthonormal to rounding, on its nearest rotation otherwise.
pub(crate) fn matrix_quat_pair<T: Real>(
    rows: &Mat3<T>,
    tolerance: T,
) -> Result<QuatPair<T>, Error> {
    if validate(rows, tolerance)? {
        Ok(QuatPair::from_matrix(rows))
    } else {
        Ok(QuatPair::from_matrix(&nearest_rows(rows)?))
    }
}

/// Shepperd's pivot in Markley's form (ALGORITHMS.md A.1), see [`QuatPair::from_matrix`].
#[inline]
fn shepperd<T: Real>(m: &Mat3<T>) -> Quat<T> {
    QuatPair::from_matrix(m).round()
}

/// The nearest rotation to `m` (Frobenius norm): the polar factor by compensated
/// Newton–Schulz steps where they converge (near-orthogonal, det > 0: every input within the
/// validation tolerance), Bar-Itzhack's eigenvector for anything else.
fn nearest_rows<T: Real>(m: &Mat3<T>) -> Result<Mat3<T>, Error> {
    // The nearest rotation of s·M (s > 0) is that of M: far from unit magnitude, scale by a
    // power of two so that no product below overflows or underflows. (Near it, scaling would
    // only move a near-rotation away from orthogonal.)
    let big = m.iter().flatten().fold(T::ZERO, |b, v| b.max(v.abs()));
    if big == T::ZERO {
        return Err(Error::NoUniqueNearestRotation);
    }
    let (low, high) = (T::from_f64(0.125), T::from_f64(8.0));
    let s = if big < low || big > high {
        big.recip_pow2_scale()
    } else {
        T::ONE
    };
    let m = &m.map(|r| r.map(|v| v * s));
    if linalg::mat3_det(m) > T::ZERO {
        if let Some(p) = linalg::polar_factor(m) {
            return Ok(p);
        }
    }
    Ok(Rot3::from_quat(nearest_quat(m)?).rows)
}

/// The quaternion q maximising tr(R(q)ᵀ M), i.e. of the Frobenius-nearest rotation: the top
/// eigenvector of Bar-Itzhack's symmetric 4×4 matrix N(M) with qᵀNq = tr(R(q)ᵀM).
fn nearest_quat<T: Real>(m: &Mat3<T>) -> Result<Quat<T>, Error> {
    let [[b00, b01, b02], [b10, b11, b12], [b20, b21, b22]] = *m;
    let n = [
        [b00 - b11 - b22, b01 + b10, b02 + b20, b21 - b12],
        [b01 + b10, b11 - b00 - b22, b12 + b21, b02 - b20],
        [b02 + b20, b12 + b21, b22 - b00 - b11, b10 - b01],
        [b21 - b12, b02 - b20, b10 - b01, b00 + b11 + b22],
    ];
    let q = linalg::sym4_top_eigenvector(n).ok_or(Error::NoUniqueNearestRotation)?;
    Quat::from_array(q)
}

impl<T: Real> From<Quat<T>> for Rot3<T> {
    #[inline]
    fn from(q: Quat<T>) -> Self {
        Self::from_quat(q)
    }
}

impl<T: Real> From<Rot3<T>> for Quat<T> {
    #[inline]
    fn from(r: Rot3<T>) -> Self {
        r.to_quat()
    }
}

impl<T: Real> Mul for Rot3<T> {
    type Output = Self;
    /// Composition (seed eq. 1.3); see [`Rot3::compose`].
    #[inline]
    fn mul(self, rhs: Self) -> Self {
        self.compose(rhs)
    }
}

impl<T: Real> MulAssign for Rot3<T> {
    #[inline]
    fn mul_assign(&mut self, rhs: Self) {
        *self = self.compose(rhs);
    }
}

impl<T: Real> Mul<Vector3<T>> for Rot3<T> {
    type Output = Vector3<T>;
    /// `R p` (seed eq. 1.2).
    #[inline]
    fn mul(self, p: Vector3<T>) -> Vector3<T> {
        self.rotate(p)
    }
}
