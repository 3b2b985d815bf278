//! posekit-traj against evo 1.38 on evo's own test data (tests/data/evo/, SOURCES.md
//! there): every case of `tests/data/evo_expected.json`, which the committed script
//! `tests/data/evo_reference.py` computed with evo itself, must agree to 1e-9 relative on
//! every statistic and every per-pose error; the KITTI metric must agree with the
//! script's transcription of the KITTI devkit.

use posekit_traj::filter::Plane;
use posekit_traj::format::{read_path, ReadSettings};
use posekit_traj::kitti::KittiOptions;
use posekit_traj::{
    evaluate, AlignMethod, DeltaUnit, EvalOptions, Evaluation, FormatChoice, Metric, PoseFormat,
    PoseRelation, RotationInput, RpeOptions, SyncMethod, SyncOptions, Trajectory,
};
use serde_json::Value;
use std::collections::HashMap;
use std::path::Path;

const EXPECTED: &str = include_str!("data/evo_expected.json");

/// |got − want| ≤ 1e-9 |want| (and 1e-15 absolute, for exact zeros).
fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-9 * want.abs() + 1e-15
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is a number"))
}

fn data(file: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/evo")
        .join(file)
}

fn read(file: &str, format: PoseFormat) -> Trajectory {
    read_path(
        &data(file),
        FormatChoice::Fixed(format),
        &ReadSettings::default(),
    )
    .unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The reference and the estimate of a data set, and how its matrices are used: evo uses
/// KITTI's as written.
fn dataset(name: &str) -> (Trajectory, Trajectory, RotationInput) {
    match name {
        "tum" => (
            read("fr2_desk_groundtruth.txt", PoseFormat::Tum),
            read("fr2_desk_ORB.txt", PoseFormat::Tum),
            RotationInput::Nearest,
        ),
        "kitti" => (
            read("KITTI_00_gt.txt", PoseFormat::Kitti),
            read("KITTI_00_ORB.txt", PoseFormat::Kitti),
            RotationInput::AsWritten,
        ),
        "euroc" => (
            read("V102_groundtruth.csv", PoseFormat::Euroc),
            read("V102.txt", PoseFormat::Tum),
            RotationInput::Nearest,
        ),
        other => panic!("unknown data set {other}"),
    }
}

fn options(case: &Value, rotations: RotationInput) -> EvalOptions {
    let o = &case["options"];
    let text = |k: &str, default: &str| {
        o.get(k)
            .and_then(Value::as_str)
            .unwrap_or(default)
            .to_owned()
    };
    let float = |k: &str| o.get(k).and_then(Value::as_f64);
    let flag = |k: &str| o.get(k).and_then(Value::as_bool).unwrap_or(false);
    let count = |k: &str| o.get(k).and_then(Value::as_u64).map(|n| n as usize);
    let metric = match case["metric"].as_str().unwrap() {
        "ape" => Metric::Ape,
        "rpe" => Metric::Rpe(RpeOptions {
            delta: float("delta").unwrap_or(1.0),
            unit: text("delta_unit", "frames").parse::<DeltaUnit>().unwrap(),
            delta_tol: float("delta_tol").unwrap_or(0.1),
            all_pairs: flag("all_pairs"),
            pairs_from_reference: flag("pairs_from_reference"),
        }),
        other => panic!("unknown metric {other}"),
    };
    EvalOptions {
        metric,
        relation: text("relation", "trans").parse::<PoseRelation>().unwrap(),
        align: text("align", "none").parse::<AlignMethod>().unwrap(),
        n_to_align: count("n_to_align"),
        sync: SyncOptions {
            method: text("sync", "nearest").parse::<SyncMethod>().unwrap(),
            max_diff: float("t_max_diff").unwrap_or(0.01),
            offset: float("t_offset").unwrap_or(0.0),
            t_start: float("t_start"),
            t_end: float("t_end"),
        },
        downsample: count("downsample"),
        motion_filter: o.get("motion_filter").map(|v| (num(&v[0]), num(&v[1]))),
        project_to_plane: o
            .get("project_to_plane")
            .and_then(Value::as_str)
            .map(|p| p.parse::<Plane>().unwrap()),
        rotations,
    }
}

/// The largest relative difference seen, |got − want| / |want| (want ≠ 0).
fn worst(worst: &mut (f64, String), got: f64, want: f64, what: String) {
    if want != 0.0 {
        let rel = (got - want).abs() / want.abs();
        if rel > worst.0 {
            *worst = (rel, what);
        }
    }
}

fn check(name: &str, got: &Evaluation, case: &Value, seen: &mut (f64, String)) {
    assert_eq!(
        got.matched as u64,
        case["matched"].as_u64().unwrap(),
        "{name}: matched poses"
    );
    assert_eq!(
        got.errors.len() as u64,
        case["count"].as_u64().unwrap(),
        "{name}: number of errors"
    );
    assert_eq!(got.title, case["title"].as_str().unwrap(), "{name}: title");
    for (stat, want) in case["stats"].as_object().expect("stats") {
        let g = got.stats.get(stat).unwrap_or_else(|| panic!("{stat}"));
        assert!(
            close(g, num(want)),
            "{name}: {stat} = {g:e}, evo {}",
            num(want)
        );
        worst(seen, g, num(want), format!("{name}: {stat}"));
    }
    let want = case["errors"].as_array().expect("errors");
    assert_eq!(want.len(), got.errors.len(), "{name}");
    for (i, (g, w)) in got.errors.iter().zip(want).enumerate() {
        assert!(
            close(*g, num(w)),
            "{name}: error {i}: {g:e} vs evo {}",
            num(w)
        );
        worst(seen, *g, num(w), format!("{name}: error {i}"));
    }
}

#[test]
fn every_case_agrees_with_evo_to_1e9() {
    let doc: Value = serde_json::from_str(EXPECTED).expect("evo_expected.json parses");
    assert!(doc["evo_version"].as_str().unwrap().contains("1.38"));
    let cases = doc["cases"].as_array().expect("cases");
    assert!(
        cases.len() >= 50,
        "the reference has all its cases: {}",
        cases.len()
    );
    let mut loaded: HashMap<String, (Trajectory, Trajectory, RotationInput)> = HashMap::new();
    let mut by_dataset: HashMap<String, usize> = HashMap::new();
    let mut seen = (0.0, String::new());
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let ds = case["dataset"].as_str().expect("dataset");
        let (gt, est, rotations) = loaded.entry(ds.to_owned()).or_insert_with(|| dataset(ds));
        let got =
            evaluate(gt, est, &options(case, *rotations)).unwrap_or_else(|e| panic!("{name}: {e}"));
        check(name, &got, case, &mut seen);
        *by_dataset.entry(ds.to_owned()).or_default() += 1;
    }
    eprintln!(
        "largest relative difference from evo: {:.2e} ({})",
        seen.0, seen.1
    );
    for ds in ["tum", "kitti", "euroc"] {
        assert!(
            by_dataset.get(ds).copied().unwrap_or(0) >= 5,
            "{ds}: {by_dataset:?}"
        );
    }
}

#[test]
fn kitti_matrices_used_as_written_are_what_makes_evo_exact() {
    // KITTI 00's ground truth is printed with 7 digits: its matrices are off SO(3) by
    // ~1e-7, which ‖R_E − I‖ sees directly: with the matrices projected it differs from
    // evo's beyond 1e-9 — but by little. (The rotation angle hardly changes: it is
    // that of the nearest rotation either way.)
    let doc: Value = serde_json::from_str(EXPECTED).unwrap();
    let case = doc["cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "kitti ape rot-part se3")
        .expect("the case");
    let (gt, est, _) = dataset("kitti");
    let nearest = evaluate(&gt, &est, &options(case, RotationInput::Nearest)).unwrap();
    let want = num(&case["stats"]["rmse"]);
    let rel = (nearest.stats.rmse - want).abs() / want;
    assert!(rel > 1e-9 && rel < 1e-3, "relative difference {rel:e}");
}

#[test]
fn the_kitti_metric_is_the_devkits() {
    let doc: Value = serde_json::from_str(EXPECTED).unwrap();
    let want = &doc["kitti_devkit"];
    let (gt, est, _) = dataset("kitti");
    let options = EvalOptions {
        metric: Metric::Kitti(KittiOptions::default()),
        rotations: RotationInput::AsWritten,
        ..EvalOptions::default()
    };
    let got = evaluate(&gt, &est, &options).unwrap();
    let k = got.kitti.as_ref().expect("the KITTI result");
    assert_eq!(k.segments.len() as u64, want["segments"].as_u64().unwrap());
    assert!(
        close(k.translation_percent, num(&want["translation_percent"])),
        "{}",
        k.translation_percent
    );
    assert!(
        close(k.rotation_deg_per_m, num(&want["rotation_deg_per_m"])),
        "{}",
        k.rotation_deg_per_m
    );
    let per_length = want["per_length"].as_array().unwrap();
    assert_eq!(k.per_length.len(), per_length.len());
    for (g, w) in k.per_length.iter().zip(per_length) {
        assert_eq!(g.length, num(&w["length"]));
        assert_eq!(g.count as u64, w["count"].as_u64().unwrap());
        assert!(
            close(g.translation_percent, num(&w["translation_percent"])),
            "{g:?}"
        );
        assert!(
            close(g.rotation_deg_per_m, num(&w["rotation_deg_per_m"])),
            "{g:?}"
        );
    }
    for (i, (s, w)) in k
        .segments
        .iter()
        .zip(want["segment_translation_percent"].as_array().unwrap())
        .enumerate()
    {
        assert_eq!(s.first as u64, want["segment_first"][i].as_u64().unwrap());
        assert_eq!(s.last as u64, want["segment_last"][i].as_u64().unwrap());
        assert!(close(s.translation_error * 100.0, num(w)), "segment {i}");
    }
    assert_eq!(got.errors.len(), k.segments.len());
    // The KITTI leaderboard's ORB-SLAM2 (stereo) on 00 is about 0.7 %; this monocular-
    // scale estimate is worse but of that order.
    assert!(k.translation_percent > 0.1 && k.translation_percent < 10.0);
}
