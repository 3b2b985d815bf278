//! `posekit.pgo`: pose graphs read from g2o files and optimised with `posekit-pgo` (the
//! sparse LM / GN of its `solver`), results and reports as numpy arrays and Python values.
//!
//! Poses as arrays: 3D `(n, 7)` rows `[x, y, z, qx, qy, qz, qw]` (the g2o `VERTEX_SE3:QUAT`
//! order), 2D `(n, 3)` rows `[x, y, θ]`. The optimizer runs with the GIL released; with a
//! Python callback it takes the GIL back for each iteration report.

use crate::convert::{data, data_mut, f64_array, fmt_shape, new_array, shape_of, value_error};
use crate::lie::type_name;
use crate::rigid::{pose, put_pose, RigidTransform};
use numpy::{PyArray1, PyArrayDyn};
use posekit::{Error, Pose3, Quat, Vector3};
use posekit_pgo::{
    AnyPoseGraph, Cost, EdgeRef, G2oFile, GraphPose, InformationRepair, InformationReport,
    Initialization, IterationReport, LinearSolver, LoadError, Method, Objective, Optimizable,
    Options, Pose2, PoseGraph as CoreGraph, ReadError, ReadOptions, RobustKernel, Solution,
    SolveError, StageReport, Termination, Timings,
};
use pyo3::exceptions::{
    PyDeprecationWarning, PyFileNotFoundError, PyOSError, PyTypeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyTuple};
use std::path::PathBuf;
use std::time::Duration;

// ---------------------------------------------------------------------------------------
// Poses as rows
// ---------------------------------------------------------------------------------------

/// What the bindings need of a graph pose: its row layout.
trait Row: Optimizable {
    /// Floats per row (7 or 3).
    const WIDTH: usize;
    /// The side of the information matrix (6 or 3).
    const INFO: usize;
    /// Writes the row.
    fn put(&self, o: &mut [f64]);
    /// Reads a row (quaternions normalised).
    fn read(x: &[f64]) -> Result<Self, Error>;
    /// Reads a row written by [`Row::put`] bit for bit (unpickling).
    fn read_exact(x: &[f64]) -> Self;
    /// The information matrix, row-major.
    fn info(i: &Self::Information) -> Vec<f64>;
}

impl Row for Pose3 {
    const WIDTH: usize = 7;
    const INFO: usize = 6;
    fn put(&self, o: &mut [f64]) {
        let t = self.translation();
        let q = self.rotation().to_array();
        o.copy_from_slice(&[t.x, t.y, t.z, q[0], q[1], q[2], q[3]]);
    }
    fn read(x: &[f64]) -> Result<Self, Error> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { what: "pose" });
        }
        let q = Quat::from_xyzw(x[3], x[4], x[5], x[6])?;
        Ok(Pose3::from_parts(q, Vector3::new(x[0], x[1], x[2])))
    }
    fn read_exact(x: &[f64]) -> Self {
        let q = Quat::from_xyzw_unchecked(x[3], x[4], x[5], x[6]);
        Pose3::from_parts(q, Vector3::new(x[0], x[1], x[2]))
    }
    fn info(i: &Self::Information) -> Vec<f64> {
        i.rows().as_flattened().to_vec()
    }
}

impl Row for Pose2 {
    const WIDTH: usize = 3;
    const INFO: usize = 3;
    fn put(&self, o: &mut [f64]) {
        o.copy_from_slice(&[self.x, self.y, self.theta]);
    }
    fn read(x: &[f64]) -> Result<Self, Error> {
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { what: "pose" });
        }
        Ok(Pose2::new(x[0], x[1], x[2]))
    }
    fn read_exact(x: &[f64]) -> Self {
        Pose2::new(x[0], x[1], x[2])
    }
    fn info(i: &Self::Information) -> Vec<f64> {
        i.rows().as_flattened().to_vec()
    }
}

/// Poses as an `(n, WIDTH)` array.
fn rows<'py, P: Row>(py: Python<'py>, poses: &[P]) -> Bound<'py, PyArrayDyn<f64>> {
    let mut out = new_array(py, &[poses.len(), P::WIDTH]);
    for (o, p) in data_mut(&mut out).chunks_exact_mut(P::WIDTH).zip(poses) {
        p.put(o);
    }
    out
}

/// Poses from an `(n, WIDTH)` array, or (3D) from a `RigidTransform` of batch shape `(n,)`.
fn read_rows<P: Row>(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<P>> {
    if let Ok(t) = obj.cast::<RigidTransform>() {
        if P::WIDTH != 7 {
            return Err(PyTypeError::new_err(
                "a RigidTransform gives 3D poses; this graph is 2D: pass an (n, 3) array",
            ));
        }
        let t = t.get();
        let py = obj.py();
        let b = t.batch(py);
        if b != [n] {
            return Err(PyValueError::new_err(format!(
                "Expected {n} transforms (batch shape ({n},)), got batch shape {}.",
                fmt_shape(&b)
            )));
        }
        let mut out = Vec::with_capacity(n);
        for s in t.items(py).chunks_exact(7) {
            let mut row = [0.0; 7];
            pose(s).put(&mut row);
            out.push(P::read(&row).map_err(|e| value_error(e, out.len(), n))?);
        }
        return Ok(out);
    }
    let a = f64_array(obj)?;
    let shape = shape_of(&a);
    if shape != [n, P::WIDTH] {
        return Err(PyValueError::new_err(format!(
            "Expected `poses` to have shape ({n}, {}), got {}.",
            P::WIDTH,
            fmt_shape(&shape)
        )));
    }
    data(&a)
        .chunks_exact(P::WIDTH)
        .enumerate()
        .map(|(i, x)| P::read(x).map_err(|e| value_error(e, i, n)))
        .collect()
}

/// Poses from an `(n, WIDTH)` array written by [`rows`], bit for bit.
fn exact_rows<P: Row>(obj: &Bound<'_, PyAny>, n: usize) -> PyResult<Vec<P>> {
    let a = f64_array(obj)?;
    if shape_of(&a) != [n, P::WIDTH] {
        return Err(PyValueError::new_err("pickled poses of the wrong shape"));
    }
    Ok(data(&a).chunks_exact(P::WIDTH).map(P::read_exact).collect())
}

// ---------------------------------------------------------------------------------------
// Names
// ---------------------------------------------------------------------------------------

/// The names shared with the command line (`posekit pgo --objective`, `--init`): one
/// vocabulary. Python's earlier names are deprecated aliases.
const OBJECTIVE_NAMES: [(&str, Objective); 4] = [
    ("information", Objective::Full),
    ("g2o", Objective::G2o),
    ("chordal", Objective::Chordal),
    ("geodesic", Objective::Geodesic),
];
const INIT_NAMES: [(&str, Initialization); 3] = [
    ("chordal", Initialization::Chordal),
    ("odometry", Initialization::SpanningTree),
    ("file", Initialization::Graph),
];

/// The shared name of an objective (what results and reports say).
fn objective_name(o: Objective) -> &'static str {
    OBJECTIVE_NAMES
        .iter()
        .find(|(_, x)| *x == o)
        .map_or("information", |(n, _)| n)
}

/// A `DeprecationWarning` for an old name.
fn deprecated(py: Python<'_>, what: &str, old: &str, new: &str) -> PyResult<()> {
    let msg = std::ffi::CString::new(format!(
        "{what}='{old}' is deprecated: use '{new}' (the command line's name)"
    ))
    .unwrap_or_default();
    PyErr::warn(py, &py.get_type::<PyDeprecationWarning>(), &msg, 2)
}

/// The `objective` argument: the shared names, or a deprecated alias.
fn parse_objective(py: Python<'_>, s: &str) -> PyResult<Objective> {
    if let Some((_, o)) = OBJECTIVE_NAMES.iter().find(|(n, _)| *n == s) {
        return Ok(*o);
    }
    let new = match s {
        "full" | "half_chi2" => "information",
        "chi2" => "g2o",
        _ => {
            return Err(PyValueError::new_err(format!(
                "Expected `objective` to be 'information', 'g2o', 'chordal' or 'geodesic', \
                 got '{s}'."
            )))
        }
    };
    deprecated(py, "objective", s, new)?;
    parse_objective(py, new)
}

/// The `method` argument.
fn parse_method(s: &str) -> PyResult<Method> {
    match s {
        "lm" | "levenberg_marquardt" => Ok(Method::LevenbergMarquardt),
        "gn" | "gauss_newton" => Ok(Method::GaussNewton),
        _ => Err(PyValueError::new_err(format!(
            "Expected `method` to be 'lm' or 'gn', got '{s}'."
        ))),
    }
}

/// The `init` argument: the shared names, or a deprecated alias.
fn parse_init(py: Python<'_>, s: &str) -> PyResult<Initialization> {
    if let Some((_, i)) = INIT_NAMES.iter().find(|(n, _)| *n == s) {
        return Ok(*i);
    }
    let new = match s {
        "spanning_tree" => "odometry",
        "graph" | "initial" => "file",
        _ => {
            return Err(PyValueError::new_err(format!(
                "Expected `init` to be 'chordal', 'odometry' or 'file', got '{s}'."
            )))
        }
    };
    deprecated(py, "init", s, new)?;
    parse_init(py, new)
}

/// The `information_repair` argument.
fn parse_repair(s: &str) -> PyResult<InformationRepair> {
    match s {
        "nearest" => Ok(InformationRepair::nearest()),
        "block_diagonal" => Ok(InformationRepair::BlockDiagonal),
        "refuse" => Ok(InformationRepair::Refuse),
        _ => Err(PyValueError::new_err(format!(
            "Expected `information_repair` to be 'nearest', 'block_diagonal' or 'refuse', \
             got '{s}'."
        ))),
    }
}

/// The `robust` argument: `None`, `("huber", k)` or `("cauchy", k)`.
fn parse_robust(obj: Option<&Bound<'_, PyAny>>) -> PyResult<Option<RobustKernel>> {
    let Some(obj) = obj.filter(|o| !o.is_none()) else {
        return Ok(None);
    };
    let (name, k): (String, f64) = obj.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "Expected `robust` to be None, ('huber', k) or ('cauchy', k), got {}.",
            type_name(obj)
        ))
    })?;
    match name.as_str() {
        "huber" => Ok(Some(RobustKernel::Huber(k))),
        "cauchy" => Ok(Some(RobustKernel::Cauchy(k))),
        _ => Err(PyValueError::new_err(format!(
            "Expected the robust kernel to be 'huber' or 'cauchy', got '{name}'."
        ))),
    }
}

// ---------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------

/// `FileNotFoundError` / `OSError` for I/O, `ValueError` (with line and column) otherwise.
fn load_error(e: LoadError) -> PyErr {
    let msg = e.to_string();
    match e {
        LoadError::Read(ReadError::Io { source, .. }) => {
            if source.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(msg)
            } else {
                PyOSError::new_err(msg)
            }
        }
        _ => PyValueError::new_err(msg),
    }
}

/// A solver error as `ValueError`.
fn solve_error(e: SolveError) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// Writes a graph to a g2o file (`OSError` for I/O).
fn write_file<P: Row>(graph: &CoreGraph<P>, path: PathBuf) -> PyResult<()> {
    let io = |e: std::io::Error| {
        if e.kind() == std::io::ErrorKind::InvalidInput {
            PyValueError::new_err(format!("{}: {e}", path.display()))
        } else {
            PyOSError::new_err(format!("{}: {e}", path.display()))
        }
    };
    let f = std::fs::File::create(&path).map_err(io)?;
    let mut w = std::io::BufWriter::new(f);
    graph.write_g2o(&mut w).map_err(io)?;
    std::io::Write::flush(&mut w).map_err(io)
}

// ---------------------------------------------------------------------------------------
// The graph
// ---------------------------------------------------------------------------------------

/// A pose graph (2D or 3D) as read from a g2o file: vertices with their ids and initial
/// values, edges with measurements and information matrices, fixed vertices.
#[pyclass(module = "posekit.pgo", name = "PoseGraph", frozen)]
pub struct PoseGraph {
    g: AnyPoseGraph,
}

/// Runs `$body` with `$g` the typed graph and `$P` its pose type.
macro_rules! with_graph {
    ($any:expr, |$g:ident, $P:ident| $body:expr) => {
        match $any {
            AnyPoseGraph::Se3($g) => {
                type $P = Pose3;
                $body
            }
            AnyPoseGraph::Se2($g) => {
                type $P = Pose2;
                $body
            }
        }
    };
}

/// The vertex ids as a uint64 array.
fn ids<'py, P: GraphPose>(py: Python<'py>, g: &CoreGraph<P>) -> Bound<'py, PyArray1<u64>> {
    PyArray1::from_vec(py, g.vertices().iter().map(|v| v.id).collect())
}

/// An objective at poses, errors as `ValueError`.
fn evaluate_graph<P: Row>(g: &CoreGraph<P>, poses: &[P], objective: Objective) -> PyResult<Cost> {
    let cost = posekit_pgo::evaluate(g, poses, objective).map_err(solve_error)?;
    if !cost.value.is_finite() {
        // posekit_pgo::evaluate sums squares that overflow (poses ~1e154 and beyond)
        return Err(PyValueError::new_err(format!(
            "The {} objective overflows at these poses (its value is not a finite float): \
             the poses are too large.",
            objective_name(objective)
        )));
    }
    Ok(cost)
}

#[pymethods]
impl PoseGraph {
    /// 3 for SE(3), 2 for SE(2).
    #[getter]
    fn dim(&self) -> usize {
        match self.g {
            AnyPoseGraph::Se3(_) => 3,
            AnyPoseGraph::Se2(_) => 2,
        }
    }

    /// The number of vertices (poses).
    #[getter]
    fn num_vertices(&self) -> usize {
        with_graph!(&self.g, |g, _P| g.num_vertices())
    }

    /// The number of edges (measurements).
    #[getter]
    fn num_edges(&self) -> usize {
        with_graph!(&self.g, |g, _P| g.num_edges())
    }

    /// The vertex ids `(n,)` (uint64), in vertex order (the order of every pose array).
    #[getter]
    fn ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        with_graph!(&self.g, |g, _P| ids(py, g))
    }

    /// The ids of the vertices fixed by `FIX` lines.
    #[getter]
    fn fixed_ids(&self) -> Vec<u64> {
        with_graph!(&self.g, |g, _P| g
            .fixed()
            .iter()
            .map(|&k| g.vertices()[k].id)
            .collect())
    }

    /// The edges' vertex ids `(m, 2)` (uint64): `[from, to]`, measuring `T_from⁻¹ T_to`.
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let flat: Vec<u64> = with_graph!(&self.g, |g, _P| g
            .edges()
            .iter()
            .flat_map(|e| [g.vertices()[e.from].id, g.vertices()[e.to].id])
            .collect());
        let m = flat.len() / 2;
        PyArray1::from_vec(py, flat).call_method1("reshape", ((m, 2),))
    }

    /// The measurements `(m, 7)` (3D) or `(m, 3)` (2D).
    #[getter]
    fn measurements<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        with_graph!(&self.g, |g, _P| {
            let m: Vec<_> = g.edges().iter().map(|e| e.measurement).collect();
            rows(py, &m)
        })
    }

    /// The information matrices `(m, 6, 6)` (3D, order `[tx ty tz rx ry rz]`) or `(m, 3, 3)`
    /// (2D, `[x y θ]`), as in the file.
    #[getter]
    fn information<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        with_graph!(&self.g, |g, P| {
            let n = P::INFO;
            let mut out = new_array(py, &[g.num_edges(), n, n]);
            for (o, e) in data_mut(&mut out).chunks_exact_mut(n * n).zip(g.edges()) {
                o.copy_from_slice(&P::info(&e.information));
            }
            out
        })
    }

    /// The initial poses `(n, 7)` / `(n, 3)` of the `VERTEX` lines, or `None` if the file has
    /// none (as CSAIL.g2o).
    #[getter]
    fn initial<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArrayDyn<f64>>> {
        with_graph!(&self.g, |g, _P| g.initial_values().map(|p| rows(py, &p)))
    }

    /// The value of `objective` at `poses` (an `(n, 7)` / `(n, 3)` array, or for a 3D graph
    /// a `RigidTransform` of `n` transforms).
    #[pyo3(signature = (poses, objective = "information"))]
    fn evaluate(&self, poses: &Bound<'_, PyAny>, objective: &str) -> PyResult<f64> {
        let o = parse_objective(poses.py(), objective)?;
        with_graph!(&self.g, |g, P| {
            let p = read_rows::<P>(poses, g.num_vertices())?;
            Ok(evaluate_graph(g, &p, o)?.value)
        })
    }

    /// Writes the graph as a g2o file.
    fn write_g2o(&self, path: PathBuf) -> PyResult<()> {
        with_graph!(&self.g, |g, _P| write_file(g, path))
    }

    /// Pickling: the graph as g2o text (posekit's g2o I/O is lossless).
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let mut text = Vec::new();
        with_graph!(&slf.get().g, |g, _P| g.write_g2o(&mut text))
            .map_err(|e| PyValueError::new_err(format!("cannot pickle this graph: {e}")))?;
        let f = slf.get_type().getattr("_from_g2o")?;
        PyTuple::new(
            py,
            [
                f,
                PyTuple::new(py, [PyBytes::new(py, &text).into_any()])?.into_any(),
            ],
        )
    }

    /// A graph from g2o text (unpickling).
    #[staticmethod]
    fn _from_g2o(text: &[u8]) -> PyResult<Self> {
        let file = G2oFile::parse_bytes(text, &ReadOptions::default())
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let g = AnyPoseGraph::from_g2o(&file).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self { g })
    }

    fn __repr__(&self) -> String {
        format!(
            "PoseGraph(dim={}, num_vertices={}, num_edges={})",
            self.dim(),
            self.num_vertices(),
            self.num_edges()
        )
    }
}

// ---------------------------------------------------------------------------------------
// The result
// ---------------------------------------------------------------------------------------

/// A solution of either space.
enum AnySolution {
    Se3(Solution<Pose3>),
    Se2(Solution<Pose2>),
}

/// Runs `$body` with `$s` the typed solution and `$P` its pose type.
macro_rules! with_solution {
    ($any:expr, |$s:ident, $P:ident| $body:expr) => {
        match $any {
            AnySolution::Se3($s) => {
                type $P = Pose3;
                $body
            }
            AnySolution::Se2($s) => {
                type $P = Pose2;
                $body
            }
        }
    };
}

/// The result of `posekit.pgo.optimize`: the optimised poses and the solver's report.
#[pyclass(module = "posekit.pgo", name = "OptimizeResult", frozen)]
pub struct OptimizeResult {
    graph: Py<PoseGraph>,
    solution: AnySolution,
}

/// A duration in seconds.
fn secs(d: Duration) -> f64 {
    d.as_secs_f64()
}

/// The optimised graph: `graph` with `poses` as its initial values.
fn with_poses<P: Row>(g: &CoreGraph<P>, poses: &[P]) -> PyResult<CoreGraph<P>> {
    let mut out = g.clone();
    for (k, p) in poses.iter().enumerate() {
        out.set_initial(k, *p)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
    }
    Ok(out)
}

#[pymethods]
impl OptimizeResult {
    /// The optimised poses `(n, 7)` rows `[x, y, z, qx, qy, qz, qw]` (3D) or `(n, 3)` rows
    /// `[x, y, θ]` (2D), in vertex order (`ids`).
    #[getter]
    fn poses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        with_solution!(&self.solution, |s, _P| rows(py, &s.poses))
    }

    /// The optimised poses as a `RigidTransform` of batch shape `(n,)` (3D graphs only).
    fn as_rigid_transform(&self, py: Python<'_>) -> PyResult<RigidTransform> {
        match &self.solution {
            AnySolution::Se3(s) => {
                let mut out = new_array(py, &[s.poses.len(), 7]);
                for (o, p) in data_mut(&mut out).chunks_exact_mut(7).zip(&s.poses) {
                    put_pose(*p, o);
                }
                Ok(RigidTransform::wrap(out))
            }
            AnySolution::Se2(_) => Err(PyValueError::new_err(
                "a 2D graph's poses are not RigidTransforms: use `poses` ((n, 3) [x, y, θ])",
            )),
        }
    }

    /// The vertex ids `(n,)`, the row order of `poses`.
    #[getter]
    fn ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        with_graph!(&self.graph.get().g, |g, _P| ids(py, g))
    }

    /// The graph that was optimised.
    #[getter]
    fn graph(&self, py: Python<'_>) -> Py<PoseGraph> {
        self.graph.clone_ref(py)
    }

    /// The requested objective at the result, without robust kernel: ½χ² for `"full"`
    /// (GTSAM's `graph.error`), g2o's χ² for `"g2o"`, SE-Sync's f for `"chordal"`.
    #[getter]
    fn cost(&self) -> f64 {
        with_solution!(&self.solution, |s, _P| s.final_cost.value)
    }

    /// The same objective at the initialisation.
    #[getter]
    fn initial_cost(&self) -> f64 {
        with_solution!(&self.solution, |s, _P| s.initial_cost.value)
    }

    /// The objective's name (`"information"`, `"g2o"`, `"chordal"`, `"geodesic"`: the
    /// command line's names).
    #[getter]
    fn objective(&self) -> &'static str {
        with_solution!(&self.solution, |s, _P| objective_name(
            s.final_cost.objective
        ))
    }

    /// Iterations (factorisations) over all stages.
    #[getter]
    fn iterations(&self) -> usize {
        with_solution!(&self.solution, |s, _P| s.iterations)
    }

    /// Why the last stage stopped: `"relative_decrease"`, `"step_norm"`, `"absolute_cost"`,
    /// `"max_iterations"`, `"damping_limit"`, `"cost_increased"` or `"trivial"`.
    #[getter]
    fn termination(&self) -> &'static str {
        with_solution!(&self.solution, |s, _P| s.termination.name())
    }

    /// Whether the last stage stopped on a convergence criterion (not a limit).
    #[getter]
    fn converged(&self) -> bool {
        with_solution!(&self.solution, |s, _P| s.termination.converged())
    }

    /// One dict per stage: `objective`, `initial_cost`, `final_cost` (the minimised
    /// quantity, robust if a kernel was set), `iterations`, `accepted`, `termination`,
    /// `time` (seconds).
    #[getter]
    fn stages<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let stages = with_solution!(&self.solution, |s, _P| s.stages.clone());
        let list = PyList::empty(py);
        for st in stages {
            let d = PyDict::new(py);
            d.set_item("objective", objective_name(st.objective))?;
            d.set_item("initial_cost", st.initial_cost)?;
            d.set_item("final_cost", st.final_cost)?;
            d.set_item("iterations", st.iterations)?;
            d.set_item("accepted", st.accepted)?;
            d.set_item("termination", st.termination.name())?;
            d.set_item("time", secs(st.time))?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// Wall time per phase in seconds: `setup`, `initialization`, `optimization`, `total`.
    #[getter]
    fn timings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = with_solution!(&self.solution, |s, _P| s.timings);
        let d = PyDict::new(py);
        d.set_item("setup", secs(t.setup))?;
        d.set_item("initialization", secs(t.initialization))?;
        d.set_item("optimization", secs(t.optimization))?;
        d.set_item("total", secs(t.total))?;
        Ok(d)
    }

    /// The ids of the vertices held fixed (the gauge): the `FIX` vertices, else the first
    /// vertex of each connected component.
    #[getter]
    fn gauge_ids(&self) -> Vec<u64> {
        let gauge = with_solution!(&self.solution, |s, _P| s.gauge.clone());
        with_graph!(&self.graph.get().g, |g, _P| gauge
            .iter()
            .map(|&k| g.vertices()[k].id)
            .collect())
    }

    /// How many information matrices were not positive definite and were repaired.
    #[getter]
    fn information_repaired(&self) -> usize {
        with_solution!(&self.solution, |s, _P| s.information.repaired)
    }

    /// The solver's multi-line summary.
    fn summary(&self) -> String {
        with_solution!(&self.solution, |s, _P| s.summary())
    }

    /// The value of `objective` at the optimised poses.
    #[pyo3(signature = (objective = "information"))]
    fn evaluate(&self, py: Python<'_>, objective: &str) -> PyResult<f64> {
        let o = parse_objective(py, objective)?;
        match (&self.graph.get().g, &self.solution) {
            (AnyPoseGraph::Se3(g), AnySolution::Se3(s)) => {
                Ok(evaluate_graph(g, &s.poses, o)?.value)
            }
            (AnyPoseGraph::Se2(g), AnySolution::Se2(s)) => {
                Ok(evaluate_graph(g, &s.poses, o)?.value)
            }
            _ => Err(PyValueError::new_err(
                "graph and solution of different spaces",
            )),
        }
    }

    /// Writes the graph with the optimised poses as its vertices to a g2o file.
    fn write_g2o(&self, path: PathBuf) -> PyResult<()> {
        match (&self.graph.get().g, &self.solution) {
            (AnyPoseGraph::Se3(g), AnySolution::Se3(s)) => {
                write_file(&with_poses(g, &s.poses)?, path)
            }
            (AnyPoseGraph::Se2(g), AnySolution::Se2(s)) => {
                write_file(&with_poses(g, &s.poses)?, path)
            }
            _ => Err(PyValueError::new_err(
                "graph and solution of different spaces",
            )),
        }
    }

    /// Pickling: the graph, the poses and the report as plain values.
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let state = with_solution!(&me.solution, |s, _P| report_state(py, s))?;
        let f = slf.get_type().getattr("_restore")?;
        let args = PyTuple::new(
            py,
            [
                me.graph.clone_ref(py).into_bound(py).into_any(),
                me.poses(py).into_any(),
                state,
            ],
        )?;
        PyTuple::new(py, [f, args.into_any()])
    }

    /// The result of `__reduce__` back (unpickling).
    #[staticmethod]
    fn _restore(
        graph: &Bound<'_, PoseGraph>,
        poses: &Bound<'_, PyAny>,
        state: &Bound<'_, PyTuple>,
    ) -> PyResult<Self> {
        let solution = match &graph.get().g {
            AnyPoseGraph::Se3(g) => AnySolution::Se3(restore_solution(
                exact_rows(poses, g.num_vertices())?,
                state,
            )?),
            AnyPoseGraph::Se2(g) => AnySolution::Se2(restore_solution(
                exact_rows(poses, g.num_vertices())?,
                state,
            )?),
        };
        Ok(Self {
            graph: graph.clone().unbind(),
            solution,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "OptimizeResult(objective={:?}, cost={:?}, iterations={}, termination={:?})",
            self.objective(),
            self.cost(),
            self.iterations(),
            self.termination()
        )
    }
}

/// Every objective, termination and linear solver, to read their names back.
const OBJECTIVES: [Objective; 4] = [
    Objective::Full,
    Objective::G2o,
    Objective::Chordal,
    Objective::Geodesic,
];
const TERMINATIONS: [Termination; 7] = [
    Termination::RelativeDecrease,
    Termination::StepNorm,
    Termination::AbsoluteCost,
    Termination::MaxIterations,
    Termination::DampingLimit,
    Termination::CostIncreased,
    Termination::Trivial,
];
const LINEAR_SOLVERS: [(LinearSolver, &str); 3] = [
    (LinearSolver::Auto, "auto"),
    (LinearSolver::Direct, "direct"),
    (LinearSolver::Iterative, "iterative"),
];

fn objective_named(name: &str) -> PyResult<Objective> {
    OBJECTIVES
        .into_iter()
        .find(|o| o.name() == name)
        .ok_or_else(|| PyValueError::new_err(format!("unknown objective '{name}'")))
}

fn termination_named(name: &str) -> PyResult<Termination> {
    TERMINATIONS
        .into_iter()
        .find(|t| t.name() == name)
        .ok_or_else(|| PyValueError::new_err(format!("unknown termination '{name}'")))
}

type CostState = (String, f64, Option<f64>, Option<f64>);
type StageState = (String, f64, f64, usize, usize, usize, String, u64);
type ReportState = (
    CostState,
    CostState,
    Vec<StageState>,
    usize,
    String,
    [u64; 4],
    (usize, usize, Vec<(usize, Option<usize>)>, usize),
    Vec<usize>,
    String,
);

fn cost_state(c: &Cost) -> CostState {
    (
        c.objective.name().into(),
        c.value,
        c.rotation,
        c.translation,
    )
}

fn cost_of(c: CostState) -> PyResult<Cost> {
    Ok(Cost {
        objective: objective_named(&c.0)?,
        value: c.1,
        rotation: c.2,
        translation: c.3,
    })
}

/// A duration in whole nanoseconds (exact, for pickling).
fn nanos(d: Duration) -> u64 {
    u64::try_from(d.as_nanos()).unwrap_or(u64::MAX)
}

/// A solution's report (everything but the poses) as a tuple of plain values.
fn report_state<'py, P>(py: Python<'py>, s: &Solution<P>) -> PyResult<Bound<'py, PyAny>> {
    let stages: Vec<StageState> = s
        .stages
        .iter()
        .map(|st| {
            (
                st.objective.name().into(),
                st.initial_cost,
                st.final_cost,
                st.iterations,
                st.accepted,
                st.linear_iterations,
                st.termination.name().into(),
                nanos(st.time),
            )
        })
        .collect();
    let t = &s.timings;
    let info = &s.information;
    let state: ReportState = (
        cost_state(&s.initial_cost),
        cost_state(&s.final_cost),
        stages,
        s.iterations,
        s.termination.name().into(),
        [
            nanos(t.setup),
            nanos(t.initialization),
            nanos(t.optimization),
            nanos(t.total),
        ],
        (
            info.edges,
            info.not_positive_definite,
            info.first_not_positive_definite
                .iter()
                .map(|e| (e.edge, e.line))
                .collect(),
            info.repaired,
        ),
        s.gauge.clone(),
        LINEAR_SOLVERS
            .iter()
            .find(|(l, _)| *l == s.linear_solver)
            .map_or("auto", |(_, n)| n)
            .into(),
    );
    Ok(state.into_pyobject(py)?.into_any())
}

/// A solution from its poses and [`report_state`]'s tuple.
fn restore_solution<P>(poses: Vec<P>, state: &Bound<'_, PyTuple>) -> PyResult<Solution<P>> {
    let (initial, fin, stages, iterations, termination, t, info, gauge, linear): ReportState =
        state.extract()?;
    let duration = Duration::from_nanos;
    let stages = stages
        .into_iter()
        .map(|st| {
            Ok(StageReport {
                objective: objective_named(&st.0)?,
                initial_cost: st.1,
                final_cost: st.2,
                iterations: st.3,
                accepted: st.4,
                linear_iterations: st.5,
                termination: termination_named(&st.6)?,
                time: duration(st.7),
            })
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok(Solution {
        poses,
        initial_cost: cost_of(initial)?,
        final_cost: cost_of(fin)?,
        stages,
        iterations,
        termination: termination_named(&termination)?,
        timings: Timings {
            setup: duration(t[0]),
            initialization: duration(t[1]),
            optimization: duration(t[2]),
            total: duration(t[3]),
        },
        information: InformationReport {
            edges: info.0,
            not_positive_definite: info.1,
            first_not_positive_definite: info
                .2
                .into_iter()
                .map(|(edge, line)| EdgeRef { edge, line })
                .collect(),
            repaired: info.3,
        },
        gauge,
        linear_solver: LINEAR_SOLVERS
            .iter()
            .find(|(_, n)| *n == linear)
            .map_or(LinearSolver::Auto, |(l, _)| *l),
    })
}

// ---------------------------------------------------------------------------------------
// Functions
// ---------------------------------------------------------------------------------------

/// `pgo.read_g2o(path)`: a 2D or 3D pose graph, as the file says.
#[pyfunction]
fn read_g2o(py: Python<'_>, path: PathBuf) -> PyResult<PoseGraph> {
    let g = py
        .detach(|| AnyPoseGraph::read_g2o(&path))
        .map_err(load_error)?;
    Ok(PoseGraph { g })
}

/// The dict of an iteration report, for the callback.
fn report_dict<'py>(py: Python<'py>, r: &IterationReport) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("stage", r.stage)?;
    d.set_item("objective", objective_name(r.objective))?;
    d.set_item("iteration", r.iteration)?;
    d.set_item("cost", r.cost)?;
    d.set_item("candidate_cost", r.candidate_cost)?;
    d.set_item("step_norm", r.step_norm)?;
    d.set_item("lambda", r.lambda)?;
    d.set_item("accepted", r.accepted)?;
    d.set_item("elapsed", secs(r.elapsed))?;
    Ok(d)
}

/// Optimises a typed graph, with the GIL released; a callback gets the GIL back for each
/// report. The first exception a callback raises stops further calls and is raised when
/// the solver returns.
fn run<P: Row>(
    py: Python<'_>,
    g: &CoreGraph<P>,
    options: &Options,
    callback: Option<Py<PyAny>>,
) -> PyResult<Solution<P>> {
    match callback {
        None => py
            .detach(|| posekit_pgo::optimize(g, options))
            .map_err(solve_error),
        Some(cb) => {
            let mut raised: Option<PyErr> = None;
            let s = py.detach(|| {
                posekit_pgo::optimize_with_callback(g, options, |r| {
                    if raised.is_some() {
                        return;
                    }
                    Python::attach(|py| {
                        let result = report_dict(py, r).and_then(|d| cb.call1(py, (d,)));
                        if let Err(e) = result {
                            raised = Some(e);
                        }
                    });
                })
            });
            if let Some(e) = raised {
                return Err(e);
            }
            s.map_err(solve_error)
        }
    }
}

/// `pgo.optimize(graph, ...)`: the optimised poses and the solver's report.
#[pyfunction]
#[pyo3(signature = (graph, *, objective = "information", method = "lm", init = "chordal",
                    continuation = true, robust = None, max_iterations = 100,
                    relative_tolerance = 1e-8, continuation_tolerance = 1e-3,
                    step_tolerance = 1e-12, absolute_tolerance = 0.0, initial_lambda = 1e-8,
                    refinement_lambda = 1e-12, information_repair = "nearest", callback = None))]
#[allow(clippy::too_many_arguments)]
fn optimize(
    py: Python<'_>,
    graph: &Bound<'_, PyAny>,
    objective: &str,
    method: &str,
    init: &str,
    continuation: bool,
    robust: Option<&Bound<'_, PyAny>>,
    max_iterations: usize,
    relative_tolerance: f64,
    continuation_tolerance: f64,
    step_tolerance: f64,
    absolute_tolerance: f64,
    initial_lambda: f64,
    refinement_lambda: f64,
    information_repair: &str,
    callback: Option<&Bound<'_, PyAny>>,
) -> PyResult<OptimizeResult> {
    let graph = graph.cast::<PoseGraph>().map_err(|_| {
        PyTypeError::new_err(format!(
            "Expected `graph` to be a `posekit.pgo.PoseGraph`, got {}.",
            type_name(graph)
        ))
    })?;
    let options = Options {
        objective: parse_objective(py, objective)?,
        continuation,
        initialization: parse_init(py, init)?,
        method: parse_method(method)?,
        kernel: parse_robust(robust)?,
        max_iterations,
        relative_tolerance,
        continuation_tolerance,
        step_tolerance,
        absolute_tolerance,
        initial_lambda,
        refinement_lambda,
        information_repair: parse_repair(information_repair)?,
        // the linear solver: automatic (direct below the memory budget)
        ..Options::default()
    };
    options.validate().map_err(solve_error)?;
    let callback = match callback {
        Some(c) if !c.is_none() => {
            if !c.is_callable() {
                return Err(PyTypeError::new_err("`callback` must be callable or None."));
            }
            Some(c.clone().unbind())
        }
        _ => None,
    };
    let solution = match &graph.get().g {
        AnyPoseGraph::Se3(g) => AnySolution::Se3(run(py, g, &options, callback)?),
        AnyPoseGraph::Se2(g) => AnySolution::Se2(run(py, g, &options, callback)?),
    };
    Ok(OptimizeResult {
        graph: graph.clone().unbind(),
        solution,
    })
}

/// `pgo.evaluate(graph, poses, objective="full")`: an objective's value at any poses.
#[pyfunction]
#[pyo3(signature = (graph, poses, objective = "information"))]
fn evaluate(graph: &Bound<'_, PyAny>, poses: &Bound<'_, PyAny>, objective: &str) -> PyResult<f64> {
    let graph = graph.cast::<PoseGraph>().map_err(|_| {
        PyTypeError::new_err(format!(
            "Expected `graph` to be a `posekit.pgo.PoseGraph`, got {}.",
            type_name(graph)
        ))
    })?;
    graph.get().evaluate(poses, objective)
}

/// The submodule `_posekit.pgo` (re-exported as `posekit.pgo`).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let p = PyModule::new(m.py(), "pgo")?;
    p.add_class::<PoseGraph>()?;
    p.add_class::<OptimizeResult>()?;
    p.add_function(wrap_pyfunction!(read_g2o, &p)?)?;
    p.add_function(wrap_pyfunction!(optimize, &p)?)?;
    p.add_function(wrap_pyfunction!(evaluate, &p)?)?;
    m.add_submodule(&p)?;
    Ok(())
}
