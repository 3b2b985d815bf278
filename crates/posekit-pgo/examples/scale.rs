//! The scale benchmark (issue 4, "Scale"): generates a synthetic pose graph in memory,
//! optimises it with the default pipeline and prints the time of every phase, the
//! iterations, the final cost, the cost at the ground truth and the peak memory.
//!
//! ```sh
//! cargo run --release -p posekit-pgo --example scale -- --poses 10000 [options]
//!   --poses N                       the number of poses (default 10000)
//!   --kind sphere|grid|torus        the trajectory (default sphere)
//!   --seed S                        the generator's seed (default 1)
//!   --dim 3|2                       SE(3) (default) or SE(2)
//!   --rotation-sigma X              σ_R in rad per axis (default 0.02)
//!   --translation-sigma X           σ_t per axis (default 0.05)
//!   --loop-closure-probability P    each candidate loop closure is kept with probability P
//!                                   (default: 1 for sphere and torus, 0.5 for grid — about
//!                                   one loop closure per pose in 3D, as sphere2500 and torus3D)
//!   --solver auto|direct|iterative  the linear solver (default auto: direct when the factor
//!                                   fits the budget)
//!   --budget-mib M                  Options::factor_memory_budget in MiB (default 3072)
//!   --verbose                       one line per iteration (with the elapsed time)
//! ```
//!
//! Every line of the output is `key: value`-like text for a human; the last line,
//! `RESULT {…}`, is one JSON object with every number, for `bench/run_scale_bench.sh`.
//!
//! Phases: **generation** (the generator: ground truth, noisy measurements, odometry initial
//! values; not part of the solver), then the solver's own [`posekit_pgo::Timings`]: **setup**
//! (information checks, κ/τ, gauge, the fill-reducing ordering and the symbolic
//! factorisation), **init** (chordal initialisation: two sparse linear solves), one time per
//! **stage** (the chordal objective, then the full ½χ²), and **total** (the solver's total).
//! The cost at the ground truth (the true poses, evaluated with the same objective) is printed
//! for reference: with Gaussian noise its expectation is ½·d·m for m edges of d degrees of
//! freedom, and the optimum's is about ½·d·(m − n + 1), below it.

use posekit_pgo::synthetic::{generate_2d, generate_3d, SyntheticConfig, Trajectory};
use posekit_pgo::{
    evaluate, optimize_with_callback, IterationReport, LinearSolver, Objective, Optimizable,
    Options, PoseGraph, Solution,
};
use std::process::ExitCode;
use std::time::{Duration, Instant};

struct Args {
    poses: usize,
    kind: Trajectory,
    seed: u64,
    dim: u32,
    rotation_sigma: f64,
    translation_sigma: f64,
    loop_closure_probability: Option<f64>,
    solver: LinearSolver,
    budget_mib: Option<usize>,
    verbose: bool,
}

fn parse() -> Result<Args, String> {
    let mut a = Args {
        poses: 10_000,
        kind: Trajectory::Sphere,
        seed: 1,
        dim: 3,
        rotation_sigma: 0.02,
        translation_sigma: 0.05,
        loop_closure_probability: None,
        solver: LinearSolver::Auto,
        budget_mib: None,
        verbose: false,
    };
    let mut it = std::env::args().skip(1);
    fn value<T: std::str::FromStr>(v: Option<String>, what: &str) -> Result<T, String>
    where
        T::Err: std::fmt::Display,
    {
        let v = v.ok_or(format!("{what} needs a value"))?;
        // Accept 1e6 for counts too.
        v.parse::<T>().or_else(|e| {
            v.parse::<f64>()
                .ok()
                .filter(|x| x.fract() == 0.0 && *x >= 0.0)
                .and_then(|x| format!("{x:.0}").parse::<T>().ok())
                .ok_or(format!("{what}: {e}"))
        })
    }
    while let Some(arg) = it.next() {
        match arg.as_str() {
            "--poses" => a.poses = value(it.next(), "--poses")?,
            "--kind" => {
                a.kind = match it.next().as_deref() {
                    Some("sphere") => Trajectory::Sphere,
                    Some("grid") => Trajectory::Grid,
                    Some("torus") => Trajectory::Torus,
                    other => return Err(format!("unknown --kind {other:?} (sphere|grid|torus)")),
                }
            }
            "--seed" => a.seed = value(it.next(), "--seed")?,
            "--dim" => {
                a.dim = value(it.next(), "--dim")?;
                if a.dim != 2 && a.dim != 3 {
                    return Err("--dim must be 2 or 3".into());
                }
            }
            "--rotation-sigma" => a.rotation_sigma = value(it.next(), "--rotation-sigma")?,
            "--translation-sigma" => {
                a.translation_sigma = value(it.next(), "--translation-sigma")?;
            }
            "--loop-closure-probability" => {
                a.loop_closure_probability = Some(value(it.next(), "--loop-closure-probability")?);
            }
            "--solver" => {
                a.solver = match it.next().as_deref() {
                    Some("auto") => LinearSolver::Auto,
                    Some("direct") => LinearSolver::Direct,
                    Some("iterative") => LinearSolver::Iterative,
                    other => {
                        return Err(format!(
                            "unknown --solver {other:?} (auto|direct|iterative)"
                        ))
                    }
                }
            }
            "--budget-mib" => a.budget_mib = Some(value(it.next(), "--budget-mib")?),
            "--verbose" => a.verbose = true,
            "-h" | "--help" => {
                return Err(
                    "usage: scale [--poses N] [--kind sphere|grid|torus] [--seed S] \
                            [--dim 3|2] [--rotation-sigma X] [--translation-sigma X] \
                            [--loop-closure-probability P] [--solver auto|direct|iterative] \
                            [--budget-mib M] [--verbose]"
                        .into(),
                )
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(a)
}

/// `VmHWM` (peak resident set) and `VmRSS` of this process in bytes, from /proc (Linux).
fn memory() -> (Option<u64>, Option<u64>) {
    let Ok(s) = std::fs::read_to_string("/proc/self/status") else {
        return (None, None);
    };
    let field = |name: &str| {
        s.lines()
            .find(|l| l.starts_with(name))
            .and_then(|l| l.split_whitespace().nth(1))
            .and_then(|kb| kb.parse::<u64>().ok())
            .map(|kb| kb * 1024)
    };
    (field("VmHWM:"), field("VmRSS:"))
}

fn mib(b: Option<u64>) -> String {
    b.map_or("n/a".into(), |b| format!("{:.1} MiB", b as f64 / 1048576.0))
}

fn json_opt(b: Option<u64>) -> String {
    b.map_or("null".into(), |b| b.to_string())
}

fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

fn name(t: Trajectory) -> &'static str {
    match t {
        Trajectory::Sphere => "sphere",
        Trajectory::Grid => "grid",
        Trajectory::Torus => "torus",
    }
}

fn run<P: Optimizable>(
    args: &Args,
    config: &SyntheticConfig,
    graph: &PoseGraph<P>,
    ground_truth: &[P],
    num_loop_closures: usize,
    generation: Duration,
) -> Result<(), Box<dyn std::error::Error>> {
    let (n, m) = (graph.num_vertices(), graph.num_edges());
    let dof = if args.dim == 3 { 6.0 } else { 3.0 };
    let (hwm_gen, rss_gen) = memory();
    println!(
        "graph: SE({}) {} {} poses, {} edges ({} odometry, {} loop closures), seed {}",
        args.dim,
        name(args.kind),
        n,
        m,
        n.saturating_sub(1),
        num_loop_closures,
        args.seed
    );
    println!(
        "noise: σ_R = {} rad, σ_t = {}, loop-closure probability {}",
        config.rotation_sigma, config.translation_sigma, config.loop_closure_probability
    );
    println!(
        "generation: {:.3} s, resident {} (peak {})",
        secs(generation),
        mib(rss_gen),
        mib(hwm_gen)
    );

    let defaults = Options::default();
    let options = Options {
        linear_solver: args.solver,
        factor_memory_budget: args
            .budget_mib
            .map_or(defaults.factor_memory_budget, |m| m << 20),
        ..defaults
    };
    let verbose = args.verbose;
    let mut callback = |r: &IterationReport| {
        if verbose {
            println!(
                "  stage {} {:>8} it {:>3}  cost {:.10e}  step {:.3e}  λ {:.2e}  {}  CG {:>4}  t = {:.2} s",
                r.stage,
                r.objective.name(),
                r.iteration,
                r.cost,
                r.step_norm,
                r.lambda,
                if r.accepted { "accepted" } else { "rejected" },
                r.linear_iterations,
                r.elapsed.as_secs_f64()
            );
        }
    };
    let s: Solution<P> = optimize_with_callback(graph, &options, &mut callback)?;
    let (hwm_opt, rss_opt) = memory();

    let t = Instant::now();
    let truth_full = evaluate(graph, ground_truth, Objective::Full)?;
    let truth_chordal = evaluate(graph, ground_truth, Objective::Chordal)?;
    let eval_time = t.elapsed();

    println!("{}", s.summary());
    println!(
        "phases [s]: generation {:.3}  setup {:.3}  init {:.3}  {}  solver total {:.3}",
        secs(generation),
        secs(s.timings.setup),
        secs(s.timings.initialization),
        s.stages
            .iter()
            .map(|st| format!(
                "{} {:.3} ({} it)",
                st.objective,
                secs(st.time),
                st.iterations
            ))
            .collect::<Vec<_>>()
            .join("  "),
        secs(s.timings.total)
    );
    println!(
        "iterations: {} ({}), termination {:?}",
        s.iterations,
        s.stages
            .iter()
            .map(|st| st.iterations.to_string())
            .collect::<Vec<_>>()
            .join("+"),
        s.termination
    );
    println!(
        "linear solver: {:?} (budget {} MiB), CG iterations {}",
        s.linear_solver,
        options.factor_memory_budget >> 20,
        s.stages
            .iter()
            .map(|st| st.linear_iterations.to_string())
            .collect::<Vec<_>>()
            .join("+")
    );
    println!("final ½χ² {:.10e}", s.final_cost.value);
    println!(
        "at ground truth: ½χ² {:.10e}, chordal f {:.10e} ({:.3} s to evaluate)",
        truth_full.value,
        truth_chordal.value,
        secs(eval_time)
    );
    println!(
        "expected ½χ²: at the truth ½·{dof}·m = {:.1}, at the optimum ≈ ½·{dof}·(m − n + 1) = {:.1}; \
         final / truth = {:.6}",
        0.5 * dof * m as f64,
        0.5 * dof * (m + 1 - n) as f64,
        s.final_cost.value / truth_full.value
    );
    println!(
        "memory: peak resident {} (after generation {}), resident at the end {}",
        mib(hwm_opt),
        mib(hwm_gen),
        mib(rss_opt)
    );

    let stages = s
        .stages
        .iter()
        .map(|st| {
            format!(
                "{{\"objective\":\"{}\",\"time_s\":{},\"iterations\":{},\"accepted\":{},\"cg_iterations\":{},\"initial_cost\":{:e},\"final_cost\":{:e},\"termination\":\"{:?}\"}}",
                st.objective.name(),
                secs(st.time),
                st.iterations,
                st.accepted,
                st.linear_iterations,
                st.initial_cost,
                st.final_cost,
                st.termination
            )
        })
        .collect::<Vec<_>>()
        .join(",");
    println!(
        "RESULT {{\"dim\":{},\"kind\":\"{}\",\"poses\":{n},\"edges\":{m},\"loop_closures\":{num_loop_closures},\
         \"seed\":{},\"rotation_sigma\":{},\"translation_sigma\":{},\"loop_closure_probability\":{},\
         \"generation_s\":{},\"setup_s\":{},\"init_s\":{},\"optimization_s\":{},\"solver_total_s\":{},\
         \"stages\":[{stages}],\"iterations\":{},\"termination\":\"{:?}\",\"initial_cost\":{:e},\"final_cost\":{:e},\
         \"truth_cost\":{:e},\"truth_chordal\":{:e},\"peak_rss_bytes\":{},\"rss_after_generation_bytes\":{}}}",
        args.dim,
        name(args.kind),
        args.seed,
        config.rotation_sigma,
        config.translation_sigma,
        config.loop_closure_probability,
        secs(generation),
        secs(s.timings.setup),
        secs(s.timings.initialization),
        secs(s.timings.optimization),
        secs(s.timings.total),
        s.iterations,
        s.termination,
        s.initial_cost.value,
        s.final_cost.value,
        truth_full.value,
        truth_chordal.value,
        json_opt(hwm_opt),
        json_opt(rss_gen),
    );
    Ok(())
}

fn main() -> ExitCode {
    let args = match parse() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let probability = args
        .loop_closure_probability
        .unwrap_or(if args.kind == Trajectory::Grid {
            0.5
        } else {
            1.0
        });
    let config = SyntheticConfig {
        rotation_sigma: args.rotation_sigma,
        translation_sigma: args.translation_sigma,
        loop_closure_probability: probability,
        seed: args.seed,
        ..SyntheticConfig::new(args.kind, args.poses)
    };
    let t = Instant::now();
    let result = if args.dim == 3 {
        generate_3d(&config).map_err(Into::into).and_then(|s| {
            let g = t.elapsed();
            run(
                &args,
                &config,
                &s.graph,
                &s.ground_truth,
                s.num_loop_closures,
                g,
            )
        })
    } else {
        generate_2d(&config).map_err(Into::into).and_then(|s| {
            let g = t.elapsed();
            run(
                &args,
                &config,
                &s.graph,
                &s.ground_truth,
                s.num_loop_closures,
                g,
            )
        })
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}
