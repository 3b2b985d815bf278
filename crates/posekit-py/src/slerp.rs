//! `posekit.Slerp`: SciPy 1.17's `Slerp` on `posekit::interp::Slerp`.

use crate::convert::{
    data, data_mut, f64_array, map_chunks, new_array, plain_error, shape_of, with_tail,
};
use crate::rotation::Rotation;
use numpy::{PyArrayDyn, PyArrayMethods};
use posekit::batch::{self, Kernel};
use posekit::{interp, Error, Quat};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

/// Interpolation times `(n,)` from a Python object, and whether it was a scalar.
pub(crate) fn read_times(obj: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, bool)> {
    let a = f64_array(obj)?;
    let shape = shape_of(&a);
    if shape.len() > 1 {
        return Err(PyValueError::new_err(
            "`times` must be at most 1-dimensional.",
        ));
    }
    Ok((a.into_vec(), shape.is_empty()))
}

/// The key rotations of an interpolator: a stack of at least 2, one batch axis.
pub(crate) fn read_keys(
    py: Python<'_>,
    rotations: &Bound<'_, PyAny>,
    single_msg: &str,
    few_msg: &str,
) -> PyResult<Vec<Quat>> {
    let r = rotations
        .cast::<Rotation>()
        .map_err(|_| PyTypeError::new_err("`rotations` must be a `Rotation` instance."))?;
    let r = r.get();
    if r.is_single(py) {
        return Err(PyValueError::new_err(single_msg.to_string()));
    }
    if r.batch(py).len() > 1 {
        return Err(PyValueError::new_err(
            "Rotations with more than 1 leading dimension are not supported.",
        ));
    }
    let q = r.to_quats(py);
    if q.len() < 2 {
        return Err(PyValueError::new_err(few_msg.to_string()));
    }
    Ok(q)
}

/// Spherical linear interpolation of rotations (SciPy's `Slerp`): between consecutive
/// keys, the constant-rate rotation along the shorter arc. Times outside the keys raise
/// `ValueError`, as in SciPy.
#[pyclass(module = "posekit", name = "Slerp", frozen)]
pub struct Slerp {
    inner: interp::Slerp<f64>,
}

#[pymethods]
impl Slerp {
    /// `Slerp(times, rotations)`: `times` strictly increasing, one per rotation.
    #[new]
    fn new(
        py: Python<'_>,
        times: &Bound<'_, PyAny>,
        rotations: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let keys = read_keys(
            py,
            rotations,
            "`rotations` must be a sequence of at least 2 rotations.",
            "`rotations` must be a sequence of at least 2 rotations.",
        )?;
        let t = f64_array(times)?;
        let shape = shape_of(&t);
        if shape.len() != 1 {
            return Err(PyValueError::new_err(format!(
                "Expected times to be specified in a 1 dimensional array, got {} dimensions.",
                shape.len()
            )));
        }
        let t = data(&t);
        if t.len() != keys.len() {
            return Err(PyValueError::new_err(format!(
                "Expected number of rotations to be equal to number of timestamps given, got \
                 {} rotations and {} timestamps.",
                keys.len(),
                t.len()
            )));
        }
        let inner = interp::Slerp::new(t, &keys).map_err(|e| match e {
            Error::NotIncreasing { .. } => {
                PyValueError::new_err("Times must be in strictly increasing order.")
            }
            e => plain_error(e),
        })?;
        Ok(Self { inner })
    }

    /// The interpolated rotations at `times` (a scalar gives a single rotation).
    fn __call__(&self, py: Python<'_>, times: &Bound<'_, PyAny>) -> PyResult<Rotation> {
        let (t, scalar) = read_times(times)?;
        let batch = if scalar { vec![] } else { vec![t.len()] };
        let mut out = new_array(py, &with_tail(&batch, &[4]));
        let inner = &self.inner;
        let kernel = Kernel::detect();
        map_chunks(py, &t, 1, data_mut(&mut out), 4, |x, o, base| {
            batch::slerp_eval(kernel, inner, x, o).map_err(|(i, e)| (base + i, e))
        })
        .map_err(|(_, e)| match e {
            Error::OutOfRange { min, max, .. } => PyValueError::new_err(format!(
                "Interpolation times must be within the range [{min:?}, {max:?}], both inclusive."
            )),
            e => plain_error(e),
        })?;
        Ok(Rotation::wrap(out))
    }

    /// The key times.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        numpy::PyArray1::from_slice(py, self.inner.times())
            .to_dyn()
            .clone()
    }

    /// The differences of consecutive key times.
    #[getter]
    fn timedelta<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let d: Vec<f64> = self.inner.times().windows(2).map(|w| w[1] - w[0]).collect();
        numpy::PyArray1::from_vec(py, d).to_dyn().clone()
    }

    /// The keys that start an interval (all but the last), as SciPy.
    #[getter]
    fn rotations(&self, py: Python<'_>) -> Rotation {
        let k = self.inner.rotations();
        Rotation::from_quats(py, &[k.len() - 1], &k[..k.len() - 1])
    }

    /// Pickling: `Slerp(times, keys)` again (the same interpolant, bit for bit).
    fn __getnewargs__<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArrayDyn<f64>>, Rotation) {
        let k = self.inner.rotations();
        (self.times(py), Rotation::from_quats(py, &[k.len()], k))
    }

    /// The rotation vector of each interval, `log(R_i⁻¹ R_{i+1})`.
    #[getter]
    fn rotvecs<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let k = self.inner.rotations();
        let mut out = new_array(py, &[k.len() - 1, 3]);
        for (o, w) in data_mut(&mut out).chunks_exact_mut(3).zip(k.windows(2)) {
            let v = (w[0].inverse() * w[1]).to_rotvec();
            o.copy_from_slice(&[v.x, v.y, v.z]);
        }
        out
    }
}
