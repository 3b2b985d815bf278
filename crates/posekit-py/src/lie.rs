//! `posekit.so3` and `posekit.se3`: the Lie-group functions of SO(3) and SE(3) (posekit's
//! `so3::lie` and `se3::lie`, \[Sola18\]) on batches of numpy arrays.
//!
//! Every function takes arrays with any leading batch shape, `(..., 3)` / `(..., 6)`
//! tangents and `(..., 3, 3)` / `(..., 4, 4)` matrices, and returns float64 arrays of the same
//! batch shape (or a `Rotation` / `RigidTransform` of it). The SE(3) tangent is posekit's
//! `[ρ, φ]`, translation part first (SciPy's `exp_coords` are `[φ, ρ]`). Non-finite input
//! raises `ValueError` naming the (flat) index of the first bad item.
//!
//! Both modules come from one table: [`Group`] says what each group's items are and which
//! core function each entry calls, the generic functions below do the batch work once, and
//! [`lie_module!`] writes the eleven Python functions of a group from them.

use crate::batch_class::Stored;
use crate::convert::{
    broadcast_shapes, check_finite, data, data_mut, f64_array, fmt_shape, map_infallible,
    map_items, new_array, shape_of, try_map_broadcast, type_error, value_error, with_tail, Input,
    Source,
};
use crate::rigid::{finite_pose, pose, put_pose, RigidTransform};
use crate::rotation::{put_quat, quat, Rotation};
use crate::storage::Snapshot;
use numpy::PyArrayDyn;
use posekit::so3::lie as so3;
use posekit::{Error, Pose3, Quat, Vector3};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

// ---------------------------------------------------------------------------------------
// Arguments
// ---------------------------------------------------------------------------------------

/// A float64 array whose shape ends with `tail`, and its batch shape (the rest).
fn read_items<'py>(
    obj: &Bound<'py, PyAny>,
    tail: &[usize],
    name: &str,
) -> PyResult<(Input<'py>, Vec<usize>)> {
    let a = f64_array(obj)?;
    let shape = shape_of(&a);
    let k = tail.len();
    if shape.len() < k || shape[shape.len() - k..] != *tail {
        let want: Vec<String> = tail.iter().map(usize::to_string).collect();
        return Err(PyValueError::new_err(format!(
            "Expected `{name}` to have shape (..., {}), got {}.",
            want.join(", "),
            fmt_shape(&shape)
        )));
    }
    Ok((a, shape[..shape.len() - k].to_vec()))
}

/// `obj` as a `RigidTransform`, or a `TypeError` naming the argument.
pub(crate) fn transform_arg<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
    name: &str,
) -> PyResult<&'a Bound<'py, RigidTransform>> {
    class_arg(obj, name)
}

/// `obj` as a `T`, or a `TypeError` naming the argument.
fn class_arg<'a, 'py, T: Stored>(
    obj: &'a Bound<'py, PyAny>,
    name: &str,
) -> PyResult<&'a Bound<'py, T>> {
    obj.cast::<T>().map_err(|_| {
        type_error(format!(
            "Expected `{name}` to be a `{}` instance, got {}.",
            T::CLASS,
            type_name(obj)
        ))
    })
}

/// The type of `obj` as Python prints it.
pub(crate) fn type_name(obj: &Bound<'_, PyAny>) -> String {
    obj.get_type()
        .str()
        .map(|s| s.to_string())
        .unwrap_or_default()
}

/// The broadcast batch shape, or numpy's error.
fn broadcast(a: &[usize], b: &[usize]) -> PyResult<Vec<usize>> {
    broadcast_shapes(a, b).ok_or_else(|| {
        PyValueError::new_err(format!(
            "shape mismatch: batch shapes {} and {} cannot be broadcast to a single shape.",
            fmt_shape(a),
            fmt_shape(b)
        ))
    })
}

#[inline]
fn vec3(s: &[f64]) -> Vector3 {
    Vector3::new(s[0], s[1], s[2])
}

#[inline]
fn tau6(s: &[f64]) -> [f64; 6] {
    [s[0], s[1], s[2], s[3], s[4], s[5]]
}

/// Copies a row-major R×C matrix into an output item.
fn put_matrix<const R: usize, const C: usize>(m: &[[f64; C]; R], o: &mut [f64]) {
    o.copy_from_slice(m.as_flattened());
}

/// The error of an inverse Jacobian at its poles: θ at (or rounding-close to) 2πk.
const SINGULAR: Error = Error::Degenerate {
    what: "the inverse Jacobian is singular at rotation angles 2πk, k ≠ 0",
};

/// `Err(SINGULAR)` where the rotation angle θ = |φ| is within rounding of 2πk, k ≥ 1
/// (cot(θ/2) has a pole there: what the formula returns is rounding noise of size
/// 1/(θ − 2πk), e.g. −2.6e16 at θ = 2π), or where an entry is not finite.
fn check_singular(phi: Vector3, o: &[f64]) -> Result<(), Error> {
    let theta = phi.norm();
    let k = (theta / std::f64::consts::TAU).round();
    if k >= 1.0 && (theta - k * std::f64::consts::TAU).abs() <= 64.0 * f64::EPSILON * theta {
        return Err(SINGULAR);
    }
    if o.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(SINGULAR)
    }
}

/// `Err` unless the 3×3 block (row-major, row stride `stride`) is skew-symmetric to
/// rounding: |Mᵢⱼ + Mⱼᵢ| and |Mᵢᵢ| ≤ 64 ε max|M| (vee of anything else would silently drop
/// its symmetric part).
fn check_skew(m: &[f64], stride: usize) -> Result<(), Error> {
    let at = |i: usize, j: usize| m[i * stride + j];
    let scale = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| at(i, j).abs())
        .fold(0.0, f64::max);
    let tol = 64.0 * f64::EPSILON * scale;
    for i in 0..3 {
        for j in i..3 {
            if (at(i, j) + at(j, i)).abs() > tol {
                return Err(Error::Degenerate {
                    what: "the matrix is not skew-symmetric (M + Mᵀ ≠ 0): not the hat of a \
                           tangent vector",
                });
            }
        }
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// The table: what each group is
// ---------------------------------------------------------------------------------------

/// The four Jacobians of Exp.
#[derive(Clone, Copy)]
enum Jacobian {
    Right,
    Left,
    RightInv,
    LeftInv,
}

impl Jacobian {
    /// The inverses have poles (see [`check_singular`]).
    fn singular(self) -> bool {
        matches!(self, Jacobian::RightInv | Jacobian::LeftInv)
    }
}

/// A Lie group of the Python API: its class, item widths and the core function of each
/// table entry (every slice is one item, every output slice one output item).
trait Group {
    /// `Rotation` or `RigidTransform`.
    type Class: Stored;
    /// Tangent width (3, 6).
    const DOF: usize;
    /// The side of the hat matrix (3, 4).
    const HAT: usize;
    /// The tangent in messages.
    const TANGENT: &'static str;
    /// The Python name of the tangent argument.
    const TANGENT_ARG: &'static str;
    /// The Python name of the group-element argument.
    const ELEMENT_ARG: &'static str;
    /// Exp: tangent → stored item.
    fn exp(t: &[f64], o: &mut [f64]) -> Result<(), Error>;
    /// Log: stored item → tangent.
    fn log(x: &[f64], o: &mut [f64]);
    /// hat: tangent → matrix.
    fn hat(t: &[f64], o: &mut [f64]);
    /// vee: matrix → tangent (after checking the matrix's structure).
    fn vee(m: &[f64], o: &mut [f64]) -> Result<(), Error>;
    /// A Jacobian of Exp at a tangent, `(DOF, DOF)`.
    fn jacobian(j: Jacobian, t: &[f64], o: &mut [f64]);
    /// The rotation vector part φ of a tangent (for the poles of the inverses).
    fn phi(t: &[f64]) -> Vector3;
    /// The adjoint matrix `(DOF, DOF)` of a stored item.
    fn adjoint(x: &[f64], o: &mut [f64]);
    /// `x ∘ Exp(t)` as a stored item.
    fn rplus(x: &[f64], t: &[f64], o: &mut [f64]) -> Result<(), Error>;
    /// `Log(y⁻¹ ∘ x)`.
    fn rminus(x: &[f64], y: &[f64], o: &mut [f64]);
    /// An object over a fresh storage array.
    fn wrap(a: Bound<'_, PyArrayDyn<f64>>) -> Self::Class {
        Self::Class::from_storage(a)
    }
}

/// SO(3): `Rotation`, rotation vectors.
struct So3;

impl Group for So3 {
    type Class = Rotation;
    const DOF: usize = 3;
    const HAT: usize = 3;
    const TANGENT: &'static str = "rotation vector";
    const TANGENT_ARG: &'static str = "rotvec";
    const ELEMENT_ARG: &'static str = "rotation";
    fn exp(t: &[f64], o: &mut [f64]) -> Result<(), Error> {
        put_quat(Quat::exp(vec3(t)), o);
        Ok(())
    }
    fn log(x: &[f64], o: &mut [f64]) {
        let v = quat(x).log();
        o.copy_from_slice(&[v.x, v.y, v.z]);
    }
    fn hat(t: &[f64], o: &mut [f64]) {
        put_matrix(&so3::hat(vec3(t)), o);
    }
    fn vee(m: &[f64], o: &mut [f64]) -> Result<(), Error> {
        check_skew(m, 3)?;
        let v = so3::vee([[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]]);
        o.copy_from_slice(&[v.x, v.y, v.z]);
        Ok(())
    }
    fn jacobian(j: Jacobian, t: &[f64], o: &mut [f64]) {
        let f = match j {
            Jacobian::Right => so3::right_jacobian,
            Jacobian::Left => so3::left_jacobian,
            Jacobian::RightInv => so3::right_jacobian_inv,
            Jacobian::LeftInv => so3::left_jacobian_inv,
        };
        put_matrix(&f(vec3(t)), o);
    }
    fn phi(t: &[f64]) -> Vector3 {
        vec3(t)
    }
    fn adjoint(x: &[f64], o: &mut [f64]) {
        put_matrix(&quat(x).adjoint(), o);
    }
    fn rplus(x: &[f64], t: &[f64], o: &mut [f64]) -> Result<(), Error> {
        put_quat(quat(x).rplus(vec3(t)), o);
        Ok(())
    }
    fn rminus(x: &[f64], y: &[f64], o: &mut [f64]) {
        let v = quat(x).rminus(quat(y));
        o.copy_from_slice(&[v.x, v.y, v.z]);
    }
}

/// SE(3): `RigidTransform`, tangents `[ρ, φ]`.
struct Se3;

impl Group for Se3 {
    type Class = RigidTransform;
    const DOF: usize = 6;
    const HAT: usize = 4;
    const TANGENT: &'static str = "tangent";
    const TANGENT_ARG: &'static str = "tangent";
    const ELEMENT_ARG: &'static str = "transform";
    fn exp(t: &[f64], o: &mut [f64]) -> Result<(), Error> {
        put_pose(finite_pose(Pose3::exp(tau6(t)))?, o);
        Ok(())
    }
    fn log(x: &[f64], o: &mut [f64]) {
        o.copy_from_slice(&pose(x).log());
    }
    fn hat(t: &[f64], o: &mut [f64]) {
        put_matrix(&posekit::se3::hat(tau6(t)), o);
    }
    fn vee(m: &[f64], o: &mut [f64]) -> Result<(), Error> {
        check_skew(m, 4)?;
        if m[12..] != [0.0; 4] {
            return Err(Error::Degenerate {
                what: "the last row of a twist matrix must be [0, 0, 0, 0]",
            });
        }
        let rows = [
            [m[0], m[1], m[2], m[3]],
            [m[4], m[5], m[6], m[7]],
            [m[8], m[9], m[10], m[11]],
            [m[12], m[13], m[14], m[15]],
        ];
        o.copy_from_slice(&posekit::se3::vee(rows));
        Ok(())
    }
    fn jacobian(j: Jacobian, t: &[f64], o: &mut [f64]) {
        let f = match j {
            Jacobian::Right => <Pose3>::right_jacobian,
            Jacobian::Left => <Pose3>::left_jacobian,
            Jacobian::RightInv => <Pose3>::right_jacobian_inv,
            Jacobian::LeftInv => <Pose3>::left_jacobian_inv,
        };
        put_matrix(&f(tau6(t)), o);
    }
    fn phi(t: &[f64]) -> Vector3 {
        vec3(&t[3..])
    }
    fn adjoint(x: &[f64], o: &mut [f64]) {
        put_matrix(&pose(x).adjoint(), o);
    }
    fn rplus(x: &[f64], t: &[f64], o: &mut [f64]) -> Result<(), Error> {
        put_pose(finite_pose(pose(x).rplus(tau6(t)))?, o);
        Ok(())
    }
    fn rminus(x: &[f64], y: &[f64], o: &mut [f64]) {
        o.copy_from_slice(&pose(x).rminus(pose(y)));
    }
}

// ---------------------------------------------------------------------------------------
// The batch work, once for both groups
// ---------------------------------------------------------------------------------------

/// Tangents `(..., DOF)`, checked finite.
fn tangents<'py, G: Group>(obj: &Bound<'py, PyAny>) -> PyResult<(Input<'py>, Vec<usize>)> {
    let (a, batch) = read_items(obj, &[G::DOF], G::TANGENT_ARG)?;
    check_finite(data(&a), G::DOF, G::TANGENT)?;
    Ok((a, batch))
}

/// The items of a group-element argument.
fn elements<G: Group>(py: Python<'_>, obj: &Bound<'_, PyAny>, name: &str) -> PyResult<Snapshot> {
    Ok(class_arg::<G::Class>(obj, name)?.get().snapshot(py))
}

/// Runs a fallible map from `(..., iw)` items to a new array of `batch + tail`.
fn map_new<'a, 'py, F>(
    py: Python<'py>,
    input: impl Into<Source<'a>>,
    iw: usize,
    batch: &[usize],
    tail: &[usize],
    f: F,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>>
where
    F: Fn(&[f64], &mut [f64]) -> Result<(), Error> + Sync + Send,
{
    let mut out = new_array(py, &with_tail(batch, tail));
    let count = batch.iter().product();
    map_items(py, input, iw, data_mut(&mut out), tail.iter().product(), f)
        .map_err(|(i, e)| value_error(e, i, count))?;
    Ok(out)
}

/// An infallible map from the items of an element snapshot to `batch + tail`.
fn map_elements<'py>(
    py: Python<'py>,
    s: &Snapshot,
    tail: &[usize],
    f: impl Fn(&[f64], &mut [f64]) + Sync + Send,
) -> Bound<'py, PyArrayDyn<f64>> {
    let w = s.shape()[s.shape().len() - 1];
    let mut out = new_array(py, &with_tail(s.batch(), tail));
    map_infallible(py, s, w, data_mut(&mut out), tail.iter().product(), f);
    out
}

fn exp<G: Group>(py: Python<'_>, tangent: &Bound<'_, PyAny>) -> PyResult<G::Class> {
    let (a, batch) = tangents::<G>(tangent)?;
    let w = G::Class::WIDTH;
    Ok(G::wrap(map_new(
        py,
        data(&a),
        G::DOF,
        &batch,
        &[w],
        G::exp,
    )?))
}

fn log<'py, G: Group>(
    py: Python<'py>,
    element: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let s = elements::<G>(py, element, G::ELEMENT_ARG)?;
    Ok(map_elements(py, &s, &[G::DOF], G::log))
}

fn hat<'py, G: Group>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = tangents::<G>(tangent)?;
    map_new(py, &a, G::DOF, &batch, &[G::HAT, G::HAT], |x, o| {
        G::hat(x, o);
        Ok(())
    })
}

fn vee<'py, G: Group>(
    py: Python<'py>,
    matrix: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = read_items(matrix, &[G::HAT, G::HAT], "matrix")?;
    check_finite(data(&a), G::HAT * G::HAT, "matrix")?;
    map_new(py, &a, G::HAT * G::HAT, &batch, &[G::DOF], G::vee)
}

fn jacobian<'py, G: Group>(
    py: Python<'py>,
    tangent: &Bound<'py, PyAny>,
    which: Jacobian,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (a, batch) = tangents::<G>(tangent)?;
    map_new(py, &a, G::DOF, &batch, &[G::DOF, G::DOF], |x, o| {
        G::jacobian(which, x, o);
        if which.singular() {
            check_singular(G::phi(x), o)
        } else {
            Ok(())
        }
    })
}

fn adjoint<'py, G: Group>(
    py: Python<'py>,
    element: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let s = elements::<G>(py, element, G::ELEMENT_ARG)?;
    Ok(map_elements(py, &s, &[G::DOF, G::DOF], G::adjoint))
}

fn rplus<G: Group>(
    py: Python<'_>,
    element: &Bound<'_, PyAny>,
    tangent: &Bound<'_, PyAny>,
) -> PyResult<G::Class> {
    let s = elements::<G>(py, element, G::ELEMENT_ARG)?;
    let (a, tb) = tangents::<G>(tangent)?;
    let batch = broadcast(s.batch(), &tb)?;
    let w = G::Class::WIDTH;
    let mut out = new_array(py, &with_tail(&batch, &[w]));
    let count = batch.iter().product();
    try_map_broadcast(
        py,
        (&s, s.batch(), w),
        (data(&a), &tb, G::DOF),
        data_mut(&mut out),
        &batch,
        w,
        G::rplus,
    )
    .map_err(|(i, e)| value_error(e, i, count))?;
    Ok(G::wrap(out))
}

fn rminus<'py, G: Group>(
    py: Python<'py>,
    a: &Bound<'py, PyAny>,
    b: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let (sa, sb) = (elements::<G>(py, a, "a")?, elements::<G>(py, b, "b")?);
    let batch = broadcast(sa.batch(), sb.batch())?;
    let w = G::Class::WIDTH;
    let mut out = new_array(py, &with_tail(&batch, &[G::DOF]));
    let r = try_map_broadcast::<std::convert::Infallible, _>(
        py,
        (&sa, sa.batch(), w),
        (&sb, sb.batch(), w),
        data_mut(&mut out),
        &batch,
        G::DOF,
        |x, y, o| {
            G::rminus(x, y, o);
            Ok(())
        },
    );
    if let Err((_, never)) = r {
        match never {}
    }
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// The Python functions of a group, from the table
// ---------------------------------------------------------------------------------------

/// The submodule `_posekit.$name` of group `$G`: eleven `#[pyfunction]`s, each calling the
/// generic function of the same name; `$tan` and `$el` are the Python names of the tangent
/// and element arguments (the stubs `so3.pyi` / `se3.pyi` document each function).
macro_rules! lie_module {
    ($module:ident, $G:ty, $name:literal, $tan:ident, $el:ident) => {
        mod $module {
            use super::{$G, Group, Jacobian};
            use numpy::PyArrayDyn;
            use pyo3::prelude::*;
            type G = $G;
            type Class = <$G as Group>::Class;
            type Array<'py> = PyResult<Bound<'py, PyArrayDyn<f64>>>;

            #[doc = concat!("`", $name, ".exp`: the group elements Exp(τ) of tangents.")]
            #[pyfunction]
            fn exp(py: Python<'_>, $tan: &Bound<'_, PyAny>) -> PyResult<Class> {
                super::exp::<G>(py, $tan)
            }

            #[doc = concat!("`", $name, ".log`: the tangents Log(X) of group elements.")]
            #[pyfunction]
            fn log<'py>(py: Python<'py>, $el: &Bound<'py, PyAny>) -> Array<'py> {
                super::log::<G>(py, $el)
            }

            #[doc = concat!("`", $name, ".hat`: the Lie-algebra matrices of tangents.")]
            #[pyfunction]
            fn hat<'py>(py: Python<'py>, $tan: &Bound<'py, PyAny>) -> Array<'py> {
                super::hat::<G>(py, $tan)
            }

            #[doc = concat!("`", $name, ".vee`: the tangents of Lie-algebra matrices.")]
            #[pyfunction]
            fn vee<'py>(py: Python<'py>, matrix: &Bound<'py, PyAny>) -> Array<'py> {
                super::vee::<G>(py, matrix)
            }

            #[doc = concat!("`", $name, ".right_jacobian`: Jr(τ).")]
            #[pyfunction]
            fn right_jacobian<'py>(py: Python<'py>, $tan: &Bound<'py, PyAny>) -> Array<'py> {
                super::jacobian::<G>(py, $tan, Jacobian::Right)
            }

            #[doc = concat!("`", $name, ".left_jacobian`: Jl(τ).")]
            #[pyfunction]
            fn left_jacobian<'py>(py: Python<'py>, $tan: &Bound<'py, PyAny>) -> Array<'py> {
                super::jacobian::<G>(py, $tan, Jacobian::Left)
            }

            #[doc = concat!("`", $name, ".right_jacobian_inv`: Jr⁻¹(τ) (singular at |φ| = 2πk).")]
            #[pyfunction]
            fn right_jacobian_inv<'py>(py: Python<'py>, $tan: &Bound<'py, PyAny>) -> Array<'py> {
                super::jacobian::<G>(py, $tan, Jacobian::RightInv)
            }

            #[doc = concat!("`", $name, ".left_jacobian_inv`: Jl⁻¹(τ) (singular at |φ| = 2πk).")]
            #[pyfunction]
            fn left_jacobian_inv<'py>(py: Python<'py>, $tan: &Bound<'py, PyAny>) -> Array<'py> {
                super::jacobian::<G>(py, $tan, Jacobian::LeftInv)
            }

            #[doc = concat!("`", $name, ".adjoint`: Ad(X).")]
            #[pyfunction]
            fn adjoint<'py>(py: Python<'py>, $el: &Bound<'py, PyAny>) -> Array<'py> {
                super::adjoint::<G>(py, $el)
            }

            #[doc = concat!("`", $name, ".rplus`: X ∘ Exp(τ) (batch shapes broadcast).")]
            #[pyfunction]
            fn rplus(
                py: Python<'_>,
                $el: &Bound<'_, PyAny>,
                $tan: &Bound<'_, PyAny>,
            ) -> PyResult<Class> {
                super::rplus::<G>(py, $el, $tan)
            }

            #[doc = concat!("`", $name, ".rminus`: a ⊖ b = Log(b⁻¹ ∘ a) (batch shapes broadcast).")]
            #[pyfunction]
            fn rminus<'py>(
                py: Python<'py>,
                a: &Bound<'py, PyAny>,
                b: &Bound<'py, PyAny>,
            ) -> Array<'py> {
                super::rminus::<G>(py, a, b)
            }

            /// Adds the submodule to `parent`.
            pub(super) fn register(parent: &Bound<'_, PyModule>) -> PyResult<()> {
                let m = PyModule::new(parent.py(), $name)?;
                m.add_function(wrap_pyfunction!(exp, &m)?)?;
                m.add_function(wrap_pyfunction!(log, &m)?)?;
                m.add_function(wrap_pyfunction!(hat, &m)?)?;
                m.add_function(wrap_pyfunction!(vee, &m)?)?;
                m.add_function(wrap_pyfunction!(right_jacobian, &m)?)?;
                m.add_function(wrap_pyfunction!(left_jacobian, &m)?)?;
                m.add_function(wrap_pyfunction!(right_jacobian_inv, &m)?)?;
                m.add_function(wrap_pyfunction!(left_jacobian_inv, &m)?)?;
                m.add_function(wrap_pyfunction!(adjoint, &m)?)?;
                m.add_function(wrap_pyfunction!(rplus, &m)?)?;
                m.add_function(wrap_pyfunction!(rminus, &m)?)?;
                parent.add_submodule(&m)
            }
        }
    };
}

lie_module!(so3_functions, So3, "so3", rotvec, rotation);
lie_module!(se3_functions, Se3, "se3", tangent, transform);

/// The submodules `_posekit.so3` and `_posekit.se3` (re-exported as `posekit.so3` and
/// `posekit.se3` by the pure-Python modules of those names).
pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    so3_functions::register(m)?;
    se3_functions::register(m)
}
