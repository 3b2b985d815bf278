//! The options of `posekit eval`, and the [`EvalOptions`] they make.

use crate::plot;
use crate::traj::FormatArg;
use crate::Failure;
use clap::{Args, ValueEnum};
use posekit_traj::kitti::{KittiOptions, KITTI_LENGTHS};
use posekit_traj::{
    AlignMethod, DeltaUnit, EvalOptions, Metric, PoseRelation, RotationInput, RpeOptions,
    SyncMethod, SyncOptions,
};
use std::path::PathBuf;

const AFTER_HELP: &str = "\
Definitions (those of evo 1.38's evo_ape / evo_rpe; posekit-traj's documentation has them
in full):
  APE   E = P^-1 Q for the (aligned) estimate P and the reference Q at each match
        (trans: |t_P - t_Q|)
  RPE   E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) over the pairs (i, j) that are --delta apart in
        --delta-unit: frames (0, d), (d, 2d), ...; m (path length) or deg / rad
        (accumulated rotation angle): consecutive pairs where the path (angle) since the
        last pair first reaches delta; with --all-pairs every pair (i, j) whose distance
        (angle) is within delta * --delta-tol of delta (frames: every (i, i + d)). The
        pairs are chosen on the estimate, or with --pairs-from-reference on the reference
  KITTI the KITTI devkit's odometry metric: from every --kitti-step-th pose, the
        sub-trajectories of 100, 200, ..., 800 m (--kitti-lengths) of the reference; their
        translational error |t_E| / L in % and rotational error angle(R_E) / L in deg/m,
        averaged
  trans     |t_E| in the files' length unit
  rot-deg   the rotation angle of E in degrees (rot-rad: radians)
  rot-part  |R_E - I| (Frobenius), unitless
  full      |E - I| of the 4x4 matrix (Frobenius), unitless
  point-distance  RPE: | |t_Qj - t_Qi| - |t_Pj - t_Pi| | (APE: as trans)
  point-distance-error-ratio  RPE: that divided by |t_Qj - t_Qi|, in %
  statistics: rmse, mean, median, std (population), min, max, sse (sum of squares)

Order of the steps (as evo): --downsample and --motion-filter on each file; --t-start /
--t-end on the reference; association; alignment; --project-to-plane; the metric.

Matching: two stamped files (tum, euroc, stamped-pose:REPR) are associated by timestamp
as evo's associate_trajectories (nearest stamp within --t-max-diff seconds, --t-offset
added to the estimate's stamps); --sync interpolate resamples the longer trajectory at the
matched stamps of the shorter one (positions linearly, orientations by slerp: evo's
interpolation), --sync interpolate-se3 along the SE(3) geodesic (the screw motion). Two
g2o files are matched by vertex id; anything else by index (both must then have as many
poses; a warning says so when one of them has timestamps).

Alignment (--align): none (the default, as evo), se3 (Umeyama, evo -a), sim3 (Umeyama
with scale, evo -a -s), scale (the Umeyama scale alone, evo -s), origin (the first
estimate pose moved onto the first reference pose, evo --align_origin), yaw (4-DoF: the
rotation about z and the translation, as for visual-inertial odometry), yaw-scale (4-DoF
with scale); --n-to-align N fits it on the first N matched poses only (evo --n_to_align).

Rotation matrices (KITTI, pose:matrix) are replaced by their nearest rotation when read
(--matrices nearest, the default); --matrices as-written uses them as written, with evo's
4x4 arithmetic, and reproduces evo's numbers exactly on files printed with few digits.

Several estimates (EST EST ...) are each evaluated against the reference with the same
options; the text output ends with a table comparing them.

Formats (--format, or --gt-format / --est-format for one file): auto (the default: by the
extension .tum, .kitti or .g2o, else by the first data line: 8 numbers TUM, 12 KITTI, a
tag g2o), tum, kitti, g2o, pose:REPR, stamped-pose:REPR (see `posekit convert --help`).

--json prints one JSON object on standard output (with several estimates: {posekit_json,
command, runs: [one object per estimate]}):
  posekit_json  1 (the version of this layout)
  command       \"eval\"
  metric        \"ape\", \"rpe\" or \"kitti\"
  title         evo's title, e.g. \"APE w.r.t. translation part (m)\"
  pose_relation trans, rot-part, rot-deg, rot-rad, full, point-distance or
                point-distance-error-ratio
  unit          \"m\" (the files' length unit), \"deg\", \"rad\", \"%\" or \"none\"
  align, n_to_align, matrices
  alignment     null, or {rotation_xyzw, translation, scale}: the transform applied to
                the estimate (p -> scale * R p + t)
  reference, estimate   {path, format, poses}
  matching      {by: \"timestamp\" | \"id\" | \"index\", matched, sync, t_max_diff, t_offset}
  rpe           (rpe only) {delta, delta_unit, delta_tol, all_pairs, pairs_from_reference,
                pairs}
  kitti         (kitti only) {translation_percent, rotation_deg_per_m, per_length:
                [{length, count, translation_percent, rotation_deg_per_m}]}
  stats         {rmse, mean, median, std, min, max, sse}
  errors        the error of each match (APE), pair (RPE) or sub-trajectory (KITTI)
  times         the estimate's time of each error in seconds from its first matched
                pose (RPE: at the pair's second pose), or null without timestamps
  timestamps    the estimate's timestamp of each error, or null
  distances     the reference's path length from its first matched pose at each error
  indices       the matched-pose index of each error (RPE: the pair's second pose)
  warnings      what was printed as warnings
--save-results OUT.json writes the same document with the matched positions added
(reference_positions, estimate_positions): `posekit res` compares such files.

--plot OUT.png or OUT.svg draws the error over time (or index) with its rmse, mean and
median, the estimate coloured by its error over the reference (evo's map view) in
--plot-plane (auto: the two axes along which the reference extends most, e.g. xy for a
ground robot with z up, xz for KITTI's cameras), and a 3-D view; with several estimates
their error curves and trajectories side by side.

Exit status: 0 on success, 1 if a file cannot be read or written, 2 for bad input (the
message names the file and line), no matches, a degenerate alignment, or a bad command
line.

Examples:
  posekit eval ape examples/traj_gt.tum examples/traj_est.tum --align sim3
  posekit eval rpe examples/traj_gt.kitti examples/traj_est.kitti --delta 10 \\
      --pose-relation rot-deg --json
  posekit eval rpe examples/traj_gt.tum examples/traj_est.tum --delta 1 --delta-unit m
  posekit eval kitti examples/traj_gt.kitti examples/traj_est.kitti --kitti-lengths 5,10
  posekit eval ape examples/traj_gt.tum examples/traj_est.tum --align se3 --plot ape.png";

/// The options of `posekit eval`.
#[derive(Debug, Args)]
#[command(after_long_help = AFTER_HELP)]
pub struct EvalArgs {
    /// ape (absolute pose error), rpe (relative pose error) or kitti (the KITTI odometry
    /// metric).
    #[arg(value_enum)]
    pub metric: MetricArg,

    /// The reference (ground truth) trajectory.
    #[arg(value_name = "GT")]
    pub gt: PathBuf,

    /// The estimated trajectories (one or more), each evaluated against GT.
    #[arg(value_name = "EST", required = true, num_args = 1..)]
    pub est: Vec<PathBuf>,

    /// How the estimate is aligned to the reference before the errors are taken.
    #[arg(long, value_name = "HOW", default_value = "none", value_parser = parse_from_str::<AlignMethod>)]
    pub align: AlignMethod,

    /// Fit the alignment on the first N matched poses only.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub n_to_align: Option<u64>,

    /// Which part of the error pose is measured.
    #[arg(long, value_name = "REL", default_value = "trans", value_parser = parse_from_str::<PoseRelation>)]
    pub pose_relation: PoseRelation,

    /// RPE: the distance between the two poses of a pair, in --delta-unit.
    #[arg(long, value_name = "D", default_value_t = 1.0, value_parser = parse_non_negative)]
    pub delta: f64,

    /// RPE: the unit of --delta: frames, m (path length), deg or rad (rotation angle).
    #[arg(long, value_name = "UNIT", default_value = "frames", value_parser = parse_from_str::<DeltaUnit>)]
    pub delta_unit: DeltaUnit,

    /// RPE: the tolerance of a delta in m, deg or rad with --all-pairs, relative to it.
    #[arg(long, value_name = "TOL", default_value_t = 0.1, value_parser = parse_non_negative)]
    pub delta_tol: f64,

    /// RPE: every pair whose poses are delta apart instead of consecutive pairs.
    #[arg(long)]
    pub all_pairs: bool,

    /// RPE: choose the pairs on the reference instead of the estimate.
    #[arg(long)]
    pub pairs_from_reference: bool,

    /// KITTI: the sub-trajectory lengths (comma-separated, in the files' length unit).
    #[arg(long, value_name = "L,L,...", value_delimiter = ',', value_parser = parse_positive)]
    pub kitti_lengths: Vec<f64>,

    /// KITTI: sub-trajectories start at every N-th matched pose (KITTI: 10, once a
    /// second at 10 Hz).
    #[arg(long, value_name = "N", default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    pub kitti_step: u64,

    /// Format of both files: auto, tum, kitti, g2o, pose:REPR or stamped-pose:REPR.
    #[arg(long, value_name = "FORMAT", default_value_t = FormatArg::Auto)]
    pub format: FormatArg,

    /// Format of GT (overrides --format).
    #[arg(long, value_name = "FORMAT")]
    pub gt_format: Option<FormatArg>,

    /// Format of the estimates (overrides --format).
    #[arg(long, value_name = "FORMAT")]
    pub est_format: Option<FormatArg>,

    /// How stamped trajectories are synchronised: nearest, interpolate (evo's) or
    /// interpolate-se3 (the SE(3) geodesic).
    #[arg(long, value_name = "HOW", default_value = "nearest", value_parser = parse_from_str::<SyncMethod>)]
    pub sync: SyncMethod,

    /// Largest time difference (seconds) of two associated timestamps.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.01, value_parser = parse_non_negative)]
    pub t_max_diff: f64,

    /// Added to the estimate's timestamps for the association.
    #[arg(long, value_name = "SECONDS", default_value_t = 0.0, value_parser = parse_finite,
          allow_negative_numbers = true)]
    pub t_offset: f64,

    /// Use only reference poses stamped at or after this time (seconds, as in the file).
    #[arg(long, value_name = "SECONDS", value_parser = parse_finite, allow_negative_numbers = true)]
    pub t_start: Option<f64>,

    /// Use only reference poses stamped at or before this time.
    #[arg(long, value_name = "SECONDS", value_parser = parse_finite, allow_negative_numbers = true)]
    pub t_end: Option<f64>,

    /// Keep at most N evenly spaced poses of each file (before the association).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub downsample: Option<u64>,

    /// Keep a pose only if it moved at least DIST (length unit) or turned at least DEG
    /// degrees since the last one kept (before the association; stamped files only).
    #[arg(long, value_names = ["DIST", "DEG"], num_args = 2, value_parser = parse_non_negative)]
    pub motion_filter: Option<Vec<f64>>,

    /// Project both trajectories onto a plane after the alignment (xy, xz or yz).
    #[arg(long, value_name = "PLANE", value_parser = parse_from_str::<posekit_traj::filter::Plane>)]
    pub project_to_plane: Option<posekit_traj::filter::Plane>,

    /// Rotation matrices (KITTI): nearest (their nearest rotation) or as-written (evo's
    /// arithmetic on the matrices as read).
    #[arg(long, value_enum, value_name = "HOW", default_value_t = MatricesArg::Nearest)]
    pub matrices: MatricesArg,

    /// Draw the errors and the trajectories to OUT.png or OUT.svg (replaced atomically).
    #[arg(long, value_name = "OUT")]
    pub plot: Option<PathBuf>,

    /// The plane of the trajectory view in --plot.
    #[arg(long, value_enum, value_name = "PLANE", default_value_t = plot::Plane::Auto)]
    pub plot_plane: plot::Plane,

    /// Write the results (the --json document with the matched positions) to OUT.json.
    #[arg(long, value_name = "OUT")]
    pub save_results: Option<PathBuf>,

    /// Print the result as JSON (see --help for its fields).
    #[arg(long)]
    pub json: bool,

    /// Angles of pose:REPR files in degrees.
    #[arg(long)]
    pub degrees: bool,

    /// Largest accepted max |MᵀM − I| of a rotation matrix (KITTI); one within it is
    /// replaced by its nearest rotation (unless --matrices as-written).
    #[arg(long, value_name = "TOL", default_value_t = posekit::DEFAULT_ORTHONORMAL_TOLERANCE,
          value_parser = parse_non_negative)]
    pub matrix_tolerance: f64,
}

fn parse_from_str<T: std::str::FromStr<Err = String>>(s: &str) -> Result<T, String> {
    s.parse()
}

fn parse_non_negative(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!("'{s}' is not a finite number ≥ 0")),
    }
}

fn parse_positive(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        _ => Err(format!("'{s}' is not a finite number > 0")),
    }
}

fn parse_finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() => Ok(t),
        _ => Err(format!("'{s}' is not a finite number")),
    }
}

/// The metric.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MetricArg {
    /// Absolute pose error (evo_ape).
    Ape,
    /// Relative pose error (evo_rpe).
    Rpe,
    /// The KITTI devkit's odometry metric.
    Kitti,
}

/// `--matrices`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MatricesArg {
    /// Each matrix replaced by its nearest rotation.
    Nearest,
    /// The matrices as written (evo's numbers).
    AsWritten,
}

impl EvalArgs {
    /// The library's options.
    ///
    /// # Errors
    /// [`Failure::Input`] for a delta that is not an integer in frames.
    pub fn options(&self) -> Result<EvalOptions, Failure> {
        let metric = match self.metric {
            MetricArg::Ape => Metric::Ape,
            MetricArg::Rpe => {
                if self.delta_unit == DeltaUnit::Frames
                    && (self.delta.fract() != 0.0 || self.delta < 1.0)
                {
                    return Err(Failure::Input(format!(
                        "--delta {} must be a positive integer with --delta-unit frames",
                        self.delta
                    )));
                }
                Metric::Rpe(RpeOptions {
                    delta: self.delta,
                    unit: self.delta_unit,
                    delta_tol: self.delta_tol,
                    all_pairs: self.all_pairs,
                    pairs_from_reference: self.pairs_from_reference,
                })
            }
            MetricArg::Kitti => Metric::Kitti(KittiOptions {
                lengths: if self.kitti_lengths.is_empty() {
                    KITTI_LENGTHS.to_vec()
                } else {
                    self.kitti_lengths.clone()
                },
                step: usize::try_from(self.kitti_step).unwrap_or(usize::MAX),
            }),
        };
        let count = |n: u64| usize::try_from(n).unwrap_or(usize::MAX);
        Ok(EvalOptions {
            metric,
            relation: self.pose_relation,
            align: self.align,
            n_to_align: self.n_to_align.map(count),
            sync: SyncOptions {
                method: self.sync,
                max_diff: self.t_max_diff,
                offset: self.t_offset,
                t_start: self.t_start,
                t_end: self.t_end,
            },
            downsample: self.downsample.map(count),
            motion_filter: self.motion_filter.as_ref().map(|v| (v[0], v[1])),
            project_to_plane: self.project_to_plane,
            rotations: match self.matrices {
                MatricesArg::Nearest => RotationInput::Nearest,
                MatricesArg::AsWritten => RotationInput::AsWritten,
            },
        })
    }
}
