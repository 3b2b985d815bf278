//! Pose graph optimisation on the manifold: Levenberg–Marquardt and Gauss–Newton with
//! analytic Jacobians and a sparse Cholesky factorisation whose symbolic part is computed
//! once, and the default pipeline that reaches the best known optima.
//!
//! ```
//! use posekit_pgo::{optimize, Objective, Options, PoseGraph3};
//! let graph = PoseGraph3::read_g2o(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/smallGrid3D.g2o"))?;
//! let solution = optimize(&graph, &Options::default())?;
//! assert_eq!(solution.final_cost.objective, Objective::Full);
//! // GTSAM's LM from its chordal start stops at ½χ² = 517.925 (tests/data/oracle.json)
//! assert!(solution.final_cost.value <= 517.9253414);
//! println!("{}", solution.summary());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## The pipeline ([`Options::default`])
//!
//! 1. the gauge: the graph's `FIX` vertices, else the first vertex of each connected
//!    component (held at its initial value, or at the identity);
//! 2. chordal initialisation ([`Initialization::Chordal`]);
//! 3. **continuation**: minimise the chordal objective (b) first, then
//! 4. refine on the requested objective (default (a), [`Objective::Full`]).
//!
//! Step 3 is what lands at the best known optimum on graphs with large rotation noise: LM on
//! (a) straight from the chordal start stalls there (GTSAM's pipeline does), while (b) has a
//! much wider basin of convergence — SE-Sync certifies its minimisers as global on these
//! benchmarks — and its minimiser is close to that of (a). Set [`Options::continuation`]
//! to `false` for the plain LM from the initialisation.
//!
//! ## One iteration
//!
//! Each edge's residual is a function of `Δ = Z⁻¹ T_i⁻¹ T_j`, perturbed on the right
//! (`T ← T ∘ Exp(δ)`); its Jacobians are `J_j = D(Δ)` and `J_i = −D(Δ) Ad(T_j⁻¹ T_i)`, with
//! `D = Jr⁻¹(e)` for the full objective (checked against finite differences in the tests).
//! The normal equations `H = Σ Jᵀ Ω J`, `g = Σ Jᵀ Ω e` are assembled block by block straight
//! into the value array of the factorisation (see `sparse.rs`), damped as
//! `H + λ·diag(H)` (Marquardt's scaling, diagonal clamped to [1e-6, 1e32] as Ceres does),
//! and solved by a supernodal Cholesky (`sparse.rs`). The gain ratio ρ = actual / predicted
//! decrease accepts the step when ρ > 0 and updates λ as Nielsen's rule does
//! (λ ← λ·max(⅓, 1 − (2ρ − 1)³) on success, λ ← λν, ν ← 2ν on failure). Robust kernels
//! weigh each edge by ρ'(s) (IRLS). Once steps are small, a stage may end on a chord step
//! (the next step solved with the previous factorisation, [`Options::relative_tolerance`]).
//!
//! ## Large graphs: the iterative linear solver
//!
//! On mesh-like graphs the Cholesky factor grows faster than the graph (Ω(n log n) entries:
//! 11 GiB at 10⁶ poses of the scale benchmark). With [`LinearSolver::Auto`] (the default),
//! a system whose factor would exceed [`Options::factor_memory_budget`] (estimated from the
//! block column counts of the fill-reducing ordering, before any scalar structure exists) is
//! solved by preconditioned conjugate gradients instead, the chordal initialisation's
//! systems too. The preconditioner is the exact factor of a *subgraph* (Dellaert et al.,
//! IROS 2010): a spanning tree plus as many evenly spread loop closures as fit the budget
//! (block Jacobi if not even the tree does). CG from 0 keeps the model decrease that the
//! gain ratio uses exact for every iterate, so an inexact step is a valid LM step; CG stops
//! when the quadratic model stalls (1e-6 relative), and LM's own tests decide convergence,
//! so the iterative path lands at the direct path's optimum. The CG iterations are reported
//! in [`IterationReport::linear_iterations`].
//!
//! A stage stops when an accepted step decreases the cost by less than
//! [`Options::relative_tolerance`] relatively, when the step's norm falls below
//! [`Options::step_tolerance`], when the cost is below [`Options::absolute_tolerance`], at
//! [`Options::max_iterations`], or when λ exceeds 1e20 (no decrease possible).

// Matrix code indexes rows and columns: range loops say what they do.
#![allow(clippy::needless_range_loop)]

use crate::graph::{GraphError, GraphPose, InformationReport, PoseGraph};
use crate::group::{mat_nn, mat_tn, mat_tv, Group, Mat, Se2, Se3};
use crate::init::{initialize, Initialization};
pub use crate::linear::LinearSolver;
use crate::linear::{LinearConfig, LinearSystem};
use crate::objective::{Cost, Objective, RobustKernel};
use crate::pcg::PcgTolerance;
use crate::pose2::Pose2;
use crate::problem::{Problem, Structure, NONE};
use crate::InformationRepair;
use core::fmt;
use posekit::Pose3;
use std::time::{Duration, Instant};

/// The nonlinear least-squares method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Method {
    /// Levenberg–Marquardt with Marquardt's diagonal scaling and Nielsen's λ update.
    #[default]
    LevenbergMarquardt,
    /// Gauss–Newton: the undamped step, taken while it decreases the cost.
    GaussNewton,
}

/// The options of [`optimize`].
///
/// ```
/// use posekit_pgo::{Initialization, Method, Objective, Options, RobustKernel};
/// let o = Options {
///     objective: Objective::Chordal,
///     method: Method::GaussNewton,
///     kernel: Some(RobustKernel::Cauchy(1.0)),
///     initialization: Initialization::SpanningTree,
///     ..Options::default()
/// };
/// assert!(o.validate().is_ok());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// The objective to minimise (default (a), [`Objective::Full`]).
    pub objective: Objective,
    /// Minimise the chordal objective (b) first, then `objective` from its minimiser
    /// (default `true`; no effect when `objective` is [`Objective::Chordal`]).
    pub continuation: bool,
    /// Where to start (default [`Initialization::Chordal`]).
    pub initialization: Initialization,
    /// LM (default) or GN.
    pub method: Method,
    /// A robust kernel, applied to every edge in every stage (default none).
    pub kernel: Option<RobustKernel>,
    /// The iteration limit of each stage (default 100).
    pub max_iterations: usize,
    /// Stop when an accepted step decreases the cost by less than this fraction (default
    /// 1e-8: by then LM converges fast enough that the remaining gap to the local minimum is
    /// far below 1e-6 relative on the benchmark files; GTSAM's default is 1e-5). The last
    /// stage also stops after a *chord step*: once steps are small, the next one is first
    /// solved with the previous factorisation, and if its predicted decrease is below this
    /// fraction it is taken (when it lowers the cost) instead of factorising once more only
    /// to confirm convergence (on 72 noisy synthetic graphs, 36 in 3D and 36 in 2D, the
    /// final costs moved by at most 8e-8 relative).
    pub relative_tolerance: f64,
    /// The relative tolerance of the continuation stage (default 1e-3: its result only has
    /// to be in the basin of the final objective's minimiser). It ends on a chord step (see
    /// [`Options::relative_tolerance`]) only if that step predicts at most 1e-6 relative —
    /// where it ends anyway.
    pub continuation_tolerance: f64,
    /// Stop when the step's Euclidean norm (in tangent coordinates) is below this (default
    /// 1e-12).
    pub step_tolerance: f64,
    /// Stop when the cost is below this (default 0: off).
    pub absolute_tolerance: f64,
    /// The initial λ of LM (default 1e-8, relative to the diagonal of H: nearly a
    /// Gauss–Newton step, as GTSAM's default λ = 1e-5 on these information scales; the gain
    /// ratio raises it where the model is poor).
    pub initial_lambda: f64,
    /// The initial λ of the stage that follows the continuation (default 1e-12). That stage
    /// starts at the chordal minimiser, close to the final objective's, where undamped steps
    /// are accepted and converge quadratically; starting at `initial_lambda` instead costs
    /// iterations (one factorisation each) while Nielsen's update lowers λ by at most 3× per
    /// step — on ill-conditioned graphs (parking-garage: information eigenvalues 1e-10
    /// apart) λ = 1e-8 truncates the weak directions and doubles the iterations. The first
    /// stage keeps `initial_lambda`: there the start can be far off.
    pub refinement_lambda: f64,
    /// What to do with information matrices that are not positive definite (their
    /// diagonal blocks are): default the nearest positive definite matrix (the repair is
    /// reported in [`Solution::information`]); [`InformationRepair::Refuse`] refuses.
    pub information_repair: InformationRepair,
    /// Direct or iterative linear solves (default [`LinearSolver::Auto`]: direct when the
    /// factor fits [`Options::factor_memory_budget`]).
    pub linear_solver: LinearSolver,
    /// The most bytes of Cholesky factor values a linear system may take (default 3 GiB):
    /// [`LinearSolver::Auto`] solves iteratively above it, and the iterative solver's
    /// preconditioner is chosen to fit it.
    pub factor_memory_budget: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            objective: Objective::Full,
            continuation: true,
            initialization: Initialization::Chordal,
            method: Method::LevenbergMarquardt,
            kernel: None,
            max_iterations: 100,
            relative_tolerance: 1e-8,
            continuation_tolerance: 1e-3,
            step_tolerance: 1e-12,
            absolute_tolerance: 0.0,
            initial_lambda: 1e-8,
            refinement_lambda: 1e-12,
            information_repair: InformationRepair::nearest(),
            linear_solver: LinearSolver::Auto,
            factor_memory_budget: 3 << 30,
        }
    }
}

impl Options {
    /// Checks the numbers.
    ///
    /// # Errors
    /// [`SolveError::InvalidOptions`] naming the first bad field.
    pub fn validate(&self) -> Result<(), SolveError> {
        let bad = |what| Err(SolveError::InvalidOptions { what });
        let nonneg = |x: f64| x >= 0.0 && x.is_finite();
        if !nonneg(self.relative_tolerance) {
            return bad("relative_tolerance must be finite and ≥ 0");
        }
        if !nonneg(self.continuation_tolerance) {
            return bad("continuation_tolerance must be finite and ≥ 0");
        }
        if !nonneg(self.step_tolerance) {
            return bad("step_tolerance must be finite and ≥ 0");
        }
        if !nonneg(self.absolute_tolerance) {
            return bad("absolute_tolerance must be finite and ≥ 0");
        }
        if !(self.initial_lambda > 0.0 && self.initial_lambda.is_finite()) {
            return bad("initial_lambda must be finite and > 0");
        }
        if !(self.refinement_lambda > 0.0 && self.refinement_lambda.is_finite()) {
            return bad("refinement_lambda must be finite and > 0");
        }
        if let Some(k) = self.kernel {
            if !(k.k() > 0.0 && k.k().is_finite()) {
                return bad("the kernel's k must be finite and > 0");
            }
        }
        Ok(())
    }

    /// The stages: `[(objective, relative tolerance, initial λ)]`.
    fn stages(&self) -> Vec<(Objective, f64, f64)> {
        if self.continuation && self.objective != Objective::Chordal {
            vec![
                (
                    Objective::Chordal,
                    self.continuation_tolerance,
                    self.initial_lambda,
                ),
                (
                    self.objective,
                    self.relative_tolerance,
                    self.refinement_lambda,
                ),
            ]
        } else {
            vec![(self.objective, self.relative_tolerance, self.initial_lambda)]
        }
    }
}

/// Why a stage stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Termination {
    /// An accepted step decreased the cost by less than the relative tolerance, or a chord
    /// step predicted and made such a decrease (see [`Options::relative_tolerance`]).
    RelativeDecrease,
    /// The step's norm fell below [`Options::step_tolerance`].
    StepNorm,
    /// The cost fell below [`Options::absolute_tolerance`].
    AbsoluteCost,
    /// [`Options::max_iterations`] reached.
    MaxIterations,
    /// LM: λ exceeded 1e20 without an acceptable step (a stationary point to rounding).
    DampingLimit,
    /// GN: the step increased the cost (the previous poses are kept).
    CostIncreased,
    /// Nothing to optimise (no free vertex or no edge).
    Trivial,
}

impl Termination {
    /// The name used in reports (JSON, Python): `relative_decrease`, `step_norm`, …
    ///
    /// ```
    /// use posekit_pgo::Termination;
    /// assert_eq!(Termination::MaxIterations.name(), "max_iterations");
    /// ```
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::RelativeDecrease => "relative_decrease",
            Self::StepNorm => "step_norm",
            Self::AbsoluteCost => "absolute_cost",
            Self::MaxIterations => "max_iterations",
            Self::DampingLimit => "damping_limit",
            Self::CostIncreased => "cost_increased",
            Self::Trivial => "trivial",
        }
    }

    /// Whether it is a convergence criterion (not a limit).
    #[must_use]
    pub const fn converged(self) -> bool {
        matches!(
            self,
            Self::RelativeDecrease | Self::StepNorm | Self::AbsoluteCost | Self::Trivial
        )
    }
}

/// One iteration, for progress reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationReport {
    /// The stage (0-based; the continuation stage is 0).
    pub stage: usize,
    /// The objective of the stage.
    pub objective: Objective,
    /// The iteration within the stage (1-based; each factorisation counts).
    pub iteration: usize,
    /// The cost after the iteration (the minimised quantity: with a kernel, the robust one),
    /// in the objective's convention.
    pub cost: f64,
    /// The cost of the candidate (= `cost` when accepted).
    pub candidate_cost: f64,
    /// The Euclidean norm of the step.
    pub step_norm: f64,
    /// The damping used for the step (0 for GN).
    pub lambda: f64,
    /// Whether the step was accepted.
    pub accepted: bool,
    /// Conjugate-gradient iterations of the step's solve (0 with the direct solver).
    pub linear_iterations: usize,
    /// Time since [`optimize`] started.
    pub elapsed: Duration,
}

/// One stage's summary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StageReport {
    /// The objective.
    pub objective: Objective,
    /// The minimised quantity at the start (robust if a kernel is set).
    pub initial_cost: f64,
    /// … and at the end.
    pub final_cost: f64,
    /// Iterations (factorisations).
    pub iterations: usize,
    /// Accepted steps.
    pub accepted: usize,
    /// Conjugate-gradient iterations over the stage (0 with the direct solver).
    pub linear_iterations: usize,
    /// Why it stopped.
    pub termination: Termination,
    /// Wall time.
    pub time: Duration,
}

/// Wall time per phase.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Checks, information repair, κ/τ, gauge, fill-reducing ordering.
    pub setup: Duration,
    /// The initialisation, and the construction of the stages' linear system (symbolic
    /// factorisation, buffers), which runs beside it on a second thread where memory
    /// allows.
    pub initialization: Duration,
    /// All stages.
    pub optimization: Duration,
    /// Everything.
    pub total: Duration,
}

/// The result of [`optimize`].
#[derive(Clone, Debug, PartialEq)]
pub struct Solution<P> {
    /// The optimised pose of every vertex (in [`PoseGraph::vertices`] order).
    pub poses: Vec<P>,
    /// The final objective at the initialisation.
    pub initial_cost: Cost,
    /// The final objective at the result (without kernel).
    pub final_cost: Cost,
    /// One report per stage.
    pub stages: Vec<StageReport>,
    /// Iterations over all stages.
    pub iterations: usize,
    /// Why the last stage stopped.
    pub termination: Termination,
    /// Time per phase.
    pub timings: Timings,
    /// The information matrices' check (and repair).
    pub information: InformationReport,
    /// The fixed vertices (indices): the gauge.
    pub gauge: Vec<usize>,
    /// The linear solver of the stages ([`LinearSolver::Direct`] or
    /// [`LinearSolver::Iterative`]; [`LinearSolver::Auto`] is resolved).
    pub linear_solver: LinearSolver,
}

impl<P> Solution<P> {
    /// A multi-line human-readable summary: costs, stages, iterations, times.
    #[must_use]
    pub fn summary(&self) -> String {
        use fmt::Write;
        let mut s = String::new();
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let _ = writeln!(s, "initial {}", self.initial_cost);
        for (k, st) in self.stages.iter().enumerate() {
            let _ = writeln!(
                s,
                "stage {k} ({}): {:.10e} → {:.10e} in {} iterations ({} accepted{}), {:?}, {:.1} ms",
                st.objective,
                st.initial_cost,
                st.final_cost,
                st.iterations,
                st.accepted,
                if st.linear_iterations > 0 {
                    format!(", {} CG iterations", st.linear_iterations)
                } else {
                    String::new()
                },
                st.termination,
                ms(st.time)
            );
        }
        let _ = writeln!(s, "final {}", self.final_cost);
        let _ = write!(
            s,
            "time: setup {:.1} ms, initialization {:.1} ms, optimization {:.1} ms, total {:.1} ms",
            ms(self.timings.setup),
            ms(self.timings.initialization),
            ms(self.timings.optimization),
            ms(self.timings.total)
        );
        s
    }
}

/// Why [`optimize`], [`evaluate`] or [`initial_poses`] failed.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SolveError {
    /// The graph cannot be optimised as it is (an information block that is not positive
    /// definite, indefinite matrices under [`InformationRepair::Refuse`]).
    Graph(GraphError),
    /// [`evaluate`] got a different number of poses than the graph has vertices.
    WrongPoseCount {
        /// The number of vertices.
        expected: usize,
        /// The number of poses given.
        found: usize,
    },
    /// A NaN or infinity where a finite number is needed (the cost at the start, an
    /// initialisation); the solver never returns non-finite poses.
    NonFinite {
        /// Where.
        stage: &'static str,
    },
    /// A linear system is singular (GN on a degenerate problem, a relaxation without a
    /// unique solution).
    Singular {
        /// Which system.
        stage: &'static str,
    },
    /// Out of memory (or indices overflowed) in the sparse factorisation.
    Resources,
    /// An option out of range.
    InvalidOptions {
        /// Which, and the allowed range.
        what: &'static str,
    },
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Graph(e) => e.fmt(f),
            Self::WrongPoseCount { expected, found } => {
                write!(f, "{found} poses given for a graph of {expected} vertices")
            }
            Self::NonFinite { stage } => write!(f, "non-finite value in the {stage}"),
            Self::Singular { stage } => write!(f, "the {stage} is singular"),
            Self::Resources => f.write_str("out of memory in the sparse factorisation"),
            Self::InvalidOptions { what } => write!(f, "invalid option: {what}"),
        }
    }
}

impl std::error::Error for SolveError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Graph(e) => Some(e),
            _ => None,
        }
    }
}

impl From<GraphError> for SolveError {
    fn from(e: GraphError) -> Self {
        Self::Graph(e)
    }
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for posekit::Pose3 {}
    impl Sealed for crate::Pose2 {}
}

/// A pose type the solver handles: [`posekit::Pose3`] (SE(3)) and [`Pose2`] (SE(2)), both
/// through one generic implementation. Sealed.
pub trait Optimizable: GraphPose + sealed::Sealed {
    #[doc(hidden)]
    fn optimize_graph(
        graph: &PoseGraph<Self>,
        options: &Options,
        callback: &mut dyn FnMut(&IterationReport),
    ) -> Result<Solution<Self>, SolveError>;
    #[doc(hidden)]
    fn evaluate_graph(
        graph: &PoseGraph<Self>,
        poses: &[Self],
        objective: Objective,
    ) -> Result<Cost, SolveError>;
    #[doc(hidden)]
    fn initial_poses_graph(
        graph: &PoseGraph<Self>,
        method: Initialization,
    ) -> Result<Vec<Self>, SolveError>;
}

macro_rules! optimizable {
    ($pose:ty, $group:ty, $n:literal) => {
        impl Optimizable for $pose {
            fn optimize_graph(
                graph: &PoseGraph<Self>,
                options: &Options,
                callback: &mut dyn FnMut(&IterationReport),
            ) -> Result<Solution<Self>, SolveError> {
                run::<$group, $n>(graph, options, callback)
            }
            fn evaluate_graph(
                graph: &PoseGraph<Self>,
                poses: &[Self],
                objective: Objective,
            ) -> Result<Cost, SolveError> {
                evaluate_impl::<$group, $n>(graph, poses, objective)
            }
            fn initial_poses_graph(
                graph: &PoseGraph<Self>,
                method: Initialization,
            ) -> Result<Vec<Self>, SolveError> {
                initial_poses_impl::<$group, $n>(graph, method)
            }
        }
    };
}
optimizable!(Pose3, Se3, 6);
optimizable!(Pose2, Se2, 3);

/// Optimises the graph with the default pipeline or the one `options` describe.
///
/// # Errors
/// [`SolveError`]: options out of range, information matrices that cannot be used,
/// singular systems; never a non-finite pose.
pub fn optimize<P: Optimizable>(
    graph: &PoseGraph<P>,
    options: &Options,
) -> Result<Solution<P>, SolveError> {
    P::optimize_graph(graph, options, &mut |_| {})
}

/// [`optimize`] with a progress callback, called after every iteration.
///
/// ```
/// use posekit_pgo::{optimize_with_callback, Options, PoseGraph3};
/// let graph = PoseGraph3::read_g2o(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tinyGrid3D.g2o"))?;
/// let mut lines = Vec::new();
/// let s = optimize_with_callback(&graph, &Options::default(), |r| {
///     lines.push(format!("{} {} {:.6e} λ={:.1e}", r.objective, r.iteration, r.cost, r.lambda));
/// })?;
/// assert_eq!(lines.len(), s.iterations);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// As [`optimize`].
pub fn optimize_with_callback<P: Optimizable>(
    graph: &PoseGraph<P>,
    options: &Options,
    mut callback: impl FnMut(&IterationReport),
) -> Result<Solution<P>, SolveError> {
    P::optimize_graph(graph, options, &mut callback)
}

/// The value of `objective` at `poses` (one per vertex, in vertex order).
///
/// # Errors
/// [`SolveError::WrongPoseCount`]; [`SolveError::Graph`] for an edge without κ, τ.
pub fn evaluate<P: Optimizable>(
    graph: &PoseGraph<P>,
    poses: &[P],
    objective: Objective,
) -> Result<Cost, SolveError> {
    P::evaluate_graph(graph, poses, objective)
}

/// The initial poses the solver would start from with `method` (gauge included).
///
/// # Errors
/// As [`optimize`].
pub fn initial_poses<P: Optimizable>(
    graph: &PoseGraph<P>,
    method: Initialization,
) -> Result<Vec<P>, SolveError> {
    P::initial_poses_graph(graph, method)
}

fn evaluate_impl<G: Group<N>, const N: usize>(
    graph: &PoseGraph<G::Pose>,
    poses: &[G::Pose],
    objective: Objective,
) -> Result<Cost, SolveError> {
    if poses.len() != graph.num_vertices() {
        return Err(SolveError::WrongPoseCount {
            expected: graph.num_vertices(),
            found: poses.len(),
        });
    }
    let problem = Problem::<G, N>::new(graph)?;
    let p: Vec<G> = poses.iter().map(G::from_pose).collect();
    Ok(problem.evaluate(&p, objective))
}

fn initial_poses_impl<G: Group<N>, const N: usize>(
    graph: &PoseGraph<G::Pose>,
    method: Initialization,
) -> Result<Vec<G::Pose>, SolveError> {
    let problem = Problem::<G, N>::new(graph)?;
    let structure = Structure::new(graph)?;
    let ids: Vec<u64> = graph.vertices().iter().map(|v| v.id).collect();
    let given: Vec<Option<G>> = graph
        .vertices()
        .iter()
        .map(|v| v.initial.as_ref().map(G::from_pose))
        .collect();
    let o = Options::default();
    let linear = LinearConfig {
        solver: o.linear_solver,
        budget: o.factor_memory_budget,
    };
    let poses = initialize(&problem, &structure, &ids, &given, method, linear)?;
    Ok(poses.iter().map(G::to_pose).collect())
}

/// The whole pipeline for one group.
fn run<G: Group<N>, const N: usize>(
    graph_in: &PoseGraph<G::Pose>,
    options: &Options,
    callback: &mut dyn FnMut(&IterationReport),
) -> Result<Solution<G::Pose>, SolveError> {
    let t0 = Instant::now();
    options.validate()?;
    // Information matrices: check, repair on a copy if needed.
    let mut information = graph_in.check_information()?;
    let repaired;
    let graph = if information.not_positive_definite > 0 {
        let mut g = graph_in.clone();
        information = g.repair_information(options.information_repair)?;
        repaired = g;
        &repaired
    } else {
        graph_in
    };
    let problem = Problem::<G, N>::new(graph)?;
    let structure = Structure::new(graph)?;
    let linear = LinearConfig {
        solver: options.linear_solver,
        budget: options.factor_memory_budget,
    };
    let t_setup = t0.elapsed();

    let ids: Vec<u64> = graph.vertices().iter().map(|v| v.id).collect();
    let given: Vec<Option<G>> = graph
        .vertices()
        .iter()
        .map(|v| v.initial.as_ref().map(G::from_pose))
        .collect();
    // The stages' system (its symbolic analysis, its buffers) does not depend on the
    // initialisation: built on a second thread meanwhile where both fit in memory at once
    // with room to spare; else after it, so that the two are never held together.
    let new_system = || LinearSystem::<N>::new(&structure.pattern, 1, linear, PcgTolerance::STEP);
    let factor_bytes = structure.pattern.estimated_factor_bytes(N);
    let concurrent = (CONCURRENT_SETUP_MIN_BYTES..=CONCURRENT_SETUP_MAX_BYTES)
        .contains(&factor_bytes)
        && std::thread::available_parallelism().is_ok_and(|n| n.get() > 1);
    let (poses, system) = std::thread::scope(|scope| {
        let builder = concurrent.then(|| scope.spawn(new_system));
        let poses = initialize(
            &problem,
            &structure,
            &ids,
            &given,
            options.initialization,
            linear,
        );
        let system = builder.map(|handle| {
            handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
        });
        (poses, system)
    });
    let mut poses = poses?;
    let mut system = match system {
        Some(built) => built?,
        None => new_system()?,
    };
    let t_init = t0.elapsed();

    let initial_cost = problem.evaluate(&poses, options.objective);
    if !initial_cost.value.is_finite() {
        return Err(SolveError::NonFinite {
            stage: "cost at the initial poses",
        });
    }
    let mut stages = Vec::new();
    let mut lm = Lm::<G, N>::new(&problem, &structure);
    let stage_list = options.stages();
    let last = stage_list.len() - 1;
    for (k, (objective, tol, initial_lambda)) in stage_list.into_iter().enumerate() {
        let report = lm.minimize(
            &mut system,
            &mut poses,
            &StageParams {
                index: k,
                objective,
                relative_tolerance: tol,
                initial_lambda,
                chord_tolerance: if k == last {
                    tol
                } else {
                    tol.min(CHORD_CONTINUATION_TOLERANCE)
                },
                options,
                start: t0,
            },
            callback,
        )?;
        stages.push(report);
    }
    let t_opt = t0.elapsed();
    if poses.iter().any(|p| !p.is_finite()) {
        return Err(SolveError::NonFinite {
            stage: "optimised poses",
        });
    }
    let final_cost = problem.evaluate(&poses, options.objective);
    let out: Vec<G::Pose> = poses.iter().map(G::to_pose).collect();
    let total = t0.elapsed();
    Ok(Solution {
        poses: out,
        initial_cost,
        final_cost,
        iterations: stages.iter().map(|s| s.iterations).sum(),
        termination: stages
            .last()
            .map_or(Termination::Trivial, |s| s.termination),
        stages,
        timings: Timings {
            setup: t_setup,
            initialization: t_init - t_setup,
            optimization: t_opt - t_init,
            total,
        },
        information,
        gauge: structure.anchors.clone(),
        linear_solver: system.kind(),
    })
}

/// From this many bytes of estimated factor up to [`CONCURRENT_SETUP_MAX_BYTES`], the
/// stages' linear system is built on a second thread while the initialisation runs: there
/// its scalar symbolic analysis (faer's) takes milliseconds and disappears behind the
/// chordal initialisation (min of 7 interleaved runs: torus3D 1.11×, parking-garage 1.06×,
/// sphere2500 1.04× faster). Smaller systems (the 2D sets, smallGrid3D) are built in well
/// under a millisecond by the blocked factorisation's shared block symbolic, and a second
/// thread only competes for the memory system (measured 0.94–1.01×) …
const CONCURRENT_SETUP_MIN_BYTES: f64 = 4e6;
/// … and above this, one after the other, so that the 10⁶-pose runs never hold both
/// systems.
const CONCURRENT_SETUP_MAX_BYTES: f64 = 256e6;

/// After an accepted step that decreased the cost by at most this · √tolerance (relative),
/// LM first solves for the next step with the previous factorisation (H has changed
/// little: a chord, or simplified Newton, step). If that step's predicted decrease is
/// below the stage's chord tolerance — which quadratic convergence makes likely — it is
/// taken, and the stage ends without the factorisation a full iteration would need only to
/// confirm convergence (sphere2500: two of six factorisations); otherwise LM goes on as
/// usual.
const CHORD_TRIGGER: f64 = 3.0;

/// A continuation stage's end point decides the basin the last stage converges in: it ends
/// on a chord step only where that step is as good as the full iteration's (predicted
/// decrease ≤ 1e-6 relative, far below its 1e-3 tolerance), so that it ends where it
/// would have ended anyway. Measured on 72 noisy synthetic graphs (σ_R = 0.4; torus, grid
/// and sphere, 12 seeds each, in 3D and in 2D): with its own tolerance (1e-3) one of them
/// went to a 2.4 % worse minimum; with this, every final cost is within 8e-8 of the plain
/// rule's.
const CHORD_CONTINUATION_TOLERANCE: f64 = 1e-6;

/// What [`Lm::chord_step`] did.
enum ChordStep {
    /// No previous factor, or a predicted decrease above the chord tolerance.
    NotTaken,
    /// Tried; it did not lower the cost (the poses are unchanged).
    Rejected,
    /// Taken: the new cost.
    Taken(f64),
}

struct StageParams<'a> {
    index: usize,
    objective: Objective,
    relative_tolerance: f64,
    initial_lambda: f64,
    /// The stage ends on a chord step ([`CHORD_TRIGGER`]) whose predicted relative decrease
    /// is at most this: the relative tolerance in the last stage, at most
    /// [`CHORD_CONTINUATION_TOLERANCE`] in a continuation stage.
    chord_tolerance: f64,
    options: &'a Options,
    start: Instant,
}

impl StageParams<'_> {
    /// The report of an iteration that tried a step from cost `f` to `f_new`.
    #[allow(clippy::too_many_arguments)]
    fn report(
        &self,
        iteration: usize,
        f: f64,
        f_new: f64,
        step_norm: f64,
        lambda: f64,
        accepted: bool,
        linear_iterations: usize,
    ) -> IterationReport {
        IterationReport {
            stage: self.index,
            objective: self.objective,
            iteration,
            cost: if accepted { f_new } else { f },
            candidate_cost: f_new,
            step_norm,
            lambda,
            accepted,
            linear_iterations,
            elapsed: self.start.elapsed(),
        }
    }
}

/// The LM / GN loop's buffers (allocated once, reused by every stage and iteration).
struct Lm<'a, G, const N: usize> {
    problem: &'a Problem<G, N>,
    structure: &'a Structure,
    candidate: Vec<G>,
    step: Vec<[f64; N]>,
    rhs: Vec<[f64; N]>,
}

impl<'a, G: Group<N>, const N: usize> Lm<'a, G, N> {
    fn new(problem: &'a Problem<G, N>, structure: &'a Structure) -> Self {
        let nf = structure.free.len();
        Self {
            problem,
            structure,
            candidate: Vec::new(),
            step: vec![[0.0; N]; nf],
            rhs: vec![[0.0; N]; nf],
        }
    }

    /// Assembles `H` and `−g` at `poses` into `system` (and keeps `−g` in `self.rhs`).
    fn linearize(
        &mut self,
        system: &mut LinearSystem<N>,
        poses: &[G],
        objective: Objective,
        kernel: Option<RobustKernel>,
    ) {
        system.clear();
        for r in &mut self.rhs {
            *r = [0.0; N];
        }
        let var_of = &self.structure.var_of;
        for (k, e) in self.problem.edges.iter().enumerate() {
            let (a, b) = (var_of[e.i], var_of[e.j]);
            if a == NONE && b == NONE {
                continue;
            }
            let (d, x) = self.problem.delta(e, poses);
            let lin = G::linearize(objective, &d, &e.w, true);
            let w = kernel.map_or(1.0, |kern| kern.weight(lin.s));
            let mut m = lin.m;
            let mut g = lin.g;
            if w != 1.0 {
                for row in &mut m {
                    for v in row {
                        *v *= w;
                    }
                }
                for v in &mut g {
                    *v *= w;
                }
            }
            if b != NONE {
                system.add_edge_diagonal(b, self.structure.slots[k], &m);
                for (r, gv) in self.rhs[b].iter_mut().zip(&g) {
                    *r -= gv;
                }
            }
            if a != NONE {
                // A = Ad(T_j⁻¹ T_i) = Ad(X⁻¹)
                let adj: Mat<N> = x.inverse().adjoint();
                let atm = mat_tn(&adj, &m);
                let atma = mat_nn(&atm, &adj);
                system.add_edge_diagonal(a, self.structure.slots[k], &atma);
                let atg = mat_tv(&adj, &g);
                for (r, gv) in self.rhs[a].iter_mut().zip(&atg) {
                    *r += gv;
                }
                if b != NONE {
                    let neg = atm.map(|row| row.map(|v| -v));
                    system.add_off_diagonal(self.structure.slots[k], a, b, &neg);
                }
            }
        }
        for (v, r) in self.rhs.iter().enumerate() {
            system.add_rhs(v, 0, r);
        }
    }

    /// A chord step ([`CHORD_TRIGGER`]) from `poses` (cost `f`, `H` and `−g` assembled
    /// there): the step solved with the previous factorisation (damping `lam`), taken if its
    /// predicted decrease is within the stage's chord tolerance and it lowers the cost.
    #[allow(clippy::too_many_arguments)]
    fn chord_step(
        &mut self,
        system: &mut LinearSystem<N>,
        poses: &mut Vec<G>,
        f: f64,
        stage: &StageParams<'_>,
        lam: f64,
        iteration: usize,
        callback: &mut dyn FnMut(&IterationReport),
    ) -> ChordStep {
        if !system.solve_with_previous_factor(&mut self.step) {
            return ChordStep::NotTaken;
        }
        let objective = stage.objective;
        let kernel = stage.options.kernel;
        let bd: f64 = self
            .step
            .iter()
            .zip(&self.rhs)
            .map(|(s, r)| s.iter().zip(r).map(|(a, b)| a * b).sum::<f64>())
            .sum();
        // ½bᵀδ of ½Σρ, in the reported scale
        let predicted = bd * objective.scale();
        if !(0.0..=stage.chord_tolerance * f).contains(&predicted) {
            return ChordStep::NotTaken;
        }
        let f_new = self.candidate_cost(poses, objective, kernel);
        let accept = f_new.is_finite() && f_new <= f;
        let step_norm = self
            .step
            .iter()
            .flatten()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt();
        callback(&stage.report(iteration, f, f_new, step_norm, lam, accept, 0));
        if accept {
            core::mem::swap(poses, &mut self.candidate);
            ChordStep::Taken(f_new)
        } else {
            // (the next step's candidate overwrites every free vertex)
            ChordStep::Rejected
        }
    }

    /// Retracts `poses` by `self.step` into `self.candidate` and returns its cost.
    fn candidate_cost(
        &mut self,
        poses: &[G],
        objective: Objective,
        kernel: Option<RobustKernel>,
    ) -> f64 {
        for (k, &v) in self.structure.free.iter().enumerate() {
            self.candidate[v] = poses[v].retract(&self.step[k]);
        }
        self.problem.cost(&self.candidate, objective, kernel)
    }

    #[allow(clippy::too_many_lines)]
    fn minimize(
        &mut self,
        system: &mut LinearSystem<N>,
        poses: &mut Vec<G>,
        stage: &StageParams<'_>,
        callback: &mut dyn FnMut(&IterationReport),
    ) -> Result<StageReport, SolveError> {
        let t_stage = Instant::now();
        let options = stage.options;
        let objective = stage.objective;
        let kernel = options.kernel;
        let problem = self.problem;
        let free = &self.structure.free;
        let mut f = problem.cost(poses, objective, kernel);
        if !f.is_finite() {
            return Err(SolveError::NonFinite {
                stage: "cost at the start of a stage",
            });
        }
        let f0 = f;
        let mut report = StageReport {
            objective,
            initial_cost: f0,
            final_cost: f0,
            iterations: 0,
            accepted: 0,
            linear_iterations: 0,
            termination: Termination::Trivial,
            time: Duration::ZERO,
        };
        if free.is_empty() || problem.edges.is_empty() {
            report.time = t_stage.elapsed();
            return Ok(report);
        }
        let gn = options.method == Method::GaussNewton;
        // The minimised quantity is scale·Σρ; the linear algebra works on ½Σρ.
        let half = 0.5 / objective.scale();
        self.candidate.clone_from(poses);
        self.linearize(system, poses, objective, kernel);
        let mut lambda = if gn { 0.0 } else { stage.initial_lambda };
        let mut nu = 2.0;
        let mut termination = Termination::MaxIterations;
        let mut iteration = 0;
        while iteration < options.max_iterations {
            iteration += 1;
            if f <= options.absolute_tolerance {
                termination = Termination::AbsoluteCost;
                iteration -= 1;
                break;
            }
            let lam = lambda;
            // A failed factorisation, or PCG without positive curvature: more damping.
            let solved = system
                .factor(|d| lam * d.clamp(1e-6, 1e32))
                .and_then(|()| system.solve(1, &mut [&mut self.step[..]]));
            let Ok(linear_iterations) = solved else {
                if gn {
                    return Err(SolveError::Singular {
                        stage: "Gauss–Newton system",
                    });
                }
                lambda *= nu;
                nu *= 2.0;
                callback(&IterationReport {
                    stage: stage.index,
                    objective,
                    iteration,
                    cost: f,
                    candidate_cost: f64::NAN,
                    step_norm: f64::NAN,
                    lambda: lam,
                    accepted: false,
                    linear_iterations: 0,
                    elapsed: stage.start.elapsed(),
                });
                if lambda > 1e20 {
                    termination = Termination::DampingLimit;
                    break;
                }
                continue;
            };
            report.linear_iterations += linear_iterations;
            let mut step_norm2 = 0.0;
            let mut bd = 0.0; // bᵀδ (b = −g)
            let mut dd = 0.0; // δᵀ D δ
            for (v, s) in self.step.iter().enumerate() {
                for r in 0..N {
                    step_norm2 += s[r] * s[r];
                    bd += self.rhs[v][r] * s[r];
                    dd += lam * system.diagonal_entry(v, r).clamp(1e-6, 1e32) * s[r] * s[r];
                }
            }
            let step_norm = step_norm2.sqrt();
            let f_new = self.candidate_cost(poses, objective, kernel);
            // predicted decrease of ½Σρ: ½(bᵀδ + λ δᵀDδ); in the reported scale:
            let predicted = 0.5 * (bd + dd) / half;
            let actual = f - f_new;
            let rho = actual / predicted;
            let accept = f_new.is_finite() && if gn { actual >= 0.0 } else { rho > 0.0 };
            callback(&stage.report(
                iteration,
                f,
                f_new,
                step_norm,
                lam,
                accept,
                linear_iterations,
            ));
            if accept {
                core::mem::swap(poses, &mut self.candidate);
                for &v in free {
                    self.candidate[v] = poses[v];
                }
                report.accepted += 1;
                let rel = actual / f.max(f64::MIN_POSITIVE);
                f = f_new;
                if !gn {
                    let t = 2.0 * rho - 1.0;
                    lambda *= (1.0 - t * t * t).max(1.0 / 3.0);
                    lambda = lambda.max(1e-15);
                    nu = 2.0;
                }
                if rel <= stage.relative_tolerance {
                    termination = Termination::RelativeDecrease;
                    break;
                }
                if step_norm <= options.step_tolerance {
                    termination = Termination::StepNorm;
                    break;
                }
                self.linearize(system, poses, objective, kernel);
                // Converging fast: the previous factor may show that the next step is
                // below the tolerance, and take it without a factorisation.
                if !gn
                    && rel <= CHORD_TRIGGER * stage.relative_tolerance.sqrt()
                    && iteration < options.max_iterations
                {
                    match self.chord_step(system, poses, f, stage, lam, iteration + 1, callback) {
                        ChordStep::NotTaken => {}
                        ChordStep::Rejected => iteration += 1,
                        ChordStep::Taken(f_new) => {
                            iteration += 1;
                            report.accepted += 1;
                            f = f_new;
                            termination = Termination::RelativeDecrease;
                            break;
                        }
                    }
                }
            } else {
                if gn {
                    termination = Termination::CostIncreased;
                    break;
                }
                if step_norm <= options.step_tolerance {
                    termination = Termination::StepNorm;
                    break;
                }
                lambda *= nu;
                nu *= 2.0;
                if lambda > 1e20 {
                    termination = Termination::DampingLimit;
                    break;
                }
            }
        }
        report.iterations = iteration;
        report.final_cost = f;
        report.termination = termination;
        report.time = t_stage.elapsed();
        Ok(report)
    }
}
