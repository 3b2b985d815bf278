//! `posekit pgo`, run as a process on shipped pose graphs. The reference costs are GTSAM's,
//! read from posekit-pgo's oracle (`crates/posekit-pgo/tests/data/oracle.json`, made by
//! `crates/posekit-pgo/oracle/objectives.py`), not posekit's own output.

mod common;

use common::{fails, json, ok, posekit, stderr, temp_file, workspace_root};
use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output, Stdio};

const GARAGE: &str = "examples/parking-garage.g2o";
const SMALL_GRID: &str = "crates/posekit-pgo/tests/data/smallGrid3D.g2o";
const TINY_GRID: &str = "crates/posekit-pgo/tests/data/tinyGrid3D.g2o";

/// The oracle's record of a data set.
fn oracle(dataset: &str) -> Value {
    let path = workspace_root().join("crates/posekit-pgo/tests/data/oracle.json");
    let text = std::fs::read_to_string(path).expect("the oracle is readable");
    let doc: Value = serde_json::from_str(&text).expect("the oracle is JSON");
    doc["datasets"][dataset].clone()
}

fn f64_at(v: &Value, what: &str) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("{what} is a number: {v}"))
}

/// `a` equals `b` to `rel` relatively.
fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(f64::MIN_POSITIVE)
}

/// Runs `posekit ARGS` in `dir`.
fn posekit_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_posekit"))
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .output()
        .expect("the posekit binary runs")
}

/// The names in `dir` (to see that nothing, not even a temporary file, was left).
fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("the directory is readable")
        .map(|e| {
            e.expect("an entry")
                .file_name()
                .to_string_lossy()
                .into_owned()
        })
        .collect();
    names.sort();
    names
}

/// Checks the final ½χ² against GTSAM's LM from its chordal initialisation: equal to 1e-6
/// relatively, or lower. Returns the document.
fn reaches_gtsam(file: &str, dataset: &str, extra: &[&str]) -> Value {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.g2o");
    let out = out.to_str().unwrap();
    let mut args = vec!["pgo", file, "-o", out, "--json"];
    args.extend_from_slice(extra);
    let doc = json(&posekit(&args, ""));
    let reference = oracle(dataset);
    let gtsam = f64_at(
        &reference["gtsam_lm_from_chordal"]["half_chi2"],
        "GTSAM's ½χ²",
    );
    let fin = f64_at(&doc["final"]["half_chi2"], "final ½χ²");
    assert!(
        fin <= gtsam * (1.0 + 1e-6),
        "{file}: final ½χ² {fin} vs GTSAM's {gtsam}"
    );
    assert_eq!(doc["graph"]["poses"], reference["n"]);
    assert_eq!(doc["graph"]["edges"], reference["m"]);
    assert_eq!(doc["graph"]["space"], "SE(3)");
    assert_eq!(doc["converged"], true);
    // The file written holds the optimised poses: `posekit info` evaluates the same ½χ².
    let info = json(&posekit(&["info", out, "--json"], ""));
    let again = f64_at(&info["graph"]["objectives"]["half_chi2"], "½χ² of -o");
    assert!(close(again, fin, 1e-9), "{again} vs {fin}");
    assert_eq!(info["graph"]["edges"], reference["m"]);
    assert_eq!(names_in(dir.path()), vec!["out.g2o".to_owned()]);
    doc
}

#[test]
fn parking_garage_reaches_gtsam_and_draws_png() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("garage.png");
    let doc = reaches_gtsam(
        GARAGE,
        "parking-garage.g2o",
        &["--plot", png.to_str().unwrap()],
    );
    // The default pipeline: chordal initialisation, the chordal stage, then ½χ².
    assert_eq!(doc["command"], "pgo");
    assert_eq!(doc["posekit_json"], 1);
    assert_eq!(doc["objective"], "information");
    assert_eq!(doc["options"]["init"], "chordal");
    let stages = doc["stages"].as_array().unwrap();
    assert_eq!(stages.len(), 2);
    assert_eq!(stages[0]["objective"], "chordal");
    assert_eq!(stages[1]["objective"], "information");
    let its: u64 = stages
        .iter()
        .map(|s| s["iterations"].as_u64().unwrap())
        .sum();
    assert_eq!(doc["iterations"].as_u64(), Some(its));
    assert_eq!(doc["graph"]["odometry_edges"], 1660);
    assert_eq!(doc["graph"]["loop_closures"], 4615);
    assert_eq!(doc["graph"]["gauge"], serde_json::json!([0]));
    assert_eq!(doc["final"]["objective"], doc["final"]["half_chi2"]);
    // Every phase is timed.
    let t = &doc["time_s"];
    for phase in [
        "load", "setup", "init", "evaluate", "write", "plot", "total",
    ] {
        assert!(t[phase].as_f64().is_some_and(|s| s >= 0.0), "{phase}: {t}");
    }
    assert_eq!(t["stages"].as_array().unwrap().len(), 2);
    // The picture: a PNG of 1800 × 860 pixels.
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert_eq!(&bytes[12..16], b"IHDR");
    assert_eq!(u32::from_be_bytes(bytes[16..20].try_into().unwrap()), 1800);
    assert_eq!(u32::from_be_bytes(bytes[20..24].try_into().unwrap()), 860);
    assert_eq!(names_in(dir.path()), vec!["garage.png".to_owned()]);
}

#[test]
fn small_grids_reach_gtsam() {
    reaches_gtsam(SMALL_GRID, "smallGrid3D.g2o", &[]);
    reaches_gtsam(TINY_GRID, "tinyGrid3D.g2o", &[]);
}

#[test]
fn conjugate_gradients_reach_gtsam_too() {
    // The direct solver by default (the factor fits); forced iterative, and with a budget
    // too small for it (8 KiB), auto picks conjugate gradients itself.
    let doc = reaches_gtsam(SMALL_GRID, "smallGrid3D.g2o", &[]);
    assert_eq!(doc["linear_solver"], "direct");
    let doc = reaches_gtsam(
        SMALL_GRID,
        "smallGrid3D.g2o",
        &["--linear-solver", "iterative"],
    );
    assert_eq!(doc["linear_solver"], "iterative");
    assert_eq!(doc["options"]["linear_solver"], "iterative");
    let doc = reaches_gtsam(SMALL_GRID, "smallGrid3D.g2o", &["--memory-budget", "8e-6"]);
    assert_eq!(doc["linear_solver"], "iterative");
    let bad = posekit(
        &["pgo", SMALL_GRID, "-o", "x.g2o", "--memory-budget=-1"],
        "",
    );
    let err = fails(&bad, 2);
    assert!(err.contains("positive number of GiB"), "{err}");
}

#[test]
fn initial_costs_are_gtsams_and_se_syncs() {
    // --init file starts at the file's VERTEX poses, where the oracle evaluated GTSAM's ½χ²
    // and SE-Sync's f.
    for (file, dataset) in [
        (SMALL_GRID, "smallGrid3D.g2o"),
        (TINY_GRID, "tinyGrid3D.g2o"),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("out.g2o");
        let doc = json(&posekit(
            &[
                "pgo",
                file,
                "-o",
                out.to_str().unwrap(),
                "--init",
                "file",
                "--json",
            ],
            "",
        ));
        let reference = &oracle(dataset)["initial"];
        let initial = &doc["initial"];
        for (ours, theirs) in [("half_chi2", "gtsam_half_chi2"), ("chordal_f", "sesync_f")] {
            let (a, b) = (
                f64_at(&initial[ours], ours),
                f64_at(&reference[theirs], theirs),
            );
            assert!(close(a, b, 1e-9), "{file}: {ours} {a} vs {theirs} {b}");
        }
        // `posekit info` reports the same values at the file's poses (to rounding: the
        // solver holds its poses in another form).
        let info = json(&posekit(&["info", file, "--json"], ""));
        let objectives = &info["graph"]["objectives"];
        for key in ["half_chi2", "chordal_f", "geodesic_f"] {
            let (a, b) = (f64_at(&objectives[key], key), f64_at(&initial[key], key));
            assert!(close(a, b, 1e-12), "{file}: {key} {a} vs {b}");
        }
        assert_eq!(info["graph"]["objectives_unavailable"], Value::Null);
    }
}

#[test]
fn info_on_the_garage_gives_the_oracles_costs() {
    let info = json(&posekit(&["info", GARAGE, "--json"], ""));
    let reference = &oracle("parking-garage.g2o")["initial"];
    let o = &info["graph"]["objectives"];
    for (ours, theirs) in [("half_chi2", "gtsam_half_chi2"), ("chordal_f", "sesync_f")] {
        let (a, b) = (f64_at(&o[ours], ours), f64_at(&reference[theirs], theirs));
        assert!(close(a, b, 1e-9), "{ours} {a} vs {theirs} {b}");
    }
    let text = ok(&posekit(&["info", GARAGE], ""));
    assert!(
        text.contains("objectives      at the file's poses\n"),
        "{text}"
    );
    assert!(text.contains("  ½χ²           8363.60194"), "{text}");
    // Without VERTEX lines there are no poses to evaluate: said, not an error.
    let dir = tempfile::tempdir().unwrap();
    let f = temp_file(
        dir.path(),
        "edges.g2o",
        "EDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\nEDGE_SE2 1 2 1 0 0 1 0 0 1 0 1\n",
    );
    let info = json(&posekit(&["info", &f, "--json"], ""));
    assert_eq!(info["graph"]["objectives"], Value::Null);
    assert_eq!(
        info["graph"]["objectives_unavailable"],
        "the file has no VERTEX lines"
    );
    let text = ok(&posekit(&["info", &f], ""));
    assert!(
        text.contains("objectives      not evaluated: the file has no VERTEX lines"),
        "{text}"
    );
}

#[test]
fn options_choose_the_pipeline() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.g2o");
    let out = out.to_str().unwrap();
    // One stage without continuation.
    let doc = json(&posekit(
        &["pgo", TINY_GRID, "-o", out, "--no-continuation", "--json"],
        "",
    ));
    assert_eq!(doc["stages"].as_array().unwrap().len(), 1);
    assert_eq!(doc["options"]["continuation"], false);
    // The chordal objective: one stage, and `objective` is f.
    let doc = json(&posekit(
        &[
            "pgo",
            SMALL_GRID,
            "-o",
            out,
            "--objective",
            "chordal",
            "--json",
        ],
        "",
    ));
    assert_eq!(doc["objective"], "chordal");
    assert_eq!(doc["stages"].as_array().unwrap().len(), 1);
    assert_eq!(doc["final"]["objective"], doc["final"]["chordal_f"]);
    let f = f64_at(&doc["final"]["chordal_f"], "f");
    let sesync = f64_at(
        &oracle("smallGrid3D.g2o")["sesync_min_by_gtsam_frobenius_lm"]["f"],
        "SE-Sync's f",
    );
    assert!(f <= sesync * (1.0 + 1e-6), "{f} vs {sesync}");
    // Geodesic, odometry start, a robust kernel, limits.
    let doc = json(&posekit(
        &[
            "pgo",
            TINY_GRID,
            "-o",
            out,
            "--objective",
            "geodesic",
            "--init",
            "odometry",
            "--robust",
            "cauchy:2.5",
            "--max-iterations",
            "50",
            "--tolerance",
            "1e-10",
            "--json",
        ],
        "",
    ));
    assert_eq!(doc["objective"], "geodesic");
    assert_eq!(doc["options"]["init"], "odometry");
    assert_eq!(
        doc["options"]["robust"],
        serde_json::json!({"kernel": "cauchy", "k": 2.5})
    );
    assert_eq!(doc["options"]["max_iterations"], 50);
    assert_eq!(doc["options"]["tolerance"], 1e-10);
    assert_eq!(doc["final"]["objective"], doc["final"]["geodesic_f"]);
    // The iteration limit: a warning, exit 0.
    let o = posekit(
        &[
            "pgo",
            SMALL_GRID,
            "-o",
            out,
            "--max-iterations",
            "1",
            "--json",
        ],
        "",
    );
    let doc: Value = serde_json::from_str(&ok(&o)).unwrap();
    assert_eq!(doc["termination"], "max_iterations");
    assert_eq!(doc["converged"], false);
    assert!(
        stderr(&o).contains("stopped at the iteration limit (1)"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn summary_on_stderr() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.g2o");
    let o = posekit(&["pgo", TINY_GRID, "-o", out.to_str().unwrap()], "");
    assert!(ok(&o).is_empty(), "nothing on stdout without --json");
    let err = stderr(&o);
    for part in [
        "file         crates/posekit-pgo/tests/data/tinyGrid3D.g2o: SE(3), 9 poses, 11 edges \
         (8 odometry, 3 loop closures)\n",
        "pipeline     chordal initialization → chordal → information",
        "  ½χ²        ",
        "(optimized)",
        "stage 1      chordal",
        "stage 2      information",
        "termination  ",
        "time         load ",
        "; total ",
        "wrote        ",
    ] {
        assert!(err.contains(part), "{part:?} in\n{err}");
    }
    // Not a terminal: no progress line (no carriage returns, no escape sequences).
    assert!(!err.contains('\r') && !err.contains('\x1b'), "{err:?}");
    // --quiet: nothing at all.
    let o = posekit(&["pgo", TINY_GRID, "-o", out.to_str().unwrap(), "-q"], "");
    assert!(ok(&o).is_empty());
    assert!(stderr(&o).is_empty(), "{}", stderr(&o));
}

#[test]
fn svg_and_2d_pictures() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.g2o");
    let svg = dir.path().join("grid.SVG");
    ok(&posekit(
        &[
            "pgo",
            SMALL_GRID,
            "-o",
            out.to_str().unwrap(),
            "--plot",
            svg.to_str().unwrap(),
            "-q",
        ],
        "",
    ));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "{}", &text[..80.min(text.len())]);
    assert!(text.trim_end().ends_with("</svg>"));
    assert!(text.contains("top view (x–y)") && text.contains("side view (x–z)"));
    // A 2D graph from standard input: one top view.
    let mut graph = String::new();
    for k in 0..8 {
        let (x, y) = (f64::from(k % 4), f64::from(k / 4));
        graph.push_str(&format!("VERTEX_SE2 {k} {x} {y} 0\n"));
    }
    for k in 0..7 {
        graph.push_str(&format!("EDGE_SE2 {k} {} 1 0 0 1 0 0 1 0 1\n", k + 1));
    }
    graph.push_str("EDGE_SE2 0 7 3 1 0 1 0 0 1 0 1\n");
    let png = dir.path().join("plane.png");
    let o = posekit(
        &[
            "pgo",
            "-",
            "-o",
            out.to_str().unwrap(),
            "--plot",
            png.to_str().unwrap(),
            "--json",
        ],
        &graph,
    );
    let doc: Value = serde_json::from_str(&ok(&o)).unwrap();
    assert_eq!(doc["file"], "<stdin>");
    assert_eq!(doc["graph"]["space"], "SE(2)");
    assert_eq!(doc["graph"]["loop_closures"], 1);
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let written = std::fs::read_to_string(&out).unwrap();
    assert_eq!(written.lines().count(), 16);
    assert!(written.starts_with("VERTEX_SE2 0 0 0 0\n"), "{written}");
}

#[test]
fn relative_output_in_the_working_directory() {
    // As the README's first command: -o names a file in the current directory.
    let dir = tempfile::tempdir().unwrap();
    let input = workspace_root().join(TINY_GRID);
    let o = posekit_in(
        dir.path(),
        &[
            "pgo",
            input.to_str().unwrap(),
            "-o",
            "tiny-opt.g2o",
            "--plot",
            "tiny.png",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(
        names_in(dir.path()),
        vec!["tiny-opt.g2o".to_owned(), "tiny.png".to_owned()]
    );
    assert!(stderr(&o).contains("wrote        tiny-opt.g2o, tiny.png\n"));
}

#[test]
fn malformed_files_fail_with_the_line_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = temp_file(
        dir.path(),
        "bad.g2o",
        "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n\
         EDGE_SE3:QUAT 0 1 1 0 0 0 0 x 1 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n",
    );
    let out = dir.path().join("out.g2o");
    let png = dir.path().join("out.png");
    let args = [
        "pgo",
        &bad,
        "-o",
        out.to_str().unwrap(),
        "--plot",
        png.to_str().unwrap(),
    ];
    let err = fails(&posekit(&args, ""), 2);
    assert!(
        err.starts_with(&format!("error: {bad}:3: column ")) && err.contains("expected a number"),
        "{err}"
    );
    // Also with --json: the error on stderr, nothing on stdout.
    let mut with_json = args.to_vec();
    with_json.push("--json");
    fails(&posekit(&with_json, ""), 2);
    // A graph error (an edge to a vertex without a VERTEX line) names its line too.
    let missing = temp_file(
        dir.path(),
        "missing.g2o",
        "VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n\
         EDGE_SE2 1 9 1 0 0 1 0 0 1 0 1\n",
    );
    let err = fails(
        &posekit(&["pgo", &missing, "-o", out.to_str().unwrap()], ""),
        2,
    );
    assert!(
        err.starts_with(&format!("error: {missing}:4: edge refers to vertex 9")),
        "{err}"
    );
    // No output and no temporary file was left.
    assert_eq!(
        names_in(dir.path()),
        vec!["bad.g2o".to_owned(), "missing.g2o".to_owned()]
    );
}

#[test]
fn io_and_command_line_errors() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.g2o");
    let out = out.to_str().unwrap();
    let err = fails(&posekit(&["pgo", "no/such/file.g2o", "-o", out], ""), 1);
    assert!(
        err.starts_with("error: cannot read no/such/file.g2o:"),
        "{err}"
    );
    // An output directory that does not exist: exit 1 before the work.
    let nowhere = dir.path().join("no/such/dir/out.g2o");
    let err = fails(
        &posekit(&["pgo", TINY_GRID, "-o", nowhere.to_str().unwrap()], ""),
        1,
    );
    assert!(err.contains("no/such/dir/out.g2o"), "{err}");
    // A picture that is neither PNG nor SVG: exit 2, nothing written.
    let err = fails(
        &posekit(&["pgo", TINY_GRID, "-o", out, "--plot", "x.jpg"], ""),
        2,
    );
    assert!(err.contains("--plot x.jpg: expected a file name ending in .png or .svg"));
    // Bad options.
    for bad in [
        &["--robust", "tukey:1"][..],
        &["--robust", "huber:0"],
        &["--tolerance", "-1"],
        &["--init", "random"],
        &["--objective", "g2o"],
    ] {
        let mut args = vec!["pgo", TINY_GRID, "-o", out];
        args.extend_from_slice(bad);
        fails(&posekit(&args, ""), 2);
    }
    // -o is required.
    fails(&posekit(&["pgo", TINY_GRID], ""), 2);
    assert!(names_in(dir.path()).is_empty());
}
