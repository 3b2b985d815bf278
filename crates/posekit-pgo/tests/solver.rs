//! The objectives against the oracle (GTSAM, g2o, numpy: tests/data/oracle.json), the
//! optimizer against the best known optima of the benchmark files, the continuation on noisy
//! synthetic graphs, robust kernels against outliers, and the solver's errors.
//!
//! The benchmark files other than tinyGrid3D and smallGrid3D are read from
//! ../../../shared/data/pgo and skipped when absent; optimising them takes seconds in a debug
//! build, so those tests run in release builds only (`cargo test --release -p posekit-pgo`;
//! in debug builds they are ignored).

mod common;

use common::{rel, shared, shipped};
use posekit::Pose3;
use posekit_pgo::synthetic::{generate_2d, generate_3d, SyntheticConfig, Trajectory};
use posekit_pgo::{
    evaluate, initial_poses, optimize, optimize_with_callback, AnyPoseGraph, GraphPose,
    Information6, Initialization, Method, Objective, Optimizable, Options, Pose2, PoseGraph,
    PoseGraph3, RobustKernel, SolveError, Termination,
};
use serde_json::Value;

fn oracle() -> Value {
    serde_json::from_str(&std::fs::read_to_string(shipped("oracle.json")).unwrap()).unwrap()
}

/// Every objective at the given poses against the oracle's record `r`.
fn check_costs<P: Optimizable>(name: &str, g: &PoseGraph<P>, poses: &[P], r: &Value, tol: f64) {
    let full = evaluate(g, poses, Objective::Full).unwrap().value;
    let key = if r.get("gtsam_half_chi2").is_some() {
        "gtsam_half_chi2"
    } else {
        "half_chi2"
    };
    let want = r[key].as_f64().unwrap();
    assert!(rel(full, want) < tol, "{name}: ½χ² {full} vs {want}");
    if let Some(want) = r["g2o_chi2"].as_f64() {
        // g2opy's own reading of the file: agrees to ≤ 5e-8 relative in 3D (the files'
        // quaternions are unit only to ~1e-7, and this crate normalises them on reading)
        let got = evaluate(g, poses, Objective::G2o).unwrap().value;
        assert!(
            rel(got, want) < tol.max(1e-7),
            "{name}: g2o χ² {got} vs {want}"
        );
    }
    let f = evaluate(g, poses, Objective::Chordal).unwrap();
    let want = r["sesync_f"].as_f64().unwrap();
    assert!(rel(f.value, want) < tol, "{name}: f {} vs {want}", f.value);
    let rot = r["sesync_rotation_part"].as_f64().unwrap();
    let tra = r["sesync_translation_part"].as_f64().unwrap();
    assert!(
        (f.rotation.unwrap() - rot).abs() < tol * want,
        "{name}: rotation part"
    );
    assert!(
        (f.translation.unwrap() - tra).abs() < tol * want,
        "{name}: translation part"
    );
}

#[test]
fn objectives_match_the_oracle_on_the_shipped_files() {
    let o = oracle();
    for name in ["tinyGrid3D", "smallGrid3D"] {
        let d = &o["datasets"][format!("{name}.g2o")];
        let g = PoseGraph3::read_g2o(shipped(&format!("{name}.g2o"))).unwrap();
        let at_lm = PoseGraph3::read_g2o(shipped(&format!("{name}.gtsam_lm.g2o"))).unwrap();
        check_costs(name, &g, &g.initial_values().unwrap(), &d["initial"], 1e-12);
        check_costs(
            name,
            &g,
            &at_lm.initial_values().unwrap(),
            &d["gtsam_lm_from_chordal"],
            1e-12,
        );
    }
}

#[test]
fn objectives_match_the_oracle_at_the_initial_values_of_every_file() {
    let o = oracle();
    for name in [
        "sphere2500",
        "parking-garage",
        "torus3D",
        "intel",
        "CSAIL",
        "M3500",
    ] {
        let Some(path) = shared(&format!("{name}.g2o")) else {
            continue;
        };
        let r = &o["datasets"][format!("{name}.g2o")]["initial"];
        match AnyPoseGraph::read_g2o(path).unwrap() {
            AnyPoseGraph::Se3(g) => {
                check_costs(name, &g, &g.initial_values().unwrap(), r, 1e-11);
            }
            AnyPoseGraph::Se2(g) => {
                // CSAIL has no VERTEX lines: the oracle composes the odometry from the
                // identity at id 0, as Initialization::Graph (and SpanningTree) do.
                let poses = initial_poses(&g, Initialization::Graph).unwrap();
                check_costs(name, &g, &poses, r, 1e-11);
            }
        }
    }
}

/// ½χ² of GTSAM's LM from its chordal start (the targets) and SOURCES.md's f*.
const TARGETS: &[(&str, f64, f64)] = &[
    ("sphere2500", 675.700963, 1687.005814),
    ("parking-garage", 0.6341923996, 1.262524428),
    ("torus3D", 12117.63689, 24227.04556),
    ("intel", 22.50211654, 52.34822729),
    ("CSAIL", 20.27544167, 31.70371588),
    ("M3500", 68.95743913, 193.8622584),
    ("smallGrid3D", 517.9253414, 1025.398056),
    ("tinyGrid3D", 9.313909526, 18.51936642),
];

fn check_targets<P: Optimizable>(name: &str, g: &PoseGraph<P>, half_chi2: f64, f_star: f64) {
    let s = optimize(g, &Options::default()).unwrap();
    eprintln!(
        "{name}: ½χ² {:.10} (target {half_chi2}), {}",
        s.final_cost.value,
        s.summary()
    );
    assert!(
        s.final_cost.value <= half_chi2 * (1.0 + 1e-6),
        "{name}: ½χ² {} above {half_chi2}",
        s.final_cost.value
    );
    let chordal = Options {
        objective: Objective::Chordal,
        ..Options::default()
    };
    let c = optimize(g, &chordal).unwrap();
    eprintln!("{name}: f {:.10} (f* {f_star})", c.final_cost.value);
    assert!(
        rel(c.final_cost.value, f_star) < 1e-6,
        "{name}: f {} vs f* {f_star}",
        c.final_cost.value
    );
    assert!(s.poses.iter().all(GraphPose::is_finite));
}

#[test]
fn shipped_files_reach_the_best_known_optima() {
    for &(name, h, f) in &TARGETS[6..] {
        let g = PoseGraph3::read_g2o(shipped(&format!("{name}.g2o"))).unwrap();
        check_targets(name, &g, h, f);
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "seconds in a debug build: run with --release"
)]
fn benchmark_files_reach_the_best_known_optima() {
    for &(name, h, f) in &TARGETS[..6] {
        let Some(path) = shared(&format!("{name}.g2o")) else {
            continue;
        };
        match AnyPoseGraph::read_g2o(path).unwrap() {
            AnyPoseGraph::Se3(g) => check_targets(name, &g, h, f),
            AnyPoseGraph::Se2(g) => check_targets(name, &g, h, f),
        }
    }
}

/// The worst rotation error (rad) and the RMS translation error against the ground truth.
fn errors3(poses: &[Pose3], truth: &[Pose3]) -> (f64, f64) {
    let mut worst: f64 = 0.0;
    let mut sq = 0.0;
    for (p, t) in poses.iter().zip(truth) {
        worst = worst.max(p.rotation().angle_to(t.rotation()));
        sq += (p.translation() - t.translation()).norm_squared();
    }
    (worst, (sq / poses.len() as f64).sqrt())
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "seconds in a debug build: run with --release"
)]
fn continuation_lands_lower_than_lm_from_the_chordal_start() {
    // A torus of 343 poses with half its loop closures, σ_R = 0.4 rad per axis (large
    // rotation noise), σ_t = 0.1. On these seeds LM on (a) from the chordal start stalls in
    // a worse local minimum; minimising (b) first lands lower.
    let mut rows = Vec::new();
    for seed in [1u64, 2, 3] {
        let cfg = SyntheticConfig {
            rotation_sigma: 0.4,
            translation_sigma: 0.1,
            loop_closure_probability: 0.5,
            seed,
            ..SyntheticConfig::new(Trajectory::Torus, 343)
        };
        let s = generate_3d(&cfg).unwrap();
        let with = optimize(&s.graph, &Options::default()).unwrap();
        let plain = optimize(
            &s.graph,
            &Options {
                continuation: false,
                ..Options::default()
            },
        )
        .unwrap();
        eprintln!(
            "seed {seed}: ½χ² with continuation {:.4}, LM(a) from chordal {:.4}",
            with.final_cost.value, plain.final_cost.value
        );
        rows.push((with.final_cost.value, plain.final_cost.value));
    }
    // measured: (498.50, 525.98), (453.96, 500.45), (445.80, 585.24)
    for (w, p) in rows {
        assert!(w < 0.97 * p, "continuation {w} not below LM(a) {p}");
    }
}

#[test]
fn robust_kernels_reject_outlier_loop_closures() {
    // A 3D grid of 125 poses, 20 % of its loop closures replaced by random poses. The start
    // is the odometry (all inliers); plain least squares is dragged away by the outliers,
    // Huber and Cauchy stay at the ground truth within the noise.
    let cfg = SyntheticConfig {
        rotation_sigma: 0.01,
        translation_sigma: 0.05,
        outlier_fraction: 0.2,
        seed: 5,
        ..SyntheticConfig::new(Trajectory::Grid, 125)
    };
    let s = generate_3d(&cfg).unwrap();
    assert!(!s.outliers.is_empty());
    let base = Options {
        initialization: Initialization::SpanningTree,
        continuation: false,
        ..Options::default()
    };
    let plain = optimize(&s.graph, &base).unwrap();
    let (rot_ls, tra_ls) = errors3(&plain.poses, &s.ground_truth);
    eprintln!("least squares: worst rotation error {rot_ls:.4} rad, RMS translation {tra_ls:.4}");
    assert!(rot_ls > 0.2 && tra_ls > 0.5, "least squares should fail");
    for kernel in [RobustKernel::Huber(1.0), RobustKernel::Cauchy(1.0)] {
        let r = optimize(
            &s.graph,
            &Options {
                kernel: Some(kernel),
                ..base
            },
        )
        .unwrap();
        let (rot, tra) = errors3(&r.poses, &s.ground_truth);
        eprintln!("{kernel:?}: worst rotation error {rot:.4} rad, RMS translation {tra:.4}");
        // the noise: σ_R = 0.01 rad, σ_t = 0.05 per edge
        assert!(rot < 0.05 && tra < 0.1, "{kernel:?}: {rot} rad, {tra}");
    }
}

#[test]
fn two_dimensional_graphs_and_gauss_newton() {
    let cfg = SyntheticConfig {
        rotation_sigma: 0.02,
        translation_sigma: 0.05,
        seed: 3,
        ..SyntheticConfig::new(Trajectory::Grid, 100)
    };
    let s = generate_2d(&cfg).unwrap();
    let lm = optimize(&s.graph, &Options::default()).unwrap();
    let gn = optimize(
        &s.graph,
        &Options {
            method: Method::GaussNewton,
            ..Options::default()
        },
    )
    .unwrap();
    assert!(lm.termination.converged() && gn.termination.converged());
    assert!(rel(lm.final_cost.value, gn.final_cost.value) < 1e-8);
    let at_truth = evaluate(&s.graph, &s.ground_truth, Objective::Full)
        .unwrap()
        .value;
    assert!(lm.final_cost.value < at_truth);
    // the gauge: vertex 0 stays where the generator put it (the ground truth)
    let d: Pose2 = lm.poses[0].inverse().compose(&s.ground_truth[0]);
    assert!(d.x.abs() < 1e-12 && d.y.abs() < 1e-12 && d.theta.abs() < 1e-12);
}

#[test]
fn every_objective_and_initialization_can_be_minimised() {
    let g = PoseGraph3::read_g2o(shipped("smallGrid3D.g2o")).unwrap();
    for objective in [
        Objective::Full,
        Objective::G2o,
        Objective::Chordal,
        Objective::Geodesic,
    ] {
        for initialization in [
            Initialization::Chordal,
            Initialization::SpanningTree,
            Initialization::Graph,
        ] {
            let o = Options {
                objective,
                initialization,
                ..Options::default()
            };
            let s = optimize(&g, &o).unwrap();
            assert_eq!(s.final_cost.objective, objective);
            assert!(
                s.final_cost.value < s.initial_cost.value,
                "{objective} {initialization:?}"
            );
            assert!(
                s.termination.converged(),
                "{objective} {initialization:?}: {:?}",
                s.termination
            );
        }
    }
    // g2o's own objective lands at g2o's optimum, below its value at GTSAM's
    let s = optimize(
        &g,
        &Options {
            objective: Objective::G2o,
            ..Options::default()
        },
    )
    .unwrap();
    assert!(s.final_cost.value < 536.8506455);
}

#[test]
fn fixed_vertices_stay_and_components_get_their_own_gauge() {
    let mut g = PoseGraph3::read_g2o(shipped("tinyGrid3D.g2o")).unwrap();
    g.fix(4).unwrap();
    let s = optimize(&g, &Options::default()).unwrap();
    assert_eq!(s.gauge, vec![4]);
    assert_eq!(s.poses[4], g.vertices()[4].initial.unwrap());
    // two copies of a chain, not connected: each keeps its first vertex
    let mut h = PoseGraph3::new();
    let step = Pose3::exp([1.0, 0.0, 0.0, 0.0, 0.0, 0.1]);
    for id in 0..6 {
        h.add_vertex(id, None).unwrap();
    }
    for (a, b) in [(0, 1), (1, 2), (3, 4), (4, 5)] {
        h.add_edge(a, b, step, Information6::identity()).unwrap();
    }
    let s = optimize(&h, &Options::default()).unwrap();
    assert_eq!(s.gauge, vec![0, 3]);
    assert!(s.final_cost.value < 1e-20);
}

#[test]
fn the_callback_reports_every_iteration() {
    let g = PoseGraph3::read_g2o(shipped("smallGrid3D.g2o")).unwrap();
    let mut reports = Vec::new();
    let s = optimize_with_callback(&g, &Options::default(), |r| reports.push(*r)).unwrap();
    assert_eq!(reports.len(), s.iterations);
    assert_eq!(s.stages.len(), 2);
    assert_eq!(reports[0].objective, Objective::Chordal);
    assert_eq!(reports.last().unwrap().objective, Objective::Full);
    assert!(reports.windows(2).all(|w| w[0].elapsed <= w[1].elapsed));
    let last = reports.last().unwrap();
    assert!(rel(last.cost, s.final_cost.value) < 1e-12);
    assert!(matches!(
        s.termination,
        Termination::RelativeDecrease | Termination::StepNorm
    ));
}

#[test]
fn errors_are_typed_and_poses_never_non_finite() {
    let g = PoseGraph3::read_g2o(shipped("tinyGrid3D.g2o")).unwrap();
    assert!(matches!(
        evaluate(&g, &[Pose3::IDENTITY], Objective::Full),
        Err(SolveError::WrongPoseCount {
            expected: 9,
            found: 1
        })
    ));
    let bad = Options {
        relative_tolerance: f64::NAN,
        ..Options::default()
    };
    assert!(matches!(
        optimize(&g, &bad),
        Err(SolveError::InvalidOptions { .. })
    ));
    let bad = Options {
        kernel: Some(RobustKernel::Cauchy(0.0)),
        ..Options::default()
    };
    assert!(matches!(
        optimize(&g, &bad),
        Err(SolveError::InvalidOptions { .. })
    ));
    // information so large that the cost overflows: refused, not a NaN pose
    let mut h = PoseGraph3::new();
    h.add_vertex(0, Some(Pose3::IDENTITY)).unwrap();
    h.add_vertex(1, Some(Pose3::exp([1e10, 0.0, 0.0, 0.0, 0.0, 0.0])))
        .unwrap();
    h.add_edge(
        0,
        1,
        Pose3::IDENTITY,
        Information6::from_diagonal([1e300; 6]),
    )
    .unwrap();
    let o = Options {
        initialization: Initialization::Graph,
        ..Options::default()
    };
    assert!(matches!(
        optimize(&h, &o),
        Err(SolveError::NonFinite { .. })
    ));
    // an information matrix without positive definite blocks is refused
    let mut h = PoseGraph3::new();
    h.add_vertex(0, None).unwrap();
    h.add_vertex(1, None).unwrap();
    h.add_edge(
        0,
        1,
        Pose3::IDENTITY,
        Information6::from_diagonal([1.0, 1.0, -1.0, 1.0, 1.0, 1.0]),
    )
    .unwrap();
    let e = optimize(&h, &Options::default()).unwrap_err();
    assert!(matches!(e, SolveError::Graph(_)), "{e}");
    assert!(e.to_string().contains("translation"), "{e}");
}
