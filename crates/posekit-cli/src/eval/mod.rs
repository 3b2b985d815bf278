//! `posekit eval ape|rpe|kitti GT EST...`: the command line of
//! [`posekit_traj::evaluate`] — evo's `evo_ape` / `evo_rpe` (evo 1.38) and the KITTI
//! odometry metric, for one or several estimates against one reference. The definitions
//! live in `posekit-traj`; this module parses the options ([`args`]) and prints
//! ([`output`]).

mod args;
mod output;
pub mod res;

pub use args::EvalArgs;

use crate::plot;
use crate::traj::{self, ReadSettings};
use crate::Failure;
use posekit_traj::Evaluation;

/// Runs `posekit eval`.
///
/// # Errors
/// [`Failure::Input`] for bad files or data that cannot be evaluated, [`Failure::Io`] for
/// files that cannot be read or written.
pub fn run(args: &EvalArgs) -> Result<(), Failure> {
    if let Some(path) = &args.plot {
        plot::check_extension(path)?;
    }
    let options = args.options()?;
    let settings = ReadSettings {
        degrees: args.degrees,
        matrix_tolerance: args.matrix_tolerance,
        delimiter: None,
        skip_header: false,
    };
    // The files are read side by side (parsing is most of the work on long files).
    let (gt, estimates) = std::thread::scope(|scope| {
        let ests: Vec<_> = args
            .est
            .iter()
            .map(|path| {
                let format = args.est_format.unwrap_or(args.format);
                scope.spawn(move || traj::read_path(path, format, &settings))
            })
            .collect();
        let gt = traj::read_path(&args.gt, args.gt_format.unwrap_or(args.format), &settings);
        let ests: Vec<_> = ests
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err(Failure::Io("a reader thread failed".to_owned())))
            })
            .collect();
        (gt, ests)
    });
    let gt = gt?;
    let mut runs: Vec<(posekit_traj::Trajectory, Evaluation)> = Vec::new();
    for est in estimates {
        let est = est?;
        let result = posekit_traj::evaluate(&gt, &est, &options)?;
        for w in &result.warnings {
            eprintln!("warning: {w}");
        }
        runs.push((est, result));
    }
    if let Some(path) = &args.plot {
        output::draw(path, args, &gt, &runs)?;
    }
    if let Some(path) = &args.save_results {
        let doc = output::results_json(args, &gt, &runs, true);
        let mut text = serde_json::to_string(&doc).unwrap_or_else(|_| "null".to_owned());
        text.push('\n');
        crate::out::write_bytes_atomically(path, text.as_bytes())?;
    }
    if args.json {
        crate::out::print_json(&output::results_json(args, &gt, &runs, false))
    } else {
        crate::out::print_stdout(&output::text(args, &gt, &runs))
    }
}
