//! [`evaluate`]: one estimate against one reference, in evo's order of steps
//! (`evo/cli/ape.py`, `rpe.py`, `main_ape.py`, `main_rpe.py`):
//!
//! 1. downsampling and the motion filter, on each trajectory alone;
//! 2. the reference cut to `[t_start, t_end]`, then association ([`synchronize`]);
//! 3. alignment of the estimate ([`align`]), fitted on the first `n_to_align` matches;
//! 4. projection of both onto a plane;
//! 5. the metric: APE, RPE or the KITTI odometry metric; the statistics.

use crate::align::{align, AlignMethod, Alignment};
use crate::filter::{downsample_indices, motion_filter_indices, project, Plane};
use crate::kitti::{kitti_odometry, KittiOptions, KittiResult};
use crate::metrics::{
    accumulated_distances, ape_errors, rpe_errors, rpe_pairs, DeltaUnit, RpeOptions,
};
use crate::pose::{MatrixPose, PoseOps};
use crate::sync::{synchronize, MatchBy, Matched, SyncOptions};
use crate::{Error, PoseRelation, Result, Stats, Trajectory};
use posekit::{Pose3, Vector3};
use std::borrow::Cow;
use std::fmt::Write as _;

/// The metric of an evaluation.
#[derive(Clone, Debug, PartialEq)]
pub enum Metric {
    /// Absolute pose error (evo_ape).
    Ape,
    /// Relative pose error (evo_rpe).
    Rpe(RpeOptions),
    /// The KITTI devkit's odometry metric (the errors are each sub-trajectory's
    /// translational error in %).
    Kitti(KittiOptions),
}

impl Metric {
    /// `ape`, `rpe` or `kitti`.
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            Self::Ape => "ape",
            Self::Rpe(_) => "rpe",
            Self::Kitti(_) => "kitti",
        }
    }
}

/// How rotation matrices read from a file (KITTI, `pose:matrix`) enter the metrics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum RotationInput {
    /// Each matrix replaced by its nearest rotation when read (the default: the metrics
    /// then measure rotations, whatever the rounding of the file).
    #[default]
    Nearest,
    /// The matrices as written, in evo's 4×4 arithmetic (the inverse by transposition):
    /// evo's numbers on files whose matrices are not orthonormal to rounding.
    AsWritten,
}

/// Everything [`evaluate`] can be told.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalOptions {
    /// The metric.
    pub metric: Metric,
    /// Which part of the error pose is measured (APE and RPE).
    pub relation: PoseRelation,
    /// How the estimate is aligned.
    pub align: AlignMethod,
    /// Fit the alignment on the first N matched poses only.
    pub n_to_align: Option<usize>,
    /// Association of stamped trajectories.
    pub sync: SyncOptions,
    /// Keep at most this many poses of each trajectory (evenly spaced), before association.
    pub downsample: Option<usize>,
    /// Keep only poses that moved at least this far (length unit) or turned at least
    /// this much (degrees) since the last kept one, before association.
    pub motion_filter: Option<(f64, f64)>,
    /// Project both trajectories onto a plane after the alignment.
    pub project_to_plane: Option<Plane>,
    /// How rotation matrices are used.
    pub rotations: RotationInput,
}

impl Default for EvalOptions {
    fn default() -> Self {
        Self {
            metric: Metric::Ape,
            relation: PoseRelation::Trans,
            align: AlignMethod::None,
            n_to_align: None,
            sync: SyncOptions::default(),
            downsample: None,
            motion_filter: None,
            project_to_plane: None,
            rotations: RotationInput::Nearest,
        }
    }
}

/// The result of [`evaluate`].
#[derive(Clone, Debug)]
pub struct Evaluation {
    /// evo's title, e.g. `APE w.r.t. translation part (m)\n(not aligned)`.
    pub title: String,
    /// The reference's name.
    pub reference_name: String,
    /// The estimate's name.
    pub estimate_name: String,
    /// How the poses were matched.
    pub matching: MatchBy,
    /// The number of matched poses.
    pub matched: usize,
    /// The transform applied to the estimate.
    pub alignment: Option<Alignment>,
    /// RPE: the pairs (i, j) of matched poses whose errors these are.
    pub pairs: Option<Vec<(usize, usize)>>,
    /// The statistics of `errors`.
    pub stats: Stats,
    /// The error of each match (APE), pair (RPE) or sub-trajectory (KITTI).
    pub errors: Vec<f64>,
    /// The matched-pose index of each error (RPE: the pair's second pose; KITTI: the
    /// sub-trajectory's first).
    pub indices: Vec<usize>,
    /// The estimate's timestamp at each error, if it has timestamps.
    pub timestamps: Option<Vec<f64>>,
    /// Seconds from the estimate's first matched pose at each error (evo's
    /// `seconds_from_start`).
    pub seconds_from_start: Option<Vec<f64>>,
    /// The reference's path length from its first matched pose at each error.
    pub distances_from_start: Vec<f64>,
    /// The matched reference positions (projected, if asked).
    pub reference_positions: Vec<Vector3>,
    /// The matched estimate positions, aligned (and projected).
    pub estimate_positions: Vec<Vector3>,
    /// The KITTI metric's full result.
    pub kitti: Option<KittiResult>,
    /// What a user should know.
    pub warnings: Vec<String>,
}

/// Python's `str` of a float (`10.0`, `0.5`, `1e-05`), or an integer's digits: how evo's
/// titles print a delta.
#[must_use]
pub fn python_float(x: f64, integer: bool) -> String {
    if integer && x.fract() == 0.0 && x.abs() < 1e16 {
        return format!("{}", x as i64);
    }
    if x.fract() == 0.0 && x.abs() < 1e16 {
        return format!("{x:.1}");
    }
    let mut s = String::new();
    crate::text::format_number(x, None, &mut s);
    // Python writes exponents with at least two digits.
    if let Some((m, e)) = s.split_once('e') {
        let (sign, digits) = e.strip_prefix('-').map_or(("+", e), |d| ("-", d));
        s = format!("{m}e{sign}{digits:0>2}");
    }
    s
}

/// Evaluates `estimate` against `reference`.
///
/// # Errors
/// [`Error::Invalid`] when the trajectories cannot be matched, aligned or measured as
/// asked (each message says why), or when an error is not finite.
///
/// ```
/// use posekit::{Pose3, Vector3};
/// use posekit_traj::{evaluate, EvalOptions, Trajectory};
/// let gt: Vec<Pose3> = (0..5).map(|i| Pose3::from_translation(Vector3::new(i as f64, 0.0, 0.0))).collect();
/// let est: Vec<Pose3> = gt.iter().map(|p| Pose3::from_translation(p.translation() + Vector3::Y * 0.1)).collect();
/// let stamps = Some((0..5).map(f64::from).collect::<Vec<_>>());
/// let r = evaluate(
///     &Trajectory::from_poses("gt", gt, stamps.clone())?,
///     &Trajectory::from_poses("est", est, stamps)?,
///     &EvalOptions::default(),
/// )?;
/// assert!((r.stats.rmse - 0.1).abs() < 1e-15);
/// assert_eq!(r.title, "APE w.r.t. translation part (m)\n(not aligned)");
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn evaluate(
    reference: &Trajectory,
    estimate: &Trajectory,
    options: &EvalOptions,
) -> Result<Evaluation> {
    match options.rotations {
        RotationInput::Nearest => run::<Pose3>(reference, estimate, options),
        RotationInput::AsWritten => run::<MatrixPose>(reference, estimate, options),
    }
}

fn poses_of<P: PoseOps>(t: &Trajectory) -> Vec<P> {
    t.entries
        .iter()
        .map(|e| P::from_entry(e, t.rotation_repr))
        .collect()
}

fn matched_poses<P: PoseOps>(m: &Matched<'_>) -> Vec<P> {
    let repr = m.source().rotation_repr;
    m.entries().map(|e| P::from_entry(e, repr)).collect()
}

/// Downsampling and the motion filter of one trajectory (borrowed when neither is asked:
/// a copy of 200,000 entries costs more than the metric).
fn thinned<'a, P: PoseOps>(
    t: &'a Trajectory,
    options: &EvalOptions,
) -> Result<Cow<'a, Trajectory>> {
    let mut t = Cow::Borrowed(t);
    if let Some(count) = options.downsample {
        t = Cow::Owned(t.select(&downsample_indices(t.len(), count)?));
    }
    if let Some((distance, degrees)) = options.motion_filter {
        if t.stamps().is_none() {
            return Err(Error::Invalid(format!(
                "{}: a trajectory without timestamps cannot be motion filtered (its poses \
                 are matched by index, which the filter would break)",
                t.name
            )));
        }
        let kept = motion_filter_indices(&poses_of::<P>(&t), distance, degrees.to_radians())?;
        t = Cow::Owned(t.select(&kept));
    }
    Ok(t)
}

fn run<P: PoseOps>(
    reference: &Trajectory,
    estimate: &Trajectory,
    o: &EvalOptions,
) -> Result<Evaluation> {
    if let Some(0) = o.n_to_align {
        return Err(Error::Invalid("n_to_align must be at least 1".to_owned()));
    }
    let reference = thinned::<P>(reference, o)?;
    let estimate = thinned::<P>(estimate, o)?;
    let synced = synchronize(&reference, &estimate, &o.sync)?;
    let mut warnings = synced.warnings;
    let mut q: Vec<P> = matched_poses(&synced.reference);
    let mut p: Vec<P> = matched_poses(&synced.estimate);
    let alignment = align(&q, &mut p, o.align, o.n_to_align)?;
    if let Some(plane) = o.project_to_plane {
        for x in q.iter_mut().chain(p.iter_mut()) {
            *x = project(x, plane);
        }
    }
    let rel = o.relation;
    let mut kitti = None;
    let (errors, indices, pairs) = match &o.metric {
        Metric::Ape => {
            let e = ape_errors(&q, &p, rel)?;
            let n = e.len();
            (e, (0..n).collect::<Vec<_>>(), None)
        }
        Metric::Rpe(r) => {
            let on = if r.pairs_from_reference { &q } else { &p };
            let pairs = rpe_pairs(on, r)?;
            let (e, kept) = rpe_errors(&q, &p, &pairs, rel);
            if kept.len() < pairs.len() {
                warnings.push(format!(
                    "{} pairs whose reference positions coincide are left out of the ratio",
                    pairs.len() - kept.len()
                ));
            }
            if e.is_empty() {
                return Err(Error::Invalid(
                    "no RPE pair has a reference distance above zero".to_owned(),
                ));
            }
            let idx = kept.iter().map(|&(_, j)| j).collect();
            (e, idx, Some(kept))
        }
        Metric::Kitti(k) => {
            let result = kitti_odometry(&q, &p, k)?;
            let e = result
                .segments
                .iter()
                .map(|s| s.translation_error * 100.0)
                .collect();
            let idx = result.segments.iter().map(|s| s.first).collect();
            kitti = Some(result);
            (e, idx, None)
        }
    };
    if let Some(i) = errors.iter().position(|e| !e.is_finite()) {
        return Err(Error::Invalid(format!(
            "the error at matched pose {} is not finite (a degenerate rotation matrix?)",
            indices[i]
        )));
    }
    let stats = Stats::of(&errors)
        .ok_or_else(|| Error::Invalid("no errors to take statistics of".to_owned()))?;
    let est_stamps = synced.estimate.stamps();
    let timestamps = est_stamps
        .as_ref()
        .map(|s| indices.iter().map(|&i| s[i]).collect::<Vec<_>>());
    let seconds_from_start = est_stamps
        .as_ref()
        .map(|s| indices.iter().map(|&i| s[i] - s[0]).collect());
    let dist = accumulated_distances(&q);
    Ok(Evaluation {
        title: title(o, alignment.is_some()),
        reference_name: reference.name.clone(),
        estimate_name: estimate.name.clone(),
        matching: synced.by,
        matched: q.len(),
        alignment,
        pairs,
        stats,
        distances_from_start: indices.iter().map(|&i| dist[i]).collect(),
        errors,
        indices,
        timestamps,
        seconds_from_start,
        reference_positions: q.iter().map(PoseOps::translation).collect(),
        estimate_positions: p.iter().map(PoseOps::translation).collect(),
        kitti,
        warnings,
    })
}

/// evo's title (posekit's for what evo lacks).
fn title(o: &EvalOptions, aligned: bool) -> String {
    let rel = o.relation;
    let mut title = match &o.metric {
        Metric::Ape => format!("APE w.r.t. {} ({})", rel.evo_name(), rel.evo_unit()),
        Metric::Rpe(r) => format!(
            "RPE w.r.t. {} ({})\nfor delta = {} ({}) using {} pairs",
            rel.evo_name(),
            rel.evo_unit(),
            python_float(r.delta, r.unit == DeltaUnit::Frames),
            r.unit,
            if r.all_pairs { "all" } else { "consecutive" }
        ),
        Metric::Kitti(k) => format!(
            "KITTI odometry: translational error (%) over sub-trajectories of {} (every {} \
             poses)",
            k.lengths
                .iter()
                .map(|l| python_float(*l, true))
                .collect::<Vec<_>>()
                .join(", "),
            k.step
        ),
    };
    title.push('\n');
    title.push_str(o.align.title());
    if let (Some(n), true, true) = (o.n_to_align, o.align.is_fitted(), aligned) {
        let _ = write!(title, " (aligned poses: {n})");
    }
    if let Some(plane) = o.project_to_plane {
        let _ = write!(title, "\n(projected to {plane} plane)");
    }
    title
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn python_floats() {
        assert_eq!(python_float(10.0, true), "10");
        assert_eq!(python_float(10.0, false), "10.0");
        assert_eq!(python_float(0.5, false), "0.5");
        assert_eq!(python_float(1e-5, false), "1e-05");
        assert_eq!(python_float(2.5e20, false), "2.5e+20");
    }
}
