//! The KITTI odometry metric, as the KITTI devkit defines it (`evaluate_odometry.cpp` of
//! the odometry benchmark's development kit, Geiger et al., CVPR 2012):
//!
//! 1. the reference's path length at each pose, `dist[i]` (the sum of the distances
//!    between consecutive positions);
//! 2. from every `step`-th pose i (10: once a second at KITTI's 10 Hz) and for each length
//!    L of 100, 200, …, 800 m, the sub-trajectory ends at the first pose j with
//!    `dist[j] > dist[i] + L` (none: skipped);
//! 3. its error E = (P_i⁻¹ P_j)⁻¹ (Q_i⁻¹ Q_j) with the inverse of the 4×4 matrix (the
//!    devkit's `Matrix::inv`), the translational error ‖t_E‖ / L and the rotational error
//!    acos(clamp((tr R_E − 1)/2, −1, 1)) / L;
//! 4. the result: the mean of each over all sub-trajectories, reported as translational
//!    error in % and rotational error in deg/m (the leaderboard's units), and the means
//!    per length.
//!
//! The devkit computes the path lengths and errors in single precision; posekit uses
//! double precision throughout (the same definition, without float rounding).

use crate::pose::{MatrixPose, PoseOps};
use crate::{Error, Result};

/// The KITTI devkit's sub-trajectory lengths, in metres.
pub const KITTI_LENGTHS: [f64; 8] = [100.0, 200.0, 300.0, 400.0, 500.0, 600.0, 700.0, 800.0];

/// Options of [`kitti_odometry`].
#[derive(Clone, Debug, PartialEq)]
pub struct KittiOptions {
    /// The sub-trajectory lengths, in the files' length unit (KITTI: metres).
    pub lengths: Vec<f64>,
    /// Sub-trajectories start at every `step`-th pose (KITTI: 10).
    pub step: usize,
}

impl Default for KittiOptions {
    fn default() -> Self {
        Self {
            lengths: KITTI_LENGTHS.to_vec(),
            step: 10,
        }
    }
}

/// One sub-trajectory's errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Its first pose.
    pub first: usize,
    /// Its last pose.
    pub last: usize,
    /// Its nominal length L.
    pub length: f64,
    /// ‖t_E‖ / L (a fraction; ×100 for %).
    pub translation_error: f64,
    /// The rotation angle of E divided by L, in rad per length unit.
    pub rotation_error: f64,
}

/// The errors of one sub-trajectory length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LengthErrors {
    /// The length L.
    pub length: f64,
    /// The sub-trajectories of that length.
    pub count: usize,
    /// Their mean translational error, in %.
    pub translation_percent: f64,
    /// Their mean rotational error, in deg per length unit.
    pub rotation_deg_per_m: f64,
}

/// The result of [`kitti_odometry`].
#[derive(Clone, Debug, PartialEq)]
pub struct KittiResult {
    /// The mean translational error over all sub-trajectories, in % (the leaderboard's
    /// "Translation").
    pub translation_percent: f64,
    /// The mean rotational error, in deg per length unit (the leaderboard's "Rotation").
    pub rotation_deg_per_m: f64,
    /// Per length, for the lengths that had sub-trajectories.
    pub per_length: Vec<LengthErrors>,
    /// Every sub-trajectory, in the devkit's order (by first pose, then length).
    pub segments: Vec<Segment>,
}

/// The KITTI odometry metric of `est` against `reference` (matched poses, in order).
///
/// # Errors
/// [`Error::Invalid`] for trajectories of different lengths, a step of 0, a length that
/// is not positive, a singular pose matrix, or when no sub-trajectory is long enough.
///
/// ```
/// use posekit::{Pose3, Vector3};
/// use posekit_traj::kitti::{kitti_odometry, KittiOptions};
/// // 300 m straight along x, a pose every metre; the estimate is 1 % too long.
/// let gt: Vec<Pose3> = (0..301).map(|i| Pose3::from_translation(Vector3::new(i as f64, 0.0, 0.0))).collect();
/// let est: Vec<Pose3> = gt.iter().map(|p| Pose3::from_translation(p.translation() * 1.01)).collect();
/// let r = kitti_odometry(&gt, &est, &KittiOptions::default())?;
/// // The first 100 m segment ends at the first pose past 100 m: pose 101, 1.01 m off.
/// assert_eq!((r.segments[0].last, r.segments[0].length), (101, 100.0));
/// assert!((r.segments[0].translation_error - 1.01 / 100.0).abs() < 1e-15);
/// assert_eq!(r.rotation_deg_per_m, 0.0);
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn kitti_odometry<P: PoseOps>(
    reference: &[P],
    est: &[P],
    options: &KittiOptions,
) -> Result<KittiResult> {
    if reference.len() != est.len() {
        return Err(Error::Invalid(format!(
            "the KITTI metric needs matched poses: {} reference and {} estimated",
            reference.len(),
            est.len()
        )));
    }
    if options.step == 0 {
        return Err(Error::Invalid(
            "the KITTI metric's step must be at least 1".to_owned(),
        ));
    }
    if let Some(l) = options
        .lengths
        .iter()
        .find(|l| !(l.is_finite() && **l > 0.0))
    {
        return Err(Error::Invalid(format!(
            "the KITTI metric's lengths must be positive, found {l}"
        )));
    }
    let gt: Vec<MatrixPose> = reference.iter().map(to_matrix).collect();
    let es: Vec<MatrixPose> = est.iter().map(to_matrix).collect();
    let inverse = |p: &MatrixPose, which: &str, i: usize| {
        p.general_inverse()
            .ok_or_else(|| Error::Invalid(format!("the {which} pose {i} is singular")))
    };
    // trajectoryDistances
    let mut dist = Vec::with_capacity(gt.len());
    if !gt.is_empty() {
        dist.push(0.0);
    }
    for w in gt.windows(2) {
        let d = w[0].translation - w[1].translation;
        let last = dist[dist.len() - 1];
        dist.push(last + (d.x * d.x + d.y * d.y + d.z * d.z).sqrt());
    }
    let mut segments = Vec::new();
    for first in (0..gt.len()).step_by(options.step) {
        for &length in &options.lengths {
            // lastFrameFromSegmentLength
            let Some(last) = (first..dist.len()).find(|&i| dist[i] > dist[first] + length) else {
                continue;
            };
            let delta_gt = inverse(&gt[first], "reference", first)?.compose(&gt[last]);
            let delta_est = inverse(&es[first], "estimated", first)?.compose(&es[last]);
            let error = inverse(&delta_est, "relative estimated", first)?.compose(&delta_gt);
            let r = &error.rotation;
            let d = 0.5 * (r[0][0] + r[1][1] + r[2][2] - 1.0);
            let rotation = d.clamp(-1.0, 1.0).acos();
            let t = error.translation;
            let translation = (t.x * t.x + t.y * t.y + t.z * t.z).sqrt();
            segments.push(Segment {
                first,
                last,
                length,
                translation_error: translation / length,
                rotation_error: rotation / length,
            });
        }
    }
    if segments.is_empty() {
        let total = dist.last().copied().unwrap_or(0.0);
        return Err(Error::Invalid(format!(
            "the KITTI metric found no sub-trajectory: the reference's path is {total} long, \
             shorter than the shortest length {}",
            options
                .lengths
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min)
        )));
    }
    let mean = |s: &[&Segment]| {
        let n = s.len() as f64;
        (
            crate::stats::sum(s.iter().map(|x| x.translation_error)) / n * 100.0,
            (crate::stats::sum(s.iter().map(|x| x.rotation_error)) / n).to_degrees(),
        )
    };
    let all: Vec<&Segment> = segments.iter().collect();
    let (translation_percent, rotation_deg_per_m) = mean(&all);
    let per_length = options
        .lengths
        .iter()
        .filter_map(|&length| {
            let of: Vec<&Segment> = segments.iter().filter(|s| s.length == length).collect();
            (!of.is_empty()).then(|| {
                let (t, r) = mean(&of);
                LengthErrors {
                    length,
                    count: of.len(),
                    translation_percent: t,
                    rotation_deg_per_m: r,
                }
            })
        })
        .collect();
    Ok(KittiResult {
        translation_percent,
        rotation_deg_per_m,
        per_length,
        segments,
    })
}

fn to_matrix<P: PoseOps>(p: &P) -> MatrixPose {
    MatrixPose::new(p.rotation_rows(), p.translation())
}

#[cfg(test)]
mod tests {
    use super::*;
    use posekit::{Pose3, Quat, Vector3};

    #[test]
    fn segments_end_past_the_length() {
        // Unit steps along x: from pose 0 a 100 m segment ends at pose 101 (dist > 100).
        let gt: Vec<Pose3> = (0..250)
            .map(|i| Pose3::from_translation(Vector3::new(f64::from(i), 0.0, 0.0)))
            .collect();
        let r = kitti_odometry(&gt, &gt, &KittiOptions::default()).unwrap();
        assert_eq!(r.segments[0].first, 0);
        assert_eq!(r.segments[0].last, 101);
        assert_eq!((r.segments[1].length, r.segments[1].last), (200.0, 201));
        // Starts at 0, 10, ..., 140 reach 100 m (the last at 140 + 101 = 241 < 250);
        // 200 m only from 0, 10, ..., 40.
        assert_eq!(r.per_length[0].count, 15);
        assert_eq!(r.per_length[1].count, 5);
        assert_eq!(r.per_length.len(), 2);
        assert_eq!(r.translation_percent, 0.0);
    }

    #[test]
    fn a_constant_yaw_rate_error_is_recovered() {
        // The estimate turns by an extra 1e-4 rad per pose while driving straight: the
        // rotational error of a segment is that angle times its pose count over L.
        let gt: Vec<Pose3> = (0..400)
            .map(|i| Pose3::from_translation(Vector3::new(f64::from(i), 0.0, 0.0)))
            .collect();
        let mut est = vec![Pose3::IDENTITY];
        let step = Pose3::from_parts(
            Quat::from_rotvec(Vector3::new(0.0, 0.0, 1e-4)).unwrap(),
            Vector3::new(1.0, 0.0, 0.0),
        );
        for _ in 1..400 {
            let last = est[est.len() - 1];
            est.push(last.compose(step));
        }
        let o = KittiOptions {
            lengths: vec![100.0],
            step: 50,
        };
        let r = kitti_odometry(&gt, &est, &o).unwrap();
        for s in &r.segments {
            let angle = 1e-4 * (s.last - s.first) as f64;
            assert!((s.rotation_error - angle / 100.0).abs() < 1e-12, "{s:?}");
        }
        assert!(kitti_odometry(&gt[..50], &est[..50], &o).is_err());
        assert!(kitti_odometry(&gt, &est[..10], &o).is_err());
    }
}
