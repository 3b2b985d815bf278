//! Feature `glam`: bit-exact round trips, agreement with glam's own conversions on the
//! fixtures, and the interop rule for glam's unnormalised values.

use crate::fixtures::{matrix_ulps, quat_ulps, rotations, translation};
use posekit::frames::{Any, Point3};
use posekit::{Error, Pose3, Quat, Rot3, Vector3};

#[test]
fn unit_quaternions_survive_posekit_glam_posekit_bit_for_bit() {
    for rot in rotations() {
        let q = rot.q();
        let g = glam::DQuat::from(q);
        assert_eq!(
            g.to_array().map(f64::to_bits),
            q.to_array().map(f64::to_bits)
        );
        let back = Quat::try_from(g).unwrap();
        assert_eq!(
            back.to_array().map(f64::to_bits),
            q.to_array().map(f64::to_bits)
        );
        // The f32 path: the quaternion rounded to f32 is unit to f32's rounding.
        let q32 = rot.quat.map(|c| c as f32);
        let g32 = glam::Quat::from_array(q32);
        let back32 = Quat::<f32>::try_from(g32).unwrap();
        assert_eq!(back32.to_array().map(f32::to_bits), q32.map(f32::to_bits));
        assert_eq!(glam::Quat::from(back32).to_array(), q32);
    }
}

#[test]
fn rot3_agrees_with_glams_matrix_of_the_quaternion() {
    let (mut worst, mut worst_back) = (0.0_f64, 0.0_f64);
    for rot in rotations() {
        let q = rot.q();
        let ours: glam::DMat3 = Rot3::from(q).into();
        let theirs = glam::DMat3::from_quat(glam::DQuat::from(q));
        let rows = |m: glam::DMat3| -> [[f64; 3]; 3] {
            let c = m.to_cols_array_2d();
            std::array::from_fn(|i| std::array::from_fn(|j| c[j][i]))
        };
        worst = worst.max(matrix_ulps(rows(ours), rows(theirs)));
        // glam's matrix → quaternion against posekit's (both from the mpmath matrix).
        let m = glam::DMat3::from(rot.r());
        let theirs_q = glam::DQuat::from_mat3(&m).to_array();
        let ours_q = Quat::from(Rot3::try_from(m).unwrap()).to_array();
        worst_back = worst_back.max(quat_ulps(ours_q, theirs_q));
        assert!(quat_ulps(ours_q, rot.quat) <= 2.0);
    }
    println!(
        "Rot3 vs glam's DMat3::from_quat: {worst} ulp; Quat vs DQuat::from_mat3: {worst_back} ulp"
    );
    assert!(worst <= 2.0, "{worst} ulp");
    // glam's from_mat3 is its own pivoted formula.
    assert!(worst_back <= 4.0, "{worst_back} ulp");
}

#[test]
fn rotation_matrices_cross_bit_for_bit_transposed_to_columns() {
    for rot in rotations() {
        let r = rot.r();
        let m = glam::DMat3::from(r);
        for (j, col) in [m.x_axis, m.y_axis, m.z_axis].iter().enumerate() {
            assert_eq!(
                col.to_array(),
                [rot.rows[0][j], rot.rows[1][j], rot.rows[2][j]]
            );
        }
        assert_eq!(Rot3::try_from(m), Ok(r));
        let rows32 = rot.rows.map(|row| row.map(|v| v as f32));
        let r32 = Rot3::<f32>::from_rows_unchecked(rows32);
        let (m32, a32) = (glam::Mat3::from(r32), glam::Mat3A::from(r32));
        assert_eq!(
            m32.x_axis.to_array(),
            [rows32[0][0], rows32[1][0], rows32[2][0]]
        );
        assert_eq!(a32.to_cols_array(), m32.to_cols_array());
        assert_eq!(Rot3::try_from(m32), Ok(r32));
        assert_eq!(Rot3::try_from(a32), Ok(r32));
    }
}

#[test]
fn poses_act_as_glams_affine_and_matrix() {
    for (i, rot) in rotations().iter().enumerate() {
        let t = Vector3::from(translation(i));
        let pose: Pose3 = Pose3::from_parts(rot.q(), t);
        let affine = glam::DAffine3::from(pose);
        assert_eq!(Vector3::from(affine.translation), t);
        let p = Vector3::new(-1.5, 0.25, 4.0);
        let ours = pose * p;
        let scale = 1.0 + t.max_abs() + 4.0;
        let theirs = Vector3::from(affine.transform_point3(p.into()));
        assert!((ours - theirs).norm() <= 8.0 * f64::EPSILON * scale);
        let theirs4 = Vector3::from(glam::DMat4::from(pose).transform_point3(p.into()));
        assert!((ours - theirs4).norm() <= 8.0 * f64::EPSILON * scale);
        // Back: the rotation through its matrix (a few ulp), the translation exact.
        let backs: [Pose3; 2] = [
            Pose3::try_from(affine).unwrap(),
            Pose3::try_from(glam::DMat4::from(pose)).unwrap(),
        ];
        for back in backs {
            assert!(quat_ulps(back.rotation().to_array(), rot.quat) <= 4.0);
            assert_eq!(back.translation(), t);
        }
        let p32: Pose3<Any, Any, f32> = Pose3::from_parts(
            Quat::from_xyzw_unchecked(
                rot.quat[0] as f32,
                rot.quat[1] as f32,
                rot.quat[2] as f32,
                rot.quat[3] as f32,
            ),
            Vector3::new(1.0, 2.0, 3.0),
        );
        let a32 = glam::Affine3A::from(p32);
        let back32 = Pose3::<Any, Any, f32>::try_from(a32).unwrap();
        assert!(back32.rotation().angle_to(p32.rotation()) <= 4.0 * f32::EPSILON);
    }
}

#[test]
fn points_and_vectors_keep_their_components() {
    let v = Vector3::new(1.0, -2.0, 1e-300);
    assert_eq!(glam::DVec3::from(v).to_array(), v.to_array());
    assert_eq!(Vector3::from(glam::DVec3::from(v)), v);
    let p: Point3 = glam::DVec3::new(1.0, 2.0, 3.0).into();
    assert_eq!(p.coords(), Vector3::new(1.0, 2.0, 3.0));
    let v32 = Vector3::new(1.0_f32, 2.0, 3.0);
    assert_eq!(Vector3::from(glam::Vec3A::from(v32)), v32);
    assert_eq!(Vector3::from(glam::Vec3::from(v32)), v32);
}

#[test]
fn glam_values_that_are_not_rotations_are_typed_errors() {
    let rot = &rotations()[7];
    let q = rot.quat;
    // Off by 1e-9 in norm: within the tolerance, normalised as Quat::from_array does.
    let s = 1.0 + 1e-9;
    let scaled = glam::DQuat::from_array(q.map(|c| c * s));
    let normalised = Quat::try_from(scaled).unwrap();
    assert_eq!(normalised, Quat::from_array(q.map(|c| c * s)).unwrap());
    assert!(quat_ulps(normalised.to_array(), q) <= 1.0);
    // Off by 1e-3: refused, with |‖q‖² − 1| = (1 + 1e-3)² − 1 ≈ 2.001e-3.
    let off = glam::DQuat::from_array(q.map(|c| c * (1.0 + 1e-3)));
    match Quat::try_from(off) {
        Err(Error::NotUnit {
            what,
            deviation,
            tolerance,
        }) => {
            assert_eq!(what, "quaternion");
            assert!((deviation - 2.001e-3).abs() < 1e-12, "{deviation}");
            assert_eq!(tolerance, 1e-6);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        Quat::try_from(glam::DQuat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0)),
        Err(Error::NonFinite { what: "quaternion" })
    );
    assert!(matches!(
        Quat::try_from(glam::DQuat::from_xyzw(0.0, 0.0, 0.0, 0.0)),
        Err(Error::NotUnit { .. })
    ));
    // Matrices: a reflection, a shear beyond 1e-6, a translation that is not finite, a
    // homogeneous matrix whose last row is not [0, 0, 0, 1].
    let reflection = glam::DMat3::from_diagonal(glam::DVec3::new(1.0, 1.0, -1.0));
    assert_eq!(
        Rot3::try_from(reflection),
        Err(Error::NotRightHanded { determinant: -1.0 })
    );
    let mut sheared = glam::DMat3::IDENTITY;
    sheared.y_axis.x = 1e-4;
    assert!(matches!(
        Rot3::try_from(sheared),
        Err(Error::NotOrthonormal { .. })
    ));
    let far = glam::DAffine3::from_translation(glam::DVec3::new(f64::INFINITY, 0.0, 0.0));
    assert_eq!(
        Pose3::<Any, Any>::try_from(far),
        Err(Error::NonFinite {
            what: "translation"
        })
    );
    let mut projective = glam::DMat4::IDENTITY;
    projective.x_axis.w = 0.5;
    assert_eq!(
        Pose3::<Any, Any>::try_from(projective),
        Err(Error::NotHomogeneous)
    );
    // A matrix 1e-9 away from a rotation: its nearest rotation, as Rot3::from_rows gives.
    let mut noisy = rot.rows;
    noisy[0][1] += 1e-9;
    let cols = glam::DMat3::from_cols_array_2d(&std::array::from_fn(|j| {
        std::array::from_fn(|i| noisy[i][j])
    }));
    let r = Rot3::try_from(cols).unwrap();
    assert_eq!(r, Rot3::from_rows(noisy).unwrap());
    assert!(r.orthonormality_error() <= 4.0 * f64::EPSILON);
    assert!(matrix_ulps(r.to_rows(), rot.rows) * f64::EPSILON <= 1e-9);
}
