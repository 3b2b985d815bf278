//! Feature `bytemuck`: zero-copy views (pointer equality, the documented component order),
//! the checked views, and the typed batch entry points against the flat kernels.

use crate::fixtures::{rotations, translation};
use posekit::batch::{self, Kernel};
use posekit::frames::Any;
use posekit::interop::bytemuck::{batch as typed, quats_from_arrays, rot3s_from_arrays};
use posekit::interp::Slerp;
use posekit::{Error, EulerSeq, Pose3, Quat, Rot3, Vector3};

#[test]
fn slices_of_posekit_values_are_views_of_their_components() {
    let rots = rotations();
    let quats: Vec<Quat> = rots.iter().map(|r| r.q()).collect();
    let arrays: &[[f64; 4]] = bytemuck::cast_slice(&quats);
    assert!(std::ptr::eq(arrays.as_ptr().cast::<Quat>(), quats.as_ptr()));
    assert_eq!(arrays.len(), quats.len());
    for (a, r) in arrays.iter().zip(&rots) {
        assert_eq!(*a, r.quat);
    }
    let mats: Vec<Rot3> = rots.iter().map(|r| r.r()).collect();
    let rows: &[[[f64; 3]; 3]] = bytemuck::cast_slice(&mats);
    assert!(std::ptr::eq(rows.as_ptr().cast::<Rot3>(), mats.as_ptr()));
    for (m, r) in rows.iter().zip(&rots) {
        assert_eq!(*m, r.rows);
    }
    let poses: Vec<Pose3> = rots
        .iter()
        .enumerate()
        .map(|(i, r)| Pose3::from_parts(r.q(), Vector3::from(translation(i))))
        .collect();
    let flat: &[[f64; 7]] = bytemuck::cast_slice(&poses);
    assert!(std::ptr::eq(flat.as_ptr().cast::<Pose3>(), poses.as_ptr()));
    for (i, (p, r)) in flat.iter().zip(&rots).enumerate() {
        let t = translation(i);
        assert_eq!(
            *p,
            [r.quat[0], r.quat[1], r.quat[2], r.quat[3], t[0], t[1], t[2]]
        );
    }
    // Writes through a view are writes to the values.
    let mut vs = vec![Vector3::<f32>::ZERO; 3];
    bytemuck::cast_slice_mut::<Vector3<f32>, f32>(&mut vs)[4] = 2.5;
    assert_eq!(vs[1], Vector3::new(0.0, 2.5, 0.0));
}

#[test]
fn checked_views_accept_rotations_without_copying_and_name_the_first_bad_item() {
    let rots = rotations();
    let arrays: Vec<[f64; 4]> = rots.iter().map(|r| r.quat).collect();
    let quats = quats_from_arrays(&arrays).unwrap();
    assert!(std::ptr::eq(
        quats.as_ptr().cast::<[f64; 4]>(),
        arrays.as_ptr()
    ));
    let matrices: Vec<[[f64; 3]; 3]> = rots.iter().map(|r| r.rows).collect();
    let mats = rot3s_from_arrays(&matrices).unwrap();
    assert!(std::ptr::eq(
        mats.as_ptr().cast::<[[f64; 3]; 3]>(),
        matrices.as_ptr()
    ));
    assert_eq!(mats[5], rots[5].r());

    let mut bad = arrays.clone();
    bad[100] = bad[100].map(|c| c * (1.0 + 1e-9)); // fine for TryFrom, not for a view
    assert!(matches!(
        quats_from_arrays(&bad),
        Err((100, Error::NotUnit { .. }))
    ));
    bad[50][0] = f64::NAN;
    assert_eq!(
        quats_from_arrays(&bad),
        Err((50, Error::NonFinite { what: "quaternion" }))
    );
    let mut bad = matrices.clone();
    bad[9][2] = bad[9][2].map(|v| -v); // a reflection
    assert!(matches!(
        rot3s_from_arrays(&bad),
        Err((9, Error::NotRightHanded { .. }))
    ));
    let f32s = [[0.0_f32, 0.0, 0.0, 1.0]];
    assert_eq!(quats_from_arrays(&f32s).unwrap()[0], Quat::<f32>::IDENTITY);
}

#[test]
fn typed_batch_functions_are_the_flat_kernels() {
    let rots = rotations();
    let quats: Vec<Quat> = rots.iter().map(|r| r.q()).collect();
    let flat: Vec<f64> = rots.iter().flat_map(|r| r.quat).collect();
    let n = quats.len();
    for kernel in [Kernel::Portable, Kernel::detect()] {
        let seq = EulerSeq::new("zyz").unwrap();
        let mut typed_out = vec![[0.0; 3]; n];
        let mut flat_out = vec![0.0; 3 * n];
        let locked = typed::quat_to_euler(kernel, seq, 1.0, &quats, &mut typed_out).unwrap();
        assert_eq!(
            locked,
            batch::quat_to_euler(kernel, seq, 1.0, &flat, &mut flat_out)
        );
        assert_eq!(typed_out.concat(), flat_out);

        let mut typed_out = vec![Vector3::ZERO; n];
        typed::quat_to_rotvec(kernel, 2.0, &quats, &mut typed_out).unwrap();
        batch::quat_to_rotvec(kernel, 2.0, &flat, &mut flat_out);
        assert!(typed_out
            .iter()
            .flat_map(|v| v.to_array())
            .eq(flat_out.iter().copied()));

        let mut typed_out = vec![0.0; n];
        let mut flat_angles = vec![0.0; n];
        typed::quat_angle(kernel, &quats, &mut typed_out).unwrap();
        batch::quat_angle(kernel, &flat, &mut flat_angles);
        assert_eq!(typed_out, flat_angles);

        let mats: Vec<Rot3> = rots.iter().map(|r| r.r()).collect();
        let flat_mats: Vec<f64> = rots.iter().flat_map(|r| r.rows.concat()).collect();
        let mut typed_q = vec![Quat::IDENTITY; n];
        let mut flat_q = vec![0.0; 4 * n];
        typed::rot3_to_quat(kernel, &mats, &mut typed_q).unwrap();
        batch::matrix_to_quat(kernel, false, 0.0, &flat_mats, &mut flat_q).unwrap();
        assert_eq!(bytemuck::cast_slice::<Quat, f64>(&typed_q), &flat_q[..]);
        let rows: Vec<[[f64; 3]; 3]> = rots.iter().map(|r| r.rows).collect();
        typed::matrix_to_quat(kernel, 1e-6, &rows, &mut typed_q).unwrap();
        batch::matrix_to_quat(kernel, true, 1e-6, &flat_mats, &mut flat_q).unwrap();
        assert_eq!(bytemuck::cast_slice::<Quat, f64>(&typed_q), &flat_q[..]);

        let angles: Vec<[f64; 3]> = typed_out.iter().map(|a| [*a, -0.5 * a, 0.25]).collect();
        typed::euler_to_quat(kernel, seq, 1.0, &angles, &mut typed_q).unwrap();
        batch::euler_to_quat(kernel, seq, 1.0, &angles.concat(), &mut flat_q).unwrap();
        assert_eq!(bytemuck::cast_slice::<Quat, f64>(&typed_q), &flat_q[..]);

        let slerp = Slerp::new(&[0.0, 1.0, 3.0], &quats[..3]).unwrap();
        let times: Vec<f64> = (0..n).map(|i| 3.0 * i as f64 / n as f64).collect();
        typed::slerp_eval(kernel, &slerp, &times, &mut typed_q).unwrap();
        batch::slerp_eval(kernel, &slerp, &times, &mut flat_q).unwrap();
        assert_eq!(bytemuck::cast_slice::<Quat, f64>(&typed_q), &flat_q[..]);
    }
}

#[test]
fn typed_batch_functions_refuse_mismatched_lengths_and_pass_item_errors_on() {
    let k = Kernel::detect();
    let quats = [Quat::IDENTITY; 3];
    let wrong = Error::WrongLength {
        expected: 3,
        found: 2,
    };
    assert_eq!(typed::quat_angle(k, &quats, &mut [0.0; 2]), Err(wrong));
    assert_eq!(
        typed::quat_to_rotvec(k, 1.0, &quats, &mut [Vector3::ZERO; 2]),
        Err(wrong)
    );
    let seq = EulerSeq::new("xyz").unwrap();
    assert_eq!(
        typed::quat_to_euler(k, seq, 1.0, &quats, &mut [[0.0; 3]; 2]),
        Err(wrong)
    );
    assert_eq!(
        typed::rot3_to_quat(k, &[Rot3::IDENTITY; 3], &mut [Quat::IDENTITY; 2]),
        Err(wrong)
    );
    let angles = [[0.0, f64::NAN, 0.0]; 3];
    assert_eq!(
        typed::euler_to_quat(k, seq, 1.0, &angles, &mut [Quat::IDENTITY; 2]),
        Err((2, wrong))
    );
    let e = typed::euler_to_quat(k, seq, 1.0, &angles, &mut [Quat::IDENTITY; 3]).unwrap_err();
    assert_eq!(e.0, 0);
    assert!(matches!(e.1, Error::NonFinite { .. }));
    let poses: &[Pose3<Any, Any, f32>] =
        bytemuck::cast_slice(&[[0.0_f32, 0.0, 0.0, 1.0, 1.0, 2.0, 3.0]]);
    assert_eq!(
        poses[0],
        Pose3::from_translation(Vector3::new(1.0, 2.0, 3.0))
    );
}
