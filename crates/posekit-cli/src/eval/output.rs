//! What `posekit eval` prints: evo's text, the JSON document (also the results file of
//! `--save-results`), and the picture.

use super::args::{EvalArgs, MetricArg};
use crate::out::{json_f64, JSON_VERSION};
use crate::plot;
use crate::Failure;
use posekit::Vector3;
use posekit_traj::{DeltaUnit, Evaluation, MatchBy, Metric, Stats, Trajectory};
use serde_json::{json, Value};
use std::fmt::Write as _;
use std::path::Path;

fn file_json(t: &Trajectory) -> Value {
    json!({"path": t.name, "format": t.format.to_string(), "poses": t.entries.len()})
}

fn floats(v: &[f64]) -> Value {
    Value::Array(v.iter().copied().map(json_f64).collect())
}

fn points(v: &[Vector3]) -> Value {
    Value::Array(
        v.iter()
            .map(|p| Value::Array(p.to_array().map(json_f64).to_vec()))
            .collect(),
    )
}

/// The statistics as a JSON object.
pub fn stats_json(s: &Stats) -> Value {
    json!({
        "rmse": json_f64(s.rmse),
        "mean": json_f64(s.mean),
        "median": json_f64(s.median),
        "std": json_f64(s.std),
        "min": json_f64(s.min),
        "max": json_f64(s.max),
        "sse": json_f64(s.sse),
    })
}

/// One run's JSON object (with the matched positions for a results file).
fn run_json(
    args: &EvalArgs,
    gt: &Trajectory,
    est: &Trajectory,
    r: &Evaluation,
    positions: bool,
) -> Value {
    let alignment = r.alignment.map_or(Value::Null, |a| {
        json!({
            "rotation_xyzw": a.rotation.to_array().map(json_f64),
            "translation": a.translation.to_array().map(json_f64),
            "scale": json_f64(a.scale),
        })
    });
    let stamped = r.matching == MatchBy::Timestamp;
    let relation = args.pose_relation;
    let mut doc = json!({
        "posekit_json": JSON_VERSION,
        "command": "eval",
        "metric": match args.metric {
            MetricArg::Ape => "ape",
            MetricArg::Rpe => "rpe",
            MetricArg::Kitti => "kitti",
        },
        "title": r.title,
        "pose_relation": if args.metric == MetricArg::Kitti { Value::Null } else { json!(relation.name()) },
        "unit": if args.metric == MetricArg::Kitti { "%" } else { relation.unit() },
        "align": args.align.name(),
        "n_to_align": args.n_to_align,
        "matrices": match args.matrices {
            super::args::MatricesArg::Nearest => "nearest",
            super::args::MatricesArg::AsWritten => "as-written",
        },
        "alignment": alignment,
        "reference": file_json(gt),
        "estimate": file_json(est),
        "matching": {
            "by": r.matching.name(),
            "matched": r.matched,
            "sync": if stamped { json!(args.sync.name()) } else { Value::Null },
            "t_max_diff": if stamped { json_f64(args.t_max_diff) } else { Value::Null },
            "t_offset": if stamped { json_f64(args.t_offset) } else { Value::Null },
        },
        "stats": stats_json(&r.stats),
        "errors": floats(&r.errors),
        "times": r.seconds_from_start.as_deref().map_or(Value::Null, floats),
        "timestamps": r.timestamps.as_deref().map_or(Value::Null, floats),
        "distances": floats(&r.distances_from_start),
        "indices": r.indices,
        "warnings": r.warnings,
    });
    let Value::Object(map) = &mut doc else {
        return doc;
    };
    if let (Some(pairs), Ok(Metric::Rpe(o))) =
        (&r.pairs, args.options().as_ref().map(|o| &o.metric))
    {
        let delta = if o.unit == DeltaUnit::Frames {
            json!(o.delta as u64)
        } else {
            json_f64(o.delta)
        };
        map.insert(
            "rpe".to_owned(),
            json!({
                "delta": delta,
                "delta_unit": o.unit.name(),
                "delta_tol": json_f64(o.delta_tol),
                "all_pairs": o.all_pairs,
                "pairs_from_reference": o.pairs_from_reference,
                "pairs": pairs.len(),
            }),
        );
    }
    if let Some(k) = &r.kitti {
        map.insert(
            "kitti".to_owned(),
            json!({
                "translation_percent": json_f64(k.translation_percent),
                "rotation_deg_per_m": json_f64(k.rotation_deg_per_m),
                "per_length": k.per_length.iter().map(|l| json!({
                    "length": json_f64(l.length),
                    "count": l.count,
                    "translation_percent": json_f64(l.translation_percent),
                    "rotation_deg_per_m": json_f64(l.rotation_deg_per_m),
                })).collect::<Vec<_>>(),
            }),
        );
    }
    if positions {
        map.insert(
            "reference_positions".to_owned(),
            points(&r.reference_positions),
        );
        map.insert(
            "estimate_positions".to_owned(),
            points(&r.estimate_positions),
        );
    }
    doc
}

/// The JSON document of all runs: one run's object, or `{posekit_json, command, runs}`.
pub fn results_json(
    args: &EvalArgs,
    gt: &Trajectory,
    runs: &[(Trajectory, Evaluation)],
    positions: bool,
) -> Value {
    let mut objects: Vec<Value> = runs
        .iter()
        .map(|(est, r)| run_json(args, gt, est, r, positions))
        .collect();
    if objects.len() == 1 {
        return objects.remove(0);
    }
    json!({"posekit_json": JSON_VERSION, "command": "eval", "runs": objects})
}

/// evo's text for each run; with several, a comparison table after them.
pub fn text(args: &EvalArgs, gt: &Trajectory, runs: &[(Trajectory, Evaluation)]) -> String {
    let mut s = String::new();
    for (k, (est, r)) in runs.iter().enumerate() {
        if k > 0 {
            s.push('\n');
        }
        let _ = writeln!(s, "{}", r.title);
        let _ = writeln!(
            s,
            "reference  {} ({}, {} poses)",
            gt.name,
            gt.format,
            gt.entries.len()
        );
        let _ = writeln!(
            s,
            "estimate   {} ({}, {} poses)",
            est.name,
            est.format,
            est.entries.len()
        );
        let how = match r.matching {
            MatchBy::Timestamp => format!(
                "by timestamp (max diff {} s, offset {} s{})",
                args.t_max_diff,
                args.t_offset,
                match args.sync {
                    posekit_traj::SyncMethod::Nearest => String::new(),
                    m => format!(", {m}"),
                }
            ),
            MatchBy::Id => "by vertex id".to_owned(),
            MatchBy::Index => "by index".to_owned(),
        };
        let _ = writeln!(s, "matched    {} poses {how}", r.matched);
        if let Some(pairs) = &r.pairs {
            let _ = writeln!(s, "pairs      {}", pairs.len());
        }
        if let Some(a) = r.alignment {
            let q = a.rotation.to_array();
            let t = a.translation.to_array();
            let _ = writeln!(
                s,
                "alignment  rotation (xyzw) [{:.6}, {:.6}, {:.6}, {:.6}], translation [{:.6}, \
                 {:.6}, {:.6}], scale {:.6}",
                q[0], q[1], q[2], q[3], t[0], t[1], t[2], a.scale
            );
        }
        if let Some(k) = &r.kitti {
            let _ = writeln!(
                s,
                "kitti      translation {:.6} %, rotation {:.6} deg/m over {} sub-trajectories",
                k.translation_percent,
                k.rotation_deg_per_m,
                k.segments.len()
            );
            for l in &k.per_length {
                let _ = writeln!(
                    s,
                    "  {:>8}  {:>5} x  {:.6} %  {:.6} deg/m",
                    posekit_traj::evaluate::python_float(l.length, true),
                    l.count,
                    l.translation_percent,
                    l.rotation_deg_per_m
                );
            }
        }
        s.push('\n');
        for name in Stats::NAMES {
            let v = r.stats.get(name).unwrap_or(f64::NAN);
            let _ = writeln!(s, "{name:>10}\t{v:.6}");
        }
    }
    if runs.len() > 1 {
        let rows: Vec<(String, Stats)> = runs
            .iter()
            .map(|(e, r)| (e.name.clone(), r.stats))
            .collect();
        s.push('\n');
        s.push_str(&comparison_table(&rows));
    }
    s
}

/// A table of runs (rows) by statistics (columns), aligned for a terminal.
pub fn comparison_table(rows: &[(String, Stats)]) -> String {
    let width = rows
        .iter()
        .map(|(n, _)| n.chars().count())
        .max()
        .unwrap_or(0)
        .max(8);
    let mut s = String::new();
    let _ = write!(s, "{:<width$}", "estimate");
    for name in ["rmse", "mean", "median", "std", "min", "max", "sse"] {
        let _ = write!(s, "  {name:>12}");
    }
    s.push('\n');
    for (label, st) in rows {
        let _ = write!(s, "{label:<width$}");
        for name in ["rmse", "mean", "median", "std", "min", "max", "sse"] {
            let _ = write!(s, "  {:>12.6}", st.get(name).unwrap_or(f64::NAN));
        }
        s.push('\n');
    }
    s
}

/// Draws `--plot`.
pub fn draw(
    path: &Path,
    args: &EvalArgs,
    gt: &Trajectory,
    runs: &[(Trajectory, Evaluation)],
) -> Result<(), Failure> {
    let Some((_, first)) = runs.first() else {
        return Ok(());
    };
    let (metric, relation, unit) = match args.metric {
        MetricArg::Ape => ("APE", args.pose_relation.name(), args.pose_relation.unit()),
        MetricArg::Rpe => ("RPE", args.pose_relation.name(), args.pose_relation.unit()),
        MetricArg::Kitti => ("KITTI", "translational error", "%"),
    };
    let figure = plot::EvalFigure {
        title: first.title.replace('\n', " "),
        error_label: format!("{metric} {relation} ({unit})"),
        reference: &first.reference_positions,
        reference_name: &gt.name,
        runs: runs
            .iter()
            .map(|(est, r)| plot::EvalRun {
                name: &est.name,
                times: r.seconds_from_start.as_deref(),
                indices: &r.indices,
                errors: &r.errors,
                rmse: r.stats.rmse,
                mean: r.stats.mean,
                median: r.stats.median,
                positions: &r.estimate_positions,
            })
            .collect(),
        plane: args.plot_plane,
    };
    plot::draw_eval(path, &figure)
}
