//! `posekit.RigidTransform`: SciPy 1.17's `RigidTransform` on `posekit::Pose3`.
//!
//! Stored as `(..., 7)`: the unit quaternion `[x, y, z, w]` and the translation, not as
//! SciPy's 4×4 matrices; `as_matrix` computes the matrices.

use crate::batch_class::{batch_class_methods, copy_items, Stored};
use crate::convert::{
    broadcast_shapes, check_finite, data, data_mut, f64_array, fmt_shape, gather, map_broadcast,
    map_chunks, map_infallible, map_items, new_array, num_or_shape, shape_of, shareable,
    type_error, value_error, with_tail, Groups, Input, Source,
};
use crate::rotation::{compose, put_quat, quat, Rotation};
use crate::storage::{Snapshot, Storage};
use numpy::PyArrayDyn;
use posekit::{Error, Pose3, Quat, Rot3, Vector3};
use pyo3::exceptions::{PyNotImplementedError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyTuple;

/// Rigid transforms (rotation and translation) in 3D (SciPy 1.17's
/// `scipy.spatial.transform.RigidTransform`): `apply(p) = R p + t`.
#[pyclass(module = "posekit", name = "RigidTransform", frozen, sequence)]
pub struct RigidTransform {
    /// `(..., 7)`: quaternion (scalar last) and translation; `(7,)` for a single transform.
    raw: Storage,
    /// With `normalize=False`, SciPy keeps the matrices as given (the caller's own array with
    /// `copy=False`) and `as_matrix` returns them: `(..., 4, 4)`. The items are then read
    /// from them (afresh at every snapshot when they are the caller's).
    matrices: Option<Storage>,
}

/// The item of a 4×4 matrix (row-major) read without projecting its block (SciPy's
/// `normalize=False`: the caller says it is a rotation).
fn item_of_matrix(x: &[f64], o: &mut [f64]) {
    let rows = [[x[0], x[1], x[2]], [x[4], x[5], x[6]], [x[8], x[9], x[10]]];
    let q = Rot3::from_rows_unchecked(rows).to_quat();
    put_pose(Pose3::from_parts(q, Vector3::new(x[3], x[7], x[11])), o);
}

/// The pose of a dual quaternion `[real, dual]` (each scalar last) with SciPy's
/// normalisation (see `RigidTransform.from_dual_quat`): t = 2 vec(d ⊗ r*).
fn pose_of_dual_quat(r: [f64; 4], d: [f64; 4]) -> Result<Pose3, Error> {
    let naive = r.iter().map(|v| v * v).sum::<f64>();
    let (real, d) = if naive == 0.0 {
        (Quat::IDENTITY, d)
    } else {
        let real = Quat::from_array(r)?;
        // 1/‖r‖ without overflow: ‖r‖ = r·r̂ with r̂ the exactly normalised r
        let norm = r
            .iter()
            .zip(real.to_array())
            .map(|(a, b)| a * b)
            .sum::<f64>();
        (real, d.map(|v| v / norm))
    };
    let q = real.to_array();
    let along = q.iter().zip(&d).map(|(a, b)| a * b).sum::<f64>();
    let d = Quat::from_xyzw_unchecked(
        d[0] - along * q[0],
        d[1] - along * q[1],
        d[2] - along * q[2],
        d[3] - along * q[3],
    );
    let t = (d * real.inverse()).to_array();
    let t = Vector3::new(2.0 * t[0], 2.0 * t[1], 2.0 * t[2]);
    if !(t.x.is_finite() && t.y.is_finite() && t.z.is_finite()) {
        return Err(Error::NonFinite {
            what: "translation (the dual part overflows)",
        });
    }
    Ok(Pose3::from_parts(real, t))
}

/// `p` if it is finite, else the error for a result that overflows (exponential coordinates
/// or powers too large: Exp's translation grows as |ρ|, its rotation is exact).
pub(crate) fn finite_pose(p: Pose3) -> Result<Pose3, Error> {
    let t = p.translation();
    if p.rotation()
        .to_array()
        .iter()
        .chain(&[t.x, t.y, t.z])
        .all(|v| v.is_finite())
    {
        Ok(p)
    } else {
        Err(Error::NonFinite {
            what: "result (the transform overflows: exponential coordinates too large)",
        })
    }
}

/// The 4×4 matrix (row-major) of an item.
fn matrix_of_item(x: &[f64], o: &mut [f64]) {
    for (o, r) in o.chunks_exact_mut(4).zip(pose(x).to_homogeneous()) {
        o.copy_from_slice(&r);
    }
}

/// The pose of a stored item `[qx, qy, qz, qw, tx, ty, tz]`.
#[inline]
pub(crate) fn pose(s: &[f64]) -> Pose3 {
    Pose3::from_parts(quat(s), Vector3::new(s[4], s[5], s[6]))
}

/// Writes a pose as a stored item `[qx, qy, qz, qw, tx, ty, tz]`.
#[inline]
pub(crate) fn put_pose(p: Pose3, o: &mut [f64]) {
    put_quat(p.rotation(), &mut o[..4]);
    let t = p.translation();
    o[4..].copy_from_slice(&[t.x, t.y, t.z]);
}

impl RigidTransform {
    /// Wraps a `(..., 7)` array that this crate owns.
    pub(crate) fn wrap(a: Bound<'_, PyArrayDyn<f64>>) -> Self {
        Self {
            raw: Storage::own(a, 1),
            matrices: None,
        }
    }

    /// The stored items (a snapshot: see `storage`).
    pub(crate) fn items(&self, py: Python<'_>) -> Snapshot {
        Stored::snapshot(self, py)
    }

    /// The batch shape (`[]` for a single transform).
    pub(crate) fn batch(&self, py: Python<'_>) -> Vec<usize> {
        self.items(py).batch().to_vec()
    }

    fn is_single(&self, py: Python<'_>) -> bool {
        self.items(py).is_single()
    }

    /// A transform of batch shape `batch` with every item computed by `f(input item,
    /// output item)` from `input` (items of width `iw`).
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
        let mut out = new_array(py, &with_tail(batch, &[7]));
        let count = batch.iter().product();
        map_items(py, input, iw, data_mut(&mut out), 7, f)
            .map_err(|(i, e)| value_error(e, i, count))?;
        Ok(Self::wrap(out))
    }

    fn map_out<'py, F>(&self, py: Python<'py>, tail: &[usize], f: F) -> Bound<'py, PyArrayDyn<f64>>
    where
        F: Fn(Pose3, &mut [f64]) + Sync + Send,
    {
        let mut out = new_array(py, &with_tail(&self.batch(py), tail));
        let w = tail.iter().product();
        map_infallible(py, &self.items(py), 7, data_mut(&mut out), w, |x, o| {
            f(pose(x), o)
        });
        out
    }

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
        Ok((a, shape[..shape.len() - 1].to_vec()))
    }

    fn rotation_arg<'a, 'py>(r: &'a Bound<'py, PyAny>) -> PyResult<&'a Bound<'py, Rotation>> {
        r.cast::<Rotation>().map_err(|_| {
            let t = r
                .get_type()
                .str()
                .map(|s| s.to_string())
                .unwrap_or_default();
            PyTypeError::new_err(format!(
                "Expected `rotation` to be a `Rotation` instance, got {t}."
            ))
        })
    }
}

impl Stored for RigidTransform {
    const CLASS: &'static str = "RigidTransform";
    const WIDTH: usize = 7;
    const NOUN: &'static str = "transform";
    const NO_LEN: &'static str = "Single transform has no len";
    fn storage(&self) -> &Storage {
        &self.raw
    }
    fn from_storage(a: Bound<'_, PyArrayDyn<f64>>) -> Self {
        Self::wrap(a)
    }
    fn snapshot(&self, py: Python<'_>) -> Snapshot {
        let Some(m) = self
            .matrices
            .as_ref()
            .filter(|m| m.shared_array(py).is_some())
        else {
            return self.raw.snapshot(py);
        };
        // the caller's matrices, as they are now
        let m = m.snapshot(py);
        let mut out = new_array(py, &with_tail(&m.shape()[..m.shape().len() - 2], &[7]));
        map_infallible(py, &m, 16, data_mut(&mut out), 7, item_of_matrix);
        Storage::own(out, 1).snapshot(py)
    }
    fn write(&self, py: Python<'_>, flat: &[usize], items: &[f64]) {
        self.raw.write(py, 7, flat, items);
        if let Some(m) = &self.matrices {
            let mut matrices = vec![0.0; items.len() / 7 * 16];
            for (o, x) in matrices.chunks_exact_mut(16).zip(items.chunks_exact(7)) {
                matrix_of_item(x, o);
            }
            m.write(py, 16, flat, &matrices);
        }
    }
}

batch_class_methods! {
impl RigidTransform {
    /// `RigidTransform(matrix, normalize=True, copy=True)` from 4×4 matrices `(..., 4, 4)`
    /// whose last row is exactly `[0, 0, 0, 1]`; the rotation block is replaced by its
    /// nearest rotation (with `normalize=False`, read as a rotation without projecting).
    #[new]
    #[pyo3(signature = (matrix, normalize = true, copy = true))]
    fn py_new(
        py: Python<'_>,
        matrix: &Bound<'_, PyAny>,
        normalize: bool,
        copy: bool,
    ) -> PyResult<Self> {
        let a = f64_array(matrix)?;
        let shape = shape_of(&a);
        let n = shape.len();
        if n < 2 || shape[n - 2..] != [4, 4] {
            return Err(PyValueError::new_err(format!(
                "Expected `matrix` to have shape (..., 4, 4), got {}.",
                fmt_shape(&shape)
            )));
        }
        let m = data(&a);
        if let Some(i) = m
            .chunks_exact(16)
            .position(|x| x[12..] != [0.0, 0.0, 0.0, 1.0])
        {
            let x = &m[16 * i + 12..16 * i + 16];
            return Err(PyValueError::new_err(format!(
                "Expected last row of transformation matrix {i} to be exactly [0, 0, 0, 1], \
                 got [{} {} {} {}].",
                x[0], x[1], x[2], x[3]
            )));
        }
        if let Some(i) = m.chunks_exact(16).position(|x| !x.iter().all(|v| v.is_finite())) {
            return Err(value_error(
                Error::NonFinite { what: "matrix" },
                i,
                m.len() / 16,
            ));
        }
        let batch = &shape[..n - 2];
        if !normalize {
            // SciPy keeps the matrices as given: the caller's own array with `copy=False`
            let mut items = new_array(py, &with_tail(batch, &[7]));
            map_infallible(py, m, 16, data_mut(&mut items), 7, item_of_matrix);
            let matrices = match shareable(matrix).filter(|_| !copy) {
                Some(user) => Storage::shared(user.clone(), 2),
                None => Storage::own(input_copy(py, &a), 2),
            };
            return Ok(Self {
                raw: Storage::own(items, 1),
                matrices: Some(matrices),
            });
        }
        Self::build(py, batch, m, 16, move |x, o| {
            let rows = [[x[0], x[1], x[2]], [x[4], x[5], x[6]], [x[8], x[9], x[10]]];
            let q = Quat::from_matrix_with_tolerance(rows, f64::INFINITY)?;
            put_pose(Pose3::from_parts(q, Vector3::new(x[3], x[7], x[11])), o);
            Ok(())
        })
    }

    /// From 4×4 homogeneous matrices `(..., 4, 4)`.
    #[staticmethod]
    fn from_matrix(py: Python<'_>, matrix: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::py_new(py, matrix, true, true)
    }

    /// A pure rotation.
    #[staticmethod]
    fn from_rotation(py: Python<'_>, rotation: &Bound<'_, PyAny>) -> PyResult<Self> {
        let r = Self::rotation_arg(rotation)?.get();
        Self::build(py, &r.batch(py), &r.quats(py), 4, |x, o| {
            put_pose(Pose3::from_rotation(quat(x)), o);
            Ok(())
        })
    }

    /// A pure translation `(..., 3)`.
    #[staticmethod]
    fn from_translation(py: Python<'_>, translation: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (a, batch) = Self::input(translation, 3, |s| {
            format!(
                "Expected `translation` to have shape (..., 3), got {}.",
                fmt_shape(s)
            )
        })?;
        Self::build(py, &batch, &a, 3, |x, o| {
            if !x.iter().all(|v| v.is_finite()) {
                return Err(Error::NonFinite {
                    what: "translation",
                });
            }
            put_pose(Pose3::from_translation(Vector3::new(x[0], x[1], x[2])), o);
            Ok(())
        })
    }

    /// Translation then rotation: `apply(p) = R p + t` (broadcasting the batch shapes).
    #[staticmethod]
    fn from_components(
        py: Python<'_>,
        translation: &Bound<'_, PyAny>,
        rotation: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let r = Self::rotation_arg(rotation)?.get();
        let (t, tb) = Self::input(translation, 3, |s| {
            format!(
                "Expected `translation` to have shape (..., 3), got {}.",
                fmt_shape(s)
            )
        })?;
        check_finite(data(&t), 3, "translation")?;
        let rb = r.batch(py);
        let Some(out_b) = broadcast_shapes(&tb, &rb) else {
            return Err(PyValueError::new_err(format!(
                "Cannot broadcast {} transforms in first to {} transforms in second object.",
                fmt_shape(&tb),
                fmt_shape(&rb)
            )));
        };
        let mut out = new_array(py, &with_tail(&out_b, &[7]));
        map_broadcast(
            py,
            data(&t),
            &tb,
            3,
            &r.quats(py),
            &rb,
            4,
            data_mut(&mut out),
            &out_b,
            7,
            |t, q, o| {
                put_pose(
                    Pose3::from_parts(quat(q), Vector3::new(t[0], t[1], t[2])),
                    o,
                );
            },
        );
        Ok(Self::wrap(out))
    }

    /// From exponential coordinates `(..., 6)`: SciPy's order, rotation vector first, then
    /// the translational part (posekit's `[ρ, φ]` is the reverse).
    #[staticmethod]
    fn from_exp_coords(py: Python<'_>, exp_coords: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (a, batch) = Self::input(exp_coords, 6, |s| {
            format!(
                "Expected `exp_coords` to have shape (..., 6), got {}.",
                fmt_shape(s)
            )
        })?;
        Self::build(py, &batch, &a, 6, |x, o| {
            if !x.iter().all(|v| v.is_finite()) {
                return Err(Error::NonFinite {
                    what: "exponential coordinates",
                });
            }
            let p: Pose3 = Pose3::exp([x[3], x[4], x[5], x[0], x[1], x[2]]);
            put_pose(finite_pose(p)?, o);
            Ok(())
        })
    }

    /// From dual quaternions `(..., 8)` `[real, dual]`, normalised as SciPy does: a real
    /// part of zero norm (as SciPy computes it, so also one below ~1e-154) is the identity,
    /// any other is scaled to unit norm with the dual part, whose component along the real
    /// part is then removed.
    #[staticmethod]
    #[pyo3(signature = (dual_quat, *, scalar_first = false))]
    fn from_dual_quat(
        py: Python<'_>,
        dual_quat: &Bound<'_, PyAny>,
        scalar_first: bool,
    ) -> PyResult<Self> {
        let (a, batch) = Self::input(dual_quat, 8, |s| {
            format!(
                "Expected `dual_quat` to have shape (..., 8), got {}.",
                fmt_shape(s)
            )
        })?;
        Self::build(py, &batch, &a, 8, move |x, o| {
            if !x.iter().all(|v| v.is_finite()) {
                return Err(Error::NonFinite { what: "dual quaternion" });
            }
            let (r, d) = if scalar_first {
                ([x[1], x[2], x[3], x[0]], [x[5], x[6], x[7], x[4]])
            } else {
                ([x[0], x[1], x[2], x[3]], [x[4], x[5], x[6], x[7]])
            };
            put_pose(pose_of_dual_quat(r, d)?, o);
            Ok(())
        })
    }

    /// The identity: a single one, `num` of them, or a batch of `shape`.
    #[staticmethod]
    #[pyo3(signature = (num = None, *, shape = None))]
    fn identity(
        py: Python<'_>,
        num: Option<isize>,
        shape: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let batch = num_or_shape(num, shape, "and")?.unwrap_or_default();
        Self::build(py, &batch, &[][..], 0, |_, o| {
            put_pose(Pose3::IDENTITY, o);
            Ok(())
        })
    }

    /// One transform object from several, stacked along the first axis.
    #[staticmethod]
    fn concatenate(py: Python<'_>, transforms: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(t) = transforms.cast::<RigidTransform>() {
            let t = t.get();
            let n = t.items(py).len() / 7;
            return Ok(Self::wrap(gather(
                py,
                &t.items(py),
                7,
                &t.batch(py),
                &(0..n).collect::<Vec<_>>(),
            )));
        }
        let mut all = Vec::new();
        let mut n = 0;
        let mut inner: Option<Vec<usize>> = None;
        for x in transforms.try_iter()? {
            let x = x?;
            let t = x
                .cast::<RigidTransform>()
                .map_err(|_| type_error("input must contain RigidTransform objects only"))?;
            let t = t.get();
            let b = t.batch(py);
            let tail = if b.is_empty() {
                vec![]
            } else {
                b[1..].to_vec()
            };
            if inner.get_or_insert_with(|| tail.clone()) != &tail {
                return Err(PyValueError::new_err(
                    "all the input array dimensions except for the concatenation axis must match exactly",
                ));
            }
            n += b.first().copied().unwrap_or(1);
            all.extend_from_slice(&t.items(py));
        }
        let Some(inner) = inner else {
            // as Rotation.concatenate and SciPy (which indexes the first element)
            return Err(pyo3::exceptions::PyIndexError::new_err(
                "need at least one RigidTransform to concatenate (list index out of range)",
            ));
        };
        let shape = with_tail(&[n], &inner);
        let mut out = new_array(py, &with_tail(&shape, &[7]));
        data_mut(&mut out).copy_from_slice(&all);
        Ok(Self::wrap(out))
    }

    /// The mean transform over `axis` (all by default): the chordal mean of the rotations
    /// and the (weighted) mean of the translations, as SciPy.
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
        let groups = Groups::new(py, &batch, weights, axis, true)?;
        if let Some(w) = &groups.weights {
            if groups.members().any(|g| g.iter().map(|&i| w[i]).sum::<f64>() == 0.0) {
                // SciPy: numpy.average's error
                return Err(pyo3::exceptions::PyZeroDivisionError::new_err(
                    "Weights sum to zero, can't be normalized",
                ));
            }
        }
        let rotations = self.rotation(py);
        let means = rotations.group_means(py, &groups)?;
        let items = &self.items(py);
        let mut out = new_array(py, &with_tail(&groups.out_batch, &[7]));
        for ((o, g), q) in data_mut(&mut out)
            .chunks_exact_mut(7)
            .zip(groups.members())
            .zip(means)
        {
            let (mut t, mut total) = (Vector3::ZERO, 0.0);
            for &i in g {
                let w = groups.weights.as_ref().map_or(1.0, |w| w[i]);
                t += Vector3::new(items[7 * i + 4], items[7 * i + 5], items[7 * i + 6]) * w;
                total += w;
            }
            put_pose(Pose3::from_parts(q, t / total), o);
        }
        Ok(Self::wrap(out))
    }

    /// The 4×4 homogeneous matrices `(..., 4, 4)`.
    fn as_matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        if let Some(m) = &self.matrices {
            return copy_items(py, &m.snapshot(py));
        }
        let s = self.items(py);
        let mut out = new_array(py, &with_tail(s.batch(), &[4, 4]));
        map_infallible(py, &s, 7, data_mut(&mut out), 16, matrix_of_item);
        out
    }

    /// `(translation, rotation)`.
    fn as_components<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        PyTuple::new(
            py,
            [
                self.translation(py).into_any(),
                self.rotation(py).into_pyobject(py)?.into_any(),
            ],
        )
    }

    /// Exponential coordinates `(..., 6)`: rotation vector, then translational part.
    fn as_exp_coords<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.map_out(py, &[6], |p, o| {
            let [r0, r1, r2, f0, f1, f2] = p.log();
            o.copy_from_slice(&[f0, f1, f2, r0, r1, r2]);
        })
    }

    /// Unit dual quaternions `(..., 8)` `[real, dual]`, each scalar last (first if
    /// `scalar_first`).
    #[pyo3(signature = (*, scalar_first = false))]
    fn as_dual_quat<'py>(
        &self,
        py: Python<'py>,
        scalar_first: bool,
    ) -> Bound<'py, PyArrayDyn<f64>> {
        self.map_out(py, &[8], move |p, o| {
            let d = p.to_dual_quat();
            if scalar_first {
                o.copy_from_slice(&[d[3], d[0], d[1], d[2], d[7], d[4], d[5], d[6]]);
            } else {
                o.copy_from_slice(&d);
            }
        })
    }

    /// Composition `self * other` (apply `other` first), broadcasting.
    fn __mul__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
        let Ok(other) = other.cast::<RigidTransform>() else {
            return Ok(py.NotImplemented());
        };
        let other = other.get();
        let (a, b) = (self.batch(py), other.batch(py));
        let Some(out_b) = broadcast_shapes(&a, &b) else {
            let one = |s: Vec<usize>| if s.is_empty() { vec![1] } else { s };
            return Err(PyValueError::new_err(format!(
                "Cannot broadcast {} transforms in first to {} transforms in second object.",
                fmt_shape(&one(a)),
                fmt_shape(&one(b))
            )));
        };
        let mut out = new_array(py, &with_tail(&out_b, &[7]));
        map_broadcast(
            py,
            &self.items(py),
            &a,
            7,
            &other.items(py),
            &b,
            7,
            data_mut(&mut out),
            &out_b,
            7,
            |x, y, o| {
                let (p, q) = (pose(x), pose(y));
                let c = p.compose(q);
                put_pose(
                    Pose3::from_parts(compose(p.rotation(), q.rotation()), c.translation()),
                    o,
                );
            },
        );
        Ok(Self::wrap(out).into_pyobject(py)?.into_any().unbind())
    }

    /// `self ** n`: `exp(n · log(self))` (n = −1 the inverse, 0 the identity).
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
        Self::build(py, &self.batch(py), &self.items(py), 7, move |x, o| {
            let p = pose(x);
            let r = if n == 0.0 {
                Pose3::IDENTITY
            } else if n == -1.0 {
                p.inverse()
            } else if n == 1.0 {
                p
            } else {
                finite_pose(Pose3::exp(p.log().map(|v| v * n)))?
            };
            put_pose(r, o);
            Ok(())
        })
    }

    /// The inverse transforms.
    fn inv(&self, py: Python<'_>) -> Self {
        Self::wrap(self.map_out(py, &[7], |p, o| put_pose(p.inverse(), o)))
    }

    /// Applies the transforms to points `(..., 3)` (broadcasting), or their inverses if
    /// `inverse`.
    #[pyo3(signature = (vector, inverse = false))]
    fn apply<'py>(
        &self,
        py: Python<'py>,
        vector: &Bound<'py, PyAny>,
        inverse: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let (v, vb) = Self::input(vector, 3, |s| {
            format!(
                "Expected vector to have shape (N, 3), or (3,), got {}.",
                fmt_shape(s)
            )
        })?;
        let items = self.items(py);
        let single = items.is_single();
        let single_vector = vb.is_empty();
        let tb = items.batch_or_one();
        let vb1 = if single_vector { vec![1] } else { vb };
        let Some(out_b) = broadcast_shapes(&tb, &vb1) else {
            return Err(PyValueError::new_err(format!(
                "operands could not be broadcast together: {} transforms and {} vectors",
                fmt_shape(&tb),
                fmt_shape(&vb1)
            )));
        };
        let out_shape = if single && single_vector {
            vec![]
        } else {
            out_b.clone()
        };
        let mut out = new_array(py, &with_tail(&out_shape, &[3]));
        let transform = move |x: &[f64]| {
            let p = pose(x);
            let (r, t) = (Rot3::from_quat(p.rotation()), p.translation());
            if inverse {
                (r.inverse(), t)
            } else {
                (r, t)
            }
        };
        let apply = move |(r, t): (Rot3, Vector3), p: &[f64], o: &mut [f64]| {
            let p = Vector3::new(p[0], p[1], p[2]);
            // the inverse subtracts first: Rᵀ (p − t)
            let y = if inverse {
                r.rotate(p - t)
            } else {
                r.rotate(p) + t
            };
            o.copy_from_slice(&[y.x, y.y, y.z]);
        };
        let items = &items;
        if items.len() == 7 {
            let m = transform(items);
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
        } else if tb == vb1 {
            // one rotation per vector: the vectors read (and checked) chunk by chunk
            let count = tb.iter().product::<usize>();
            map_chunks(py, &v, 3, data_mut(&mut out), 3, |x, o, base| {
                for (i, (p, o)) in x.chunks_exact(3).zip(o.chunks_exact_mut(3)).enumerate() {
                    if !p.iter().all(|c| c.is_finite()) {
                        return Err((base + i, Error::NonFinite { what: "vectors" }));
                    }
                    let k = 7 * (base + i);
                    apply(transform(&items[k..k + 7]), p, o);
                }
                Ok(())
            })
            .map_err(|(i, e)| value_error(e, i, count))?;
        } else {
            check_finite(data(&v), 3, "vectors")?;
            map_broadcast(
                py,
                items,
                &tb,
                7,
                data(&v),
                &vb1,
                3,
                data_mut(&mut out),
                &out_b,
                3,
                |x, p, o| apply(transform(x), p, o),
            );
        }
        Ok(out)
    }

    /// The rotations.
    #[getter]
    fn rotation(&self, py: Python<'_>) -> Rotation {
        let mut out = new_array(py, &with_tail(&self.batch(py), &[4]));
        for (o, x) in data_mut(&mut out)
            .chunks_exact_mut(4)
            .zip(self.items(py).chunks_exact(7))
        {
            o.copy_from_slice(&x[..4]);
        }
        Rotation::wrap(out)
    }

    /// The translations `(..., 3)`.
    #[getter]
    fn translation<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let mut out = new_array(py, &with_tail(&self.batch(py), &[3]));
        for (o, x) in data_mut(&mut out)
            .chunks_exact_mut(3)
            .zip(self.items(py).chunks_exact(7))
        {
            o.copy_from_slice(&x[4..]);
        }
        out
    }

    /// Rebuilds a transform from its `(..., 7)` storage (for pickling).
    #[staticmethod]
    fn _from_raw(py: Python<'_>, raw: &Bound<'_, PyAny>) -> PyResult<Self> {
        let (a, batch) = Self::input(raw, 7, |s| format!("bad storage shape {}", fmt_shape(s)))?;
        Self::build(py, &batch, &a, 7, |x, o| {
            o.copy_from_slice(x);
            Ok(())
        })
    }

    /// The 4×4 matrices `(..., 4, 4)` (a copy; SciPy's private attribute).
    #[getter]
    fn _matrix<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        self.as_matrix(py)
    }
}
}

/// A fresh array with the data of an input (its own copy).
fn input_copy<'py>(py: Python<'py>, a: &Input<'_>) -> Bound<'py, PyArrayDyn<f64>> {
    let mut out = new_array(py, a.shape());
    data_mut(&mut out).copy_from_slice(a.data());
    out
}
