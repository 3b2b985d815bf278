//! The 6D continuous representation of Zhou et al. (2019) (the note's ref [9]): the first
//! two columns of the rotation matrix, mapped back by Gram–Schmidt.
//!
//! | from → to | method | algorithm |
//! |---|---|---|
//! | 6D → matrix | [`Rot3::from_sixd`] | Gram–Schmidt on the two columns, third = cross product |
//! | matrix → 6D | [`Rot3::to_sixd`] | the first two columns |

use crate::{Error, Quat, Real, Rot3, Vector3};

/// Two 3-vectors whose Gram–Schmidt orthonormalisation gives the first two columns of a
/// rotation matrix. Continuous over all of SO(3), which is why networks learn it well.
///
/// ```
/// use posekit::{Rot3, SixD, Vector3};
/// let six = SixD::new(Vector3::new(2.0, 0.0, 0.0), Vector3::new(1.0, 1.0, 0.0));
/// let r = Rot3::from_sixd(six).unwrap();
/// assert_eq!(r, Rot3::IDENTITY);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct SixD<T = f64> {
    /// The first column (any non-zero length).
    pub c0: Vector3<T>,
    /// The second column (any vector not parallel to `c0`).
    pub c1: Vector3<T>,
}

impl<T: Real> SixD<T> {
    /// Two columns.
    #[must_use]
    pub const fn new(c0: Vector3<T>, c1: Vector3<T>) -> Self {
        Self { c0, c1 }
    }

    /// From `[c0x, c0y, c0z, c1x, c1y, c1z]`.
    #[must_use]
    pub fn from_array(a: [T; 6]) -> Self {
        Self::new(
            Vector3::new(a[0], a[1], a[2]),
            Vector3::new(a[3], a[4], a[5]),
        )
    }

    /// As `[c0x, c0y, c0z, c1x, c1y, c1z]`.
    #[must_use]
    pub fn to_array(self) -> [T; 6] {
        [
            self.c0.x, self.c0.y, self.c0.z, self.c1.x, self.c1.y, self.c1.z,
        ]
    }
}

impl<T: Real> Rot3<T> {
    /// The rotation of a 6D representation: b₁ = c₀/‖c₀‖, b₂ = the unit part of c₁
    /// orthogonal to b₁, b₃ = b₁ × b₂ (Zhou et al. 2019, eq. 16).
    ///
    /// # Errors
    /// [`Error::NonFinite`]; [`Error::DegenerateSixD`] when c₀ is zero or c₁ is parallel to
    /// it (its orthogonal part is below rounding).
    ///
    /// ```
    /// use posekit::{Error, Rot3, SixD, Vector3};
    /// let bad = SixD::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(2.0, 4.0, 6.0));
    /// assert_eq!(Rot3::from_sixd(bad), Err(Error::DegenerateSixD));
    /// ```
    pub fn from_sixd(six: SixD<T>) -> Result<Self, Error> {
        if !six.c0.is_finite() || !six.c1.is_finite() {
            return Err(Error::NonFinite {
                what: "6D representation",
            });
        }
        let b1 = six.c0.normalized().map_err(|_| Error::DegenerateSixD)?;
        // c₁'s length does not matter: bring it to unit magnitude by an exact power of two
        // (subnormal and huge columns alike).
        let m = six.c1.max_abs();
        if m == T::ZERO {
            return Err(Error::DegenerateSixD);
        }
        let c1 = six.c1 * m.recip_pow2_scale();
        let u2 = c1 - b1 * b1.dot(c1);
        if u2.norm() <= T::from_f64(8.0) * T::EPSILON * c1.norm() {
            return Err(Error::DegenerateSixD);
        }
        // Gram–Schmidt twice ("twice is enough", Giraud et al. 2005): one pass leaves
        // b₁·b₂ ≈ ε / sin∠(c₀, c₁), the second brings it to rounding.
        let u2 = u2 - b1 * b1.dot(u2);
        let b2 = u2.normalized().map_err(|_| Error::DegenerateSixD)?;
        let b3 = b1.cross(b2);
        Ok(Self::from_rows_unchecked([
            [b1.x, b2.x, b3.x],
            [b1.y, b2.y, b3.y],
            [b1.z, b2.z, b3.z],
        ]))
    }

    /// The first two columns.
    ///
    /// ```
    /// use posekit::{Rot3, Vector3};
    /// let six = Rot3::<f64>::IDENTITY.to_sixd();
    /// assert_eq!(six.c1, Vector3::new(0.0, 1.0, 0.0));
    /// ```
    #[must_use]
    pub fn to_sixd(self) -> SixD<T> {
        SixD::new(self.col(0), self.col(1))
    }
}

impl<T: Real> Quat<T> {
    /// The rotation of a 6D representation; see [`Rot3::from_sixd`].
    ///
    /// # Errors
    /// As [`Rot3::from_sixd`].
    pub fn from_sixd(six: SixD<T>) -> Result<Self, Error> {
        Rot3::from_sixd(six).map(|r| r.to_quat())
    }

    /// The 6D representation (first two matrix columns, seed eq. 4.2).
    #[must_use]
    pub fn to_sixd(self) -> SixD<T> {
        self.to_rot3().to_sixd()
    }
}
