//! The iterative linear solver (PCG with a subgraph preconditioner, block Jacobi when not
//! even a spanning tree's factor fits the budget) lands at the same optima as the direct one,
//! and the default (`LinearSolver::Auto`) keeps the direct solver on the benchmark files.
//!
//! The benchmark files other than the shipped ones are read from ../../../shared/data/pgo and
//! skipped when absent; those run in release builds only, as in `tests/solver.rs`.

mod common;

use common::{rel, shared, shipped};
use posekit_pgo::{
    optimize, AnyPoseGraph, LinearSolver, Optimizable, Options, PoseGraph, PoseGraph3,
};

/// ½χ² of GTSAM's LM from its chordal start (tests/data/oracle.json, SOURCES.md).
const TARGETS: &[(&str, f64)] = &[
    ("sphere2500", 675.700963),
    ("parking-garage", 0.6341923996),
    ("torus3D", 12117.63689),
    ("intel", 22.50211654),
    ("CSAIL", 20.27544167),
    ("M3500", 68.95743913),
    ("smallGrid3D", 517.9253414),
    ("tinyGrid3D", 9.313909526),
];

fn iterative(budget: usize) -> Options {
    Options {
        linear_solver: LinearSolver::Iterative,
        factor_memory_budget: budget,
        ..Options::default()
    }
}

/// The direct (Auto) and the iterative solutions: same ½χ² within 1e-6, at or below the
/// target, the Auto run direct.
fn check<P: Optimizable>(name: &str, g: &PoseGraph<P>, target: f64, budgets: &[usize]) {
    let direct = optimize(g, &Options::default()).unwrap();
    assert_eq!(direct.linear_solver, LinearSolver::Direct, "{name}: Auto");
    assert_eq!(
        direct
            .stages
            .iter()
            .map(|s| s.linear_iterations)
            .sum::<usize>(),
        0
    );
    for &budget in budgets {
        let s = optimize(g, &iterative(budget)).unwrap();
        let cg: usize = s.stages.iter().map(|s| s.linear_iterations).sum();
        eprintln!(
            "{name} (budget {budget} B): ½χ² {:.10} direct {:.10} target {target}; {} iterations, {cg} CG",
            s.final_cost.value, direct.final_cost.value, s.iterations
        );
        assert_eq!(s.linear_solver, LinearSolver::Iterative);
        assert!(cg > 0, "{name}: no CG iteration");
        assert!(
            rel(s.final_cost.value, direct.final_cost.value) < 1e-6,
            "{name}: iterative {} vs direct {}",
            s.final_cost.value,
            direct.final_cost.value
        );
        assert!(
            s.final_cost.value <= target * (1.0 + 1e-6),
            "{name}: ½χ² {} above {target}",
            s.final_cost.value
        );
        assert!(s.poses.iter().all(posekit_pgo::GraphPose::is_finite));
    }
}

#[test]
fn iterative_solver_reaches_the_optima_of_the_shipped_files() {
    for &(name, target) in &TARGETS[6..] {
        let g = PoseGraph3::read_g2o(shipped(&format!("{name}.g2o"))).unwrap();
        // Default budget: a subgraph with half the loop closures; 16 KiB: a sparser one
        // (smallGrid3D: a spanning tree and a few); 0: block Jacobi.
        check(
            name,
            &g,
            target,
            &[Options::default().factor_memory_budget, 16 << 10, 0],
        );
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "seconds in a debug build: run with --release"
)]
fn iterative_solver_reaches_the_optima_of_the_benchmark_files() {
    for &(name, target) in &TARGETS[..6] {
        let Some(path) = shared(&format!("{name}.g2o")) else {
            continue;
        };
        // The default budget only: with a tree-only or Jacobi preconditioner CG stalls on
        // parking-garage's ill-conditioned systems (1000-iteration cap in every step).
        let budgets = [Options::default().factor_memory_budget];
        match AnyPoseGraph::read_g2o(path).unwrap() {
            AnyPoseGraph::Se3(g) => check(name, &g, target, &budgets),
            AnyPoseGraph::Se2(g) => check(name, &g, target, &budgets),
        }
    }
}

#[test]
fn auto_switches_to_the_iterative_solver_above_the_budget() {
    let g = PoseGraph3::read_g2o(shipped("smallGrid3D.g2o")).unwrap();
    let tight = Options {
        factor_memory_budget: 64 << 10,
        ..Options::default()
    };
    let s = optimize(&g, &tight).unwrap();
    assert_eq!(s.linear_solver, LinearSolver::Iterative);
    let forced = Options {
        linear_solver: LinearSolver::Direct,
        ..tight
    };
    let d = optimize(&g, &forced).unwrap();
    assert_eq!(d.linear_solver, LinearSolver::Direct);
    assert!(rel(s.final_cost.value, d.final_cost.value) < 1e-6);
}
