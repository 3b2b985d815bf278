//! # posekit
//!
//! Rotations in 3D, in every representation of the note *Rotation representation*
//! (B.-S. Chen; cited as "seed eq. N"), converted exactly: a few units in the last place on
//! the whole domain — near the identity, near π, at gimbal lock, for quaternions of any
//! magnitude.
//!
//! ```
//! use posekit::{EulerSeq, Quat, Rot3, Vector3};
//!
//! // The note's roll–pitch–yaw (seed eq. 2.1) is extrinsic "xyz" = intrinsic "ZYX".
//! let world_from_robot = Quat::from_euler(EulerSeq::new("xyz")?, [0.1, 0.2, 0.3])?;
//! let robot_from_cam = Quat::from_rotvec(Vector3::new(0.0, 0.0, 0.5))?;
//! // Composition cancels the inner frame (seed eq. 1.3, 4.4).
//! let world_from_cam = world_from_robot * robot_from_cam;
//! let p_in_cam = Vector3::new(1.0, 0.0, 0.0);
//! let p_in_world = world_from_cam * p_in_cam; // seed eq. 4.3
//! let r = Rot3::from(world_from_cam);
//! assert!((r * p_in_cam - p_in_world).norm() < 1e-15); // seed eq. 1.2
//! # Ok::<(), posekit::Error>(())
//! ```
//!
//! ## Conventions (fixed, stated once)
//!
//! | topic | convention |
//! |---|---|
//! | quaternion storage | `[x, y, z, w]`, scalar last (seed eq. 4.1); scalar first only through [`Quat::from_wxyz`] / [`Quat::to_wxyz`] |
//! | product | Hamilton (`ij = k`); `q_w_c = q_w_r * q_r_c` (seed eq. 4.4) |
//! | rotations | active, column vectors: `p_w = R_w_r * p_r` (seed eq. 1.2) |
//! | names | `{to}_from_{from}`: R^w_r is `world_from_robot`; points `{name}_in_{frame}` |
//! | Euler sequences | SciPy's strings: lower case extrinsic, upper case intrinsic, all 12 orders ([`EulerSeq`]) |
//! | Euler ranges | 1st and 3rd in (−π, π]; 2nd in [−π/2, π/2] (Tait–Bryan) or [0, π] (proper); at gimbal lock 3rd = 0 and [`EulerAngles::gimbal_lock`] is set |
//! | rotation vector, axis–angle | θ ∈ [0, π]; at θ = π the first non-zero component is positive |
//! | quaternion sign | outputs are canonical (`w ≥ 0`) only where a function says so ([`Quat::canonical`]); distances are sign-invariant |
//! | units | radians |
//! | bad input | a typed [`Error`], never a panic or a silent NaN |
//!
//! ## Where things are
//!
//! | module | contents |
//! |---|---|
//! | [`so3`] | [`Quat`], [`Rot3`], [`EulerSeq`], [`AxisAngle`], MRP, [`SixD`], [`Representation`]; [`so3::lie`]: hat/vee, Jacobians |
//! | [`so2`] | [`so2::Rot2`], planar rotations |
//! | [`se3`] | [`Pose3`]: rigid transforms, homogeneous matrices, dual quaternions, Exp/Log `[ρ, φ]` |
//! | [`se2`] | [`Pose2`]: planar rigid transforms |
//! | [`camera`] | intrinsics, extrinsics, projection `p_i = K E p_w` (seed eq. 5.6), distortion, camera axis conventions, reprojection residuals |
//! | [`lie`] | the [`lie::LieGroup`] trait shared by SO(3), SE(3), SO(2), SE(2) |
//! | [`frames`] | frame-typed [`frames::Point3`], [`frames::Rotation`], the [`frame!`] macro |
//! | [`interp`] | slerp, SciPy's `Slerp` and `RotationSpline` |
//! | [`stats`] | distances, chordal and geodesic means, uniform random rotations (feature `rand`) |
//! | [`align`] | Wahba's problem (SciPy's `align_vectors`), Kabsch/Umeyama |
//! | [`interop`] | features `mint`, `nalgebra`, `glam`, `serde`, `bytemuck`, `approx` (all off by default) |
//! | [`Vector3`], [`Vector2`] | the vectors rotations act on |
//! | [`Real`] | the scalar trait (`f32`, `f64`) |
//! | [`Error`] | what was wrong with an input |
//!
//! Features: `std` (default; without it the crate is `no_std`, and the interpolators that
//! own their keys and the `batch` kernels, which choose their CPU variant at run time, are
//! left out), `rand` (uniform random rotations); the interoperability features of [`interop`].
//!
//! ## References
//! - \[seed\] B.-S. Chen, *Rotation representation* (the note this crate implements).
//! - \[Shepperd78\] S. W. Shepperd, "Quaternion from rotation matrix", *J. Guidance and
//!   Control* 1(3), 1978; F. L. Markley, "Unit quaternion from rotation matrix", *JGCD*
//!   31(2), 2008.
//! - \[BV22\] E. Bernardes, S. Viollet, "Quaternion to Euler angles conversion: a direct,
//!   general and computationally efficient method", *PLoS ONE* 17(11), 2022.
//! - \[BarItzhack00\] I. Y. Bar-Itzhack, "New method for extracting the quaternion from a
//!   rotation matrix", *JGCD* 23(6), 2000.
//! - \[Sola18\] J. Solà, J. Deray, D. Atchuthan, "A micro Lie theory for state estimation in
//!   robotics", arXiv:1812.01537 v9, 2021.
//! - \[Zhou19\] Y. Zhou et al., "On the continuity of rotation representations in neural
//!   networks", CVPR 2019.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

pub mod align;
#[cfg(feature = "std")]
pub mod batch;
pub mod camera;
pub mod error;
mod exact;
pub mod frames;
pub mod interop;
pub mod interp;
pub mod lie;
mod linalg;
mod scalar;
pub mod se2;
pub mod se3;
pub mod so2;
pub mod so3;
pub mod stats;
mod vector;

pub use error::Error;
pub use lie::{LieAction, LieGroup};
pub use linalg::Mat3;
pub use scalar::Real;
pub use se2::Pose2;
pub use se3::Pose3;
pub use so2::Rot2;
pub use so3::{
    AxisAngle, Encoded, EulerAngles, EulerSeq, Quat, Representation, Rot3, SixD,
    DEFAULT_ORTHONORMAL_TOLERANCE,
};
pub use vector::{Vector2, Vector3};
