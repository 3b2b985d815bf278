//! What every class shares: numpy arrays in and out, batch shapes and broadcasting, the
//! batch loop (GIL released, rayon above a size threshold), and the mapping of
//! [`posekit::Error`] to Python exceptions.

use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use posekit::Error;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyTuple;
use rayon::prelude::*;

/// Below this many items a batch runs with the GIL held: releasing and re-taking it costs
/// about as much as a hundred small conversions.
const DETACH_MIN: usize = 256;
/// At and above this many items a batch is split over the rayon pool: a fork/join costs
/// ~5–20 µs, which 8192 items of even the cheapest operation (a copy, ~1 ns) repay only
/// about break-even, and everything costlier wins. `bench/bench_vs_scipy.py --threshold`
/// times 1 against 2 threads by batch size (on a quiet machine; the one this was written on
/// was shared and too noisy to refine the number).
const PARALLEL_MIN: usize = 8192;
/// Items per rayon task.
const CHUNK: usize = 4096;

// ---------------------------------------------------------------------------------------
// Arrays in
// ---------------------------------------------------------------------------------------

/// A float64 input array, read safely: the data of an array that only this call
/// references (numpy's conversion of a list, of another dtype or layout), or else a private
/// copy of the caller's array, read with atomic loads — the caller may be writing it from
/// another thread (numpy releases the GIL in large operations; free-threaded Python has
/// none), and reading memory while it is written is a data race, undefined behaviour in
/// Rust, where numpy tolerates it.
pub(crate) struct Input<'py> {
    /// The converted array (the caller's own if it already was C-contiguous float64).
    array: Bound<'py, PyArrayDyn<f64>>,
    shape: Vec<usize>,
    /// Whether only this call references `array` (else it is the caller's).
    exclusive: bool,
    /// The private copy of the caller's array, made on first use of [`Input::data`].
    copy: std::cell::OnceCell<Vec<f64>>,
}

impl<'py> Input<'py> {
    /// The data, C order (for the caller's array: a private copy, made once).
    pub(crate) fn data(&self) -> &[f64] {
        if self.exclusive {
            // SAFETY: `array` is C-contiguous and referenced by this call only (checked in
            // `f64_array`), so nothing else can write it while it is read.
            return unsafe { self.array.as_slice() }.unwrap_or(&[]);
        }
        self.copy.get_or_init(|| {
            let mut v = vec![0.0; self.array.len()];
            atomic_read(self.array.py(), &self.array, &mut v);
            v
        })
    }

    /// The data as a [`Source`] for the batch loops: the caller's array is then copied chunk
    /// by chunk as the loop reads it (no second pass over memory).
    pub(crate) fn source(&self) -> Source<'_> {
        if self.exclusive || self.copy.get().is_some() {
            Source::Slice(self.data())
        } else {
            Source::Shared {
                base: self.array.data() as usize,
                len: self.array.len(),
                _array: std::marker::PhantomData,
            }
        }
    }

    /// The data as an owned vector (no second copy of the caller's array).
    pub(crate) fn into_vec(self) -> Vec<f64> {
        if self.exclusive {
            return self.data().to_vec();
        }
        self.data();
        self.copy.into_inner().unwrap_or_default()
    }

    /// The shape, as it was when the input was read.
    pub(crate) fn shape(&self) -> &[usize] {
        &self.shape
    }

    /// The number of axes.
    pub(crate) fn ndim(&self) -> usize {
        self.shape.len()
    }

    /// The array as a Python object (for numpy calls that do not read it from Rust).
    pub(crate) fn as_any(&self) -> &Bound<'py, PyAny> {
        self.array.as_any()
    }
}

/// The input of a batch loop: a slice, or the caller's array (aligned, C-contiguous float64,
/// kept alive by the [`Input`] it came from), read with atomic loads a chunk at a time.
#[derive(Clone, Copy)]
pub(crate) enum Source<'a> {
    /// Data nothing else writes.
    Slice(&'a [f64]),
    /// The caller's array: its address and length.
    Shared {
        base: usize,
        len: usize,
        _array: std::marker::PhantomData<&'a [f64]>,
    },
}

impl Source<'_> {
    fn len(&self) -> usize {
        match self {
            Source::Slice(s) => s.len(),
            Source::Shared { len, .. } => *len,
        }
    }

    /// Runs `f` on the elements `start..end` (a private copy for the caller's array).
    fn with<R>(&self, start: usize, end: usize, f: impl FnOnce(&[f64]) -> R) -> R {
        match *self {
            Source::Slice(s) => f(&s[start..end]),
            Source::Shared { base, len, .. } => {
                let end = end.min(len);
                let n = end.saturating_sub(start);
                // small inputs (single items) on the stack
                let mut small = [0.0; 64];
                let mut large = Vec::new();
                let buf: &mut [f64] = if n <= small.len() {
                    &mut small[..n]
                } else {
                    large.resize(n, 0.0);
                    &mut large
                };
                for (k, d) in buf.iter_mut().enumerate() {
                    // SAFETY: `base` is the aligned data of a C-contiguous float64 array of
                    // `len` elements kept alive by the `Input` this source borrows from; an
                    // atomic load is defined even while another thread writes the element.
                    let bits =
                        unsafe { &*((base as *const std::sync::atomic::AtomicU64).add(start + k)) }
                            .load(std::sync::atomic::Ordering::Relaxed);
                    *d = f64::from_bits(bits);
                }
                f(buf)
            }
        }
    }
}

impl<'a> From<&'a [f64]> for Source<'a> {
    fn from(s: &'a [f64]) -> Self {
        Source::Slice(s)
    }
}

impl<'a> From<&'a Vec<f64>> for Source<'a> {
    fn from(s: &'a Vec<f64>) -> Self {
        Source::Slice(s)
    }
}

impl<'a> From<&'a Input<'_>> for Source<'a> {
    fn from(a: &'a Input<'_>) -> Self {
        a.source()
    }
}

const NPY_OWNDATA: i32 = 0x0004;
const NPY_ALIGNED: i32 = 0x0100;

/// numpy's flags of an array.
fn flags(a: &Bound<'_, PyArrayDyn<f64>>) -> i32 {
    // SAFETY: `as_array_ptr` is a valid `PyArrayObject` for the array's lifetime.
    unsafe { (*a.as_array_ptr()).fields.flags }
}

/// `obj` as float64 (`np.asarray(obj, dtype=float64, order="C")`), read safely (see
/// [`Input`]). Complex input is refused with SciPy's `ValueError` instead of numpy's cast
/// that drops the imaginary part.
pub(crate) fn f64_array<'py>(obj: &Bound<'py, PyAny>) -> PyResult<Input<'py>> {
    let py = obj.py();
    let (array, exclusive) = match obj.cast::<PyArrayDyn<f64>>() {
        Ok(a) if a.is_c_contiguous() && flags(a) & NPY_ALIGNED != 0 => (a.clone(), false),
        _ => {
            static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
            let np_asarray = ASARRAY.import(py, "numpy", "asarray")?;
            // a complex array, or a list of complex numbers (which numpy casts, or refuses
            // with a TypeError)
            let converted = np_asarray.call1((obj,))?;
            if converted
                .getattr("dtype")?
                .getattr("kind")?
                .extract::<String>()?
                == "c"
            {
                return Err(PyValueError::new_err(format!(
                    "Buffer dtype mismatch, expected 'const double' but got '{}': complex \
                     input is not a rotation (take the real part first).",
                    converted.getattr("dtype")?.str()?
                )));
            }
            let dtype = numpy::dtype::<f64>(py);
            // numpy's own TypeError/ValueError for what is not numbers passes through.
            let a = np_asarray.call1((converted, dtype, "C"))?;
            let a = a.cast_into::<PyArrayDyn<f64>>()?;
            // only this call references a new array that owns its data
            // SAFETY: a valid object pointer, the GIL held.
            let refs = unsafe { pyo3::ffi::Py_REFCNT(a.as_ptr()) };
            let exclusive = refs == 1 && flags(&a) & NPY_OWNDATA != 0 && !a.is(obj);
            (a, exclusive)
        }
    };
    let shape = array.shape().to_vec();
    Ok(Input {
        array,
        shape,
        exclusive,
        copy: std::cell::OnceCell::new(),
    })
}

/// Copies a C-contiguous, aligned float64 array into `out` with atomic loads (in parallel,
/// with the GIL released, for large arrays).
fn atomic_read(py: Python<'_>, a: &Bound<'_, PyArrayDyn<f64>>, out: &mut [f64]) {
    use std::sync::atomic::{AtomicU64, Ordering};
    let n = out.len().min(a.len());
    if n == 0 {
        return;
    }
    // The address as an integer, so the closure below is Send.
    let base = a.data() as usize;
    let copy = |start: usize, dst: &mut [f64]| {
        for (k, d) in dst.iter_mut().enumerate() {
            // SAFETY: `base` is the aligned data of a C-contiguous float64 array of at least
            // `n` elements, alive for this call (the caller holds a reference); an atomic
            // load is defined even while another thread writes the element.
            let bits =
                unsafe { &*((base as *const AtomicU64).add(start + k)) }.load(Ordering::Relaxed);
            *d = f64::from_bits(bits);
        }
    };
    if n < 1 << 16 {
        copy(0, &mut out[..n]);
    } else {
        py.detach(|| {
            out[..n]
                .par_chunks_mut(1 << 15)
                .enumerate()
                .for_each(|(c, d)| copy(c << 15, d));
        });
    }
}

/// Copies the caller's array `src` into the fresh array `dst` (same size) with atomic loads.
pub(crate) fn atomic_copy(
    py: Python<'_>,
    src: &Bound<'_, PyArrayDyn<f64>>,
    dst: &Bound<'_, PyArrayDyn<f64>>,
) {
    let mut dst = dst.clone();
    atomic_read(py, src, data_mut(&mut dst));
}

/// Writes `values` into the caller's array `dst` from element `at` on, with atomic stores.
pub(crate) fn atomic_store(dst: &Bound<'_, PyArrayDyn<f64>>, at: usize, values: &[f64]) {
    use std::sync::atomic::{AtomicU64, Ordering};
    if at + values.len() > dst.len() {
        return;
    }
    let base = dst.data() as *const AtomicU64;
    for (k, v) in values.iter().enumerate() {
        // SAFETY: in bounds (checked above) of an aligned, C-contiguous float64 array
        // (checked when it was shared); atomic stores are defined under concurrent access.
        unsafe { &*base.add(at + k) }.store(v.to_bits(), Ordering::Relaxed);
    }
}

/// The data of an input.
pub(crate) fn data<'a>(a: &'a Input<'_>) -> &'a [f64] {
    a.data()
}

/// The shape of an input.
pub(crate) fn shape_of(a: &Input<'_>) -> Vec<usize> {
    a.shape().to_vec()
}

/// Whether `obj` is a C-contiguous, aligned float64 array (what `copy=False` can share).
pub(crate) fn shareable<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
) -> Option<&'a Bound<'py, PyArrayDyn<f64>>> {
    let a = obj.cast::<PyArrayDyn<f64>>().ok()?;
    (a.is_c_contiguous() && flags(a) & NPY_ALIGNED != 0).then_some(a)
}

/// Formats a shape as Python prints a tuple: `(3,)`, `(2, 4)`, `()`.
pub(crate) fn fmt_shape(shape: &[usize]) -> String {
    match shape {
        [] => "()".into(),
        [n] => format!("({n},)"),
        _ => {
            let s: Vec<String> = shape.iter().map(usize::to_string).collect();
            format!("({})", s.join(", "))
        }
    }
}

// ---------------------------------------------------------------------------------------
// Arrays out
// ---------------------------------------------------------------------------------------

/// A new, uninitialised C-contiguous float64 array of `shape` (allocated by numpy, so that
/// large outputs get numpy's huge-page advice, exactly as a numpy copy would).
pub(crate) fn new_array<'py>(py: Python<'py>, shape: &[usize]) -> Bound<'py, PyArrayDyn<f64>> {
    // SAFETY: every caller writes every element before handing the array to Python.
    unsafe { PyArrayDyn::<f64>::new(py, shape, false) }
}

/// The data of an array created by [`new_array`] (or of a class's private storage), for
/// writing.
pub(crate) fn data_mut<'a>(a: &'a mut Bound<'_, PyArrayDyn<f64>>) -> &'a mut [f64] {
    // SAFETY: only called on arrays this crate owns and has not shared with Python code that
    // could hold another reference to the data while it is written (fresh outputs, and the
    // private storage of a Rotation/RigidTransform, which never leaves it uncopied).
    unsafe { a.as_slice_mut() }.unwrap_or(&mut [])
}

/// `shape + tail`.
pub(crate) fn with_tail(shape: &[usize], tail: &[usize]) -> Vec<usize> {
    let mut s = shape.to_vec();
    s.extend_from_slice(tail);
    s
}

/// A numpy float64 scalar (what numpy reductions return for a single value).
pub(crate) fn f64_scalar(py: Python<'_>, x: f64) -> PyResult<Bound<'_, PyAny>> {
    static FLOAT64: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    FLOAT64.import(py, "numpy", "float64")?.call1((x,))
}

// ---------------------------------------------------------------------------------------
// Batch loops
// ---------------------------------------------------------------------------------------

/// Runs `f(input item, output item)` over `n` items of widths `iw` and `ow`: sequentially
/// with the GIL held for small batches, with the GIL released above [`DETACH_MIN`], over
/// the rayon pool above [`PARALLEL_MIN`]. Returns the error of the first failing item.
pub(crate) fn map_items<'a, E, F>(
    py: Python<'_>,
    input: impl Into<Source<'a>>,
    iw: usize,
    out: &mut [f64],
    ow: usize,
    f: F,
) -> Result<(), (usize, E)>
where
    E: Send,
    F: Fn(&[f64], &mut [f64]) -> Result<(), E> + Sync + Send,
{
    let serial = |input: &[f64], out: &mut [f64], base: usize| -> Result<(), (usize, E)> {
        if iw == 0 {
            for (i, o) in out.chunks_exact_mut(ow).enumerate() {
                f(&[], o).map_err(|e| (base + i, e))?;
            }
        } else if ow == 0 {
            for (i, x) in input.chunks_exact(iw).enumerate() {
                f(x, &mut []).map_err(|e| (base + i, e))?;
            }
        } else {
            for (i, (x, o)) in input
                .chunks_exact(iw)
                .zip(out.chunks_exact_mut(ow))
                .enumerate()
            {
                f(x, o).map_err(|e| (base + i, e))?;
            }
        }
        Ok(())
    };
    map_chunks(py, input, iw, out, ow, serial)
}

/// As [`map_items`], for a batch kernel that converts whole runs of items:
/// `f(input items, output items, index of the first)` is called on contiguous chunks (one
/// per rayon task above [`PARALLEL_MIN`]) and returns the error of its first failing item.
/// The caller's arrays ([`Source::Shared`]) are copied a chunk at a time as they are read.
pub(crate) fn map_chunks<'a, E, F>(
    py: Python<'_>,
    input: impl Into<Source<'a>>,
    iw: usize,
    out: &mut [f64],
    ow: usize,
    f: F,
) -> Result<(), (usize, E)>
where
    E: Send,
    F: Fn(&[f64], &mut [f64], usize) -> Result<(), (usize, E)> + Sync + Send,
{
    let input = input.into();
    let len = input.len();
    let n = len.checked_div(iw).unwrap_or(out.len() / ow.max(1));
    if n < DETACH_MIN {
        return input.with(0, len, |x| f(x, out, 0));
    }
    py.detach(|| {
        // Items of width 0 on one side cannot be split into chunks of the other.
        if iw == 0 || ow == 0 {
            return input.with(0, len, |x| f(x, out, 0));
        }
        let run = |c: usize, o: &mut [f64]| {
            let start = c * CHUNK * iw;
            input.with(start, start + o.len() / ow * iw, |x| f(x, o, c * CHUNK))
        };
        if n < PARALLEL_MIN {
            for (c, o) in out.chunks_mut(ow * CHUNK).enumerate() {
                run(c, o)?;
            }
            return Ok(());
        }
        let errors: Vec<(usize, E)> = out
            .par_chunks_mut(ow * CHUNK)
            .enumerate()
            .filter_map(|(c, o)| run(c, o).err())
            .collect();
        errors
            .into_iter()
            .min_by_key(|(i, _)| *i)
            .map_or(Ok(()), Err)
    })
}

/// [`map_items`] for a function that cannot fail.
pub(crate) fn map_infallible<'a, F>(
    py: Python<'_>,
    input: impl Into<Source<'a>>,
    iw: usize,
    out: &mut [f64],
    ow: usize,
    f: F,
) where
    F: Fn(&[f64], &mut [f64]) + Sync + Send,
{
    let r: Result<(), (usize, std::convert::Infallible)> =
        map_items(py, input, iw, out, ow, |x, o| {
            f(x, o);
            Ok(())
        });
    if let Err((_, never)) = r {
        match never {}
    }
}

/// Runs `f(index, output item)` for `n` items computed from their index alone (for inputs
/// that are not a flat array, such as interpolation times looked up in a table).
pub(crate) fn map_indexed<E, F>(
    py: Python<'_>,
    n: usize,
    out: &mut [f64],
    ow: usize,
    f: F,
) -> Result<(), (usize, E)>
where
    E: Send,
    F: Fn(usize, &mut [f64]) -> Result<(), E> + Sync + Send,
{
    let serial = |out: &mut [f64], base: usize| -> Result<(), (usize, E)> {
        for (i, o) in out.chunks_exact_mut(ow).enumerate() {
            f(base + i, o).map_err(|e| (base + i, e))?;
        }
        Ok(())
    };
    if n < DETACH_MIN {
        return serial(out, 0);
    }
    py.detach(|| {
        if n < PARALLEL_MIN {
            return serial(out, 0);
        }
        let errors: Vec<(usize, E)> = out
            .par_chunks_mut(ow * CHUNK)
            .enumerate()
            .filter_map(|(c, o)| serial(o, c * CHUNK).err())
            .collect();
        errors
            .into_iter()
            .min_by_key(|(i, _)| *i)
            .map_or(Ok(()), Err)
    })
}

// ---------------------------------------------------------------------------------------
// Broadcasting
// ---------------------------------------------------------------------------------------

/// numpy's broadcast of two batch shapes, or `None` if they do not broadcast.
pub(crate) fn broadcast_shapes(a: &[usize], b: &[usize]) -> Option<Vec<usize>> {
    let n = a.len().max(b.len());
    let mut out = vec![0; n];
    for i in 0..n {
        let da = if i + a.len() >= n {
            a[i + a.len() - n]
        } else {
            1
        };
        let db = if i + b.len() >= n {
            b[i + b.len() - n]
        } else {
            1
        };
        out[i] = if da == db || db == 1 {
            da
        } else if da == 1 {
            db
        } else {
            return None;
        };
    }
    Some(out)
}

/// Item strides (in items, 0 along broadcast axes) of an operand of `shape` broadcast to
/// `out`.
fn broadcast_strides(shape: &[usize], out: &[usize]) -> Vec<usize> {
    let mut strides = vec![0; out.len()];
    let mut s = 1;
    for k in (0..shape.len()).rev() {
        let axis = k + out.len() - shape.len();
        strides[axis] = if shape[k] == 1 { 0 } else { s };
        s *= shape[k];
    }
    strides
}

/// The item offsets of both operands for every output item of a broadcast binary
/// operation; `None` where an operand is read in order (same shape as the output) or is a
/// single item.
enum Operand {
    /// Same item count as the output: item i.
    Direct,
    /// One item for all.
    One,
    /// General broadcasting: the offset of output item i.
    Offsets(Vec<usize>),
}

impl Operand {
    fn new(shape: &[usize], out: &[usize]) -> Self {
        let count: usize = shape.iter().product();
        if shape == out || (count == out.iter().product::<usize>() && !shape.contains(&1)) {
            Operand::Direct
        } else if count == 1 {
            Operand::One
        } else {
            let strides = broadcast_strides(shape, out);
            let total: usize = out.iter().product();
            let mut offsets = Vec::with_capacity(total);
            let mut index = vec![0usize; out.len()];
            let mut offset = 0usize;
            for _ in 0..total {
                offsets.push(offset);
                // increment the multi-index, last axis fastest
                for k in (0..out.len()).rev() {
                    index[k] += 1;
                    offset += strides[k];
                    if index[k] < out[k] {
                        break;
                    }
                    offset -= strides[k] * index[k];
                    index[k] = 0;
                }
            }
            Operand::Offsets(offsets)
        }
    }

    #[inline]
    fn at(&self, i: usize) -> usize {
        match self {
            Operand::Direct => i,
            Operand::One => 0,
            Operand::Offsets(o) => o[i],
        }
    }
}

/// Runs `f(a item, b item, output item)` over the broadcast of `a` (batch shape `a_shape`,
/// items of width `aw`) and `b`; the output has batch shape `out_shape` and items of width
/// `ow`. Same threading as [`map_items`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn map_broadcast<F>(
    py: Python<'_>,
    a: &[f64],
    a_shape: &[usize],
    aw: usize,
    b: &[f64],
    b_shape: &[usize],
    bw: usize,
    out: &mut [f64],
    out_shape: &[usize],
    ow: usize,
    f: F,
) where
    F: Fn(&[f64], &[f64], &mut [f64]) + Sync + Send,
{
    let r = try_map_broadcast::<std::convert::Infallible, _>(
        py,
        (a, a_shape, aw),
        (b, b_shape, bw),
        out,
        out_shape,
        ow,
        |x, y, o| {
            f(x, y, o);
            Ok(())
        },
    );
    if let Err((_, never)) = r {
        match never {}
    }
}

/// [`map_broadcast`] for a function that can fail: each operand is `(items, batch shape,
/// item width)`; returns the error of the first failing output item (flat index).
pub(crate) fn try_map_broadcast<E, F>(
    py: Python<'_>,
    (a, a_shape, aw): (&[f64], &[usize], usize),
    (b, b_shape, bw): (&[f64], &[usize], usize),
    out: &mut [f64],
    out_shape: &[usize],
    ow: usize,
    f: F,
) -> Result<(), (usize, E)>
where
    E: Send,
    F: Fn(&[f64], &[f64], &mut [f64]) -> Result<(), E> + Sync + Send,
{
    let (ia, ib) = (
        Operand::new(a_shape, out_shape),
        Operand::new(b_shape, out_shape),
    );
    let n = out_shape.iter().product();
    map_indexed::<E, _>(py, n, out, ow, |i, o| {
        let (j, k) = (ia.at(i), ib.at(i));
        f(&a[j * aw..(j + 1) * aw], &b[k * bw..(k + 1) * bw], o)
    })
}

/// The `ValueError` for the first item (of width `w`) of `items` that holds a NaN or an
/// infinity, naming `what` (and the flat index in a batch of more than one item).
pub(crate) fn check_finite(items: &[f64], w: usize, what: &'static str) -> PyResult<()> {
    let count = items.len().checked_div(w).unwrap_or(0);
    match items
        .chunks_exact(w.max(1))
        .position(|x| !x.iter().all(|v| v.is_finite()))
    {
        Some(i) => Err(value_error(Error::NonFinite { what }, i, count)),
        None => Ok(()),
    }
}

// ---------------------------------------------------------------------------------------
// Indexing
// ---------------------------------------------------------------------------------------

/// The items that `indexer` selects from a batch of shape `batch`, with numpy's semantics on
/// the batch axes: the batch shape of the result (`[]` for a single item) and the flat
/// source index of each of its items. Integers and slices on the first axis are resolved
/// here; everything else (tuples, `None`, `...`, integer and boolean arrays) by indexing an
/// `arange` of the batch with numpy.
pub(crate) fn select(
    batch: &[usize],
    indexer: &Bound<'_, PyAny>,
) -> PyResult<(Vec<usize>, Vec<usize>)> {
    let py = indexer.py();
    let count: usize = batch.iter().product();
    let inner: usize = batch.iter().skip(1).product();
    let len = batch.first().copied().unwrap_or(0);
    let block = |i: usize| i * inner..(i + 1) * inner;
    if !indexer.is_instance_of::<pyo3::types::PyBool>() {
        if let Ok(i) = indexer.extract::<isize>() {
            let j = if i < 0 { i + len as isize } else { i };
            if j < 0 || j >= len as isize {
                return Err(pyo3::exceptions::PyIndexError::new_err(format!(
                    "index {i} is out of bounds for axis 0 with size {len}"
                )));
            }
            return Ok((batch[1..].to_vec(), block(j as usize).collect()));
        }
    }
    if let Ok(s) = indexer.cast::<pyo3::types::PySlice>() {
        use pyo3::types::PySliceMethods;
        let ix = s.indices(len as isize)?;
        let mut flat = Vec::with_capacity(ix.slicelength * inner);
        let mut i = ix.start;
        for _ in 0..ix.slicelength {
            flat.extend(block(i as usize));
            i += ix.step;
        }
        let mut shape = batch.to_vec();
        shape[0] = ix.slicelength;
        return Ok((shape, flat));
    }
    static ARANGE: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let arange = ARANGE.import(py, "numpy", "arange")?;
    let dims = PyTuple::new(py, batch)?;
    let index = arange
        .call1((count as i64,))?
        .call_method1("reshape", (dims,))?;
    let selected = index.get_item(indexer)?;
    static ASARRAY: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let selected = ASARRAY.import(py, "numpy", "asarray")?.call1((selected,))?;
    let shape: Vec<usize> = selected.getattr("shape")?.extract()?;
    let flat: Vec<usize> = selected.call_method0("ravel")?.extract()?;
    Ok((shape, flat))
}

/// Copies the items `flat` (of width `w`) of `src` into a new array of batch shape `shape`.
pub(crate) fn gather<'py>(
    py: Python<'py>,
    src: &[f64],
    w: usize,
    shape: &[usize],
    flat: &[usize],
) -> Bound<'py, PyArrayDyn<f64>> {
    let mut out = new_array(py, &with_tail(shape, &[w]));
    for (o, &i) in data_mut(&mut out).chunks_exact_mut(w).zip(flat) {
        o.copy_from_slice(&src[i * w..(i + 1) * w]);
    }
    out
}

/// The items of `source` (an array whose last axis has width `w`) broadcast to batch shape
/// `shape`, flattened: what [`scatter`] writes. Read it before the destination is borrowed
/// mutably, since `source` may be the destination itself.
pub(crate) fn broadcast_items(
    py: Python<'_>,
    source: &Bound<'_, PyAny>,
    w: usize,
    shape: &[usize],
) -> PyResult<Vec<f64>> {
    static BROADCAST: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
    let v = BROADCAST
        .import(py, "numpy", "broadcast_to")?
        .call1((source, PyTuple::new(py, with_tail(shape, &[w]))?))?;
    Ok(data(&f64_array(&v)?).to_vec())
}

/// Writes `items` (of width `w`) to the flat item positions `flat` of `dst`: the inverse of
/// [`gather`].
pub(crate) fn scatter(dst: &mut [f64], w: usize, flat: &[usize], items: &[f64]) {
    for (src, &i) in items.chunks_exact(w).zip(flat) {
        dst[w * i..w * (i + 1)].copy_from_slice(src);
    }
}

// ---------------------------------------------------------------------------------------
// Arguments
// ---------------------------------------------------------------------------------------

/// A batch shape from SciPy's `num` / `shape` pair (`identity`, `random`): neither gives a
/// single item (shape `()`), `num` a stack of `num`, `shape` an int or a tuple of ints.
pub(crate) fn num_or_shape(
    num: Option<isize>,
    shape: Option<&Bound<'_, PyAny>>,
    conjunction: &str,
) -> PyResult<Option<Vec<usize>>> {
    let size = |n: isize| {
        usize::try_from(n).map_err(|_| PyValueError::new_err("negative dimensions are not allowed"))
    };
    match (num, shape.filter(|s| !s.is_none())) {
        (Some(_), Some(_)) => Err(PyValueError::new_err(format!(
            "Only one of `num` {conjunction} `shape` can be specified."
        ))),
        (Some(n), None) => Ok(Some(vec![size(n)?])),
        (None, None) => Ok(None),
        (None, Some(s)) => {
            if let Ok(n) = s.extract::<isize>() {
                Ok(Some(vec![size(n)?]))
            } else if let Ok(t) = s.cast::<PyTuple>() {
                let dims: Vec<isize> = t.extract()?;
                dims.into_iter()
                    .map(size)
                    .collect::<PyResult<_>>()
                    .map(Some)
            } else {
                Err(PyValueError::new_err(
                    "`shape` must be an int or a tuple of ints or None.",
                ))
            }
        }
    }
}

// ---------------------------------------------------------------------------------------
// Reductions (`mean`)
// ---------------------------------------------------------------------------------------

/// The items of a batch grouped for a reduction over some axes (SciPy's `mean(weights,
/// axis)`): one group per index of the kept axes, in C order.
pub(crate) struct Groups {
    /// The batch shape of the result (`[]` when every axis is reduced).
    pub out_batch: Vec<usize>,
    /// The flat item indices, group after group.
    flat: Vec<usize>,
    /// Items per group.
    size: usize,
    /// The weights (broadcast to the batch), if any, by flat item index.
    pub weights: Option<Vec<f64>>,
}

impl Groups {
    /// Checks `weights` (≥ 0, broadcastable to `batch`) and `axis` (None, an int or a tuple
    /// of ints) with SciPy's messages, and groups the items.
    pub(crate) fn new(
        py: Python<'_>,
        batch: &[usize],
        weights: Option<&Bound<'_, PyAny>>,
        axis: Option<&Bound<'_, PyAny>>,
        transforms: bool,
    ) -> PyResult<Self> {
        let nd = batch.len();
        let axes: Vec<usize> = match axis {
            Some(a) if !a.is_none() => {
                let list: Vec<isize> = if let Ok(i) = a.extract::<isize>() {
                    vec![i]
                } else if let Ok(t) = a.cast::<PyTuple>() {
                    t.extract()?
                } else {
                    return Err(PyValueError::new_err(
                        "`axis` must be None, int, or tuple of ints.",
                    ));
                };
                let mut v = Vec::new();
                for i in list {
                    if i < -(nd as isize) || i >= nd as isize {
                        return Err(PyValueError::new_err(format!(
                            "axis {i} is out of bounds for shape {}.",
                            fmt_shape(batch)
                        )));
                    }
                    let j = i.rem_euclid(nd as isize) as usize;
                    if !v.contains(&j) {
                        v.push(j);
                    }
                }
                v.sort_unstable();
                v
            }
            _ => (0..nd).collect(),
        };
        let weights = match weights {
            Some(w) if !w.is_none() => Some(Self::weights(py, batch, w, transforms)?),
            _ => None,
        };
        let keep: Vec<usize> = (0..nd).filter(|a| !axes.contains(a)).collect();
        let out_batch: Vec<usize> = keep.iter().map(|&a| batch[a]).collect();
        let mut strides = vec![1usize; nd];
        for k in (0..nd.saturating_sub(1)).rev() {
            strides[k] = strides[k + 1] * batch[k + 1];
        }
        let order: Vec<usize> = keep.iter().chain(axes.iter()).copied().collect();
        let count: usize = batch.iter().product();
        let mut flat = Vec::with_capacity(count);
        let mut idx = vec![0usize; nd];
        for _ in 0..count {
            flat.push(order.iter().map(|&a| idx[a] * strides[a]).sum::<usize>());
            for &a in order.iter().rev() {
                idx[a] += 1;
                if idx[a] < batch[a] {
                    break;
                }
                idx[a] = 0;
            }
        }
        let size = axes.iter().map(|&a| batch[a]).product::<usize>().max(1);
        Ok(Self {
            out_batch,
            flat,
            size,
            weights,
        })
    }

    /// The weights broadcast to the batch, with SciPy's checks: for rotations 1-D for a
    /// 1-D batch, else broadcastable; for transforms (`transforms`) 1-D of the batch's
    /// length for a 1-D batch, else of exactly the batch's shape.
    fn weights(
        py: Python<'_>,
        batch: &[usize],
        w: &Bound<'_, PyAny>,
        transforms: bool,
    ) -> PyResult<Vec<f64>> {
        let wa = f64_array(w)?;
        let ws = shape_of(&wa);
        if data(&wa).iter().any(|&x| x < 0.0) {
            return Err(PyValueError::new_err("`weights` must be non-negative."));
        }
        if ws == batch {
            return Ok(data(&wa).to_vec());
        }
        if transforms {
            return Err(PyValueError::new_err(if batch.len() == 1 {
                format!(
                    "Expected `weights` to have number of values equal to number of \
                     transforms, got {} values and {} transforms.",
                    ws.iter().product::<usize>(),
                    batch[0]
                )
            } else {
                format!(
                    "Expected `weights` to match transform shape, got shape {} for {} \
                     transformations.",
                    fmt_shape(&ws),
                    fmt_shape(batch)
                )
            }));
        }
        if batch.len() == 1 && ws.len() != 1 {
            return Err(PyValueError::new_err(format!(
                "Expected `weights` to be 1 dimensional, got {}.",
                fmt_shape(&ws)
            )));
        }
        if batch.len() == 1 {
            return Err(PyValueError::new_err(format!(
                "Expected `weights` to have number of values equal to number of rotations, \
                 got {} values and {} rotations.",
                ws.iter().product::<usize>(),
                batch[0]
            )));
        }
        static BROADCAST: PyOnceLock<Py<PyAny>> = PyOnceLock::new();
        let b = BROADCAST
            .import(py, "numpy", "broadcast_to")?
            .call1((wa.as_any(), PyTuple::new(py, batch)?))
            .map_err(|_| {
                PyValueError::new_err(format!(
                    "Expected `weights` to be broadcastable to rotation shape, got shape {} \
                     for {} rotations.",
                    fmt_shape(&ws),
                    fmt_shape(batch)
                ))
            })?;
        Ok(data(&f64_array(&b)?).to_vec())
    }

    /// The flat item indices of each group.
    pub(crate) fn members(&self) -> impl Iterator<Item = &[usize]> {
        self.flat.chunks(self.size)
    }
}

// ---------------------------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------------------------

/// A `ValueError` for a posekit error on item `index` of a batch of `count` (the index is
/// left out for single items), in words close to SciPy's where SciPy has the same check.
pub(crate) fn value_error(e: Error, index: usize, count: usize) -> PyErr {
    let at = if count > 1 {
        format!(" (at index {index})")
    } else {
        String::new()
    };
    let msg = match e {
        Error::ZeroNorm => format!("Found zero norm quaternions in `quat`{at}."),
        Error::NotRightHanded { .. } => format!(
            "Non-positive determinant (left-handed or null coordinate frame) in rotation \
             matrix {index}."
        ),
        other => format!("{other}{at}"),
    };
    PyValueError::new_err(msg)
}

/// A `ValueError` with posekit's own message for `e`.
pub(crate) fn plain_error(e: Error) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The `TypeError` for an argument of the wrong class.
pub(crate) fn type_error(msg: impl Into<String>) -> PyErr {
    PyTypeError::new_err(msg.into())
}
