//! Euler angles (seed §2) in all 12 sequences, intrinsic and extrinsic, with SciPy's strings.
//!
//! | from → to | method | algorithm |
//! |---|---|---|
//! | Euler → quaternion, matrix | [`Quat::from_euler`], [`Rot3::from_euler`] | product of the three elementary quaternions at twice the precision |
//! | quaternion → Euler | [`Quat::to_euler`] | Bernardes & Viollet (2022), ALGORITHMS.md A.2 |
//! | matrix ↔ Euler | [`Rot3::from_euler`], [`Rot3::to_euler`] | through the pivoted quaternion (A.3) |
//!
//! Sequences are SciPy's: lower case is extrinsic (rotations about the fixed axes, applied
//! left to right), upper case intrinsic (about the moving axes). The note's roll–pitch–yaw
//! `R = R_z(γ) R_y(β) R_x(α)` (seed eq. 2.1) is extrinsic `"xyz"` with angles `[α, β, γ]`,
//! which is also intrinsic `"ZYX"` with angles `[γ, β, α]`.

use super::quat_pair::QuatPair;
use crate::error::EulerSequenceError;
use crate::{Error, Quat, Real, Rot3};
use core::fmt;
use core::str::FromStr;

/// One of the 24 Euler sequences: three axes (consecutive ones different) and whether they
/// are fixed (extrinsic) or moving (intrinsic).
///
/// ```
/// use posekit::EulerSeq;
/// let s: EulerSeq = "ZYX".parse().unwrap();
/// assert!(s.is_intrinsic());
/// assert_eq!(s.to_string(), "ZYX");
/// assert!("zYx".parse::<EulerSeq>().is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct EulerSeq {
    axes: [u8; 3],
    extrinsic: bool,
}

impl EulerSeq {
    /// All 24 sequences: the 12 extrinsic ones (`"xyz"` … `"zyz"`), then the 12 intrinsic.
    pub const ALL: [EulerSeq; 24] = {
        const ORDERS: [[u8; 3]; 12] = [
            [0, 1, 2],
            [0, 2, 1],
            [1, 0, 2],
            [1, 2, 0],
            [2, 0, 1],
            [2, 1, 0],
            [0, 1, 0],
            [0, 2, 0],
            [1, 0, 1],
            [1, 2, 1],
            [2, 0, 2],
            [2, 1, 2],
        ];
        let mut all = [EulerSeq {
            axes: [0, 1, 2],
            extrinsic: true,
        }; 24];
        let mut i = 0;
        while i < 12 {
            all[i] = EulerSeq {
                axes: ORDERS[i],
                extrinsic: true,
            };
            all[i + 12] = EulerSeq {
                axes: ORDERS[i],
                extrinsic: false,
            };
            i += 1;
        }
        all
    };

    /// Parses SciPy's string: three of `x`, `y`, `z` (extrinsic) or of `X`, `Y`, `Z`
    /// (intrinsic), no two consecutive ones equal.
    ///
    /// # Errors
    /// [`Error::InvalidEulerSequence`] saying what is wrong.
    ///
    /// ```
    /// use posekit::{EulerSeq, Error};
    /// use posekit::error::EulerSequenceError;
    /// assert!(EulerSeq::new("zxz").unwrap().is_proper());
    /// assert_eq!(
    ///     EulerSeq::new("xxy"),
    ///     Err(Error::InvalidEulerSequence { reason: EulerSequenceError::RepeatedAxis })
    /// );
    /// ```
    pub fn new(s: &str) -> Result<Self, Error> {
        let err = |reason| Error::InvalidEulerSequence { reason };
        let b = s.as_bytes();
        if b.len() != 3 {
            return Err(err(EulerSequenceError::Length));
        }
        let mut axes = [0u8; 3];
        let mut upper = 0;
        for (a, &c) in axes.iter_mut().zip(b) {
            *a = match c.to_ascii_lowercase() {
                b'x' => 0,
                b'y' => 1,
                b'z' => 2,
                _ => return Err(err(EulerSequenceError::UnknownAxis)),
            };
            upper += usize::from(c.is_ascii_uppercase());
        }
        if upper != 0 && upper != 3 {
            return Err(err(EulerSequenceError::MixedCase));
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(err(EulerSequenceError::RepeatedAxis));
        }
        Ok(Self {
            axes,
            extrinsic: upper == 0,
        })
    }

    /// The axes in the order of the angles (0 = x, 1 = y, 2 = z).
    #[must_use]
    pub const fn axes(self) -> [u8; 3] {
        self.axes
    }

    /// True for extrinsic (fixed-axis, lower-case) sequences.
    #[must_use]
    pub const fn is_extrinsic(self) -> bool {
        self.extrinsic
    }

    /// Step 0 of the conversion to angles (\[BV22\]): the axes in the extrinsic order of the
    /// computation (an intrinsic sequence reversed), the third one completed to the missing
    /// axis for a proper sequence (`i = k` there), whether the sequence is proper, and
    /// whether (i, j, k) is an even permutation of (x, y, z).
    pub(crate) const fn computation_axes(self) -> ([usize; 3], bool, bool) {
        let [s0, s1, s2] = self.axes;
        let (i, j, k) = if self.extrinsic {
            (s0, s1, s2)
        } else {
            (s2, s1, s0)
        };
        let proper = i == k;
        let k = if proper { 3 - i - j } else { k };
        let (i, j, k) = (i as usize, j as usize, k as usize);
        ([i, j, k], proper, (i + 1) % 3 == j)
    }

    /// True for intrinsic (moving-axis, upper-case) sequences.
    #[must_use]
    pub const fn is_intrinsic(self) -> bool {
        !self.extrinsic
    }

    /// True for proper Euler sequences (first axis = last, e.g. `"zxz"`); false for
    /// Tait–Bryan ones (three different axes, e.g. `"xyz"`).
    #[must_use]
    pub const fn is_proper(self) -> bool {
        self.axes[0] == self.axes[2]
    }

    /// The value of the middle angle at which the sequence is singular (gimbal lock):
    /// ±π/2 for Tait–Bryan, 0 and π for proper sequences. Returns the positive one for
    /// Tait–Bryan (π/2) and 0 for proper.
    #[must_use]
    pub fn singular_middle_angle<T: Real>(self) -> T {
        if self.is_proper() {
            T::ZERO
        } else {
            T::FRAC_PI_2
        }
    }
}

impl FromStr for EulerSeq {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self, Error> {
        Self::new(s)
    }
}

impl fmt::Display for EulerSeq {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let base = if self.extrinsic { b'x' } else { b'X' };
        for &a in &self.axes {
            write!(f, "{}", char::from(base + a))?;
        }
        Ok(())
    }
}

/// Euler angles in a given sequence, as returned by [`Quat::to_euler`].
///
/// The angles are in SciPy's ranges: the first and third in (−π, π], the middle one in
/// [−π/2, π/2] (Tait–Bryan) or [0, π] (proper). At gimbal lock the third angle is set to 0
/// and `gimbal_lock` is true: one degree of freedom is lost and only the sum or difference
/// of the outer angles is determined.
#[derive(Clone, Copy, Debug, PartialEq)]
#[must_use = "check `gimbal_lock`: at gimbal lock the third angle is set to zero"]
pub struct EulerAngles<T = f64> {
    /// The sequence the angles belong to.
    pub seq: EulerSeq,
    /// The three angles in radians, in the order of the sequence's axes.
    pub angles: [T; 3],
    /// True if the rotation is at gimbal lock for this sequence (to the last bit of the
    /// middle angle): the third angle was set to 0.
    pub gimbal_lock: bool,
}

/// Wraps an angle in (−2π, 2π] to (−π, π].
#[inline]
fn wrap_pi<T: Real>(a: T) -> T {
    if a > T::PI {
        a - T::TWO * T::PI
    } else if a <= -T::PI {
        a + T::TWO * T::PI
    } else {
        a
    }
}

impl<T: Real> Quat<T> {
    /// The rotation of Euler angles `angles` (radians) in sequence `seq`.
    ///
    /// Extrinsic `"abc"` with angles (α, β, γ) is `R_c(γ) R_b(β) R_a(α)`; intrinsic `"ABC"`
    /// is `R_A(α) R_B(β) R_C(γ)` (seed eq. 2.1 is extrinsic `"xyz"`).
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite angle.
    ///
    /// ```
    /// use posekit::{EulerSeq, Quat};
    /// let (roll, pitch, yaw) = (0.1, 0.2, 0.3);
    /// let a = Quat::from_euler(EulerSeq::new("xyz")?, [roll, pitch, yaw])?;
    /// let b = Quat::from_euler(EulerSeq::new("ZYX")?, [yaw, pitch, roll])?;
    /// assert!(a.approx_eq(b, 1e-15));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_euler(seq: EulerSeq, angles: [T; 3]) -> Result<Self, Error> {
        if !angles.iter().all(|a| a.is_finite()) {
            return Err(Error::NonFinite {
                what: "Euler angles",
            });
        }
        Ok(QuatPair::from_euler(seq, angles).round())
    }

    /// The Euler angles of this rotation in sequence `seq`, by the direct method of
    /// Bernardes & Viollet (2022) (ALGORITHMS.md A.2): no asin or acos, a few ulp at and
    /// near gimbal lock.
    ///
    /// The degenerate branch (third angle set to 0, `gimbal_lock` true) is taken only when
    /// the pair that defines the lost angle is below half an ulp of the quaternion, where its
    /// direction carries no information; everywhere else the general formula is used and
    /// the angles encode the rotation to a few ulp.
    ///
    /// ```
    /// use posekit::{EulerSeq, Quat};
    /// let seq = EulerSeq::new("ZYX").unwrap();
    /// let q = Quat::from_euler(seq, [0.3_f64, 0.2, 0.1]).unwrap();
    /// let e = q.to_euler(seq);
    /// assert!(!e.gimbal_lock);
    /// assert!((e.angles[0] - 0.3).abs() < 1e-15);
    ///
    /// // pitch exactly 90°: gimbal lock, reported
    /// let h = 0.5_f64.sqrt();
    /// let locked = Quat::from_xyzw(0.0, h, 0.0, h).unwrap();
    /// let e = locked.to_euler(seq);
    /// assert!(e.gimbal_lock);
    /// assert_eq!(e.angles[2], 0.0);
    /// ```
    pub fn to_euler(self, seq: EulerSeq) -> EulerAngles<T> {
        // Step 0: the extrinsic order of the computation (intrinsic = reversed extrinsic).
        let ([i, j, k], proper, even) = seq.computation_axes();
        // ε = +1 for an even permutation (x, y, z), (y, z, x), (z, x, y), −1 otherwise.
        let parity = if even { T::ONE } else { -T::ONE };
        let q = self.to_array();
        let w = q[3];

        // Step 1: permute to (a, b, c, d); a Tait–Bryan sequence is turned into a proper one
        // by a 90° rotation about the middle axis (the √2 it introduces cancels in atan2).
        let (a, b, c, d) = if proper {
            (w, q[i], q[j], q[k] * parity)
        } else {
            (
                w - q[j],
                q[i] + q[k] * parity,
                q[j] + w,
                q[k] * parity - q[i],
            )
        };

        // Step 2: the middle angle, from the two norms (no asin/acos anywhere).
        let ab = (a * a + b * b).sqrt();
        let cd = (c * c + d * d).sqrt();
        let mut middle = T::TWO * cd.atan2(ab);

        // Step 3: the half sum and half difference of the outer angles.
        let half_sum = b.atan2(a);
        let half_diff = d.atan2(c);

        // Step 4: the outer angles; degenerate only where the defining pair is below half an
        // ulp of (a, b, c, d) (then its atan2 is noise and dropping it costs < 1 ulp).
        let tiny = T::EPSILON * T::HALF * (ab * ab + cd * cd).sqrt();
        let (first, third) = if seq.extrinsic { (0, 2) } else { (2, 0) };
        let mut angles = [T::ZERO; 3];
        let gimbal_lock = cd <= tiny || ab <= tiny;
        if cd <= tiny {
            angles[0] = T::TWO * half_sum;
        } else if ab <= tiny {
            let sign = if seq.extrinsic { -T::ONE } else { T::ONE };
            angles[0] = T::TWO * half_diff * sign;
        } else {
            angles[first] = half_sum - half_diff;
            angles[third] = half_sum + half_diff;
        }
        if !proper {
            angles[third] *= parity;
            middle -= T::FRAC_PI_2;
        }
        angles[1] = middle;
        angles[0] = wrap_pi(angles[0]);
        angles[2] = wrap_pi(angles[2]);
        EulerAngles {
            seq,
            angles,
            gimbal_lock,
        }
    }
}

impl<T: Real> Rot3<T> {
    /// The rotation matrix of Euler angles; see [`Quat::from_euler`].
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite angle.
    ///
    /// ```
    /// use posekit::{EulerSeq, Rot3};
    /// // seed eq. 2.1 with α = β = 0: a yaw of γ
    /// let g = 0.5_f64;
    /// let r = Rot3::from_euler(EulerSeq::new("xyz")?, [0.0, 0.0, g])?;
    /// assert!((r.to_rows()[0][1] + g.sin()).abs() < 1e-16);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn from_euler(seq: EulerSeq, angles: [T; 3]) -> Result<Self, Error> {
        Quat::from_euler(seq, angles)?; // validates
        Ok(QuatPair::from_euler(seq, angles).to_rot3())
    }

    /// The Euler angles of this rotation (through the pivoted quaternion); see
    /// [`Quat::to_euler`].
    ///
    /// ```
    /// use posekit::{EulerSeq, Rot3};
    /// let e = Rot3::<f64>::IDENTITY.to_euler(EulerSeq::new("zxz").unwrap());
    /// assert!(e.gimbal_lock);
    /// assert_eq!(e.angles, [0.0, 0.0, 0.0]);
    /// ```
    pub fn to_euler(self, seq: EulerSeq) -> EulerAngles<T> {
        self.to_quat().to_euler(seq)
    }
}
