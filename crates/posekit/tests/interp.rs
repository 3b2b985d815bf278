//! Tests of `posekit::interp`: slerp, piecewise [`Slerp`] and [`RotationSpline`].
//!
//! | section | what |
//! |---|---|
//! | 1 | slerp against exact facts: one fixed axis (the angle is linear in t), t = 0 and 1, `q1 = ±q0`, shortest arc, the canonical choice at exactly π, extrapolation, tiny angles |
//! | 2 | `Slerp` (SciPy semantics): errors in SciPy's order, interval choice, key times, range |
//! | 3 | `RotationSpline` against exact facts: keys about one axis, where the spline is the 1-D cubic spline of the angle (closed form below); two keys = slerp; rates and accelerations as derivatives; C² continuity; SciPy 1.17.1 anchors |
//! | 4 | property tests for `f64` and `f32`: slerp lies on the geodesic, symmetry, unit norm, extrapolation |
//! | 5 | the fixture `tests/fixtures/interp.jsonl` (mpmath references and SciPy 1.17.1, written by `generate_lie.py`; its README defines every field): slerp in ulps against mpmath, the spline against SciPy and against the fully converged mpmath spline |
//!
//! `cargo test -p posekit --test interp fixture -- --nocapture` prints the measured maxima.

use core::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};
use posekit::batch::{self, Kernel};
use posekit::interp::{slerp, RotationSpline, Slerp};
use posekit::{Error, Quat, Real, Vector3};
use proptest::prelude::*;
use serde::Deserialize;
use std::collections::BTreeMap;

// =============================================================================================
// Helpers
// =============================================================================================

/// The spacing of f64 at |x| (the ulp).
fn ulp(x: f64) -> f64 {
    let a = x.abs();
    f64::from_bits(a.to_bits() + 1) - a
}

/// Max component error of `q` against `r` in ulps of the largest |component| of `r`,
/// invariant to the sign of `q` (the fixture's metric).
fn quat_ulps(q: Quat, r: [f64; 4]) -> f64 {
    let scale = r.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    let err = |s: f64| {
        q.to_array()
            .iter()
            .zip(&r)
            .fold(0.0_f64, |m, (a, b)| m.max((s * a - b).abs()))
    };
    err(1.0).min(err(-1.0)) / ulp(scale)
}

fn rotvec(x: f64, y: f64, z: f64) -> Quat {
    Quat::from_rotvec(Vector3::new(x, y, z)).expect("finite rotation vector")
}

fn about<T: Real>(axis: Vector3<T>, angle: T) -> Quat<T> {
    Quat::from_rotvec(axis * angle).expect("finite rotation vector")
}

fn close(a: Vector3, b: Vector3, tol: f64) -> bool {
    (a - b).norm() <= tol
}

// =============================================================================================
// 1. slerp against exact facts
// =============================================================================================

#[test]
fn slerp_about_one_axis_is_linear_in_the_angle() {
    // q0, q1 about the same unit axis u: the relative rotation is about u too, and slerp
    // turns about u at constant rate, so angle(t) = a + t (b − a) exactly. The inputs are
    // rounded quaternions, so the exact angles are their own logs.
    let u = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    for (a, b) in [
        (0.2, 1.0),
        (-0.5, 2.5),
        (1.0, 1.0 + 1e-9),
        (0.0, 3.1),
        (3.0, 0.2),
    ] {
        let (q0, q1) = (about(u, a), about(u, b));
        let (a, b) = (q0.to_rotvec().dot(u), q1.to_rotvec().dot(u));
        for t in [0.0, 0.1, 0.25, 0.5, 0.75, 0.9, 1.0] {
            let s = slerp(q0, q1, t);
            let expected = about(u, a + t * (b - a));
            assert!(
                s.angle_to(expected) < 1e-15,
                "a={a} b={b} t={t}: {s:?} vs {expected:?}"
            );
        }
    }
}

#[test]
fn slerp_exact_values_from_the_identity() {
    // From the identity to π about z ([0, 0, 1, 0], w = 0 exactly): the canonical arc turns
    // positively about z; at t the result is [0, 0, sin(tπ/2), cos(tπ/2)].
    let q1 = Quat::from_xyzw_unchecked(0.0, 0.0, 1.0, 0.0);
    let cases = [
        (0.5, [0.0, 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2]),
        // sin(π/8), cos(π/8)
        (0.25, [0.0, 0.0, 0.3826834323650898, 0.9238795325112867]),
        // sin(3π/8), cos(3π/8)
        (0.75, [0.0, 0.0, 0.9238795325112867, 0.3826834323650898]),
        // sin(30°) = 1/2: t = 1/3 is rounded, which moves the angle by ≤ ε/2 · π/2
        (1.0 / 3.0, [0.0, 0.0, 0.5, 0.8660254037844386]),
    ];
    for (t, r) in cases {
        let e = quat_ulps(slerp(Quat::IDENTITY, q1, t), r);
        assert!(e <= 2.0, "t={t}: {e} ulp");
    }
    // 90° about x: t = 1/2 is 45°.
    let q = Quat::from_xyzw_unchecked(FRAC_1_SQRT_2, 0.0, 0.0, FRAC_1_SQRT_2);
    let e = quat_ulps(
        slerp(Quat::IDENTITY, q, 0.5),
        [0.3826834323650898, 0.0, 0.0, 0.9238795325112867],
    );
    assert!(e <= 2.0, "{e} ulp");
}

#[test]
fn slerp_endpoints_are_exact() {
    let q0 = rotvec(0.3, -0.2, 0.9);
    let q1 = rotvec(-1.0, 0.5, 0.25);
    assert_eq!(slerp(q0, q1, 0.0), q0);
    assert_eq!(slerp(q0, q1, 1.0), q1);
    // The shorter arc from q0 ends at −q1 when q0·q1 < 0: t = 1 gives −q1, not q1, so that
    // the curve is continuous in t.
    assert!(q0.dot(-q1) < 0.0);
    assert_eq!(slerp(q0, -q1, 1.0), q1);
    assert_eq!(slerp(q0, -q1, 0.0), q0);
}

#[test]
fn slerp_between_the_two_signs_of_one_rotation_is_constant() {
    let q0 = rotvec(0.3, -0.2, 0.9);
    for t in [-1.0, 0.0, 0.3, 0.5, 1.0, 2.0] {
        assert_eq!(slerp(q0, -q0, t), q0);
        assert_eq!(slerp(q0, q0, t), q0);
    }
}

#[test]
fn slerp_takes_the_shorter_arc() {
    let q0 = rotvec(0.1, 0.2, 0.3);
    let q1 = rotvec(2.0, -1.0, 0.5);
    for t in [0.1, 0.5, 0.9] {
        let a = slerp(q0, q1, t);
        let b = slerp(q0, -q1, t);
        let c = slerp(-q0, q1, t);
        assert!(a.angle_to(b) < 4e-16 && a.angle_to(c) < 4e-16);
        // and on the short arc: the angle travelled is t·θ with θ ≤ π
        let theta = q0.angle_to(q1);
        assert!((q0.angle_to(a) - t * theta).abs() < 1e-15);
    }
}

#[test]
fn slerp_at_exactly_pi_turns_about_the_canonical_axis() {
    // π about −z is π about +z; the canonical rotation vector at π has its first non-zero
    // component positive, so the curve turns positively about +z. SciPy 1.17.1's
    // Slerp([0, 1], [I, [0, 0, −1, 0]])(0.5) gives [0, 0, 0.70710678, 0.70710678] too.
    let h = FRAC_1_SQRT_2;
    let minus_z = Quat::from_xyzw_unchecked(0.0, 0.0, -1.0, 0.0);
    let plus_z = Quat::from_xyzw_unchecked(0.0, 0.0, 1.0, 0.0);
    for q1 in [minus_z, plus_z] {
        let e = quat_ulps(slerp(Quat::IDENTITY, q1, 0.5), [0.0, 0.0, h, h]);
        assert!(e <= 1.0, "{q1:?}: {e} ulp");
    }
    // Axis (0, −0.6, 0.8): the first non-zero component is y, so the axis is (0, 0.6, −0.8).
    let q1 = Quat::from_xyzw(0.0, -0.6, 0.8, 0.0).unwrap();
    let mid = slerp(Quat::IDENTITY, q1, 0.5);
    let e = quat_ulps(mid, [0.0, 0.6 * h, -0.8 * h, h]);
    assert!(e <= 2.0, "{mid:?}: {e} ulp");
    // From a non-identity q0, with every product exact: q0 = π about z, q1 = π about −y;
    // the relative rotation is [−1, 0, 0, 0] (π about −x), whose canonical axis is +x.
    let q0 = Quat::from_xyzw_unchecked(0.0, 0.0, 1.0, 0.0);
    let q1 = Quat::from_xyzw_unchecked(0.0, -1.0, 0.0, 0.0);
    let r = q0.inverse() * q1;
    assert_eq!(r.to_array(), [-1.0, 0.0, 0.0, 0.0]);
    let mid = slerp(q0, q1, 0.5);
    let expected = q0 * Quat::from_xyzw_unchecked(h, 0.0, 0.0, h); // +x, not −x
    assert!(mid.angle_to(expected) < 4e-16, "{mid:?} vs {expected:?}");
    let other_arc = q0 * Quat::from_xyzw_unchecked(-h, 0.0, 0.0, h);
    assert!(mid.angle_to(other_arc) > 1.5);
    // At exactly π the reversed slerp is the *other* arc (documented): not symmetric.
    assert!(slerp(q1, q0, 0.5).angle_to(mid) > 1.5);
}

#[test]
fn slerp_extrapolates_along_the_geodesic() {
    let z = Vector3::Z;
    let q0 = about(z, 0.25);
    let q1 = about(z, 0.75);
    assert!(slerp(q0, q1, 2.0).angle_to(about(z, 1.25)) < 1e-15);
    assert!(slerp(q0, q1, -1.0).angle_to(about(z, -0.25)) < 1e-15);
    assert!(slerp(q0, q1, 7.0).angle_to(about(z, 3.75)) < 4e-15);
}

#[test]
fn slerp_of_nearly_equal_rotations_has_no_cancellation() {
    // 1e-12 apart: the naive sin((1−t)Ω)/sin Ω form is 0/0-prone here; the relative
    // rotation is carried at twice the precision, so the distance travelled is t·1e-12 to
    // rounding of the inputs (~ε absolute).
    let q0 = rotvec(0.4, -1.1, 2.0);
    let u = Vector3::new(2.0, -1.0, 2.0) / 3.0;
    for d in [1e-12, 1e-15, 1e-300] {
        let q1 = q0 * about(u, d);
        let theta = q0.angle_to(q1);
        for t in [0.25, 0.5, 0.9] {
            let s = slerp(q0, q1, t);
            assert!(s.to_array().iter().all(|c| c.is_finite()));
            assert!((q0.angle_to(s) - t * theta).abs() < 1e-15, "d={d} t={t}");
        }
    }
}

#[test]
fn slerp_near_pi_is_continuous_on_both_sides() {
    // π − 1e-9 apart: the shorter arc is unique and slerp follows it; flipping the sign of
    // q1 changes nothing.
    let q0 = rotvec(0.1, 0.2, 0.3);
    let u = Vector3::new(0.0, 0.6, 0.8);
    let q1 = q0 * about(u, PI - 1e-9);
    let mid = slerp(q0, q1, 0.5);
    let expected = q0 * about(u, (PI - 1e-9) / 2.0);
    assert!(mid.angle_to(expected) < 1e-15);
    assert!(slerp(q0, -q1, 0.5).angle_to(expected) < 1e-15);
    // π + 1e-9 about u is π − 1e-9 about −u: the arc turns the other way.
    let q2 = q0 * about(u, PI + 1e-9);
    let expected = q0 * about(u, -(PI - 1e-9) / 2.0);
    assert!(slerp(q0, q2, 0.5).angle_to(expected) < 1e-15);
}

#[test]
fn slerp_method_is_the_free_function() {
    let q0 = rotvec(0.3, -0.2, 0.9);
    let q1 = rotvec(-1.0, 0.5, 0.25);
    assert_eq!(q0.slerp(q1, 0.3), slerp(q0, q1, 0.3));
}

#[test]
fn slerp_f32() {
    let z = Vector3::<f32>::Z;
    let q0 = about(z, 0.25_f32);
    let q1 = about(z, 0.75_f32);
    let s = slerp(q0, q1, 0.5);
    assert!((s.to_rotvec().z - 0.5).abs() < 1e-7);
    let pi_z = Quat::from_xyzw_unchecked(0.0_f32, 0.0, -1.0, 0.0);
    let mid = slerp(Quat::IDENTITY, pi_z, 0.5);
    let h = core::f32::consts::FRAC_1_SQRT_2;
    assert!(mid.angle_to(Quat::from_xyzw_unchecked(0.0, 0.0, h, h)) < 1e-7);
}

// =============================================================================================
// 2. Slerp (SciPy semantics)
// =============================================================================================

fn three_keys() -> ([f64; 3], [Quat; 3]) {
    (
        [0.0, 1.0, 3.0],
        [Quat::IDENTITY, rotvec(0.0, 0.0, 1.0), rotvec(1.0, 0.0, 0.0)],
    )
}

#[test]
fn slerp_keys_errors_in_scipys_order() {
    let q = [Quat::<f64>::IDENTITY; 3];
    // SciPy: "`rotations` must be a sequence of at least 2 rotations." (checked first)
    assert_eq!(
        Slerp::new(&[0.0, 1.0], &q[..1]),
        Err(Error::TooFewKeys {
            found: 1,
            needed: 2
        })
    );
    assert_eq!(
        Slerp::<f64>::new(&[], &[]),
        Err(Error::TooFewKeys {
            found: 0,
            needed: 2
        })
    );
    // SciPy: "Expected number of rotations to be equal to number of timestamps given"
    assert_eq!(
        Slerp::new(&[0.0, 1.0, 2.0], &q[..2]),
        Err(Error::WrongLength {
            expected: 2,
            found: 3
        })
    );
    // Non-finite times (SciPy accepts them and returns NaN later).
    assert_eq!(
        Slerp::new(&[0.0, f64::NAN], &q[..2]),
        Err(Error::NonFinite { what: "key times" })
    );
    assert!(matches!(
        Slerp::new(&[0.0, f64::INFINITY], &q[..2]),
        Err(Error::NonFinite { .. })
    ));
    // A NaN quaternion smuggled in through the unchecked constructor.
    let bad = Quat::from_xyzw_unchecked(f64::NAN, 0.0, 0.0, 1.0);
    assert_eq!(
        Slerp::new(&[0.0, 1.0], &[Quat::IDENTITY, bad]),
        Err(Error::NonFinite {
            what: "key rotations"
        })
    );
    // SciPy: "Times must be in strictly increasing order." The index is that of the first
    // time not greater than the one before it.
    let not_increasing = |index| Err(Error::NotIncreasing { index });
    assert_eq!(Slerp::new(&[0.0, 0.0], &q[..2]), not_increasing(1));
    assert_eq!(Slerp::new(&[0.0, 2.0, 1.0], &q), not_increasing(2));
    assert_eq!(Slerp::new(&[0.0, -0.0], &q[..2]), not_increasing(1));
    assert_eq!(Slerp::new(&[2.0, 1.0, 0.0], &q), not_increasing(1));
    // The messages.
    let msg = |e: Error| e.to_string();
    assert_eq!(
        msg(Slerp::new(&[0.0], &q[..1]).unwrap_err()),
        "too few keys: 1 given, at least 2 needed"
    );
    assert_eq!(
        msg(Slerp::new(&[0.0, 2.0, 1.0], &q).unwrap_err()),
        "times are not strictly increasing: time 2 is not greater than the one before it"
    );
    let s = Slerp::new(&[0.0, 2.0], &q[..2]).unwrap();
    assert_eq!(
        msg(s.eval(2.5).unwrap_err()),
        "value 2.5 is outside the range [0, 2]"
    );
}

#[test]
fn slerp_keys_eval_range_and_key_times() {
    let (times, keys) = three_keys();
    let s = Slerp::new(&times, &keys).unwrap();
    assert_eq!(s.times(), &times);
    assert_eq!(s.rotations(), &keys);
    // Key times: the key (t = times[0] from interval 0 at α = 0; the others at α = 1 of the
    // interval before, exactly, up to the sign of the shorter arc).
    for (t, k) in times.iter().zip(&keys) {
        let q = s.eval(*t).unwrap();
        assert!(q == *k || q == -*k, "t={t}: {q:?} vs {k:?}");
    }
    // Inside each interval: slerp of its two keys at α = (t − tᵢ)/(tᵢ₊₁ − tᵢ).
    assert_eq!(s.eval(0.25).unwrap(), slerp(keys[0], keys[1], 0.25));
    assert_eq!(s.eval(2.5).unwrap(), slerp(keys[1], keys[2], 0.75));
    // Outside [t₀, tₙ] and non-finite: errors, as in SciPy.
    for t in [-1e-300, -0.5, 3.0000000000000004, 4.0] {
        assert_eq!(
            s.eval(t),
            Err(Error::OutOfRange {
                value: t,
                min: 0.0,
                max: 3.0
            }),
            "t={t}"
        );
    }
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            s.eval(t),
            Err(Error::NonFinite {
                what: "interpolation time"
            }),
            "t={t}"
        );
    }
}

#[test]
fn slerp_keys_follow_the_shorter_arc_per_interval() {
    // Keys whose stored signs disagree (q·q' < 0) interpolate as the same rotations.
    let (times, keys) = three_keys();
    let flipped = [keys[0], -keys[1], keys[2]];
    let a = Slerp::new(&times, &keys).unwrap();
    let b = Slerp::new(&times, &flipped).unwrap();
    for t in [0.1, 0.5, 1.0, 1.7, 2.9] {
        assert!(a.eval(t).unwrap().angle_to(b.eval(t).unwrap()) < 4e-16);
    }
}

#[test]
fn slerp_keys_f32() {
    let z = Vector3::<f32>::Z;
    let s = Slerp::new(&[0.0_f32, 2.0], &[about(z, 0.0), about(z, 1.0)]).unwrap();
    assert!((s.eval(1.0).unwrap().to_rotvec().z - 0.5).abs() < 1e-7);
    assert_eq!(
        s.eval(2.5),
        Err(Error::OutOfRange {
            value: 2.5,
            min: 0.0,
            max: 2.0
        })
    );
}

// =============================================================================================
// 3. RotationSpline
// =============================================================================================

/// Keys about one fixed axis u: then ρ ∥ ρ̇, J_r(ρ) acts as the identity on them and the
/// quadratic term vanishes, so SciPy's spline is the 1-D cubic spline of the angle with end
/// slopes equal to the end chord slopes. With times 0, 1, 2 and angles 0, a, a + b the C²
/// condition 8 m₁ = 6(a + b) − 2a − 2b gives m₁ = (a + b)/2, hence on [0, 1]
/// θ(s) = a s + (a − b)/2 s² + (b − a)/2 s³, and on [1, 2] the Hermite cubic from (a, m₁) to
/// (a + b, b). Returns θ, θ̇, θ̈ at t ∈ [0, 2].
fn one_axis_cubic(a: f64, b: f64, t: f64) -> [f64; 3] {
    // Hermite cubic with p(0) = 0, p'(0) = m0, p(1) = d, p'(1) = m1 (h = 1).
    let hermite = |d: f64, m0: f64, m1: f64, s: f64| {
        let c3 = -2.0 * d + m0 + m1;
        let c2 = 3.0 * d - 2.0 * m0 - m1;
        [
            ((c3 * s + c2) * s + m0) * s,
            (3.0 * c3 * s + 2.0 * c2) * s + m0,
            6.0 * c3 * s + 2.0 * c2,
        ]
    };
    let m1 = (a + b) / 2.0;
    if t < 1.0 {
        hermite(a, a, m1, t)
    } else {
        let [p, v, acc] = hermite(b, m1, b, t - 1.0);
        [a + p, v, acc]
    }
}

#[test]
fn spline_about_one_axis_is_the_cubic_spline_of_the_angle() {
    let u = Vector3::new(1.0, 2.0, 2.0) / 3.0;
    for (a, b) in [(0.2, 1.0), (1.0, -0.5), (0.01, 0.02), (2.0, 0.9)] {
        let keys = [about(u, 0.0), about(u, a), about(u, a + b)];
        let s = RotationSpline::new(&[0.0, 1.0, 2.0], &keys).unwrap();
        assert!(s.converged());
        for t in [0.0, 0.1, 0.5, 0.99, 1.0, 1.3, 1.75, 2.0] {
            let [theta, rate, acc] = one_axis_cubic(a, b, t);
            let q = s.eval(t).unwrap();
            assert!(q.angle_to(about(u, theta)) < 1e-15, "a={a} b={b} t={t}");
            assert!(
                close(s.angular_rate(t).unwrap(), u * rate, 4e-15),
                "rate t={t}"
            );
            assert!(
                close(s.angular_acceleration(t).unwrap(), u * acc, 1e-14),
                "acceleration t={t}: {:?} vs {:?}",
                s.angular_acceleration(t).unwrap(),
                u * acc
            );
        }
    }
    // The closed form for a = 0.2, b = 1: θ(0.5) = 0.05, θ̇(0.5) = 0.1, θ̈(0.5) = 0.4.
    let [theta, rate, acc] = one_axis_cubic(0.2, 1.0, 0.5);
    assert!((theta - 0.05).abs() < 1e-16 && (rate - 0.1).abs() < 1e-15);
    assert!((acc - 0.4).abs() < 1e-15);
}

#[test]
fn spline_with_keys_on_a_line_is_uniform_rotation() {
    let u = Vector3::new(0.0, 0.6, 0.8);
    let keys: Vec<Quat> = (0..5).map(|i| about(u, 0.7 * f64::from(i))).collect();
    let times = [0.0, 1.0, 2.0, 3.0, 4.0];
    let s = RotationSpline::new(&times, &keys).unwrap();
    for t in [0.3, 1.5, 2.0, 3.9] {
        assert!(s.eval(t).unwrap().angle_to(about(u, 0.7 * t)) < 2e-15);
        assert!(close(s.angular_rate(t).unwrap(), u * 0.7, 4e-15));
        assert!(s.angular_acceleration(t).unwrap().norm() < 1e-14);
    }
}

#[test]
fn spline_returns_the_keys_at_key_times() {
    let (times, keys) = scipy_example_keys();
    let s = RotationSpline::new(&times, &keys).unwrap();
    for (t, k) in times.iter().zip(&keys) {
        assert_eq!(s.eval(*t).unwrap(), *k);
    }
    assert_eq!(s.times(), &times);
    assert_eq!(s.rotations(), &keys);
}

#[test]
fn spline_through_two_keys_is_slerp() {
    let q0 = rotvec(0.3, -0.2, 0.9);
    let q1 = rotvec(-1.0, 0.5, 0.25);
    let s = RotationSpline::new(&[1.0, 3.0], &[q0, q1]).unwrap();
    let rate = (q0.inverse() * q1).to_rotvec() / 2.0;
    for t in [1.0, 1.5, 2.2, 3.0] {
        let alpha = (t - 1.0) / 2.0;
        assert!(s.eval(t).unwrap().angle_to(slerp(q0, q1, alpha)) < 1e-15);
        assert!(close(s.angular_rate(t).unwrap(), rate, 1e-15));
        // ρ̈ = 0 exactly; what remains is the rounding of ρ × ρ̇ for parallel vectors.
        assert!(s.angular_acceleration(t).unwrap().norm() < 1e-16);
    }
}

/// Times and keys of the example in SciPy's `RotationSpline` docstring:
/// `Rotation.from_euler('XYZ', [[-10, 20, 30], [0, 15, 40], [-30, 45, 30], [20, 45, 90]],
/// degrees=True).as_quat()` in SciPy 1.17.1 (written out so that the test does not depend on
/// posekit's Euler conversion).
fn scipy_example_keys() -> ([f64; 4], [Quat; 4]) {
    let q = |x, y, z, w| Quat::from_xyzw_unchecked(x, y, z, w);
    (
        [0.0, 10.0, 20.0, 40.0],
        [
            q(
                -0.03813457647485015,
                0.18930785741199999,
                0.2392983377447303,
                0.9515485246437885,
            ),
            q(
                0.044642586970855824,
                0.12265449964846552,
                0.3390941135865684,
                0.9316534201490776,
            ),
            q(
                -0.13529902503654923,
                0.41893669686035134,
                0.13529902503654923,
                0.8876262680160252,
            ),
            q(
                0.3799281965909152,
                0.15304591873303097,
                0.6903455270798546,
                0.5963678105290181,
            ),
        ],
    )
}

/// `(t, spline(t).as_quat(), spline(t, 1), spline(t, 2))` from SciPy.
type ScipySample = (f64, [f64; 4], [f64; 3], [f64; 3]);

#[test]
fn spline_matches_scipy_on_its_docstring_example() {
    // SciPy 1.17.1: spline(t), spline(t, 1), spline(t, 2) for the docstring example
    // (its iteration converges in 5 steps). −4 and 45 extrapolate.
    #[rustfmt::skip]
    let scipy: [ScipySample; 7] = [
        (5.0, [0.02353874151630668, 0.13021767867996387, 0.312084611392901, 0.9407935369350559],
         [0.012168113651269859, -0.028750990034320814, 0.032571093659041116],
         [-0.0012976289994979435, 0.004801254645470002, -0.004018227709836113]),
        (10.0, [0.044642586970855824, 0.12265449964846552, 0.3390941135865684, 0.9316534201490776],
         [-0.00328951171061487, 0.03111287517358419, -0.018048098782827655],
         [-0.004767955005919851, 0.019144339931757, -0.01625945678293212]),
        (13.7, [-0.017898164017129858, 0.21956415887691977, 0.27357774797484, 0.9362833180584292],
         [-0.013043490935573599, 0.07800290449618523, -0.05520555649394782],
         [-0.0006366950947454107, 0.006228279092363505, -0.003756013467545463]),
        (31.0, [0.08900434364964631, 0.3815132950914132, 0.40672100919253545, 0.8252901630101946],
         [0.013088456328622548, -0.0498641998718704, 0.110572776766367],
         [0.00015959659111350392, -0.002210167903544302, 0.0035069203315749795]),
        (40.0, [0.37992819659091526, 0.15304591873303086, 0.6903455270798546, 0.5963678105290184],
         [0.017071536900992515, -0.029568769275805977, 0.08134316884595284],
         [0.0007930003429164275, 0.005977023974677798, -0.010338173914736347]),
        (-4.0, [-0.03493966865857858, 0.16934533649282812, 0.23951500606147486, 0.9553710998525815],
         [-0.009886299172298392, 0.04494837382098478, -0.0278632925752696],
         [0.006535891865730558, -0.021213215259450652, 0.017282877464754556]),
        (45.0, [0.44301480432749774, 0.12151891105599782, 0.7391635434405851, 0.49255283315680126],
         [0.02310984835636412, 0.008401079189573068, 0.009575290741551449],
         [0.0019727261253288247, 0.009152031480209865, -0.018284355942833463]),
    ];
    let (times, keys) = scipy_example_keys();
    let s = RotationSpline::new(&times, &keys).unwrap();
    assert!(s.converged());
    // Tolerances: SciPy computes the relative key rotations and the Jacobian coefficients
    // in working precision (posekit: twice the precision, and no cancellation), so the two
    // agree to rounding amplified by the spline system: ~1e-15 here. 1e-13 of the
    // magnitude leaves room for another libm.
    let (w_scale, a_scale) = (0.12, 0.025);
    for (t, q, w, a) in scipy {
        let e = quat_ulps(s.eval(t).unwrap(), q);
        assert!(e < 100.0, "t={t}: rotation {e} ulp");
        let dw = (s.angular_rate(t).unwrap() - Vector3::from(w)).norm();
        assert!(dw < 1e-13 * w_scale, "t={t}: rate off by {dw:e}");
        let da = (s.angular_acceleration(t).unwrap() - Vector3::from(a)).norm();
        assert!(da < 1e-13 * a_scale, "t={t}: acceleration off by {da:e}");
    }
}

/// Smooth keys with uneven steps, for the derivative and continuity checks.
fn smooth_keys() -> (Vec<f64>, Vec<Quat>) {
    let times = vec![0.0, 0.4, 1.5, 1.9, 3.0, 4.2];
    let keys = times
        .iter()
        .map(|&t: &f64| rotvec(0.8 * t.sin(), 0.3 * t, 0.5 * (2.0 * t).cos()))
        .collect();
    (times, keys)
}

#[test]
fn spline_rate_and_acceleration_are_the_derivatives() {
    let (times, keys) = smooth_keys();
    let s = RotationSpline::new(&times, &keys).unwrap();
    assert!(s.converged());
    let h = 1e-5;
    for t in [0.1, 0.7, 1.45, 2.5, 3.3, 4.0] {
        // Body frame: ω^ = R⁻¹Ṙ, by a central difference of the rotation.
        let fd =
            (s.eval(t - h).unwrap().inverse() * s.eval(t + h).unwrap()).to_rotvec() / (2.0 * h);
        let w = s.angular_rate(t).unwrap();
        assert!(close(w, fd, 1e-9), "t={t}: {w:?} vs {fd:?}");
        // Not the space-frame rate Ṙ R⁻¹ (they differ for these keys).
        let space =
            (s.eval(t + h).unwrap() * s.eval(t - h).unwrap().inverse()).to_rotvec() / (2.0 * h);
        assert!(!close(w, space, 1e-3));
        let fd = (s.angular_rate(t + h).unwrap() - s.angular_rate(t - h).unwrap()) / (2.0 * h);
        let a = s.angular_acceleration(t).unwrap();
        assert!(close(a, fd, 1e-8), "t={t}: {a:?} vs {fd:?}");
    }
}

#[test]
fn spline_is_c2_at_interior_keys() {
    let (times, keys) = smooth_keys();
    let s = RotationSpline::new(&times, &keys).unwrap();
    for &t in &times[1..times.len() - 1] {
        // Left limit: just before the key, in the previous interval; right: at the key.
        let d = 1e-9;
        let (l, r) = (t - d, t);
        assert!(s.eval(l).unwrap().angle_to(s.eval(r).unwrap()) < 1e-8);
        assert!(close(
            s.angular_rate(l).unwrap(),
            s.angular_rate(r).unwrap(),
            1e-8
        ));
        // Acceleration: continuous to SciPy's iteration tolerance (1e-9 relative).
        assert!(close(
            s.angular_acceleration(l).unwrap(),
            s.angular_acceleration(r).unwrap(),
            1e-7
        ));
    }
}

#[test]
fn spline_extrapolates_like_scipy_and_checks_its_inputs() {
    let (times, keys) = three_keys();
    let s = RotationSpline::new(&times, &keys).unwrap();
    assert!(s.eval(-1.0).is_ok() && s.eval(10.0).is_ok());
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(
            s.eval(t),
            Err(Error::NonFinite {
                what: "interpolation time"
            })
        );
        assert!(s.angular_rate(t).is_err() && s.angular_acceleration(t).is_err());
    }
    // So far out that the cubic overflows: an error, not a NaN.
    assert!(matches!(s.eval(1e300), Err(Error::NonFinite { .. })));
    assert!(matches!(
        s.angular_rate(1e300),
        Err(Error::NonFinite { .. })
    ));
    // The same key checks as Slerp, in SciPy's order.
    let q = [Quat::<f64>::IDENTITY; 3];
    assert_eq!(
        RotationSpline::new(&[0.0], &q[..1]),
        Err(Error::TooFewKeys {
            found: 1,
            needed: 2
        })
    );
    assert_eq!(
        RotationSpline::new(&[0.0, 1.0], &q),
        Err(Error::WrongLength {
            expected: 3,
            found: 2
        })
    );
    assert_eq!(
        RotationSpline::new(&[0.0, 1.0, 1.0], &q),
        Err(Error::NotIncreasing { index: 2 })
    );
    assert!(matches!(
        RotationSpline::new(&[0.0, 1.0, f64::NAN], &q),
        Err(Error::NonFinite { what: "key times" })
    ));
    // Time steps so extreme that 1/h³ overflows.
    assert!(matches!(
        RotationSpline::new(&[0.0, 1e-120, 1.0], &keys),
        Err(Error::NonFinite { .. })
    ));
}

#[test]
fn spline_f32() {
    let u = Vector3::<f32>::new(0.0, 0.6, 0.8);
    let keys = [about(u, 0.0), about(u, 0.2), about(u, 1.2)];
    let s = RotationSpline::new(&[0.0_f32, 1.0, 2.0], &keys).unwrap();
    let [theta, rate, acc] = one_axis_cubic(0.2, 1.0, 0.5);
    assert!(s.eval(0.5).unwrap().angle_to(about(u, theta as f32)) < 1e-6);
    assert!((s.angular_rate(0.5).unwrap() - u * rate as f32).norm() < 1e-6);
    assert!((s.angular_acceleration(0.5).unwrap() - u * acc as f32).norm() < 1e-5);
    assert_eq!(s.eval(2.0).unwrap(), keys[2]);
}

// =============================================================================================
// 4. Property tests, f64 and f32
// =============================================================================================

fn config() -> ProptestConfig {
    let mut c = ProptestConfig::default();
    if std::env::var_os("PROPTEST_CASES").is_none() {
        c.cases = 256;
    }
    // The extrapolation property skips the pairs whose shorter arc its working-precision
    // reference cannot tell (about 1 in 10).
    c.max_global_rejects = c.cases;
    c.failure_persistence = None;
    c
}

/// `k ε` in the scalar `T`.
fn eps<T: Real>(k: f64) -> T {
    T::from_f64(k) * T::EPSILON
}

/// A uniformly random rotation (normalised 4-vector of uniform components is not uniform,
/// but covers every sign and w ≈ 0; that is what these properties need).
fn quat<T: Real>() -> impl Strategy<Value = Quat<T>> {
    prop::array::uniform4(-1.0_f64..1.0)
        .prop_filter("non-zero", |a| a.iter().any(|c| c.abs() > 1e-3))
        .prop_map(|a| {
            Quat::from_xyzw(
                T::from_f64(a[0]),
                T::from_f64(a[1]),
                T::from_f64(a[2]),
                T::from_f64(a[3]),
            )
            .expect("non-zero")
        })
}

/// A relative angle, with the hard ones weighted up: 0, tiny, moderate, up to π − δ.
fn relative_angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => Just(0.0),
        2 => (-14.0_f64..-1.0).prop_map(|e| 10f64.powf(e)),
        4 => 0.0..PI,
        2 => (-9.0_f64..-2.0).prop_map(|e| PI - 10f64.powf(e)),
        1 => Just(FRAC_PI_2),
    ]
}

/// A pair (q0, q1) with q1 = ±q0 ⊗ exp(θ u).
fn pair<T: Real>() -> impl Strategy<Value = (Quat<T>, Quat<T>)> {
    (
        quat::<T>(),
        prop::array::uniform3(-1.0_f64..1.0),
        relative_angle(),
        any::<bool>(),
    )
        .prop_filter("axis", |(_, u, _, _)| u.iter().any(|c| c.abs() > 1e-3))
        .prop_map(|(q0, u, theta, neg)| {
            let u = Vector3::new(T::from_f64(u[0]), T::from_f64(u[1]), T::from_f64(u[2]))
                .normalized()
                .expect("non-zero");
            let q1 = q0 * about(u, T::from_f64(theta));
            (q0, if neg { -q1 } else { q1 })
        })
}

fn unit_t() -> impl Strategy<Value = f64> {
    prop_oneof![
        1 => prop::sample::select(vec![0.0, 1.0, 0.5, 1e-12, 1.0 - 1e-12]),
        5 => 0.0..=1.0,
    ]
}

fn prop_on_geodesic<T: Real>(q0: Quat<T>, q1: Quat<T>, t: f64) -> Result<(), TestCaseError> {
    let t = T::from_f64(t);
    let s = slerp(q0, q1, t);
    let theta = q0.angle_to(q1);
    let tol = eps::<T>(16.0);
    let d0 = (q0.angle_to(s) - t * theta).abs();
    let d1 = (s.angle_to(q1) - (T::ONE - t) * theta).abs();
    prop_assert!(d0 <= tol && d1 <= tol, "θ={theta} t={t}: {d0}, {d1}");
    let n = s.dot(s) - T::ONE;
    prop_assert!(n.abs() <= eps::<T>(4.0), "|s|² − 1 = {n}");
    Ok(())
}

fn prop_symmetric<T: Real>(q0: Quat<T>, q1: Quat<T>, t: f64) -> Result<(), TestCaseError> {
    let t = T::from_f64(t);
    // Away from exactly π (w of the relative rotation ≠ 0), the reversed curve is the same.
    prop_assume!((q0.inverse() * q1).w() != T::ZERO);
    let a = slerp(q0, q1, t);
    let b = slerp(q1, q0, T::ONE - t);
    let d = a.angle_to(b);
    prop_assert!(d <= eps::<T>(16.0), "t={t}: {d}");
    Ok(())
}

fn prop_extrapolates<T: Real>(q0: Quat<T>, q1: Quat<T>, t: f64) -> Result<(), TestCaseError> {
    let t = T::from_f64(t);
    // q0 ⊗ exp(t·log(q0⁻¹ q1)) through the public exp and log, in working precision. That
    // reference rounds w of the relative rotation (error ~2ε), so it can only tell the
    // shorter arc where |w| is well above that.
    prop_assume!((q0.inverse() * q1).w().abs() > eps::<T>(16.0));
    let omega = (q0.inverse() * q1).to_rotvec();
    let expected = q0 * Quat::from_rotvec(omega * t).expect("finite");
    let d = slerp(q0, q1, t).angle_to(expected);
    prop_assert!(d <= eps::<T>(24.0) * (T::ONE + t.abs()), "t={t}: {d}");
    Ok(())
}

fn prop_shortest_arc<T: Real>(q0: Quat<T>, q1: Quat<T>, t: f64) -> Result<(), TestCaseError> {
    let t = T::from_f64(t);
    prop_assume!((q0.inverse() * q1).w() != T::ZERO);
    let d = slerp(q0, q1, t).angle_to(slerp(q0, -q1, t));
    prop_assert!(d <= eps::<T>(8.0), "{d}");
    Ok(())
}

macro_rules! scalar_suite {
    ($name:ident, $t:ty) => {
        mod $name {
            use super::*;

            proptest! {
                #![proptest_config(config())]

                #[test]
                fn slerp_lies_on_the_geodesic((q0, q1) in pair::<$t>(), t in unit_t()) {
                    prop_on_geodesic(q0, q1, t)?;
                }

                #[test]
                fn slerp_is_symmetric((q0, q1) in pair::<$t>(), t in unit_t()) {
                    prop_symmetric(q0, q1, t)?;
                }

                #[test]
                fn slerp_extrapolates((q0, q1) in pair::<$t>(), t in -2.0_f64..3.0) {
                    prop_extrapolates(q0, q1, t)?;
                }

                #[test]
                fn slerp_is_sign_invariant((q0, q1) in pair::<$t>(), t in unit_t()) {
                    prop_shortest_arc(q0, q1, t)?;
                }
            }
        }
    };
}

scalar_suite!(f64_suite, f64);
scalar_suite!(f32_suite, f32);

// =============================================================================================
// 5. The fixture: mpmath references and SciPy 1.17.1
// =============================================================================================

const FIXTURES: &str = include_str!("fixtures/interp.jsonl");

/// A double-double reference value: `hi + lo`.
type Ref = [f64; 2];

#[derive(Deserialize)]
struct SlerpRecord {
    class: String,
    times: Vec<f64>,
    keys: Vec<[f64; 4]>,
    t: Vec<f64>,
    #[serde(rename = "ref")]
    reference: Vec<[Ref; 4]>,
    ref_alt: Option<Vec<[Ref; 4]>>,
    ambiguous: bool,
}

#[derive(Deserialize)]
struct SplineRecord {
    class: String,
    times: Vec<f64>,
    keys: Vec<[f64; 4]>,
    t: Vec<f64>,
    #[serde(rename = "ref")]
    reference: SplineValues<Ref>,
    scipy: SplineValues<f64>,
    scipy_converged: bool,
}

#[derive(Deserialize)]
struct SplineValues<V> {
    quat: Vec<[V; 4]>,
    rate: Vec<[V; 3]>,
    accel: Vec<[V; 3]>,
}

fn records(kind: &str) -> impl Iterator<Item = serde_json::Value> + '_ {
    FIXTURES
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).expect("fixture line"))
        .filter(move |v| v["kind"] == kind)
}

/// The keys as given. They are unit to rounding, and the references are computed from the
/// exactly normalised keys; rounding them once more through `Quat::from_array` would move a
/// 1e-5 rad step by ε, 1e-11 of its size. posekit's relative rotations (atan2 log) and
/// slerp (normalised result) are scale-invariant, so the raw keys are exact inputs.
fn keys_of(keys: &[[f64; 4]]) -> Vec<Quat> {
    keys.iter()
        .map(|k| Quat::from_xyzw_unchecked(k[0], k[1], k[2], k[3]))
        .collect()
}

/// Max component error in ulps of the largest reference component, sign-invariant.
fn quat_ulps_ref(q: Quat, r: &[Ref; 4]) -> f64 {
    let scale = r.iter().fold(0.0_f64, |m, c| m.max(c[0].abs()));
    let err = |s: f64| {
        q.to_array()
            .iter()
            .zip(r)
            .fold(0.0_f64, |m, (a, b)| m.max(((s * a - b[0]) - b[1]).abs()))
    };
    err(1.0).min(err(-1.0)) / ulp(scale)
}

fn max_into(m: &mut BTreeMap<String, f64>, key: &str, v: f64) {
    let e = m.entry(key.to_string()).or_insert(0.0);
    *e = e.max(v);
}

/// Slerp against the mpmath references, in ulps of the largest component: ≤ 2 ulp in every
/// class, including keys 1e-12 apart and π − 1e-9 apart. At exactly π (`ambiguous`) either
/// geodesic is accepted, but the same one along the whole segment.
#[test]
fn fixture_slerp_within_2_ulp_of_mpmath() {
    let mut worst = BTreeMap::new();
    let mut count = 0;
    for v in records("slerp") {
        let rec: SlerpRecord = serde_json::from_value(v).expect("slerp record");
        let s = Slerp::new(&rec.times, &keys_of(&rec.keys)).expect("fixture keys");
        // The scalar evaluation, then the batch kernels the Python bindings use.
        let mut evaluations: Vec<Vec<Quat>> = vec![rec
            .t
            .iter()
            .map(|t| s.eval(*t).expect("t in range"))
            .collect()];
        for kernel in [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512] {
            if kernel.is_available() {
                let mut out = vec![0.0; 4 * rec.t.len()];
                batch::slerp_eval(kernel, &s, &rec.t, &mut out).expect("t in range");
                evaluations.push(
                    out.chunks_exact(4)
                        .map(|c| Quat::from_xyzw_unchecked(c[0], c[1], c[2], c[3]))
                        .collect(),
                );
            }
        }
        for (k, qs) in evaluations.iter().enumerate() {
            let errs = |refs: &[[Ref; 4]]| -> f64 {
                qs.iter()
                    .zip(refs)
                    .fold(0.0_f64, |m, (q, r)| m.max(quat_ulps_ref(*q, r)))
            };
            let mut e = errs(&rec.reference);
            if rec.ambiguous {
                e = e.min(errs(
                    rec.ref_alt.as_ref().expect("ambiguous record has ref_alt"),
                ));
            }
            assert!(e <= 2.0, "class {} (evaluation {k}): {e} ulp", rec.class);
            let class = if k == 0 {
                rec.class.clone()
            } else {
                format!("{} [batch {k}]", rec.class)
            };
            max_into(&mut worst, &class, e);
        }
        count += rec.t.len();
    }
    assert!(count > 300, "only {count} slerp evaluations in the fixture");
    println!("slerp vs mpmath, max ulps per class ({count} evaluations): {worst:?}");
}

/// At exactly π (the `ambiguous` records, q0·q1 = 0 exactly) slerp takes the canonical
/// geodesic: the one whose relative rotation at the midpoint, `q0⁻¹ ⊗ s(½)` with w > 0, has
/// its first non-zero vector component positive (the canonical rotation vector at π, as
/// `Quat::to_rotvec`). That is checked here directly, not through the fixture's `ref`: the
/// generator applies the same rule to the relative quaternion of the *normalised* keys in
/// mpmath, whose w is then ±1e-70 rounding noise rather than 0, so for one of the two random
/// pairs its `ref` is the other geodesic.
#[test]
fn fixture_slerp_at_exactly_pi_takes_the_canonical_geodesic() {
    let mut n = 0;
    for v in records("slerp") {
        let rec: SlerpRecord = serde_json::from_value(v).expect("slerp record");
        if !rec.ambiguous {
            continue;
        }
        let keys = keys_of(&rec.keys);
        assert_eq!(keys[0].dot(keys[1]), 0.0);
        let s = Slerp::new(&rec.times, &keys).expect("fixture keys");
        let mid = s.eval(0.5 * (rec.times[0] + rec.times[1])).unwrap();
        let r = (keys[0].inverse() * mid).canonical();
        let first = r
            .vector()
            .to_array()
            .into_iter()
            .find(|c| c.abs() > 1e-8)
            .expect("a π/2 rotation has an axis");
        assert!(
            first > 0.0,
            "{:?}: mid-point relative rotation {r:?}",
            rec.keys
        );
        n += 1;
    }
    assert_eq!(n, 4);
}

/// Relative error of `v` against `r`, in units of `scale`.
fn vec_err(v: Vector3, r: [f64; 3], scale: f64) -> f64 {
    (v - Vector3::from(r)).norm() / scale
}

fn max_norm<V: Copy>(vs: &[[V; 3]], f: impl Fn(V) -> f64) -> f64 {
    vs.iter()
        .map(|v| Vector3::new(f(v[0]), f(v[1]), f(v[2])).norm())
        .fold(0.0, f64::max)
}

/// posekit's spline is SciPy's (the same truncated iteration), so it is compared with SciPy's
/// output; where SciPy's iteration converged, also with the fully converged mpmath spline.
///
/// Scales: absolute for the unit quaternion; for rates the record's largest |rate|, for
/// accelerations the largest |acceleration| (or |rate|/span if larger). Tolerances:
/// - against SciPy, `1e-13 + 8ε/ρ_min` (ρ_min the smallest key step in rad): the two run the
///   same iteration and differ by rounding, dominated by SciPy's relative key rotations
///   (working precision, so ε/ρ relative; measured 3.6e-12 at steps of 8.5e-6 rad, ≤ 4e-15
///   everywhere else);
/// - against mpmath where SciPy converged (to far below its 1e-9 test), 1e-13: measured
///   ≤ 9e-16. Where SciPy stopped at 10 iterations it is 1e-10…1e-4 away from the converged
///   spline (the fixture's `scipy_accel_jump`), and so is posekit, by design.
#[test]
fn fixture_spline_matches_scipy() {
    println!("class (SciPy converged?): quat abs, rate rel, accel rel; vs SciPy | vs mpmath");
    for v in records("spline") {
        let rec: SplineRecord = serde_json::from_value(v).expect("spline record");
        let keys = keys_of(&rec.keys);
        let s = RotationSpline::new(&rec.times, &keys).expect("fixture keys");
        assert_eq!(s.converged(), rec.scipy_converged, "class {}", rec.class);
        let w_scale = max_norm(&rec.scipy.rate, |x| x);
        // A single value may be near zero (two keys: the acceleration is rounding noise), so
        // the scale is the record's: the largest |rate| and, for the acceleration, also
        // that rate changing by its own size over the span.
        let span = rec.times[rec.times.len() - 1] - rec.times[0];
        let a_scale = max_norm(&rec.scipy.accel, |x| x).max(w_scale / span);
        let dd = |v: &[Ref; 3]| [v[0][0] + v[0][1], v[1][0] + v[1][1], v[2][0] + v[2][1]];
        // [vs SciPy: quat, rate, accel; vs mpmath: quat, rate, accel]
        let mut e = [0.0_f64; 6];
        for (i, &t) in rec.t.iter().enumerate() {
            let q = s.eval(t).unwrap();
            let w = s.angular_rate(t).unwrap();
            let a = s.angular_acceleration(t).unwrap();
            let (qa, sq) = (q.to_array(), rec.scipy.quat[i]);
            let d = |sign: f64| (0..4).fold(0.0_f64, |m, k| m.max((sign * qa[k] - sq[k]).abs()));
            let r = &rec.reference;
            let now = [
                d(1.0).min(d(-1.0)),
                vec_err(w, rec.scipy.rate[i], w_scale),
                vec_err(a, rec.scipy.accel[i], a_scale),
                quat_ulps_ref(q, &r.quat[i]) * ulp(0.5),
                vec_err(w, dd(&r.rate[i]), w_scale),
                vec_err(a, dd(&r.accel[i]), a_scale),
            ];
            for k in 0..6 {
                e[k] = e[k].max(now[k]);
            }
        }
        // SciPy forms the relative key rotations Log(R_i⁻¹ R_{i+1}) from a working-precision
        // product: absolute error ~ε, relative ε/|ρ_i|, which the rates inherit. posekit
        // forms them at twice the precision. That, amplified by the linear system, bounds
        // the difference; 1e-13 of the scale on top covers the rest of the rounding.
        let rho_min = keys
            .windows(2)
            .map(|k| k[0].angle_to(k[1]))
            .fold(f64::INFINITY, f64::min);
        let scipy_tol = 1e-13 + 8.0 * f64::EPSILON / rho_min;
        println!(
            "{:12} ({:5}): {:.1e} {:.1e} {:.1e} | {:.1e} {:.1e} {:.1e}   (min step {rho_min:.1e} rad, SciPy tolerance {scipy_tol:.1e})",
            rec.class, rec.scipy_converged, e[0], e[1], e[2], e[3], e[4], e[5]
        );
        assert!(
            e[..3].iter().all(|&x| x <= scipy_tol),
            "class {}: {e:?}",
            rec.class
        );
        if rec.scipy_converged {
            // Converged to far below SciPy's 1e-9: the mpmath spline to rounding.
            assert!(
                e[3..].iter().all(|&x| x <= 1e-13),
                "class {}: {e:?}",
                rec.class
            );
        }
    }
}
