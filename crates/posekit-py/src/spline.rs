//! `posekit.RotationSpline`: SciPy 1.17's `RotationSpline` on
//! `posekit::interp::RotationSpline`.

use crate::convert::{
    data, data_mut, f64_array, map_items, new_array, plain_error, shape_of, with_tail,
};
use crate::rotation::{put_quat, Rotation};
use crate::slerp::{read_keys, read_times};
use numpy::{PyArrayDyn, PyArrayMethods};
use posekit::{interp, Error};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

/// An interpolating rotation spline with continuous angular rate and acceleration (SciPy's
/// `RotationSpline`, the same iteration and boundary conditions). Times outside the keys
/// extrapolate, as in SciPy.
#[pyclass(module = "posekit", name = "RotationSpline", frozen)]
pub struct RotationSpline {
    inner: interp::RotationSpline<f64>,
}

#[pymethods]
impl RotationSpline {
    /// `RotationSpline(times, rotations)`: `times` strictly increasing, one per rotation.
    #[new]
    fn new(
        py: Python<'_>,
        times: &Bound<'_, PyAny>,
        rotations: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let keys = read_keys(
            py,
            rotations,
            "`rotations` must be a sequence of rotations.",
            "`rotations` must contain at least 2 rotations.",
        )?;
        let t = f64_array(times)?;
        if shape_of(&t).len() != 1 {
            return Err(PyValueError::new_err("`times` must be 1-dimensional."));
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
        let inner = interp::RotationSpline::new(t, &keys).map_err(|e| match e {
            Error::NotIncreasing { .. } => {
                PyValueError::new_err("Values in `times` must be in a strictly increasing order.")
            }
            e => plain_error(e),
        })?;
        Ok(Self { inner })
    }

    /// The rotations (`order=0`), angular rates (`1`) or angular accelerations (`2`, body
    /// frame) at `times`.
    #[pyo3(signature = (times, order = 0))]
    fn __call__<'py>(
        &self,
        py: Python<'py>,
        times: &Bound<'py, PyAny>,
        order: i64,
    ) -> PyResult<Bound<'py, PyAny>> {
        if !(0..=2).contains(&order) {
            return Err(PyValueError::new_err("`order` must be 0, 1 or 2."));
        }
        let (t, scalar) = read_times(times)?;
        let batch = if scalar { vec![] } else { vec![t.len()] };
        let w = if order == 0 { 4 } else { 3 };
        let mut out = new_array(py, &with_tail(&batch, &[w]));
        let s = &self.inner;
        map_items(py, &t, 1, data_mut(&mut out), w, |x, o| {
            match order {
                0 => put_quat(s.eval(x[0])?, o),
                1 => {
                    let v = s.angular_rate(x[0])?;
                    o.copy_from_slice(&[v.x, v.y, v.z]);
                }
                _ => {
                    let v = s.angular_acceleration(x[0])?;
                    o.copy_from_slice(&[v.x, v.y, v.z]);
                }
            }
            Ok(())
        })
        .map_err(|(_, e)| plain_error(e))?;
        if order == 0 {
            Ok(Rotation::wrap(out).into_pyobject(py)?.into_any())
        } else {
            Ok(out.into_any())
        }
    }

    /// The key times.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        numpy::PyArray1::from_slice(py, self.inner.times())
            .to_dyn()
            .clone()
    }

    /// The key rotations.
    #[getter]
    fn rotations(&self, py: Python<'_>) -> Rotation {
        let k = self.inner.rotations();
        Rotation::from_quats(py, &[k.len()], k)
    }

    /// Pickling: `RotationSpline(times, rotations)` again (deterministic: the same spline).
    fn __getnewargs__<'py>(&self, py: Python<'py>) -> (Bound<'py, PyArrayDyn<f64>>, Rotation) {
        (self.times(py), self.rotations(py))
    }

    /// True if SciPy's angular-rate iteration met its tolerance (posekit's addition; when
    /// false, the acceleration jumps at interior keys, in SciPy too).
    #[getter]
    fn converged(&self) -> bool {
        self.inner.converged()
    }
}
