//! The two pose types the metrics run on, behind one small trait [`PoseOps`]:
//!
//! - [`Pose3`], posekit's rigid transform (unit quaternion + translation): the default; a
//!   KITTI matrix is read as its nearest rotation.
//! - [`MatrixPose`], a 3×3 matrix and a translation used as written: evo's arithmetic on
//!   4×4 arrays (the inverse by transposition, `evo.core.lie_algebra.se3_inverse`), so that
//!   KITTI files whose matrices are not exactly orthonormal give evo's numbers.

use crate::Entry;
use posekit::{Mat3, Pose3, Quat, Representation, Vector3};

/// What a metric needs of a pose. Implemented by [`Pose3`] and [`MatrixPose`].
pub trait PoseOps: Copy {
    /// The pose `pose`.
    fn from_pose3(pose: Pose3) -> Self;
    /// The pose of an entry whose raw rotation values are in `repr`.
    fn from_entry(entry: &Entry, repr: Representation) -> Self;
    /// The translation.
    fn translation(&self) -> Vector3;
    /// The rotation as a matrix (rows).
    fn rotation_rows(&self) -> Mat3<f64>;
    /// `self ∘ other`.
    #[must_use]
    fn compose(&self, other: &Self) -> Self;
    /// The inverse `[Rᵀ, −Rᵀt]` (for [`MatrixPose`] by transposition, as evo).
    #[must_use]
    fn inverse(&self) -> Self;
    /// `self⁻¹ ∘ other` (evo `relative_se3`).
    #[must_use]
    fn between(&self, other: &Self) -> Self {
        self.inverse().compose(other)
    }
    /// The angle of the rotation from `self` to `other`, of R_selfᵀ R_other.
    fn rotation_between_angle(&self, other: &Self) -> f64 {
        self.between(other).rotation_angle()
    }
    /// The rotation angle in [0, π] (of the nearest rotation, for a matrix that is not
    /// one: SciPy's `Rotation.from_matrix`, which evo calls).
    fn rotation_angle(&self) -> f64;
    /// ‖R − I‖_F.
    fn rotation_part_norm(&self) -> f64;
    /// ‖E − I₄‖_F of the 4×4 matrix.
    fn full_norm(&self) -> f64;
    /// The translation multiplied by `s` (evo `scale`).
    #[must_use]
    fn scaled(&self, s: f64) -> Self;
    /// The pose with the rotation `q` (exact) and the translation `t`.
    #[must_use]
    fn with_rotation(&self, q: Quat, t: Vector3) -> Self;
}

impl PoseOps for Pose3 {
    fn from_pose3(pose: Pose3) -> Self {
        pose
    }
    fn from_entry(entry: &Entry, _repr: Representation) -> Self {
        entry.pose
    }
    fn translation(&self) -> Vector3 {
        Pose3::translation(*self)
    }
    fn rotation_rows(&self) -> Mat3<f64> {
        self.rotation().to_matrix()
    }
    fn compose(&self, other: &Self) -> Self {
        Pose3::compose(*self, *other)
    }
    fn inverse(&self) -> Self {
        Pose3::inverse(*self)
    }
    fn rotation_angle(&self) -> f64 {
        self.rotation().angle()
    }
    fn rotation_part_norm(&self) -> f64 {
        // ‖R − I‖²_F = 2(3 − tr R) = 8 sin²(θ/2) = 8‖v‖² for the unit quaternion (v, w).
        8f64.sqrt() * self.rotation().vector().norm()
    }
    fn full_norm(&self) -> f64 {
        (8.0 * self.rotation().vector().norm_squared() + Pose3::translation(*self).norm_squared())
            .sqrt()
    }
    fn scaled(&self, s: f64) -> Self {
        Pose3::from_parts(self.rotation(), Pose3::translation(*self) * s)
    }
    fn with_rotation(&self, q: Quat, t: Vector3) -> Self {
        Pose3::from_parts(q, t)
    }
}

/// A pose as a 3×3 matrix (rows) and a translation, used as written: nothing is
/// projected onto SO(3).
///
/// ```
/// use posekit_traj::pose::{MatrixPose, PoseOps};
/// use posekit::Vector3;
/// // A KITTI matrix printed with 7 digits: not orthonormal to rounding.
/// let r = [[0.9999978, 5.272628e-4, -2.066935e-3],
///          [-5.296506e-4, 0.9999992, -1.154865e-3],
///          [2.066324e-3, 1.155958e-3, 0.9999971]];
/// let p = MatrixPose::new(r, Vector3::new(-0.0469, -0.0284, 0.8587));
/// let e = p.between(&p); // Rᵀ R ≠ I exactly
/// assert!(e.rotation_part_norm() > 1e-8 && e.rotation_part_norm() < 1e-5);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MatrixPose {
    /// The rotation part, rows.
    pub rotation: Mat3<f64>,
    /// The translation.
    pub translation: Vector3,
}

impl MatrixPose {
    /// The pose `[rotation | translation]`.
    #[must_use]
    pub const fn new(rotation: Mat3<f64>, translation: Vector3) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// The inverse of the 4×4 matrix by Gauss–Jordan elimination with partial pivoting
    /// (not by transposition): the KITTI devkit's `Matrix::inv`. `None` if singular.
    #[must_use]
    pub fn general_inverse(&self) -> Option<Self> {
        let r = &self.rotation;
        let t = self.translation.to_array();
        let mut a = [[0.0_f64; 8]; 4];
        for i in 0..3 {
            a[i][..3].copy_from_slice(&r[i]);
            a[i][3] = t[i];
        }
        a[3][3] = 1.0;
        for (i, row) in a.iter_mut().enumerate() {
            row[4 + i] = 1.0;
        }
        for col in 0..4 {
            let pivot = (col..4).max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))?;
            if a[pivot][col] == 0.0 {
                return None;
            }
            a.swap(col, pivot);
            let p = a[col][col];
            for v in &mut a[col] {
                *v /= p;
            }
            let pivot_row = a[col];
            for (row, r) in a.iter_mut().enumerate() {
                let f = r[col];
                if row != col && f != 0.0 {
                    for (v, p) in r.iter_mut().zip(&pivot_row) {
                        *v -= f * p;
                    }
                }
            }
        }
        let mut rotation = [[0.0; 3]; 3];
        for i in 0..3 {
            rotation[i].copy_from_slice(&a[i][4..7]);
        }
        Some(Self::new(rotation, Vector3::new(a[0][7], a[1][7], a[2][7])))
    }
}

fn mat_mul(a: &Mat3<f64>, b: &Mat3<f64>) -> Mat3<f64> {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    out
}

fn mat_vec(a: &Mat3<f64>, v: Vector3) -> Vector3 {
    let v = v.to_array();
    Vector3::new(
        a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
        a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
        a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2],
    )
}

fn transpose(a: &Mat3<f64>) -> Mat3<f64> {
    let mut out = [[0.0; 3]; 3];
    for (i, row) in a.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            out[j][i] = v;
        }
    }
    out
}

/// ‖R − I‖²_F.
fn rotation_part_norm_squared(r: &Mat3<f64>) -> f64 {
    let mut s = 0.0;
    for (i, row) in r.iter().enumerate() {
        for (j, &v) in row.iter().enumerate() {
            let d = if i == j { v - 1.0 } else { v };
            s += d * d;
        }
    }
    s
}

impl PoseOps for MatrixPose {
    fn from_pose3(pose: Pose3) -> Self {
        Self::new(pose.rotation().to_matrix(), pose.translation())
    }
    fn from_entry(entry: &Entry, repr: Representation) -> Self {
        if repr == Representation::Matrix {
            let r = &entry.raw_rotation;
            Self::new(
                [[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]],
                entry.pose.translation(),
            )
        } else {
            Self::from_pose3(entry.pose)
        }
    }
    fn translation(&self) -> Vector3 {
        self.translation
    }
    fn rotation_rows(&self) -> Mat3<f64> {
        self.rotation
    }
    fn compose(&self, other: &Self) -> Self {
        Self::new(
            mat_mul(&self.rotation, &other.rotation),
            mat_vec(&self.rotation, other.translation) + self.translation,
        )
    }
    fn inverse(&self) -> Self {
        let rt = transpose(&self.rotation);
        Self::new(rt, -mat_vec(&rt, self.translation))
    }
    fn rotation_angle(&self) -> f64 {
        // NaN only for a degenerate matrix, which the evaluation reports as an error.
        Quat::nearest_to_matrix(self.rotation).map_or(f64::NAN, Quat::angle)
    }
    fn rotation_part_norm(&self) -> f64 {
        rotation_part_norm_squared(&self.rotation).sqrt()
    }
    fn full_norm(&self) -> f64 {
        (rotation_part_norm_squared(&self.rotation) + self.translation.norm_squared()).sqrt()
    }
    fn scaled(&self, s: f64) -> Self {
        Self::new(self.rotation, self.translation * s)
    }
    fn with_rotation(&self, q: Quat, t: Vector3) -> Self {
        Self::new(q.to_matrix(), t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose(rv: [f64; 3], t: [f64; 3]) -> Pose3 {
        Pose3::from_parts(
            Quat::from_rotvec(Vector3::from(rv)).unwrap(),
            Vector3::from(t),
        )
    }

    #[test]
    fn both_types_agree_on_rotations() {
        let a = pose([0.3, -0.2, 1.1], [1.0, 2.0, -3.0]);
        let b = pose([-0.5, 0.1, 0.2], [0.5, -1.0, 4.0]);
        let (ma, mb) = (MatrixPose::from_pose3(a), MatrixPose::from_pose3(b));
        let e = a.between(&b);
        let me = ma.between(&mb);
        assert!((e.translation() - me.translation()).norm() < 1e-14);
        assert!((e.rotation_angle() - me.rotation_angle()).abs() < 1e-14);
        assert!((e.rotation_part_norm() - me.rotation_part_norm()).abs() < 1e-14);
        assert!((e.full_norm() - me.full_norm()).abs() < 1e-14);
        // The general inverse of a rigid transform is its transposed inverse.
        let gi = ma.general_inverse().unwrap();
        let ti = ma.inverse();
        for i in 0..3 {
            for j in 0..3 {
                assert!((gi.rotation[i][j] - ti.rotation[i][j]).abs() < 1e-15);
            }
        }
        assert!((gi.translation - ti.translation).norm() < 1e-14);
    }

    #[test]
    fn general_inverse_inverts_any_matrix() {
        let m = MatrixPose::new(
            [[2.0, 1.0, 0.0], [0.0, 3.0, 1.0], [1.0, 0.0, 1.0]],
            Vector3::new(1.0, -2.0, 0.5),
        );
        let inv = m.general_inverse().unwrap();
        let id = m.compose(&inv);
        for i in 0..3 {
            for j in 0..3 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((id.rotation[i][j] - want).abs() < 1e-15, "{id:?}");
            }
        }
        assert!(id.translation.norm() < 1e-15);
        let singular = MatrixPose::new(
            [[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 0.0, 1.0]],
            Vector3::ZERO,
        );
        assert!(singular.general_inverse().is_none());
    }
}
