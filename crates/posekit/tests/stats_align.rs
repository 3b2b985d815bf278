//! Tests of `posekit::stats` (distances, means, random rotations) and `posekit::align`
//! (Wahba's problem, Kabsch/Umeyama), for `f64` and `f32`.
//!
//! | section | what | reference |
//! |---|---|---|
//! | 1 | distances: closed forms in θ, sign invariance (bit for bit), matrix = quaternion forms | `std` sin/cos of the constructed angle; the definitions evaluated directly |
//! | 2 | chordal mean: exactly symmetric sets, invariances, errors | sets whose mean is known exactly; `Rot3::nearest(Σ wᵢ Rᵢ)` (another code path) |
//! | 3 | geodesic (Karcher) mean: one-parameter subgroups, invariances, stationarity | the mean angle; Σ wᵢ log(m⁻¹qᵢ) = 0 |
//! | 4 | `random_quat` (feature `rand`): uniformity, with a negative control | Haar-measure laws: θ CDF (θ − sin θ)/π, R·e uniform on S², E[qqᵀ] = I/4, E[R] = 0 |
//! | 5 | `align_vectors`: SciPy's documented and computed outputs, exact rotations, invariances, errors | SciPy 1.17.1 values (literals below); `Rot3::nearest(B)`; Markley's (tr F·I − F)⁻¹ |
//! | 6 | `align_points`: exact similarity transforms, weights, optimality, errors | the transform the data was made with |
//!
//! Tolerances are in units of the scalar's ε. Where a result is an eigenvector, the bound is
//! stated in terms of the eigengap: the inputs are rounded, and a perturbation δ of the
//! 4×4 matrix moves the eigenvector by ~δ/gap.

#![allow(clippy::needless_range_loop)] // the 3×3 and 4×4 formulas are written with indices

use core::f64::consts::{FRAC_1_SQRT_2, PI, SQRT_2};
use posekit::align::{align_points, align_vectors};
use posekit::stats::{
    chordal_distance, chordal_mean, chordal_mean_with_gap, geodesic_distance, geodesic_mean,
    geodesic_mean_with, quat_chordal_distance, quat_geodesic_distance, quat_inner_product_distance,
    quat_norm_distance,
};
use posekit::{Error, Quat, Real, Rot3, Vector3};
use proptest::prelude::*;

// =============================================================================================
// Helpers
// =============================================================================================

fn config() -> ProptestConfig {
    let mut c = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        c.cases = 256;
    }
    c.failure_persistence = None;
    c
}

fn v3<T: Real>(x: f64, y: f64, z: f64) -> Vector3<T> {
    Vector3::new(T::from_f64(x), T::from_f64(y), T::from_f64(z))
}

fn quat<T: Real>(q: [f64; 4]) -> Quat<T> {
    Quat::from_array(q.map(T::from_f64)).expect("test quaternion")
}

fn rotvec<T: Real>(x: f64, y: f64, z: f64) -> Quat<T> {
    Quat::from_rotvec(v3(x, y, z)).expect("test rotation vector")
}

/// A small deterministic generator (SplitMix64) for the seeded, non-proptest samples.
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [−1, 1).
    fn sym(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
    fn vector(&mut self) -> [f64; 3] {
        [self.sym(), self.sym(), self.sym()]
    }
    /// A rotation vector of norm < `max_angle`.
    fn rotvec(&mut self, max_angle: f64) -> [f64; 3] {
        loop {
            let v = self.vector();
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if n > 1e-3 && n < 1.0 {
                return v.map(|c| c * max_angle);
            }
        }
    }
}

fn mat_mul(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut o = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            o[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    o
}

fn transpose(a: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut o = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            o[i][j] = a[j][i];
        }
    }
    o
}

fn inverse3(m: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c = |i: usize, j: usize| {
        let (r0, r1) = ((i + 1) % 3, (i + 2) % 3);
        let (c0, c1) = ((j + 1) % 3, (j + 2) % 3);
        m[r0][c0] * m[r1][c1] - m[r0][c1] * m[r1][c0]
    };
    let det: f64 = (0..3).map(|j| m[0][j] * c(0, j)).sum();
    let mut o = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            o[j][i] = c(i, j) / det; // adjugate = transposed cofactors
        }
    }
    o
}

fn max_abs_diff(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> f64 {
    let mut m: f64 = 0.0;
    for i in 0..3 {
        for j in 0..3 {
            m = m.max((a[i][j] - b[i][j]).abs());
        }
    }
    m
}

// =============================================================================================
// Generators
// =============================================================================================

/// A unit axis, from a non-degenerate direction.
fn axis() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-1.0..1.0f64)
        .prop_filter("non-zero", |v| v.iter().map(|c| c * c).sum::<f64>() > 1e-2)
        .prop_map(|v| {
            let n = v.iter().map(|c| c * c).sum::<f64>().sqrt();
            v.map(|c| c / n)
        })
}

/// A rotation angle in [0, π], weighted to the hard cases: tiny, and π exactly or within ε
/// to 1e-3 of it.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => 0.0..PI,
        1 => (-15.0..-2.0f64).prop_map(|e| 10f64.powf(e)),
        1 => (-15.0..-3.0f64).prop_map(|e| PI - 10f64.powf(e)),
        1 => Just(PI),
        1 => Just(0.0),
    ]
}

/// A quaternion [x, y, z, w] of a rotation by `angle()` about `axis()`, either sign.
fn raw_quat() -> impl Strategy<Value = [f64; 4]> {
    (axis(), angle(), any::<bool>()).prop_map(|(u, t, neg)| {
        let (s, c) = (t / 2.0).sin_cos();
        let q = [u[0] * s, u[1] * s, u[2] * s, c];
        if neg {
            q.map(|x| -x)
        } else {
            q
        }
    })
}

/// A rotation vector with norm below `max`.
fn small_rotvec(max: f64) -> impl Strategy<Value = [f64; 3]> {
    (axis(), 0.0..max).prop_map(|(u, t)| u.map(|c| c * t))
}

/// 2 to 12 rotations within `spread` radians of a random centre, with random signs.
fn cluster(spread: f64) -> impl Strategy<Value = Vec<[f64; 4]>> {
    (
        raw_quat(),
        prop::collection::vec((small_rotvec(spread), any::<bool>()), 2..12),
    )
        .prop_map(|(c, offsets)| {
            let c = Quat::from_array(c).unwrap();
            offsets
                .into_iter()
                .map(|(r, neg)| {
                    let q = c * Quat::from_rotvec(Vector3::from(r)).unwrap();
                    if neg {
                        (-q).to_array()
                    } else {
                        q.to_array()
                    }
                })
                .collect()
        })
}

fn weights(n: usize) -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(0.05..3.0f64, n)
}

// =============================================================================================
// 1. Distances
// =============================================================================================

/// All quaternion distances of (a, b), in one array for comparisons.
fn quat_distances<T: Real>(a: Quat<T>, b: Quat<T>) -> [T; 4] {
    [
        quat_chordal_distance(a, b),
        quat_geodesic_distance(a, b),
        quat_norm_distance(a, b),
        quat_inner_product_distance(a, b),
    ]
}

/// d(a, b) = d(a, −b) = d(−a, b) = d(−a, −b) bit for bit, = d(b, a); and the quaternion and
/// matrix forms agree; and the distances are the right functions of one another and match
/// their definitions (min(‖a−b‖, ‖a+b‖); 1 − |a·b| to ε absolute).
fn prop_distances<T: Real>(qa: [f64; 4], qb: [f64; 4]) -> Result<(), TestCaseError> {
    let (a, b) = (quat::<T>(qa), quat::<T>(qb));
    let d = quat_distances(a, b);
    prop_assert_eq!(d, quat_distances(a, -b));
    prop_assert_eq!(d, quat_distances(-a, b));
    prop_assert_eq!(d, quat_distances(-a, -b));
    let [chord, theta, phi2, phi4] = d.map(T::to_f64);
    let e = T::EPSILON.to_f64();
    // Symmetric to rounding (b* ⊗ a is the conjugate of a* ⊗ b, computed differently; for
    // two rounded inputs only absolute accuracy ~ε is attainable, ALGORITHMS.md A.10).
    let swapped = quat_distances(b, a).map(T::to_f64);
    for (x, y) in swapped.iter().zip([chord, theta, phi2, phi4]) {
        prop_assert!((x - y).abs() <= 8.0 * e);
    }
    prop_assert!(theta >= 0.0 && theta <= T::PI.to_f64());
    // Matrix forms.
    let (ra, rb) = (a.to_rot3(), b.to_rot3());
    prop_assert!((chordal_distance(ra, rb).to_f64() - chord).abs() <= 16.0 * e);
    prop_assert!((geodesic_distance(ra, rb).to_f64() - theta).abs() <= 16.0 * e);
    // Functions of θ (each to a few ulp relative given θ).
    let rel = |x: f64, y: f64| (x - y).abs() <= 8.0 * e * y.abs().max(f64::MIN_POSITIVE);
    prop_assert!(
        rel(chord, 8f64.sqrt() * (theta / 2.0).sin()),
        "{chord} {theta}"
    );
    prop_assert!(rel(phi2, 2.0 * (theta / 4.0).sin()), "{phi2} {theta}");
    prop_assert!(
        rel(phi4, 2.0 * (theta / 4.0).sin().powi(2)),
        "{phi4} {theta}"
    );
    // Definitions, directly.
    let (xa, xb) = (a.to_array().map(T::to_f64), b.to_array().map(T::to_f64));
    let minus = (0..4).map(|i| (xa[i] - xb[i]).powi(2)).sum::<f64>().sqrt();
    let plus = (0..4).map(|i| (xa[i] + xb[i]).powi(2)).sum::<f64>().sqrt();
    prop_assert!((phi2 - minus.min(plus)).abs() <= 8.0 * e);
    let dot = (0..4).map(|i| xa[i] * xb[i]).sum::<f64>().abs();
    prop_assert!((phi4 - (1.0 - dot)).abs() <= 8.0 * e);
    Ok(())
}

fn check_distance_closed_forms<T: Real>() {
    // a = identity (exact), b = exp(θu): every distance is a closed form of θ, to a few ulp
    // relative (b is within an ulp or two of the exact rotation by θ).
    let e = T::EPSILON.to_f64();
    for &t in &[1e-12, 1e-8, 1e-4, 0.3, 1.0, 2.0, 3.0, PI - 1e-6, PI] {
        for u in [[1.0, 0.0, 0.0], [0.0, -0.6, 0.8], [0.48, 0.6, -0.64]] {
            let b = rotvec::<T>(u[0] * t, u[1] * t, u[2] * t);
            let t_t = T::from_f64(t).to_f64(); // the angle as representable in T
            let [chord, theta, phi2, phi4] = quat_distances(Quat::IDENTITY, b).map(T::to_f64);
            let rel = |x: f64, y: f64, k: f64| (x - y).abs() <= k * e * y;
            assert!(rel(theta, t_t, 8.0), "θ {t}: {theta}");
            assert!(
                rel(chord, 8f64.sqrt() * (t_t / 2.0).sin(), 8.0),
                "chord {t}"
            );
            assert!(rel(phi2, 2.0 * (t_t / 4.0).sin(), 8.0), "Φ₂ {t}");
            assert!(rel(phi4, 2.0 * (t_t / 4.0).sin().powi(2), 12.0), "Φ₄ {t}");
            let m = chordal_distance(Rot3::IDENTITY, b.to_rot3()).to_f64();
            // The matrix entries of b carry absolute rounding ~ε, so only near 0 relative.
            assert!((m - chord).abs() <= 8.0 * e * chord.max(1.0), "‖I − R‖ {t}");
        }
    }
    // Two rotations about one axis: the distance is the difference of the angles.
    let a = rotvec::<T>(0.0, 0.0, 0.25);
    let b = rotvec::<T>(0.0, 0.0, -0.5);
    assert!((quat_geodesic_distance(a, b).to_f64() - 0.75).abs() <= 4.0 * e);
    // Extremes: the identity to itself is 0 in every distance; a half turn is at the maxima.
    assert_eq!(
        quat_distances(Quat::<T>::IDENTITY, Quat::IDENTITY),
        [T::ZERO; 4]
    );
    let h = quat::<T>([0.0, 1.0, 0.0, 0.0]);
    let [chord, theta, phi2, phi4] = quat_distances(Quat::IDENTITY, h).map(T::to_f64);
    assert!((chord - 8f64.sqrt()).abs() <= 2.0 * e * 3.0);
    assert!((theta - PI).abs() <= 2.0 * e * 4.0);
    assert!((phi2 - SQRT_2).abs() <= 2.0 * e * 2.0);
    assert!((phi4 - 1.0).abs() <= 2.0 * e);
}

#[test]
fn distance_closed_forms() {
    check_distance_closed_forms::<f64>();
    check_distance_closed_forms::<f32>();
}

#[test]
fn distances_do_not_cancel_or_underflow() {
    // 1 − |a·b| for θ = 1e-9: the dot product rounds to 1 exactly, the distance does not.
    let a = rotvec::<f64>(1e-9, 0.0, 0.0);
    assert_eq!(1.0 - Quat::IDENTITY.dot(a).abs(), 0.0);
    let d = quat_inner_product_distance(Quat::IDENTITY, a);
    assert!((d - 2.0 * (1e-9_f64 / 4.0).sin().powi(2)).abs() <= 4e-16 * d);
    // θ = 1e-170: the squares of the matrix differences underflow unless rescaled.
    let b = Rot3::from_rotvec(Vector3::new(0.0, 0.0, 1e-170)).unwrap();
    let want = SQRT_2 * 1e-170; // ‖I − R‖_F = √8·sin(θ/2)
    assert!((chordal_distance(Rot3::IDENTITY, b) - want).abs() <= 4e-16 * want);
    let q = Quat::from_rotvec(Vector3::new(0.0, 0.0, 1e-170)).unwrap();
    assert!((quat_chordal_distance(Quat::IDENTITY, q) - want).abs() <= 4e-16 * want);
    assert_eq!(quat_geodesic_distance(Quat::IDENTITY, q), 1e-170);
}

// =============================================================================================
// 2. Chordal mean
// =============================================================================================

fn check_chordal_mean_exact<T: Real>() {
    let e = T::EPSILON.to_f64();
    // ±α about z (and the same about x and y by permuting components): M is diagonal,
    // diag(sin², cos²) on (axis, w), so the mean is exactly the identity and the gap is
    // cos α — down to a gap of 1.7e-4.
    for &deg in &[1.0, 30.0, 60.0, 85.0, 89.0, 89.99] {
        let (s, c) = (f64::to_radians(deg) / 2.0).sin_cos();
        for k in 0..3 {
            let mut p = [0.0, 0.0, 0.0, c];
            p[k] = s;
            let mut m = p;
            m[k] = -s;
            let (qp, qm) = (quat::<T>(p), quat::<T>(m));
            let r = chordal_mean_with_gap(&[qp, qm, -qm], Some(&[T::TWO, T::ONE, T::ONE])).unwrap();
            assert_eq!(r.rotation, Quat::IDENTITY, "±{deg}° about axis {k}");
            let gap = f64::to_radians(deg).cos();
            assert!(
                (r.eigengap().to_f64() - gap).abs() <= 8.0 * e,
                "{deg}: {}",
                r.eigengap()
            );
            let sum: f64 = r.eigenvalues.iter().map(|v| v.to_f64()).sum();
            assert!((sum - 1.0).abs() <= 8.0 * e);
        }
    }
    // A single rotation, or copies of it, is its own mean (canonical sign).
    let q = rotvec::<T>(0.3, -2.0, 1.1);
    let mean = chordal_mean(&[-q, q, q], None).unwrap();
    assert!(mean.angle_to(q).to_f64() <= 8.0 * e);
    assert!(mean.w() >= T::ZERO);
    // Symmetric about c: {c·d, c·d⁻¹} has mean c for any d with angle < 90°. The products
    // are rounded, which moves the exact mean of the rounded inputs by ~2ε/gap (gap =
    // cos θ_d ≥ 0.5 here).
    let mut rng = SplitMix(7);
    for _ in 0..50 {
        let cv = rng.rotvec(PI);
        let dv = rng.rotvec(1.0);
        let c = rotvec::<T>(cv[0], cv[1], cv[2]);
        let d = rotvec::<T>(dv[0], dv[1], dv[2]);
        let mean = chordal_mean(&[c * d, c * d.inverse()], None).unwrap();
        assert!(mean.angle_to(c).to_f64() <= 16.0 * e, "{:?}", mean);
    }
}

#[test]
fn chordal_mean_of_exactly_symmetric_sets() {
    check_chordal_mean_exact::<f64>();
    check_chordal_mean_exact::<f32>();
}

#[test]
fn chordal_mean_is_the_nearest_rotation_to_the_mean_matrix() {
    // Hartley et al. 2013: the chordal L2 mean is proj_SO(3)(Σ wᵢ Rᵢ). Rot3::nearest takes
    // another code path (polar factor / Bar-Itzhack on the 3×3 sum). Spread up to π: small
    // gaps; the bound is (16 ε)/gap.
    let mut rng = SplitMix(11);
    let mut worst: f64 = 0.0;
    for case in 0..300 {
        let n = 2 + case % 9;
        let spread = [0.1, 1.0, 2.0, PI][case % 4];
        let c = rng.rotvec(PI);
        let c = rotvec::<f64>(c[0], c[1], c[2]);
        let qs: Vec<Quat> = (0..n)
            .map(|_| {
                let d = rng.rotvec(spread);
                c * rotvec::<f64>(d[0], d[1], d[2])
            })
            .collect();
        let ws: Vec<f64> = (0..n).map(|_| 1.5 + rng.sym()).collect();
        let mut sum = [[0.0; 3]; 3];
        for (q, w) in qs.iter().zip(&ws) {
            let m = q.to_matrix();
            for i in 0..3 {
                for j in 0..3 {
                    sum[i][j] += w * m[i][j];
                }
            }
        }
        let Ok(mean) = chordal_mean_with_gap(&qs, Some(&ws)) else {
            continue;
        };
        let nearest = Rot3::nearest(sum).unwrap().to_quat();
        let err = mean.rotation.angle_to(nearest) * mean.eigengap();
        worst = worst.max(err / f64::EPSILON);
        assert!(err <= 16.0 * f64::EPSILON, "case {case}: {err:e}");
    }
    println!("chordal mean vs proj(Σ w R): max angle·gap = {worst:.2} ε");
}

/// mean{c ⊗ qᵢ} = c ⊗ mean{qᵢ}, mean{qᵢ ⊗ c} = mean{qᵢ} ⊗ c, independent of input signs
/// (bit for bit) and of a power-of-two weight scale (bit for bit).
fn prop_chordal_mean_invariance<T: Real>(
    qs: Vec<[f64; 4]>,
    ws: Vec<f64>,
    c: [f64; 4],
) -> Result<(), TestCaseError> {
    let qs: Vec<Quat<T>> = qs.into_iter().map(quat).collect();
    let ws: Vec<T> = ws.into_iter().map(T::from_f64).collect();
    let c = quat::<T>(c);
    let m = chordal_mean_with_gap(&qs, Some(&ws)).unwrap();
    let gap = m.eigengap().to_f64();
    let e = T::EPSILON.to_f64();
    let tol = 8.0 * e + 8.0 * e / gap; // inputs rotated: each moved by ~2ε
    let left: Vec<Quat<T>> = qs.iter().map(|q| c * *q).collect();
    let ml = chordal_mean(&left, Some(&ws)).unwrap();
    prop_assert!(ml.angle_to(c * m.rotation).to_f64() <= tol);
    let right: Vec<Quat<T>> = qs.iter().map(|q| *q * c).collect();
    let mr = chordal_mean(&right, Some(&ws)).unwrap();
    prop_assert!(mr.angle_to(m.rotation * c).to_f64() <= tol);
    let flipped: Vec<Quat<T>> = qs
        .iter()
        .enumerate()
        .map(|(i, q)| if i % 2 == 0 { -*q } else { *q })
        .collect();
    prop_assert_eq!(chordal_mean_with_gap(&flipped, Some(&ws)), Ok(m));
    let scaled: Vec<T> = ws.iter().map(|w| *w * T::from_f64(1024.0)).collect();
    prop_assert_eq!(chordal_mean_with_gap(&qs, Some(&scaled)), Ok(m));
    // Equal weights = no weights.
    let ones = vec![T::ONE; qs.len()];
    prop_assert_eq!(
        chordal_mean_with_gap(&qs, Some(&ones)),
        chordal_mean_with_gap(&qs, None)
    );
    Ok(())
}

#[test]
fn chordal_mean_errors() {
    let q = rotvec::<f64>(0.1, 0.2, 0.3);
    let none: &[Quat] = &[];
    assert_eq!(
        chordal_mean(none, None),
        Err(Error::Empty { what: "rotations" })
    );
    assert_eq!(
        chordal_mean(&[q, q], Some(&[1.0])),
        Err(Error::WrongLength {
            expected: 2,
            found: 1
        })
    );
    assert!(matches!(
        chordal_mean(&[q, q], Some(&[1.0, f64::NAN])),
        Err(Error::NonFinite { .. })
    ));
    assert!(matches!(
        chordal_mean(&[q, q], Some(&[1.0, f64::INFINITY])),
        Err(Error::NonFinite { .. })
    ));
    assert_eq!(
        chordal_mean(&[q, q], Some(&[1.0, -0.5])),
        Err(Error::NegativeWeight { index: 1 })
    );
    assert_eq!(
        chordal_mean(&[q, q], Some(&[0.0, -0.0])),
        Err(Error::ZeroNorm)
    );
    // A non-finite quaternion can only come from the unchecked constructor.
    let bad = Quat::from_xyzw_unchecked(f64::NAN, 0.0, 0.0, 1.0);
    assert!(matches!(
        chordal_mean(&[q, bad], None),
        Err(Error::NonFinite { .. })
    ));
    // Not unique: two rotations 180° apart (double top eigenvalue), and the identity with
    // the three half turns about the axes (M = I/4).
    let hx = Quat::from_xyzw(1.0, 0.0, 0.0, 0.0).unwrap();
    let hy = Quat::from_xyzw(0.0, 1.0, 0.0, 0.0).unwrap();
    let hz = Quat::from_xyzw(0.0, 0.0, 1.0, 0.0).unwrap();
    let i = Quat::IDENTITY;
    let e = Err(Error::NoUniqueNearestRotation);
    assert_eq!(chordal_mean(&[i, hx], None), e);
    assert_eq!(chordal_mean(&[q, q * hy], None), e);
    assert_eq!(chordal_mean(&[i, hx, hy, hz], None), e);
    assert_eq!(geodesic_mean(&[i, hx], None), e);
    // …but unequal weights make it unique again.
    assert_eq!(chordal_mean(&[i, hx], Some(&[1.0, 1.01])), Ok(hx));
    // Zero weights drop a rotation.
    assert_eq!(chordal_mean(&[hx, hy], Some(&[0.0, 2.0])), Ok(hy));
}

// =============================================================================================
// 3. Geodesic (Karcher) mean
// =============================================================================================

fn check_geodesic_mean_exact<T: Real>() {
    let e = T::EPSILON.to_f64();
    // On a one-parameter subgroup the Karcher mean is the (weighted) mean angle, for angles
    // within an arc shorter than π.
    for (angles, w) in [
        (vec![0.0, 0.2, 1.0], vec![1.0, 1.0, 1.0]),
        (vec![-1.2, 0.4, 1.4, 0.1], vec![0.5, 2.0, 1.0, 3.0]),
        (vec![2.0, 2.5, 3.0, 3.1], vec![1.0, 1.0, 1.0, 4.0]),
    ] {
        let expected: f64 =
            angles.iter().zip(&w).map(|(a, w)| a * w).sum::<f64>() / w.iter().sum::<f64>();
        for u in [[0.0, 0.0, 1.0], [0.6, 0.0, -0.8], [0.48, 0.6, 0.64]] {
            let qs: Vec<Quat<T>> = angles
                .iter()
                .map(|t| rotvec::<T>(u[0] * t, u[1] * t, u[2] * t))
                .collect();
            let ws: Vec<T> = w.iter().map(|x| T::from_f64(*x)).collect();
            let m = geodesic_mean(&qs, Some(&ws)).unwrap();
            let want = rotvec::<T>(u[0] * expected, u[1] * expected, u[2] * expected);
            assert!(
                m.angle_to(want).to_f64() <= 16.0 * e,
                "{angles:?}: {}",
                m.angle_to(want)
            );
            assert!(m.w() >= T::ZERO);
        }
    }
}

#[test]
fn geodesic_mean_on_a_subgroup_is_the_mean_angle() {
    check_geodesic_mean_exact::<f64>();
    check_geodesic_mean_exact::<f32>();
}

/// Invariances as for the chordal mean, and stationarity: Σ wᵢ log(m⁻¹ qᵢ) = 0.
fn prop_geodesic_mean<T: Real>(
    qs: Vec<[f64; 4]>,
    ws: Vec<f64>,
    c: [f64; 4],
) -> Result<(), TestCaseError> {
    let qs: Vec<Quat<T>> = qs.into_iter().map(quat).collect();
    let ws: Vec<T> = ws.into_iter().map(T::from_f64).collect();
    let c = quat::<T>(c);
    let e = T::EPSILON.to_f64();
    let m = geodesic_mean(&qs, Some(&ws)).unwrap();
    let mut grad = [0.0; 3];
    let mut total = 0.0;
    for (q, w) in qs.iter().zip(&ws) {
        let l = (m.inverse() * *q).to_rotvec().to_array().map(T::to_f64);
        for k in 0..3 {
            grad[k] += w.to_f64() * l[k];
        }
        total += w.to_f64();
    }
    let g = grad.iter().map(|x| x * x).sum::<f64>().sqrt() / total;
    prop_assert!(g <= 128.0 * e, "gradient {g:e}");
    // Spread ≤ 1 rad: the Karcher functional is well conditioned (Hessian ≳ 1/2).
    let tol = 512.0 * e;
    let left: Vec<Quat<T>> = qs.iter().map(|q| c * *q).collect();
    prop_assert!(
        geodesic_mean(&left, Some(&ws))
            .unwrap()
            .angle_to(c * m)
            .to_f64()
            <= tol
    );
    let right: Vec<Quat<T>> = qs.iter().map(|q| *q * c).collect();
    prop_assert!(
        geodesic_mean(&right, Some(&ws))
            .unwrap()
            .angle_to(m * c)
            .to_f64()
            <= tol
    );
    let flipped: Vec<Quat<T>> = qs.iter().map(|q| -*q).collect();
    prop_assert_eq!(geodesic_mean(&flipped, Some(&ws)), Ok(m));
    Ok(())
}

#[test]
fn geodesic_mean_reports_non_convergence() {
    let qs = [
        rotvec::<f64>(1.0, 0.0, 0.0),
        rotvec(0.0, 1.2, 0.0),
        rotvec(0.0, 0.0, -0.7),
    ];
    // One step from the chordal mean is not enough for a tolerance of 1e-15 rad…
    assert_eq!(
        geodesic_mean_with(&qs, None, 1e-15, 1),
        Err(Error::NotConverged { iterations: 1 })
    );
    assert_eq!(
        Error::NotConverged { iterations: 1 }.to_string(),
        "iteration limit 1 reached without convergence"
    );
    // …a few dozen are.
    let m = geodesic_mean_with(&qs, None, 1e-15, 50).unwrap();
    assert!(m.angle_to(geodesic_mean(&qs, None).unwrap()) < 1e-15);
    assert!(matches!(
        geodesic_mean_with(&qs, None, f64::NAN, 10),
        Err(Error::NonFinite { .. })
    ));
    assert_eq!(
        geodesic_mean_with(&qs, None, -1.0, 10),
        Err(Error::OutOfRange {
            value: -1.0,
            min: 0.0,
            max: f64::INFINITY
        })
    );
    assert!(matches!(
        geodesic_mean_with(&qs, None, f64::INFINITY, 10),
        Err(Error::NonFinite { .. })
    ));
}

// =============================================================================================
// 4. Uniform random rotations
// =============================================================================================

#[cfg(feature = "rand")]
mod random {
    use super::*;
    use posekit::stats::random_quat;
    use rand::SeedableRng;

    /// The Kolmogorov–Smirnov statistic √N·sup|F_N − F| of `sample` against the CDF `cdf`.
    fn ks(mut sample: Vec<f64>, cdf: impl Fn(f64) -> f64) -> f64 {
        sample.sort_by(f64::total_cmp);
        let n = sample.len() as f64;
        let mut d: f64 = 0.0;
        for (i, x) in sample.iter().enumerate() {
            let f = cdf(*x);
            d = d
                .max((f - i as f64 / n).abs())
                .max(((i + 1) as f64 / n - f).abs());
        }
        d * n.sqrt()
    }

    /// P(√N·D > 2.6) < 3e-6 for the Kolmogorov distribution (≈ 2·exp(−2·2.6²)): a correct
    /// generator fails with probability < 1e-5 over the four tests below, and with a fixed
    /// seed never. The negative control fails it by far.
    const KS_LIMIT: f64 = 2.6;

    /// The statistics of a sample of rotations that Haar measure fixes: the angle's CDF
    /// (θ − sin θ)/π, the image of a fixed unit vector uniform on S² (its z uniform in
    /// [−1, 1], its azimuth uniform), E[q qᵀ] = I/4 and E[R] = 0 (each within 5 σ). Returns
    /// the worst statistic relative to its limit (≤ 1: passes).
    fn haar_score(qs: &[[f64; 4]]) -> f64 {
        let n = qs.len() as f64;
        let angles: Vec<f64> = qs
            .iter()
            .map(|q| {
                2.0 * (q[0] * q[0] + q[1] * q[1] + q[2] * q[2])
                    .sqrt()
                    .atan2(q[3].abs())
            })
            .collect();
        let s_angle = ks(angles, |t| (t - t.sin()) / PI) / KS_LIMIT;
        let images: Vec<[f64; 3]> = qs
            .iter()
            .map(|q| {
                let p = Quat::from_array(*q).unwrap() * Vector3::new(0.0, 0.0, 1.0);
                [p.x, p.y, p.z]
            })
            .collect();
        let s_z = ks(images.iter().map(|p| p[2]).collect(), |z| (z + 1.0) / 2.0) / KS_LIMIT;
        let s_az = ks(images.iter().map(|p| p[1].atan2(p[0])).collect(), |a| {
            (a + PI) / (2.0 * PI)
        }) / KS_LIMIT;
        let mut s_moments: f64 = 0.0;
        for i in 0..4 {
            for j in i..4 {
                let m = qs.iter().map(|q| q[i] * q[j]).sum::<f64>() / n;
                // Var(x²) = E x⁴ − 1/16 = 1/8 − 1/16; Var(xy) = E x²y² = 1/24 (unit S³).
                let (want, sd) = if i == j {
                    (0.25, (1.0 / 16.0_f64).sqrt())
                } else {
                    (0.0, (1.0 / 24.0_f64).sqrt())
                };
                s_moments = s_moments.max((m - want).abs() / (5.0 * sd / n.sqrt()));
            }
        }
        let mut mean_r = [[0.0; 3]; 3];
        for q in qs {
            let r = Quat::from_array(*q).unwrap().to_matrix();
            for i in 0..3 {
                for j in 0..3 {
                    mean_r[i][j] += r[i][j] / n;
                }
            }
        }
        // Each entry of a Haar rotation has mean 0 and variance 1/3.
        let s_r = mean_r.iter().flatten().fold(0.0_f64, |m, v| {
            m.max(v.abs() / (5.0 * (1.0 / 3.0_f64).sqrt() / n.sqrt()))
        });
        [s_angle, s_z, s_az, s_moments, s_r]
            .into_iter()
            .fold(0.0, f64::max)
    }

    #[test]
    fn random_quat_is_uniform_f64() {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(20_260_515);
        let qs: Vec<[f64; 4]> = (0..20_000)
            .map(|_| random_quat::<f64, _>(&mut rng).to_array())
            .collect();
        for q in &qs {
            let n: f64 = q.iter().map(|c| c * c).sum();
            assert!((n - 1.0).abs() <= 4.0 * f64::EPSILON);
        }
        let s = haar_score(&qs);
        println!("Haar score f64: {s:.3}");
        assert!(s <= 1.0, "score {s}");
    }

    #[test]
    fn random_quat_is_uniform_f32() {
        let mut rng = rand::rngs::Xoshiro256PlusPlus::seed_from_u64(7);
        let qs: Vec<[f64; 4]> = (0..20_000)
            .map(|_| random_quat::<f32, _>(&mut rng).to_array().map(f64::from))
            .collect();
        let s = haar_score(&qs);
        println!("Haar score f32: {s:.3}");
        assert!(s <= 1.0, "score {s}");
    }

    #[test]
    fn haar_test_rejects_non_uniform_generators() {
        // Negative controls, so that the test above cannot pass by accident: a normalised
        // uniform 4-cube (a classic mistake), uniform angle with uniform axis, and Euler
        // angles drawn uniformly. Each must fail by a wide margin.
        let mut rng = SplitMix(3);
        let cube: Vec<[f64; 4]> = (0..20_000)
            .map(|_| {
                let q = [rng.sym(), rng.sym(), rng.sym(), rng.sym()];
                Quat::from_array(q).unwrap().to_array()
            })
            .collect();
        let angle_axis: Vec<[f64; 4]> = (0..20_000)
            .map(|_| {
                let t = PI * (rng.sym() + 1.0) / 2.0;
                let u = loop {
                    let v = rng.vector();
                    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                    if n > 0.1 && n < 1.0 {
                        break v.map(|c| c / n);
                    }
                };
                Quat::from_rotvec(Vector3::from(u.map(|c| c * t)))
                    .unwrap()
                    .to_array()
            })
            .collect();
        let euler: Vec<[f64; 4]> = (0..20_000)
            .map(|_| {
                let [a, b, c] = [rng.sym() * PI, rng.sym() * PI / 2.0, rng.sym() * PI];
                (rotvec::<f64>(0.0, 0.0, c) * rotvec(0.0, b, 0.0) * rotvec(a, 0.0, 0.0)).to_array()
            })
            .collect();
        for (name, qs) in [("cube", cube), ("angle-axis", angle_axis), ("euler", euler)] {
            let s = haar_score(&qs);
            println!("Haar score {name}: {s:.2}");
            assert!(s > 3.0, "{name} passed the uniformity test: {s}");
        }
    }
}

// =============================================================================================
// 5. Wahba's problem (align_vectors)
// =============================================================================================

fn vecs<T: Real>(v: &[[f64; 3]]) -> Vec<Vector3<T>> {
    v.iter().map(|p| v3(p[0], p[1], p[2])).collect()
}

/// Outputs of SciPy 1.17.1, `Rotation.align_vectors(a, b, weights, return_sensitivity)`,
/// printed with `as_quat(canonical=True).tolist()` and `repr(float(rssd))`.
struct ScipyCase {
    a: &'static [[f64; 3]],
    b: &'static [[f64; 3]],
    w: Option<&'static [f64]>,
    quat: [f64; 4],
    rssd: f64,
    sensitivity: Option<[[f64; 3]; 3]>,
}

const SCIPY_CASES: &[ScipyCase] = &[
    // The docstring example (noisy b).
    ScipyCase {
        a: &[[0.0, 1.0, 0.0], [0.0, 1.0, 1.0], [0.0, 1.0, 1.0]],
        b: &[[1.0, 0.0, 0.0], [1.0, 1.1, 0.0], [1.0, 0.9, 0.0]],
        w: None,
        quat: [0.5, 0.5, 0.5, 0.5],
        rssd: 0.141421356237308,
        sensitivity: Some([[0.2, 0.0, 0.0], [0.0, 1.5, 1.0], [0.0, 1.0, 1.0]]),
    },
    // Weighted, four pairs of unrelated vectors.
    ScipyCase {
        a: &[
            [1.0, 2.0, 3.0],
            [0.5, -1.0, 2.0],
            [3.0, 0.0, -1.0],
            [0.1, 0.2, -0.3],
        ],
        b: &[
            [2.0, -1.0, 0.5],
            [1.0, 1.0, 1.0],
            [-1.0, 0.25, 3.0],
            [1.0, 2.0, 3.0],
        ],
        w: Some(&[1.0, 2.0, 0.5, 3.0]),
        quat: [
            0.7203756983956683,
            0.09997896850879061,
            0.6860294670883579,
            -0.020655006737715448,
        ],
        rssd: 7.005953331394574,
        sensitivity: Some([
            [
                0.132352034647352,
                0.006095244620707488,
                0.020683135549032255,
            ],
            [
                0.006095244620707488,
                0.10251991244374374,
                0.023328386038290096,
            ],
            [
                0.020683135549032255,
                0.023328386038290096,
                0.1673609329674932,
            ],
        ]),
    },
    // Special case 1: one pair.
    ScipyCase {
        a: &[[1.0, 0.0, 0.0]],
        b: &[[0.0, 1.0, 0.0]],
        w: None,
        quat: [0.0, 0.0, -FRAC_1_SQRT_2, FRAC_1_SQRT_2], // SciPy: −0.7071067811865475, 0.7071067811865476
        rssd: 0.0,
        sensitivity: None,
    },
    // One pair of different lengths and weight 2: rssd = √2 · |2 − 3|.
    ScipyCase {
        a: &[[2.0, 0.0, 0.0]],
        b: &[[0.0, 3.0, 0.0]],
        w: Some(&[2.0]),
        quat: [0.0, 0.0, -FRAC_1_SQRT_2, FRAC_1_SQRT_2], // SciPy: −0.7071067811865475, 0.7071067811865476
        rssd: SQRT_2,
        sensitivity: None,
    },
    // Opposite single vectors: SciPy's half turn about eᵢ × â, i = argmin |âᵢ|.
    ScipyCase {
        a: &[[1.0, 0.0, 0.0]],
        b: &[[-1.0, 0.0, 0.0]],
        w: None,
        quat: [0.0, 0.0, -1.0, 6.123233995736766e-17],
        rssd: 0.0,
        sensitivity: None,
    },
    ScipyCase {
        a: &[[1.0, 2.0, 3.0]],
        b: &[[-1.0, -2.0, -3.0]],
        w: None,
        quat: [
            0.0,
            -0.8320502943378437,
            0.5547001962252291,
            6.123233995736766e-17,
        ],
        rssd: 0.0,
        sensitivity: None,
    },
    ScipyCase {
        a: &[[0.0, 0.0, 2.0]],
        b: &[[0.0, 0.0, -3.0]],
        w: None,
        quat: [0.0, -1.0, 0.0, 6.123233995736766e-17],
        rssd: 1.0,
        sensitivity: None,
    },
    // Special case 2: one infinite weight (docstring example, then a general one).
    ScipyCase {
        a: &[[0.0, 1.0, 0.0], [0.0, 1.0, 1.0]],
        b: &[[1.0, 0.0, 0.0], [1.0, 1.0, 0.0]],
        w: Some(&[f64::INFINITY, 1.0]),
        quat: [0.5, 0.5, 0.5, 0.5],
        rssd: 0.0,
        sensitivity: None,
    },
    ScipyCase {
        a: &[[1.0, 2.0, 3.0], [0.5, -1.0, 2.0], [3.0, 0.0, -1.0]],
        b: &[[2.0, -1.0, 0.5], [1.0, 1.0, 1.0], [-1.0, 0.25, 3.0]],
        w: Some(&[f64::INFINITY, 2.0, 0.5]),
        quat: [
            0.6768423087527567,
            -0.012366178364072944,
            0.722985658089033,
            0.1379249974169796,
        ],
        rssd: 1.361273636714353,
        sensitivity: None,
    },
];

#[test]
fn align_vectors_matches_scipy() {
    for (k, c) in SCIPY_CASES.iter().enumerate() {
        let sol = align_vectors(&vecs::<f64>(c.a), &vecs::<f64>(c.b), c.w).unwrap();
        let want = Quat::from_array(c.quat).unwrap();
        // SciPy's results are themselves rounded (its SVD, its cos(π/2) = 6e-17).
        assert!(
            sol.rotation.angle_to(want) <= 1e-15,
            "case {k}: {:?}",
            sol.rotation
        );
        assert!(sol.rotation.w() >= 0.0);
        // rssd: the two formulas differ by ~ε·Σ|v|² in the square (SciPy's cancels); 0 is
        // SciPy's rounding noise (3.8e-16 where the exact value is 0).
        assert!(
            (sol.rssd - c.rssd).abs() <= 1e-12 * c.rssd.max(1e-3),
            "case {k}: rssd {} vs {}",
            sol.rssd,
            c.rssd
        );
        match (sol.sensitivity, c.sensitivity) {
            (Some(s), Some(want)) => {
                let scale = want.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
                assert!(max_abs_diff(s, want) <= 1e-13 * scale, "case {k}: {s:?}");
            }
            (None, None) => {}
            (s, w) => panic!("case {k}: sensitivity {s:?}, SciPy {w:?}"),
        }
    }
}

/// B = Σ wᵢ aᵢ bᵢᵀ in plain f64.
fn attitude_profile(a: &[Vector3], b: &[Vector3], w: &[f64]) -> [[f64; 3]; 3] {
    let mut m = [[0.0; 3]; 3];
    for ((a, b), w) in a.iter().zip(b).zip(w) {
        let (a, b) = (a.to_array(), b.to_array());
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] += w * a[i] * b[j];
            }
        }
    }
    m
}

#[test]
fn align_vectors_is_the_nearest_rotation_to_b_and_its_sensitivity_is_markleys() {
    // R maximises tr(Rᵀ B): the nearest rotation to B (Rot3::nearest, another code path).
    // Sensitivity = mean(w) · (tr(F) I − F)⁻¹ with F = B Rᵀ (Markley 1993), evaluated here
    // independently of SciPy's s-form.
    let mut rng = SplitMix(5);
    for case in 0..200 {
        let n = 2 + case % 7;
        let a: Vec<Vector3> = (0..n).map(|_| Vector3::from(rng.vector())).collect();
        let b: Vec<Vector3> = (0..n).map(|_| Vector3::from(rng.vector())).collect();
        let w: Vec<f64> = (0..n).map(|_| 1.0 + rng.sym()).collect();
        let sol = align_vectors(&a, &b, Some(&w)).unwrap();
        let bm = attitude_profile(&a, &b, &w);
        let nearest = Rot3::nearest(bm).unwrap().to_quat();
        // s₂ + s₃ ≥ 0.05·s₁ for these random sets; the bound 1e-13 covers ε/gap.
        assert!(sol.rotation.angle_to(nearest) <= 1e-13, "case {case}");
        let f = mat_mul(bm, transpose(sol.rotation.to_matrix()));
        let tr = f[0][0] + f[1][1] + f[2][2];
        let mut g = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                g[i][j] = if i == j { tr } else { 0.0 } - f[i][j];
            }
        }
        let mean_w = w.iter().sum::<f64>() / n as f64;
        let want = inverse3(g).map(|r| r.map(|v| v * mean_w));
        let s = sol.sensitivity.unwrap();
        let scale = want.iter().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(max_abs_diff(s, want) <= 1e-10 * scale, "case {case}");
        // rssd² = Σ w ‖a − R b‖², recomputed.
        let r = sol.rotation.to_rot3();
        let ssd: f64 = (0..n)
            .map(|i| w[i] * (a[i] - r * b[i]).norm_squared())
            .sum();
        assert!((sol.rssd - ssd.sqrt()).abs() <= 1e-14 * ssd.sqrt().max(1.0));
    }
}

/// a = R b exactly (up to the rounding of R b): the rotation is recovered to a few ε, the
/// rssd is at the rounding level; and align(c·a, d·b) = c · align(a, b) · d⁻¹ for noisy
/// sets; and scaling the vectors by any power of ten only scales rssd.
fn prop_align_vectors<T: Real>(
    r: [f64; 4],
    bs: Vec<[f64; 3]>,
    noise: Vec<[f64; 3]>,
    c: [f64; 4],
    d: [f64; 4],
) -> Result<(), TestCaseError> {
    let e = T::EPSILON.to_f64();
    let r = quat::<T>(r);
    let b: Vec<Vector3<T>> = vecs(&bs);
    let a: Vec<Vector3<T>> = b.iter().map(|v| r * *v).collect();
    let sol = align_vectors(&a, &b, None).unwrap();
    // Three random vectors: s₂ + s₃ is rarely tiny; the bound is 16ε + 2ε·s₁/(s₂+s₃).
    let bm = attitude_profile(
        &a.iter()
            .map(|v| Vector3::from(v.to_array().map(T::to_f64)))
            .collect::<Vec<_>>(),
        &b.iter()
            .map(|v| Vector3::from(v.to_array().map(T::to_f64)))
            .collect::<Vec<_>>(),
        &vec![1.0; a.len()],
    );
    let s = svd_values(bm);
    let tol = 16.0 * e + 4.0 * e * s[0] / (s[1] + s[2]);
    prop_assert!(
        sol.rotation.angle_to(r).to_f64() <= tol,
        "{}",
        sol.rotation.angle_to(r)
    );
    let size: f64 = b.iter().map(|v| v.norm().to_f64()).sum();
    prop_assert!(sol.rssd.to_f64() <= 16.0 * e * size);
    // Noisy sets: equivariance.
    let an: Vec<Vector3<T>> = a
        .iter()
        .zip(&noise)
        .map(|(v, n)| *v + v3(n[0], n[1], n[2]))
        .collect();
    let (c, d) = (quat::<T>(c), quat::<T>(d));
    let base = align_vectors(&an, &b, None).unwrap();
    let ca: Vec<Vector3<T>> = an.iter().map(|v| c * *v).collect();
    let db: Vec<Vector3<T>> = b.iter().map(|v| d * *v).collect();
    let moved = align_vectors(&ca, &db, None).unwrap();
    prop_assert!(
        moved
            .rotation
            .angle_to(c * base.rotation * d.inverse())
            .to_f64()
            <= 4.0 * tol
    );
    prop_assert!((moved.rssd - base.rssd).abs().to_f64() <= 64.0 * e * size);
    for k in [1e-30, 1e30] {
        let ks = T::from_f64(k);
        let big_a: Vec<Vector3<T>> = an.iter().map(|v| *v * ks).collect();
        let big_b: Vec<Vector3<T>> = b.iter().map(|v| *v * ks).collect();
        let scaled = align_vectors(&big_a, &big_b, None).unwrap();
        prop_assert!(scaled.rotation.angle_to(base.rotation).to_f64() <= tol);
        // The rssd is accurate to ε·size, not to ε·rssd: a small residual of large vectors
        // (rssd 0.08 of size 6.8 in f32) is what is left of a difference of squares. Its
        // error relative to itself reached 74ε on one random case; relative to the size it
        // is below ε.
        let diff = (scaled.rssd / ks - base.rssd).abs();
        prop_assert!(diff.to_f64() <= 64.0 * e * size, "{diff} of size {size}");
    }
    Ok(())
}

/// Singular values of a 3×3 matrix from the eigenvalues of BᵀB (test-only, plain f64:
/// good enough for a tolerance).
fn svd_values(b: [[f64; 3]; 3]) -> [f64; 3] {
    let g = mat_mul(transpose(b), b);
    // Characteristic polynomial of the symmetric g, solved trigonometrically.
    let p1 = g[0][1].powi(2) + g[0][2].powi(2) + g[1][2].powi(2);
    let q = (g[0][0] + g[1][1] + g[2][2]) / 3.0;
    let p2 = (g[0][0] - q).powi(2) + (g[1][1] - q).powi(2) + (g[2][2] - q).powi(2) + 2.0 * p1;
    let p = (p2 / 6.0).sqrt();
    if p == 0.0 {
        return [q.sqrt(); 3];
    }
    let mut h = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            h[i][j] = (g[i][j] - if i == j { q } else { 0.0 }) / p;
        }
    }
    let det = h[0][0] * (h[1][1] * h[2][2] - h[1][2] * h[2][1])
        - h[0][1] * (h[1][0] * h[2][2] - h[1][2] * h[2][0])
        + h[0][2] * (h[1][0] * h[2][1] - h[1][1] * h[2][0]);
    let phi = (det / 2.0).clamp(-1.0, 1.0).acos() / 3.0;
    let l1 = q + 2.0 * p * phi.cos();
    let l3 = q + 2.0 * p * (phi + 2.0 * PI / 3.0).cos();
    let l2 = 3.0 * q - l1 - l3;
    [l1, l2, l3].map(|l| l.max(0.0).sqrt())
}

#[test]
fn align_vectors_special_cases() {
    // Infinite weight: the primary pair is aligned exactly in direction, whatever the rest.
    let a = vecs::<f64>(&[[1.0, 2.0, 2.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let b = vecs::<f64>(&[[0.0, 3.0, 0.0], [0.3, -0.2, 0.9], [1.0, 1.0, 1.0]]);
    let sol = align_vectors(&a, &b, Some(&[1.0, f64::INFINITY, 5.0])).unwrap();
    let image = sol.rotation * b[1];
    assert!((image / image.norm() - a[1]).norm() <= 2e-16 * 4.0);
    assert!(sol.sensitivity.is_none());
    // rssd leaves the primary pair out.
    let r = sol.rotation.to_rot3();
    let want = ((a[0] - r * b[0]).norm_squared() + 5.0 * (a[2] - r * b[2]).norm_squared()).sqrt();
    assert!((sol.rssd - want).abs() <= 1e-15 * want);
    // …and is the limit of large finite weights (SciPy's documented property).
    let big = align_vectors(&a, &b, Some(&[1.0, 1e9, 5.0])).unwrap();
    assert!(big.rotation.angle_to(sol.rotation) < 1e-8);
    // One pair with an infinite weight: rssd 0 even for different lengths.
    let one = align_vectors(&a[..1], &b[..1], Some(&[f64::INFINITY])).unwrap();
    assert_eq!(one.rssd, 0.0);
    let one = align_vectors(&a[..1], &b[..1], Some(&[0.0])).unwrap();
    assert_eq!(one.rssd, 0.0);
    assert!((one.rotation * b[0] - a[0]).norm() <= 1e-15);
    // Zero vectors are accepted when they are not primary (they add nothing to B).
    let a0 = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]]);
    let b0 = vecs::<f64>(&[[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]);
    let z = align_vectors(&a0, &b0, None).unwrap();
    assert!(z.rotation.angle_to(rotvec(0.0, 0.0, -PI / 2.0)) <= 1e-15);
    // A reflected set still gets a rotation (the Kabsch sign fix), the best one.
    let a = vecs::<f64>(&[
        [1.0, 0.2, 0.0],
        [0.0, 2.0, 0.3],
        [0.1, 0.0, 0.5],
        [1.0, -1.0, 2.0],
    ]);
    let b: Vec<Vector3> = a.iter().map(|v| Vector3::new(v.x, v.y, -v.z)).collect();
    let sol = align_vectors(&a, &b, None).unwrap();
    let cost = |q: Quat| -> f64 {
        a.iter()
            .zip(&b)
            .map(|(x, y)| (*x - q * *y).norm_squared())
            .sum()
    };
    let best = cost(sol.rotation);
    for k in 0..3 {
        for s in [-1e-4, 1e-4] {
            let mut v = [0.0; 3];
            v[k] = s;
            let q = sol.rotation * Quat::from_rotvec(Vector3::from(v)).unwrap();
            assert!(cost(q) > best);
        }
    }
}

#[test]
fn align_vectors_errors() {
    let a = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let b = vecs::<f64>(&[[0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]);
    let none: &[Vector3] = &[];
    assert_eq!(
        align_vectors(&a, &b[..1], None),
        Err(Error::WrongLength {
            expected: 2,
            found: 1
        })
    );
    assert_eq!(
        align_vectors(none, none, None),
        Err(Error::Empty { what: "vectors" })
    );
    assert_eq!(
        align_vectors(&a, &b, Some(&[1.0])),
        Err(Error::WrongLength {
            expected: 2,
            found: 1
        })
    );
    let nan = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0]]);
    assert!(matches!(
        align_vectors(&nan, &b, None),
        Err(Error::NonFinite { .. })
    ));
    let inf = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, f64::INFINITY, 0.0]]);
    assert!(matches!(
        align_vectors(&a, &inf, None),
        Err(Error::NonFinite { .. })
    ));
    for w in [[f64::NAN, 1.0], [f64::NEG_INFINITY, 1.0], [1.0, f64::NAN]] {
        assert!(
            matches!(
                align_vectors(&a, &b, Some(&w)),
                Err(Error::NonFinite { .. })
            ),
            "{w:?}"
        );
    }
    // SciPy: "Only one infinite weight is allowed".
    assert_eq!(
        align_vectors(&a, &b, Some(&[f64::INFINITY, f64::INFINITY])),
        Err(Error::MultipleInfiniteWeights {
            first: 0,
            second: 1
        })
    );
    let a3 = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    assert_eq!(
        align_vectors(&a3, &a3, Some(&[1.0, f64::INFINITY, f64::INFINITY])),
        Err(Error::MultipleInfiniteWeights {
            first: 1,
            second: 2
        })
    );
    assert_eq!(
        Error::MultipleInfiniteWeights {
            first: 1,
            second: 2
        }
        .to_string(),
        "weights 1 and 2 are both infinite: at most one weight may be infinite"
    );
    assert_eq!(
        align_vectors(&a, &b, Some(&[-1.0, 1.0])),
        Err(Error::NegativeWeight { index: 0 })
    );
    assert_eq!(
        align_vectors(&a3, &a3, Some(&[1.0, f64::INFINITY, -0.5])),
        Err(Error::NegativeWeight { index: 2 })
    );
    assert_eq!(
        align_vectors(&a, &b, Some(&[0.0, 0.0])),
        Err(Error::ZeroNorm)
    );
    // Zero primary vectors.
    let z = vecs::<f64>(&[[0.0, 0.0, 0.0]]);
    assert_eq!(align_vectors(&z, &b[..1], None), Err(Error::ZeroNorm));
    assert_eq!(align_vectors(&a[..1], &z, None), Err(Error::ZeroNorm));
    let az = vecs::<f64>(&[[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    assert_eq!(
        align_vectors(&az, &b, Some(&[f64::INFINITY, 1.0])),
        Err(Error::ZeroNorm)
    );
    // Degenerate: all vectors parallel (exact multiples), or all zero.
    let e = Err(Error::NoUniqueNearestRotation);
    let pa = vecs::<f64>(&[[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [-0.5, -1.0, -1.5]]);
    let pb = vecs::<f64>(&[[3.0, 0.0, 0.0], [1.0, 0.0, 0.0], [-2.0, 0.0, 0.0]]);
    assert_eq!(align_vectors(&pa, &pb, None), e);
    assert_eq!(align_vectors(&pa, &pb, Some(&[1.0, 2.0, 0.0])), e);
    let zz = vecs::<f64>(&[[0.0; 3], [0.0; 3]]);
    assert_eq!(align_vectors(&zz, &zz, None), e);
    // Infinite weight with all secondary vectors along the primary one (or zero weight).
    assert_eq!(align_vectors(&pa, &pb, Some(&[f64::INFINITY, 1.0, 1.0])), e);
    assert_eq!(align_vectors(&a, &b, Some(&[f64::INFINITY, 0.0])), e);
    // Two pairs whose B is reflection-like (s₂ = −s₃): a one-parameter family of optima.
    let ra = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let rb = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]);
    assert!(align_vectors(&ra, &rb, None).is_ok()); // rank 2: unique (half turn about x)
    let ta = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let tb = vecs::<f64>(&[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, -1.0]]);
    assert_eq!(align_vectors(&ta, &tb, None), e); // B = diag(1, 1, −1)
}

// =============================================================================================
// 6. Kabsch / Umeyama (align_points)
// =============================================================================================

/// y = s R x + t exactly (up to rounding): the transform is recovered; with a zero weight
/// an outlier is ignored; the residual of the optimum is the rounding of y.
fn prop_align_points<T: Real>(
    r: [f64; 4],
    xs: Vec<[f64; 3]>,
    t: [f64; 3],
    scale: f64,
    offset: [f64; 3],
) -> Result<(), TestCaseError> {
    let e = T::EPSILON.to_f64();
    let r = quat::<T>(r);
    let (s, t) = (T::from_f64(scale), v3::<T>(t[0], t[1], t[2]));
    let off = v3::<T>(offset[0], offset[1], offset[2]);
    let x: Vec<Vector3<T>> = xs.iter().map(|p| v3::<T>(p[0], p[1], p[2]) + off).collect();
    let mut y: Vec<Vector3<T>> = x.iter().map(|p| r * *p * s + t).collect();
    let size = x
        .iter()
        .chain(&y)
        .fold(T::ZERO, |m, p| m.max(p.max_abs()))
        .to_f64();
    // The rotation from the centred sets: conditioning by their spread (≥ 0.1 here) and
    // the gap of the centred cross-covariance.
    let fit = align_points(&x, &y, None, true).unwrap();
    let xs64: Vec<Vector3> = x
        .iter()
        .map(|p| Vector3::from(p.to_array().map(T::to_f64)))
        .collect();
    let cx = xs64.iter().fold(Vector3::ZERO, |a, p| a + *p) / xs64.len() as f64;
    let centred: Vec<Vector3> = xs64.iter().map(|p| *p - cx).collect();
    let sv = svd_values(attitude_profile(&centred, &centred, &vec![1.0; x.len()]));
    let cond = size * size / (sv[1] + sv[2]);
    let tol = 32.0 * e * (1.0 + cond);
    prop_assert!(
        fit.rotation.angle_to(r).to_f64() <= tol,
        "{} vs {tol}",
        fit.rotation.angle_to(r)
    );
    prop_assert!((fit.scale - s).abs().to_f64() <= tol * scale);
    prop_assert!((fit.translation - t).norm().to_f64() <= tol * size * 4.0);
    prop_assert!(fit.rmsd.to_f64() <= 16.0 * e * size);
    for p in &x {
        prop_assert!(
            (fit.transform_point(*p) - (r * *p * s + t)).norm().to_f64() <= tol * size * 8.0
        );
    }
    // Rigid fit of the rigid part: s = 1 exactly.
    let y1: Vec<Vector3<T>> = x.iter().map(|p| r * *p + t).collect();
    let rigid = align_points(&x, &y1, None, false).unwrap();
    prop_assert_eq!(rigid.scale, T::ONE);
    prop_assert!(rigid.rotation.angle_to(r).to_f64() <= tol);
    // A wild outlier with weight 0 changes nothing (beyond rounding).
    y[0] += v3(100.0, -50.0, 20.0);
    let mut w = vec![T::ONE; x.len()];
    w[0] = T::ZERO;
    if x.len() > 3 {
        if let Ok(fit0) = align_points(&x, &y, Some(&w), true) {
            prop_assert!(fit0.rotation.angle_to(r).to_f64() <= 16.0 * tol);
            prop_assert!((fit0.scale - s).abs().to_f64() <= 16.0 * tol * scale);
        }
    }
    Ok(())
}

#[test]
fn align_points_finds_the_optimum_for_reflected_and_noisy_sets() {
    // The optimum over rotations, checked by perturbation: the cost rises in every tangent
    // direction, and the optimal scale and translation satisfy their normal equations.
    let mut rng = SplitMix(9);
    for case in 0..100 {
        let n = 3 + case % 6;
        let x: Vec<Vector3> = (0..n).map(|_| Vector3::from(rng.vector())).collect();
        let y: Vec<Vector3> = if case % 2 == 0 {
            x.iter()
                .map(|p| Vector3::new(p.x, -p.y, p.z) * 2.0)
                .collect() // reflection
        } else {
            (0..n).map(|_| Vector3::from(rng.vector())).collect() // unrelated
        };
        let w: Vec<f64> = (0..n).map(|_| 1.0 + 0.9 * rng.sym()).collect();
        let fit = align_points(&x, &y, Some(&w), true).unwrap();
        let cost = |q: Quat, s: f64, t: Vector3| -> f64 {
            (0..n)
                .map(|i| w[i] * (y[i] - (q * x[i] * s + t)).norm_squared())
                .sum()
        };
        let best = cost(fit.rotation, fit.scale, fit.translation);
        for k in 0..3 {
            for d in [-1e-5, 1e-5] {
                let mut v = [0.0; 3];
                v[k] = d;
                let q = fit.rotation * Quat::from_rotvec(Vector3::from(v)).unwrap();
                assert!(cost(q, fit.scale, fit.translation) > best, "case {case}");
                let mut tv = fit.translation.to_array();
                tv[k] += d;
                assert!(cost(fit.rotation, fit.scale, Vector3::from(tv)) > best);
            }
        }
        assert!(cost(fit.rotation, fit.scale * (1.0 + 1e-6), fit.translation) > best);
        assert!(cost(fit.rotation, fit.scale * (1.0 - 1e-6), fit.translation) > best);
        let total: f64 = w.iter().sum();
        assert!((fit.rmsd - (best / total).sqrt()).abs() <= 1e-14 * (1.0 + fit.rmsd));
        assert!(fit.rotation.w() >= 0.0 && fit.scale > 0.0);
    }
}

#[test]
fn align_points_errors() {
    let x = vecs::<f64>(&[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]);
    let none: &[Vector3] = &[];
    assert_eq!(
        align_points(&x, &x[..2], None, false),
        Err(Error::WrongLength {
            expected: 3,
            found: 2
        })
    );
    assert_eq!(
        align_points(none, none, None, true),
        Err(Error::Empty { what: "points" })
    );
    assert_eq!(
        align_points(&x, &x, Some(&[1.0, 1.0]), true),
        Err(Error::WrongLength {
            expected: 3,
            found: 2
        })
    );
    let nan = vecs::<f64>(&[[0.0, 0.0, 0.0], [1.0, f64::NAN, 0.0], [0.0, 1.0, 0.0]]);
    assert!(matches!(
        align_points(&x, &nan, None, true),
        Err(Error::NonFinite { .. })
    ));
    for w in [
        [1.0, f64::NAN, 1.0],
        [1.0, f64::INFINITY, 1.0],
        [1.0, f64::NEG_INFINITY, 1.0],
    ] {
        assert!(matches!(
            align_points(&x, &x, Some(&w), true),
            Err(Error::NonFinite { .. })
        ));
    }
    assert_eq!(
        align_points(&x, &x, Some(&[1.0, -1.0, 1.0]), true),
        Err(Error::NegativeWeight { index: 1 })
    );
    assert_eq!(
        align_points(&x, &x, Some(&[0.0, 0.0, 0.0]), true),
        Err(Error::ZeroNorm)
    );
    let e = Err(Error::NoUniqueNearestRotation);
    // One or two points, collinear points, coincident points: a rotation is free.
    assert_eq!(align_points(&x[..1], &x[..1], None, true), e);
    assert_eq!(align_points(&x[..2], &x[..2], None, false), e);
    let line = vecs::<f64>(&[[0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [-2.0, -2.0, -2.0]]);
    assert_eq!(align_points(&line, &x, None, true), e);
    assert_eq!(align_points(&x, &line, None, false), e);
    let same = vecs::<f64>(&[[1.0, 2.0, 3.0]; 3]);
    assert_eq!(align_points(&same, &x, None, true), e);
    // Three points with one of zero weight are two points.
    assert_eq!(align_points(&x, &x, Some(&[1.0, 1.0, 0.0]), true), e);
}

#[test]
fn align_points_f32_and_extreme_magnitudes() {
    // The same transform at coordinates of 1e-150 and 1e150 (squares would under/overflow
    // without the power-of-two scaling).
    let r = rotvec::<f64>(0.4, -0.3, 1.2);
    let x = vecs::<f64>(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.5],
        [0.0, 2.0, 0.0],
        [0.3, 0.1, 3.0],
    ]);
    for k in [1e-150, 1.0, 1e150] {
        let xk: Vec<Vector3> = x.iter().map(|p| *p * k).collect();
        let yk: Vec<Vector3> = xk.iter().map(|p| r * *p * 0.5 + Vector3::X * k).collect();
        let fit = align_points(&xk, &yk, None, true).unwrap();
        assert!(fit.rotation.angle_to(r) <= 1e-15, "{k}");
        assert!((fit.scale - 0.5).abs() <= 1e-15);
        assert!((fit.translation / k - Vector3::X).norm() <= 1e-15);
        assert!(fit.rmsd / k <= 1e-15);
    }
    let r32 = rotvec::<f32>(0.4, -0.3, 1.2);
    let x32 = vecs::<f32>(&[
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.5],
        [0.0, 2.0, 0.0],
        [0.3, 0.1, 3.0],
    ]);
    let y32: Vec<Vector3<f32>> = x32.iter().map(|p| r32 * *p + Vector3::Y).collect();
    let fit = align_points(&x32, &y32, None, false).unwrap();
    assert!(fit.rotation.angle_to(r32) <= 8.0 * f32::EPSILON);
    assert!((fit.translation - Vector3::Y).norm() <= 16.0 * f32::EPSILON);
}

// =============================================================================================
// 7. Fixtures: mpmath optima and SciPy 1.17.1 outputs (tests/fixtures/mean_align.jsonl)
// =============================================================================================

mod fixtures {
    use super::*;
    use serde_json::Value;

    fn records(kind: &str) -> Vec<Value> {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/fixtures/mean_align.jsonl"
        );
        let text = std::fs::read_to_string(path).expect("mean_align.jsonl");
        text.lines()
            .map(|l| serde_json::from_str::<Value>(l).expect("fixture line"))
            .filter(|r| r["kind"] == kind)
            .collect()
    }

    fn num(v: &Value) -> f64 {
        v.as_f64().expect("number")
    }

    /// A double-double reference `[hi, lo]`.
    fn pair(v: &Value) -> (f64, f64) {
        (num(&v[0]), num(&v[1]))
    }

    fn vectors(v: &Value) -> Vec<Vector3> {
        v.as_array()
            .expect("vectors")
            .iter()
            .map(|p| Vector3::new(num(&p[0]), num(&p[1]), num(&p[2])))
            .collect()
    }

    /// Weights, with `null` at `inf_index` standing for +∞.
    fn weights(v: &Value) -> Option<Vec<f64>> {
        v.as_array().map(|w| {
            w.iter()
                .map(|x| x.as_f64().unwrap_or(f64::INFINITY))
                .collect()
        })
    }

    /// max |qᵢ − refᵢ| over the components, the reference sign-aligned to q, in units of ε:
    /// (q − hi) is exact for close values, so this resolves errors far below an ulp.
    fn quat_error(q: Quat, r: &Value) -> f64 {
        let r: Vec<(f64, f64)> = (0..4).map(|i| pair(&r[i])).collect();
        let q = q.to_array();
        let dot: f64 = (0..4).map(|i| q[i] * r[i].0).sum();
        let s = if dot < 0.0 { -1.0 } else { 1.0 };
        (0..4)
            .map(|i| ((s * q[i] - r[i].0) - r[i].1).abs())
            .fold(0.0, f64::max)
            / f64::EPSILON
    }

    fn scipy_quat_error(q: &Value, r: &Value) -> f64 {
        let q = [num(&q[0]), num(&q[1]), num(&q[2]), num(&q[3])];
        quat_error(Quat::from_xyzw_unchecked(q[0], q[1], q[2], q[3]), r)
    }

    #[test]
    fn chordal_mean_matches_mpmath() {
        // Bound per case: 2 ε + 2 ε/gap. The reference is the exact mean of the exactly
        // normalised inputs; posekit's inputs are the normalised quaternions rounded to f64
        // (≤ ½ ulp per component), a perturbation of M of ~ε that moves the mean by ~ε/gap.
        // The rest (Jacobi + refinement at twice the precision) is below ½ ulp.
        let recs = records("mean");
        assert!(recs.len() >= 20);
        let (mut worst, mut worst_scipy, mut worst_abs) = (0.0_f64, 0.0_f64, 0.0_f64);
        for (k, r) in recs.iter().enumerate() {
            let qs: Vec<Quat> = r["quats"]
                .as_array()
                .unwrap()
                .iter()
                .map(|q| {
                    Quat::from_array([num(&q[0]), num(&q[1]), num(&q[2]), num(&q[3])]).unwrap()
                })
                .collect();
            let w = weights(&r["weights"]);
            let got = chordal_mean_with_gap(&qs, w.as_deref());
            if r["ambiguous"] == true {
                assert_eq!(got, Err(Error::NoUniqueNearestRotation), "record {k}");
                continue;
            }
            let got = got.unwrap_or_else(|e| panic!("record {k} ({}): {e}", r["class"]));
            let (gap, _) = pair(&r["ref"]["eigengap"]);
            let err = quat_error(got.rotation, &r["ref"]["quat"]);
            let bound = 2.0 + 2.0 / gap;
            assert!(
                err <= bound,
                "record {k} ({}): {err:.2} ε > {bound:.1} ε",
                r["class"]
            );
            worst = worst.max(err / bound);
            worst_abs = worst_abs.max(err);
            worst_scipy = worst_scipy.max(scipy_quat_error(&r["scipy"], &r["ref"]["quat"]) / bound);
            for i in 0..4 {
                let (hi, lo) = pair(&r["ref"]["eigvals"][i]);
                let d = ((got.eigenvalues[i] - hi) - lo).abs();
                assert!(d <= 4.0 * f64::EPSILON, "record {k}: λ{i} off by {d:e}");
            }
            assert!((got.eigengap() - gap).abs() <= 4.0 * f64::EPSILON);
            assert!(got.rotation.w() >= 0.0);
        }
        println!(
            "chordal mean: worst {worst_abs:.2} ε, worst error / bound = {worst:.3} (SciPy: {worst_scipy:.3})"
        );
    }

    #[test]
    fn align_vectors_matches_mpmath_and_scipy() {
        // Rotation: ≤ 2 ε whatever the gap (the inputs are exact, B and the eigenvector
        // residual are carried at twice the precision). rssd: the residual of the rounded
        // rotation, ~ε·√(Σ w |b|²) absolute. Sensitivity: to 1e-13 relative of its largest
        // entry against mpmath, and 1e-12 against SciPy.
        let recs = records("align");
        assert!(recs.len() >= 15);
        let (mut worst, mut worst_scipy) = (0.0_f64, 0.0_f64);
        for (k, r) in recs.iter().enumerate() {
            let (a, b) = (vectors(&r["a"]), vectors(&r["b"]));
            let w = weights(&r["weights"]);
            let sol = align_vectors(&a, &b, w.as_deref())
                .unwrap_or_else(|e| panic!("record {k} ({}): {e}", r["class"]));
            let err = quat_error(sol.rotation, &r["ref"]["quat"]);
            assert!(err <= 2.0, "record {k} ({}): {err:.2} ε", r["class"]);
            worst = worst.max(err);
            worst_scipy = worst_scipy.max(scipy_quat_error(&r["scipy"]["quat"], &r["ref"]["quat"]));
            let (rssd, _) = pair(&r["ref"]["rssd"]);
            let size: f64 = (0..a.len())
                .map(|i| {
                    w.as_ref()
                        .map_or(1.0, |w| if w[i].is_finite() { w[i] } else { 0.0 })
                        * b[i].norm_squared()
                })
                .sum::<f64>()
                .sqrt();
            assert!(
                (sol.rssd - rssd).abs() <= 8.0 * f64::EPSILON * size.max(1.0),
                "record {k}: rssd {} vs {rssd}",
                sol.rssd
            );
            // SciPy's rssd is √(Σ w(|a|² + |b|²) − 2 tr(DS)): the square carries an error of
            // ~ε·Σ w(|a|² + |b|²), which is ~ε·S/(2 rssd) on the root.
            let scipy_rssd = num(&r["scipy"]["rssd"]);
            let total: f64 = (0..a.len())
                .map(|i| {
                    let wi = w
                        .as_ref()
                        .map_or(1.0, |w| if w[i].is_finite() { w[i] } else { 0.0 });
                    wi * (a[i].norm_squared() + b[i].norm_squared())
                })
                .sum();
            if rssd > 0.0 && r["inf_index"].is_null() && a.len() > 1 {
                let bound = 1e-12 * rssd + 8.0 * f64::EPSILON * total / rssd;
                assert!(
                    (sol.rssd - scipy_rssd).abs() <= bound,
                    "record {k}: SciPy rssd"
                );
            }
            match (sol.sensitivity, r["ref"]["sensitivity"].as_array()) {
                (Some(s), Some(want)) => {
                    let want: Vec<f64> = want.iter().map(|p| pair(p).0).collect();
                    let scale = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                    let scipy: Vec<f64> = r["scipy"]["sensitivity"]
                        .as_array()
                        .unwrap()
                        .iter()
                        .map(num)
                        .collect();
                    for i in 0..9 {
                        let got = s[i / 3][i % 3];
                        assert!(
                            (got - want[i]).abs() <= 1e-13 * scale,
                            "record {k}: sens {i}"
                        );
                        assert!(
                            (got - scipy[i]).abs() <= 1e-12 * scale,
                            "record {k}: SciPy sens"
                        );
                    }
                }
                (None, None) => assert!(
                    a.len() == 1 || !r["inf_index"].is_null(),
                    "record {k}: no sensitivity"
                ),
                (s, want) => panic!("record {k}: sensitivity {s:?} vs {want:?}"),
            }
        }
        println!("align_vectors: worst {worst:.2} ε (SciPy {worst_scipy:.2} ε)");
    }

    #[test]
    fn align_points_matches_mpmath() {
        // Umeyama in mpmath. The centroid and the centred coordinates are rounded once
        // (‖x‖·ε each): the rotation is then good to ~ε·max‖x‖²/(s₂ + s₃) of the centred
        // cross-covariance, measured ≤ 8 ε here; s, t, rmsd relative to the data's size.
        let recs = records("umeyama");
        assert!(recs.len() >= 10);
        let mut worst = [0.0_f64; 4];
        for (k, r) in recs.iter().enumerate() {
            let (x, y) = (vectors(&r["x"]), vectors(&r["y"]));
            let w = weights(&r["weights"]);
            let with_scale = r["with_scale"] == true;
            let fit = align_points(&x, &y, w.as_deref(), with_scale)
                .unwrap_or_else(|e| panic!("record {k} ({}): {e}", r["class"]));
            let size = x.iter().chain(&y).fold(0.0_f64, |m, p| m.max(p.max_abs()));
            let err_q = quat_error(fit.rotation, &r["ref"]["quat"]);
            let (s, _) = pair(&r["ref"]["s"]);
            let err_s = (fit.scale - s).abs() / s / f64::EPSILON;
            let t = Vector3::new(
                pair(&r["ref"]["t"][0]).0,
                pair(&r["ref"]["t"][1]).0,
                pair(&r["ref"]["t"][2]).0,
            );
            let err_t = (fit.translation - t).norm() / size / f64::EPSILON;
            let (rmsd, _) = pair(&r["ref"]["rmsd"]);
            let err_r = (fit.rmsd - rmsd).abs() / size / f64::EPSILON;
            for (m, e) in worst.iter_mut().zip([err_q, err_s, err_t, err_r]) {
                *m = m.max(e);
            }
            let class = &r["class"];
            assert!(err_q <= 16.0, "record {k} ({class}): R off by {err_q:.1} ε");
            assert!(err_s <= 16.0, "record {k} ({class}): s off by {err_s:.1} ε");
            assert!(err_t <= 32.0, "record {k} ({class}): t off by {err_t:.1} ε");
            assert!(
                err_r <= 16.0,
                "record {k} ({class}): rmsd off by {err_r:.1} ε"
            );
            if !with_scale {
                assert_eq!(fit.scale, 1.0);
            }
        }
        println!(
            "align_points: worst R {:.2} ε, s {:.2} ε, t {:.2} ε·size, rmsd {:.2} ε·size",
            worst[0], worst[1], worst[2], worst[3]
        );
    }
}

// =============================================================================================
// The property suites, for f64 and f32
// =============================================================================================

macro_rules! scalar_suite {
    ($name:ident, $t:ty) => {
        mod $name {
            use super::*;

            proptest! {
                #![proptest_config(config())]

                #[test]
                fn distances(qa in raw_quat(), qb in raw_quat()) {
                    prop_distances::<$t>(qa, qb)?;
                }

                #[test]
                fn chordal_mean_invariance(
                    (qs, ws) in cluster(1.2).prop_flat_map(|qs| {
                        let n = qs.len();
                        (Just(qs), weights(n))
                    }),
                    c in raw_quat(),
                ) {
                    prop_chordal_mean_invariance::<$t>(qs, ws, c)?;
                }

                #[test]
                fn geodesic_mean(
                    (qs, ws) in cluster(1.0).prop_flat_map(|qs| {
                        let n = qs.len();
                        (Just(qs), weights(n))
                    }),
                    c in raw_quat(),
                ) {
                    prop_geodesic_mean::<$t>(qs, ws, c)?;
                }

                #[test]
                fn align_vectors_recovers_and_is_equivariant(
                    r in raw_quat(),
                    bs in prop::collection::vec(prop::array::uniform3(-2.0..2.0f64), 3..8),
                    noise in prop::collection::vec(prop::array::uniform3(-0.1..0.1f64), 8),
                    c in raw_quat(),
                    d in raw_quat(),
                ) {
                    prop_align_vectors::<$t>(r, bs, noise, c, d)?;
                }

                #[test]
                fn align_points_recovers_similarity(
                    r in raw_quat(),
                    xs in prop::collection::vec(prop::array::uniform3(-1.0..1.0f64), 4..10),
                    t in prop::array::uniform3(-10.0..10.0f64),
                    scale in 0.1..10.0f64,
                    offset in prop::array::uniform3(-5.0..5.0f64),
                ) {
                    prop_align_points::<$t>(r, xs, t, scale, offset)?;
                }
            }
        }
    };
}

scalar_suite!(f64_suite, f64);
scalar_suite!(f32_suite, f32);

/// The random case that failed the old rssd bound (relative to the rssd itself) once.
#[test]
fn align_vectors_small_residual_of_large_vectors_f32() {
    let r = [
        0.395_284_148_655_555_33,
        0.168_093_990_439_816_8,
        0.428_755_333_708_140_5,
        0.794_772_744_887_802_9,
    ];
    let bs = vec![
        [
            -1.903_194_812_328_503_2,
            -1.440_365_056_290_706_4,
            1.054_952_672_261_514_8,
        ],
        [
            -1.250_639_466_319_054_3,
            -1.683_449_189_291_526_9,
            1.108_002_813_072_467_5,
        ],
        [
            0.849_792_733_082_135_2,
            1.645_475_489_684_807_8,
            -0.064_980_822_706_563_9,
        ],
    ];
    let mut noise = vec![
        [
            -0.073_234_405_348_220_29,
            -0.087_065_594_127_878_88,
            0.034_868_761_129_676_816,
        ],
        [
            -0.081_819_182_406_375_76,
            -0.062_394_637_491_962_96,
            0.046_554_626_669_863_54,
        ],
        [
            -0.033_866_363_064_503_455,
            0.032_340_631_367_592_24,
            -0.024_961_141_131_668_745,
        ],
    ];
    noise.extend([[0.0; 3]; 5]);
    let identity = [0.0, 0.0, 0.0, 1.0];
    prop_align_vectors::<f32>(r, bs, noise, identity, identity).unwrap();
}
