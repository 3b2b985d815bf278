//! Python bindings of posekit (`import posekit`): SciPy 1.17's `Rotation`, `Slerp`,
//! `RotationSpline` and `RigidTransform` on posekit's exact conversions, batch loops with
//! the GIL released and spread over rayon's pool.
//!
//! | file | Python |
//! |---|---|
//! | `rotation.rs` | `posekit.Rotation` |
//! | `slerp.rs` | `posekit.Slerp` |
//! | `spline.rs` | `posekit.RotationSpline` |
//! | `rigid.rs` | `posekit.RigidTransform` |
//! | `lie.rs` | `posekit.so3`, `posekit.se3`: Exp/Log, hat/vee, Jacobians, adjoint, ⊕/⊖ |
//! | `camera.rs` | `posekit.camera`: `Intrinsics`, `BrownConrady`, `KannalaBrandt`, `Camera` |
//! | `pgo.rs` | `posekit.pgo`: g2o pose graphs, `optimize`, `evaluate` |
//! | `davenport.rs` | Davenport angles for `Rotation.from_davenport` / `as_davenport` |
//! | `convert.rs` | arrays in (read safely) and out, shapes, broadcasting, the batch loop, errors |
//! | `storage.rs` | the copy-on-write snapshots `Rotation` and `RigidTransform` store |
//! | `batch_class.rs` | what those two share: indexing, iteration, `len`, `repr`, pickling, copies |

mod batch_class;
mod camera;
mod convert;
mod davenport;
mod lie;
mod pgo;
mod rigid;
mod rotation;
mod slerp;
mod spline;
mod storage;
mod traj;

use pyo3::prelude::*;

/// The compiled part of posekit; import `posekit` instead.
///
/// `gil_used = false`: safe without the GIL (free-threaded CPython 3.13t/3.14t) because
/// every class is frozen (no PyO3 borrow flags) and its mutable state — the items of
/// `Rotation` and `RigidTransform` — sits behind a mutex as copy-on-write snapshots
/// (`storage.rs`); input arrays are read only when no other code can reach them, or through
/// an atomic copy (`convert::f64_array`); the rest is immutable Rust data and `PyOnceLock`s.
#[pymodule(gil_used = false)]
fn _posekit(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<rotation::Rotation>()?;
    m.add_class::<slerp::Slerp>()?;
    m.add_class::<spline::RotationSpline>()?;
    m.add_class::<rigid::RigidTransform>()?;
    lie::register(m)?;
    camera::register(m)?;
    pgo::register(m)?;
    traj::register(m)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
