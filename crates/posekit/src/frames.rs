//! Coordinate frames checked by the compiler.
//!
//! The note writes a transform with the target frame as superscript and the source frame as
//! subscript, T^w_c (seed §1.1, §5.3): composition must cancel the inner frame,
//! T^w_c = T^w_r T^r_c. posekit puts the two frames in the type, `Pose3<World, Cam>`
//! ("world from camera"), so that a product that does not cancel does not compile:
//!
//! ```
//! use posekit::frames::{frame, Point3};
//! use posekit::{Pose3, Quat, Vector3};
//! frame!(World);
//! frame!(Robot);
//! frame!(Cam);
//!
//! let world_from_robot: Pose3<World, Robot> =
//!     Pose3::from_parts(Quat::IDENTITY, Vector3::new(1.0, 0.0, 0.0));
//! let robot_from_cam: Pose3<Robot, Cam> =
//!     Pose3::from_parts(Quat::IDENTITY, Vector3::new(0.0, 0.5, 0.0));
//! let world_from_cam: Pose3<World, Cam> = world_from_robot * robot_from_cam;
//! let p_in_cam: Point3<Cam> = Point3::new(0.0, 0.0, 2.0);
//! let p_in_world: Point3<World> = world_from_cam * p_in_cam;
//! assert_eq!(p_in_world.coords(), Vector3::new(1.0, 0.5, 2.0));
//! let cam_from_world: Pose3<Cam, World> = world_from_cam.inverse();
//! # let _ = cam_from_world;
//! ```
//!
//! `robot_from_cam * world_from_robot` is a compile error, and so is applying
//! `world_from_cam` to a point in the world frame. Code that does not want frames uses the
//! defaults: `Pose3` alone is `Pose3<Any, Any, f64>`, where every product is allowed.

use crate::{Quat, Real, Vector2, Vector3};
use core::fmt;
use core::marker::PhantomData;
use core::ops::Mul;

/// A coordinate frame: a zero-sized marker type, usually declared with [`frame!`].
pub trait Frame: 'static {}

/// The frame of code that does not name its frames: `Pose3` is `Pose3<Any, Any>`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Any;
impl Frame for Any {}

/// Declares a frame marker type: `frame!(World);` or `frame!(pub Cam);`.
///
/// ```
/// posekit::frames::frame!(pub Imu);
/// fn takes<F: posekit::frames::Frame>() {}
/// takes::<Imu>();
/// ```
#[macro_export]
macro_rules! frame {
    ($vis:vis $name:ident) => {
        #[doc = concat!("The `", stringify!($name), "` coordinate frame.")]
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
        $vis struct $name;
        impl $crate::frames::Frame for $name {}
    };
}
pub use crate::frame;

/// The marker of a pair of frames; `fn` keeps it `Send`, `Sync` and free of drop checks.
pub(crate) type FramePair<A, B> = PhantomData<fn() -> (A, B)>;

/// A point expressed in frame `F` (the note's p^F): `Pose3<A, B> * Point3<B>` is a
/// `Point3<A>` (seed eq. 5.2).
///
/// ```
/// use posekit::frames::{Any, Point3};
/// let p: Point3<Any> = Point3::new(1.0, 2.0, 3.0);
/// assert_eq!(p.coords().y, 2.0);
/// ```
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Point3<F = Any, T = f64> {
    coords: Vector3<T>,
    frame: PhantomData<fn() -> F>,
}

impl<F, T: Real> Point3<F, T> {
    /// A point from its coordinates in `F`.
    #[must_use]
    pub const fn new(x: T, y: T, z: T) -> Self {
        Self::from_coords(Vector3::new(x, y, z))
    }

    /// A point from a coordinate vector in `F`.
    #[must_use]
    pub const fn from_coords(coords: Vector3<T>) -> Self {
        Self {
            coords,
            frame: PhantomData,
        }
    }

    /// The coordinates in `F`.
    #[must_use]
    pub const fn coords(self) -> Vector3<T> {
        self.coords
    }
}

impl<F, T: Real> Clone for Point3<F, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F, T: Real> Copy for Point3<F, T> {}
impl<F, T: Real> PartialEq for Point3<F, T> {
    fn eq(&self, o: &Self) -> bool {
        self.coords == o.coords
    }
}
impl<F, T: Real> fmt::Debug for Point3<F, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Point3<{}>({:?})", short_type_name::<F>(), self.coords)
    }
}

/// A point of the plane expressed in frame `F`: `Pose2<A, B> * Point2<B>` is a `Point2<A>`.
///
/// ```
/// use posekit::frames::{frame, Point2};
/// use posekit::{Pose2, Vector2};
/// frame!(Map);
/// frame!(Robot);
/// let map_from_robot: Pose2<Map, Robot> = Pose2::from_xy_theta(1.0, 2.0, 0.0)?;
/// let p: Point2<Map> = map_from_robot * Point2::<Robot>::new(0.5, 0.0);
/// assert_eq!(p.coords(), Vector2::new(1.5, 2.0));
/// # Ok::<(), posekit::Error>(())
/// ```
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Point2<F = Any, T = f64> {
    coords: Vector2<T>,
    frame: PhantomData<fn() -> F>,
}

impl<F, T: Real> Point2<F, T> {
    /// A point from its coordinates in `F`.
    #[must_use]
    pub const fn new(x: T, y: T) -> Self {
        Self::from_coords(Vector2::new(x, y))
    }

    /// A point from a coordinate vector in `F`.
    #[must_use]
    pub const fn from_coords(coords: Vector2<T>) -> Self {
        Self {
            coords,
            frame: PhantomData,
        }
    }

    /// The coordinates in `F`.
    #[must_use]
    pub const fn coords(self) -> Vector2<T> {
        self.coords
    }
}

impl<F, T: Real> Clone for Point2<F, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<F, T: Real> Copy for Point2<F, T> {}
impl<F, T: Real> PartialEq for Point2<F, T> {
    fn eq(&self, o: &Self) -> bool {
        self.coords == o.coords
    }
}
impl<F, T: Real> fmt::Debug for Point2<F, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Point2<{}>({:?})", short_type_name::<F>(), self.coords)
    }
}

/// A rotation from frame `B` to frame `A` (the note's R^A_B), over a unit quaternion:
/// `Rotation<A, B> * Rotation<B, C>` is a `Rotation<A, C>` (seed eq. 1.3).
///
/// ```
/// use posekit::frames::{frame, Point3, Rotation};
/// use posekit::{Quat, Vector3};
/// frame!(World);
/// frame!(Body);
/// let world_from_body: Rotation<World, Body> =
///     Rotation::from_quat(Quat::from_rotvec(Vector3::new(0.0, 0.0, 1.0)).unwrap());
/// let body_from_world: Rotation<Body, World> = world_from_body.inverse();
/// let p: Point3<World> = world_from_body * (body_from_world * Point3::new(1.0, 0.0, 0.0));
/// assert!((p.coords() - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-15);
/// ```
#[repr(C)] // field order is the layout: src/interop/bytemuck.rs
pub struct Rotation<A = Any, B = Any, T = f64> {
    quat: Quat<T>,
    frames: FramePair<A, B>,
}

impl<A, B, T: Real> Rotation<A, B, T> {
    /// The identity rotation (between two frames that share their axes).
    pub const IDENTITY: Self = Self {
        quat: Quat::IDENTITY,
        frames: PhantomData,
    };

    /// The rotation of a unit quaternion.
    #[must_use]
    pub const fn from_quat(quat: Quat<T>) -> Self {
        Self {
            quat,
            frames: PhantomData,
        }
    }

    /// The unit quaternion.
    #[must_use]
    pub const fn quat(self) -> Quat<T> {
        self.quat
    }

    /// The inverse rotation R^B_A (seed eq. 1.4).
    #[must_use]
    pub fn inverse(self) -> Rotation<B, A, T> {
        Rotation::from_quat(self.quat.inverse())
    }
}

impl<A, B, T: Real> Clone for Rotation<A, B, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<A, B, T: Real> Copy for Rotation<A, B, T> {}
impl<A, B, T: Real> PartialEq for Rotation<A, B, T> {
    fn eq(&self, o: &Self) -> bool {
        self.quat == o.quat
    }
}
impl<A, B, T: Real> fmt::Debug for Rotation<A, B, T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Rotation<{}, {}>({:?})",
            short_type_name::<A>(),
            short_type_name::<B>(),
            self.quat
        )
    }
}

impl<A, B, C, T: Real> Mul<Rotation<B, C, T>> for Rotation<A, B, T> {
    type Output = Rotation<A, C, T>;
    /// R^A_C = R^A_B R^B_C (seed eq. 1.3).
    fn mul(self, rhs: Rotation<B, C, T>) -> Rotation<A, C, T> {
        Rotation::from_quat(self.quat * rhs.quat)
    }
}

impl<A, B, T: Real> Mul<Point3<B, T>> for Rotation<A, B, T> {
    type Output = Point3<A, T>;
    /// p^A = R^A_B p^B (seed eq. 1.2).
    fn mul(self, p: Point3<B, T>) -> Point3<A, T> {
        Point3::from_coords(self.quat * p.coords)
    }
}

/// A frame's type name without module paths, for Debug output: `World`, `OpenCv<Left>`
/// (not `my_crate::World`, `posekit::camera::OpenCv<my_crate::Left>`). Writes piecewise, so
/// it needs no allocation.
pub(crate) struct ShortTypeName<F>(PhantomData<fn() -> F>);

/// The short name of `F`'s type, as a `Display` value.
pub(crate) fn short_type_name<F>() -> ShortTypeName<F> {
    ShortTypeName(PhantomData)
}

impl<F> fmt::Display for ShortTypeName<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let full = core::any::type_name::<F>();
        let bytes = full.as_bytes();
        // `start` is where the current path segment began; a `::` drops what came before it,
        // any other ASCII punctuation (`<`, `>`, `,`, ` `, `&`, …) ends the segment.
        let (mut start, mut i) = (0, 0);
        while i < bytes.len() {
            if bytes[i..].starts_with(b"::") {
                i += 2;
                start = i;
                continue;
            }
            let c = bytes[i];
            if c.is_ascii() && !(c.is_ascii_alphanumeric() || c == b'_') {
                f.write_str(&full[start..=i])?;
                start = i + 1;
            }
            i += 1;
        }
        f.write_str(&full[start..])
    }
}
