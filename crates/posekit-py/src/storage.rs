//! The storage of `Rotation` and `RigidTransform`: snapshots that readers share and writers
//! replace (copy-on-write), so that any number of threads can read an object while another
//! writes it (`r[i] = ...`), as with SciPy, with no borrow error and no data race, with or
//! without the GIL.
//!
//! A reader takes a [`Snapshot`] (an `Arc` clone under a mutex held for a few nanoseconds)
//! and works on it with the GIL released; the items of a snapshot are never written again.
//! A writer changes the items in place when no snapshot of them is alive, and otherwise
//! builds new items and swaps them in, so readers that started before see the old ones.
//!
//! `Rotation(quat, normalize=False, copy=False)` shares the caller's array, as SciPy does:
//! the storage is then [`State::Shared`], and every snapshot is a fresh copy of that
//! array read with atomic loads (the caller may be writing it from another thread; a plain
//! read would be a data race, undefined behaviour in Rust).

use crate::convert::{atomic_copy, atomic_store, new_array};
use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::sync::MutexExt;
use std::sync::{Arc, Mutex, MutexGuard};

/// Items no one writes any more: a private numpy array and its shape.
pub(crate) struct Items {
    /// Owns the memory (private: never handed to Python uncopied).
    _owner: Py<PyArrayDyn<f64>>,
    ptr: *const f64,
    len: usize,
    shape: Box<[usize]>,
    /// How many trailing axes make one item (1 for `(..., 4)`).
    item_axes: usize,
}

// SAFETY: the array behind `ptr` is owned by `_owner`, private to this crate, and never
// written while more than one reference to the `Items` exists (see `Storage::write`); the
// shape is plain data.
unsafe impl Send for Items {}
// SAFETY: as for `Send`: shared references only read.
unsafe impl Sync for Items {}

impl Items {
    /// Takes a C-contiguous array that nothing else references (fresh from `new_array`).
    fn new(a: Bound<'_, PyArrayDyn<f64>>, item_axes: usize) -> Self {
        let shape: Box<[usize]> = a.shape().into();
        let len = a.len();
        let ptr = a.data().cast_const();
        Self {
            _owner: a.unbind(),
            ptr,
            len,
            shape,
            item_axes,
        }
    }

    /// The items, flat.
    pub(crate) fn data(&self) -> &[f64] {
        if self.len == 0 {
            return &[];
        }
        // SAFETY: `ptr` points to `len` initialised f64 of the owned array, alive as long as
        // `self`; nothing writes them while this shared borrow lives (see `Storage::write`).
        unsafe { std::slice::from_raw_parts(self.ptr, self.len) }
    }

    /// The full shape (batch + item axes).
    pub(crate) fn shape(&self) -> &[usize] {
        &self.shape
    }

    /// The batch shape (`[]` for a single item).
    pub(crate) fn batch(&self) -> &[usize] {
        &self.shape[..self.shape.len() - self.item_axes]
    }

    /// True for a single item (no batch axes).
    pub(crate) fn is_single(&self) -> bool {
        self.shape.len() == self.item_axes
    }

    /// The batch shape, `[1]` for a single item (SciPy broadcasts a single item as one).
    pub(crate) fn batch_or_one(&self) -> Vec<usize> {
        if self.is_single() {
            vec![1]
        } else {
            self.batch().to_vec()
        }
    }
}

/// What readers get: items that stay as they are while the reader holds them.
pub(crate) type Snapshot = Arc<Items>;

/// The current items of an object.
enum State {
    /// This object's own items.
    Own(Snapshot),
    /// The caller's array, shared (`copy=False`): read afresh at every snapshot.
    Shared {
        array: Py<PyArrayDyn<f64>>,
        item_axes: usize,
    },
}

/// A class's storage: see the module documentation.
pub(crate) struct Storage {
    state: Mutex<State>,
}

impl Storage {
    /// Storage over a fresh array (C-contiguous, referenced by nothing else).
    pub(crate) fn own(a: Bound<'_, PyArrayDyn<f64>>, item_axes: usize) -> Self {
        Self {
            state: Mutex::new(State::Own(Arc::new(Items::new(a, item_axes)))),
        }
    }

    /// Storage that shares the caller's array (C-contiguous, aligned float64).
    pub(crate) fn shared(a: Bound<'_, PyArrayDyn<f64>>, item_axes: usize) -> Self {
        Self {
            state: Mutex::new(State::Shared {
                array: a.unbind(),
                item_axes,
            }),
        }
    }

    fn lock(&self, py: Python<'_>) -> MutexGuard<'_, State> {
        // Nothing panics while the lock is held: a poisoned lock still holds valid state.
        self.state
            .lock_py_attached(py)
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The current items.
    pub(crate) fn snapshot(&self, py: Python<'_>) -> Snapshot {
        let (array, item_axes) = match &*self.lock(py) {
            State::Own(s) => return s.clone(),
            State::Shared { array, item_axes } => (array.clone_ref(py), *item_axes),
        };
        let a = array.bind(py);
        let out = new_array(py, a.shape());
        atomic_copy(py, a, &out);
        Arc::new(Items::new(out, item_axes))
    }

    /// The caller's array, if the storage shares one (for `copy=False` round trips).
    pub(crate) fn shared_array<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArrayDyn<f64>>> {
        match &*self.lock(py) {
            State::Own(_) => None,
            State::Shared { array, .. } => Some(array.bind(py).clone()),
        }
    }

    /// Writes `items` (of width `w`) at the flat item positions `flat` (`obj[i] = value`):
    /// in place when no reader holds the current items, else into a copy swapped in
    /// afterwards (readers keep what they have); into the caller's array when shared.
    pub(crate) fn write(&self, py: Python<'_>, w: usize, flat: &[usize], items: &[f64]) {
        loop {
            let current = {
                let mut state = self.lock(py);
                match &mut *state {
                    State::Shared { array, .. } => {
                        let a = array.bind(py);
                        for (src, &i) in items.chunks_exact(w).zip(flat) {
                            atomic_store(a, w * i, src);
                        }
                        return;
                    }
                    State::Own(s) => {
                        if let Some(own) = Arc::get_mut(s) {
                            // SAFETY: the only reference to these items (no snapshot is
                            // alive, and new ones are taken under the lock held here); the
                            // array is this crate's own, created writable.
                            let data = unsafe {
                                std::slice::from_raw_parts_mut(own.ptr.cast_mut(), own.len)
                            };
                            crate::convert::scatter(data, w, flat, items);
                            return;
                        }
                        s.clone()
                    }
                }
            };
            // Copy-on-write, with the lock released while numpy allocates.
            let mut fresh = new_array(py, current.shape());
            let dst = crate::convert::data_mut(&mut fresh);
            dst.copy_from_slice(current.data());
            crate::convert::scatter(dst, w, flat, items);
            let replacement = Arc::new(Items::new(fresh, current.item_axes));
            let mut state = self.lock(py);
            if let State::Own(s) = &mut *state {
                if Arc::ptr_eq(s, &current) {
                    *s = replacement;
                    return;
                }
            }
            // another writer was first: apply this write on top of its result
        }
    }
}

impl std::ops::Deref for Items {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        self.data()
    }
}

impl<'a> From<&'a Snapshot> for crate::convert::Source<'a> {
    fn from(s: &'a Snapshot) -> Self {
        crate::convert::Source::Slice(s.data())
    }
}
