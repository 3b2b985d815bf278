//! Trajectories for posekit: pose files and ROS bags in and out, association, alignment, and the
//! metrics of trajectory evaluation — evo's APE and RPE (evo 1.38, to 1e-9 on its own
//! test data), the KITTI devkit's odometry metric, 4-DoF alignment.
//!
//! ```
//! use posekit_traj::{evaluate, format, AlignMethod, EvalOptions, FormatChoice};
//! use std::path::Path;
//! let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let settings = format::ReadSettings::default();
//! let gt = format::read_path(&root.join("examples/traj_gt.tum"), FormatChoice::Auto, &settings)?;
//! let est = format::read_path(&root.join("examples/traj_est.tum"), FormatChoice::Auto, &settings)?;
//! let options = EvalOptions { align: AlignMethod::Sim3, ..EvalOptions::default() };
//! let result = evaluate(&gt, &est, &options)?;
//! assert!(result.stats.rmse < 0.05);
//! # Ok::<(), posekit_traj::Error>(())
//! ```
//!
//! ## Conventions
//! Those of posekit (`[x, y, z, w]` quaternions, active rotations, `world_from_body`
//! poses); a trajectory's pose i is `world_from_body` at its i-th timestamp, in seconds.
//! Errors are typed ([`Error`]) and name the file and line; nothing here panics on input.
//!
//! ## Layout
//! - [`text`]: delimited numeric text (line numbers, shortest round-trip numbers);
//! - [`format`]: TUM, KITTI, EuRoC, g2o and pose-table files; [`format::bag`]: ROS 1 and
//!   ROS 2 (SQLite, MCAP) bags, read from a topic and written back;
//! - [`sync`]: association by time (nearest or interpolated), id or index;
//! - [`align`]: SE(3), Sim(3), scale, origin and 4-DoF alignment;
//! - [`metrics`]: APE, RPE and their pairs; [`kitti`]: the KITTI odometry metric;
//! - [`filter`]: downsampling, the motion filter, projection onto a plane;
//! - [`evaluate`](mod@evaluate): the whole pipeline in evo's order; [`Stats`].

pub mod align;
mod error;
pub mod evaluate;
pub mod filter;
pub mod format;
pub mod kitti;
pub mod metrics;
pub mod pose;
mod relation;
mod stats;
pub mod sync;
pub mod text;
mod trajectory;

pub use align::{AlignMethod, Alignment};
pub use error::{Error, Result};
pub use evaluate::{evaluate, EvalOptions, Evaluation, Metric, RotationInput};
pub use format::{FormatChoice, PoseFormat};
pub use metrics::{DeltaUnit, RpeOptions};
pub use relation::PoseRelation;
pub use stats::Stats;
pub use sync::{MatchBy, SyncMethod, SyncOptions};
pub use trajectory::{Entry, G2oExtras, Trajectory};
