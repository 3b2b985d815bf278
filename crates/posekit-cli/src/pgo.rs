//! `posekit pgo IN.g2o -o OUT.g2o`: pose graph optimisation with posekit-pgo — a progress
//! line while it runs, a summary (costs, stages, iterations, time per phase) or JSON at the
//! end, the optimised graph written atomically, and optionally a picture of the trajectory
//! before and after.

use crate::out::{self, json_f64, JSON_VERSION};
use crate::plot::{self, PgoFigure};
use crate::traj;
use crate::Failure;
use clap::{Args, ValueEnum};
use indicatif::{ProgressBar, ProgressStyle};
use posekit::Pose3;
use posekit_pgo::{
    evaluate, initial_poses, optimize_with_callback, AnyPoseGraph, G2oFile, Initialization,
    IterationReport, LinearSolver, Objective, Optimizable, Options, Pose2, PoseGraph, ReadOptions,
    RobustKernel, Solution, SolveError, StageReport, Termination,
};
use serde_json::{json, Value};
use std::fmt::{self, Write as _};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

const AFTER_HELP: &str = "\
The pipeline (posekit-pgo's default): the gauge (the file's FIX vertices, else the first
vertex of each connected component, held at its value), the initialization (--init), then
Levenberg-Marquardt on SE-Sync's chordal objective (the continuation stage, which has a
wide basin of convergence), then on the requested objective (--objective) from there.
--no-continuation skips the chordal stage.

Objectives (their values in the tools' conventions):
  information  1/2 chi^2 = 1/2 sum e^T Omega e with e = Log(Z^-1 T_i^-1 T_j), the file's
               information matrices (GTSAM's graph.error)
  chordal      SE-Sync's f = sum kappa |R_j - R_i R_ij|_F^2 + tau |t_j - t_i - R_i t_ij|^2
  geodesic     f with the rotation term kappa |Log(R_j^-1 R_i R_ij)|^2
--robust huber:K or cauchy:K weighs every edge by a robust kernel of the whitened residual
(K in standard deviations, as GTSAM's and Ceres' Huber and Cauchy); the stages then
minimise the robust cost, while the reported initial and final costs are without kernel.

Initializations (--init): chordal (the chordal relaxation of Carlone et al. 2015, the
default), odometry (the measurements composed along the odometry edges, then along a
spanning tree), file (the file's VERTEX poses; a file without VERTEX lines falls back to
odometry).

Output: -o gets the graph with the optimised poses as its VERTEX lines (edges and FIX lines
unchanged), written beside and renamed on success, so that it is never half written.
--plot OUT.png or OUT.svg draws the trajectory (the odometry edges) before (at the
initialization) and after, and the loop closures thin and light: a top view for 2D graphs,
a top view (x-y) and a side view (x-z) for 3D ones, at equal scales on both axes (a side
view too flat to read is stretched vertically by 2, 5, 10, ..., as its caption says).

While it runs, a progress line (stage, iteration, cost) is shown on standard error if it
is a terminal (not with --quiet or --json). At the end a summary goes to standard error
(not with --quiet), or with --json one JSON object to standard output:
  posekit_json 1, command \"pgo\", file, output, plot (null without --plot)
  graph        {space: \"SE(3)\" | \"SE(2)\", poses, edges, odometry_edges, loop_closures,
               gauge (the fixed vertex ids)}
  options      {objective, continuation, init, robust (null or {kernel, k}),
               max_iterations, tolerance, linear_solver, memory_budget_bytes}
  linear_solver  the linear solver that ran: direct or iterative
  objective    the objective optimized (information, chordal or geodesic)
  initial, final   the objectives at the initialization and at the result, without
               kernel: {half_chi2, chordal_f, geodesic_f, objective (the optimized one)}
  stages       [{objective, initial_cost, final_cost (the minimised cost, with kernel),
               iterations, accepted, termination, time_s}]
  iterations, termination (of the last stage), converged
  information  {not_positive_definite, repaired}
  time_s       {load, setup, init, stages: [..], evaluate, write, plot, total}
Terminations: relative_decrease, step_norm, absolute_cost, max_iterations,
damping_limit (no decrease possible: a minimum to rounding), cost_increased, trivial.

Exit status: 0 on success (also when a stage stops at --max-iterations: a warning says
so), 1 if a file cannot be read or written, 2 for bad input (a malformed line, named by
file, line and column; a graph that cannot be optimised) or a bad command line.

Examples:
  posekit pgo examples/parking-garage.g2o -o parking-garage-opt.g2o --plot garage.png
  posekit pgo sphere2500.g2o -o out.g2o --init odometry --robust cauchy:1 --json";

/// The options of `posekit pgo`.
#[derive(Debug, Args)]
#[command(after_long_help = AFTER_HELP)]
pub struct PgoArgs {
    /// The pose graph (g2o: VERTEX_SE3:QUAT / EDGE_SE3:QUAT or VERTEX_SE2 / EDGE_SE2,
    /// FIX; `-` for standard input).
    #[arg(value_name = "IN.g2o")]
    input: PathBuf,

    /// Where to write the optimised graph (replaced atomically).
    #[arg(short, long, value_name = "OUT.g2o")]
    output: PathBuf,

    /// Where to start.
    #[arg(long, value_enum, value_name = "HOW", default_value_t = InitArg::Chordal)]
    init: InitArg,

    /// The objective to minimise.
    #[arg(long, value_enum, value_name = "OBJ", default_value_t = ObjectiveArg::Information)]
    objective: ObjectiveArg,

    /// Minimise the objective straight from the initialization (no chordal stage first).
    #[arg(long)]
    no_continuation: bool,

    /// A robust kernel on every edge: huber:K or cauchy:K (K > 0; `huber` is huber:1).
    #[arg(long, value_name = "KERNEL:K", value_parser = parse_kernel)]
    robust: Option<RobustKernel>,

    /// The iteration limit of each stage.
    #[arg(long, value_name = "N", default_value_t = 100)]
    max_iterations: usize,

    /// Stop a stage when a step decreases the cost by less than this fraction.
    #[arg(long, value_name = "X", default_value = "1e-8", value_parser = parse_tolerance)]
    tolerance: f64,

    /// How the linear systems are solved: `auto` is sparse Cholesky while its factor fits
    /// --memory-budget, else conjugate gradients with a subgraph preconditioner.
    #[arg(long, value_enum, value_name = "HOW", default_value_t = LinearArg::Auto)]
    linear_solver: LinearArg,

    /// The most memory, in GiB, a Cholesky factor may take (with `--linear-solver auto`, and
    /// for the preconditioner of `iterative`).
    #[arg(long, value_name = "GIB", default_value = "3", value_parser = parse_budget)]
    memory_budget: f64,

    /// Draw the trajectory before and after to OUT.png or OUT.svg (replaced atomically).
    #[arg(long, value_name = "OUT")]
    plot: Option<PathBuf>,

    /// Print the result as JSON on standard output (see --help for its fields).
    #[arg(long)]
    json: bool,

    /// No progress line and no summary (errors and warnings are still printed).
    #[arg(short, long)]
    quiet: bool,
}

/// `--linear-solver`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum LinearArg {
    /// Direct below the memory budget, iterative above it.
    Auto,
    /// Sparse supernodal Cholesky (posekit's for small supernodes, faer's for large), whatever its size.
    Direct,
    /// Preconditioned conjugate gradients.
    Iterative,
}

impl LinearArg {
    const fn solver(self) -> LinearSolver {
        match self {
            Self::Auto => LinearSolver::Auto,
            Self::Direct => LinearSolver::Direct,
            Self::Iterative => LinearSolver::Iterative,
        }
    }
}

/// The name of the linear solver that ran, for the summary and the JSON.
const fn linear_name(s: LinearSolver) -> &'static str {
    match s {
        LinearSolver::Auto => "auto",
        LinearSolver::Direct => "direct",
        LinearSolver::Iterative => "iterative",
    }
}

/// `--memory-budget`: GiB, finite and > 0.
fn parse_budget(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x > 0.0 && x < 1e9 => Ok(x),
        _ => Err(format!("expected a positive number of GiB, found '{s}'")),
    }
}

/// `--init`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum InitArg {
    /// The chordal relaxation (rotations, then translations, by linear least squares).
    Chordal,
    /// The odometry composed from the gauge (a spanning tree for the rest).
    Odometry,
    /// The file's VERTEX poses.
    File,
}

impl InitArg {
    const fn initialization(self) -> Initialization {
        match self {
            Self::Chordal => Initialization::Chordal,
            Self::Odometry => Initialization::SpanningTree,
            Self::File => Initialization::Graph,
        }
    }

    const fn name(self) -> &'static str {
        match self {
            Self::Chordal => "chordal",
            Self::Odometry => "odometry",
            Self::File => "file",
        }
    }
}

/// `--objective`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveArg {
    /// ½χ² with the file's information matrices (GTSAM's objective).
    Information,
    /// SE-Sync's chordal objective f.
    Chordal,
    /// The geodesic objective (the rotation error's angle squared).
    Geodesic,
}

impl ObjectiveArg {
    const fn objective(self) -> Objective {
        match self {
            Self::Information => Objective::Full,
            Self::Chordal => Objective::Chordal,
            Self::Geodesic => Objective::Geodesic,
        }
    }
}

/// The command line's name of an objective.
const fn objective_name(o: Objective) -> &'static str {
    match o {
        Objective::Full => "information",
        Objective::G2o => "g2o",
        Objective::Chordal => "chordal",
        Objective::Geodesic => "geodesic",
    }
}

/// The name of an objective's value.
const fn value_name(o: Objective) -> &'static str {
    match o {
        Objective::Full => "½χ²",
        Objective::G2o => "g2o χ²",
        Objective::Chordal => "chordal f",
        Objective::Geodesic => "geodesic f",
    }
}

fn parse_kernel(s: &str) -> Result<RobustKernel, String> {
    let (name, k) = match s.split_once(':') {
        Some((name, k)) => match k.trim().parse::<f64>() {
            Ok(k) if k.is_finite() && k > 0.0 => (name, k),
            _ => return Err(format!("'{k}' is not a finite number > 0")),
        },
        None => (s, 1.0),
    };
    match name.trim().to_ascii_lowercase().as_str() {
        "huber" => Ok(RobustKernel::Huber(k)),
        "cauchy" => Ok(RobustKernel::Cauchy(k)),
        _ => Err(format!(
            "unknown kernel '{name}' (expected huber:K or cauchy:K)"
        )),
    }
}

fn parse_tolerance(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!("'{s}' is not a finite number ≥ 0")),
    }
}

const fn kernel_name(k: RobustKernel) -> &'static str {
    match k {
        RobustKernel::Huber(_) => "huber",
        RobustKernel::Cauchy(_) => "cauchy",
    }
}

/// A pose the picture can place: its position.
trait Position: Optimizable {
    /// 2D graphs get a top view only.
    const PLANAR: bool;
    fn position(&self) -> [f64; 3];
}

impl Position for Pose3 {
    const PLANAR: bool = false;
    fn position(&self) -> [f64; 3] {
        self.translation().to_array()
    }
}

impl Position for Pose2 {
    const PLANAR: bool = true;
    fn position(&self) -> [f64; 3] {
        [self.x, self.y, 0.0]
    }
}

/// The progress line on standard error (or nothing).
struct Progress {
    bar: Option<ProgressBar>,
}

impl Progress {
    fn new(show: bool) -> Self {
        let bar = show.then(|| {
            let bar = ProgressBar::new_spinner();
            if let Ok(style) = ProgressStyle::with_template("{spinner:.cyan} {elapsed:>3} {msg}") {
                bar.set_style(style);
            }
            bar.enable_steady_tick(Duration::from_millis(100));
            bar
        });
        Self { bar }
    }

    fn set(&self, message: impl FnOnce() -> String) {
        if let Some(bar) = &self.bar {
            bar.set_message(message());
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// An error of posekit-pgo about the file: `FILE:LINE: …` when it names a line (its
/// messages then start with `line N: `), else `FILE: …`.
fn file_failure(name: &str, e: &impl fmt::Display) -> Failure {
    let message = e.to_string();
    if let Some((line, rest)) = message
        .strip_prefix("line ")
        .and_then(|m| m.split_once(": "))
    {
        if line.parse::<usize>().is_ok() {
            return Failure::Input(format!("{name}:{line}: {rest}"));
        }
    }
    Failure::Input(format!("{name}: {message}"))
}

fn solve_failure(name: &str, e: &SolveError) -> Failure {
    match e {
        SolveError::Graph(g) => file_failure(name, g),
        other => Failure::Input(format!("{name}: cannot optimize: {other}")),
    }
}

/// The three objectives at a set of poses.
#[derive(Clone, Copy, Debug)]
struct Costs {
    half_chi2: f64,
    chordal: f64,
    geodesic: f64,
}

impl Costs {
    fn at<P: Optimizable>(graph: &PoseGraph<P>, poses: &[P]) -> Result<Self, SolveError> {
        Ok(Self {
            half_chi2: evaluate(graph, poses, Objective::Full)?.value,
            chordal: evaluate(graph, poses, Objective::Chordal)?.value,
            geodesic: evaluate(graph, poses, Objective::Geodesic)?.value,
        })
    }

    const fn of(&self, o: Objective) -> f64 {
        match o {
            Objective::Chordal => self.chordal,
            Objective::Geodesic => self.geodesic,
            _ => self.half_chi2,
        }
    }

    fn to_json(self, objective: Objective) -> Value {
        json!({
            "half_chi2": json_f64(self.half_chi2),
            "chordal_f": json_f64(self.chordal),
            "geodesic_f": json_f64(self.geodesic),
            "objective": json_f64(self.of(objective)),
        })
    }
}

/// Everything the summary and the JSON report.
struct Report {
    file: String,
    output: String,
    plot: Option<String>,
    space: &'static str,
    poses: usize,
    edges: usize,
    odometry_edges: usize,
    gauge: Vec<u64>,
    linear_solver: LinearSolver,
    options: Options,
    init: InitArg,
    initial: Costs,
    final_: Costs,
    stages: Vec<StageReport>,
    iterations: usize,
    termination: Termination,
    not_positive_definite: usize,
    repaired: usize,
    time: Phases,
}

/// Wall time per phase.
#[derive(Default)]
struct Phases {
    load: Duration,
    setup: Duration,
    init: Duration,
    /// The initial poses recomputed for the report and the picture, and the objectives.
    evaluate: Duration,
    write: Duration,
    plot: Option<Duration>,
    total: Duration,
}

/// Runs `posekit pgo`.
///
/// # Errors
/// [`Failure::Io`] if a file cannot be read or written, [`Failure::Input`] for a
/// malformed file or a graph that cannot be optimised.
pub fn run(args: &PgoArgs) -> Result<(), Failure> {
    let start = Instant::now();
    if let Some(path) = &args.plot {
        plot::check_extension(path)?;
    }
    let options = Options {
        objective: args.objective.objective(),
        continuation: !args.no_continuation,
        initialization: args.init.initialization(),
        kernel: args.robust,
        max_iterations: args.max_iterations,
        relative_tolerance: args.tolerance,
        linear_solver: args.linear_solver.solver(),
        factor_memory_budget: (args.memory_budget * (1u64 << 30) as f64) as usize,
        ..Options::default()
    };
    options
        .validate()
        .map_err(|e| Failure::Input(e.to_string()))?;
    let progress = Progress::new(!args.quiet && !args.json && std::io::stderr().is_terminal());
    let stdin = args.input.as_os_str() == "-";
    let name = if stdin {
        "<stdin>".to_owned()
    } else {
        args.input.display().to_string()
    };
    progress.set(|| format!("reading {name}"));
    let bytes = if stdin {
        traj::slurp(&name, std::io::stdin().lock())?
    } else {
        std::fs::read(&args.input).map_err(|e| Failure::Io(format!("cannot read {name}: {e}")))?
    };
    let file = G2oFile::parse_bytes(&bytes, &ReadOptions::default())
        .map_err(|e| Failure::Input(format!("{name}:{}: {}", e.line, traj::column_message(&e))))?;
    drop(bytes);
    let graph = AnyPoseGraph::from_g2o(&file).map_err(|e| file_failure(&name, &e))?;
    drop(file);
    let load = start.elapsed();
    // Fail now, not after the work, if an output cannot be created where it is to go.
    out::Destination::of(&args.output)?.check()?;
    if let Some(path) = &args.plot {
        out::Destination::of(path)?.check()?;
    }
    let job = Job {
        args,
        name: &name,
        options,
        progress: &progress,
        start,
        load,
    };
    let report = match &graph {
        AnyPoseGraph::Se3(g) => job.run(g)?,
        AnyPoseGraph::Se2(g) => job.run(g)?,
    };
    drop(progress);
    for (k, st) in report.stages.iter().enumerate() {
        if st.termination == Termination::MaxIterations {
            eprintln!(
                "warning: {name}: stage {} ({}) stopped at the iteration limit ({}) before \
                 converging",
                k + 1,
                objective_name(st.objective),
                args.max_iterations
            );
        }
    }
    if report.repaired > 0 {
        eprintln!(
            "warning: {name}: {} information matrices are not positive definite; the \
             nearest positive definite ones were used",
            report.repaired
        );
    }
    if args.json {
        out::print_json(&to_json(&report))
    } else {
        if !args.quiet {
            eprint!("{}", to_text(&report));
        }
        Ok(())
    }
}

/// One run's settings, shared by both pose spaces.
struct Job<'a> {
    args: &'a PgoArgs,
    name: &'a str,
    options: Options,
    progress: &'a Progress,
    start: Instant,
    load: Duration,
}

impl Job<'_> {
    fn run<P: Position>(&self, graph: &PoseGraph<P>) -> Result<Report, Failure> {
        let (args, name, options) = (self.args, self.name, &self.options);
        let stage_count = if options.continuation && options.objective != Objective::Chordal {
            2
        } else {
            1
        };
        self.progress.set(|| {
            format!(
                "{} initialization of {} poses",
                args.init.name(),
                graph.num_vertices()
            )
        });
        let solution: Solution<P> =
            optimize_with_callback(graph, options, |r: &IterationReport| {
                self.progress.set(|| {
                    format!(
                        "stage {}/{stage_count} {:<11} iteration {:>3}  {} {:.6e}  λ {:.1e}",
                        r.stage + 1,
                        objective_name(r.objective),
                        r.iteration,
                        value_name(r.objective),
                        r.cost,
                        r.lambda
                    )
                });
            })
            .map_err(|e| solve_failure(name, &e))?;

        // The start, recomputed (the solver does not return it), on the graph the solver
        // used: the one with repaired information matrices if any were repaired.
        self.progress.set(|| "evaluating the objectives".to_owned());
        let t = Instant::now();
        let repaired_graph;
        let used = if solution.information.repaired > 0 {
            let mut g = graph.clone();
            g.repair_information(options.information_repair)
                .map_err(|e| file_failure(name, &e))?;
            repaired_graph = g;
            &repaired_graph
        } else {
            graph
        };
        let start =
            initial_poses(used, options.initialization).map_err(|e| solve_failure(name, &e))?;
        let initial = Costs::at(used, &start).map_err(|e| solve_failure(name, &e))?;
        let final_ = Costs::at(used, &solution.poses).map_err(|e| solve_failure(name, &e))?;
        let evaluate_time = t.elapsed();

        self.progress
            .set(|| format!("writing {}", args.output.display()));
        let t = Instant::now();
        let mut optimized = graph.clone();
        for (k, pose) in solution.poses.iter().enumerate() {
            optimized
                .set_initial(k, *pose)
                .map_err(|e| file_failure(name, &e))?;
        }
        out::write_atomically(&args.output, |w, out_name| {
            optimized
                .write_g2o(w)
                .map_err(|e| out::write_failure(out_name, &e))
        })?;
        let write = t.elapsed();

        let odometry_edges = graph
            .edges()
            .iter()
            .filter(|e| graph.is_odometry(e))
            .count();
        let ids: Vec<u64> = graph.vertices().iter().map(|v| v.id).collect();
        let plot_time = match &args.plot {
            None => None,
            Some(path) => {
                self.progress.set(|| format!("drawing {}", path.display()));
                let t = Instant::now();
                let figure_title = title(
                    name,
                    graph.num_vertices(),
                    graph.num_edges(),
                    options.objective,
                    initial.of(options.objective),
                    final_.of(options.objective),
                );
                draw(
                    path,
                    graph,
                    &start,
                    &solution.poses,
                    figure_title,
                    format!(
                        "before: {}, {} {}",
                        start_name(args.init, graph),
                        value_name(options.objective),
                        short(initial.of(options.objective))
                    ),
                    format!(
                        "after: {} {}",
                        value_name(options.objective),
                        short(final_.of(options.objective))
                    ),
                )?;
                Some(t.elapsed())
            }
        };
        Ok(Report {
            file: name.to_owned(),
            output: args.output.display().to_string(),
            plot: args.plot.as_ref().map(|p| p.display().to_string()),
            space: P::SPACE,
            poses: graph.num_vertices(),
            edges: graph.num_edges(),
            odometry_edges,
            gauge: solution.gauge.iter().map(|&k| ids[k]).collect(),
            linear_solver: solution.linear_solver,
            options: *options,
            init: args.init,
            initial,
            final_,
            iterations: solution.iterations,
            termination: solution.termination,
            not_positive_definite: solution.information.not_positive_definite,
            repaired: solution.information.repaired,
            time: Phases {
                load: self.load,
                setup: solution.timings.setup,
                init: solution.timings.initialization,
                evaluate: evaluate_time,
                write,
                plot: plot_time,
                total: self.start.elapsed(),
            },
            stages: solution.stages,
        })
    }
}

/// What the optimizer started from, for the picture's legend.
fn start_name<P: Position>(init: InitArg, graph: &PoseGraph<P>) -> &'static str {
    match init {
        InitArg::Chordal => "chordal initialization",
        InitArg::Odometry => "odometry initialization",
        InitArg::File if graph.initial_values().is_some() => "the file's poses",
        InitArg::File => "odometry (the file has no VERTEX lines)",
    }
}

/// A number with 7 significant digits, for titles and legends.
fn short(x: f64) -> String {
    let mut s = String::new();
    crate::table::format_number(x, Some(7), &mut s);
    s
}

/// A number with 10 significant digits, for the summary.
fn long(x: f64) -> String {
    let mut s = String::new();
    crate::table::format_number(x, Some(10), &mut s);
    s
}

fn title(
    name: &str,
    poses: usize,
    edges: usize,
    objective: Objective,
    initial: f64,
    final_: f64,
) -> String {
    let file = Path::new(name)
        .file_name()
        .map_or_else(|| name.to_owned(), |f| f.to_string_lossy().into_owned());
    format!(
        "{file}: {poses} poses, {edges} edges — {} {} → {}",
        value_name(objective),
        short(initial),
        short(final_)
    )
}

/// The picture: odometry chains in id order, the other edges as loop closures.
fn draw<P: Position>(
    path: &Path,
    graph: &PoseGraph<P>,
    before: &[P],
    after: &[P],
    title: String,
    before_label: String,
    after_label: String,
) -> Result<(), Failure> {
    let vertices = graph.vertices();
    // Odometry edges (ids i → i + 1, or i + 1 → i) link consecutive ids: chains in id order.
    let mut order: Vec<usize> = (0..vertices.len()).collect();
    order.sort_by_key(|&k| vertices[k].id);
    let mut odometry = std::collections::HashSet::new();
    let mut loops = Vec::new();
    for e in graph.edges() {
        let (a, b) = (vertices[e.from].id, vertices[e.to].id);
        if a.checked_add(1) == Some(b) {
            odometry.insert((e.from, e.to));
        } else if b.checked_add(1) == Some(a) {
            odometry.insert((e.to, e.from));
        } else {
            loops.push((e.from, e.to));
        }
    }
    let mut chains: Vec<Vec<usize>> = Vec::new();
    let mut current: Vec<usize> = Vec::new();
    for w in order.windows(2) {
        if odometry.contains(&(w[0], w[1])) {
            if current.is_empty() {
                current.push(w[0]);
            }
            current.push(w[1]);
        } else if !current.is_empty() {
            chains.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        chains.push(current);
    }
    let before: Vec<[f64; 3]> = before.iter().map(Position::position).collect();
    let after: Vec<[f64; 3]> = after.iter().map(Position::position).collect();
    plot::draw_pgo(
        path,
        &PgoFigure {
            title,
            planar: P::PLANAR,
            before: &before,
            after: &after,
            chains: &chains,
            loops: &loops,
            before_label,
            after_label,
        },
    )
}

fn ms(d: Duration) -> String {
    format!("{:.1} ms", d.as_secs_f64() * 1e3)
}

fn to_text(r: &Report) -> String {
    let mut s = String::new();
    let o = &r.options;
    let _ = writeln!(
        s,
        "file         {}: {}, {} poses, {} edges ({} odometry, {} loop closures)",
        r.file,
        r.space,
        r.poses,
        r.edges,
        r.odometry_edges,
        r.edges - r.odometry_edges
    );
    let mut pipeline = format!("{} initialization", r.init.name());
    for st in &r.stages {
        let _ = write!(pipeline, " → {}", objective_name(st.objective));
    }
    if let Some(k) = o.kernel {
        let _ = write!(pipeline, ", robust {}:{}", kernel_name(k), k.k());
    }
    let _ = writeln!(
        s,
        "pipeline     {pipeline} (Levenberg–Marquardt, tolerance {:e}, at most {} iterations per stage, {} linear solves)",
        o.relative_tolerance,
        o.max_iterations,
        linear_name(r.linear_solver)
    );
    let gauge: Vec<String> = r.gauge.iter().take(5).map(u64::to_string).collect();
    let _ = writeln!(
        s,
        "gauge        {}{}{}",
        match r.gauge.len() {
            0 => "none",
            1 => "vertex ",
            _ => "vertices ",
        },
        gauge.join(", "),
        if r.gauge.len() > 5 {
            format!(", … ({} fixed)", r.gauge.len())
        } else {
            String::new()
        }
    );
    let _ = writeln!(s, "cost         {:<18} final", "initial");
    for (label, objective) in [
        ("½χ²", Objective::Full),
        ("chordal f", Objective::Chordal),
        ("geodesic f", Objective::Geodesic),
    ] {
        let (initial, final_) = (long(r.initial.of(objective)), long(r.final_.of(objective)));
        if objective == o.objective {
            let _ = writeln!(s, "  {label:<10} {initial:<18} {final_:<18} (optimized)");
        } else {
            let _ = writeln!(s, "  {label:<10} {initial:<18} {final_}");
        }
    }
    for (k, st) in r.stages.iter().enumerate() {
        let _ = writeln!(
            s,
            "stage {}      {:<11} {:>3} iterations ({} accepted), {} → {}, {}, {}",
            k + 1,
            objective_name(st.objective),
            st.iterations,
            st.accepted,
            short(st.initial_cost),
            short(st.final_cost),
            st.termination.name().replace('_', " "),
            ms(st.time)
        );
    }
    let _ = writeln!(
        s,
        "termination  {} ({}), {} iterations",
        r.termination.name().replace('_', " "),
        if r.termination.converged() || r.termination == Termination::DampingLimit {
            "converged"
        } else {
            "not converged"
        },
        r.iterations
    );
    let t = &r.time;
    let mut phases = format!(
        "load {}, setup {}, init {}",
        ms(t.load),
        ms(t.setup),
        ms(t.init)
    );
    for (k, st) in r.stages.iter().enumerate() {
        let _ = write!(phases, ", stage {} {}", k + 1, ms(st.time));
    }
    let _ = write!(
        phases,
        ", evaluate {}, write {}",
        ms(t.evaluate),
        ms(t.write)
    );
    if let Some(p) = t.plot {
        let _ = write!(phases, ", plot {}", ms(p));
    }
    let _ = writeln!(s, "time         {phases}; total {}", ms(t.total));
    let mut wrote = r.output.clone();
    if let Some(p) = &r.plot {
        let _ = write!(wrote, ", {p}");
    }
    let _ = writeln!(s, "wrote        {wrote}");
    s
}

fn to_json(r: &Report) -> Value {
    let o = &r.options;
    let secs = |d: Duration| json_f64(d.as_secs_f64());
    let stages: Vec<Value> = r
        .stages
        .iter()
        .map(|st| {
            json!({
                "objective": objective_name(st.objective),
                "initial_cost": json_f64(st.initial_cost),
                "final_cost": json_f64(st.final_cost),
                "iterations": st.iterations,
                "accepted": st.accepted,
                "termination": st.termination.name(),
                "time_s": secs(st.time),
            })
        })
        .collect();
    json!({
        "posekit_json": JSON_VERSION,
        "command": "pgo",
        "file": r.file,
        "output": r.output,
        "plot": r.plot,
        "graph": {
            "space": r.space,
            "poses": r.poses,
            "edges": r.edges,
            "odometry_edges": r.odometry_edges,
            "loop_closures": r.edges - r.odometry_edges,
            "gauge": r.gauge,
        },
        "options": {
            "objective": objective_name(o.objective),
            "continuation": o.continuation,
            "init": r.init.name(),
            "robust": o.kernel.map_or(Value::Null, |k| json!({
                "kernel": kernel_name(k),
                "k": json_f64(k.k()),
            })),
            "max_iterations": o.max_iterations,
            "tolerance": json_f64(o.relative_tolerance),
            "linear_solver": linear_name(o.linear_solver),
            "memory_budget_bytes": o.factor_memory_budget,
        },
        "linear_solver": linear_name(r.linear_solver),
        "objective": objective_name(o.objective),
        "initial": r.initial.to_json(o.objective),
        "final": r.final_.to_json(o.objective),
        "stages": stages,
        "iterations": r.iterations,
        "termination": r.termination.name(),
        "converged": r.termination.converged() || r.termination == Termination::DampingLimit,
        "information": {
            "not_positive_definite": r.not_positive_definite,
            "repaired": r.repaired,
        },
        "time_s": {
            "load": secs(r.time.load),
            "setup": secs(r.time.setup),
            "init": secs(r.time.init),
            "stages": r.stages.iter().map(|st| secs(st.time)).collect::<Vec<_>>(),
            "evaluate": secs(r.time.evaluate),
            "write": secs(r.time.write),
            "plot": r.time.plot.map_or(Value::Null, secs),
            "total": secs(r.time.total),
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kernels_parse() {
        assert_eq!(parse_kernel("huber:1.5"), Ok(RobustKernel::Huber(1.5)));
        assert_eq!(parse_kernel("Cauchy:2"), Ok(RobustKernel::Cauchy(2.0)));
        assert_eq!(parse_kernel("huber"), Ok(RobustKernel::Huber(1.0)));
        assert!(parse_kernel("huber:0").is_err());
        assert!(parse_kernel("huber:nan").is_err());
        assert!(parse_kernel("tukey:1").is_err());
    }

    #[test]
    fn line_errors_name_the_file_and_line() {
        let e = posekit_pgo::GraphError::SelfLoop {
            id: 3,
            line: Some(7),
        };
        match file_failure("g.g2o", &e) {
            Failure::Input(m) => assert_eq!(m, "g.g2o:7: edge from vertex 3 to itself"),
            other => panic!("{other:?}"),
        }
        let e = posekit_pgo::GraphError::SelfLoop { id: 3, line: None };
        match file_failure("g.g2o", &e) {
            Failure::Input(m) => assert_eq!(m, "g.g2o: edge from vertex 3 to itself"),
            other => panic!("{other:?}"),
        }
    }
}
