//! Feature `nalgebra`: posekit against nalgebra's own conversions on the fixtures.

use crate::fixtures::{matrix_ulps, quat_ulps, rotations, translation};
use nalgebra as na;
use posekit::frames::{frame, Point3};
use posekit::{Error, Pose3, Quat, Rot3, Vector3};

frame!(World);
frame!(Body);

fn na_unit(q: [f64; 4]) -> na::UnitQuaternion<f64> {
    // nalgebra's constructor is scalar first: the slip this feature exists to prevent.
    na::UnitQuaternion::new_unchecked(na::Quaternion::new(q[3], q[0], q[1], q[2]))
}

fn rows(m: &na::Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

#[test]
fn rot3_from_unit_quaternion_matches_nalgebras_rotation_matrix_within_2_ulp() {
    let mut worst = 0.0_f64;
    for rot in rotations() {
        let na_q = na_unit(rot.quat);
        let ours = Rot3::from(na_q).to_rows();
        let theirs = rows(na_q.to_rotation_matrix().matrix());
        worst = worst.max(matrix_ulps(ours, theirs));
    }
    println!("Rot3 from UnitQuaternion vs nalgebra's to_rotation_matrix: {worst} ulp");
    assert!(worst <= 2.0, "{worst} ulp");
}

#[test]
fn quaternions_and_matrices_cross_bit_for_bit() {
    for rot in rotations() {
        let q = rot.q();
        let na_q = na::UnitQuaternion::from(q);
        assert_eq!(na_q.coords.as_slice(), &q.to_array()[..]); // storage [i, j, k, w]
        assert_eq!(na_q.w.to_bits(), q.w().to_bits());
        assert_eq!(Quat::from(na_q), q);
        assert_eq!(Quat::try_from(*na_q.quaternion()), Ok(q));

        let r = rot.r();
        let na_r = na::Rotation3::from(r);
        assert_eq!(rows(na_r.matrix()), rot.rows);
        assert_eq!(Rot3::from(na_r), r);
        assert_eq!(Rot3::try_from(*na_r.matrix()), Ok(r));
    }
}

#[test]
fn matrix_to_quaternion_agrees_with_nalgebra_and_mpmath() {
    let (mut to_mpmath, mut to_nalgebra) = (0.0_f64, 0.0_f64);
    for rot in rotations() {
        let na_r =
            na::Rotation3::from_matrix_unchecked(na::Matrix3::from_fn(|i, j| rot.rows[i][j]));
        let ours = Quat::from(na_r).to_array();
        let theirs = na::UnitQuaternion::from_rotation_matrix(&na_r);
        let [i, j, k, w] = [theirs.i, theirs.j, theirs.k, theirs.w];
        to_mpmath = to_mpmath.max(quat_ulps(ours, rot.quat));
        to_nalgebra = to_nalgebra.max(quat_ulps(ours, [i, j, k, w]));
        // The other way, through nalgebra's quaternion: seed eq. 4.2.
        let back = na::Rotation3::from(Quat::from(na_r));
        assert!(matrix_ulps(rows(back.matrix()), rot.rows) <= 4.0);
    }
    println!("Quat from Rotation3: {to_mpmath} ulp from mpmath, {to_nalgebra} ulp from nalgebra");
    assert!(to_mpmath <= 2.0, "{to_mpmath} ulp from mpmath");
    // nalgebra's from_rotation_matrix is its own pivoted formula, ≤ 2 ulp from mpmath too.
    assert!(to_nalgebra <= 4.0, "{to_nalgebra} ulp from nalgebra");
}

#[test]
fn poses_cross_bit_for_bit_and_act_alike() {
    for (i, rot) in rotations().iter().enumerate() {
        let t = translation(i);
        let pose: Pose3<World, Body> = Pose3::from_parts(rot.q(), Vector3::from(t));
        let iso = na::Isometry3::from(pose);
        assert_eq!(iso.translation.vector.as_slice(), &t[..]);
        assert_eq!(Pose3::<World, Body>::from(iso), pose);

        let p_in_body = Point3::<Body>::new(0.25, -2.0, 7.5);
        let ours = (pose * p_in_body).coords();
        let theirs = Vector3::from((iso * na::Point3::from(p_in_body)).coords);
        let scale = 1.0 + t.iter().fold(0.0_f64, |m, v| m.max(v.abs())) + 7.5;
        assert!(
            (ours - theirs).norm() <= 8.0 * f64::EPSILON * scale,
            "{ours:?} vs {theirs:?}"
        );

        // The homogeneous matrix: nalgebra's own from the isometry, and back.
        let h = na::Matrix4::from(pose);
        let na_h = iso.to_homogeneous();
        let worst = h
            .iter()
            .zip(na_h.iter())
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(worst <= 4.0 * f64::EPSILON * scale, "{worst}");
        let back = Pose3::<World, Body>::try_from(h).unwrap();
        assert!(quat_ulps(back.rotation().to_array(), rot.quat) <= 4.0);
        assert_eq!(back.translation(), pose.translation());
    }
}

#[test]
fn points_vectors_and_translations_keep_their_components() {
    let p = Point3::<World>::new(1.0, -2.0, 3.5);
    let na_p = na::Point3::from(p);
    assert_eq!([na_p.x, na_p.y, na_p.z], [1.0, -2.0, 3.5]);
    assert_eq!(Point3::<World>::from(na_p), p);
    let v = Vector3::new(0.5, 1e-300, -7.0);
    assert_eq!(Vector3::from(na::Vector3::from(v)), v);
    assert_eq!(Vector3::from(na::Translation3::from(v)), v);
    let pure: Pose3 = na::Translation3::new(1.0, 2.0, 3.0).into();
    assert_eq!(pure, Pose3::from_translation(Vector3::new(1.0, 2.0, 3.0)));
}

#[test]
fn untrusted_nalgebra_values_are_checked() {
    let reflection = na::Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
    assert_eq!(
        Rot3::try_from(reflection),
        Err(Error::NotRightHanded { determinant: -1.0 })
    );
    let sheared = na::Matrix3::new(1.0, 1e-3, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
    assert!(matches!(
        Rot3::try_from(sheared),
        Err(Error::NotOrthonormal { .. })
    ));
    let long = na::Quaternion::new(1.5, 0.0, 0.0, 0.0);
    assert!(matches!(Quat::try_from(long), Err(Error::NotUnit { .. })));
    let skewed = na::Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.1, 1.0,
    );
    assert_eq!(
        Pose3::<World, Body>::try_from(skewed),
        Err(Error::NotHomogeneous)
    );
}
