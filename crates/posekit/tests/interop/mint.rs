//! Feature `mint`: which of mint's fields are rows and which columns, and where the scalar
//! of a quaternion goes, read by an independent consumer of mint (glam, a dev-dependency
//! with its `mint-05` feature): posekit → mint → glam must equal glam's view of the same
//! value, and glam → mint → posekit the way back.

use crate::fixtures::{quat_ulps, rotations, translation};
use posekit::frames::{Any, Point3, Rotation};
use posekit::{Error, Pose3, Quat, Rot3, Vector2, Vector3};

type Pose = Pose3<Any, Any, f64>;

#[test]
fn quaternions_mean_the_same_to_glam_through_mint() {
    for rot in rotations() {
        let q = rot.q();
        let m: mint::Quaternion<f64> = q.into();
        assert_eq!(glam::DQuat::from(m).to_array(), q.to_array());
        let from_glam: mint::Quaternion<f64> = glam::DQuat::from_array(rot.quat).into();
        assert_eq!(Quat::try_from(from_glam), Ok(q)); // bit for bit: unit to rounding
        let r: Rotation = Rotation::try_from(m).unwrap();
        assert_eq!(mint::Quaternion::from(r), m);
    }
}

#[test]
fn row_and_column_matrices_mean_the_same_to_glam_through_mint() {
    for rot in rotations() {
        let r = rot.r();
        let by_rows = glam::DMat3::from(mint::RowMatrix3::from(r));
        let by_cols = glam::DMat3::from(mint::ColumnMatrix3::from(r));
        // glam's own reading of the rows: column j of glam's matrix is column j of r.
        for (j, col) in [by_rows.x_axis, by_rows.y_axis, by_rows.z_axis]
            .iter()
            .enumerate()
        {
            assert_eq!(
                col.to_array(),
                [rot.rows[0][j], rot.rows[1][j], rot.rows[2][j]]
            );
        }
        assert_eq!(by_cols, by_rows);
        let g = glam::DMat3::from_cols_array_2d(&r.to_cols());
        assert_eq!(Rot3::try_from(mint::RowMatrix3::from(g)), Ok(r));
        assert_eq!(Rot3::try_from(mint::ColumnMatrix3::from(g)), Ok(r));
    }
}

#[test]
fn poses_mean_the_same_to_glam_through_mint() {
    for (i, rot) in rotations().iter().enumerate() {
        let t = Vector3::from(translation(i));
        let pose: Pose = Pose3::from_parts(rot.q(), t);
        let h = pose.to_homogeneous();
        let by_cols = glam::DMat4::from(mint::ColumnMatrix4::from(pose));
        let by_rows = glam::DMat4::from(mint::RowMatrix4::from(pose));
        assert_eq!(by_cols, by_rows);
        assert_eq!(by_cols.w_axis.to_array(), [t.x, t.y, t.z, 1.0]); // glam's translation column
        assert_eq!(by_cols.row(2).to_array(), h[2]);
        for back in [
            Pose::try_from(mint::ColumnMatrix4::from(by_cols)).unwrap(),
            Pose::try_from(mint::RowMatrix4::from(by_rows)).unwrap(),
            Pose::try_from(mint::ColumnMatrix3x4::from(pose)).unwrap(),
            Pose::try_from(mint::RowMatrix3x4::from(pose)).unwrap(),
        ] {
            assert!(quat_ulps(back.rotation().to_array(), rot.quat) <= 4.0);
            assert_eq!(back.translation(), t);
        }
        // 3×4: the columns are the rotated axes and the translation (glam's affine layout).
        let c34 = mint::ColumnMatrix3x4::from(pose);
        let affine = glam::DAffine3::from_mat4(by_cols);
        assert_eq!(glam::DVec3::from(c34.x), affine.matrix3.x_axis);
        assert_eq!(glam::DVec3::from(c34.w), affine.translation);
        let r34 = mint::RowMatrix3x4::from(pose);
        assert_eq!([r34.y.x, r34.y.y, r34.y.z, r34.y.w], h[1]);
        // The pair keeps the quaternion bit for bit.
        let pair: (mint::Quaternion<f64>, mint::Vector3<f64>) = pose.into();
        assert_eq!(Pose::try_from(pair), Ok(pose));
    }
}

#[test]
fn vectors_and_points_keep_their_components() {
    let v = Vector3::new(1.0, -2.0, 3.0);
    assert_eq!(
        glam::DVec3::from(mint::Vector3::from(v)).to_array(),
        [1.0, -2.0, 3.0]
    );
    assert_eq!(Vector3::from(mint::Vector3::from(v)), v);
    let p = Point3::<Any>::new(4.0, 5.0, 6.0);
    assert_eq!(
        glam::DVec3::from(mint::Point3::from(p)).to_array(),
        [4.0, 5.0, 6.0]
    );
    assert_eq!(Point3::<Any>::from(mint::Point3::from(p)), p);
    let v2 = Vector2::new(7.0, -8.0);
    assert_eq!(
        glam::DVec2::from(mint::Vector2::from(v2)).to_array(),
        [7.0, -8.0]
    );
    assert_eq!(Vector2::from(mint::Vector2::from(v2)), v2);
}

#[test]
fn mint_values_that_are_not_rotations_are_typed_errors() {
    let q = mint::Quaternion::from([0.0, 0.0, 0.0, 1.1]);
    match Quat::try_from(q) {
        Err(Error::NotUnit { deviation, .. }) => assert!((deviation - 0.21).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
    let flip = mint::RowMatrix3::from([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(
        Rot3::try_from(flip),
        Err(Error::NotRightHanded { determinant: -1.0 })
    );
    let mut h = Pose::IDENTITY.to_homogeneous();
    h[3][2] = 1e-300;
    assert_eq!(
        Pose::try_from(mint::RowMatrix4::from(h)),
        Err(Error::NotHomogeneous)
    );
    let t = mint::Vector3::from([0.0, f64::NAN, 0.0]);
    assert_eq!(
        Pose::try_from((mint::Quaternion::from([0.0, 0.0, 0.0, 1.0]), t)),
        Err(Error::NonFinite {
            what: "translation"
        })
    );
}
