//! posekit in the Rust ecosystem: optional features, each off by default and each also
//! available without `std`.
//!
//! | feature | module | what it provides |
//! |---|---|---|
//! | `mint` | `interop::mint` | `From`/`TryFrom` with mint's interchange types (`Quaternion`, `RowMatrix3`, `ColumnMatrix3`, `Vector3`, `Point3`, 4×4 and 3×4 matrices), which glam, nalgebra, cgmath and ultraviolet all accept |
//! | `nalgebra` | `interop::nalgebra` | `UnitQuaternion`, `Rotation3`, `Isometry3`, `Translation3`, `Vector3`, `Point3` (`From`, bit for bit); `Quaternion`, `Matrix3` (`TryFrom`) |
//! | `glam` | `interop::glam` | `DQuat`/`Quat`, `DMat3`/`Mat3`, `DAffine3`/`Affine3A`, `DVec3`/`Vec3` |
//! | `serde` | `interop::serde` | `Serialize`/`Deserialize` of every value type, a documented layout, validated on the way in |
//! | `bytemuck` | `interop::bytemuck` | `Pod`/`Zeroable` of the plain value types (zero-copy slice views), checked views, the [`batch`](crate::batch) kernels on slices of posekit types |
//! | `approx` | `interop::approx` | `AbsDiffEq`, `RelativeEq`, `UlpsEq` (sign-invariant for quaternions) |
//!
//! ## Trusted and untrusted sources
//!
//! A conversion from a type that guarantees a rotation (nalgebra's `UnitQuaternion` and
//! `Rotation3`) is a `From` that keeps every bit. A conversion from a type that does not (a
//! glam `DQuat` may have any norm, a `DMat3` or a mint matrix may be any matrix, a file may
//! hold anything) is a `TryFrom` returning posekit's [`Error`](crate::Error), with one rule everywhere,
//! the crate's own tolerance [`DEFAULT_ORTHONORMAL_TOLERANCE`](crate::DEFAULT_ORTHONORMAL_TOLERANCE) (1e-6):
//!
//! | input | measure | ≤ 16 ε (rounding) | ≤ 1e-6 | beyond |
//! |---|---|---|---|---|
//! | quaternion `[x, y, z, w]` (also a 2D rotation's `[cos, sin]`, an axis) | \|‖q‖² − 1\| | taken bit for bit | normalised, as [`Quat::from_xyzw`](crate::Quat::from_xyzw) | [`Error::NotUnit`](crate::Error::NotUnit) |
//! | 3×3 matrix | max \|(MᵀM − I)ᵢⱼ\|, det > 0 | taken bit for bit | its nearest rotation, as [`Rot3::from_rows`](crate::Rot3::from_rows) | [`Error::NotOrthonormal`](crate::Error::NotOrthonormal), [`Error::NotRightHanded`](crate::Error::NotRightHanded) |
//!
//! Non-finite values are [`Error::NonFinite`](crate::Error::NonFinite). Taking values at rounding level as they are is
//! what makes a round trip exact: a unit quaternion sent to glam (or written to a file) and
//! read back is the same quaternion, bit for bit. Data noisier than 1e-6 is not a rotation
//! that merely drifted; normalise it explicitly ([`Quat::from_xyzw`](crate::Quat::from_xyzw) takes any magnitude,
//! [`Rot3::nearest`](crate::Rot3::nearest) any matrix).

#[cfg(feature = "approx")]
pub mod approx;
#[cfg(feature = "bytemuck")]
pub mod bytemuck;
#[cfg(any(
    feature = "mint",
    feature = "nalgebra",
    feature = "glam",
    feature = "serde",
    feature = "bytemuck"
))]
mod checked;
#[cfg(feature = "glam")]
pub mod glam;
#[cfg(feature = "mint")]
pub mod mint;
#[cfg(feature = "nalgebra")]
pub mod nalgebra;
#[cfg(feature = "serde")]
pub mod serde;
