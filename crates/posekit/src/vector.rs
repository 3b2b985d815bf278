//! `Vector3`: the 3-vector that rotations act on, and the few operations rotation code needs.

use crate::Real;
use core::ops::{Add, AddAssign, Div, Index, Mul, Neg, Sub, SubAssign};

/// A 3-vector of scalars: a point, a direction, a rotation vector.
///
/// ```
/// use posekit::Vector3;
/// let a = Vector3::new(1.0, 0.0, 0.0);
/// let b = Vector3::new(0.0, 1.0, 0.0);
/// assert_eq!(a.cross(b), Vector3::new(0.0, 0.0, 1.0));
/// assert_eq!((a + b).norm(), 2.0_f64.sqrt());
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Vector3<T = f64> {
    /// First component.
    pub x: T,
    /// Second component.
    pub y: T,
    /// Third component.
    pub z: T,
}

impl<T: Real> Vector3<T> {
    /// The zero vector.
    pub const ZERO: Self = Self {
        x: T::ZERO,
        y: T::ZERO,
        z: T::ZERO,
    };
    /// The unit vector along x.
    pub const X: Self = Self {
        x: T::ONE,
        y: T::ZERO,
        z: T::ZERO,
    };
    /// The unit vector along y.
    pub const Y: Self = Self {
        x: T::ZERO,
        y: T::ONE,
        z: T::ZERO,
    };
    /// The unit vector along z.
    pub const Z: Self = Self {
        x: T::ZERO,
        y: T::ZERO,
        z: T::ONE,
    };

    /// A vector from its components.
    #[inline]
    #[must_use]
    pub const fn new(x: T, y: T, z: T) -> Self {
        Self { x, y, z }
    }

    /// The components as an array `[x, y, z]`.
    #[inline]
    #[must_use]
    pub const fn to_array(self) -> [T; 3] {
        [self.x, self.y, self.z]
    }

    /// Dot product.
    #[inline]
    #[must_use]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Cross product `self × o`.
    #[inline]
    #[must_use]
    pub fn cross(self, o: Self) -> Self {
        Self::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    /// Squared Euclidean norm.
    #[inline]
    #[must_use]
    pub fn norm_squared(self) -> T {
        self.dot(self)
    }

    /// Euclidean norm. Neither overflows nor underflows: below or above the range where the
    /// squares are safe it rescales by an exact power of two first.
    #[inline]
    #[must_use]
    pub fn norm(self) -> T {
        let n2 = self.norm_squared();
        if n2.is_finite() && n2 >= safe_norm_squared_min::<T>() {
            n2.sqrt()
        } else {
            let m = self.max_abs();
            if m == T::ZERO || !m.is_finite() {
                return m;
            }
            let s = m.recip_pow2_scale();
            (self * s).norm_squared().sqrt() / s
        }
    }

    /// The largest absolute component.
    #[inline]
    #[must_use]
    pub fn max_abs(self) -> T {
        self.x.abs().max(self.y.abs()).max(self.z.abs())
    }

    /// True if every component is finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }

    /// The vector scaled to unit length, or [`Error::ZeroNorm`](crate::Error::ZeroNorm) /
    /// [`Error::NonFinite`](crate::Error::NonFinite).
    ///
    /// ```
    /// use posekit::Vector3;
    /// // the squares of these underflow to zero; the result is still exact to rounding
    /// let u = Vector3::new(0.0, 3e-300, 4e-300).normalized().unwrap();
    /// assert!((u - Vector3::new(0.0, 0.6, 0.8)).norm() < 2e-16);
    /// ```
    pub fn normalized(self) -> Result<Self, crate::Error> {
        if !self.is_finite() {
            return Err(crate::Error::NonFinite { what: "vector" });
        }
        let n = self.norm();
        if n == T::ZERO {
            return Err(crate::Error::ZeroNorm);
        }
        // Divide the power-of-two–scaled vector so that tiny and huge inputs stay exact.
        let s = self.max_abs().recip_pow2_scale();
        let scaled = self * s;
        Ok(scaled / scaled.norm())
    }
}

/// Below this squared norm the squares of the components may have lost bits to underflow.
#[inline]
pub(crate) fn safe_norm_squared_min<T: Real>() -> T {
    T::MIN_POSITIVE / (T::EPSILON * T::EPSILON)
}

impl<T: Real> From<[T; 3]> for Vector3<T> {
    #[inline]
    fn from(a: [T; 3]) -> Self {
        Self::new(a[0], a[1], a[2])
    }
}

impl<T: Real> From<Vector3<T>> for [T; 3] {
    #[inline]
    fn from(v: Vector3<T>) -> Self {
        v.to_array()
    }
}

impl<T: Real> Index<usize> for Vector3<T> {
    type Output = T;
    /// Component `i` (0, 1 or 2).
    ///
    /// # Panics
    /// If `i > 2`, like an array index.
    #[inline]
    fn index(&self, i: usize) -> &T {
        match i {
            0 => &self.x,
            1 => &self.y,
            2 => &self.z,
            _ => panic!("Vector3 index {i} out of range 0..3"),
        }
    }
}

/// The element-wise arithmetic of a fixed-size vector type, written once for both.
macro_rules! impl_vector_ops {
    ($V:ident, $($c:ident),+) => {
        impl<T: Real> Add for $V<T> {
            type Output = Self;
            #[inline]
            fn add(self, o: Self) -> Self {
                Self { $($c: self.$c + o.$c),+ }
            }
        }
        impl<T: Real> AddAssign for $V<T> {
            #[inline]
            fn add_assign(&mut self, o: Self) {
                *self = *self + o;
            }
        }
        impl<T: Real> Sub for $V<T> {
            type Output = Self;
            #[inline]
            fn sub(self, o: Self) -> Self {
                Self { $($c: self.$c - o.$c),+ }
            }
        }
        impl<T: Real> SubAssign for $V<T> {
            #[inline]
            fn sub_assign(&mut self, o: Self) {
                *self = *self - o;
            }
        }
        impl<T: Real> Neg for $V<T> {
            type Output = Self;
            #[inline]
            fn neg(self) -> Self {
                Self { $($c: -self.$c),+ }
            }
        }
        impl<T: Real> Mul<T> for $V<T> {
            type Output = Self;
            #[inline]
            fn mul(self, s: T) -> Self {
                Self { $($c: self.$c * s),+ }
            }
        }
        impl<T: Real> Div<T> for $V<T> {
            type Output = Self;
            #[inline]
            fn div(self, s: T) -> Self {
                Self { $($c: self.$c / s),+ }
            }
        }
    };
}

impl_vector_ops!(Vector3, x, y, z);
impl_vector_ops!(Vector2, x, y);

/// A 2-vector of scalars: a point or a direction in the plane.
///
/// ```
/// use posekit::Vector2;
/// let a = Vector2::new(3.0, 4.0);
/// assert_eq!(a.norm(), 5.0);
/// assert_eq!(a.perp_dot(Vector2::new(1.0, 0.0)), -4.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Vector2<T = f64> {
    /// First component.
    pub x: T,
    /// Second component.
    pub y: T,
}

impl<T: Real> Vector2<T> {
    /// The zero vector.
    pub const ZERO: Self = Self {
        x: T::ZERO,
        y: T::ZERO,
    };

    /// A vector from its components.
    #[inline]
    #[must_use]
    pub const fn new(x: T, y: T) -> Self {
        Self { x, y }
    }

    /// The components as an array `[x, y]`.
    #[inline]
    #[must_use]
    pub const fn to_array(self) -> [T; 2] {
        [self.x, self.y]
    }

    /// Dot product.
    #[inline]
    #[must_use]
    pub fn dot(self, o: Self) -> T {
        self.x * o.x + self.y * o.y
    }

    /// The 2D cross product `self.x · o.y − self.y · o.x`.
    #[inline]
    #[must_use]
    pub fn perp_dot(self, o: Self) -> T {
        self.x * o.y - self.y * o.x
    }

    /// Euclidean norm (plain; the 2D uses are of moderate magnitude).
    #[inline]
    #[must_use]
    pub fn norm(self) -> T {
        self.dot(self).sqrt()
    }

    /// True if every component is finite.
    #[inline]
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

impl<T: Real> From<[T; 2]> for Vector2<T> {
    #[inline]
    fn from(a: [T; 2]) -> Self {
        Self::new(a[0], a[1])
    }
}
