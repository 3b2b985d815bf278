//! `posekit res RESULTS.json...`: the results files of `posekit eval --save-results`
//! compared, as evo's `evo_res`: a table of every run's statistics and a picture of
//! their error curves and statistics side by side.

use super::output::{comparison_table, stats_json};
use crate::out::{self, JSON_VERSION};
use crate::plot;
use crate::Failure;
use clap::Args;
use posekit_traj::Stats;
use serde_json::{json, Value};
use std::path::PathBuf;

const AFTER_HELP: &str = "\
Each RESULTS file is what `posekit eval ... --save-results FILE` wrote (one run, or
several when eval got several estimates). The table has one row per run: its label (the
estimate's path, or with --use-filenames the results file's name) and rmse, mean,
median, std, min, max and sse. Runs of different metrics, pose relations or units are
refused (their numbers do not compare); runs against different references get a warning.

--plot OUT.png or OUT.svg draws the runs' error curves over time (or index) and their
rmse, mean, median and std as grouped bars.
--json prints {posekit_json: 1, command: \"res\", title, unit, runs: [{label, file,
estimate, reference, stats}]}.

Examples:
  posekit eval ape gt.tum a.tum --align se3 --save-results a.json
  posekit eval ape gt.tum b.tum --align se3 --save-results b.json
  posekit res a.json b.json --plot compare.png";

/// The options of `posekit res`.
#[derive(Debug, Args)]
#[command(after_long_help = AFTER_HELP)]
pub struct ResArgs {
    /// Results files of `posekit eval --save-results`.
    #[arg(value_name = "RESULTS", required = true, num_args = 1..)]
    files: Vec<PathBuf>,

    /// Label the runs by their results file's name instead of the estimate's path.
    #[arg(long)]
    use_filenames: bool,

    /// Sort the rows by this statistic (rmse, mean, median, std, min, max, sse), smallest
    /// first.
    #[arg(long, value_name = "STAT")]
    sort_by: Option<String>,

    /// Draw the comparison to OUT.png or OUT.svg.
    #[arg(long, value_name = "OUT")]
    plot: Option<PathBuf>,

    /// Print the table as JSON.
    #[arg(long)]
    json: bool,
}

/// One run of a results file.
struct Run {
    label: String,
    file: String,
    doc: Value,
    stats: Stats,
}

fn number(v: &Value, what: &str, file: &str) -> Result<f64, Failure> {
    v.as_f64()
        .ok_or_else(|| Failure::Input(format!("{file}: {what} is not a number")))
}

fn runs_of(path: &PathBuf, use_filenames: bool) -> Result<Vec<Run>, Failure> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| Failure::Io(format!("cannot read {file}: {e}")))?;
    let doc: Value = serde_json::from_str(&text)
        .map_err(|e| Failure::Input(format!("{file}: not a posekit results file (JSON: {e})")))?;
    let docs = match doc.get("runs").and_then(Value::as_array) {
        Some(runs) => runs.clone(),
        None => vec![doc],
    };
    let mut out = Vec::new();
    for (k, d) in docs.into_iter().enumerate() {
        if d.get("command").and_then(Value::as_str) != Some("eval") || d.get("stats").is_none() {
            return Err(Failure::Input(format!(
                "{file}: not a results file of posekit eval (no eval stats)"
            )));
        }
        let s = &d["stats"];
        let stats = Stats {
            rmse: number(&s["rmse"], "rmse", &file)?,
            mean: number(&s["mean"], "mean", &file)?,
            median: number(&s["median"], "median", &file)?,
            std: number(&s["std"], "std", &file)?,
            min: number(&s["min"], "min", &file)?,
            max: number(&s["max"], "max", &file)?,
            sse: number(&s["sse"], "sse", &file)?,
        };
        let stem = path
            .file_stem()
            .map_or(file.clone(), |s| s.to_string_lossy().into_owned());
        let label = if use_filenames {
            if k == 0 {
                stem
            } else {
                format!("{stem}#{k}")
            }
        } else {
            d["estimate"]["path"].as_str().unwrap_or(&stem).to_owned()
        };
        out.push(Run {
            label,
            file: file.clone(),
            doc: d,
            stats,
        });
    }
    Ok(out)
}

/// Runs `posekit res`.
///
/// # Errors
/// [`Failure::Io`] for a file that cannot be read, [`Failure::Input`] for one that is not
/// a results file or runs that do not compare.
pub fn run(args: &ResArgs) -> Result<(), Failure> {
    if let Some(p) = &args.plot {
        plot::check_extension(p)?;
    }
    let mut runs = Vec::new();
    for f in &args.files {
        runs.extend(runs_of(f, args.use_filenames)?);
    }
    let key = |r: &Run| {
        (
            r.doc["metric"].as_str().unwrap_or("").to_owned(),
            r.doc["pose_relation"].as_str().unwrap_or("").to_owned(),
            r.doc["unit"].as_str().unwrap_or("").to_owned(),
        )
    };
    let first = key(&runs[0]);
    if let Some(r) = runs.iter().find(|r| key(r) != first) {
        return Err(Failure::Input(format!(
            "{} ({} {} in {}) does not compare with {} ({} {} in {})",
            r.file,
            key(r).0,
            key(r).1,
            key(r).2,
            runs[0].file,
            first.0,
            first.1,
            first.2
        )));
    }
    let reference = runs[0].doc["reference"]["path"].clone();
    for r in &runs {
        if r.doc["reference"]["path"] != reference {
            eprintln!(
                "warning: {} was evaluated against {}, {} against {}",
                r.file, r.doc["reference"]["path"], runs[0].file, reference
            );
        }
    }
    if let Some(stat) = &args.sort_by {
        if runs[0].stats.get(stat).is_none() {
            return Err(Failure::Input(format!(
                "--sort-by {stat}: expected one of {}",
                Stats::NAMES.join(", ")
            )));
        }
        runs.sort_by(|a, b| {
            a.stats
                .get(stat)
                .unwrap_or(f64::NAN)
                .total_cmp(&b.stats.get(stat).unwrap_or(f64::NAN))
        });
    }
    // The metric's line of the title (the alignment may differ between runs).
    let title = runs[0].doc["title"]
        .as_str()
        .unwrap_or("")
        .lines()
        .next()
        .unwrap_or("")
        .to_owned();
    let unit = runs[0].doc["unit"].as_str().unwrap_or("").to_owned();
    if let Some(p) = &args.plot {
        draw(p, &runs, &title, &unit)?;
    }
    if args.json {
        return out::print_json(&json!({
            "posekit_json": JSON_VERSION,
            "command": "res",
            "title": title,
            "unit": unit,
            "runs": runs.iter().map(|r| json!({
                "label": r.label,
                "file": r.file,
                "estimate": r.doc["estimate"]["path"],
                "reference": r.doc["reference"]["path"],
                "stats": stats_json(&r.stats),
            })).collect::<Vec<_>>(),
        }));
    }
    let rows: Vec<(String, Stats)> = runs.iter().map(|r| (r.label.clone(), r.stats)).collect();
    out::print_stdout(&format!("{title}\n\n{}", comparison_table(&rows)))
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .map(|a| a.iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect())
        .unwrap_or_default()
}

fn draw(path: &std::path::Path, runs: &[Run], title: &str, unit: &str) -> Result<(), Failure> {
    let curves: Vec<plot::ResCurve> = runs
        .iter()
        .map(|r| {
            let errors = floats(&r.doc["errors"]);
            let x = match r.doc["times"].as_array() {
                Some(_) => floats(&r.doc["times"]),
                None => (0..errors.len()).map(|i| i as f64).collect(),
            };
            plot::ResCurve {
                label: r.label.clone(),
                x,
                errors,
                stats: r.stats,
            }
        })
        .collect();
    let timed = runs.iter().all(|r| r.doc["times"].is_array());
    plot::draw_res(path, &title.replace('\n', " "), unit, timed, &curves)
}
