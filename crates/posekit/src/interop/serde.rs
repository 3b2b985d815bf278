//! [serde](https://serde.rs)'s `Serialize` and `Deserialize` for every value type (feature
//! `serde`), with a stable layout, checked on the way in.
//!
//! The layout is part of the API: it changes only with a major version. Shown as JSON
//! (`T` is `f32` or `f64`; sequences are fixed-length tuples in binary formats):
//!
//! | type | layout | checked on deserialisation |
//! |---|---|---|
//! | [`Quat<T>`], [`Rotation<A, B, T>`](crate::frames::Rotation) | `[x, y, z, w]`, scalar last | [the interop rule](super): unit to 1e-6 (to rounding: bit for bit), else [`Error::NotUnit`] |
//! | [`Rot3<T>`] | `[[r00, r01, r02], [r10, r11, r12], [r20, r21, r22]]`, rows | [the interop rule](super): [`Error::NotOrthonormal`], [`Error::NotRightHanded`] |
//! | [`AxisAngle<T>`] | `{"axis": [x, y, z], "angle": θ}` | the axis unit to 1e-6 (else [`Error::NotUnit`]), then normalised as [`AxisAngle::new`] does; the angle finite |
//! | [`SixD<T>`] | `[c0x, c0y, c0z, c1x, c1y, c1z]`, the two columns | — (any six numbers are a 6D value; [`Rot3::from_sixd`] checks) |
//! | [`EulerSeq`] | `"xyz"`, `"ZYX"`, …: SciPy's strings | [`Error::InvalidEulerSequence`] |
//! | [`EulerAngles<T>`] | `{"seq": "ZYX", "angles": [a, b, c], "gimbal_lock": false}` (`gimbal_lock` may be left out: false) | the sequence; the angles finite |
//! | [`Representation`] | its name: `"quat"`, `"quat:wxyz"`, `"matrix"`, `"rotvec"`, `"axis-angle"`, `"mrp"`, `"6d"`, `"euler:ZYX"` | [`Error::UnknownRepresentation`] |
//! | [`Rot2<T>`] | `[cos, sin]` | unit, as a quaternion |
//! | [`Pose3<A, B, T>`] | `{"rotation": [x, y, z, w], "translation": [x, y, z]}` | the rotation; the translation finite |
//! | [`Pose2<A, B, T>`] | `{"rotation": [cos, sin], "translation": [x, y]}` | the rotation; the translation finite |
//! | [`Vector3<T>`], [`Point3<F, T>`](crate::frames::Point3) | `[x, y, z]` | — |
//! | [`Vector2<T>`], [`Point2<F, T>`](crate::frames::Point2) | `[x, y]` | — |
//! | [`Intrinsics<T>`] | `{"fx", "fy", "cx", "cy", "skew"}` (`skew` may be left out: 0) | as [`Intrinsics::with_skew`] |
//! | [`BrownConrady<T>`] | `{"k1", "k2", "p1", "p2", "k3"}` (OpenCV's) | as [`BrownConrady::new`] |
//! | [`KannalaBrandt<T>`] | `{"k1", "k2", "k3", "k4"}` (OpenCV's fisheye) | as [`KannalaBrandt::new`] |
//! | [`NoDistortion`] | `null` | — |
//! | [`Camera<T, D>`] | `{"intrinsics": …, "distortion": …}` | each part |
//! | [`Extrinsic<W, C, T>`] | `{"cam_from_world": {"rotation": …, "translation": …}}` | as a pose |
//! | [`Convention`] | `"opencv"`, `"opengl"`, `"ros_body"` | the name |
//! | [`UndistortOptions<T>`] | `{"max_iterations": n, "tolerance": t}` | the tolerance finite and > 0 |
//!
//! Frames are types, not data: a `Pose3<World, Cam>` is written as any `Pose3`, and read
//! back into whatever frames the reader names. The extrinsic is written under the name of
//! what it is, `cam_from_world`, so that it is not read as a camera pose (seed §5.3). Structs
//! refuse unknown fields. Errors are posekit's [`Error`] messages; serde_json adds the line and
//! column where the value ends (except for the checks of a struct that is the whole
//! document, which run after serde_json has let go of it).
//!
//! ```
//! use posekit::{Pose3, Quat, Vector3};
//! let pose: Pose3 = Pose3::from_parts(Quat::from_xyzw(0.0, 0.0, 0.6, 0.8)?, Vector3::new(1.0, 2.0, 3.0));
//! let json = serde_json::to_string(&pose).unwrap();
//! assert_eq!(json, r#"{"rotation":[0.0,0.0,0.6,0.8],"translation":[1.0,2.0,3.0]}"#);
//! assert_eq!(serde_json::from_str::<Pose3>(&json).unwrap(), pose);
//!
//! // A quaternion that is not unit is refused, with posekit's message and the position.
//! let e = serde_json::from_str::<Quat>("[0.0, 0.0, 0.0, 2.0]").unwrap_err();
//! assert!(e.to_string().starts_with("quaternion is not unit: |‖q‖² − 1| = 3e0"));
//! assert_eq!(e.column(), 20);
//! # Ok::<(), posekit::Error>(())
//! ```

use super::checked::{
    check_unit, quat_from_untrusted, rot2_from_untrusted, rot3_from_untrusted, unit_deviation,
};
use crate::camera::{
    BrownConrady, Camera, Convention, Distortion, Extrinsic, Intrinsics, KannalaBrandt,
    NoDistortion, UndistortOptions,
};
use crate::frames::{Point2, Point3, Rotation};
use crate::{
    AxisAngle, Error, EulerAngles, EulerSeq, Pose2, Pose3, Quat, Real, Representation, Rot2, Rot3,
    SixD, Vector2, Vector3,
};
use ::serde::de::Error as _;
use ::serde::{Deserialize, Deserializer, Serialize, Serializer};

/// posekit's error as the deserialiser's.
#[inline]
fn checked<'de, D: Deserializer<'de>, V>(r: Result<V, Error>) -> Result<V, D::Error> {
    r.map_err(D::Error::custom)
}

/// Reads a fixed-length sequence of `N` items and hands them to `check` while still inside
/// the sequence, so that a format that tracks positions (serde_json) puts its position on
/// posekit's error.
fn checked_array<'de, D, E, V, const N: usize>(
    d: D,
    check: fn([E; N]) -> Result<V, Error>,
) -> Result<V, D::Error>
where
    D: Deserializer<'de>,
    E: Deserialize<'de> + Copy + Default,
{
    struct Visit<E, V, const N: usize>(fn([E; N]) -> Result<V, Error>);
    impl<'de, E, V, const N: usize> ::serde::de::Visitor<'de> for Visit<E, V, N>
    where
        E: Deserialize<'de> + Copy + Default,
    {
        type Value = V;
        fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            write!(f, "an array of {N} values")
        }
        fn visit_seq<A: ::serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<V, A::Error> {
            let mut items = [E::default(); N];
            for (i, item) in items.iter_mut().enumerate() {
                *item = seq
                    .next_element()?
                    .ok_or_else(|| A::Error::invalid_length(i, &self))?;
            }
            if seq.next_element::<::serde::de::IgnoredAny>()?.is_some() {
                return Err(A::Error::invalid_length(N + 1, &self));
            }
            (self.0)(items).map_err(A::Error::custom)
        }
    }
    d.deserialize_tuple(N, Visit(check))
}

/// `Serialize`/`Deserialize` of a type written as the array `$to` returns and read back by
/// `$from` (which checks).
macro_rules! as_array {
    ($ty:ty, [$($g:ident),*], $n:literal, $to:expr, $from:expr) => {
        impl<$($g,)* T: Real + Serialize> Serialize for $ty {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                let to: fn(&Self) -> [T; $n] = $to;
                to(self).serialize(s)
            }
        }

        impl<'de, $($g,)* T: Real + Deserialize<'de>> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                checked_array::<D, T, Self, $n>(d, $from)
            }
        }
    };
}

as_array!(Quat<T>, [], 4, |q| q.to_array(), quat_from_untrusted);
as_array!(Rotation<A, B, T>, [A, B], 4, |r| r.quat().to_array(), |q| {
    quat_from_untrusted(q).map(Rotation::from_quat)
});
as_array!(Rot2<T>, [], 2, |r| [r.cos(), r.sin()], |[c, s]| {
    rot2_from_untrusted(c, s)
});
as_array!(SixD<T>, [], 6, |s| s.to_array(), |a| Ok(SixD::from_array(
    a
)));
as_array!(Vector3<T>, [], 3, |v| v.to_array(), |a| Ok(Vector3::from(
    a
)));
as_array!(Vector2<T>, [], 2, |v| v.to_array(), |a| Ok(Vector2::from(
    a
)));
as_array!(Point3<F, T>, [F], 3, |p| p.coords().to_array(), |a| {
    Ok(Point3::from_coords(a.into()))
});
as_array!(Point2<F, T>, [F], 2, |p| p.coords().to_array(), |a| {
    Ok(Point2::from_coords(a.into()))
});

impl<T: Real + Serialize> Serialize for Rot3<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.to_rows().serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Rot3<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        checked_array::<D, [T; 3], Self, 3>(d, rot3_from_untrusted)
    }
}

// --- strings -------------------------------------------------------------------------------

/// A string borrowed where the format allows, owned where it does not (escapes), without
/// needing `alloc`.
struct Name<const N: usize> {
    bytes: [u8; N],
    len: usize,
}

impl<const N: usize> Name<N> {
    fn as_str(&self) -> &str {
        // Only ever filled from a `&str`, whole (see the visitor).
        core::str::from_utf8(&self.bytes[..self.len]).unwrap_or("")
    }
}

impl<'de, const N: usize> Deserialize<'de> for Name<N> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visit<const N: usize>;
        impl<const N: usize> ::serde::de::Visitor<'_> for Visit<N> {
            type Value = Name<N>;
            fn expecting(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                write!(f, "a string of at most {N} bytes")
            }
            fn visit_str<E: ::serde::de::Error>(self, v: &str) -> Result<Name<N>, E> {
                if v.len() > N {
                    return Err(E::invalid_length(v.len(), &self));
                }
                let mut bytes = [0; N];
                bytes[..v.len()].copy_from_slice(v.as_bytes());
                Ok(Name {
                    bytes,
                    len: v.len(),
                })
            }
        }
        d.deserialize_str(Visit::<N>)
    }
}

impl Serialize for EulerSeq {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for EulerSeq {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = Name::<8>::deserialize(d)?;
        checked::<D, _>(EulerSeq::new(name.as_str()))
    }
}

impl Serialize for Representation {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

impl<'de> Deserialize<'de> for Representation {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = Name::<16>::deserialize(d)?;
        checked::<D, _>(name.as_str().parse())
    }
}

/// The serialised names of [`Convention`]'s values.
const CONVENTION_NAMES: [&str; 3] = ["opencv", "opengl", "ros_body"];

impl Serialize for Convention {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(match self {
            Convention::OpenCv => CONVENTION_NAMES[0],
            Convention::OpenGl => CONVENTION_NAMES[1],
            Convention::RosBody => CONVENTION_NAMES[2],
        })
    }
}

impl<'de> Deserialize<'de> for Convention {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let name = Name::<16>::deserialize(d)?;
        Ok(match name.as_str() {
            "opencv" => Convention::OpenCv,
            "opengl" => Convention::OpenGl,
            "ros_body" => Convention::RosBody,
            other => return Err(D::Error::unknown_variant(other, &CONVENTION_NAMES)),
        })
    }
}

// --- structs -------------------------------------------------------------------------------

/// The finite check of a translation (and of anything else that must be finite).
fn finite<T: Real>(values: &[T], what: &'static str) -> Result<(), Error> {
    if values.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { what })
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "AxisAngle", deny_unknown_fields)]
struct AxisAngleWire<T> {
    axis: [T; 3],
    angle: T,
}

impl<T: Real + Serialize> Serialize for AxisAngle<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        AxisAngleWire {
            axis: self.axis().to_array(),
            angle: self.angle(),
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for AxisAngle<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = AxisAngleWire::<T>::deserialize(d)?;
        checked::<D, _>((|| {
            finite(&[w.angle], "axis–angle")?;
            check_unit(unit_deviation(&w.axis, "axis")?, "axis")?;
            AxisAngle::new(Vector3::from(w.axis), w.angle)
        })())
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "EulerAngles", deny_unknown_fields)]
struct EulerAnglesWire<T> {
    seq: EulerSeq,
    angles: [T; 3],
    #[serde(default)]
    gimbal_lock: bool,
}

impl<T: Real + Serialize> Serialize for EulerAngles<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        EulerAnglesWire {
            seq: self.seq,
            angles: self.angles,
            gimbal_lock: self.gimbal_lock,
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for EulerAngles<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = EulerAnglesWire::<T>::deserialize(d)?;
        checked::<D, _>(finite(&w.angles, "Euler angles"))?;
        Ok(EulerAngles {
            seq: w.seq,
            angles: w.angles,
            gimbal_lock: w.gimbal_lock,
        })
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "Pose", deny_unknown_fields)]
struct PoseWire<R, V> {
    rotation: R,
    translation: V,
}

impl<A, B, T: Real + Serialize> Serialize for Pose3<A, B, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        PoseWire {
            rotation: self.rotation(),
            translation: self.translation(),
        }
        .serialize(s)
    }
}

impl<'de, A, B, T: Real + Deserialize<'de>> Deserialize<'de> for Pose3<A, B, T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = PoseWire::<Quat<T>, Vector3<T>>::deserialize(d)?;
        checked::<D, _>(finite(&w.translation.to_array(), "translation"))?;
        Ok(Pose3::from_parts(w.rotation, w.translation))
    }
}

impl<A, B, T: Real + Serialize> Serialize for Pose2<A, B, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        PoseWire {
            rotation: self.rotation(),
            translation: self.translation(),
        }
        .serialize(s)
    }
}

impl<'de, A, B, T: Real + Deserialize<'de>> Deserialize<'de> for Pose2<A, B, T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = PoseWire::<Rot2<T>, Vector2<T>>::deserialize(d)?;
        checked::<D, _>(finite(&w.translation.to_array(), "translation"))?;
        Ok(Pose2::from_parts(w.rotation, w.translation))
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "Extrinsic", deny_unknown_fields)]
struct ExtrinsicWire<P> {
    cam_from_world: P,
}

impl<W, C, T: Real + Serialize> Serialize for Extrinsic<W, C, T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        ExtrinsicWire {
            cam_from_world: self.cam_from_world(),
        }
        .serialize(s)
    }
}

impl<'de, W, C, T: Real + Deserialize<'de>> Deserialize<'de> for Extrinsic<W, C, T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = ExtrinsicWire::<Pose3<C, W, T>>::deserialize(d)?;
        Ok(Extrinsic::from_cam_from_world(w.cam_from_world))
    }
}

// --- cameras -------------------------------------------------------------------------------

#[derive(Serialize, Deserialize)]
#[serde(rename = "Intrinsics", deny_unknown_fields)]
struct IntrinsicsWire<T> {
    fx: T,
    fy: T,
    cx: T,
    cy: T,
    #[serde(default)]
    skew: T,
}

impl<T: Real + Serialize> Serialize for Intrinsics<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let [fx, fy, cx, cy, skew] = self.to_array();
        IntrinsicsWire {
            fx,
            fy,
            cx,
            cy,
            skew,
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for Intrinsics<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = IntrinsicsWire::<T>::deserialize(d)?;
        checked::<D, _>(Intrinsics::with_skew(w.fx, w.fy, w.cx, w.cy, w.skew))
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "BrownConrady", deny_unknown_fields)]
struct BrownConradyWire<T> {
    k1: T,
    k2: T,
    p1: T,
    p2: T,
    k3: T,
}

impl<T: Real + Serialize> Serialize for BrownConrady<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let [k1, k2, p1, p2, k3] = self.coeffs();
        BrownConradyWire { k1, k2, p1, p2, k3 }.serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for BrownConrady<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = BrownConradyWire::<T>::deserialize(d)?;
        checked::<D, _>(BrownConrady::new(w.k1, w.k2, w.p1, w.p2, w.k3))
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "KannalaBrandt", deny_unknown_fields)]
struct KannalaBrandtWire<T> {
    k1: T,
    k2: T,
    k3: T,
    k4: T,
}

impl<T: Real + Serialize> Serialize for KannalaBrandt<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let [k1, k2, k3, k4] = self.coeffs();
        KannalaBrandtWire { k1, k2, k3, k4 }.serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for KannalaBrandt<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = KannalaBrandtWire::<T>::deserialize(d)?;
        checked::<D, _>(KannalaBrandt::new(w.k1, w.k2, w.k3, w.k4))
    }
}

impl Serialize for NoDistortion {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_unit()
    }
}

impl<'de> Deserialize<'de> for NoDistortion {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        <()>::deserialize(d)?;
        Ok(NoDistortion)
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "Camera", deny_unknown_fields)]
struct CameraWire<K, D> {
    intrinsics: K,
    distortion: D,
}

impl<T: Real + Serialize, D: Serialize> Serialize for Camera<T, D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        CameraWire {
            intrinsics: &self.intrinsics,
            distortion: &self.distortion,
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>, D: Deserialize<'de>> Deserialize<'de> for Camera<T, D> {
    fn deserialize<De: Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        let w = CameraWire::<Intrinsics<T>, D>::deserialize(d)?;
        Ok(Camera {
            intrinsics: w.intrinsics,
            distortion: w.distortion,
        })
    }
}

#[derive(Serialize, Deserialize)]
#[serde(rename = "UndistortOptions", deny_unknown_fields)]
struct UndistortOptionsWire<T> {
    max_iterations: usize,
    tolerance: T,
}

impl<T: Real + Serialize> Serialize for UndistortOptions<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        UndistortOptionsWire {
            max_iterations: self.max_iterations,
            tolerance: self.tolerance,
        }
        .serialize(s)
    }
}

impl<'de, T: Real + Deserialize<'de>> Deserialize<'de> for UndistortOptions<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let w = UndistortOptionsWire::<T>::deserialize(d)?;
        checked::<D, _>(finite(&[w.tolerance], "undistortion tolerance"))?;
        if w.tolerance <= T::ZERO {
            return checked::<D, _>(Err(Error::NotPositive {
                what: "undistortion tolerance",
                value: w.tolerance.to_f64(),
            }));
        }
        Ok(UndistortOptions {
            max_iterations: w.max_iterations,
            tolerance: w.tolerance,
        })
    }
}
