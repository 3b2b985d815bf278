//! `posekit res`: results files of `posekit eval --save-results` compared.

mod common;

use common::{fails, json, ok, posekit};

#[test]
fn results_files_compare_in_a_table_and_a_picture() {
    let dir = tempfile::tempdir().unwrap();
    let path = |n: &str| dir.path().join(n).to_str().unwrap().to_owned();
    for (name, align) in [
        ("se3.json", "se3"),
        ("sim3.json", "sim3"),
        ("none.json", "none"),
    ] {
        ok(&posekit(
            &[
                "eval",
                "ape",
                "examples/traj_gt.tum",
                "examples/traj_est.tum",
                "--align",
                align,
                "--save-results",
                &path(name),
            ],
            "",
        ));
    }
    let saved: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path("sim3.json")).unwrap()).unwrap();
    let n = saved["errors"].as_array().unwrap().len();
    assert_eq!(
        saved["estimate_positions"].as_array().unwrap().len(),
        saved["matching"]["matched"].as_u64().unwrap() as usize
    );
    assert_eq!(saved["distances"].as_array().unwrap().len(), n);
    let doc = json(&posekit(
        &[
            "res",
            &path("none.json"),
            &path("se3.json"),
            &path("sim3.json"),
            "--use-filenames",
            "--sort-by",
            "rmse",
            "--json",
        ],
        "",
    ));
    let runs = doc["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 3);
    // Sim(3) fits best (the estimate was made at scale 0.75), unaligned worst.
    let labels: Vec<&str> = runs.iter().map(|r| r["label"].as_str().unwrap()).collect();
    assert_eq!(labels, ["sim3", "se3", "none"]);
    assert_eq!(runs[0]["stats"], saved["stats"]);
    let png = path("res.png");
    let text = ok(&posekit(
        &["res", &path("se3.json"), &path("sim3.json"), "--plot", &png],
        "",
    ));
    assert!(
        text.starts_with("APE w.r.t. translation part (m)\n"),
        "{text}"
    );
    assert_eq!(
        text.lines()
            .filter(|l| l.starts_with("examples/traj_est.tum"))
            .count(),
        2
    );
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    // An RPE result does not compare with APE results.
    ok(&posekit(
        &[
            "eval",
            "rpe",
            "examples/traj_gt.tum",
            "examples/traj_est.tum",
            "--save-results",
            &path("rpe.json"),
        ],
        "",
    ));
    let err = fails(
        &posekit(&["res", &path("se3.json"), &path("rpe.json")], ""),
        2,
    );
    assert!(err.contains("does not compare with"), "{err}");
    let err = fails(&posekit(&["res", "examples/traj_gt.tum"], ""), 2);
    assert!(err.contains("not a posekit results file"), "{err}");
}
