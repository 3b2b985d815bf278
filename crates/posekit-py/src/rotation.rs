//! `posekit.Rotation`: SciPy 1.17's `Rotation`, on posekit's exact conversions.

use crate::batch_class::{batch_class_methods, copy_items, Stored};
use crate::convert::{
    broadcast_shapes, check_finite, data, data_mut, f64_array, f64_scalar, fmt_shape, gather,
    map_broadcast, map_chunks, map_infallible, map_items, new_array, num_or_shape, plain_error,
    shape_of, shareable, try_map_broadcast, type_error, value_error, with_tail, Groups, Input,
    Source,
};
use crate::davenport;
use crate::storage::{Snapshot, Storage};
use numpy::{PyArray1, PyArrayDyn, PyUntypedArrayMethods};
use posekit::batch::{self, Kernel};
use posekit::{align, stats, Error, EulerSeq, Quat, Rot3, Vector3};
use pyo3::exceptions::{PyNotImplementedError, PyTypeError, PyUserWarning, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyTuple, PyType};
use std::f64::consts::PI;
use std::sync::atomic::{AtomicBool, Ordering};

/// Rotations in 3 dimensions (SciPy 1.17's `scipy.spatial.transform.Rotation`).
///
/// A single rotation or an N-D batch of them, stored as a contiguous float64 array of
/// quaternions `(..., 4)`, scalar last. Create with the `from_*` methods, `identity`,
/// `random`, `concatenate` or `align_vectors`.
#[pyclass(module = "posekit", name = "Rotation", frozen, sequence)]
pub struct Rotation {
    /// `(..., 4)` quaternions `[x, y, z, w]`; shape `(4,)` for a single rotation. Private:
    /// every accessor returns a copy.
    quat: Storage,
}

// ---------------------------------------------------------------------------------------
// Quaternion items
// ---------------------------------------------------------------------------------------

#[inline]
pub(crate) fn quat(s: &[f64]) -> Quat {
    Quat::from_xyzw_unchecked(s[0], s[1], s[2], s[3])
}

#[inline]
pub(crate) fn put_quat(q: Quat, o: &mut [f64]) {
    o.copy_from_slice(&q.to_array());
}

#[inline]
fn vec3(s: &[f64]) -> Vector3 {
    Vector3::new(s[0], s[1], s[2])
}

#[inline]
fn put_vec3(v: Vector3, o: &mut [f64]) {
    o.copy_from_slice(&[v.x, v.y, v.z]);
}

/// The product `a ⊗ b`, renormalised (as SciPy does after every composition), so that long
/// chains of products do not drift off the unit sphere. The product of two unit quaternions
/// has norm 1 + δ with δ of a few ulp: one Newton step for 1/√(1 + δ) (error ~δ²) is exact
/// to rounding there, and a tenth of the cost of posekit's general normalisation.
#[inline]
pub(crate) fn compose(a: Quat, b: Quat) -> Quat {
    let p = hamilton(a, b);
    if p.x() == 0.0 && p.y() == 0.0 && p.z() == 0.0 {
        // exactly a multiple of ±1 (a rotation composed with its inverse): exactly ±1
        return Quat::from_xyzw_unchecked(0.0, 0.0, 0.0, p.w().signum());
    }
    let n2 = p.dot(p);
    let s = if (n2 - 1.0).abs() < 1e-8 {
        1.5 - 0.5 * n2
    } else {
        1.0 / n2.sqrt()
    };
    Quat::from_xyzw_unchecked(p.x() * s, p.y() * s, p.z() * s, p.w() * s)
}

/// The Hamilton product (seed eq. 4.4) with its terms summed in the pairs that cancel
/// exactly for `q⁻¹ ⊗ q` and `q ⊗ q⁻¹` (`w·x − x·w`, `y·z − z·y`): so the vector part of a
/// rotation composed with its inverse is exactly 0 (a left-to-right sum rounds `w·y + x·z`
/// first and leaves ~1e-17). No fused multiply-add, which would round only one product.
#[inline]
pub(crate) fn hamilton(a: Quat, b: Quat) -> Quat {
    let ([ax, ay, az, aw], [bx, by, bz, bw]) = (a.to_array(), b.to_array());
    Quat::from_xyzw_unchecked(
        (aw * bx + ax * bw) + (ay * bz - az * by),
        (aw * by + ay * bw) + (az * bx - ax * bz),
        (aw * bz + az * bw) + (ax * by - ay * bx),
        (aw * bw - ax * bx) - (ay * by + az * bz),
    )
}

const DEG: f64 = PI / 180.0;

/// An Euler sequence with SciPy's checks and messages; sequences of one or two axes are
/// padded to three (`"x"` → `"xyx"` with the other angles zero, `"xy"` → `"xyx"` with the
/// last zero), so that every one goes through posekit's exact conversion.
fn parse_seq(seq: &str, from: bool) -> PyResult<(EulerSeq, usize)> {
    let n = seq.chars().count();
    if from && !(1..=3).contains(&n) {
        return Err(PyValueError::new_err(format!(
            "Expected axis specification to be a non-empty string of upto 3 characters, got {seq}"
        )));
    }
    if !from && n != 3 {
        return Err(PyValueError::new_err(format!(
            "Expected 3 axes, got {seq}."
        )));
    }
    let intrinsic = seq.chars().all(|c| "XYZ".contains(c));
    let extrinsic = seq.chars().all(|c| "xyz".contains(c));
    if !(intrinsic || extrinsic) {
        return Err(PyValueError::new_err(format!(
            "Expected axes from `seq` to be from ['x', 'y', 'z'] or ['X', 'Y', 'Z'], got {seq}"
        )));
    }
    let b = seq.as_bytes();
    if b.windows(2).any(|w| w[0] == w[1]) {
        return Err(PyValueError::new_err(format!(
            "Expected consecutive axes to be different, got {seq}"
        )));
    }
    let base = if intrinsic { b'X' } else { b'x' };
    let full: [u8; 3] = match n {
        1 => [b[0], base + (b[0] - base + 1) % 3, b[0]],
        2 => [b[0], b[1], b[0]],
        _ => [b[0], b[1], b[2]],
    };
    let s = std::str::from_utf8(&full).unwrap_or("xyz");
    Ok((EulerSeq::new(s).map_err(plain_error)?, n))
}

/// SciPy's warning where `align_vectors` has no unique optimum.
const NOT_UNIQUE: &std::ffi::CStr =
    c"Optimal rotation is not uniquely or poorly defined for the given sets of vectors.";

/// `q` or `-q`: the sign SciPy's `from_matrix` gives (Shepperd's method: the component
/// of largest magnitude, first of x, y, z, w on ties, is positive), which is the sign of
/// SciPy's `align_vectors` (it builds the quaternion from the SVD's matrix).
fn scipy_matrix_sign(q: Quat) -> Quat {
    let c = q.to_array();
    let mut k = 0;
    // the decisions m00, m11, m22, tr are 2w²+2q_i²−1 and 4w²−1: compare q_i² and w²
    for i in 1..4 {
        if c[i].abs() > c[k].abs() {
            k = i;
        }
    }
    if c[k] < 0.0 {
        -q
    } else {
        q
    }
}

/// One optimal rotation where `align::align_vectors` finds none unique: the pair with an
/// infinite weight (or else of largest w‖a‖‖b‖) aligned exactly by the shortest rotation,
/// then the rotation about its direction that best fits the others, φ = atan2(Σ wᵢ (cᵢ ×
/// aᵢ)·â, Σ wᵢ (cᵢ·aᵢ − (cᵢ·â)(aᵢ·â))) (SciPy's construction for a fixed pair; atan2(0, 0) =
/// 0 where the others leave it free). rssd from the residuals, the infinite pair left out.
fn one_optimal_alignment(
    a: &[Vector3],
    b: &[Vector3],
    w: Option<&[f64]>,
) -> Result<align::VectorAlignment<f64>, Error> {
    let weight = |i: usize| w.map_or(1.0, |w| w[i]);
    let primary = (0..a.len())
        .max_by(|&i, &j| {
            let key = |k: usize| weight(k) * a[k].norm() * b[k].norm();
            key(i).total_cmp(&key(j))
        })
        .unwrap_or(0);
    let q_pri = align::align_vectors(&a[primary..=primary], &b[primary..=primary], None)?.rotation;
    let axis = a[primary].normalized()?;
    let (mut sin, mut cos) = (0.0, 0.0);
    for i in (0..a.len()).filter(|&i| i != primary) {
        let c = q_pri * b[i];
        sin += weight(i) * c.cross(a[i]).dot(axis);
        cos += weight(i) * (c.dot(a[i]) - c.dot(axis) * a[i].dot(axis));
    }
    let rotation = Quat::from_rotvec(axis * sin.atan2(cos))? * q_pri;
    let ssd: f64 = (0..a.len())
        .filter(|&i| weight(i).is_finite())
        .map(|i| {
            let r = a[i] - rotation * b[i];
            weight(i) * r.dot(r)
        })
        .sum();
    Ok(align::VectorAlignment {
        rotation,
        rssd: ssd.sqrt(),
        sensitivity: None,
    })
}

const GIMBAL_LOCK: &std::ffi::CStr = c"Gimbal lock detected. Setting third angle to zero since it is not possible to uniquely determine all angles.";

/// SciPy's warning at gimbal lock (only when posekit's flag says so).
pub(crate) fn warn_gimbal_lock(py: Python<'_>) -> PyResult<()> {
    PyErr::warn(py, &py.get_type::<PyUserWarning>(), GIMBAL_LOCK, 1)
}

// ---------------------------------------------------------------------------------------
// Construction and access from Rust
// ---------------------------------------------------------------------------------------

impl Rotation {
    /// Wraps a `(..., 4)` array that this crate owns.
    pub(crate) fn wrap(a: Bound<'_, PyArrayDyn<f64>>) -> Self {
        Self {
            quat: Storage::own(a, 1),
        }
    }

    /// The quaternions (a snapshot: see `storage`).
    pub(crate) fn quats(&self, py: Python<'_>) -> Snapshot {
        self.quat.snapshot(py)
    }

    /// The batch shape (`[]` for a single rotation).
    pub(crate) fn batch(&self, py: Python<'_>) -> Vec<usize> {
        self.quats(py).batch().to_vec()
    }

    /// True for a single rotation.
    pub(crate) fn is_single(&self, py: Python<'_>) -> bool {
        self.quats(py).is_single()
    }

    /// The quaternions as posekit values.
    pub(crate) fn to_quats(&self, py: Python<'_>) -> Vec<Quat> {
        self.quats(py).chunks_exact(4).map(quat).collect()
    }

    /// `from_davenport` with per-rotation axes `(..., k, 3)`, broadcast against the angles
    /// `(..., k)` (SciPy 1.17).
    fn from_davenport_batch(
        py: Python<'_>,
        axes: &Input<'_>,
        extrinsic: bool,
        angles: &Input<'_>,
        degrees: bool,
    ) -> PyResult<Self> {
        let (axes_batch, k, sets) = davenport::parse_axes_batch(axes)?;
        let mut ashape = shape_of(angles);
        if ashape.is_empty() {
            ashape.push(1);
        }
        let mismatch = || {
            PyValueError::new_err(format!(
                "Expected `angles` to match number of axes, got {} angles and {} axes.",
                fmt_shape(&shape_of(angles)),
                fmt_shape(&shape_of(axes))
            ))
        };
        if ashape[ashape.len() - 1] != k {
            return Err(mismatch());
        }
        let angle_batch = &ashape[..ashape.len() - 1];
        let batch = broadcast_shapes(&axes_batch, angle_batch).ok_or_else(mismatch)?;
        let count: usize = batch.iter().product();
        let mut out = new_array(py, &with_tail(&batch, &[4]));
        let unit = if degrees { DEG } else { 1.0 };
        try_map_broadcast(
            py,
            (&sets, &axes_batch, 3 * k),
            (data(angles), angle_batch, k),
            data_mut(&mut out),
            &batch,
            4,
            |set, x, o| {
                let axes: Vec<Vector3> = set
                    .chunks_exact(3)
                    .map(|v| Vector3::new(v[0], v[1], v[2]))
                    .collect();
                put_quat(davenport::to_quat(&axes, extrinsic, x, unit)?, o);
                Ok(())
            },
        )
        .map_err(|(i, e)| value_error(e, i, count))?;
        Ok(Self::wrap(out))
    }

    /// A rotation of batch shape `batch` with every quaternion computed by `f(input item,
    /// output quaternion)` from `input` (items of width `iw`).
    pub(crate) fn build<'a, F>(
        py: Python<'_>,
        batch: &[usize],
        input: impl Into<Source<'a>>,
        iw: usize,
        f: F,
    ) -> PyResult<Self>
    where
        F: Fn(&[f64], &mut [f64]) -> Result<(), Error> + Sync + Send,
    {
        let mut out = new_array(py, &with_tail(batch, &[4]));
        let count = batch.iter().product();
        map_items(py, input, iw, data_mut(&mut out), 4, f)
            .map_err(|(i, e)| value_error(e, i, count))?;
        Ok(Self::wrap(out))
    }

    /// A rotation from posekit quaternions.
    pub(crate) fn from_quats(py: Python<'_>, batch: &[usize], q: &[Quat]) -> Self {
        let mut out = new_array(py, &with_tail(batch, &[4]));
        for (o, q) in data_mut(&mut out).chunks_exact_mut(4).zip(q) {
            put_quat(*q, o);
        }
        Self::wrap(out)
    }

    /// An output array of batch shape (this rotation's) + `tail`, filled by `f(quaternion,
    /// output item)`; a single rotation gives just `tail`.
    fn map_out<'py, F>(&self, py: Python<'py>, tail: &[usize], f: F) -> Bound<'py, PyArrayDyn<f64>>
    where
        F: Fn(Quat, &mut [f64]) + Sync + Send,
    {
        let q = self.quats(py);
        let mut out = new_array(py, &with_tail(q.batch(), tail));
        let w = tail.iter().product();
        map_infallible(py, &q, 4, data_mut(&mut out), w, |x, o| f(quat(x), o));
        out
    }

    /// As [`Rotation::map_out`], with a batch kernel `f(quaternions, output items)` run on
    /// contiguous chunks.
    fn map_out_chunks<'py, F>(
        &self,
        py: Python<'py>,
        tail: &[usize],
        f: F,
    ) -> Bound<'py, PyArrayDyn<f64>>
    where
        F: Fn(&[f64], &mut [f64]) + Sync + Send,
    {
        let q = self.quats(py);
        let mut out = new_array(py, &with_tail(q.batch(), tail));
        let w = tail.iter().product();
        let r: Result<(), (usize, std::convert::Infallible)> =
            map_chunks(py, &q, 4, data_mut(&mut out), w, |x, o, _| {
                f(x, o);
                Ok(())
            });
        if let Err((_, never)) = r {
            match never {}
        }
        out
    }

    /// Reads a `(..., w)` input: the array, its batch shape, and whether it was one item.
    fn input<'py>(
        obj: &Bound<'py, PyAny>,
        w: usize,
        msg: impl Fn(&[usize]) -> String,
    ) -> PyResult<(Input<'py>, Vec<usize>)> {
        let a = f64_array(obj)?;
        let shape = shape_of(&a);
        if shape.last() != Some(&w) {
            return Err(PyValueError::new_err(msg(&shape)));
        }
        let batch = shape[..shape.len() - 1].to_vec();
        Ok((a, batch))
    }

    /// The chordal mean of each group of `groups` (see [`Rotation::mean`]).
    pub(crate) fn group_means(&self, py: Python<'_>, groups: &Groups) -> PyResult<Vec<Quat>> {
        let q = &self.quats(py);
        let sets: Vec<(Vec<Quat>, Option<Vec<f64>>)> = groups
            .members()
            .map(|g| {
                (
                    g.iter().map(|&i| quat(&q[4 * i..4 * i + 4])).collect(),
                    groups
                        .weights
                        .as_ref()
                        .map(|w| g.iter().map(|&i| w[i]).collect()),
                )
            })
            .collect();
        let means: Result<Vec<Quat>, Error> = py.detach(|| {
            sets.iter()
                .map(|(q, w)| stats::chordal_mean(q, w.as_deref()))
                .collect()
        });
        means.map_err(|e| match e {
            Error::ZeroNorm => PyValueError::new_err(
                "All `weights` are zero: the mean of no rotations is undefined.",
            ),
            Error::NoUniqueNearestRotation => PyValueError::new_err(
                "The mean is not unique (for example two rotations 180° apart, or rotations \
                 spread evenly by half turns): every rotation of a subspace is a mean.",
            ),
            e => plain_error(e),
        })
    }

    fn identity_quats(py: Python<'_>, batch: &[usize]) -> Self {
        Self::build(py, batch, &[][..], 0, |_, o| {
            put_quat(Quat::IDENTITY, o);
            Ok(())
        })
        .unwrap_or_else(|_| unreachable!("identity cannot fail"))
    }
}

// ---------------------------------------------------------------------------------------
// The Python class
// ---------------------------------------------------------------------------------------

impl Stored for Rotation {
    const CLASS: &'static str = "Rotation";
    const WIDTH: usize = 4;
    const NOUN: &'static str = "rotation";
    const NO_LEN: &'static str = "Single rotation has no len().";
    fn storage(&self) -> &Storage {
        &self.quat
    }
    fn from_storage(a: Bound<'_, PyArrayDyn<f64>>) -> Self {
        Self::wrap(a)
    }
}

batch_class_methods! {
impl Rotation {
    /// `Rotation(quat, normalize=True, copy=True, scalar_first=False)`: as SciPy, mostly for
    /// internal use; prefer `from_quat`.
    #[new]
    #[pyo3(signature = (quat, normalize = true, copy = true, scalar_first = false))]
    fn py_new(
        py: Python<'_>,
        quat: &Bound<'_, PyAny>,
        normalize: bool,
        copy: bool,
        scalar_first: bool,
    ) -> PyResult<Self> {
        if !normalize && !copy && !scalar_first {
            // SciPy shares the caller's array: later writes to it change the rotation
            if let Some(user) = shareable(quat).filter(|a| a.shape().last() == Some(&4)) {
                return Ok(Self {
                    quat: Storage::shared(user.clone(), 1),
                });
            }
        }
        let (a, batch) = Self::input(quat, 4, |s| {
            format!(
                "Expected `quat` to have shape (..., 4), got {}.",
                fmt_shape(s)
            )
        })?;
        let read = move |x: &[f64]| {
            if scalar_first {
                [x[1], x[2], x[3], x[0]]
            } else {
                [x[0], x[1], x[2], x[3]]
            }
        };
        Self::build(py, &batch, &a, 4, move |x, o| {
            let q = read(x);
            if normalize {
                put_quat(Quat::from_array(q)?, o);
            } else {
                o.copy_from_slice(&q);
            }
            Ok(())
        })
    }

    /// Initialize from quaternions `(..., 4)` (normalised; scalar last unless
    /// `scalar_first`).
    #[staticmethod]
    #[pyo3(signature = (quat, *, scalar_first = false))]
    fn from_quat(py: Python<'_>, quat: &Bound<'_, PyAny>, scalar_first: bool) -> PyResult<Self> {
        Self::py_new(py, quat, true, true, scalar_first)
    }

    /// Initialize from rotation matrices `(..., 3, 3)`. Matrices that are not orthogonal
    /// are replaced by their exact nearest rotation (Frobenius norm); `assume_valid` skips
    /// the checks for matrices known to be rotations.
    #[staticmethod]
    #[pyo3(signature = (matrix, *, assume_valid = false))]
    fn from_matrix(
        py: Python<'_>,
        matrix: &Bound<'_, PyAny>,
        assume_valid: bool,
    ) -> PyResult<Self> {
        let a = f64_array(matrix)?;
        let shape = shape_of(&a);
        let n = shape.len();
        if n < 2 || shape[n - 2..] != [3, 3] {
            return Err(PyValueError::new_err(format!(
                "Expected `matrix` to have shape (3, 3) or (N, 3, 3), got {}",
                fmt_shape(&shape)
            )));
        }
        let batch = &shape[..n - 2];
        let mut out = new_array(py, &with_tail(batch, &[4]));
        let count = batch.iter().product();
        let kernel = Kernel::detect();
        map_chunks(py, &a, 9, data_mut(&mut out), 4, |x, o, base| {
            batch::matrix_to_quat(kernel, !assume_valid, f64::INFINITY, x, o)
                .map_err(|(i, e)| (base + i, e))
        })
        .map_err(|(i, e)| value_error(e, i, count))?;
        Ok(Self::wrap(out))
    }

    /// Initialize from rotation vectors `(..., 3)` (radians, or degrees if `degrees`).
    #[staticmethod]
    #[pyo3(signature = (rotvec, degrees = false))]
    fn from_rotvec(py: Python<'_>, rotvec: &Bound<'_, PyAny>, degrees: bool) -> PyResult<Self> {
        let (a, batch) = Self::input(rotvec, 3, |s| {
            format!(
                "Expected `rot_vec` to have shape (3,) or (N, 3), got {}",
                fmt_shape(s)
            )
        })?;
        let unit = if degrees { DEG } else { 1.0 };
        Self::build(py, &batch, &a, 3, move |x, o| {
            put_quat(Quat::from_rotvec(vec3(x) * unit)?, o);
            Ok(())
        })
    }

    /// Initialize from modified Rodrigues parameters `(..., 3)`.
    #[staticmethod]
    fn from_mrp(py: Python<'_>, mrp: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (a, batch) = Self::input(mrp, 3, |s| {
            format!(
                "Expected `mrp` to have shape (3,) or (N, 3), got {}",
                fmt_shape(s)
            )
        })?;
        Self::build(py, &batch, &a, 3, |x, o| {
            put_quat(Quat::from_mrp(vec3(x))?, o);
            Ok(())
        })
    }

    /// Initialize from Euler angles: `seq` of 1 to 3 axes, lower case extrinsic, upper case
    /// intrinsic; `angles` of shape `(..., len(seq))` (a scalar for one axis).
    #[staticmethod]
    #[pyo3(signature = (seq, angles, degrees = false))]
    fn from_euler(
        py: Python<'_>,
        seq: &str,
        angles: &Bound<'_, PyAny>,
        degrees: bool,
    ) -> PyResult<Self> {
        let (s, k) = parse_seq(seq, true)?;
        let a = f64_array(angles)?;
        let mut shape = shape_of(&a);
        if shape.is_empty() {
            shape.push(1);
        }
        if shape.last() != Some(&k) {
            return Err(PyValueError::new_err(format!(
                "Expected last dimension of `angles` to match number of sequence axes \
                 specified, got {}.",
                shape[shape.len() - 1]
            )));
        }
        let unit = if degrees { DEG } else { 1.0 };
        let batch = &shape[..shape.len() - 1];
        if k == 3 {
            let mut out = new_array(py, &with_tail(batch, &[4]));
            let count = batch.iter().product();
            let kernel = Kernel::detect();
            map_chunks(py, &a, 3, data_mut(&mut out), 4, |x, o, base| {
                batch::euler_to_quat(kernel, s, unit, x, o).map_err(|(i, e)| (base + i, e))
            })
            .map_err(|(i, e)| value_error(e, i, count))?;
            return Ok(Self::wrap(out));
        }
        Self::build(py, batch, &a, k, move |x, o| {
            let mut e = [0.0; 3];
            for (e, x) in e.iter_mut().zip(x) {
                *e = x * unit;
            }
            put_quat(Quat::from_euler(s, e)?, o);
            Ok(())
        })
    }

    /// Initialize from Davenport angles about `axes` (1 to 3 unit vectors, consecutive
    /// ones orthogonal); `order` is `"e"`/`"extrinsic"` or `"i"`/`"intrinsic"`.
    #[staticmethod]
    #[pyo3(signature = (axes, order, angles, degrees = false))]
    fn from_davenport(
        py: Python<'_>,
        axes: &Bound<'_, PyAny>,
        order: &str,
        angles: &Bound<'_, PyAny>,
        degrees: bool,
    ) -> PyResult<Self> {
        let extrinsic = davenport::parse_order(order)?;
        let axes = f64_array(axes)?;
        if axes.ndim() > 2 {
            return Self::from_davenport_batch(py, &axes, extrinsic, &f64_array(angles)?, degrees);
        }
        let axes = davenport::parse_axes(&axes, false)?;
        let a = f64_array(angles)?;
        let mut shape = shape_of(&a);
        if shape.is_empty() {
            shape.push(1);
        }
        let k = axes.len();
        if shape[shape.len() - 1] != k {
            return Err(PyValueError::new_err(format!(
                "Expected `angles` to match number of axes, got {} angles and {k} axes.",
                shape[shape.len() - 1]
            )));
        }
        let unit = if degrees { DEG } else { 1.0 };
        Self::build(py, &shape[..shape.len() - 1], &a, k, move |x, o| {
            put_quat(davenport::to_quat(&axes, extrinsic, x, unit)?, o);
            Ok(())
        })
    }

    /// The quaternions `(..., 4)`, scalar last (first if `scalar_first`); with
    /// `canonical`, the one of each pair ±q with w ≥ 0.
    #[pyo3(signature = (canonical = false, *, scalar_first = false))]
    fn as_quat<'py>(
        &self,
        py: Python<'py>,
        canonical: bool,
        scalar_first: bool,
    ) -> Bound<'py, PyArrayDyn<f64>> {
        if !canonical && !scalar_first {
            // The stored bytes as they are: one copy, as numpy's.
            return copy_items(py, &self.quats(py));
        }
        self.map_out(py, &[4], move |q, o| {
            let q = if canonical { q.canonical() } else { q };
            if scalar_first {
                o.copy_from_slice(&q.to_wxyz());
            } else {
                put_quat(q, o);
            }
        })
    }

    /// The rotation matrices `(..., 3, 3)`.
    fn as_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.map_out(py, &[3, 3], |q, o| {
            let m = Rot3::from_quat(q).to_rows();
            for (o, r) in o.chunks_exact_mut(3).zip(m) {
                o.copy_from_slice(&r);
            }
        })
    }

    /// The rotation vectors `(..., 3)`, angle in [0, π] (degrees if `degrees`).
    #[pyo3(signature = (degrees = false))]
    fn as_rotvec<'py>(&self, py: Python<'py>, degrees: bool) -> Bound<'py, PyArrayDyn<f64>> {
        let unit = if degrees { 1.0 / DEG } else { 1.0 };
        let kernel = Kernel::detect();
        self.map_out_chunks(py, &[3], |x, o| batch::quat_to_rotvec(kernel, unit, x, o))
    }

    /// The modified Rodrigues parameters `(..., 3)`, of norm ≤ 1.
    fn as_mrp<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.map_out(py, &[3], |q, o| put_vec3(q.to_mrp(), o))
    }

    /// Euler angles `(..., 3)` in sequence `seq`: first and third in (−π, π], second in
    /// [−π/2, π/2] (Tait–Bryan) or [0, π] (proper). At gimbal lock (to the last bit) the
    /// third angle is 0 and a `UserWarning` is issued unless `suppress_warnings`.
    #[pyo3(signature = (seq, degrees = false, *, suppress_warnings = false))]
    fn as_euler<'py>(
        &self,
        py: Python<'py>,
        seq: &str,
        degrees: bool,
        suppress_warnings: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (s, _) = parse_seq(seq, false)?;
        let unit = if degrees { 1.0 / DEG } else { 1.0 };
        let locked = AtomicBool::new(false);
        let kernel = Kernel::detect();
        let out = self.map_out_chunks(py, &[3], |x, o| {
            if batch::quat_to_euler(kernel, s, unit, x, o) {
                locked.store(true, Ordering::Relaxed);
            }
        });
        if locked.load(Ordering::Relaxed) && !suppress_warnings {
            warn_gimbal_lock(py)?;
        }
        Ok(out)
    }

    /// Davenport angles `(..., 3)` about three `axes` (consecutive ones orthogonal).
    #[pyo3(signature = (axes, order, degrees = false, *, suppress_warnings = false))]
    fn as_davenport<'py>(
        &self,
        py: Python<'py>,
        axes: &Bound<'py, PyAny>,
        order: &str,
        degrees: bool,
        suppress_warnings: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let extrinsic = davenport::parse_order(order)?;
        let axes = f64_array(axes)?;
        let unit = if degrees { 1.0 / DEG } else { 1.0 };
        let locked = AtomicBool::new(false);
        let angles = |set: &[Vector3], q: Quat, o: &mut [f64]| {
            let (a, lock) = davenport::from_quat(set, extrinsic, q);
            if lock {
                locked.store(true, Ordering::Relaxed);
            }
            for (o, a) in o.iter_mut().zip(a) {
                *o = a * unit;
            }
        };
        let out = if axes.ndim() > 2 {
            // per-rotation axes (..., 3, 3), broadcast against the rotations (SciPy 1.17)
            let (axes_batch, k, sets) = davenport::parse_axes_batch(&axes)?;
            if k != 3 {
                return Err(PyValueError::new_err(format!(
                    "Expected 3 axes, got {}.",
                    fmt_shape(axes.shape())
                )));
            }
            let q = self.quats(py);
            let rb = q.batch_or_one();
            let batch = broadcast_shapes(&axes_batch, &rb).ok_or_else(|| {
                PyValueError::new_err(format!(
                    "Cannot broadcast axes of batch shape {} to {} rotations.",
                    fmt_shape(&axes_batch),
                    fmt_shape(&rb)
                ))
            })?;
            let mut out = new_array(py, &with_tail(&batch, &[3]));
            map_broadcast(
                py,
                &sets,
                &axes_batch,
                9,
                &q,
                &rb,
                4,
                data_mut(&mut out),
                &batch,
                3,
                |set, x, o| {
                    let set: Vec<Vector3> = set.chunks_exact(3).map(vec3).collect();
                    angles(&set, quat(x), o);
                },
            );
            out
        } else {
            let set = davenport::parse_axes(&axes, true)?;
            self.map_out(py, &[3], |q, o| angles(&set, q, o))
        };
        if locked.load(Ordering::Relaxed) && !suppress_warnings {
            warn_gimbal_lock(py)?;
        }
        Ok(out)
    }

    /// One rotation object from several (stacked along the first axis; single rotations
    /// count as one).
    #[staticmethod]
    fn concatenate(py: Python<'_>, rotations: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(r) = rotations.cast::<Rotation>() {
            let r = r.get();
            return Ok(Self::wrap(gather(
                py,
                &r.quats(py),
                4,
                &r.batch(py),
                &(0..r.quats(py).len() / 4).collect::<Vec<_>>(),
            )));
        }
        let mut items = Vec::new();
        for x in rotations.try_iter()? {
            let x = x?;
            let r = x
                .cast::<Rotation>()
                .map_err(|_| type_error("input must contain Rotation objects only"))?;
            items.push(r.clone());
        }
        if items.is_empty() {
            // SciPy indexes the first element: IndexError
            return Err(pyo3::exceptions::PyIndexError::new_err(
                "need at least one Rotation to concatenate (list index out of range)",
            ));
        }
        let tail = |b: Vec<usize>| {
            if b.is_empty() {
                Vec::new()
            } else {
                b[1..].to_vec()
            }
        };
        let inner = tail(items[0].get().batch(py));
        let mut n = 0;
        let mut all = Vec::new();
        for r in &items {
            let r = r.get();
            let b = r.batch(py);
            if tail(b.clone()) != inner {
                return Err(PyValueError::new_err(format!(
                    "all the input array dimensions except for the concatenation axis must \
                     match exactly, got batch shapes {} and {}",
                    fmt_shape(&with_tail(&[1], &inner)),
                    fmt_shape(&b)
                )));
            }
            n += b.first().copied().unwrap_or(1);
            all.extend_from_slice(&r.quats(py));
        }
        let shape = with_tail(&[n], &inner);
        let mut out = new_array(py, &with_tail(&shape, &[4]));
        data_mut(&mut out).copy_from_slice(&all);
        Ok(Self::wrap(out))
    }

    /// Applies the rotations to vectors `(..., 3)` (broadcasting), or their inverses if
    /// `inverse`.
    #[pyo3(signature = (vectors, inverse = false))]
    fn apply<'py>(
        &self,
        py: Python<'py>,
        vectors: &Bound<'py, PyAny>,
        inverse: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (v, vb) = Self::input(vectors, 3, |s| {
            format!("Expected input of shape (..., 3), got {}.", fmt_shape(s))
        })?;
        let single_vector = vb.is_empty();
        let q = self.quats(py);
        let single = q.is_single();
        let rb = q.batch_or_one();
        let vb1 = if single_vector { vec![1] } else { vb.clone() };
        let Some(out_b) = broadcast_shapes(&rb, &vb1) else {
            let (r, w) = (fmt_shape(&rb), fmt_shape(&vb1));
            return Err(PyValueError::new_err(if rb.len() == 1 && vb1.len() == 1 {
                format!(
                    "Cannot broadcast {} rotations to {} vectors.",
                    rb[0], vb1[0]
                )
            } else {
                format!("Cannot broadcast {r} rotations to {w} vectors.")
            }));
        };
        let out_shape = if single && single_vector {
            Vec::new()
        } else {
            out_b.clone()
        };
        let mut out = new_array(py, &with_tail(&out_shape, &[3]));
        let matrix = move |x: &[f64]| {
            let m = Rot3::from_quat(quat(x));
            if inverse {
                m.inverse()
            } else {
                m
            }
        };
        let apply = |m: Rot3, p: &[f64], o: &mut [f64]| put_vec3(m.rotate(vec3(p)), o);
        let q = &q;
        if q.len() == 4 {
            // One rotation for all vectors: its matrix once.
            let m = matrix(q);
            // the vectors are read (and checked) chunk by chunk
            let count = v.shape().iter().product::<usize>() / 3;
            map_items(py, &v, 3, data_mut(&mut out), 3, |p, o| {
                if !p.iter().all(|x| x.is_finite()) {
                    return Err(Error::NonFinite { what: "vectors" });
                }
                apply(m, p, o);
                Ok(())
            })
            .map_err(|(i, e)| value_error(e, i, count))?;
        } else if rb == vb1 {
            // one rotation per vector: the vectors read (and checked) chunk by chunk
            let count = rb.iter().product::<usize>();
            map_chunks(py, &v, 3, data_mut(&mut out), 3, |x, o, base| {
                for (i, (p, o)) in x.chunks_exact(3).zip(o.chunks_exact_mut(3)).enumerate() {
                    if !p.iter().all(|c| c.is_finite()) {
                        return Err((base + i, Error::NonFinite { what: "vectors" }));
                    }
                    let k = 4 * (base + i);
                    apply(matrix(&q[k..k + 4]), p, o);
                }
                Ok(())
            })
            .map_err(|(i, e)| value_error(e, i, count))?;
        } else {
            check_finite(data(&v), 3, "vectors")?;
            map_broadcast(
                py,
                q,
                &rb,
                4,
                data(&v),
                &vb1,
                3,
                data_mut(&mut out),
                &out_b,
                3,
                |x, p, o| apply(matrix(x), p, o),
            );
        }
        Ok(out)
    }

    /// Composition `self * other` (apply `other`, then `self`), broadcasting batch shapes.
    fn __mul__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let Ok(other) = other.cast::<Rotation>() else {
            return Ok(py.NotImplemented());
        };
        let (sa, sb) = (self.quats(py), other.get().quats(py));
        let (a, b) = (sa.batch(), sb.batch());
        let Some(out_b) = broadcast_shapes(a, b) else {
            return Err(PyValueError::new_err(format!(
                "Cannot broadcast {} rotations in first to {} rotations in second object.",
                fmt_shape(&sa.batch_or_one()),
                fmt_shape(&sb.batch_or_one())
            )));
        };
        let mut out = new_array(py, &with_tail(&out_b, &[4]));
        map_broadcast(
            py,
            &sa,
            a,
            4,
            &sb,
            b,
            4,
            data_mut(&mut out),
            &out_b,
            4,
            |p, q, o| put_quat(compose(quat(p), quat(q)), o),
        );
        Ok(Self::wrap(out).into_pyobject(py)?.into_any().unbind())
    }

    /// `self ** n`: the rotation by n times the angle about the same axis (`n = -1` is the
    /// inverse, `0` the identity).
    fn __pow__(
        &self,
        py: Python<'_>,
        n: &Bound<'_, PyAny>,
        modulus: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        if !modulus.is_none() {
            return Err(PyNotImplementedError::new_err("modulus not supported"));
        }
        let na = f64_array(n)?;
        let nv = data(&na);
        if nv.len() != 1 || na.ndim() > 1 {
            return Err(PyValueError::new_err("Array exponent must be a scalar"));
        }
        let n = nv[0];
        if !n.is_finite() {
            return Err(PyValueError::new_err(format!(
                "Expected a finite exponent, got {n}."
            )));
        }
        Self::build(py, &self.batch(py), &self.quats(py), 4, move |x, o| {
            let q = quat(x);
            let p = if n == 0.0 {
                Quat::IDENTITY
            } else if n == -1.0 {
                q.inverse()
            } else if n == 1.0 {
                q
            } else {
                Quat::from_rotvec(q.to_rotvec() * n)?
            };
            put_quat(p, o);
            Ok(())
        })
    }

    /// The inverse rotations.
    fn inv(&self, py: Python<'_>) -> Self {
        Self::wrap(self.map_out(py, &[4], |q, o| put_quat(q.inverse(), o)))
    }

    /// The rotation angles in [0, π] (a numpy float64 for a single rotation).
    fn magnitude<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let q = self.quats(py);
        if q.is_single() {
            return f64_scalar(py, quat(&q).angle());
        }
        let kernel = Kernel::detect();
        Ok(self
            .map_out_chunks(py, &[], |x, o| batch::quat_angle(kernel, x, o))
            .into_any())
    }

    /// True where `other` is within `atol` (radians, degrees if `degrees`; 1e-8 rad by
    /// default) of `self`, broadcasting; as SciPy, a single/single comparison gives shape
    /// `(1,)`.
    #[pyo3(signature = (other, atol = None, degrees = false))]
    fn approx_equal<'py>(
        &self,
        py: Python<'py>,
        other: &Bound<'py, Rotation>,
        atol: Option<f64>,
        degrees: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let atol = match atol {
            None => {
                if degrees {
                    PyErr::warn(
                        py,
                        &py.get_type::<PyUserWarning>(),
                        c"atol must be set to use the degrees flag, defaulting to 1e-8 radians.",
                        1,
                    )?;
                }
                1e-8
            }
            Some(a) if degrees => a * DEG,
            Some(a) => a,
        };
        let other = other.get();
        let one = |r: &Rotation| {
            if r.is_single(py) {
                vec![1]
            } else {
                r.batch(py)
            }
        };
        let (a, b) = (one(self), one(other));
        let out_b = broadcast_shapes(&a, &b).ok_or_else(|| {
            PyValueError::new_err(format!(
                "Expected broadcastable shapes in both rotations, got {} rotations in first \
                 and {} rotations in second object.",
                fmt_shape(&a),
                fmt_shape(&b)
            ))
        })?;
        let mut out = new_array(py, &out_b);
        map_broadcast(
            py,
            &self.quats(py),
            &a,
            4,
            &other.quats(py),
            &b,
            4,
            data_mut(&mut out),
            &out_b,
            1,
            |p, q, o| {
                o[0] = if quat(p).angle_to(quat(q)) < atol {
                    1.0
                } else {
                    0.0
                };
            },
        );
        out.call_method1("astype", ("bool",))
    }

    /// The chordal L2 mean (`weights` ≥ 0, broadcastable to the batch shape), over `axis`
    /// (all by default). Raises `ValueError` where the mean is not unique (for example two
    /// rotations 180° apart, where SciPy returns the identity).
    #[pyo3(signature = (weights = None, axis = None))]
    fn mean(
        &self,
        py: Python<'_>,
        weights: Option<&Bound<'_, PyAny>>,
        axis: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let batch = if self.is_single(py) {
            vec![1]
        } else {
            self.batch(py)
        };
        if batch.first() == Some(&0) {
            return Err(PyValueError::new_err(
                "Mean of an empty rotation set is undefined.",
            ));
        }
        let groups = Groups::new(py, &batch, weights, axis, false)?;
        let means = self.group_means(py, &groups);
        Ok(Self::from_quats(py, &groups.out_batch, &means?))
    }

    /// Reduces each rotation p with the groups `left` and `right`: the l ⊗ p ⊗ r of
    /// smallest angle, with the indices of l and r if `return_indices`.
    #[pyo3(signature = (left = None, right = None, return_indices = false))]
    fn reduce<'py>(
        &self,
        py: Python<'py>,
        left: Option<&Bound<'py, Rotation>>,
        right: Option<&Bound<'py, Rotation>>,
        return_indices: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let side = |s: Option<&Bound<'py, Rotation>>| {
            s.map_or(vec![Quat::IDENTITY], |r| r.get().to_quats(py))
        };
        let (ls, rs) = (side(left), side(right));
        if ls.is_empty() || rs.is_empty() {
            return Err(PyValueError::new_err(
                "`left` and `right` must not be empty.",
            ));
        }
        let ps = self.to_quats(py);
        let best: Vec<(Quat, usize, usize)> = py.detach(|| {
            ps.iter()
                .map(|&p| {
                    let mut top = (f64::NEG_INFINITY, Quat::IDENTITY, 0, 0);
                    for (i, &l) in ls.iter().enumerate() {
                        let lp = l * p;
                        for (j, &r) in rs.iter().enumerate() {
                            let x = lp * r;
                            if x.w().abs() > top.0 {
                                top = (x.w().abs(), x, i, j);
                            }
                        }
                    }
                    (top.1, top.2, top.3)
                })
                .collect()
        });
        let q: Vec<Quat> = best.iter().map(|b| compose(b.0, Quat::IDENTITY)).collect();
        let rot = Self::from_quats(py, &self.batch(py), &q).into_pyobject(py)?;
        if !return_indices {
            return Ok(rot.into_any());
        }
        let idx =
            |used: bool, f: fn(&(Quat, usize, usize)) -> usize| -> PyResult<Bound<'py, PyAny>> {
                if used {
                    let v: Vec<i64> = best.iter().map(|b| f(b) as i64).collect();
                    Ok(PyArray1::from_vec(py, v).into_any())
                } else {
                    Ok(py.None().into_bound(py))
                }
            };
        let t = PyTuple::new(
            py,
            [
                rot.into_any(),
                idx(left.is_some(), |b| b.1)?,
                idx(right.is_some(), |b| b.2)?,
            ],
        )?;
        Ok(t.into_any())
    }

    /// A finite rotation group: `"I"`, `"O"`, `"T"`, `"Dn"`, `"Cn"` (n ≥ 1) about `axis`.
    #[classmethod]
    #[pyo3(signature = (*args, **kwargs))]
    fn create_group<'py>(
        cls: &Bound<'py, PyType>,
        args: &Bound<'py, PyTuple>,
        kwargs: Option<&Bound<'py, pyo3::types::PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        // SciPy's signature and checks, in Python: `_groups.create_group(cls, group, axis="Z")`
        let py = cls.py();
        let mut all = vec![cls.clone().into_any()];
        all.extend(args.iter());
        py.import("posekit._groups")?
            .getattr("create_group")?
            .call(PyTuple::new(py, all)?, kwargs)
    }

    /// The identity: a single one, `num` of them, or a batch of `shape`.
    #[staticmethod]
    #[pyo3(signature = (num = None, *, shape = None))]
    fn identity(
        py: Python<'_>,
        num: Option<isize>,
        shape: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let batch = num_or_shape(num, shape, "or")?.unwrap_or_default();
        Ok(Self::identity_quats(py, &batch))
    }

    /// Uniformly distributed random rotations: normalised standard normal 4-vectors from
    /// numpy, exactly as SciPy draws them: `rng` (keyword) through
    /// `numpy.random.default_rng`; a second positional argument or `random_state` is
    /// SciPy's legacy `RandomState` seed (or instance); neither draws from numpy's global
    /// `RandomState` (`np.random.seed`), as SciPy does.
    #[staticmethod]
    #[pyo3(signature = (num = None, *legacy, rng = None, shape = None, random_state = None))]
    fn random(
        py: Python<'_>,
        num: Option<isize>,
        legacy: &Bound<'_, PyTuple>,
        rng: Option<&Bound<'_, PyAny>>,
        shape: Option<&Bound<'_, PyAny>>,
        random_state: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        if legacy.len() > 1 {
            return Err(PyTypeError::new_err(format!(
                "random() takes from 0 to 2 positional arguments but {} were given",
                legacy.len() + 1
            )));
        }
        let given = usize::from(legacy.len() == 1)
            + usize::from(rng.is_some())
            + usize::from(random_state.is_some());
        if given > 1 {
            return Err(PyTypeError::new_err(
                "random() got multiple values for argument now known as `rng`. Specify one \
                 of `rng` or `random_state`.",
            ));
        }
        let batch = num_or_shape(num, shape, "or")?;
        let np_random = py.import("numpy.random")?;
        let legacy_seed = if legacy.len() == 1 {
            Some(legacy.get_item(0)?)
        } else {
            random_state.cloned()
        };
        let generator = match (legacy_seed, rng) {
            (Some(seed), _) if seed.is_none() => np_random.getattr("mtrand")?.getattr("_rand")?,
            (Some(seed), _) if seed.hasattr("normal")? => seed,
            (Some(seed), _) => np_random.getattr("RandomState")?.call1((seed,))?,
            (None, Some(rng)) => np_random.getattr("default_rng")?.call1((rng,))?,
            (None, None) => np_random.getattr("mtrand")?.getattr("_rand")?,
        };
        let size = with_tail(batch.as_deref().unwrap_or(&[]), &[4]);
        let sample = generator.call_method1("normal", (0.0, 1.0, PyTuple::new(py, &size)?))?;
        let sample = f64_array(&sample)?;
        Self::build(
            py,
            batch.as_deref().unwrap_or(&[]),
            data(&sample),
            4,
            |x, o| {
                put_quat(Quat::from_array([x[0], x[1], x[2], x[3]])?, o);
                Ok(())
            },
        )
    }

    /// The rotation that best takes the vectors `b` onto `a` (Wahba's problem), the root sum
    /// of squared distances and, if `return_sensitivity`, the sensitivity matrix. Where the
    /// optimum is not unique (all vectors parallel, ...) SciPy's `UserWarning` and one
    /// optimal rotation; `strict=True` raises `ValueError` there instead.
    #[staticmethod]
    #[pyo3(signature = (a, b, weights = None, return_sensitivity = false, *, strict = false))]
    fn align_vectors<'py>(
        py: Python<'py>,
        a: &Bound<'py, PyAny>,
        b: &Bound<'py, PyAny>,
        weights: Option<&Bound<'py, PyAny>>,
        return_sensitivity: bool,
        strict: bool,
    ) -> PyResult<Bound<'py, PyTuple>> {
        let (a, b) = (f64_array(a)?, f64_array(b)?);
        let (sa, sb) = (shape_of(&a), shape_of(&b));
        let two_d = |s: &[usize]| {
            if s.len() == 1 {
                vec![1, s[0]]
            } else {
                s.to_vec()
            }
        };
        let (ta, tb) = (two_d(&sa), two_d(&sb));
        if ta.last() != Some(&3) {
            return Err(PyValueError::new_err(format!(
                "Expected input `a` to have shape (3,) or (N, 3), got {}",
                fmt_shape(&sa)
            )));
        }
        if tb.last() != Some(&3) {
            return Err(PyValueError::new_err(format!(
                "Expected input `b` to have shape (3,) or (N, 3), got {}",
                fmt_shape(&sb)
            )));
        }
        if ta != tb {
            return Err(PyValueError::new_err(format!(
                "Expected inputs `a` and `b` to have same shapes, got {} and {} respectively.",
                fmt_shape(&sa),
                fmt_shape(&sb)
            )));
        }
        if ta.len() > 2 {
            return Err(PyValueError::new_err(format!(
                "Expected inputs `a` and `b` to have shape (3,) or (N, 3), got {} and {} \
                 respectively.",
                fmt_shape(&sa),
                fmt_shape(&sb)
            )));
        }
        let n = ta[0];
        let w: Option<Vec<f64>> = match weights {
            Some(w) if !w.is_none() => {
                let wa = f64_array(w)?;
                let ws = shape_of(&wa);
                if ws.len() != 1 {
                    return Err(PyValueError::new_err(format!(
                        "Expected `weights` to be 1 dimensional, got shape {}.",
                        fmt_shape(&ws)
                    )));
                }
                if n > 1 && ws[0] != n {
                    return Err(PyValueError::new_err(format!(
                        "Expected `weights` to have number of values equal to number of input \
                         vectors, got {} values and {n} vectors.",
                        ws[0]
                    )));
                }
                let wv = data(&wa).to_vec();
                if wv.iter().any(|&x| x < 0.0) {
                    return Err(PyValueError::new_err(
                        "`weights` may not contain negative values",
                    ));
                }
                (wv.len() == n).then_some(wv)
            }
            _ => None,
        };
        let infinite = w
            .as_ref()
            .map_or(0, |w| w.iter().filter(|x| x.is_infinite()).count());
        if infinite > 1 {
            return Err(PyValueError::new_err("Only one infinite weight is allowed"));
        }
        if (infinite == 1 || n == 1) && return_sensitivity {
            return Err(PyValueError::new_err(
                "Cannot return sensitivity matrix with an infinite weight or one vector pair",
            ));
        }
        let va: Vec<Vector3> = data(&a).chunks_exact(3).map(vec3).collect();
        let vb: Vec<Vector3> = data(&b).chunks_exact(3).map(vec3).collect();
        // SciPy's SVD branch (no single pair, no infinite weight) warns where the optimum
        // is not unique; its other branch quietly takes φ = atan2(0, 0) = 0
        let svd_branch = n > 1 && infinite == 0;
        let sol = match align::align_vectors(&va, &vb, w.as_deref()) {
            Err(Error::NoUniqueNearestRotation) if !strict => {
                if return_sensitivity {
                    return Err(PyValueError::new_err(
                        "The sensitivity matrix is undefined: the optimal rotation is not \
                         uniquely defined for the given sets of vectors.",
                    ));
                }
                if svd_branch {
                    PyErr::warn(py, &py.get_type::<PyUserWarning>(), NOT_UNIQUE, 1)?;
                }
                one_optimal_alignment(&va, &vb, w.as_deref()).map_err(plain_error)?
            }
            r => r.map_err(|e| match e {
                Error::ZeroNorm if n == 1 || infinite == 1 => {
                    PyValueError::new_err("Cannot align zero length primary vectors")
                }
                Error::NoUniqueNearestRotation => PyValueError::new_err(
                    "Optimal rotation is not uniquely defined for the given sets of vectors \
                     (strict=True; without it SciPy's behaviour: a UserWarning and one of \
                     the optimal rotations).",
                ),
                e => plain_error(e),
            })?,
        };
        let rotation = if svd_branch {
            scipy_matrix_sign(sol.rotation)
        } else {
            sol.rotation
        };
        let rot = Self::from_quats(py, &[], &[rotation])
            .into_pyobject(py)?
            .into_any();
        let rssd = f64_scalar(py, sol.rssd)?;
        if return_sensitivity {
            let s = sol.sensitivity.unwrap_or([[f64::NAN; 3]; 3]);
            let mut out = new_array(py, &[3, 3]);
            for (o, r) in data_mut(&mut out).chunks_exact_mut(3).zip(s) {
                o.copy_from_slice(&r);
            }
            PyTuple::new(py, [rot, rssd, out.into_any()])
        } else {
            PyTuple::new(py, [rot, rssd])
        }
    }

    /// Rebuilds a rotation from its `(..., 4)` storage (for pickling).
    #[staticmethod]
    fn _from_raw(py: Python<'_>, raw: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::py_new(py, raw, false, true, false)
    }

    /// The stored quaternions `(..., 4)` (a copy; SciPy's private attribute, read by
    /// client code).
    #[getter]
    fn _quat<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        copy_items(py, &self.quats(py))
    }
}
}
