//! Feature `approx`: component-wise comparisons with the tolerance at its boundary, and the
//! double cover (q and −q are one rotation; a pose's translation has no such symmetry).

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use posekit::frames::{Point3, Rotation};
use posekit::{Pose2, Pose3, Quat, Rot2, Rot3, SixD, Vector2, Vector3};

#[test]
fn quaternions_are_compared_up_to_sign() {
    let q = Quat::from_xyzw_unchecked(0.1, -0.2, 0.3, 0.927_361_849_549_570_4);
    assert!(q.ulps_eq(&-q, f64::default_epsilon(), 0));
    assert!(q.abs_diff_eq(&-q, 0.0));
    assert!(q.relative_eq(&-q, 0.0, 0.0));
    assert!(Rotation::<(), ()>::from_quat(q).abs_diff_eq(&Rotation::from_quat(-q), 0.0));
    // Negating one component is another rotation, not the same one.
    let [x, y, z, w] = q.to_array();
    let other = Quat::from_xyzw_unchecked(-x, y, z, w);
    assert!(!q.abs_diff_eq(&other, 0.1)); // |2x| = 0.2 > 0.1
    assert!(q.abs_diff_eq(&other, 0.2));
}

#[test]
fn tolerances_are_those_of_the_components() {
    let q = Quat::from_xyzw_unchecked(0.0, 0.6, 0.0, 0.8);
    let d = 1e-9;
    let moved = Quat::from_xyzw_unchecked(0.0, 0.6 + d, 0.0, 0.8);
    assert!(q.abs_diff_eq(&moved, 1.01 * d));
    assert!(!q.abs_diff_eq(&moved, 0.99 * d));
    assert!(q.relative_eq(&moved, 0.0, 1.01 * d / 0.6));
    assert!(!q.relative_eq(&moved, 0.0, 0.99 * d / 0.6));
    let next = Quat::from_xyzw_unchecked(0.0, f64::from_bits(0.6_f64.to_bits() + 2), 0.0, 0.8);
    assert!(q.ulps_eq(&next, 0.0, 2));
    assert!(!q.ulps_eq(&next, 0.0, 1));
    approx::assert_relative_eq!(q, -moved, epsilon = 2e-9);

    let r = Rot3::from_quat(q);
    let mut rows = r.to_rows();
    rows[2][1] += d;
    let r2 = Rot3::from_rows_unchecked(rows);
    assert!(r.abs_diff_eq(&r2, 1.01 * d) && !r.abs_diff_eq(&r2, 0.99 * d));
    let v = Vector3::new(1.0, 2.0, 3.0);
    assert!(v.abs_diff_eq(&Vector3::new(1.0, 2.0, 3.0 + d), 1.01 * d));
    assert!(!v.abs_diff_eq(&Vector3::new(1.0, 2.0, 3.0 + d), 0.99 * d));
    assert!(Vector2::new(1.0, 2.0).ulps_eq(&Vector2::new(1.0, 2.0), 0.0, 0));
    assert!(Point3::<()>::new(1.0, 2.0, 3.0).relative_eq(
        &Point3::new(1.0, 2.0, 3.0 * (1.0 + d)),
        0.0,
        1.01 * d
    ));
    let six = SixD::from_array([1.0, 0.0, 0.0, 0.0, 1.0, 0.0]);
    assert!(!six.abs_diff_eq(&SixD::from_array([1.0, 0.0, 0.0, 0.0, -1.0, 0.0]), 1.0));
    let r2d = Rot2::from_cos_sin_unchecked(0.6, 0.8);
    assert!(!r2d.abs_diff_eq(&Rot2::from_cos_sin_unchecked(-0.6, -0.8), 0.1)); // a 2D rotation has one form
}

#[test]
fn poses_flip_the_quaternion_only() {
    let q = Quat::from_xyzw_unchecked(0.0, 0.6, 0.0, 0.8);
    let t = Vector3::new(1.0, -2.0, 3.0);
    let p: Pose3 = Pose3::from_parts(q, t);
    assert!(p.abs_diff_eq(&Pose3::from_parts(-q, t), 0.0));
    assert!(!p.abs_diff_eq(&Pose3::from_parts(-q, -t), 1.0));
    assert!(!p.abs_diff_eq(&Pose3::from_parts(q, -t), 1.0));
    assert!(p.relative_eq(&Pose3::from_parts(q, t * (1.0 + 1e-12)), 0.0, 2e-12));
    let p2: Pose2 = Pose2::from_parts(
        Rot2::from_cos_sin_unchecked(0.6, 0.8),
        Vector2::new(1.0, 2.0),
    );
    assert!(p2.ulps_eq(&p2, 0.0, 0));
    let f32q = Quat::<f32>::IDENTITY;
    assert!(f32q.ulps_eq(&-f32q, 0.0, 0));
}
