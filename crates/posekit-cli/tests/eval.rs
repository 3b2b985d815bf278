//! `posekit eval`, run as a process on the shipped example trajectories.
//!
//! The expected APE/RPE numbers come from evo itself (PyPI `evo`), computed by the
//! committed script `tests/data/evo_reference.py` on the same files and stored in
//! `tests/data/evo_expected.json`; none is copied from posekit's output.

mod common;

use common::{fails, json, ok, posekit, stderr, temp_file};
use serde_json::Value;

const EXPECTED: &str = include_str!("data/evo_expected.json");

fn close(got: f64, want: f64) -> bool {
    (got - want).abs() <= 1e-9 * want.abs().max(1.0)
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("{v} is a number"))
}

#[test]
fn evo_values_are_reproduced_to_1e9() {
    let doc: Value = serde_json::from_str(EXPECTED).expect("evo_expected.json parses");
    let cases = doc["cases"].as_array().expect("cases");
    assert!(cases.len() >= 20, "the reference has all its cases");
    for case in cases {
        let name = case["name"].as_str().expect("name");
        let mut args: Vec<&str> = vec!["eval"];
        args.extend(
            case["posekit_args"]
                .as_array()
                .expect("args")
                .iter()
                .map(|a| a.as_str().expect("string arg")),
        );
        args.push("--json");
        let got = json(&posekit(&args, ""));
        assert_eq!(
            got["matching"]["matched"], case["matched"],
            "{name}: matched poses"
        );
        assert_eq!(
            got["errors"].as_array().expect("errors").len() as u64,
            case["count"].as_u64().expect("count"),
            "{name}: number of errors"
        );
        assert_eq!(got["title"], case["title"], "{name}: title");
        for (stat, want) in case["stats"].as_object().expect("stats") {
            let (g, w) = (num(&got["stats"][stat]), num(want));
            assert!(close(g, w), "{name}: {stat} = {g:e}, evo {w:e}");
        }
        if let Some(want) = case.get("errors") {
            for (i, (g, w)) in got["errors"]
                .as_array()
                .expect("errors")
                .iter()
                .zip(want.as_array().expect("errors"))
                .enumerate()
            {
                assert!(close(num(g), num(w)), "{name}: error {i}: {g} vs evo {w}");
            }
        }
    }
}

#[test]
fn json_layout() {
    let ape = json(&posekit(
        &[
            "eval",
            "ape",
            "examples/traj_gt.tum",
            "examples/traj_est.tum",
            "--align",
            "sim3",
            "--json",
        ],
        "",
    ));
    assert_eq!(ape["posekit_json"], 1);
    assert_eq!(ape["command"], "eval");
    assert_eq!(ape["metric"], "ape");
    assert_eq!(ape["pose_relation"], "trans");
    assert_eq!(ape["unit"], "m");
    assert_eq!(ape["align"], "sim3");
    assert_eq!(ape["reference"]["format"], "tum");
    assert_eq!(ape["reference"]["poses"], 300);
    assert_eq!(ape["estimate"]["poses"], 153);
    assert_eq!(ape["matching"]["by"], "timestamp");
    assert_eq!(ape["matching"]["t_max_diff"], 0.01);
    assert!(ape.get("rpe").is_none());
    // The example estimate was made at scale 0.75: the alignment undoes about that.
    let scale = num(&ape["alignment"]["scale"]);
    assert!((scale - 1.0 / 0.75).abs() < 0.01, "{scale}");
    let n = ape["errors"].as_array().unwrap().len();
    assert_eq!(ape["times"].as_array().unwrap().len(), n);
    assert_eq!(ape["indices"].as_array().unwrap().len(), n);
    assert_eq!(ape["times"][0], 0.0);

    let rpe = json(&posekit(
        &[
            "eval",
            "rpe",
            "examples/traj_gt.kitti",
            "examples/traj_est.kitti",
            "--delta",
            "10",
            "--all-pairs",
            "--json",
        ],
        "",
    ));
    assert_eq!(rpe["rpe"]["delta"], 10);
    assert_eq!(rpe["rpe"]["all_pairs"], true);
    assert_eq!(rpe["rpe"]["pairs"], 140);
    assert_eq!(rpe["matching"]["by"], "index");
    assert_eq!(rpe["matching"]["t_max_diff"], Value::Null);
    assert_eq!(rpe["times"], Value::Null);
    assert_eq!(rpe["alignment"], Value::Null);
    assert_eq!(rpe["indices"][0], 10);
}

#[test]
fn a_known_similarity_is_undone_exactly() {
    // est = 2·R·gt + t with R a quarter turn about z: sim3 alignment leaves no error,
    // se3 alignment leaves the scale error, and the RPE rotation error is zero.
    let dir = tempfile::tempdir().unwrap();
    let mut gt = String::new();
    let mut est = String::new();
    let h = std::f64::consts::FRAC_1_SQRT_2;
    for k in 0..20 {
        let t = f64::from(k);
        let (x, y, z) = (t, (t * 0.7).sin() * 3.0, (t * 0.3).cos());
        gt.push_str(&format!("{t} {x} {y} {z} 0 0 0 1\n"));
        // R (x, y, z) = (−y, x, z); orientation R·I = R.
        est.push_str(&format!(
            "{} {} {} {} 0 0 {h} {h}\n",
            t + 0.001,
            -2.0 * y + 5.0,
            2.0 * x - 1.0,
            2.0 * z + 3.0
        ));
    }
    let gt = temp_file(dir.path(), "gt.tum", &gt);
    let est = temp_file(dir.path(), "est.tum", &est);
    let run = |extra: &[&str]| {
        let mut args = vec!["eval", extra[0], &gt, &est, "--json"];
        args.extend(&extra[1..]);
        json(&posekit(&args, ""))
    };
    let sim3 = run(&["ape", "--align", "sim3"]);
    assert!(num(&sim3["stats"]["max"]) < 1e-12, "{}", sim3["stats"]);
    assert!((num(&sim3["alignment"]["scale"]) - 0.5).abs() < 1e-14);
    let rot = run(&["ape", "--align", "sim3", "--pose-relation", "rot-deg"]);
    assert!(num(&rot["stats"]["max"]) < 1e-10, "{}", rot["stats"]);
    let se3 = run(&["ape", "--align", "se3"]);
    assert!(num(&se3["stats"]["max"]) > 1.0);
    let rpe = run(&["rpe", "--pose-relation", "full"]);
    assert!(num(&rpe["stats"]["max"]) > 0.5); // unaligned: the scale shows in translation
    let rpe = run(&["rpe", "--pose-relation", "rot-rad"]);
    assert!(num(&rpe["stats"]["max"]) < 1e-12);
    // Too tight a tolerance: nothing matches.
    let err = fails(
        &posekit(&["eval", "ape", &gt, &est, "--t-max-diff", "0.0005"], ""),
        2,
    );
    assert!(err.contains("found no matching timestamps"), "{err}");
    // An offset brings them back.
    let out = json(&posekit(
        &[
            "eval",
            "ape",
            &gt,
            &est,
            "--t-max-diff",
            "0.0005",
            "--t-offset",
            "-0.001",
            "--json",
        ],
        "",
    ));
    assert_eq!(out["matching"]["matched"], 20);
}

#[test]
fn plots_are_written_whole() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("ape.png");
    let svg = dir.path().join("rpe.svg");
    ok(&posekit(
        &[
            "eval",
            "ape",
            "examples/traj_gt.tum",
            "examples/traj_est.tum",
            "--align",
            "se3",
            "--plot",
            png.to_str().unwrap(),
        ],
        "",
    ));
    let bytes = std::fs::read(&png).unwrap();
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
    assert!(bytes.len() > 10_000);
    ok(&posekit(
        &[
            "eval",
            "rpe",
            "examples/traj_gt.kitti",
            "examples/traj_est.kitti",
            "--plot",
            svg.to_str().unwrap(),
        ],
        "",
    ));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert!(text.contains("RPE w.r.t. translation part"));
    // Nothing else (no temporary file) is left in the directory.
    let names: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert_eq!(names.len(), 2, "{names:?}");
    // Another extension is refused before any work, and nothing is written.
    let bad = dir.path().join("ape.jpg");
    let err = fails(
        &posekit(
            &[
                "eval",
                "ape",
                "examples/traj_gt.tum",
                "examples/traj_est.tum",
                "--plot",
                bad.to_str().unwrap(),
            ],
            "",
        ),
        2,
    );
    assert!(
        err.contains("expected a file name ending in .png or .svg"),
        "{err}"
    );
    assert!(!bad.exists());
    // A directory that does not exist: an I/O error.
    let missing = dir.path().join("no/such/dir/x.png");
    let err = fails(
        &posekit(
            &[
                "eval",
                "ape",
                "examples/traj_gt.tum",
                "examples/traj_est.tum",
                "--plot",
                missing.to_str().unwrap(),
            ],
            "",
        ),
        1,
    );
    assert!(err.contains("cannot create"), "{err}");
}

#[test]
fn errors_name_the_file_and_line_with_exit_codes() {
    let dir = tempfile::tempdir().unwrap();
    let gt = "examples/traj_gt.tum";
    // A missing file: exit 1.
    let err = fails(&posekit(&["eval", "ape", gt, "no/such.tum"], ""), 1);
    assert!(err.starts_with("error: cannot read no/such.tum:"), "{err}");
    // A bad line: exit 2, file:line: what was expected.
    let bad = temp_file(
        dir.path(),
        "bad.tum",
        "# header\n0 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 1\n",
    );
    let err = fails(&posekit(&["eval", "ape", gt, &bad], ""), 2);
    assert_eq!(
        err.trim_end(),
        format!(
            "error: {bad}:4: expected 8 values for tum (timestamp tx ty tz qx qy qz qw), found 7"
        )
    );
    let bad = temp_file(dir.path(), "bad2.tum", "0 0 0 0 0 0 0 1\n1 0 0 z 0 0 0 1\n");
    let err = fails(&posekit(&["eval", "ape", gt, &bad], ""), 2);
    assert!(
        err.contains(&format!("{bad}:2: 'z' is not a number (column 4)")),
        "{err}"
    );
    // A format that cannot be told.
    let odd = temp_file(dir.path(), "odd.txt", "1 2 3\n");
    let err = fails(&posekit(&["eval", "ape", &odd, &odd], ""), 2);
    assert!(
        err.contains(&format!("{odd}:1: cannot tell the format")),
        "{err}"
    );
    // KITTI files of different lengths.
    let short = temp_file(dir.path(), "short.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n");
    let err = fails(
        &posekit(&["eval", "ape", "examples/traj_gt.kitti", &short], ""),
        2,
    );
    assert!(
        err.contains("matched by index, so the counts must be equal"),
        "{err}"
    );
    // RPE without pairs.
    let err = fails(
        &posekit(
            &[
                "eval",
                "rpe",
                "examples/traj_gt.kitti",
                "examples/traj_est.kitti",
                "--delta",
                "150",
            ],
            "",
        ),
        2,
    );
    assert!(
        err.contains("produced no pairs among 150 matched poses"),
        "{err}"
    );
    // Collinear positions: no alignment.
    let line: String = (0..5).map(|k| format!("{k} {k} 0 0 0 0 0 1\n")).collect();
    let line = temp_file(dir.path(), "line.tum", &line);
    let err = fails(
        &posekit(&["eval", "ape", &line, &line, "--align", "se3"], ""),
        2,
    );
    assert!(
        err.contains("Umeyama alignment of 5 matched positions failed"),
        "{err}"
    );
    // A bad command line is exit 2 as well.
    let o = posekit(&["eval", "ape", gt, gt, "--format", "csv"], "");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = posekit(&["eval", "xyz", gt, gt], "");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
}

#[test]
fn text_output_looks_like_evo() {
    let out = ok(&posekit(
        &[
            "eval",
            "ape",
            "examples/traj_gt.g2o",
            "examples/traj_est.g2o",
            "--align",
            "se3",
        ],
        "",
    ));
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("APE w.r.t. translation part (m)"));
    assert_eq!(lines.next(), Some("(with SE(3) Umeyama alignment)"));
    assert!(out.contains("matched    129 poses by vertex id"), "{out}");
    for stat in ["max", "mean", "median", "min", "rmse", "sse", "std"] {
        assert!(
            out.lines()
                .any(|l| l.trim_start().starts_with(&format!("{stat}\t"))),
            "{stat} in {out}"
        );
    }
}

#[test]
fn warnings_for_unsorted_stamps_and_stamps_matched_by_index() {
    let dir = tempfile::tempdir().unwrap();
    // A TUM file of 150 poses against the KITTI file of 150: matched by index, warned.
    let tum: String = (0..150).map(|k| format!("{k} {k} 0 0 0 0 0 1\n")).collect();
    let tum = temp_file(dir.path(), "a.tum", &tum);
    let o = posekit(
        &["eval", "ape", "examples/traj_gt.kitti", &tum, "--json"],
        "",
    );
    let doc = json(&o);
    assert_eq!(doc["matching"]["by"], "index");
    let err = stderr(&o);
    assert!(
        err.contains(
            "has timestamps but examples/traj_gt.kitti has none: the poses are matched by index"
        ),
        "{err}"
    );
    assert_eq!(doc["warnings"].as_array().unwrap().len(), 1);
    // Stamps that go back in time at line 3.
    let bad = temp_file(
        dir.path(),
        "b.tum",
        "0 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n1 2 0 0 0 0 0 1\n3 3 0 0 0 0 0 1\n",
    );
    let o = posekit(&["eval", "ape", &bad, &bad], "");
    ok(&o);
    assert!(
        stderr(&o).contains("the timestamps are not sorted (line 3 goes back in time)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn several_estimates_in_one_call() {
    let args = [
        "eval",
        "ape",
        "examples/traj_gt.tum",
        "examples/traj_est.tum",
        "examples/traj_gt.tum",
        "--align",
        "sim3",
    ];
    let text = ok(&posekit(&args, ""));
    // Each run's block, then the comparison table with a row per estimate.
    assert_eq!(
        text.matches("APE w.r.t. translation part (m)").count(),
        2,
        "{text}"
    );
    let table: Vec<&str> = text
        .lines()
        .skip_while(|l| !(l.starts_with("estimate") && l.contains("rmse")))
        .collect();
    assert_eq!(table.len(), 3, "{text}");
    assert!(
        table[1].starts_with("examples/traj_est.tum")
            && table[2].starts_with("examples/traj_gt.tum")
    );
    let mut with_json = args.to_vec();
    with_json.push("--json");
    let doc = json(&posekit(&with_json, ""));
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    // The reference against itself: no error.
    assert!(num(&runs[1]["stats"]["max"]) < 1e-12);
    let single = json(&posekit(
        &with_json[..4]
            .iter()
            .copied()
            .chain(["--align", "sim3", "--json"])
            .collect::<Vec<_>>(),
        "",
    ));
    assert_eq!(single["stats"], runs[0]["stats"]);
}

#[test]
fn options_evo_lacks_on_the_command_line() {
    // The KITTI metric with lengths that fit the example (its path is about 150 m).
    let doc = json(&posekit(
        &[
            "eval",
            "kitti",
            "examples/traj_gt.kitti",
            "examples/traj_est.kitti",
            "--kitti-lengths",
            "20,40",
            "--json",
        ],
        "",
    ));
    assert_eq!(doc["metric"], "kitti");
    let k = &doc["kitti"];
    assert_eq!(k["per_length"].as_array().unwrap().len(), 2);
    assert!(num(&k["translation_percent"]) > 0.0 && num(&k["rotation_deg_per_m"]) > 0.0);
    assert_eq!(
        doc["errors"].as_array().unwrap().len(),
        doc["indices"].as_array().unwrap().len()
    );
    // 4-DoF alignment.
    let doc = json(&posekit(
        &[
            "eval",
            "ape",
            "examples/traj_gt.tum",
            "examples/traj_est.tum",
            "--align",
            "yaw-scale",
            "--json",
        ],
        "",
    ));
    assert_eq!(doc["align"], "yaw-scale");
    let q = doc["alignment"]["rotation_xyzw"].as_array().unwrap();
    assert_eq!(
        (num(&q[0]), num(&q[1])),
        (0.0, 0.0),
        "a rotation about z only"
    );
    assert!(doc["title"].as_str().unwrap().contains("4-DoF"));
}

#[test]
fn a_bag_topic_is_a_trajectory_argument() {
    let d = "crates/posekit-traj/tests/data/bags";
    let from_bag = json(&posekit(
        &[
            "eval",
            "ape",
            &format!("{d}/ros1.bag:/gt/pose"),
            &format!("{d}/ros2_mcap:/est/odom"),
            "--align",
            "se3",
            "--json",
        ],
        "",
    ));
    let from_tum = json(&posekit(
        &[
            "eval",
            "ape",
            &format!("{d}/gt.tum"),
            &format!("{d}/est.tum"),
            "--align",
            "se3",
            "--json",
        ],
        "",
    ));
    assert_eq!(from_bag["stats"], from_tum["stats"]);
    assert_eq!(from_bag["reference"]["format"], "bag");
}
