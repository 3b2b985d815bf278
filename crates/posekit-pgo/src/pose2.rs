//! `Pose2`: a rigid-body transform in the plane, SE(2), as g2o writes it: `(x, y, θ)`.
//!
//! The core's [`posekit::Pose2`] stores the rotation as a unit complex number, which cannot
//! give back the θ a file holds (θ + 2π, or θ's last bit through cos/sin and atan2). This
//! type holds exactly the three numbers of a `VERTEX_SE2` / `EDGE_SE2` line, so that reading
//! and writing a file is lossless (θ is kept as written, not wrapped); convert with
//! [`Pose2::to_core`] and `Pose2::from(core_pose)` for everything else SE(2) (Lie
//! operations, frames, interpolation).

use core::f64::consts::{PI, TAU};

/// A planar rigid-body transform `p_in_a = R(θ) p_in_b + (x, y)`, named `a_from_b` in code.
///
/// θ is stored as given; [`Pose2::compose`] and [`Pose2::inverse`] return θ in (−π, π].
///
/// ```
/// use posekit_pgo::Pose2;
/// let world_from_robot = Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2);
/// let robot_from_cam = Pose2::new(2.0, 0.0, 0.0);
/// let world_from_cam = world_from_robot.compose(&robot_from_cam);
/// assert!((world_from_cam.x - 1.0).abs() < 1e-15 && (world_from_cam.y - 2.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose2 {
    /// Translation along x.
    pub x: f64,
    /// Translation along y.
    pub y: f64,
    /// Rotation angle in radians (counter-clockwise).
    pub theta: f64,
}

impl Pose2 {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        x: 0.0,
        y: 0.0,
        theta: 0.0,
    };

    /// The transform `(x, y, θ)`.
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// assert_eq!(Pose2::new(1.0, 2.0, 0.5).theta, 0.5);
    /// ```
    #[inline]
    #[must_use]
    pub const fn new(x: f64, y: f64, theta: f64) -> Self {
        Self { x, y, theta }
    }

    /// The composition `a_from_c = a_from_b ∘ b_from_c`, with θ wrapped into (−π, π].
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// let a = Pose2::new(0.0, 0.0, 3.0);
    /// assert!((a.compose(&a).theta - (6.0 - std::f64::consts::TAU)).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn compose(&self, rhs: &Self) -> Self {
        let (s, c) = self.theta.sin_cos();
        Self {
            x: self.x + c * rhs.x - s * rhs.y,
            y: self.y + s * rhs.x + c * rhs.y,
            theta: wrap_angle(self.theta + rhs.theta),
        }
    }

    /// The inverse `b_from_a = (Rᵀ, −Rᵀ t)`, with θ wrapped into (−π, π].
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// let t = Pose2::new(1.0, 2.0, 0.3);
    /// let i = t.compose(&t.inverse());
    /// assert!(i.x.abs() < 1e-15 && i.y.abs() < 1e-15 && i.theta.abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn inverse(&self) -> Self {
        let (s, c) = self.theta.sin_cos();
        Self {
            x: -(c * self.x + s * self.y),
            y: s * self.x - c * self.y,
            theta: wrap_angle(-self.theta),
        }
    }

    /// Applies the transform to a point `(x, y)` given in the inner frame.
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// let p = Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2).transform_point([1.0, 0.0]);
    /// assert!((p[0] - 1.0).abs() < 1e-15 && (p[1] - 1.0).abs() < 1e-15);
    /// ```
    #[must_use]
    pub fn transform_point(&self, p: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.theta.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1]]
    }

    /// The core crate's pose (rotation from θ; its angle is θ wrapped into (−π, π]).
    ///
    /// # Errors
    /// [`posekit::Error::NonFinite`] if a number is not finite.
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// let p = Pose2::new(1.0, 2.0, 0.5).to_core()?;
    /// let [x, y, theta] = p.to_xy_theta();
    /// assert_eq!((x, y), (1.0, 2.0));
    /// assert!((theta - 0.5).abs() < 1e-16);
    /// assert!(Pose2::new(f64::NAN, 0.0, 0.0).to_core().is_err());
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn to_core(&self) -> Result<posekit::Pose2, posekit::Error> {
        posekit::Pose2::from_xy_theta(self.x, self.y, self.theta)
    }

    /// Whether all three numbers are finite.
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// assert!(!Pose2::new(f64::NAN, 0.0, 0.0).is_finite());
    /// ```
    #[must_use]
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

impl From<posekit::Pose2> for Pose2 {
    /// `(x, y, θ)` of the core crate's pose, θ ∈ (−π, π].
    ///
    /// ```
    /// use posekit_pgo::Pose2;
    /// let core = posekit::Pose2::from_xy_theta(1.0, -2.0, 3.0)?;
    /// let p = Pose2::from(core);
    /// assert_eq!((p.x, p.y), (1.0, -2.0));
    /// assert!((p.theta - 3.0).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    fn from(p: posekit::Pose2) -> Self {
        let [x, y, theta] = p.to_xy_theta();
        Self { x, y, theta }
    }
}

/// θ wrapped into (−π, π] (exactly: `%` on floats is exact; only the constant 2π is rounded).
///
/// ```
/// use posekit_pgo::pose2::wrap_angle;
/// assert_eq!(wrap_angle(-std::f64::consts::PI), std::f64::consts::PI);
/// assert_eq!(wrap_angle(0.25), 0.25);
/// ```
#[must_use]
pub fn wrap_angle(theta: f64) -> f64 {
    if theta > -PI && theta <= PI {
        return theta;
    }
    let r = theta.rem_euclid(TAU); // [0, 2π)
    if r > PI {
        r - TAU
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::Pose2;

    /// Composition, inversion and points agree with the core crate's SE(2).
    #[test]
    fn agrees_with_the_core_pose() {
        let poses = [
            Pose2::new(0.0, 0.0, 0.0),
            Pose2::new(1.5, -2.0, 0.3),
            Pose2::new(-0.2, 4.0, 3.1),
            Pose2::new(7.0, 1e-9, -2.9),
            Pose2::new(0.5, 0.5, 9.0), // θ beyond π: kept here, wrapped by the core
        ];
        let close = |a: Pose2, b: posekit::Pose2| {
            let [x, y, t] = b.to_xy_theta();
            (a.x - x).abs() < 1e-14
                && (a.y - y).abs() < 1e-14
                && (super::wrap_angle(a.theta) - t).abs() < 1e-14
        };
        for a in poses {
            let ca = a.to_core().unwrap();
            assert!(close(a, ca), "{a:?}");
            assert!(close(a.inverse(), ca.inverse()), "{a:?}");
            for b in poses {
                let cb = b.to_core().unwrap();
                assert!(close(a.compose(&b), ca * cb), "{a:?} ∘ {b:?}");
            }
            let p = a.transform_point([0.7, -1.1]);
            let q = ca * posekit::Vector2::new(0.7, -1.1);
            assert!((p[0] - q.x).abs() < 1e-14 && (p[1] - q.y).abs() < 1e-14);
            assert!(close(Pose2::from(ca), ca));
        }
    }
}
