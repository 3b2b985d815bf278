//! [bytemuck](https://docs.rs/bytemuck)'s `Pod` and `Zeroable` for the plain value types
//! (feature `bytemuck`): a slice of them is a slice of scalars, viewed without copying.
//!
//! | type (`T` = `f32`, `f64`) | viewed as | layout |
//! |---|---|---|
//! | [`Quat<T>`], [`Rotation<A, B, T>`](crate::frames::Rotation) | `[T; 4]` | `[x, y, z, w]`, scalar last |
//! | [`Rot3<T>`] | `[[T; 3]; 3]` | rows |
//! | [`Pose3<A, B, T>`] | `[T; 7]` | `[qx, qy, qz, qw, tx, ty, tz]` |
//! | [`Rot2<T>`] | `[T; 2]` | `[cos, sin]` |
//! | [`Pose2<A, B, T>`] | `[T; 4]` | `[cos, sin, tx, ty]` |
//! | [`SixD<T>`] | `[T; 6]` | the two columns |
//! | [`Vector3<T>`], [`Point3<F, T>`](crate::frames::Point3) | `[T; 3]` | `[x, y, z]` |
//! | [`Vector2<T>`], [`Point2<F, T>`](crate::frames::Point2) | `[T; 2]` | `[x, y]` |
//!
//! The types are `#[repr(C)]` with fields of the scalar only (frames are zero-sized
//! markers), so there is no padding; the layouts above are checked at compile time (size,
//! alignment and the position of every component, below).
//!
//! Viewing posekit values as scalars is always sound and keeps every invariant. The other way,
//! `bytemuck::cast_slice::<[f64; 4], Quat<f64>>` trusts the data as
//! [`Quat::from_xyzw_unchecked`] does (and `Zeroable`'s all-zero value is not a rotation: it
//! is for buffers only). [`quats_from_arrays`] and [`rot3s_from_arrays`] check every item
//! instead, still without copying; data that needs normalising is copied through
//! [`Quat::from_array`]. [`batch`] runs the [`crate::batch`] kernels on slices of posekit
//! types.
//!
//! ```
//! use posekit::{Quat, Vector3};
//! let quats = [Quat::IDENTITY, Quat::from_rotvec(Vector3::new(0.0, 0.0, 1.0))?];
//! let arrays: &[[f64; 4]] = bytemuck::cast_slice(&quats);
//! assert_eq!(arrays[1], quats[1].to_array());
//! assert!(core::ptr::eq(arrays.as_ptr().cast(), quats.as_ptr())); // no copy
//! let flat: &[f64] = bytemuck::cast_slice(&quats);
//! assert_eq!(flat.len(), 8);
//! // Back, checked:
//! let back = posekit::interop::bytemuck::quats_from_arrays(arrays).unwrap();
//! assert!(core::ptr::eq(back.as_ptr(), quats.as_ptr()));
//! # Ok::<(), posekit::Error>(())
//! ```

use super::checked::{rounding_level, unit_deviation};
use crate::frames::{Any, Point2, Point3, Rotation};
use crate::{Error, Pose2, Pose3, Quat, Real, Rot2, Rot3, SixD, Vector2, Vector3};
use ::bytemuck::{Pod, Zeroable};
use core::mem::{align_of, size_of, transmute};

/// `Pod` and `Zeroable` for every type, for `f32` and `f64`, with the layout checks.
macro_rules! pod {
    ($t:ty) => {
        // SAFETY (every impl below): `#[repr(C)]` structs whose fields are `$t`, `repr(C)`
        // structs of `$t`, or zero-sized `PhantomData` markers; the sizes are asserted below
        // to be exactly the scalars', so there is no padding. Every bit pattern, all-zero
        // included, is a valid `$t`, hence a valid value of each type (whose invariants,
        // like a unit norm, are not memory safety: see the module's docs).
        unsafe impl Zeroable for Quat<$t> {}
        unsafe impl Pod for Quat<$t> {}
        unsafe impl Zeroable for Rot3<$t> {}
        unsafe impl Pod for Rot3<$t> {}
        unsafe impl Zeroable for Rot2<$t> {}
        unsafe impl Pod for Rot2<$t> {}
        unsafe impl Zeroable for SixD<$t> {}
        unsafe impl Pod for SixD<$t> {}
        unsafe impl Zeroable for Vector3<$t> {}
        unsafe impl Pod for Vector3<$t> {}
        unsafe impl Zeroable for Vector2<$t> {}
        unsafe impl Pod for Vector2<$t> {}
        unsafe impl<A: 'static, B: 'static> Zeroable for Pose3<A, B, $t> {}
        unsafe impl<A: 'static, B: 'static> Pod for Pose3<A, B, $t> {}
        unsafe impl<A: 'static, B: 'static> Zeroable for Pose2<A, B, $t> {}
        unsafe impl<A: 'static, B: 'static> Pod for Pose2<A, B, $t> {}
        unsafe impl<A: 'static, B: 'static> Zeroable for Rotation<A, B, $t> {}
        unsafe impl<A: 'static, B: 'static> Pod for Rotation<A, B, $t> {}
        unsafe impl<F: 'static> Zeroable for Point3<F, $t> {}
        unsafe impl<F: 'static> Pod for Point3<F, $t> {}
        unsafe impl<F: 'static> Zeroable for Point2<F, $t> {}
        unsafe impl<F: 'static> Pod for Point2<F, $t> {}

        // The layouts of the table, at compile time: no padding, the scalar's alignment
        // (the frame markers are `PhantomData<fn() -> _>`, zero-sized with alignment 1 for
        // every frame, so `Any` stands for all), and each component where the table says.
        const _: () = {
            const fn same_layout<X, const N: usize>() -> bool {
                size_of::<X>() == N * size_of::<$t>() && align_of::<X>() == align_of::<$t>()
            }
            assert!(same_layout::<Quat<$t>, 4>());
            assert!(same_layout::<Rot3<$t>, 9>());
            assert!(same_layout::<Rot2<$t>, 2>());
            assert!(same_layout::<SixD<$t>, 6>());
            assert!(same_layout::<Vector3<$t>, 3>());
            assert!(same_layout::<Vector2<$t>, 2>());
            assert!(same_layout::<Pose3<Any, Any, $t>, 7>());
            assert!(same_layout::<Pose2<Any, Any, $t>, 4>());
            assert!(same_layout::<Rotation<Any, Any, $t>, 4>());
            assert!(same_layout::<Point3<Any, $t>, 3>());
            assert!(same_layout::<Point2<Any, $t>, 2>());

            const fn is_iota<const N: usize>(a: [$t; N]) -> bool {
                let mut i = 0;
                while i < N {
                    if a[i] != (i + 1) as $t {
                        return false;
                    }
                    i += 1;
                }
                true
            }
            let v3 = Vector3::new(1.0, 2.0, 3.0);
            let v2 = Vector2::new(1.0, 2.0);
            let q = Quat::from_xyzw_unchecked(1.0, 2.0, 3.0, 4.0);
            let r2 = Rot2::from_cos_sin_unchecked(1.0, 2.0);
            // SAFETY: the sizes are equal (asserted above; transmute checks it again) and
            // every field is a `$t`.
            unsafe {
                assert!(is_iota(transmute::<Quat<$t>, [$t; 4]>(q)));
                assert!(is_iota(transmute::<Rotation<Any, Any, $t>, [$t; 4]>(
                    Rotation::from_quat(q)
                )));
                assert!(is_iota(transmute::<Rot3<$t>, [$t; 9]>(
                    Rot3::from_rows_unchecked([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]])
                )));
                assert!(is_iota(transmute::<Rot2<$t>, [$t; 2]>(r2)));
                assert!(is_iota(transmute::<SixD<$t>, [$t; 6]>(SixD::new(
                    v3,
                    Vector3::new(4.0, 5.0, 6.0)
                ))));
                assert!(is_iota(transmute::<Vector3<$t>, [$t; 3]>(v3)));
                assert!(is_iota(transmute::<Vector2<$t>, [$t; 2]>(v2)));
                assert!(is_iota(transmute::<Point3<Any, $t>, [$t; 3]>(
                    Point3::from_coords(v3)
                )));
                assert!(is_iota(transmute::<Point2<Any, $t>, [$t; 2]>(
                    Point2::from_coords(v2)
                )));
                assert!(is_iota(transmute::<Pose3<Any, Any, $t>, [$t; 7]>(
                    Pose3::from_parts(q, Vector3::new(5.0, 6.0, 7.0))
                )));
                assert!(is_iota(transmute::<Pose2<Any, Any, $t>, [$t; 4]>(
                    Pose2::from_parts(r2, Vector2::new(3.0, 4.0))
                )));
            }
        };
    };
}

pod!(f32);
pod!(f64);

/// The quaternions `[x, y, z, w]` of `arrays` as [`Quat`]s, without copying, after checking
/// that each is unit to rounding (|‖q‖² − 1| ≤ 16 ε).
///
/// # Errors
/// The first bad item's index and [`Error::NonFinite`] or [`Error::NotUnit`] (whose tolerance
/// is 16 ε: a view cannot normalise; copy such data through [`Quat::from_array`]).
///
/// ```
/// use posekit::interop::bytemuck::quats_from_arrays;
/// use posekit::Error;
/// let h = 0.5_f64.sqrt();
/// let arrays = [[0.0, 0.0, h, h], [0.0, 0.0, 0.0, 1.0]];
/// let quats = quats_from_arrays(&arrays).unwrap();
/// assert_eq!(quats[0].angle(), std::f64::consts::FRAC_PI_2);
/// let bad = [[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 1.001]];
/// assert!(matches!(quats_from_arrays(&bad), Err((1, Error::NotUnit { .. }))));
/// ```
pub fn quats_from_arrays<T: Real + Pod>(arrays: &[[T; 4]]) -> Result<&[Quat<T>], (usize, Error)>
where
    Quat<T>: Pod,
{
    for (i, q) in arrays.iter().enumerate() {
        let deviation = unit_deviation(q, "quaternion").map_err(|e| (i, e))?;
        if deviation > rounding_level::<T>() {
            return Err((
                i,
                Error::NotUnit {
                    what: "quaternion",
                    deviation: deviation.to_f64(),
                    tolerance: rounding_level::<T>().to_f64(),
                },
            ));
        }
    }
    Ok(::bytemuck::cast_slice(arrays))
}

/// The matrices (rows) of `arrays` as [`Rot3`]s, without copying, after checking that each
/// is a rotation to rounding (max |(MᵀM − I)ᵢⱼ| ≤ 16 ε, det > 0).
///
/// # Errors
/// The first bad item's index and [`Error::NonFinite`], [`Error::NotRightHanded`] or
/// [`Error::NotOrthonormal`] (tolerance 16 ε; copy noisier data through
/// [`Rot3::from_rows`]).
///
/// ```
/// use posekit::interop::bytemuck::rot3s_from_arrays;
/// let arrays = [[[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]];
/// let rots = rot3s_from_arrays(&arrays).unwrap();
/// assert_eq!(rots[0].to_quat().angle(), std::f64::consts::FRAC_PI_2);
/// let flip = [[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]];
/// assert!(rot3s_from_arrays(&flip).is_err());
/// ```
pub fn rot3s_from_arrays<T: Real + Pod>(
    arrays: &[[[T; 3]; 3]],
) -> Result<&[Rot3<T>], (usize, Error)>
where
    Rot3<T>: Pod,
{
    for (i, m) in arrays.iter().enumerate() {
        let r = Rot3::from_rows_unchecked(*m);
        let fail = |e| Err((i, e));
        if !m.iter().flatten().all(|v| v.is_finite()) {
            return fail(Error::NonFinite {
                what: "rotation matrix",
            });
        }
        let determinant = r.determinant();
        if determinant <= T::ZERO {
            return fail(Error::NotRightHanded {
                determinant: determinant.to_f64(),
            });
        }
        let deviation = r.orthonormality_error();
        if deviation > rounding_level::<T>() {
            return fail(Error::NotOrthonormal {
                deviation: deviation.to_f64(),
                tolerance: rounding_level::<T>().to_f64(),
            });
        }
    }
    Ok(::bytemuck::cast_slice(arrays))
}

/// The [`crate::batch`] kernels on slices of posekit types (with `std`, as the kernels).
///
/// Thin entry points: each views its slices as the flat `f64` arrays of the kernel it calls
/// (no copy) and checks that input and output have the same number of items, which the flat
/// kernels leave to the caller. Results, accuracy and errors are the kernels'.
///
/// | function | input | output | kernel |
/// |---|---|---|---|
/// | [`quat_to_euler`](batch::quat_to_euler) | `&[Quat]` | `&mut [[f64; 3]]` | [`crate::batch::quat_to_euler`] |
/// | [`quat_to_rotvec`](batch::quat_to_rotvec) | `&[Quat]` | `&mut [Vector3]` | [`crate::batch::quat_to_rotvec`] |
/// | [`quat_angle`](batch::quat_angle) | `&[Quat]` | `&mut [f64]` | [`crate::batch::quat_angle`] |
/// | [`rot3_to_quat`](batch::rot3_to_quat) | `&[Rot3]` | `&mut [Quat]` | [`crate::batch::matrix_to_quat`] without validation |
/// | [`matrix_to_quat`](batch::matrix_to_quat) | `&[[[f64; 3]; 3]]` (rows) | `&mut [Quat]` | [`crate::batch::matrix_to_quat`] with validation |
/// | [`euler_to_quat`](batch::euler_to_quat) | `&[[f64; 3]]` | `&mut [Quat]` | [`crate::batch::euler_to_quat`] |
/// | [`slerp_eval`](batch::slerp_eval) | `&[f64]` (times) | `&mut [Quat]` | [`crate::batch::slerp_eval`] |
#[cfg(feature = "std")]
pub mod batch {
    use crate::batch::{self as flat, Kernel};
    use crate::interp::Slerp;
    use crate::{Error, EulerSeq, Quat, Rot3, Vector3};
    use ::bytemuck::{cast_slice, cast_slice_mut};

    /// [`Error::WrongLength`] unless `input` and `output` have as many items.
    fn same_len(input: usize, output: usize) -> Result<(), Error> {
        if input == output {
            Ok(())
        } else {
            Err(Error::WrongLength {
                expected: input,
                found: output,
            })
        }
    }

    /// As [`same_len`], for the kernels whose errors carry an item index: a length mismatch
    /// is reported at the first item without a partner.
    fn same_len_at(input: usize, output: usize) -> Result<(), (usize, Error)> {
        same_len(input, output).map_err(|e| (input.min(output), e))
    }

    /// [`crate::batch::quat_to_euler`] on quaternions: the angles (times `unit`) into `out`;
    /// true if any item is at gimbal lock.
    ///
    /// # Errors
    /// [`Error::WrongLength`] if `out` does not have one item per quaternion.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::quat_to_euler;
    /// use posekit::{EulerSeq, Quat};
    /// let seq = EulerSeq::new("xyz")?;
    /// let quats = [Quat::from_euler(seq, [0.1, 0.2, 0.3])?, Quat::IDENTITY];
    /// let mut angles = [[0.0; 3]; 2];
    /// let locked = quat_to_euler(Kernel::detect(), seq, 1.0, &quats, &mut angles)?;
    /// assert!(!locked);
    /// assert!((angles[0][2] - 0.3).abs() < 1e-15);
    /// assert!(quat_to_euler(Kernel::detect(), seq, 1.0, &quats, &mut angles[..1]).is_err());
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn quat_to_euler(
        kernel: Kernel,
        seq: EulerSeq,
        unit: f64,
        quats: &[Quat],
        out: &mut [[f64; 3]],
    ) -> Result<bool, Error> {
        same_len(quats.len(), out.len())?;
        Ok(flat::quat_to_euler(
            kernel,
            seq,
            unit,
            cast_slice(quats),
            cast_slice_mut(out),
        ))
    }

    /// [`crate::batch::quat_to_rotvec`] on quaternions: the rotation vectors (times `unit`)
    /// into `out`.
    ///
    /// # Errors
    /// [`Error::WrongLength`] if `out` does not have one item per quaternion.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::quat_to_rotvec;
    /// use posekit::{Quat, Vector3};
    /// let quats = [Quat::from_xyzw(0.0, 0.0, 1.0, 0.0)?];
    /// let mut out = [Vector3::ZERO];
    /// quat_to_rotvec(Kernel::detect(), 1.0, &quats, &mut out)?;
    /// assert_eq!(out[0], Vector3::new(0.0, 0.0, std::f64::consts::PI));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn quat_to_rotvec(
        kernel: Kernel,
        unit: f64,
        quats: &[Quat],
        out: &mut [Vector3],
    ) -> Result<(), Error> {
        same_len(quats.len(), out.len())?;
        flat::quat_to_rotvec(kernel, unit, cast_slice(quats), cast_slice_mut(out));
        Ok(())
    }

    /// [`crate::batch::quat_angle`] on quaternions: the angles into `out`.
    ///
    /// # Errors
    /// [`Error::WrongLength`] if `out` does not have one item per quaternion.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::quat_angle;
    /// use posekit::Quat;
    /// let mut out = [0.0];
    /// quat_angle(Kernel::detect(), &[Quat::from_xyzw(1.0, 0.0, 0.0, 0.0)?], &mut out)?;
    /// assert_eq!(out[0], std::f64::consts::PI);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn quat_angle(kernel: Kernel, quats: &[Quat], out: &mut [f64]) -> Result<(), Error> {
        same_len(quats.len(), out.len())?;
        flat::quat_angle(kernel, cast_slice(quats), out);
        Ok(())
    }

    /// The quaternion of every rotation matrix, as [`Rot3::to_quat`] (the kernel without
    /// validation: a [`Rot3`] is a rotation).
    ///
    /// # Errors
    /// [`Error::WrongLength`] if `out` does not have one item per matrix.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::rot3_to_quat;
    /// use posekit::{Quat, Rot3, Vector3};
    /// let rots = [Rot3::from_rotvec(Vector3::new(0.3, 0.0, 0.0))?];
    /// let mut out = [Quat::IDENTITY];
    /// rot3_to_quat(Kernel::detect(), &rots, &mut out)?;
    /// assert!(out[0].approx_eq(rots[0].to_quat(), 1e-16));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn rot3_to_quat(kernel: Kernel, rots: &[Rot3], out: &mut [Quat]) -> Result<(), Error> {
        same_len(rots.len(), out.len())?;
        flat::matrix_to_quat(kernel, false, 0.0, cast_slice(rots), cast_slice_mut(out))
            .map_err(|(_, e)| e)
    }

    /// The quaternion of every 3×3 matrix (rows), validated as
    /// [`Quat::from_matrix_with_tolerance`].
    ///
    /// # Errors
    /// The first failing item's index and its error ([`Error::WrongLength`] at the first
    /// item without a partner if the lengths differ); items before it are written, the rest
    /// of `out` is unspecified.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::matrix_to_quat;
    /// use posekit::{Error, Quat};
    /// let mats = [[[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]],
    ///             [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]];
    /// let mut out = [Quat::IDENTITY; 2];
    /// let e = matrix_to_quat(Kernel::detect(), 1e-6, &mats, &mut out).unwrap_err();
    /// assert!(matches!(e, (1, Error::NotRightHanded { .. })));
    /// assert_eq!(out[0].to_array(), [1.0, 0.0, 0.0, 0.0]);
    /// ```
    pub fn matrix_to_quat(
        kernel: Kernel,
        tolerance: f64,
        mats: &[[[f64; 3]; 3]],
        out: &mut [Quat],
    ) -> Result<(), (usize, Error)> {
        same_len_at(mats.len(), out.len())?;
        flat::matrix_to_quat(
            kernel,
            true,
            tolerance,
            cast_slice(mats),
            cast_slice_mut(out),
        )
    }

    /// The rotation of every triple of Euler angles (times `unit`) in `seq`, as
    /// [`Quat::from_euler`].
    ///
    /// # Errors
    /// The first failing item's index and its error ([`Error::NonFinite`];
    /// [`Error::WrongLength`] at the first item without a partner); items before it are
    /// written, the rest of `out` is unspecified.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::euler_to_quat;
    /// use posekit::{EulerSeq, Quat};
    /// let seq = EulerSeq::new("ZYX")?;
    /// let mut out = [Quat::IDENTITY];
    /// euler_to_quat(Kernel::detect(), seq, 1.0, &[[0.3, 0.2, 0.1]], &mut out).unwrap();
    /// assert!(out[0].approx_eq(Quat::from_euler(seq, [0.3, 0.2, 0.1])?, 3e-16));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn euler_to_quat(
        kernel: Kernel,
        seq: EulerSeq,
        unit: f64,
        angles: &[[f64; 3]],
        out: &mut [Quat],
    ) -> Result<(), (usize, Error)> {
        same_len_at(angles.len(), out.len())?;
        flat::euler_to_quat(kernel, seq, unit, cast_slice(angles), cast_slice_mut(out))
    }

    /// [`Slerp::eval`] at every time of `times` into `out`.
    ///
    /// # Errors
    /// The first failing time's index and its error (non-finite, out of range;
    /// [`Error::WrongLength`] at the first item without a partner); items before it are
    /// written, the rest of `out` is unspecified.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// use posekit::interop::bytemuck::batch::slerp_eval;
    /// use posekit::{interp::Slerp, Quat};
    /// let s = Slerp::new(&[0.0, 1.0], &[Quat::IDENTITY, Quat::from_xyzw(1.0, 0.0, 0.0, 0.0)?])?;
    /// let mut out = [Quat::IDENTITY; 2];
    /// slerp_eval(Kernel::detect(), &s, &[0.0, 0.5], &mut out).unwrap();
    /// assert!((out[1].angle() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// assert!(slerp_eval(Kernel::detect(), &s, &[2.0], &mut out[..1]).is_err());
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn slerp_eval(
        kernel: Kernel,
        slerp: &Slerp<f64>,
        times: &[f64],
        out: &mut [Quat],
    ) -> Result<(), (usize, Error)> {
        same_len_at(times.len(), out.len())?;
        flat::slerp_eval(kernel, slerp, times, cast_slice_mut(out))
    }
}
