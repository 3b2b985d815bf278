//! Thinning and flattening trajectories as evo does (`PosePath3D.downsample`,
//! `motion_filter`, `project`).

use crate::metrics::accumulated_distances;
use crate::pose::PoseOps;
use crate::{Error, Result};
use posekit::{Mat3, Quat, Vector3};
use std::fmt;
use std::str::FromStr;

/// The indices of `n` poses kept by downsampling to `count`: evenly spaced,
/// `numpy.linspace(0, n − 1, count, dtype=int)`; all of them if `n ≤ count`.
///
/// # Errors
/// [`Error::Invalid`] for `count = 0`.
///
/// ```
/// use posekit_traj::filter::downsample_indices;
/// assert_eq!(downsample_indices(10, 4)?, [0, 3, 6, 9]);
/// assert_eq!(downsample_indices(3, 5)?, [0, 1, 2]);
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn downsample_indices(n: usize, count: usize) -> Result<Vec<usize>> {
    if count == 0 {
        return Err(Error::Invalid(
            "cannot downsample to fewer than one pose".to_owned(),
        ));
    }
    if n <= count {
        return Ok((0..n).collect());
    }
    if count == 1 {
        return Ok(vec![0]);
    }
    let step = (n - 1) as f64 / (count - 1) as f64;
    let mut ids: Vec<usize> = (0..count).map(|i| (i as f64 * step) as usize).collect();
    ids[count - 1] = n - 1;
    Ok(ids)
}

/// The indices kept by evo's `filter_by_motion`: the first pose, then each pose whose
/// path length since the last kept one is at least `distance`, or whose rotation angle
/// from it is at least `angle` (radians).
///
/// # Errors
/// [`Error::Invalid`] for fewer than two poses or a negative (or non-finite) threshold.
pub fn motion_filter_indices<P: PoseOps>(
    poses: &[P],
    distance: f64,
    angle: f64,
) -> Result<Vec<usize>> {
    if poses.len() < 2 {
        return Err(Error::Invalid(
            "the motion filter needs at least two poses".to_owned(),
        ));
    }
    if !(distance.is_finite() && distance >= 0.0 && angle.is_finite() && angle >= 0.0) {
        return Err(Error::Invalid(format!(
            "the motion filter's thresholds must be >= 0, found {distance} and {angle}"
        )));
    }
    let d = accumulated_distances(poses);
    let mut kept = vec![0];
    let (mut last_angle_id, mut last_distance) = (0, 0.0);
    for i in 1..poses.len() {
        if d[i] - last_distance >= distance
            || poses[last_angle_id].rotation_between_angle(&poses[i]) >= angle
        {
            kept.push(i);
            last_angle_id = i;
            last_distance = d[i];
        }
    }
    Ok(kept)
}

/// A coordinate plane to project onto.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Plane {
    /// z = 0.
    Xy,
    /// y = 0.
    Xz,
    /// x = 0.
    Yz,
}

impl Plane {
    /// `xy`, `xz` or `yz`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Xy => "xy",
            Self::Xz => "xz",
            Self::Yz => "yz",
        }
    }

    /// The axis normal to the plane (0 = x, 1 = y, 2 = z).
    #[must_use]
    pub const fn normal_axis(self) -> usize {
        match self {
            Self::Xy => 2,
            Self::Xz => 1,
            Self::Yz => 0,
        }
    }
}

impl fmt::Display for Plane {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Plane {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "xy" => Ok(Self::Xy),
            "xz" => Ok(Self::Xz),
            "yz" => Ok(Self::Yz),
            _ => Err(format!("unknown plane '{s}' (expected xy, xz or yz)")),
        }
    }
}

/// The static-frame x-y-z Euler angles of a matrix (`transformations.euler_from_matrix`
/// with axes `sxyz`, which evo's projection uses): R = R_z(a_z) R_y(a_y) R_x(a_x).
#[must_use]
pub fn euler_sxyz(m: &Mat3<f64>) -> [f64; 3] {
    const EPS: f64 = f64::EPSILON * 4.0;
    let cy = (m[0][0] * m[0][0] + m[1][0] * m[1][0]).sqrt();
    if cy > EPS {
        [
            m[2][1].atan2(m[2][2]),
            (-m[2][0]).atan2(cy),
            m[1][0].atan2(m[0][0]),
        ]
    } else {
        [(-m[1][2]).atan2(m[1][1]), (-m[2][0]).atan2(cy), 0.0]
    }
}

/// A pose projected onto `plane` as evo's `project`: the coordinate along the normal set
/// to 0, the rotation replaced by the rotation about the normal by that axis' `sxyz`
/// Euler angle.
#[must_use]
pub fn project<P: PoseOps>(pose: &P, plane: Plane) -> P {
    let axis = plane.normal_axis();
    let mut t = pose.translation().to_array();
    t[axis] = 0.0;
    let angle = euler_sxyz(&pose.rotation_rows())[axis];
    let mut rv = [0.0; 3];
    rv[axis] = angle;
    // A rotation about a unit axis: from_rotvec cannot fail on finite input.
    let q = Quat::from_rotvec(Vector3::from(rv)).unwrap_or(Quat::IDENTITY);
    pose.with_rotation(q, Vector3::from(t))
}

#[cfg(test)]
mod tests {
    use super::*;
    use posekit::{EulerSeq, Pose3};

    #[test]
    fn downsampling_as_numpy_linspace() {
        // linspace(0, 9, 4) = 0, 3, 6, 9; linspace(0, 10, 4) = 0, 3.33, 6.67, 10 → 0, 3, 6, 10.
        assert_eq!(downsample_indices(11, 4).unwrap(), [0, 3, 6, 10]);
        assert_eq!(downsample_indices(5, 1).unwrap(), [0]);
        assert!(downsample_indices(5, 0).is_err());
    }

    #[test]
    fn motion_filter_keeps_moves_and_turns() {
        // x: 0, 0.1, 0.2, 1.5, 1.6; a 30° turn at the third pose.
        let poses: Vec<Pose3> = [
            (0.0, 0.0),
            (0.1, 0.0),
            (0.2, 30.0),
            (1.5, 30.0),
            (1.6, 30.0),
        ]
        .iter()
        .map(|&(x, deg): &(f64, f64)| {
            Pose3::from_parts(
                Quat::from_rotvec(Vector3::new(0.0, 0.0, deg.to_radians())).unwrap(),
                Vector3::new(x, 0.0, 0.0),
            )
        })
        .collect();
        let kept = motion_filter_indices(&poses, 1.0, 20f64.to_radians()).unwrap();
        assert_eq!(kept, [0, 2, 3]);
        assert!(motion_filter_indices(&poses[..1], 1.0, 0.1).is_err());
    }

    #[test]
    fn euler_sxyz_is_the_notes_roll_pitch_yaw() {
        // R = Rz(γ) Ry(β) Rx(α) is extrinsic "xyz" (the note's roll-pitch-yaw).
        let q = Quat::from_euler(EulerSeq::new("xyz").unwrap(), [0.3, -0.4, 2.0]).unwrap();
        let a = euler_sxyz(&q.to_matrix());
        for (got, want) in a.iter().zip([0.3, -0.4, 2.0]) {
            assert!((got - want).abs() < 1e-15, "{a:?}");
        }
        let p = Pose3::from_parts(q, Vector3::new(1.0, 2.0, 3.0));
        let flat = project(&p, Plane::Xy);
        assert_eq!(flat.translation(), Vector3::new(1.0, 2.0, 0.0));
        assert!((flat.rotation().angle() - 2.0).abs() < 1e-15);
        assert!((flat.rotation().vector().normalized().unwrap().z - 1.0).abs() < 1e-15);
    }
}
