//! `posekit.camera`: pinhole intrinsics, OpenCV's two distortion models and the camera model
//! of posekit's `camera` module (projection, unprojection, bearings, undistortion, with their
//! Jacobians) on batches of numpy arrays.
//!
//! A batch either succeeds as a whole or raises `ValueError` with the core error's message
//! and the flat index of the first item that failed (a point behind the camera, outside the
//! distortion model's domain, an undistortion that did not converge, a non-finite value):
//! nothing returns NaN.

use crate::convert::{
    broadcast_items, broadcast_shapes, check_finite, data, data_mut, f64_array, fmt_shape,
    map_infallible, map_items, new_array, shape_of, try_map_broadcast, type_error, value_error,
    with_tail, Input, Source,
};
use crate::lie::{transform_arg, type_name};
use crate::rigid::pose;
use numpy::PyArrayDyn;
use posekit::camera::{
    BrownConrady as CoreBrownConrady, Camera as CoreCamera, Distortion, Extrinsic,
    Intrinsics as CoreIntrinsics, KannalaBrandt as CoreKannalaBrandt, NoDistortion, OpenCv, OpenGl,
    RosBody,
};
use posekit::frames::{Any, Point3};
use posekit::{Error, Pose3, Vector2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

// ---------------------------------------------------------------------------------------
// Intrinsics and distortion models
// ---------------------------------------------------------------------------------------

/// Pinhole intrinsics `K = [[fx, skew, cx], [0, fy, cy], [0, 0, 1]]` (OpenCV's pixel
/// convention: the centre of the top-left pixel is (0, 0)).
#[pyclass(module = "posekit.camera", name = "Intrinsics", frozen)]
#[derive(Clone, Copy)]
pub struct Intrinsics {
    k: CoreIntrinsics,
}

#[pymethods]
impl Intrinsics {
    /// `Intrinsics(fx, fy, cx, cy, skew=0.0)`; `fx`, `fy` > 0, all finite.
    #[new]
    #[pyo3(signature = (fx, fy, cx, cy, skew = 0.0))]
    fn py_new(fx: f64, fy: f64, cx: f64, cy: f64, skew: f64) -> PyResult<Self> {
        CoreIntrinsics::with_skew(fx, fy, cx, cy, skew)
            .map(|k| Self { k })
            .map_err(|e| value_error(e, 0, 1))
    }

    /// From a 3×3 matrix K (upper triangular, last row `[0, 0, 1]`).
    #[staticmethod]
    fn from_matrix(matrix: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self {
            k: intrinsics_of_matrix(matrix)?,
        })
    }

    /// The focal length along x (pixels).
    #[getter]
    fn fx(&self) -> f64 {
        self.k.fx()
    }

    /// The focal length along y (pixels).
    #[getter]
    fn fy(&self) -> f64 {
        self.k.fy()
    }

    /// The principal point's x (pixels).
    #[getter]
    fn cx(&self) -> f64 {
        self.k.cx()
    }

    /// The principal point's y (pixels).
    #[getter]
    fn cy(&self) -> f64 {
        self.k.cy()
    }

    /// The skew K₀₁.
    #[getter]
    fn skew(&self) -> f64 {
        self.k.skew()
    }

    /// The 3×3 matrix K.
    fn as_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let mut out = new_array(py, &[3, 3]);
        data_mut(&mut out).copy_from_slice(self.k.matrix().as_flattened());
        out
    }

    /// `[fx, fy, cx, cy, skew]`: the column order of the Jacobians.
    fn as_array<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vector(py, &self.k.to_array())
    }

    fn __getnewargs__(&self) -> (f64, f64, f64, f64, f64) {
        let [fx, fy, cx, cy, s] = self.k.to_array();
        (fx, fy, cx, cy, s)
    }

    fn __repr__(&self) -> String {
        let [fx, fy, cx, cy, s] = self.k.to_array();
        format!("Intrinsics(fx={fx:?}, fy={fy:?}, cx={cx:?}, cy={cy:?}, skew={s:?})")
    }
}

/// OpenCV's radial–tangential (Brown–Conrady, "plumb bob") distortion `[k1, k2, p1, p2, k3]`.
#[pyclass(module = "posekit.camera", name = "BrownConrady", frozen)]
#[derive(Clone, Copy)]
pub struct BrownConrady {
    d: CoreBrownConrady,
}

#[pymethods]
impl BrownConrady {
    /// `BrownConrady(k1=0, k2=0, p1=0, p2=0, k3=0)`, OpenCV's `distCoeffs` order.
    #[new]
    #[pyo3(signature = (k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0))]
    fn py_new(k1: f64, k2: f64, p1: f64, p2: f64, k3: f64) -> PyResult<Self> {
        CoreBrownConrady::new(k1, k2, p1, p2, k3)
            .map(|d| Self { d })
            .map_err(|e| value_error(e, 0, 1))
    }

    /// The coefficients `[k1, k2, p1, p2, k3]`.
    #[getter]
    fn coeffs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vector(py, &self.d.coeffs())
    }

    /// The radius of the valid domain on the normalized image plane, `None` if unbounded.
    #[getter]
    fn max_radius(&self) -> Option<f64> {
        self.d.max_radius()
    }

    fn __getnewargs__(&self) -> (f64, f64, f64, f64, f64) {
        let [k1, k2, p1, p2, k3] = self.d.coeffs();
        (k1, k2, p1, p2, k3)
    }

    fn __repr__(&self) -> String {
        let [k1, k2, p1, p2, k3] = self.d.coeffs();
        format!("BrownConrady(k1={k1:?}, k2={k2:?}, p1={p1:?}, p2={p2:?}, k3={k3:?})")
    }
}

/// OpenCV's fisheye (Kannala–Brandt, equidistant) distortion `[k1, k2, k3, k4]`.
#[pyclass(module = "posekit.camera", name = "KannalaBrandt", frozen)]
#[derive(Clone, Copy)]
pub struct KannalaBrandt {
    d: CoreKannalaBrandt,
}

#[pymethods]
impl KannalaBrandt {
    /// `KannalaBrandt(k1=0, k2=0, k3=0, k4=0)`, the order of `cv2.fisheye`'s `D`.
    #[new]
    #[pyo3(signature = (k1 = 0.0, k2 = 0.0, k3 = 0.0, k4 = 0.0))]
    fn py_new(k1: f64, k2: f64, k3: f64, k4: f64) -> PyResult<Self> {
        CoreKannalaBrandt::new(k1, k2, k3, k4)
            .map(|d| Self { d })
            .map_err(|e| value_error(e, 0, 1))
    }

    /// The coefficients `[k1, k2, k3, k4]`.
    #[getter]
    fn coeffs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        vector(py, &self.d.coeffs())
    }

    /// θ_max: the largest angle from the optical axis (exclusive) of the valid domain.
    #[getter]
    fn max_angle(&self) -> f64 {
        self.d.max_angle()
    }

    fn __getnewargs__(&self) -> (f64, f64, f64, f64) {
        let [k1, k2, k3, k4] = self.d.coeffs();
        (k1, k2, k3, k4)
    }

    fn __repr__(&self) -> String {
        let [k1, k2, k3, k4] = self.d.coeffs();
        format!("KannalaBrandt(k1={k1:?}, k2={k2:?}, k3={k3:?}, k4={k4:?})")
    }
}

/// A new 1-D float64 array of `v`.
fn vector<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyArrayDyn<f64>> {
    let mut out = new_array(py, &[v.len()]);
    data_mut(&mut out).copy_from_slice(v);
    out
}

/// Intrinsics of a 3×3 array-like K, with the core's checks.
fn intrinsics_of_matrix(matrix: &Bound<'_, PyAny>) -> PyResult<CoreIntrinsics> {
    let a = f64_array(matrix)?;
    let shape = shape_of(&a);
    if shape != [3, 3] {
        return Err(PyValueError::new_err(format!(
            "Expected `K` to have shape (3, 3), got {}.",
            fmt_shape(&shape)
        )));
    }
    let m = data(&a);
    CoreIntrinsics::from_matrix([[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]])
        .map_err(|e| match e {
            // the core's message speaks of 4×4 transforms
            Error::NotHomogeneous => PyValueError::new_err(format!(
                "Expected `K` to be a camera matrix [[fx, skew, cx], [0, fy, cy], [0, 0, 1]] \
                 (K[1][0] = 0 and last row exactly [0, 0, 1]), got rows [{}, {}, {}], \
                 [{}, {}, {}], [{}, {}, {}].",
                m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8]
            )),
            e => value_error(e, 0, 1),
        })
}

// ---------------------------------------------------------------------------------------
// The camera
// ---------------------------------------------------------------------------------------

/// The distortion model of a camera.
#[derive(Clone, Copy)]
enum Dist {
    None,
    Bc(CoreBrownConrady),
    Kb(CoreKannalaBrandt),
}

impl Dist {
    /// The number of coefficients (the columns of the distortion Jacobians).
    fn count(self) -> usize {
        match self {
            Dist::None => 0,
            Dist::Bc(_) => 5,
            Dist::Kb(_) => 4,
        }
    }
}

/// The camera axes the points (and rays) of a call are given in.
#[derive(Clone, Copy)]
enum Frame {
    OpenCv,
    OpenGl,
    RosBody,
}

/// The `frame` argument.
fn parse_frame(s: &str) -> PyResult<Frame> {
    match s.to_ascii_lowercase().as_str() {
        "opencv" => Ok(Frame::OpenCv),
        "opengl" => Ok(Frame::OpenGl),
        "ros" | "rosbody" | "ros_body" => Ok(Frame::RosBody),
        _ => Err(PyValueError::new_err(format!(
            "Expected `frame` to be 'opencv', 'opengl' or 'ros', got '{s}'."
        ))),
    }
}

/// Runs `$body` with `$cam` the core camera (of the right distortion type) and `$C` the
/// frame type of the call.
macro_rules! dispatch {
    ($model:expr, $frame:expr, |$cam:ident, $C:ident| $body:expr) => {
        match ($model.dist, $frame) {
            (Dist::None, Frame::OpenCv) => {
                type $C = OpenCv;
                let $cam = CoreCamera::new($model.k, NoDistortion);
                $body
            }
            (Dist::None, Frame::OpenGl) => {
                type $C = OpenGl;
                let $cam = CoreCamera::new($model.k, NoDistortion);
                $body
            }
            (Dist::None, Frame::RosBody) => {
                type $C = RosBody;
                let $cam = CoreCamera::new($model.k, NoDistortion);
                $body
            }
            (Dist::Bc(d), Frame::OpenCv) => {
                type $C = OpenCv;
                let $cam = CoreCamera::new($model.k, d);
                $body
            }
            (Dist::Bc(d), Frame::OpenGl) => {
                type $C = OpenGl;
                let $cam = CoreCamera::new($model.k, d);
                $body
            }
            (Dist::Bc(d), Frame::RosBody) => {
                type $C = RosBody;
                let $cam = CoreCamera::new($model.k, d);
                $body
            }
            (Dist::Kb(d), Frame::OpenCv) => {
                type $C = OpenCv;
                let $cam = CoreCamera::new($model.k, d);
                $body
            }
            (Dist::Kb(d), Frame::OpenGl) => {
                type $C = OpenGl;
                let $cam = CoreCamera::new($model.k, d);
                $body
            }
            (Dist::Kb(d), Frame::RosBody) => {
                type $C = RosBody;
                let $cam = CoreCamera::new($model.k, d);
                $body
            }
        }
    };
}

/// Writes consecutive parts of an output item.
struct Out<'a> {
    o: &'a mut [f64],
    at: usize,
}

impl<'a> Out<'a> {
    fn new(o: &'a mut [f64]) -> Self {
        Self { o, at: 0 }
    }

    fn put(&mut self, v: &[f64]) {
        self.o[self.at..self.at + v.len()].copy_from_slice(v);
        self.at += v.len();
    }

    fn rows<R: AsRef<[f64]>>(&mut self, rows: &[R]) {
        for r in rows {
            self.put(r.as_ref());
        }
    }
}

/// A camera pose of a call: `world_from_cam` (a `Pose3<W, C>`, Jacobians for `T ∘ Exp(τ)`)
/// or `cam_from_world` (an `Extrinsic<W, C>`, Jacobians for `E ∘ Exp(τ)`).
#[derive(Clone, Copy, PartialEq)]
enum Placement {
    WorldFromCam,
    CamFromWorld,
}

/// A camera: intrinsics K and a lens distortion (none, `BrownConrady` or `KannalaBrandt`).
#[pyclass(module = "posekit.camera", name = "Camera", frozen)]
pub struct Camera {
    k: CoreIntrinsics,
    dist: Dist,
}

/// The item shapes of each part of a method's output: the value, then the Jacobians.
type Parts = Vec<(&'static str, Vec<usize>)>;

impl Camera {
    /// Splits the items of `buf` (batch `batch`, each the concatenation of `parts`) into
    /// arrays: the value, or `(value, {name: jacobian})` with Jacobians.
    fn finish<'py>(
        py: Python<'py>,
        batch: &[usize],
        buf: &[f64],
        parts: &Parts,
        jacobians: bool,
    ) -> PyResult<Py<PyAny>> {
        let width = Self::width(parts);
        let mut arrays = Vec::with_capacity(parts.len());
        let mut offset = 0;
        for (name, tail) in parts {
            let w: usize = tail.iter().product();
            let mut a = new_array(py, &with_tail(batch, tail));
            for (o, x) in data_mut(&mut a)
                .chunks_exact_mut(w.max(1))
                .zip(buf.chunks_exact(width))
            {
                o.copy_from_slice(&x[offset..offset + w]);
            }
            offset += w;
            arrays.push((*name, a));
        }
        let mut it = arrays.into_iter();
        let (_, value) = it.next().expect("a value part");
        if !jacobians {
            return Ok(value.into_any().unbind());
        }
        let d = PyDict::new(py);
        for (name, a) in it {
            d.set_item(name, a)?;
        }
        Ok(PyTuple::new(py, [value.into_any(), d.into_any()])?
            .into_any()
            .unbind())
    }

    /// The total width of `parts`.
    fn width(parts: &Parts) -> usize {
        parts.iter().map(|(_, t)| t.iter().product::<usize>()).sum()
    }

    /// Reads `(..., w)` input.
    fn items<'py>(
        obj: &Bound<'py, PyAny>,
        w: usize,
        name: &str,
    ) -> PyResult<(Input<'py>, Vec<usize>)> {
        let a = f64_array(obj)?;
        let shape = shape_of(&a);
        if shape.last() != Some(&w) {
            return Err(PyValueError::new_err(format!(
                "Expected `{name}` to have shape (..., {w}), got {}.",
                fmt_shape(&shape)
            )));
        }
        Ok((a, shape[..shape.len() - 1].to_vec()))
    }

    /// The pose argument of the world methods: exactly one of the two.
    fn placement<'a, 'py>(
        world_from_cam: Option<&'a Bound<'py, PyAny>>,
        cam_from_world: Option<&'a Bound<'py, PyAny>>,
    ) -> PyResult<(&'a Bound<'py, PyAny>, Placement)> {
        match (world_from_cam, cam_from_world) {
            (Some(p), None) => Ok((p, Placement::WorldFromCam)),
            (None, Some(p)) => Ok((p, Placement::CamFromWorld)),
            _ => Err(PyValueError::new_err(
                "Give exactly one of `world_from_cam` (the camera's pose) and \
                 `cam_from_world` (the extrinsic, OpenCV's rvec/tvec).",
            )),
        }
    }

    /// Pixels `(..., 2)` and depths (broadcast to the pixels' batch, or both broadcast
    /// together) as items `(u, v, depth)`, with their batch shape.
    fn pixels_and_depths(
        py: Python<'_>,
        pixels: &Bound<'_, PyAny>,
        depth: &Bound<'_, PyAny>,
    ) -> PyResult<(Vec<f64>, Vec<usize>)> {
        let (px, pb) = Self::items(pixels, 2, "pixels")?;
        let d = f64_array(depth)?;
        let ds = shape_of(&d);
        let batch = broadcast_shapes(&pb, &ds).ok_or_else(|| {
            PyValueError::new_err(format!(
                "shape mismatch: `pixels` of batch shape {} and `depth` of shape {} cannot be \
                 broadcast together.",
                fmt_shape(&pb),
                fmt_shape(&ds)
            ))
        })?;
        let d1 = d
            .as_any()
            .call_method1("reshape", (PyTuple::new(py, with_tail(&ds, &[1]))?,))?;
        let pxs = broadcast_items(py, px.as_any(), 2, &batch)?;
        let dss = broadcast_items(py, &d1, 1, &batch)?;
        let mut out = Vec::with_capacity(3 * dss.len());
        for (p, d) in pxs.chunks_exact(2).zip(&dss) {
            out.extend_from_slice(&[p[0], p[1], *d]);
        }
        check_finite(&out, 3, "pixels or depths")?;
        Ok((out, batch))
    }

    /// Runs a fallible item map and raises the first error with its index.
    fn run<'a, F>(
        py: Python<'_>,
        input: impl Into<Source<'a>>,
        iw: usize,
        batch: &[usize],
        ow: usize,
        f: F,
    ) -> PyResult<Vec<f64>>
    where
        F: Fn(&[f64], &mut [f64]) -> Result<(), Error> + Sync + Send,
    {
        let count: usize = batch.iter().product();
        let mut buf = vec![0.0; count * ow];
        map_items(py, input, iw, &mut buf, ow, f).map_err(|(i, e)| value_error(e, i, count))?;
        Ok(buf)
    }

    /// Runs a fallible map over the broadcast of a pose batch and an item batch.
    #[allow(clippy::too_many_arguments)]
    fn run_posed<F>(
        py: Python<'_>,
        poses: &[f64],
        pose_batch: &[usize],
        input: &[f64],
        iw: usize,
        input_batch: &[usize],
        ow: usize,
        f: F,
    ) -> PyResult<(Vec<f64>, Vec<usize>)>
    where
        F: Fn(&[f64], &[f64], &mut [f64]) -> Result<(), Error> + Sync + Send,
    {
        let batch = broadcast_shapes(pose_batch, input_batch).ok_or_else(|| {
            PyValueError::new_err(format!(
                "shape mismatch: the pose's batch shape {} and the input's {} cannot be \
                 broadcast together.",
                fmt_shape(pose_batch),
                fmt_shape(input_batch)
            ))
        })?;
        let count: usize = batch.iter().product();
        let mut buf = vec![0.0; count * ow];
        try_map_broadcast(
            py,
            (poses, pose_batch, 7),
            (input, input_batch, iw),
            &mut buf,
            &batch,
            ow,
            f,
        )
        .map_err(|(i, e)| value_error(e, i, count))?;
        Ok((buf, batch))
    }
}

/// A point of frame `C` from an item.
#[inline]
fn point<C>(x: &[f64]) -> Point3<C> {
    Point3::new(x[0], x[1], x[2])
}

/// A stored `RigidTransform` item as the camera pose `T_wc` (`world_from_cam`).
#[inline]
fn world_pose<C>(s: &[f64]) -> Pose3<Any, C> {
    pose(s).with_frames::<Any, C>()
}

/// A stored `RigidTransform` item as the extrinsic `E = T_cw` (`cam_from_world`).
#[inline]
fn extrinsic<C>(s: &[f64]) -> Extrinsic<Any, C> {
    Extrinsic::from_cam_from_world(pose(s).with_frames::<C, Any>())
}

#[pymethods]
impl Camera {
    /// `Camera(K, distortion=None)`: `K` a 3×3 matrix or an `Intrinsics`; `distortion`
    /// `None`, a `BrownConrady` or a `KannalaBrandt`.
    #[new]
    #[pyo3(signature = (K, distortion = None))]
    #[allow(non_snake_case)]
    fn py_new(K: &Bound<'_, PyAny>, distortion: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let k = if let Ok(i) = K.cast::<Intrinsics>() {
            i.get().k
        } else {
            intrinsics_of_matrix(K)?
        };
        let dist = match distortion {
            None => Dist::None,
            Some(d) if d.is_none() => Dist::None,
            Some(d) => {
                if let Ok(b) = d.cast::<BrownConrady>() {
                    Dist::Bc(b.get().d)
                } else if let Ok(f) = d.cast::<KannalaBrandt>() {
                    Dist::Kb(f.get().d)
                } else {
                    return Err(type_error(format!(
                        "Expected `distortion` to be None, a `BrownConrady` or a \
                         `KannalaBrandt`, got {} (for OpenCV's distCoeffs write \
                         BrownConrady(*dist_coeffs)).",
                        type_name(d)
                    )));
                }
            }
        };
        Ok(Self { k, dist })
    }

    /// The intrinsics.
    #[getter]
    fn intrinsics(&self) -> Intrinsics {
        Intrinsics { k: self.k }
    }

    /// The 3×3 matrix K.
    #[getter]
    #[allow(non_snake_case)]
    fn K<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        Intrinsics { k: self.k }.as_matrix(py)
    }

    /// The distortion model, or `None`.
    #[getter]
    fn distortion(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        Ok(match self.dist {
            Dist::None => py.None(),
            Dist::Bc(d) => Py::new(py, BrownConrady { d })?.into_any(),
            Dist::Kb(d) => Py::new(py, KannalaBrandt { d })?.into_any(),
        })
    }

    fn __getnewargs__(&self, py: Python<'_>) -> PyResult<(Intrinsics, Py<PyAny>)> {
        Ok((Intrinsics { k: self.k }, self.distortion(py)?))
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        let d = self.distortion(py)?.bind(py).repr()?.to_string();
        Ok(format!(
            "Camera({}, distortion={d})",
            Intrinsics { k: self.k }.__repr__()
        ))
    }

    /// Pixels `(..., 2)` of points `(..., 3)` in the camera frame.
    #[pyo3(signature = (points, *, frame = "opencv", return_jacobians = false))]
    fn project(
        &self,
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        frame: &str,
        return_jacobians: bool,
    ) -> PyResult<Py<PyAny>> {
        let fr = parse_frame(frame)?;
        let (a, batch) = Self::items(points, 3, "points")?;
        check_finite(data(&a), 3, "point")?;
        let n = self.dist.count();
        let mut parts: Parts = vec![("pixel", vec![2])];
        if return_jacobians {
            parts.push(("point", vec![2, 3]));
            parts.push(("intrinsics", vec![2, 5]));
            parts.push(("distortion", vec![2, n]));
        }
        let ow = Self::width(&parts);
        let buf = dispatch!(self, fr, |cam, C| Self::run(
            py,
            data(&a),
            3,
            &batch,
            ow,
            |x, o| {
                let p = point::<C>(x);
                let mut w = Out::new(o);
                if return_jacobians {
                    let j = cam.project_with_jacobians(p)?;
                    w.put(&[j.pixel.x, j.pixel.y]);
                    w.rows(&j.d_pixel_d_point);
                    w.rows(&j.d_pixel_d_intrinsics);
                    w.rows(&j.d_pixel_d_distortion);
                } else {
                    let px = cam.project(p)?;
                    w.put(&[px.x, px.y]);
                }
                Ok(())
            }
        ))?;
        Self::finish(py, &batch, &buf, &parts, return_jacobians)
    }

    /// A boolean mask `(...)`: where `project(points, frame=frame)` succeeds (the point is
    /// finite, in front of the camera and inside the distortion model's domain). Filter a
    /// batch with it first instead of catching the `ValueError` of `project`.
    #[pyo3(signature = (points, *, frame = "opencv"))]
    fn can_project<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'py, PyAny>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyAny>> {
        let fr = parse_frame(frame)?;
        let (a, batch) = Self::items(points, 3, "points")?;
        let mut out = new_array(py, &batch);
        dispatch!(self, fr, |cam, C| map_infallible(
            py,
            data(&a),
            3,
            data_mut(&mut out),
            1,
            |x, o| {
                o[0] = if cam.project(point::<C>(x)).is_ok() {
                    1.0
                } else {
                    0.0
                };
            }
        ));
        out.call_method1("astype", ("bool",))
    }

    /// Pixels `(..., 2)` of world points `(..., 3)` seen from a camera placed by exactly one
    /// of `world_from_cam` (its pose) and `cam_from_world` (the extrinsic), a
    /// `RigidTransform` whose batch shape broadcasts with the points'.
    #[pyo3(signature = (points, *, world_from_cam = None, cam_from_world = None,
                        frame = "opencv", return_jacobians = false))]
    fn project_world(
        &self,
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        world_from_cam: Option<&Bound<'_, PyAny>>,
        cam_from_world: Option<&Bound<'_, PyAny>>,
        frame: &str,
        return_jacobians: bool,
    ) -> PyResult<Py<PyAny>> {
        let fr = parse_frame(frame)?;
        let (p, placement) = Self::placement(world_from_cam, cam_from_world)?;
        let t = transform_arg(
            p,
            match placement {
                Placement::WorldFromCam => "world_from_cam",
                Placement::CamFromWorld => "cam_from_world",
            },
        )?
        .get();
        let (a, ab) = Self::items(points, 3, "points")?;
        check_finite(data(&a), 3, "point")?;
        let n = self.dist.count();
        let mut parts: Parts = vec![("pixel", vec![2])];
        if return_jacobians {
            parts.push(("pose", vec![2, 6]));
            parts.push(("point", vec![2, 3]));
            parts.push(("intrinsics", vec![2, 5]));
            parts.push(("distortion", vec![2, n]));
        }
        let ow = Self::width(&parts);
        let (tb, items) = (t.batch(py), &t.items(py));
        let (buf, batch) = dispatch!(self, fr, |cam, C| Self::run_posed(
            py,
            items,
            &tb,
            data(&a),
            3,
            &ab,
            ow,
            |s, x, o| {
                let p = point::<Any>(x);
                let mut w = Out::new(o);
                if return_jacobians {
                    let j = match placement {
                        Placement::WorldFromCam => {
                            cam.project_world_with_jacobians(world_pose::<C>(s), p)?
                        }
                        Placement::CamFromWorld => {
                            cam.project_world_with_jacobians(extrinsic::<C>(s), p)?
                        }
                    };
                    w.put(&[j.pixel.x, j.pixel.y]);
                    w.rows(&j.d_pixel_d_pose);
                    w.rows(&j.d_pixel_d_point);
                    w.rows(&j.d_pixel_d_intrinsics);
                    w.rows(&j.d_pixel_d_distortion);
                } else {
                    let px = match placement {
                        Placement::WorldFromCam => cam.project_world(world_pose::<C>(s), p)?,
                        Placement::CamFromWorld => cam.project_world(extrinsic::<C>(s), p)?,
                    };
                    w.put(&[px.x, px.y]);
                }
                Ok(())
            }
        ))?;
        Self::finish(py, &batch, &buf, &parts, return_jacobians)
    }

    /// Points `(..., 3)` in the camera frame at depth `depth` (the OpenCV z along the
    /// optical axis, not the distance along the ray) that project to `pixels` `(..., 2)`;
    /// `depth` broadcasts with the pixels' batch shape.
    #[pyo3(signature = (pixels, depth, *, frame = "opencv", return_jacobians = false))]
    fn unproject(
        &self,
        py: Python<'_>,
        pixels: &Bound<'_, PyAny>,
        depth: &Bound<'_, PyAny>,
        frame: &str,
        return_jacobians: bool,
    ) -> PyResult<Py<PyAny>> {
        let fr = parse_frame(frame)?;
        let (input, batch) = Self::pixels_and_depths(py, pixels, depth)?;
        let n = self.dist.count();
        let mut parts: Parts = vec![("point", vec![3])];
        if return_jacobians {
            parts.push(("pixel", vec![3, 2]));
            parts.push(("depth", vec![3]));
            parts.push(("intrinsics", vec![3, 5]));
            parts.push(("distortion", vec![3, n]));
        }
        let ow = Self::width(&parts);
        let buf = dispatch!(self, fr, |cam, C| Self::run(
            py,
            &input,
            3,
            &batch,
            ow,
            |x, o| {
                let px = Vector2::new(x[0], x[1]);
                let mut w = Out::new(o);
                if return_jacobians {
                    let j = cam.unproject_with_jacobians::<C>(px, x[2])?;
                    w.put(&j.point.to_array());
                    w.rows(&j.d_point_d_pixel);
                    w.put(&j.d_point_d_depth);
                    w.rows(&j.d_point_d_intrinsics);
                    w.rows(&j.d_point_d_distortion);
                } else {
                    let p = cam.unproject::<C>(px, x[2])?;
                    w.put(&p.coords().to_array());
                }
                Ok(())
            }
        ))?;
        Self::finish(py, &batch, &buf, &parts, return_jacobians)
    }

    /// World points `(..., 3)` at depth `depth` that project to `pixels`, for a camera
    /// placed by exactly one of `world_from_cam` and `cam_from_world`.
    #[pyo3(signature = (pixels, depth, *, world_from_cam = None, cam_from_world = None,
                        frame = "opencv", return_jacobians = false))]
    #[allow(clippy::too_many_arguments)]
    fn unproject_world(
        &self,
        py: Python<'_>,
        pixels: &Bound<'_, PyAny>,
        depth: &Bound<'_, PyAny>,
        world_from_cam: Option<&Bound<'_, PyAny>>,
        cam_from_world: Option<&Bound<'_, PyAny>>,
        frame: &str,
        return_jacobians: bool,
    ) -> PyResult<Py<PyAny>> {
        let fr = parse_frame(frame)?;
        let (p, placement) = Self::placement(world_from_cam, cam_from_world)?;
        let t = transform_arg(
            p,
            match placement {
                Placement::WorldFromCam => "world_from_cam",
                Placement::CamFromWorld => "cam_from_world",
            },
        )?
        .get();
        let (input, ib) = Self::pixels_and_depths(py, pixels, depth)?;
        let n = self.dist.count();
        let mut parts: Parts = vec![("point", vec![3])];
        if return_jacobians {
            parts.push(("pose", vec![3, 6]));
            parts.push(("pixel", vec![3, 2]));
            parts.push(("depth", vec![3]));
            parts.push(("intrinsics", vec![3, 5]));
            parts.push(("distortion", vec![3, n]));
        }
        let ow = Self::width(&parts);
        let (tb, items) = (t.batch(py), &t.items(py));
        let (buf, batch) = dispatch!(self, fr, |cam, C| Self::run_posed(
            py,
            items,
            &tb,
            &input,
            3,
            &ib,
            ow,
            |s, x, o| {
                let px = Vector2::new(x[0], x[1]);
                let mut w = Out::new(o);
                if return_jacobians {
                    let j = match placement {
                        Placement::WorldFromCam => {
                            cam.unproject_world_with_jacobians(world_pose::<C>(s), px, x[2])?
                        }
                        Placement::CamFromWorld => {
                            cam.unproject_world_with_jacobians(extrinsic::<C>(s), px, x[2])?
                        }
                    };
                    w.put(&j.point.to_array());
                    w.rows(&j.d_point_d_pose);
                    w.rows(&j.d_point_d_pixel);
                    w.put(&j.d_point_d_depth);
                    w.rows(&j.d_point_d_intrinsics);
                    w.rows(&j.d_point_d_distortion);
                } else {
                    let q = match placement {
                        Placement::WorldFromCam => {
                            cam.unproject_world(world_pose::<C>(s), px, x[2])?
                        }
                        Placement::CamFromWorld => {
                            cam.unproject_world(extrinsic::<C>(s), px, x[2])?
                        }
                    };
                    w.put(&q.coords().to_array());
                }
                Ok(())
            }
        ))?;
        Self::finish(py, &batch, &buf, &parts, return_jacobians)
    }

    /// Unit rays `(..., 3)` from the camera centre through `pixels` `(..., 2)`.
    #[pyo3(signature = (pixels, *, frame = "opencv", return_jacobians = false))]
    fn bearing(
        &self,
        py: Python<'_>,
        pixels: &Bound<'_, PyAny>,
        frame: &str,
        return_jacobians: bool,
    ) -> PyResult<Py<PyAny>> {
        let fr = parse_frame(frame)?;
        let (a, batch) = Self::items(pixels, 2, "pixels")?;
        check_finite(data(&a), 2, "pixel")?;
        let n = self.dist.count();
        let mut parts: Parts = vec![("ray", vec![3])];
        if return_jacobians {
            parts.push(("pixel", vec![3, 2]));
            parts.push(("intrinsics", vec![3, 5]));
            parts.push(("distortion", vec![3, n]));
        }
        let ow = Self::width(&parts);
        let buf = dispatch!(self, fr, |cam, C| Self::run(
            py,
            data(&a),
            2,
            &batch,
            ow,
            |x, o| {
                let px = Vector2::new(x[0], x[1]);
                let mut w = Out::new(o);
                if return_jacobians {
                    let j = cam.bearing_with_jacobians::<C>(px)?;
                    w.put(&j.ray.to_array());
                    w.rows(&j.d_ray_d_pixel);
                    w.rows(&j.d_ray_d_intrinsics);
                    w.rows(&j.d_ray_d_distortion);
                } else {
                    w.put(&cam.bearing::<C>(px)?.to_array());
                }
                Ok(())
            }
        ))?;
        Self::finish(py, &batch, &buf, &parts, return_jacobians)
    }

    /// The ideal normalized image points `(X/Z, Y/Z)` `(..., 2)` of distorted `pixels`
    /// (OpenCV's `undistortPoints(pixels, K, D)` without `P`).
    fn undistort_points<'py>(
        &self,
        py: Python<'py>,
        pixels: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.undistort(py, pixels, false)
    }

    /// The pixels `(..., 2)` with the distortion removed, in the same K (OpenCV's
    /// `undistortPoints(pixels, K, D, P=K)`).
    fn undistort_pixels<'py>(
        &self,
        py: Python<'py>,
        pixels: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.undistort(py, pixels, true)
    }
}

impl Camera {
    /// `undistort_points` (`to_pixels` false) and `undistort_pixels` (true).
    fn undistort<'py>(
        &self,
        py: Python<'py>,
        pixels: &Bound<'py, PyAny>,
        to_pixels: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (a, batch) = Self::items(pixels, 2, "pixels")?;
        check_finite(data(&a), 2, "pixel")?;
        let mut out = new_array(py, &with_tail(&batch, &[2]));
        let count = batch.iter().product();
        dispatch!(self, Frame::OpenCv, |cam, _C| map_items(
            py,
            data(&a),
            2,
            data_mut(&mut out),
            2,
            |x, o| {
                let px = Vector2::new(x[0], x[1]);
                let y = if to_pixels {
                    cam.undistort_to_pixel(px)?
                } else {
                    cam.undistort_pixel(px)?
                };
                o.copy_from_slice(&[y.x, y.y]);
                Ok(())
            }
        ))
        .map_err(|(i, e): (usize, Error)| value_error(e, i, count))?;
        Ok(out)
    }
}

/// The submodule `_posekit.camera` (re-exported as `posekit.camera`).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let c = PyModule::new(m.py(), "camera")?;
    c.add_class::<Intrinsics>()?;
    c.add_class::<BrownConrady>()?;
    c.add_class::<KannalaBrandt>()?;
    c.add_class::<Camera>()?;
    m.add_submodule(&c)?;
    Ok(())
}
