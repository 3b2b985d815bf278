//! # posekit-pgo
//!
//! Pose graphs for posekit (seed §5.2): g2o files read and written losslessly, the graph
//! model with the checks a solver needs, SE-Sync's κ/τ weights, a seeded synthetic
//! generator with ground truth, the objectives of GTSAM, g2o and SE-Sync evaluable on any
//! poses, chordal initialisation, and a sparse Levenberg–Marquardt / Gauss–Newton optimizer
//! on the manifold whose default pipeline reaches the best known optima.
//!
//! ```
//! use posekit_pgo::{optimize, Objective, Options, PoseGraph3};
//!
//! let graph = PoseGraph3::read_g2o(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tinyGrid3D.g2o"))?;
//! // chordal initialisation → minimise SE-Sync's chordal objective → refine on ½χ²
//! let solution = optimize(&graph, &Options::default())?;
//! assert!(solution.final_cost.value < 9.3139095); // GTSAM's LM(chordal): 9.313909526
//! let f = posekit_pgo::evaluate(&graph, &solution.poses, Objective::Chordal)?;
//! assert!(f.value > 18.5193664); // SE-Sync's f at its own optimum is 18.51936642
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ```
//! use posekit_pgo::{InformationRepair, PoseGraph3};
//!
//! let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/smallGrid3D.g2o");
//! let mut graph = PoseGraph3::read_g2o(path)?;
//! assert_eq!((graph.num_vertices(), graph.num_edges()), (125, 297));
//! graph.check_connected()?;
//! // information matrices: count the indefinite ones, repair them (none here)
//! let report = graph.repair_information(InformationRepair::nearest())?;
//! assert_eq!(report.not_positive_definite, 0);
//! let odometry = graph.edges().iter().filter(|e| graph.is_odometry(e)).count();
//! assert_eq!(odometry, 124);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## Conventions (those of posekit, plus the graph's)
//!
//! | topic | convention |
//! |---|---|
//! | quaternions | `[x, y, z, w]`, scalar last, as posekit and the g2o file; normalised when a graph is built |
//! | an edge i → j | measures `i_from_j = T_i⁻¹ T_j`, expressed in frame i |
//! | tangent order | SE(3): `[ρ (translation), φ (rotation)]`, i.e. `[tx ty tz rx ry rz]`; SE(2): `[x y θ]` — the order of the information matrices in g2o files, kept as is |
//! | information matrices | symmetric, full storage ([`InformationMatrix`]); positive definiteness is checked, not assumed ([`PoseGraph::check_information`]) |
//! | κ, τ | precisions (1/σ²), from the information matrix as SE-Sync defines them ([`kappa_tau`](mod@kappa_tau)) |
//! | errors | typed: [`ParseError`] (line, column, what was expected), [`GraphError`], [`InformationError`]; nothing panics on file input |
//!
//! ## Where things are
//!
//! | module | contents |
//! |---|---|
//! | [`g2o`] | [`G2oFile`], [`Record`], [`ReadOptions`], [`ParseError`] |
//! | [`graph`] | [`PoseGraph`] ([`PoseGraph3`], [`PoseGraph2`]), [`Vertex`], [`Edge`], [`GraphError`], [`InformationRepair`], [`AnyPoseGraph`] |
//! | [`information`] | [`InformationMatrix`] ([`Information6`], [`Information3`]): Cholesky, eigenvalues (faer), repairs |
//! | [`kappa_tau`](mod@kappa_tau) | [`kappa_tau_se3`], [`kappa_tau_se2`] |
//! | [`synthetic`] | [`synthetic::generate_3d`], [`synthetic::generate_2d`] |
//! | [`objective`] | [`Objective`] (GTSAM's ½χ², g2o's χ², SE-Sync's chordal f, geodesic), [`Cost`], [`RobustKernel`], [`evaluate`] |
//! | [`init`] | [`Initialization`]: chordal relaxation (Carlone et al. 2015), spanning tree / odometry, the graph's values; [`initial_poses`] |
//! | [`solver`] | [`optimize`], [`optimize_with_callback`], [`Options`], [`Method`], [`LinearSolver`], [`Solution`], [`IterationReport`], [`StageReport`], [`Termination`], [`Timings`], [`SolveError`] |
//! | [`pose2`] | [`Pose2`], g2o's `(x, y, θ)` as written (lossless files); converts to and from [`posekit::Pose2`] |
//!
//! ## g2o's, GTSAM's and SE-Sync's costs on the same file
//!
//! The same measurements give different costs in different tools: g2o's `EDGE_SE3:QUAT`
//! rotation error is the quaternion's vector part (≈ θ/2), GTSAM's is `Logmap` (θ), and
//! SE-Sync's objective is chordal with isotropic weights. `oracle/README.md` documents the
//! definitions and holds the reference values (`tests/data/oracle.json`).
//!
//! ## References
//! - \[Rosen19\] D. M. Rosen, L. Carlone, A. S. Bandeira, J. J. Leonard, "SE-Sync: A
//!   certifiably correct algorithm for synchronization over the special Euclidean group",
//!   *IJRR* 38(2–3), 2019.
//! - \[Carlone15\] L. Carlone, R. Tron, K. Daniilidis, F. Dellaert, "Initialization techniques
//!   for 3D SLAM: a survey on rotation estimation and its use in pose graph optimization",
//!   ICRA 2015.
//! - \[Higham88\] N. J. Higham, "Computing a nearest symmetric positive semidefinite matrix",
//!   *Linear Algebra Appl.* 103, 1988.
#![warn(missing_docs)]

mod block_cholesky;
pub mod g2o;
pub mod graph;
mod group;
pub mod information;
pub mod init;
pub mod kappa_tau;
mod linear;
pub mod objective;
mod ordering;
mod pcg;
pub mod pose2;
mod problem;
mod rng;
pub mod solver;
mod sparse;
pub mod synthetic;

pub use g2o::{
    G2oFile, ParseError, ParseErrorKind, ReadError, ReadOptions, Record, Space, UnknownTags,
};
pub use graph::{
    AnyPoseGraph, ComponentSummary, Components, Edge, EdgeRef, GraphError, GraphPose,
    InformationRepair, InformationReport, LoadError, PoseGraph, PoseGraph2, PoseGraph3, Vertex,
};
pub use information::{Block, Information3, Information6, InformationError, InformationMatrix};
pub use init::Initialization;
pub use kappa_tau::{kappa_tau_se2, kappa_tau_se3, KappaTau};
pub use objective::{Cost, Objective, RobustKernel};
pub use pose2::Pose2;
pub use solver::{
    evaluate, initial_poses, optimize, optimize_with_callback, IterationReport, LinearSolver,
    Method, Optimizable, Options, Solution, SolveError, StageReport, Termination, Timings,
};
