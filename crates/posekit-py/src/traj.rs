//! `posekit.traj`: posekit-traj's trajectories and metrics — a trajectory is its stamps
//! (a NumPy array, or `None`) and its poses (a `posekit.RigidTransform`); `ape`, `rpe`
//! and `kitti` take evo's options and return an `Evaluation` of NumPy arrays.

use crate::convert::{data, f64_array, new_array, shape_of};
use crate::rigid::RigidTransform;
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods};
use posekit::{Pose3, Quat, Vector3};
use posekit_traj::format::{self, bag, ReadSettings, WriteSettings};
use posekit_traj::kitti::{KittiOptions, KITTI_LENGTHS};
use posekit_traj::{
    AlignMethod, DeltaUnit, EvalOptions, Evaluation as Eval, FormatChoice, Metric, PoseRelation,
    RotationInput, RpeOptions, SyncMethod, SyncOptions, Trajectory as Traj,
};
use pyo3::exceptions::{PyFileNotFoundError, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

fn error(e: posekit_traj::Error) -> PyErr {
    let msg = e.to_string();
    match &e {
        posekit_traj::Error::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(msg)
        }
        posekit_traj::Error::Io { .. } => PyOSError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

fn parse<T: std::str::FromStr<Err = String>>(s: &str) -> PyResult<T> {
    s.parse().map_err(PyValueError::new_err)
}

fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArray1<f64>> {
    PyArray1::from_slice(py, v)
}

fn points<'py>(py: Python<'py>, v: &[Vector3]) -> Bound<'py, PyArrayDyn<f64>> {
    let a = new_array(py, &[v.len(), 3]);
    {
        let mut rw = a.readwrite();
        if let Ok(s) = rw.as_slice_mut() {
            for (o, p) in s.chunks_exact_mut(3).zip(v) {
                o.copy_from_slice(&p.to_array());
            }
        }
    }
    a
}

/// Index pairs as a (k, 2) float array (NumPy's default for mixed use; exact below 2⁵³).
fn pairs_array<'py>(py: Python<'py>, pairs: &[(usize, usize)]) -> Bound<'py, PyArrayDyn<f64>> {
    let a = new_array(py, &[pairs.len(), 2]);
    {
        let mut rw = a.readwrite();
        if let Ok(s) = rw.as_slice_mut() {
            for (o, (i, j)) in s.chunks_exact_mut(2).zip(pairs) {
                o[0] = *i as f64;
                o[1] = *j as f64;
            }
        }
    }
    a
}

/// A trajectory: timestamps (seconds, or none) and poses (`world_from_body`).
#[pyclass(module = "posekit.traj", name = "Trajectory")]
pub struct Trajectory {
    inner: Traj,
}

#[pymethods]
impl Trajectory {
    /// `Trajectory(poses, stamps=None, name="")`: from a `RigidTransform` of n poses and
    /// n stamps.
    #[new]
    #[pyo3(signature = (poses, stamps = None, name = "trajectory"))]
    fn new(
        py: Python<'_>,
        poses: &Bound<'_, RigidTransform>,
        stamps: Option<&Bound<'_, PyAny>>,
        name: &str,
    ) -> PyResult<Self> {
        let rt = poses.borrow();
        let items = rt.items(py);
        let poses: Vec<Pose3> = items
            .chunks_exact(7)
            .map(|s| {
                Pose3::from_parts(
                    Quat::from_xyzw_unchecked(s[0], s[1], s[2], s[3]),
                    Vector3::new(s[4], s[5], s[6]),
                )
            })
            .collect();
        let stamps = match stamps {
            None => None,
            Some(s) => {
                let a = f64_array(s)?;
                if shape_of(&a).len() != 1 {
                    return Err(PyValueError::new_err("stamps must be a 1-D array"));
                }
                Some(data(&a).to_vec())
            }
        };
        Ok(Self {
            inner: Traj::from_poses(name, poses, stamps).map_err(error)?,
        })
    }

    /// The timestamps (n,), or None.
    #[getter]
    fn stamps<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.stamps().map(|s| array1(py, &s))
    }

    /// The poses, a `RigidTransform` of n transforms.
    #[getter]
    fn poses(&self, py: Python<'_>) -> RigidTransform {
        let a = new_array(py, &[self.inner.len(), 7]);
        {
            let mut rw = a.readwrite();
            if let Ok(s) = rw.as_slice_mut() {
                for (o, e) in s.chunks_exact_mut(7).zip(&self.inner.entries) {
                    crate::rigid::put_pose(e.pose, o);
                }
            }
        }
        RigidTransform::wrap(a)
    }

    /// The positions (n, 3).
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let p: Vec<Vector3> = self
            .inner
            .entries
            .iter()
            .map(|e| e.pose.translation())
            .collect();
        points(py, &p)
    }

    /// The file (or topic) it was read from.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Its format (`tum`, `kitti`, `euroc`, `g2o`, `bag`, `pose:REPR`, ...).
    #[getter]
    fn format(&self) -> String {
        self.inner.format.to_string()
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Trajectory({:?}, {} poses, format {})",
            self.inner.name,
            self.inner.len(),
            self.inner.format
        )
    }
}

/// `read(path, format="auto", *, degrees=False, matrix_tolerance=1e-6)`: a pose file, or a
/// bag topic `"run.bag:/odom"`.
#[pyfunction]
#[pyo3(signature = (path, format = "auto", *, degrees = false, matrix_tolerance = posekit::DEFAULT_ORTHONORMAL_TOLERANCE))]
fn read(
    py: Python<'_>,
    path: PathBuf,
    format: &str,
    degrees: bool,
    matrix_tolerance: f64,
) -> PyResult<Trajectory> {
    let choice: FormatChoice = parse(format)?;
    let settings = ReadSettings {
        degrees,
        matrix_tolerance,
        ..ReadSettings::default()
    };
    let inner = py
        .detach(|| format::read_path(&path, choice, &settings))
        .map_err(error)?;
    Ok(Trajectory { inner })
}

/// `write(trajectory, path, format)`: a pose file (tum, kitti, euroc, g2o, pose:REPR,
/// stamped-pose:REPR), or with format "bag" a bag of `geometry_msgs/PoseStamped` on
/// `topic` (`.bag`: ROS 1, `.mcap`: MCAP, else a ROS 2 bag directory of `storage`).
#[pyfunction]
#[pyo3(signature = (trajectory, path, format, *, topic = "/pose", frame_id = "world", storage = "sqlite3", degrees = false))]
#[allow(clippy::too_many_arguments)]
fn write(
    py: Python<'_>,
    trajectory: &Trajectory,
    path: PathBuf,
    format: &str,
    topic: &str,
    frame_id: &str,
    storage: &str,
    degrees: bool,
) -> PyResult<usize> {
    let f: posekit_traj::PoseFormat = parse(format)?;
    if f == posekit_traj::PoseFormat::Bag {
        let storage = match storage {
            "sqlite3" => bag::Ros2Storage::Sqlite,
            "mcap" => bag::Ros2Storage::Mcap,
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown storage '{other}' (expected sqlite3 or mcap)"
                )))
            }
        };
        return py
            .detach(|| bag::write_bag(&path, &trajectory.inner, topic, frame_id, storage))
            .map_err(error);
    }
    let settings = WriteSettings {
        degrees,
        delimiter: trajectory
            .inner
            .delimiter
            .unwrap_or(posekit_traj::text::Delimiter::Comma),
        ..WriteSettings::default()
    };
    let name = path.display().to_string();
    let mut bytes = Vec::new();
    let summary =
        format::write(&trajectory.inner, f, &settings, &mut bytes, &name).map_err(error)?;
    std::fs::write(&path, bytes)
        .map_err(|e| error(posekit_traj::Error::io(format!("cannot write {name}"), e)))?;
    Ok(summary.poses)
}

/// `associate(ref_stamps, est_stamps, max_diff=0.01, offset=0.0)`: evo's
/// `associate_trajectories`, the index pairs (k, 2) (reference, estimate).
#[pyfunction]
#[pyo3(signature = (ref_stamps, est_stamps, max_diff = 0.01, offset = 0.0))]
fn associate<'py>(
    py: Python<'py>,
    ref_stamps: &Bound<'py, PyAny>,
    est_stamps: &Bound<'py, PyAny>,
    max_diff: f64,
    offset: f64,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (r, e) = (f64_array(ref_stamps)?, f64_array(est_stamps)?);
    let pairs = posekit_traj::sync::associate(data(&r), data(&e), max_diff, offset);
    Ok(pairs_array(py, &pairs))
}

/// The result of `ape`, `rpe` or `kitti`.
#[pyclass(module = "posekit.traj", name = "Evaluation", frozen)]
pub struct Evaluation {
    inner: Eval,
}

#[pymethods]
impl Evaluation {
    /// evo's title.
    #[getter]
    fn title(&self) -> String {
        self.inner.title.clone()
    }
    /// `{"rmse", "mean", "median", "std", "min", "max", "sse"}`.
    #[getter]
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for name in posekit_traj::Stats::NAMES {
            d.set_item(name, self.inner.stats.get(name).unwrap_or(f64::NAN))?;
        }
        Ok(d)
    }
    /// The errors (k,).
    #[getter]
    fn errors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.errors)
    }
    /// The matched-pose index of each error (k,).
    #[getter]
    fn indices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<usize>> {
        PyArray1::from_slice(py, &self.inner.indices)
    }
    /// The estimate's stamp at each error, or None.
    #[getter]
    fn timestamps<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.timestamps.as_deref().map(|t| array1(py, t))
    }
    /// Seconds from the first matched pose at each error, or None.
    #[getter]
    fn seconds_from_start<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner
            .seconds_from_start
            .as_deref()
            .map(|t| array1(py, t))
    }
    /// The reference's path length at each error.
    #[getter]
    fn distances_from_start<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        array1(py, &self.inner.distances_from_start)
    }
    /// The number of matched poses.
    #[getter]
    fn matched(&self) -> usize {
        self.inner.matched
    }
    /// How they were matched: "timestamp", "id" or "index".
    #[getter]
    fn matching(&self) -> &'static str {
        self.inner.matching.name()
    }
    /// RPE: the pairs (k, 2) of matched-pose indices, else None.
    #[getter]
    fn pairs<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArrayDyn<f64>>> {
        self.inner.pairs.as_ref().map(|p| pairs_array(py, p))
    }
    /// The transform applied to the estimate: `{"rotation_xyzw", "translation", "scale"}`
    /// (p -> scale * R p + t), or None.
    #[getter]
    fn alignment<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(a) = self.inner.alignment else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("rotation_xyzw", array1(py, &a.rotation.to_array()))?;
        d.set_item("translation", array1(py, &a.translation.to_array()))?;
        d.set_item("scale", a.scale)?;
        Ok(Some(d))
    }
    /// The matched reference positions (m, 3).
    #[getter]
    fn reference_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        points(py, &self.inner.reference_positions)
    }
    /// The matched, aligned estimate positions (m, 3).
    #[getter]
    fn estimate_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        points(py, &self.inner.estimate_positions)
    }
    /// KITTI: `{"translation_percent", "rotation_deg_per_m", "per_length": [...]}`.
    #[getter]
    fn kitti<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(k) = &self.inner.kitti else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("translation_percent", k.translation_percent)?;
        d.set_item("rotation_deg_per_m", k.rotation_deg_per_m)?;
        let per = pyo3::types::PyList::empty(py);
        for l in &k.per_length {
            let e = PyDict::new(py);
            e.set_item("length", l.length)?;
            e.set_item("count", l.count)?;
            e.set_item("translation_percent", l.translation_percent)?;
            e.set_item("rotation_deg_per_m", l.rotation_deg_per_m)?;
            per.append(e)?;
        }
        d.set_item("per_length", per)?;
        Ok(Some(d))
    }
    /// What a user should know (unsorted stamps, stamps matched by index).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner.warnings.clone()
    }
    fn __repr__(&self) -> String {
        format!(
            "Evaluation({:?}, rmse={})",
            self.inner.title.replace('\n', " "),
            self.inner.stats.rmse
        )
    }
}

/// The options every metric shares.
#[allow(clippy::too_many_arguments)]
fn options(
    metric: Metric,
    relation: &str,
    align: &str,
    n_to_align: Option<usize>,
    sync: &str,
    t_max_diff: f64,
    t_offset: f64,
    t_start: Option<f64>,
    t_end: Option<f64>,
    downsample: Option<usize>,
    motion_filter: Option<(f64, f64)>,
    project_to_plane: Option<&str>,
    matrices: &str,
) -> PyResult<EvalOptions> {
    Ok(EvalOptions {
        metric,
        relation: parse::<PoseRelation>(relation)?,
        align: parse::<AlignMethod>(align)?,
        n_to_align,
        sync: SyncOptions {
            method: parse::<SyncMethod>(sync)?,
            max_diff: t_max_diff,
            offset: t_offset,
            t_start,
            t_end,
        },
        downsample,
        motion_filter,
        project_to_plane: project_to_plane.map(parse).transpose()?,
        rotations: match matrices {
            "nearest" => RotationInput::Nearest,
            "as-written" => RotationInput::AsWritten,
            other => {
                return Err(PyValueError::new_err(format!(
                    "unknown matrices '{other}' (expected nearest or as-written)"
                )))
            }
        },
    })
}

fn run(
    py: Python<'_>,
    reference: &Trajectory,
    estimate: &Trajectory,
    o: &EvalOptions,
) -> PyResult<Evaluation> {
    let inner = py
        .detach(|| posekit_traj::evaluate(&reference.inner, &estimate.inner, o))
        .map_err(error)?;
    Ok(Evaluation { inner })
}

/// `ape(reference, estimate, *, relation="trans", align="none", ...)`: evo_ape.
#[pyfunction]
#[pyo3(signature = (reference, estimate, *, relation = "trans", align = "none", n_to_align = None,
                    sync = "nearest", t_max_diff = 0.01, t_offset = 0.0, t_start = None, t_end = None,
                    downsample = None, motion_filter = None, project_to_plane = None, matrices = "nearest"))]
#[allow(clippy::too_many_arguments)]
fn ape(
    py: Python<'_>,
    reference: &Trajectory,
    estimate: &Trajectory,
    relation: &str,
    align: &str,
    n_to_align: Option<usize>,
    sync: &str,
    t_max_diff: f64,
    t_offset: f64,
    t_start: Option<f64>,
    t_end: Option<f64>,
    downsample: Option<usize>,
    motion_filter: Option<(f64, f64)>,
    project_to_plane: Option<&str>,
    matrices: &str,
) -> PyResult<Evaluation> {
    let o = options(
        Metric::Ape,
        relation,
        align,
        n_to_align,
        sync,
        t_max_diff,
        t_offset,
        t_start,
        t_end,
        downsample,
        motion_filter,
        project_to_plane,
        matrices,
    )?;
    run(py, reference, estimate, &o)
}

/// `rpe(reference, estimate, *, delta=1, delta_unit="frames", ...)`: evo_rpe.
#[pyfunction]
#[pyo3(signature = (reference, estimate, *, relation = "trans", delta = 1.0, delta_unit = "frames",
                    delta_tol = 0.1, all_pairs = false, pairs_from_reference = false, align = "none",
                    n_to_align = None, sync = "nearest", t_max_diff = 0.01, t_offset = 0.0, t_start = None,
                    t_end = None, downsample = None, motion_filter = None, project_to_plane = None,
                    matrices = "nearest"))]
#[allow(clippy::too_many_arguments)]
fn rpe(
    py: Python<'_>,
    reference: &Trajectory,
    estimate: &Trajectory,
    relation: &str,
    delta: f64,
    delta_unit: &str,
    delta_tol: f64,
    all_pairs: bool,
    pairs_from_reference: bool,
    align: &str,
    n_to_align: Option<usize>,
    sync: &str,
    t_max_diff: f64,
    t_offset: f64,
    t_start: Option<f64>,
    t_end: Option<f64>,
    downsample: Option<usize>,
    motion_filter: Option<(f64, f64)>,
    project_to_plane: Option<&str>,
    matrices: &str,
) -> PyResult<Evaluation> {
    let metric = Metric::Rpe(RpeOptions {
        delta,
        unit: parse::<DeltaUnit>(delta_unit)?,
        delta_tol,
        all_pairs,
        pairs_from_reference,
    });
    let o = options(
        metric,
        relation,
        align,
        n_to_align,
        sync,
        t_max_diff,
        t_offset,
        t_start,
        t_end,
        downsample,
        motion_filter,
        project_to_plane,
        matrices,
    )?;
    run(py, reference, estimate, &o)
}

/// `kitti(reference, estimate, *, lengths=(100, ..., 800), step=10, ...)`: the KITTI
/// devkit's odometry metric.
#[pyfunction]
#[pyo3(signature = (reference, estimate, *, lengths = None, step = 10, align = "none", sync = "nearest",
                    t_max_diff = 0.01, t_offset = 0.0, matrices = "nearest"))]
#[allow(clippy::too_many_arguments)]
fn kitti(
    py: Python<'_>,
    reference: &Trajectory,
    estimate: &Trajectory,
    lengths: Option<Vec<f64>>,
    step: usize,
    align: &str,
    sync: &str,
    t_max_diff: f64,
    t_offset: f64,
    matrices: &str,
) -> PyResult<Evaluation> {
    let metric = Metric::Kitti(KittiOptions {
        lengths: lengths.unwrap_or_else(|| KITTI_LENGTHS.to_vec()),
        step,
    });
    let o = options(
        metric, "trans", align, None, sync, t_max_diff, t_offset, None, None, None, None, None,
        matrices,
    )?;
    run(py, reference, estimate, &o)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let t = PyModule::new(m.py(), "traj")?;
    t.add_class::<Trajectory>()?;
    t.add_class::<Evaluation>()?;
    for f in [
        wrap_pyfunction!(read, &t)?,
        wrap_pyfunction!(write, &t)?,
        wrap_pyfunction!(associate, &t)?,
        wrap_pyfunction!(ape, &t)?,
        wrap_pyfunction!(rpe, &t)?,
        wrap_pyfunction!(kitti, &t)?,
    ] {
        t.add_function(f)?;
    }
    m.add_submodule(&t)?;
    Ok(())
}
