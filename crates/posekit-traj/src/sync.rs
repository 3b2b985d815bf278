//! Association: which pose of the estimate goes with which pose of the reference.
//!
//! - Two stamped trajectories are associated by time as evo's `associate_trajectories`
//!   (evo 1.38, `evo/core/sync.py`): the shorter one (the estimate when both are as long)
//!   is walked in order, each stamp matched to the nearest stamp of the other (plus the
//!   offset on the estimate's side), kept if the difference is ≤ `max_diff`. With
//!   [`SyncMethod::Nearest`] the matched poses are used as they are; with an
//!   interpolating method the longer trajectory is resampled at the matched stamps of
//!   the shorter one (in its own time frame), between its two neighbouring poses, clamped
//!   to its first and last pose.
//! - Two g2o files are matched by vertex id; anything else by index (then both must have
//!   as many poses).

use crate::{Entry, Error, Result, Trajectory};
use posekit::{Pose3, Representation};
use std::borrow::Cow;
use std::fmt;
use std::str::FromStr;

/// How two stamped trajectories are synchronised.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum SyncMethod {
    /// The nearest stamp (evo `nearest_time`, the default).
    #[default]
    Nearest,
    /// evo's `interpolation`: positions linearly, orientations by slerp (the geodesic of
    /// SO(3) × ℝ³).
    Interpolate,
    /// The geodesic of SE(3): the constant-twist screw motion between the two
    /// neighbouring poses, `P₀ · Exp(f · Log(P₀⁻¹ P₁))` ([`Pose3::interpolate`]).
    InterpolateSe3,
}

impl SyncMethod {
    /// The name on the command line and in results.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Nearest => "nearest",
            Self::Interpolate => "interpolate",
            Self::InterpolateSe3 => "interpolate-se3",
        }
    }
}

impl fmt::Display for SyncMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SyncMethod {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        match s {
            "nearest" | "nearest_time" => Ok(Self::Nearest),
            "interpolate" | "interpolation" => Ok(Self::Interpolate),
            "interpolate-se3" => Ok(Self::InterpolateSe3),
            _ => Err(format!(
                "unknown sync method '{s}' (expected nearest, interpolate or interpolate-se3)"
            )),
        }
    }
}

/// Options of [`synchronize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SyncOptions {
    /// The method for stamped trajectories.
    pub method: SyncMethod,
    /// Largest time difference (seconds) of two associated stamps.
    pub max_diff: f64,
    /// Added to the estimate's stamps for the association.
    pub offset: f64,
    /// Reference poses before this time (seconds, as in the file) are dropped first.
    pub t_start: Option<f64>,
    /// Reference poses after this time are dropped first.
    pub t_end: Option<f64>,
}

impl Default for SyncOptions {
    fn default() -> Self {
        Self {
            method: SyncMethod::Nearest,
            max_diff: 0.01,
            offset: 0.0,
            t_start: None,
            t_end: None,
        }
    }
}

/// How the poses of two trajectories were matched.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MatchBy {
    /// By timestamp.
    Timestamp,
    /// By g2o vertex id.
    Id,
    /// By index (position in the file).
    Index,
}

impl MatchBy {
    /// `timestamp`, `id` or `index`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Timestamp => "timestamp",
            Self::Id => "id",
            Self::Index => "index",
        }
    }
}

/// The poses of one side of a match: entries of a trajectory picked by index (nothing
/// copied), or a trajectory made for the match (interpolated).
#[derive(Clone, Debug)]
pub enum Matched<'a> {
    /// `from.entries[indices[i]]` is the i-th matched pose.
    Picked {
        /// The trajectory.
        from: &'a Trajectory,
        /// The entries matched, in order (one may repeat).
        indices: Vec<usize>,
    },
    /// The whole trajectory, in order (matched by index).
    All(&'a Trajectory),
    /// Poses made for the match.
    Made(Trajectory),
}

impl Matched<'_> {
    /// The number of matched poses.
    #[must_use]
    pub fn len(&self) -> usize {
        match self {
            Self::Picked { indices, .. } => indices.len(),
            Self::All(t) => t.len(),
            Self::Made(t) => t.len(),
        }
    }

    /// True without matched poses.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The trajectory the entries come from (for its name and layout).
    #[must_use]
    pub fn source(&self) -> &Trajectory {
        match self {
            Self::Picked { from, .. } | Self::All(from) => from,
            Self::Made(t) => t,
        }
    }

    /// The matched entries, in order.
    pub fn entries(&self) -> Box<dyn Iterator<Item = &Entry> + '_> {
        match self {
            Self::Picked { from, indices } => Box::new(indices.iter().map(|&i| &from.entries[i])),
            Self::All(t) => Box::new(t.entries.iter()),
            Self::Made(t) => Box::new(t.entries.iter()),
        }
    }

    /// The matched stamps, if every matched pose has one.
    #[must_use]
    pub fn stamps(&self) -> Option<Vec<f64>> {
        self.entries().map(|e| e.stamp).collect()
    }

    /// The matched poses as a trajectory of their own.
    #[must_use]
    pub fn to_trajectory(&self) -> Trajectory {
        match self {
            Self::Picked { from, indices } => from.select(indices),
            Self::All(t) => (*t).clone(),
            Self::Made(t) => t.clone(),
        }
    }
}

/// Two sides of equal length whose i-th poses belong together.
#[derive(Clone, Debug)]
pub struct Synced<'a> {
    /// The reference's poses.
    pub reference: Matched<'a>,
    /// The estimate's poses.
    pub estimate: Matched<'a>,
    /// How they were matched.
    pub by: MatchBy,
    /// What a user should know (unsorted stamps, a stamped file matched by index).
    pub warnings: Vec<String>,
}

/// evo's `matching_time_indices` (1.38): for each of `stamps_1`, the nearest of
/// `stamps_2 + offset_2` if within `max_diff`; by binary search when those are sorted
/// (ties to the earlier), else by linear search (ties to the first).
///
/// ```
/// use posekit_traj::sync::matching_time_indices;
/// let (a, b) = matching_time_indices(&[0.0, 1.0, 1.5, 3.2], &[0.005, 1.0, 2.0, 3.0], 0.01, 0.0);
/// assert_eq!((a, b), (vec![0, 1], vec![0, 1]));
/// ```
#[must_use]
pub fn matching_time_indices(
    stamps_1: &[f64],
    stamps_2: &[f64],
    max_diff: f64,
    offset_2: f64,
) -> (Vec<usize>, Vec<usize>) {
    let stamps_2: Vec<f64> = stamps_2.iter().map(|s| s + offset_2).collect();
    let (mut m1, mut m2) = (Vec::new(), Vec::new());
    if stamps_2.is_empty() {
        return (m1, m2);
    }
    if !is_sorted(&stamps_2) {
        for (i1, &s1) in stamps_1.iter().enumerate() {
            let mut best = 0;
            let mut best_diff = f64::INFINITY;
            for (i2, &s2) in stamps_2.iter().enumerate() {
                let d = (s2 - s1).abs();
                if d < best_diff {
                    best = i2;
                    best_diff = d;
                }
            }
            if best_diff <= max_diff {
                m1.push(i1);
                m2.push(best);
            }
        }
        return (m1, m2);
    }
    let last = stamps_2.len() - 1;
    for (i1, &s1) in stamps_1.iter().enumerate() {
        if s1 < stamps_2[0] - max_diff || s1 > stamps_2[last] + max_diff {
            continue;
        }
        // numpy.searchsorted(side="right"): the first index with stamps_2[i] > s1.
        let i2 = stamps_2.partition_point(|&s| s <= s1).min(last);
        let diff_ub = stamps_2[i2] - s1;
        let diff_lb = if i2 > 0 {
            s1 - stamps_2[i2 - 1]
        } else {
            f64::INFINITY
        };
        let best = if diff_ub <= max_diff && diff_ub < diff_lb {
            i2
        } else if diff_lb <= max_diff && diff_lb <= diff_ub {
            i2 - 1
        } else {
            continue;
        };
        m1.push(i1);
        m2.push(best);
    }
    (m1, m2)
}

/// True if the stamps never decrease (numpy: `all(diff(s) >= 0)`).
fn is_sorted(stamps: &[f64]) -> bool {
    stamps.windows(2).all(|w| w[1] - w[0] >= 0.0)
}

/// evo's `associate_trajectories(ref, est, max_diff, offset_2)` by nearest stamp: the
/// index pairs (reference, estimate), in the order of the shorter trajectory (the
/// estimate when both are as long).
///
/// ```
/// use posekit_traj::sync::associate;
/// // The estimate is longer: each reference stamp picks its nearest estimate stamp.
/// assert_eq!(associate(&[0.0, 1.0], &[0.0, 0.004, 0.996, 1.0, 2.0], 0.01, 0.0), [(0, 0), (1, 3)]);
/// ```
#[must_use]
pub fn associate(
    ref_stamps: &[f64],
    est_stamps: &[f64],
    max_diff: f64,
    offset: f64,
) -> Vec<(usize, usize)> {
    if est_stamps.len() > ref_stamps.len() {
        let (r, e) = matching_time_indices(ref_stamps, est_stamps, max_diff, offset);
        r.into_iter().zip(e).collect()
    } else {
        let (e, r) = matching_time_indices(est_stamps, ref_stamps, max_diff, -offset);
        r.into_iter().zip(e).collect()
    }
}

/// The poses of `traj` at `stamps` (in its own time frame), as evo's
/// `PoseTrajectory3D.interpolate` (no extrapolation: clamped to the first and last pose).
///
/// # Errors
/// [`Error::Invalid`] for a trajectory of fewer than two poses or without stamps.
pub fn interpolate(traj: &Trajectory, stamps: &[f64], method: SyncMethod) -> Result<Trajectory> {
    let own = traj.stamps().ok_or_else(|| {
        Error::Invalid(format!("{} has no timestamps to interpolate at", traj.name))
    })?;
    if own.len() < 2 {
        return Err(Error::Invalid(format!(
            "{}: cannot interpolate a trajectory of fewer than two poses",
            traj.name
        )));
    }
    let n = own.len();
    let entries = stamps
        .iter()
        .map(|&t| {
            // numpy.searchsorted(side="left"), clipped to [1, n − 1].
            let idx = own.partition_point(|&s| s < t).clamp(1, n - 1);
            let (t0, t1) = (own[idx - 1], own[idx]);
            let dt = t1 - t0;
            let frac = if dt > 0.0 {
                ((t - t0) / dt).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let (p0, p1) = (traj.entries[idx - 1].pose, traj.entries[idx].pose);
            let pose = match method {
                SyncMethod::InterpolateSe3 => p0.interpolate(p1, frac),
                _ => {
                    let (a, b) = (p0.translation(), p1.translation());
                    Pose3::from_parts(p0.rotation().slerp(p1.rotation(), frac), a + (b - a) * frac)
                }
            };
            Entry::new(pose, Some(t))
        })
        .collect();
    Ok(Trajectory {
        entries,
        rotation_repr: Representation::Quat,
        ..traj.clone_empty()
    })
}

/// The first line at which `traj`'s stamps go back in time, if they do.
fn first_unsorted_line(traj: &Trajectory) -> Option<usize> {
    traj.entries
        .windows(2)
        .find(|w| matches!((w[0].stamp, w[1].stamp), (Some(a), Some(b)) if b - a < 0.0))
        .map(|w| w[1].line)
}

/// Matches `reference` and `estimate` (see the module documentation).
///
/// # Errors
/// [`Error::Invalid`] when nothing matches, or when trajectories matched by index have
/// different lengths.
///
/// ```
/// use posekit::Pose3;
/// use posekit_traj::{sync::{synchronize, SyncOptions, MatchBy}, Trajectory};
/// let r = Trajectory::from_poses("gt", vec![Pose3::IDENTITY; 3], Some(vec![0.0, 1.0, 2.0]))?;
/// let e = Trajectory::from_poses("est", vec![Pose3::IDENTITY; 2], Some(vec![1.004, 2.5]))?;
/// let s = synchronize(&r, &e, &SyncOptions::default())?;
/// assert_eq!((s.by, s.reference.len(), s.estimate.len()), (MatchBy::Timestamp, 1, 1));
/// assert_eq!(s.estimate.stamps(), Some(vec![1.004]));
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn synchronize<'a>(
    reference: &'a Trajectory,
    estimate: &'a Trajectory,
    options: &SyncOptions,
) -> Result<Synced<'a>> {
    let mut warnings = Vec::new();
    if let (Some(all_rs), Some(es)) = (reference.stamps(), estimate.stamps()) {
        for t in [reference, estimate] {
            if let Some(line) = first_unsorted_line(t) {
                warnings.push(format!(
                    "{}: the timestamps are not sorted (line {line} goes back in time): \
                     matched by the slower linear search",
                    t.name
                ));
            }
        }
        // The reference's poses in [t_start, t_end], as indices into it.
        let kept = time_range_indices(reference, options.t_start, options.t_end)?;
        let rs: Vec<f64> = match &kept {
            Some(k) => k.iter().map(|&i| all_rs[i]).collect(),
            None => all_rs,
        };
        let pairs = associate(&rs, &es, options.max_diff, options.offset);
        if pairs.is_empty() {
            return Err(Error::Invalid(format!(
                "found no matching timestamps between {} and {} with max. time diff {} (s) \
                 and time offset {} (s) (--t-max-diff, --t-offset)",
                reference.name, estimate.name, options.max_diff, options.offset
            )));
        }
        let original = |i: usize| kept.as_ref().map_or(i, |k| k[i]);
        let ref_ids: Vec<usize> = pairs.iter().map(|p| original(p.0)).collect();
        let est_ids: Vec<usize> = pairs.iter().map(|p| p.1).collect();
        let pick = |from, indices| Matched::Picked { from, indices };
        let (r, e) = match options.method {
            SyncMethod::Nearest => (pick(reference, ref_ids), pick(estimate, est_ids)),
            method => {
                // The longer one is resampled at the shorter one's matched stamps.
                if es.len() > rs.len() {
                    let at: Vec<f64> = pairs.iter().map(|p| rs[p.0] - options.offset).collect();
                    let made = interpolate(estimate, &at, method)?;
                    (pick(reference, ref_ids), Matched::Made(made))
                } else {
                    let at: Vec<f64> = est_ids.iter().map(|&i| es[i] + options.offset).collect();
                    let within = match &kept {
                        Some(k) => Cow::Owned(reference.select(k)),
                        None => Cow::Borrowed(reference),
                    };
                    let made = interpolate(&within, &at, method)?;
                    (Matched::Made(made), pick(estimate, est_ids))
                }
            }
        };
        return Ok(Synced {
            reference: r,
            estimate: e,
            by: MatchBy::Timestamp,
            warnings,
        });
    }
    if let (Some(gi), Some(ei)) = (reference.ids(), estimate.ids()) {
        // Both sorted by id.
        let (mut ra, mut ea) = (Vec::new(), Vec::new());
        let (mut a, mut b) = (0, 0);
        while a < gi.len() && b < ei.len() {
            match gi[a].cmp(&ei[b]) {
                std::cmp::Ordering::Less => a += 1,
                std::cmp::Ordering::Greater => b += 1,
                std::cmp::Ordering::Equal => {
                    ra.push(a);
                    ea.push(b);
                    a += 1;
                    b += 1;
                }
            }
        }
        if ra.is_empty() {
            return Err(Error::Invalid(format!(
                "{} and {} have no vertex id in common",
                reference.name, estimate.name
            )));
        }
        return Ok(Synced {
            reference: Matched::Picked {
                from: reference,
                indices: ra,
            },
            estimate: Matched::Picked {
                from: estimate,
                indices: ea,
            },
            by: MatchBy::Id,
            warnings,
        });
    }
    let (n, m) = (reference.len(), estimate.len());
    if n != m {
        return Err(Error::Invalid(format!(
            "{} has {n} poses and {} has {m}: poses without timestamps (or ids) are matched \
             by index, so the counts must be equal",
            reference.name, estimate.name
        )));
    }
    if n == 0 {
        return Err(Error::Invalid(format!("{} has no poses", reference.name)));
    }
    for (t, other) in [(reference, estimate), (estimate, reference)] {
        if t.stamps().is_some() {
            warnings.push(format!(
                "{} has timestamps but {} has none: the poses are matched by index, not by time",
                t.name, other.name
            ));
        }
    }
    Ok(Synced {
        reference: Matched::All(reference),
        estimate: Matched::All(estimate),
        by: MatchBy::Index,
        warnings,
    })
}

/// The indices of the poses of `traj` with stamps in `[t_start, t_end]` (evo
/// `reduce_to_time_range`), or `None` when neither bound is given.
///
/// # Errors
/// [`Error::Invalid`] if `t_start > t_end` or nothing is left.
pub fn time_range_indices(
    traj: &Trajectory,
    t_start: Option<f64>,
    t_end: Option<f64>,
) -> Result<Option<Vec<usize>>> {
    if t_start.is_none() && t_end.is_none() {
        return Ok(None);
    }
    if let (Some(a), Some(b)) = (t_start, t_end) {
        if a > b {
            return Err(Error::Invalid(format!(
                "the start time {a} is after the end time {b} (--t-start, --t-end)"
            )));
        }
    }
    let keep: Vec<usize> = traj
        .entries
        .iter()
        .enumerate()
        .filter(|(_, e)| {
            e.stamp
                .is_some_and(|s| t_start.is_none_or(|a| s >= a) && t_end.is_none_or(|b| s <= b))
        })
        .map(|(i, _)| i)
        .collect();
    if keep.is_empty() {
        return Err(Error::Invalid(format!(
            "{} has no poses between {} and {} (--t-start, --t-end)",
            traj.name,
            t_start.map_or("its start".to_owned(), |t| format!("{t} s")),
            t_end.map_or("its end".to_owned(), |t| format!("{t} s")),
        )));
    }
    Ok(Some(keep))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn association_matches_evo_semantics() {
        // Sorted stamps: nearest within the tolerance, ties to the earlier stamp.
        let (a, b) = matching_time_indices(&[1.5], &[1.0, 2.0], 0.5, 0.0);
        assert_eq!((a, b), (vec![0], vec![0]));
        // After the last stamp, within the tolerance.
        let (a, b) = matching_time_indices(&[3.004], &[1.0, 2.0, 3.0], 0.01, 0.0);
        assert_eq!((a, b), (vec![0], vec![2]));
        // The offset moves the second list.
        let (a, b) = matching_time_indices(&[1.1], &[1.0, 2.0], 0.01, 0.1);
        assert_eq!((a, b), (vec![0], vec![0]));
        // Unsorted: linear search, ties to the first.
        let (a, b) = matching_time_indices(&[1.0, 5.0], &[2.0, 0.0, 1.004, 0.996], 0.01, 0.0);
        assert_eq!((a, b), (vec![0], vec![2]));
        // One element, before it.
        let (a, b) = matching_time_indices(&[0.995], &[1.0], 0.01, 0.0);
        assert_eq!((a, b), (vec![0], vec![0]));
    }

    #[test]
    fn association_walks_the_shorter_trajectory() {
        // Equal lengths: the estimate is walked; one reference pose can match twice.
        assert_eq!(
            associate(&[0.0, 1.0], &[0.001, 0.002], 0.01, 0.0),
            vec![(0, 0), (0, 1)]
        );
        // The offset applies to the estimate whichever is walked.
        assert_eq!(
            associate(&[10.0, 11.0, 12.0], &[0.0, 1.0], 0.01, 10.0),
            vec![(0, 0), (1, 1)]
        );
        assert_eq!(
            associate(&[10.0, 11.0], &[0.0, 1.0, 5.0], 0.01, 10.0),
            vec![(0, 0), (1, 1)]
        );
    }

    #[test]
    fn interpolation_follows_the_chosen_geodesic() {
        use posekit::{Quat, Vector3};
        use std::f64::consts::PI;
        // A quarter turn about z while moving from the origin to (2, 0, 0).
        let a = Pose3::IDENTITY;
        let b = Pose3::from_parts(
            Quat::from_rotvec(Vector3::new(0.0, 0.0, PI / 2.0)).unwrap(),
            Vector3::new(2.0, 0.0, 0.0),
        );
        let t = Trajectory::from_poses("t", vec![a, b], Some(vec![0.0, 1.0])).unwrap();
        let lin = interpolate(&t, &[0.5, -1.0, 7.0], SyncMethod::Interpolate).unwrap();
        let mid = lin.entries[0].pose;
        assert!((mid.translation() - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
        assert!((mid.rotation().angle() - PI / 4.0).abs() < 1e-15);
        // Clamped outside the time span, at the requested stamps.
        assert_eq!(lin.entries[1].pose, a);
        assert_eq!(lin.entries[2].pose, b);
        assert_eq!(lin.stamps(), Some(vec![0.5, -1.0, 7.0]));
        // The screw motion: a circular arc, Exp(½ Log(b)), not the straight line.
        let screw = interpolate(&t, &[0.5], SyncMethod::InterpolateSe3).unwrap();
        let want = Pose3::exp(b.log().map(|c| c * 0.5));
        assert!(screw.entries[0].pose.approx_eq(want, 1e-15, 1e-15));
        assert!(screw.entries[0].pose.translation().y.abs() > 0.1);
    }
}
