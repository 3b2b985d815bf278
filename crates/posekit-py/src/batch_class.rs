//! What `Rotation` and `RigidTransform` share: a batch of fixed-width items in a
//! [`Storage`], numpy indexing on the batch axes, iteration, `len`, `repr`, pickling and
//! copying. The trait [`Stored`] says what differs; [`batch_class_methods!`] writes the
//! Python methods once for both.

use crate::convert::{broadcast_items, data_mut, gather, new_array, select, type_error};
use crate::storage::{Snapshot, Storage};
use numpy::PyArrayDyn;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;

/// A class stored as a batch of float64 items `(..., WIDTH)` (`(WIDTH,)` for one item).
pub(crate) trait Stored:
    pyo3::PyClass<Frozen = pyo3::pyclass::boolean_struct::True> + Sync
{
    /// The Python class name ("Rotation", "RigidTransform").
    const CLASS: &'static str;
    /// The item width.
    const WIDTH: usize;
    /// The item in error messages ("rotation", "transform").
    const NOUN: &'static str;
    /// SciPy's message for `len()` of a single item.
    const NO_LEN: &'static str;
    /// The storage.
    fn storage(&self) -> &Storage;
    /// An object over a fresh storage array (referenced by nothing else).
    fn from_storage(a: Bound<'_, PyArrayDyn<f64>>) -> Self;
    /// The current items.
    fn snapshot(&self, py: Python<'_>) -> Snapshot {
        self.storage().snapshot(py)
    }
    /// Writes items at flat positions (`obj[i] = value`).
    fn write(&self, py: Python<'_>, flat: &[usize], items: &[f64]) {
        self.storage().write(py, Self::WIDTH, flat, items);
    }
}

/// A fresh array holding a snapshot's items (the shape included).
pub(crate) fn copy_items<'py>(py: Python<'py>, s: &Snapshot) -> Bound<'py, PyArrayDyn<f64>> {
    let mut out = new_array(py, s.shape());
    let (src, dst) = (s.data(), data_mut(&mut out));
    if src.len() < 1 << 16 {
        dst.copy_from_slice(src);
    } else {
        py.detach(|| dst.copy_from_slice(src));
    }
    out
}

fn not_subscriptable<T: Stored>() -> PyErr {
    PyTypeError::new_err(format!("Single {} is not subscriptable.", T::NOUN))
}

/// `obj[indexer]`: numpy indexing on the batch axes.
pub(crate) fn get_item<T: Stored>(
    this: &T,
    py: Python<'_>,
    indexer: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let s = this.snapshot(py);
    if s.is_single() {
        return Err(not_subscriptable::<T>());
    }
    let (sel, flat) = select(s.batch(), indexer)?;
    Ok(T::from_storage(gather(py, s.data(), T::WIDTH, &sel, &flat)))
}

/// `obj[indexer] = value` (`value` broadcast to the selection).
pub(crate) fn set_item<T: Stored>(
    this: &T,
    py: Python<'_>,
    indexer: &Bound<'_, PyAny>,
    value: &Bound<'_, PyAny>,
) -> PyResult<()> {
    let value = value
        .cast::<T>()
        .map_err(|_| type_error(format!("value must be a {} object", T::CLASS)))?;
    let s = this.snapshot(py);
    if s.is_single() {
        return Err(not_subscriptable::<T>());
    }
    let (shape, flat) = select(s.batch(), indexer)?;
    let source = copy_items(py, &value.get().snapshot(py));
    let items = broadcast_items(py, source.as_any(), T::WIDTH, &shape)?;
    this.write(py, &flat, &items);
    Ok(())
}

/// `iter(obj)`: `map(obj.__getitem__, range(len(obj)))`.
pub(crate) fn iterate<'py, T: Stored>(slf: &Bound<'py, T>) -> PyResult<Bound<'py, PyAny>> {
    let py = slf.py();
    let s = slf.get().snapshot(py);
    if s.is_single() {
        return Err(PyTypeError::new_err(format!(
            "Single {} is not iterable.",
            T::NOUN
        )));
    }
    let builtins = py.import("builtins")?;
    let range = builtins.getattr("range")?.call1((s.batch()[0],))?;
    builtins
        .getattr("map")?
        .call1((slf.as_any().getattr("__getitem__")?, range))
}

/// `len(obj)`.
pub(crate) fn len<T: Stored>(this: &T, py: Python<'_>) -> PyResult<usize> {
    let s = this.snapshot(py);
    if s.is_single() {
        return Err(PyTypeError::new_err(T::NO_LEN));
    }
    Ok(s.batch()[0])
}

/// `repr(obj)`: `Class.from_matrix(array(...))`, continuation lines aligned.
pub(crate) fn repr<T: Stored>(matrix: &Bound<'_, PyAny>) -> PyResult<String> {
    let prefix = format!("{}.from_matrix(", T::CLASS);
    let m = matrix.repr()?.to_string();
    let lines: Vec<String> = m
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == 0 {
                l.to_string()
            } else {
                format!("{}{l}", " ".repeat(prefix.chars().count()))
            }
        })
        .collect();
    Ok(format!("{prefix}{})", lines.join("\n")))
}

/// The `#[pymethods]` block of `Rotation` and `RigidTransform`: the class's own methods
/// (`impl $T { ... }`, with an `as_matrix(py)` method and a `_from_raw(storage)`
/// constructor), followed by the methods both share, written once here.
macro_rules! batch_class_methods {
    (impl $T:ty { $($own:tt)* }) => {
        #[pyo3::pymethods]
        impl $T {
            $($own)*

            /// The items `indexer` selects (numpy indexing on the batch axes).
            fn __getitem__(
                &self,
                py: pyo3::Python<'_>,
                indexer: &pyo3::Bound<'_, pyo3::PyAny>,
            ) -> pyo3::PyResult<Self> {
                $crate::batch_class::get_item(self, py, indexer)
            }

            /// Sets the items `indexer` selects to `value` (broadcast).
            fn __setitem__(
                &self,
                py: pyo3::Python<'_>,
                indexer: &pyo3::Bound<'_, pyo3::PyAny>,
                value: &pyo3::Bound<'_, pyo3::PyAny>,
            ) -> pyo3::PyResult<()> {
                $crate::batch_class::set_item(self, py, indexer, value)
            }

            fn __iter__<'py>(
                slf: &pyo3::Bound<'py, Self>,
            ) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::PyAny>> {
                $crate::batch_class::iterate(slf)
            }

            fn __len__(&self, py: pyo3::Python<'_>) -> pyo3::PyResult<usize> {
                $crate::batch_class::len(self, py)
            }

            fn __bool__(&self) -> bool {
                true
            }

            /// True for a single item (not a batch).
            #[getter]
            fn single(&self, py: pyo3::Python<'_>) -> bool {
                $crate::batch_class::Stored::snapshot(self, py).is_single()
            }

            /// The batch shape (`()` for a single item).
            #[getter]
            fn shape<'py>(
                &self,
                py: pyo3::Python<'py>,
            ) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::types::PyTuple>> {
                pyo3::types::PyTuple::new(
                    py,
                    $crate::batch_class::Stored::snapshot(self, py).batch(),
                )
            }

            fn __repr__(&self, py: pyo3::Python<'_>) -> pyo3::PyResult<String> {
                $crate::batch_class::repr::<Self>(self.as_matrix(py).as_any())
            }

            /// Pickling: `_from_raw` of a copy of the storage.
            fn __reduce__<'py>(
                slf: &pyo3::Bound<'py, Self>,
            ) -> pyo3::PyResult<pyo3::Bound<'py, pyo3::types::PyTuple>> {
                let py = slf.py();
                let raw = $crate::batch_class::copy_items(
                    py,
                    &$crate::batch_class::Stored::snapshot(slf.get(), py),
                );
                let f = slf.get_type().getattr("_from_raw")?;
                pyo3::types::PyTuple::new(
                    py,
                    [f, pyo3::types::PyTuple::new(py, [raw])?.into_any()],
                )
            }

            /// A copy (the same rotation values in new storage).
            fn __copy__(&self, py: pyo3::Python<'_>) -> Self {
                <Self as $crate::batch_class::Stored>::from_storage(
                    $crate::batch_class::copy_items(
                        py,
                        &$crate::batch_class::Stored::snapshot(self, py),
                    ),
                )
            }

            /// A copy (nothing inside refers to other Python objects).
            fn __deepcopy__(
                &self,
                py: pyo3::Python<'_>,
                _memo: &pyo3::Bound<'_, pyo3::PyAny>,
            ) -> Self {
                self.__copy__(py)
            }
        }
    };
}

pub(crate) use batch_class_methods;
