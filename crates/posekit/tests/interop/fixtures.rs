//! The rotations of the accuracy fixtures (mpmath references; tests/fixtures/README.md), and
//! the measures the tests share.
#![allow(dead_code)] // each feature's module uses some of these

use posekit::{Quat, Rot3};

const ROTATIONS: &str = include_str!("../fixtures/rotations.jsonl");

/// One fixture rotation: the f64 nearest to each component of the exact unit quaternion
/// (canonical, w ≥ 0) and of the exact matrix (rows), as mpmath computed them.
pub struct Rotation {
    pub quat: [f64; 4],
    pub rows: [[f64; 3]; 3],
}

impl Rotation {
    /// The quaternion, taken as it is (it is unit to rounding).
    pub fn q(&self) -> Quat {
        let [x, y, z, w] = self.quat;
        Quat::from_xyzw_unchecked(x, y, z, w)
    }

    /// The matrix, taken as it is (it is orthonormal to rounding).
    pub fn r(&self) -> Rot3 {
        Rot3::from_rows_unchecked(self.rows)
    }
}

/// Every record of rotations.jsonl; fails if the file is missing or nearly empty.
pub fn rotations() -> Vec<Rotation> {
    let hi = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .expect("a list of [hi, lo] pairs")
            .iter()
            .map(|pair| pair[0].as_f64().expect("a number"))
            .collect()
    };
    let all: Vec<Rotation> = ROTATIONS
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let rec: serde_json::Value = serde_json::from_str(line).expect("fixture line parses");
            let q = hi(&rec["ref"]["quat"]);
            let m = hi(&rec["ref"]["matrix"]);
            Rotation {
                quat: [q[0], q[1], q[2], q[3]],
                rows: [[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]],
            }
        })
        .collect();
    assert!(
        all.len() > 1000,
        "fixtures are missing: only {} records",
        all.len()
    );
    all
}

/// The distance from |x| to the next larger f64.
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

/// max |a_ij − b_ij| in ulps of the largest |b_ij| (how the accuracy tests measure matrices).
pub fn matrix_ulps(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> f64 {
    let scale = b.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = a
        .iter()
        .flatten()
        .zip(b.iter().flatten())
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    worst / ulp(scale)
}

/// max |a_i ∓ b_i| in ulps of the largest |b_i|, for the better sign (the double cover).
pub fn quat_ulps(a: [f64; 4], b: [f64; 4]) -> f64 {
    let scale = b.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let worst = |sign: f64| {
        a.iter()
            .zip(&b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - sign * y).abs()))
    };
    worst(1.0).min(worst(-1.0)) / ulp(scale)
}

/// A few translations of different magnitudes for the pose tests: the i-th of the cycle.
pub fn translation(i: usize) -> [f64; 3] {
    let s = [1.0, 1e-9, 1e6, 0.0, 3.5][i % 5];
    [s * 0.3, -s * 1.7, s * 2.9]
}
