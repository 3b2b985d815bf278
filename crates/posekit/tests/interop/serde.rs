//! Feature `serde`: the documented layout, bit-exact round trips through serde_json (with
//! `float_roundtrip`), and refusal of invalid input with posekit's typed error.

use crate::fixtures::{rotations, translation};
use posekit::camera::{
    BrownConrady, Camera, Convention, Extrinsic, Intrinsics, KannalaBrandt, NoDistortion,
    UndistortOptions,
};
use posekit::frames::{frame, Point2, Point3, Rotation};
use posekit::{
    AxisAngle, Error, EulerAngles, EulerSeq, Pose2, Pose3, Quat, Representation, Rot2, Rot3, SixD,
    Vector2, Vector3,
};
use serde::{de::DeserializeOwned, Serialize};
use std::fmt::Debug;

frame!(World);
frame!(Cam);

fn round_trip<V: Serialize + DeserializeOwned + PartialEq + Debug>(v: &V) -> String {
    let json = serde_json::to_string(v).unwrap();
    let back: V = serde_json::from_str(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
    assert_eq!(&back, v, "{json}");
    json
}

/// The error serde_json reports for `json` read as `V`, which must start with posekit's
/// message for `expected` (serde_json appends the position).
fn refused<V: DeserializeOwned + Debug>(json: &str, expected: Error) {
    let e = serde_json::from_str::<V>(json).expect_err(json).to_string();
    assert!(
        e.starts_with(&expected.to_string()),
        "{json}: {e}\n  expected: {expected}"
    );
}

#[test]
fn layouts_are_the_documented_ones() {
    let h = 0.5_f64.sqrt();
    let q = Quat::from_xyzw_unchecked(0.0, 0.0, h, h);
    assert_eq!(round_trip(&q), format!("[0.0,0.0,{h},{h}]")); // scalar last
    let r = Rot3::from_rows_unchecked([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(
        round_trip(&r),
        "[[0.0,-1.0,0.0],[1.0,0.0,0.0],[0.0,0.0,1.0]]"
    ); // rows
    let pose: Pose3<World, Cam> = Pose3::from_parts(q, Vector3::new(1.0, 2.0, 3.0));
    assert_eq!(
        round_trip(&pose),
        format!(r#"{{"rotation":[0.0,0.0,{h},{h}],"translation":[1.0,2.0,3.0]}}"#)
    );
    let seq = EulerSeq::new("ZYX").unwrap();
    assert_eq!(round_trip(&seq), r#""ZYX""#);
    let e = EulerAngles {
        seq,
        angles: [0.5, -0.25, 1.0],
        gimbal_lock: false,
    };
    assert_eq!(
        round_trip(&e),
        r#"{"seq":"ZYX","angles":[0.5,-0.25,1.0],"gimbal_lock":false}"#
    );
    let aa = AxisAngle::new(Vector3::new(0.0, 0.0, 1.0), 0.5).unwrap();
    assert_eq!(round_trip(&aa), r#"{"axis":[0.0,0.0,1.0],"angle":0.5}"#);
    let six = SixD::from_array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
    assert_eq!(round_trip(&six), "[1.0,2.0,3.0,4.0,5.0,6.0]");
    let r2 = Rot2::from_cos_sin_unchecked(0.6, 0.8);
    assert_eq!(round_trip(&r2), "[0.6,0.8]");
    let p2: Pose2 = Pose2::from_parts(r2, Vector2::new(1.0, -1.0));
    assert_eq!(
        round_trip(&p2),
        r#"{"rotation":[0.6,0.8],"translation":[1.0,-1.0]}"#
    );
    assert_eq!(
        round_trip(&Point3::<World>::new(1.0, 2.0, 3.0)),
        "[1.0,2.0,3.0]"
    );
    assert_eq!(round_trip(&Point2::<World>::new(1.0, 2.0)), "[1.0,2.0]");
    assert_eq!(
        round_trip(&Rotation::<World, Cam>::from_quat(q)),
        round_trip(&q)
    );
    let k = Intrinsics::with_skew(600.0, 610.0, 320.0, 240.0, 0.5).unwrap();
    assert_eq!(
        round_trip(&k),
        r#"{"fx":600.0,"fy":610.0,"cx":320.0,"cy":240.0,"skew":0.5}"#
    );
    let bc = BrownConrady::new(-0.2, 0.05, 1e-3, -2e-3, 0.0).unwrap();
    assert_eq!(
        round_trip(&bc),
        r#"{"k1":-0.2,"k2":0.05,"p1":0.001,"p2":-0.002,"k3":0.0}"#
    );
    let kb = KannalaBrandt::new(-0.05, 0.01, 0.0, 0.0).unwrap();
    assert_eq!(
        round_trip(&kb),
        r#"{"k1":-0.05,"k2":0.01,"k3":0.0,"k4":0.0}"#
    );
    let cam = Camera::new(k, bc);
    assert!(round_trip(&cam).starts_with(r#"{"intrinsics":{"fx":600.0"#));
    assert_eq!(
        round_trip(&Camera::pinhole(k)),
        format!(r#"{{"intrinsics":{},"distortion":null}}"#, round_trip(&k))
    );
    let ext: Extrinsic<World, Cam> = pose.extrinsic();
    let json = round_trip(&ext);
    assert!(
        json.starts_with(r#"{"cam_from_world":{"rotation":"#),
        "{json}"
    );
    assert_eq!(
        serde_json::from_str::<Extrinsic<World, Cam>>(&json)
            .unwrap()
            .world_from_cam(),
        ext.world_from_cam()
    );
    assert_eq!(round_trip(&Convention::RosBody), r#""ros_body""#);
    assert_eq!(round_trip(&Representation::Euler(seq)), r#""euler:ZYX""#);
    assert_eq!(round_trip(&Representation::QuatWxyz), r#""quat:wxyz""#);
    let opts = UndistortOptions {
        max_iterations: 20,
        tolerance: 1e-12,
    };
    assert_eq!(
        round_trip(&opts),
        r#"{"max_iterations":20,"tolerance":1e-12}"#
    );
    // Defaults: a file may leave out the gimbal flag and the skew.
    let e: EulerAngles = serde_json::from_str(r#"{"seq":"xyz","angles":[0.1,0.2,0.3]}"#).unwrap();
    assert!(!e.gimbal_lock);
    let k: Intrinsics = serde_json::from_str(r#"{"fx":1.0,"fy":2.0,"cx":3.0,"cy":4.0}"#).unwrap();
    assert_eq!(k.skew(), 0.0);
}

#[test]
fn every_fixture_rotation_round_trips_bit_for_bit() {
    for (i, rot) in rotations().iter().enumerate() {
        let q = rot.q();
        round_trip(&q);
        round_trip(&rot.r());
        round_trip(&Pose3::<World, Cam>::from_parts(
            q,
            Vector3::from(translation(i)),
        ));
        // f32: the rounded quaternion is unit to f32's rounding, so it is kept too.
        let q32 = Quat::from_xyzw_unchecked(
            rot.quat[0] as f32,
            rot.quat[1] as f32,
            rot.quat[2] as f32,
            rot.quat[3] as f32,
        );
        round_trip(&q32);
    }
}

#[test]
fn invalid_input_is_refused_with_the_typed_error() {
    // A quaternion off unit by more than 1e-6: |‖q‖² − 1| computed here.
    let q = [0.0, 0.6, 0.0, 0.8 + 1e-5];
    let deviation = (q.iter().map(|c| c * c).sum::<f64>() - 1.0).abs();
    let expected = Error::NotUnit {
        what: "quaternion",
        deviation,
        tolerance: 1e-6,
    };
    refused::<Quat>(&serde_json::to_string(&q).unwrap(), expected);
    refused::<Pose3>(
        r#"{"rotation":[0.0,0.0,0.0,2.0],"translation":[0.0,0.0,0.0]}"#,
        Error::NotUnit {
            what: "quaternion",
            deviation: 3.0,
            tolerance: 1e-6,
        },
    );
    refused::<Quat>(
        "[0.0,0.0,0.0,0.0]",
        Error::NotUnit {
            what: "quaternion",
            deviation: 1.0,
            tolerance: 1e-6,
        },
    );
    // Within 1e-6 it is normalised, as Quat::from_array does.
    let near = [0.0, 0.6, 0.0, 0.8 + 1e-8];
    let read: Quat = serde_json::from_str(&serde_json::to_string(&near).unwrap()).unwrap();
    assert_eq!(read, Quat::from_array(near).unwrap());
    // Matrices: a reflection, a shear.
    refused::<Rot3>(
        "[[1.0,0.0,0.0],[0.0,1.0,0.0],[0.0,0.0,-1.0]]",
        Error::NotRightHanded { determinant: -1.0 },
    );
    let e =
        serde_json::from_str::<Rot3>("[[1.0,0.001,0.0],[0.0,1.0,0.0],[0.0,0.0,1.0]]").unwrap_err();
    assert!(
        e.to_string()
            .starts_with("matrix is not orthonormal: max |MᵀM − I| = 1e-3"),
        "{e}"
    );
    // Shapes.
    assert!(serde_json::from_str::<Quat>("[0.0,0.0,1.0]").is_err());
    assert!(serde_json::from_str::<Quat>("[0.0,0.0,0.0,1.0,0.0]").is_err());
    assert!(serde_json::from_str::<Rot3>("[1.0,0.0,0.0,0.0,1.0,0.0,0.0,0.0,1.0]").is_err());
    // Strings.
    refused::<EulerSeq>(r#""xYz""#, EulerSeq::new("xYz").unwrap_err());
    refused::<EulerAngles>(
        r#"{"seq":"xx","angles":[0,0,0]}"#,
        EulerSeq::new("xx").unwrap_err(),
    );
    refused::<Representation>(r#""quaternion""#, Error::UnknownRepresentation);
    assert!(serde_json::from_str::<Convention>(r#""OpenCV""#).is_err());
    // The rest of the value types.
    refused::<Rot2>(
        "[0.0,2.0]",
        Error::NotUnit {
            what: "2D rotation",
            deviation: 3.0,
            tolerance: 1e-6,
        },
    );
    refused::<AxisAngle>(
        r#"{"axis":[0.0,0.0,2.0],"angle":1.0}"#,
        Error::NotUnit {
            what: "axis",
            deviation: 3.0,
            tolerance: 1e-6,
        },
    );
    refused::<Intrinsics>(
        r#"{"fx":-1.0,"fy":1.0,"cx":0.0,"cy":0.0}"#,
        Error::NotPositive {
            what: "fx",
            value: -1.0,
        },
    );
    refused::<UndistortOptions>(
        r#"{"max_iterations":5,"tolerance":0.0}"#,
        Error::NotPositive {
            what: "undistortion tolerance",
            value: 0.0,
        },
    );
    // Unknown fields are refused, not ignored.
    assert!(serde_json::from_str::<Pose3>(
        r#"{"rotation":[0,0,0,1],"translation":[0,0,0],"frame":"world"}"#
    )
    .is_err());
    assert!(serde_json::from_str::<Camera<f64, NoDistortion>>(
        r#"{"intrinsics":{"fx":1,"fy":1,"cx":0,"cy":0},"distortion":{"k1":0}}"#
    )
    .is_err());
}

#[test]
fn errors_carry_serde_jsons_position() {
    let doc = "[\n  [0.0, 0.0, 0.0, 1.0],\n  [0.0, 0.0, 0.0, 1.5]\n]";
    let e = serde_json::from_str::<Vec<Quat>>(doc).unwrap_err();
    assert_eq!((e.line(), e.column()), (3, 22), "{e}");
    assert!(e.to_string().starts_with("quaternion is not unit"), "{e}");
}
