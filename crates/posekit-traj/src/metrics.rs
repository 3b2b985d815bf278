//! The absolute and relative pose errors of evo 1.38 (`evo/core/metrics.py`,
//! `evo/core/filters.py`), on matched poses.
//!
//! - **APE**: E = P⁻¹·Q for the estimate P and the reference Q at each match
//!   (`trans` and `point-distance`: ‖t_P − t_Q‖).
//! - **RPE**: E = (Qᵢ⁻¹Qⱼ)⁻¹(Pᵢ⁻¹Pⱼ) over pairs (i, j) chosen by [`rpe_pairs`];
//!   `point-distance`: |‖t_Qj − t_Qi‖ − ‖t_Pj − t_Pi‖|, and its ratio to ‖t_Qj − t_Qi‖ in %.

use crate::pose::PoseOps;
use crate::{Error, PoseRelation, Result};
use posekit::Quat;
use std::fmt;
use std::str::FromStr;

/// The APE of each matched pair.
///
/// # Errors
/// [`Error::Invalid`] for [`PoseRelation::PointDistanceErrorRatio`] (an RPE relation).
///
/// ```
/// use posekit::{Pose3, Quat, Vector3};
/// use posekit_traj::{metrics::ape_errors, PoseRelation};
/// let q = Pose3::from_translation(Vector3::new(3.0, 4.0, 0.0));
/// assert_eq!(ape_errors(&[q], &[Pose3::IDENTITY], PoseRelation::Trans)?, [5.0]);
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn ape_errors<P: PoseOps>(
    reference: &[P],
    est: &[P],
    relation: PoseRelation,
) -> Result<Vec<f64>> {
    match relation {
        PoseRelation::PointDistanceErrorRatio => Err(Error::Invalid(
            "the point-distance-error-ratio relation is defined for RPE only (evo: \
             unsupported pose_relation for APE)"
                .to_owned(),
        )),
        PoseRelation::Trans | PoseRelation::PointDistance => Ok(reference
            .iter()
            .zip(est)
            .map(|(q, p)| (p.translation() - q.translation()).norm())
            .collect()),
        _ => Ok(reference
            .iter()
            .zip(est)
            .map(|(q, p)| relation.of(&p.between(q)))
            .collect()),
    }
}

/// The unit of an RPE delta.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum DeltaUnit {
    /// Poses (an integer delta).
    #[default]
    Frames,
    /// Path length, in the files' length unit.
    Meters,
    /// Rotation angle in degrees.
    Degrees,
    /// Rotation angle in radians.
    Radians,
}

impl DeltaUnit {
    /// `frames`, `m`, `deg` or `rad` (evo's unit names).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Frames => "frames",
            Self::Meters => "m",
            Self::Degrees => "deg",
            Self::Radians => "rad",
        }
    }
}

impl fmt::Display for DeltaUnit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for DeltaUnit {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "frames" | "f" => Ok(Self::Frames),
            "m" | "meters" => Ok(Self::Meters),
            "deg" | "d" | "degrees" => Ok(Self::Degrees),
            "rad" | "r" | "radians" => Ok(Self::Radians),
            _ => Err(format!(
                "unknown delta unit '{s}' (expected frames, m, deg or rad)"
            )),
        }
    }
}

/// How RPE pairs are chosen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RpeOptions {
    /// The distance between a pair's poses, in `unit`.
    pub delta: f64,
    /// The unit of `delta`.
    pub unit: DeltaUnit,
    /// The tolerance of a delta in metres or angles, relative to it (evo's
    /// `rel_delta_tol`, 0.1): with `all_pairs`, pairs off by more are dropped.
    pub delta_tol: f64,
    /// Every pair (i, j) whose distance is delta, not only consecutive ones.
    pub all_pairs: bool,
    /// Choose the pairs on the reference (the default is the estimate, as evo).
    pub pairs_from_reference: bool,
}

impl Default for RpeOptions {
    fn default() -> Self {
        Self {
            delta: 1.0,
            unit: DeltaUnit::Frames,
            delta_tol: 0.1,
            all_pairs: false,
            pairs_from_reference: false,
        }
    }
}

/// evo's `id_pairs_from_delta`: the index pairs (i, j) of `poses` that are `delta` apart.
///
/// - frames: (0, Δ), (Δ, 2Δ), … or every (i, i + Δ);
/// - metres: consecutive — j where the path length walked since i first reaches Δ;
///   all pairs — for each i the j > i whose path length from i is nearest Δ, kept if
///   within Δ·tol;
/// - angles: consecutive — where the sum of the angles between successive poses first
///   reaches Δ; all pairs — every j > i whose angle to i is within Δ ± Δ·tol.
///
/// # Errors
/// [`Error::Invalid`] for a delta that is negative, not an integer in frames, an angle
/// outside [0, 180°], or that yields no pair.
///
/// ```
/// use posekit::Pose3;
/// use posekit_traj::metrics::{rpe_pairs, RpeOptions};
/// let poses = vec![Pose3::IDENTITY; 7];
/// let o = RpeOptions { delta: 3.0, ..RpeOptions::default() };
/// assert_eq!(rpe_pairs(&poses, &o)?, [(0, 3), (3, 6)]);
/// let o = RpeOptions { delta: 3.0, all_pairs: true, ..RpeOptions::default() };
/// assert_eq!(rpe_pairs(&poses, &o)?, [(0, 3), (1, 4), (2, 5), (3, 6)]);
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn rpe_pairs<P: PoseOps>(poses: &[P], o: &RpeOptions) -> Result<Vec<(usize, usize)>> {
    if !(o.delta.is_finite() && o.delta >= 0.0) {
        return Err(Error::Invalid(format!(
            "delta must be a finite number >= 0, found {}",
            o.delta
        )));
    }
    let n = poses.len();
    let pairs = match o.unit {
        DeltaUnit::Frames => {
            if o.delta.fract() != 0.0 || o.delta < 1.0 {
                return Err(Error::Invalid(format!(
                    "delta must be a positive integer for delta unit frames, found {}",
                    o.delta
                )));
            }
            // A delta beyond any count simply yields no pair.
            let delta = if o.delta >= n as f64 {
                n.max(1)
            } else {
                o.delta as usize
            };
            if o.all_pairs {
                (0..n)
                    .filter_map(|i| (i + delta < n).then_some((i, i + delta)))
                    .collect()
            } else {
                let ids: Vec<usize> = (0..n).step_by(delta).collect();
                ids.windows(2).map(|w| (w[0], w[1])).collect()
            }
        }
        DeltaUnit::Meters => pairs_by_path(poses, o.delta, o.delta * o.delta_tol, o.all_pairs),
        DeltaUnit::Degrees | DeltaUnit::Radians => {
            let degrees = o.unit == DeltaUnit::Degrees;
            let bound = if degrees { 180.0 } else { std::f64::consts::PI };
            if o.delta > bound {
                return Err(Error::Invalid(format!(
                    "delta angle must be within [0, {bound}] ({}), found {}",
                    o.unit, o.delta
                )));
            }
            let (delta, tol) = if degrees {
                (o.delta.to_radians(), (o.delta * o.delta_tol).to_radians())
            } else {
                (o.delta, o.delta * o.delta_tol)
            };
            pairs_by_angle(poses, delta, tol, o.all_pairs)
        }
    };
    if pairs.is_empty() {
        return Err(Error::Invalid(format!(
            "delta = {} ({}) produced no pairs among {n} matched poses - try a lower --delta \
             or a less strict --delta-tol",
            crate::evaluate::python_float(o.delta, o.unit == DeltaUnit::Frames),
            o.unit
        )));
    }
    Ok(pairs)
}

/// The accumulated path length at each pose (numpy `concatenate([0], cumsum(norms))`).
#[must_use]
pub fn accumulated_distances<P: PoseOps>(poses: &[P]) -> Vec<f64> {
    let mut out = Vec::with_capacity(poses.len());
    let mut acc = 0.0;
    out.push(0.0);
    for w in poses.windows(2) {
        acc += (w[0].translation() - w[1].translation()).norm();
        out.push(acc);
    }
    out.truncate(poses.len());
    out
}

/// evo's `filter_pairs_by_path`.
fn pairs_by_path<P: PoseOps>(
    poses: &[P],
    delta: f64,
    tol: f64,
    all_pairs: bool,
) -> Vec<(usize, usize)> {
    let n = poses.len();
    if n == 0 {
        return Vec::new();
    }
    if all_pairs {
        let d = accumulated_distances(poses);
        let mut pairs = Vec::new();
        for i in 0..n - 1 {
            // argmin over j > i of |(d[j] − d[i]) − delta|, the first of equal ones. The
            // differences never decrease with j, so the nearest is found by bisection.
            let rest = &d[i + 1..];
            let from_here = |j: usize| rest[j] - d[i];
            let k = rest.partition_point(|&v| v - d[i] < delta);
            let mut best = k.min(rest.len() - 1);
            if k > 0
                && (k == rest.len()
                    || (from_here(k - 1) - delta).abs() <= (from_here(k) - delta).abs())
            {
                best = k - 1;
            }
            // The first index with the same difference (a pose that did not move).
            let value = from_here(best);
            best = rest.partition_point(|&v| v - d[i] < value);
            if (from_here(best) - delta).abs() > tol {
                continue;
            }
            pairs.push((i, best + i + 1));
        }
        pairs
    } else {
        let mut ids = vec![0];
        let mut current = 0.0;
        for i in 1..n {
            current += (poses[i].translation() - poses[i - 1].translation()).norm();
            if current >= delta {
                ids.push(i);
                current = 0.0;
            }
        }
        ids.windows(2).map(|w| (w[0], w[1])).collect()
    }
}

/// evo's `filter_pairs_by_angle` (angles in radians).
fn pairs_by_angle<P: PoseOps>(
    poses: &[P],
    delta: f64,
    tol: f64,
    all_pairs: bool,
) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    if all_pairs {
        // evo composes SciPy rotations of each pose (each matrix's nearest rotation).
        let q: Vec<Quat> = poses
            .iter()
            .map(|p| Quat::nearest_to_matrix(p.rotation_rows()).unwrap_or(Quat::IDENTITY))
            .collect();
        let (lo, hi) = (delta - tol, delta + tol);
        for i in 0..q.len().saturating_sub(1) {
            let inv = q[i].inverse();
            for (j, qj) in q.iter().enumerate().skip(i + 1) {
                let a = (inv * *qj).angle();
                if lo <= a && a <= hi {
                    pairs.push((i, j));
                }
            }
        }
    } else {
        let mut acc = 0.0;
        let mut start = 0;
        for (i, w) in poses.windows(2).enumerate() {
            let rel = w[0].between(&w[1]);
            acc += rel.rotation_angle();
            if acc >= delta {
                pairs.push((start, i + 1));
                acc = 0.0;
                start = i + 1;
            }
        }
    }
    pairs
}

/// The RPE of each pair; for [`PoseRelation::PointDistanceErrorRatio`] the pairs whose
/// reference distance is zero are left out (the returned pairs say which remain).
#[must_use]
pub fn rpe_errors<P: PoseOps>(
    reference: &[P],
    est: &[P],
    pairs: &[(usize, usize)],
    relation: PoseRelation,
) -> (Vec<f64>, Vec<(usize, usize)>) {
    match relation {
        PoseRelation::PointDistance | PoseRelation::PointDistanceErrorRatio => {
            let ratio = relation == PoseRelation::PointDistanceErrorRatio;
            let mut errors = Vec::with_capacity(pairs.len());
            let mut kept = Vec::with_capacity(pairs.len());
            for &(i, j) in pairs {
                let dr = (reference[i].translation() - reference[j].translation()).norm();
                let de = (est[i].translation() - est[j].translation()).norm();
                let e = (dr - de).abs();
                if !ratio {
                    errors.push(e);
                } else if dr != 0.0 {
                    errors.push(e / dr * 100.0);
                } else {
                    continue;
                }
                kept.push((i, j));
            }
            (errors, kept)
        }
        _ => (
            pairs
                .iter()
                .map(|&(i, j)| {
                    let q_rel = reference[i].between(&reference[j]);
                    let p_rel = est[i].between(&est[j]);
                    relation.of(&q_rel.between(&p_rel))
                })
                .collect(),
            pairs.to_vec(),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use posekit::{Pose3, Vector3};

    fn pose(rv: [f64; 3], t: [f64; 3]) -> Pose3 {
        Pose3::from_parts(
            Quat::from_rotvec(Vector3::from(rv)).unwrap(),
            Vector3::from(t),
        )
    }

    #[test]
    fn relations_of_a_known_error() {
        let e = pose([0.0, 0.0, 0.5], [3.0, 4.0, 0.0]);
        assert!((PoseRelation::Trans.of(&e) - 5.0).abs() < 1e-15);
        assert!((PoseRelation::RotRad.of(&e) - 0.5).abs() < 1e-15);
        assert!((PoseRelation::RotDeg.of(&e) - 0.5f64.to_degrees()).abs() < 1e-13);
        // ‖R − I‖_F for a rotation by θ about z: √(2(1−cos θ)² + 2 sin² θ) = √(4 − 4 cos θ).
        let rp = (4.0 - 4.0 * 0.5f64.cos()).sqrt();
        assert!((PoseRelation::RotPart.of(&e) - rp).abs() < 1e-15);
        assert!((PoseRelation::Full.of(&e) - (rp * rp + 25.0).sqrt()).abs() < 1e-14);
    }

    #[test]
    fn a_constant_offset_has_no_relative_error() {
        let gt: Vec<Pose3> = (0..12)
            .map(|i| {
                let a = f64::from(i) * 0.5;
                pose([0.0, 0.1 * a, a], [a.cos() * 3.0, a.sin() * 2.0, 0.3 * a])
            })
            .collect();
        let t = pose([0.1, 0.2, 0.3], [1.0, 2.0, 3.0]);
        let est: Vec<Pose3> = gt.iter().map(|p| t.compose(*p)).collect();
        let o = RpeOptions {
            delta: 2.0,
            all_pairs: true,
            ..RpeOptions::default()
        };
        let pairs = rpe_pairs(&est, &o).unwrap();
        let (e, _) = rpe_errors(&gt, &est, &pairs, PoseRelation::Full);
        assert!(e.iter().all(|&x| x < 1e-12));
    }

    #[test]
    fn pairs_by_path_and_angle() {
        // Positions 0, 1, 1, 3, 4, 6 on x; rotations 0, 10, 20, ... degrees about z.
        let xs = [0.0, 1.0, 1.0, 3.0, 4.0, 6.0];
        let poses: Vec<Pose3> = xs
            .iter()
            .enumerate()
            .map(|(i, &x)| pose([0.0, 0.0, (10.0 * i as f64).to_radians()], [x, 0.0, 0.0]))
            .collect();
        let path = |delta: f64, all: bool| {
            let o = RpeOptions {
                delta,
                unit: DeltaUnit::Meters,
                all_pairs: all,
                ..RpeOptions::default()
            };
            rpe_pairs(&poses, &o)
        };
        // Consecutive: the path since the last pair's end first reaches 2 at x = 3, 6.
        assert_eq!(path(2.0, false).unwrap(), [(0, 3), (3, 5)]);
        // All pairs: from each i the nearest path length to 2 within 0.2; from 0 the
        // candidates 1 (twice), 3, 4, 6 are all 1 off; the repeated position makes
        // i = 1 and i = 2 both reach x = 3; from x = 3 both 4 and 6 are 1 off.
        assert_eq!(path(2.0, true).unwrap(), [(1, 3), (2, 3), (4, 5)]);
        let angle = |delta: f64, unit: DeltaUnit, all: bool| {
            let o = RpeOptions {
                delta,
                unit,
                all_pairs: all,
                ..RpeOptions::default()
            };
            rpe_pairs(&poses, &o)
        };
        // Consecutive: 10° steps, pairs every 20° (the sum of rounded angles may fall
        // just short of 20°, so 20 − 1e-9 is asked).
        assert_eq!(
            angle(20.0 - 1e-9, DeltaUnit::Degrees, false).unwrap(),
            [(0, 2), (2, 4)]
        );
        assert_eq!(
            angle(30.0, DeltaUnit::Degrees, true).unwrap(),
            [(0, 3), (1, 4), (2, 5)]
        );
        assert_eq!(
            angle(30f64.to_radians(), DeltaUnit::Radians, true).unwrap(),
            [(0, 3), (1, 4), (2, 5)]
        );
        assert!(angle(181.0, DeltaUnit::Degrees, false).is_err());
        assert!(angle(1.5, DeltaUnit::Frames, false).is_err());
        let err = angle(100.0, DeltaUnit::Frames, false)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("produced no pairs among 6 matched poses"),
            "{err}"
        );
    }

    #[test]
    fn point_distance_relations() {
        let gt = [
            pose([0.0; 3], [0.0; 3]),
            pose([0.0; 3], [3.0, 4.0, 0.0]),
            pose([0.0; 3], [3.0, 4.0, 0.0]),
        ];
        let est = [
            pose([0.0; 3], [1.0, 1.0, 1.0]),
            pose([0.5, 0.0, 0.0], [1.0, 7.0, 1.0]),
            pose([0.0; 3], [1.0, 7.0, 2.0]),
        ];
        let (e, kept) = rpe_errors(&gt, &est, &[(0, 1), (1, 2)], PoseRelation::PointDistance);
        assert_eq!(e, [1.0, 1.0]);
        assert_eq!(kept.len(), 2);
        // The second pair has a reference distance of 0: left out of the ratio.
        let (e, kept) = rpe_errors(
            &gt,
            &est,
            &[(0, 1), (1, 2)],
            PoseRelation::PointDistanceErrorRatio,
        );
        assert_eq!(e, [20.0]);
        assert_eq!(kept, [(0, 1)]);
        assert!(ape_errors(&gt, &est, PoseRelation::PointDistanceErrorRatio).is_err());
        assert_eq!(
            ape_errors(&gt, &est, PoseRelation::PointDistance).unwrap(),
            ape_errors(&gt, &est, PoseRelation::Trans).unwrap()
        );
    }
}
