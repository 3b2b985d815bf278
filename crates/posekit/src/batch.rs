//! Batch conversions over flat `f64` arrays: the hot loops of the Python bindings.
//!
//! Each function converts many rotations stored back to back (quaternions `[x, y, z, w]`,
//! row-major 3×3 matrices) with the accuracy of the one-at-a-time conversions it stands for
//! (≤ 2 ulp, Euler ≤ 2e-15 rad by the encoded rotation; tests/accuracy.rs runs both
//! [`Kernel`]s on the mpmath fixtures), but faster:
//! - items are processed four at a time in lanes with branch-free code, which the compiler
//!   turns into SIMD;
//! - atan2 is [`atan2_pair`]: a polynomial with one range reduction and a corrected
//!   division, no libm call;
//! - the error-free products behind the double-double steps use a fused multiply–add
//!   (2 flops instead of Dekker's 17) when [`Kernel::Avx2Fma`] is chosen, which
//!   [`Kernel::detect`] does at run time on x86-64 CPUs that have it;
//! - an item outside the fast path's domain (tiny vector parts, a matrix that needs
//!   projecting or is invalid) is handed to the scalar conversion, so results and errors
//!   are those of the scalar API there.

use crate::interp::Slerp;
use crate::so3::quat::canonical_sign_is_negative;
use crate::{Error, EulerSeq, Quat};
use core::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// The instruction set a batch function runs on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kernel {
    /// Any target: products made exact by Dekker's splitting, no FMA.
    Portable,
    /// x86-64 with AVX2 and FMA. Chosen only if the CPU has both (checked at run time, and
    /// again by every function, which falls back to [`Kernel::Portable`] without them).
    Avx2Fma,
}

impl Kernel {
    /// The fastest kernel this CPU runs.
    ///
    /// ```
    /// use posekit::batch::Kernel;
    /// assert!(Kernel::detect().is_available());
    /// ```
    #[must_use]
    pub fn detect() -> Self {
        if Kernel::Avx2Fma.is_available() {
            Kernel::Avx2Fma
        } else {
            Kernel::Portable
        }
    }

    /// True if this kernel runs on this CPU.
    #[must_use]
    pub fn is_available(self) -> bool {
        match self {
            Kernel::Portable => true,
            Kernel::Avx2Fma => fma_available(),
        }
    }
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
fn fma_available() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

#[cfg(not(all(feature = "std", target_arch = "x86_64")))]
fn fma_available() -> bool {
    false
}

/// Defines `pub fn $name(kernel, args) -> R` that runs `$imp::<Plain>` or, compiled with
/// AVX2 and FMA enabled, `$imp::<Fused>`; the fused variant only where the CPU has them.
macro_rules! dispatch {
    ($(#[$m:meta])* $vis:vis fn $name:ident($($a:ident: $t:ty),*) -> $r:ty = $imp:ident;) => {
        $(#[$m])*
        $vis fn $name(kernel: Kernel, $($a: $t),*) -> $r {
            #[cfg(all(feature = "std", target_arch = "x86_64"))]
            {
                #[target_feature(enable = "avx2,fma")]
                unsafe fn fused($($a: $t),*) -> $r {
                    $imp::<Fused>($($a),*)
                }
                if kernel == Kernel::Avx2Fma && fma_available() {
                    // SAFETY: the CPU has AVX2 and FMA (checked just above).
                    return unsafe { fused($($a),*) };
                }
            }
            let _ = kernel;
            $imp::<Plain>($($a),*)
        }
    };
}

// =============================================================================================
// Arithmetic strategies: the error-free product with or without FMA
// =============================================================================================

/// How `a·b + c` and the exact product are formed.
trait Arith: Copy {
    /// `a·b + c`, fused or with two roundings (only where either is accurate enough).
    fn madd(a: f64, b: f64, c: f64) -> f64;
    /// `a·b = p + e` exactly.
    fn two_prod(a: f64, b: f64) -> (f64, f64);
}

/// Dekker's product, separate multiply and add: correct on every target.
#[derive(Clone, Copy)]
struct Plain;

impl Arith for Plain {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a * b + c
    }
    #[inline(always)]
    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        crate::exact::two_prod(a, b)
    }
}

/// The fused multiply–add: only inside functions compiled with the `fma` feature, where
/// `mul_add` is one instruction (elsewhere it would be a slow library call).
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[derive(Clone, Copy)]
struct Fused;

#[cfg(all(feature = "std", target_arch = "x86_64"))]
impl Arith for Fused {
    #[inline(always)]
    fn madd(a: f64, b: f64, c: f64) -> f64 {
        a.mul_add(b, c)
    }
    #[inline(always)]
    fn two_prod(a: f64, b: f64) -> (f64, f64) {
        let p = a * b;
        (p, a.mul_add(b, -p))
    }
}

/// Knuth's two-sum: `a + b = s + e` exactly.
#[inline(always)]
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a + b = s + e` exactly for |a| ≥ |b| (or a = 0).
#[inline(always)]
fn fast_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

/// A double-double `hi + lo`.
type P2 = (f64, f64);

#[inline(always)]
fn p_add(a: P2, b: P2) -> P2 {
    let (s, e) = two_sum(a.0, b.0);
    fast_two_sum(s, e + (a.1 + b.1))
}

#[inline(always)]
fn p_neg(a: P2) -> P2 {
    (-a.0, -a.1)
}

#[inline(always)]
fn p_mul<S: Arith>(a: P2, b: P2) -> P2 {
    let (p, e) = S::two_prod(a.0, b.0);
    fast_two_sum(p, e + (a.0 * b.1 + a.1 * b.0))
}

#[inline(always)]
fn p_scale<S: Arith>(a: P2, b: f64) -> P2 {
    let (p, e) = S::two_prod(a.0, b);
    fast_two_sum(p, e + a.1 * b)
}

/// √a for a pair a > 0.
#[inline(always)]
fn p_sqrt<S: Arith>(a: P2) -> P2 {
    let s = a.0.sqrt();
    let (p, e) = S::two_prod(s, s);
    let r = ((a.0 - p) - e) + a.1;
    fast_two_sum(s, r / (s + s))
}

/// 1/a for a pair a ≠ 0 (to ~2⁻¹⁰⁰ relative).
#[inline(always)]
fn p_recip<S: Arith>(a: P2) -> P2 {
    let y = 1.0 / a.0;
    let (p, e) = S::two_prod(y, a.0);
    let r = ((1.0 - p) - e) - y * a.1;
    fast_two_sum(y, r * y)
}

// =============================================================================================
// atan2
// =============================================================================================

/// atan(t) = t + t·s·P(s), s = t², on |t| ≤ ½: least-squares fit at Chebyshev nodes
/// (mpmath, coefficients rounded one at a time with the rest refitted); relative truncation
/// error 2.5e-19 (0.002 of an ulp) with these f64 coefficients.
const ATAN: [f64; 13] = [
    -0.3333333333333331,
    0.19999999999992593,
    -0.14285714284904108,
    0.11111111066075895,
    -0.09090907604558811,
    0.07692275977157322,
    -0.06666206445737173,
    0.058776731390163456,
    -0.052292909690222295,
    0.04586821613648578,
    -0.0370570600114155,
    0.02357061824276126,
    -0.00831455560827158,
];

/// The low parts of π/4, π/2, π (each constant = its f64 + this).
const FRAC_PI_4_LO: f64 = 3.061616997868383e-17;
const FRAC_PI_2_LO: f64 = 6.123233995736766e-17;
const PI_LO: f64 = 1.2246467991473532e-16;

/// atan2(y, x) for finite y, x, as a pair `hi + lo` with `hi` within ~0.6 ulp (C99's
/// signed zeros: atan2(±0, +0) = ±0, atan2(±0, −0) = ±π).
///
/// With n = min(|y|, |x|), d = max(|y|, |x|): t = n/d when n ≤ d/2, else
/// t = (n − d)/(n + d) (n − d exact by Sterbenz, n + d carried as a pair) and π/4 added;
/// the rounding error of the division is recovered exactly (the residual of the product)
/// and added to first order, so only the polynomial's rounding (|t·s·P| ≤ 0.09·|atan t|)
/// and the final sum with the quadrant's constant (at pair precision) round.
#[inline(always)]
fn atan2_pair<S: Arith>(y: f64, x: f64) -> P2 {
    let (ay, ax) = (y.abs(), x.abs());
    let swap = ay > ax;
    let n = if swap { ax } else { ay };
    let d = if swap { ay } else { ax };
    let reduce = n + n > d;
    // Numerator and denominator of t (the denominator a pair): n/d or (n − d)/(n + d).
    let (num, den, den_lo) = if reduce {
        let (s, e) = two_sum(n, d);
        (n - d, s, e)
    } else {
        // d = 0 only at y = x = 0, where n = 0 too: t = 0/1.
        (n, if d == 0.0 { 1.0 } else { d }, 0.0)
    };
    let t = num / den;
    // num − t·(den + den_lo), the residual of the rounded quotient, to first order exact.
    let (p, e) = S::two_prod(t, den);
    let rem = ((num - p) - e) - t * den_lo;
    let s = t * t;
    let mut poly = ATAN[12];
    for c in ATAN[..12].iter().rev() {
        poly = S::madd(poly, s, *c);
    }
    // atan(t + δ) = atan t + δ/(1 + t²): δ = rem/den, so δ/(1 + t²) = rem/(den + num·t).
    let corr = rem / (den + num * t);
    let tail = S::madd(t * s, poly, corr);
    let (r_hi, r_lo) = fast_two_sum(t, tail);
    // Reduced: r ∈ [−atan(1/3), 0] (t ≤ 0) around π/4.
    let (r_hi, r_lo) = if reduce {
        let (h, l) = fast_two_sum(FRAC_PI_4, r_hi);
        fast_two_sum(h, l + (FRAC_PI_4_LO + r_lo))
    } else {
        (r_hi, r_lo)
    };
    // Quadrants: atan2 = K + σ·r with (K, σ) = (0, +), (π/2, −) if |y| > |x|, and for
    // x < 0 (or −0) π minus that.
    let neg_x = x.is_sign_negative();
    let (k_hi, k_lo, sigma) = match (swap, neg_x) {
        (false, false) => (0.0, 0.0, 1.0),
        (true, false) => (FRAC_PI_2, FRAC_PI_2_LO, -1.0),
        (true, true) => (FRAC_PI_2, FRAC_PI_2_LO, 1.0),
        (false, true) => (PI, PI_LO, -1.0),
    };
    let (h, l) = two_sum(k_hi, sigma * r_hi);
    let (h, l) = fast_two_sum(h, l + (k_lo + sigma * r_lo));
    let sign = if y.is_sign_negative() { -1.0 } else { 1.0 };
    (sign * h, sign * l)
}

/// atan2 rounded to f64, Portable arithmetic (for tests and scalar callers).
#[doc(hidden)]
#[must_use]
pub fn atan2(y: f64, x: f64) -> f64 {
    atan2_pair::<Plain>(y, x).0
}

// =============================================================================================
// Lanes
// =============================================================================================

/// Items per block: four lanes of f64 (one AVX2 register).
const LANES: usize = 4;
type V = [f64; LANES];

#[inline(always)]
fn lanes(mut f: impl FnMut(usize) -> f64) -> V {
    [f(0), f(1), f(2), f(3)]
}

/// Runs `block(inputs, outputs)` over blocks of [`LANES`] items of widths `IW`, `OW`
/// (structure of arrays: `inputs[component][lane]`, and the number of real lanes); the last
/// partial block is padded with copies of `pad`. Returns a mask per block of lanes that `block` could not handle, which
/// `fallback(item, input, output)` then redoes.
#[inline(always)]
fn run_blocks<const IW: usize, const OW: usize>(
    input: &[f64],
    out: &mut [f64],
    pad: [f64; IW],
    mut block: impl FnMut(&[V; IW], &mut [V; OW], usize) -> [bool; LANES],
    mut fallback: impl FnMut(usize, &[f64], &mut [f64]),
) {
    let n = (input.len() / IW).min(out.len() / OW);
    let full = n / LANES;
    for (b, (x, o)) in input
        .chunks_exact(IW * LANES)
        .zip(out.chunks_exact_mut(OW * LANES))
        .take(full)
        .enumerate()
    {
        run_block(b * LANES, x, o, LANES, pad, &mut block, &mut fallback);
    }
    let rest = n - full * LANES;
    if rest > 0 {
        let base = full * LANES;
        run_block(
            base,
            &input[base * IW..n * IW],
            &mut out[base * OW..n * OW],
            rest,
            pad,
            &mut block,
            &mut fallback,
        );
    }
}

/// One block of [`run_blocks`]: `count` items from `x` (padded), into `o`. A function,
/// not a closure, so that it inlines into the caller and gets its target features.
#[inline(always)]
fn run_block<const IW: usize, const OW: usize>(
    base: usize,
    x: &[f64],
    o: &mut [f64],
    count: usize,
    pad: [f64; IW],
    block: &mut impl FnMut(&[V; IW], &mut [V; OW], usize) -> [bool; LANES],
    fallback: &mut impl FnMut(usize, &[f64], &mut [f64]),
) {
    let mut inp = [[0.0; LANES]; IW];
    for l in 0..LANES {
        for c in 0..IW {
            inp[c][l] = if l < count { x[l * IW + c] } else { pad[c] };
        }
    }
    let mut res = [[0.0; LANES]; OW];
    let slow = block(&inp, &mut res, count);
    for l in 0..count {
        for c in 0..OW {
            o[l * OW + c] = res[c][l];
        }
    }
    if slow.iter().any(|&s| s) {
        for l in 0..count {
            if slow[l] {
                fallback(
                    base + l,
                    &x[l * IW..(l + 1) * IW],
                    &mut o[l * OW..(l + 1) * OW],
                );
            }
        }
    }
}

const IDENTITY: [f64; 4] = [0.0, 0.0, 0.0, 1.0];

#[inline(always)]
fn quat_of(x: &[f64]) -> Quat {
    Quat::from_xyzw_unchecked(x[0], x[1], x[2], x[3])
}

// =============================================================================================
// Quaternion → Euler angles
// =============================================================================================

dispatch! {
    /// [`Quat::to_euler`] of every quaternion `[x, y, z, w]` of `quats` (unit, finite) in
    /// `seq`, each angle times `unit` (1, or 180/π for degrees), into `out` (3 per item).
    /// Returns true if any item is at gimbal lock.
    ///
    /// ```
    /// use posekit::batch::{quat_to_euler, Kernel};
    /// use posekit::EulerSeq;
    /// let h = 0.5_f64.sqrt();
    /// let mut out = [0.0; 6];
    /// let locked = quat_to_euler(Kernel::detect(), EulerSeq::new("xyz")?, 1.0,
    ///     &[0.0, 0.0, h, h, 0.0, h, 0.0, h], &mut out);
    /// assert!(locked);
    /// assert!((out[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn quat_to_euler(seq: EulerSeq, unit: f64, quats: &[f64], out: &mut [f64]) -> bool = euler_impl;
}

#[inline(always)]
fn euler_impl<S: Arith>(seq: EulerSeq, unit: f64, quats: &[f64], out: &mut [f64]) -> bool {
    // As Quat::to_euler: the extrinsic order, the proper-Euler form, the parity.
    let [s0, s1, s2] = seq.axes();
    let extrinsic = seq.is_extrinsic();
    let (i, j, k) = if extrinsic {
        (s0, s1, s2)
    } else {
        (s2, s1, s0)
    };
    let proper = i == k;
    let k = if proper { 3 - i - j } else { k };
    let (i, j, k) = (usize::from(i), usize::from(j), usize::from(k));
    let parity = if (i + 1) % 3 == j { 1.0 } else { -1.0 };
    let locked_sign = if extrinsic { -1.0 } else { 1.0 };
    let mut any_lock = false;
    run_blocks::<4, 3>(
        quats,
        out,
        IDENTITY,
        #[inline(always)]
        |q, o, count| {
            let w = &q[3];
            let (a, b, c, d) = if proper {
                (
                    *w,
                    q[i],
                    q[j],
                    lanes(
                        #[inline(always)]
                        |l| q[k][l] * parity,
                    ),
                )
            } else {
                (
                    lanes(
                        #[inline(always)]
                        |l| w[l] - q[j][l],
                    ),
                    lanes(
                        #[inline(always)]
                        |l| q[i][l] + q[k][l] * parity,
                    ),
                    lanes(
                        #[inline(always)]
                        |l| q[j][l] + w[l],
                    ),
                    lanes(
                        #[inline(always)]
                        |l| q[k][l] * parity - q[i][l],
                    ),
                )
            };
            let mut locks = [false; LANES];
            for l in 0..LANES {
                let ab = (a[l] * a[l] + b[l] * b[l]).sqrt();
                let cd = (c[l] * c[l] + d[l] * d[l]).sqrt();
                let m = atan2_pair::<S>(cd, ab);
                let hs = atan2_pair::<S>(b[l], a[l]);
                let hd = atan2_pair::<S>(d[l], c[l]);
                let tiny = f64::EPSILON * 0.5 * (ab * ab + cd * cd).sqrt();
                // The outer angles, each from the pair sum/difference rounded once.
                let (dh, dl) = two_sum(hs.0, -hd.0);
                let diff = dh + (dl + (hs.1 - hd.1));
                let (sh, sl) = two_sum(hs.0, hd.0);
                let sum = sh + (sl + (hs.1 + hd.1));
                let cd_tiny = cd <= tiny;
                let ab_tiny = ab <= tiny;
                // As the scalar conversion: at gimbal lock the first angle from the pair that
                // is left, the third 0; then the Tait–Bryan parity on the third.
                let lock = cd_tiny || ab_tiny;
                let locked = if cd_tiny {
                    2.0 * hs.0
                } else {
                    2.0 * hd.0 * locked_sign
                };
                let mut e0 = if lock {
                    locked
                } else if extrinsic {
                    diff
                } else {
                    sum
                };
                let mut e2 = if lock {
                    0.0
                } else if extrinsic {
                    sum
                } else {
                    diff
                };
                if !proper {
                    if extrinsic {
                        e2 *= parity;
                    } else {
                        e0 *= parity;
                    }
                }
                // 2·atan2 − π/2 at pair precision, kept in the closed range.
                let middle = if proper {
                    (2.0 * m.0).min(PI)
                } else {
                    let (h, lo) = two_sum(2.0 * m.0, -FRAC_PI_2);
                    (h + (lo + (2.0 * m.1 - FRAC_PI_2_LO))).clamp(-FRAC_PI_2, FRAC_PI_2)
                };
                let e = [wrap_pi(e0), middle, wrap_pi(e2)];
                for c in 0..3 {
                    o[c][l] = e[c] * unit;
                }
                locks[l] = lock;
            }
            any_lock |= locks[..count].iter().any(|&x| x);
            [false; LANES]
        },
        #[inline(always)]
        |_, _, _| {},
    );
    any_lock
}

/// (−2π, 2π] to (−π, π], as the scalar conversion.
#[inline(always)]
fn wrap_pi(a: f64) -> f64 {
    if a > PI {
        a - 2.0 * PI
    } else if a <= -PI {
        a + 2.0 * PI
    } else {
        a
    }
}

// =============================================================================================
// Quaternion → rotation vector, angle
// =============================================================================================

/// Below this largest |vector component| the squares would lose bits to underflow: the
/// scalar conversion (which rescales first) takes over.
const TINY_VECTOR: f64 = 1.0e-140;

/// True where the pair norm of the vector part (largest |component| `m`) needs no
/// rescaling: false for NaN too.
#[inline(always)]
fn in_fast_domain(m: f64, w: f64) -> bool {
    (TINY_VECTOR..=1.0e100).contains(&m) && w.abs() <= 1.0e100
}

dispatch! {
    /// [`Quat::to_rotvec`] of every quaternion of `quats`, times `unit`, into `out`
    /// (3 per item).
    ///
    /// ```
    /// use posekit::batch::{quat_to_rotvec, Kernel};
    /// let mut out = [0.0; 3];
    /// quat_to_rotvec(Kernel::detect(), 1.0, &[0.0, 0.0, 1.0, 0.0], &mut out);
    /// assert_eq!(out, [0.0, 0.0, std::f64::consts::PI]);
    /// ```
    pub fn quat_to_rotvec(unit: f64, quats: &[f64], out: &mut [f64]) -> () = rotvec_impl;
}

#[inline(always)]
fn rotvec_impl<S: Arith>(unit: f64, quats: &[f64], out: &mut [f64]) {
    run_blocks::<4, 3>(
        quats,
        out,
        IDENTITY,
        #[inline(always)]
        |q, o, _| {
            let mut slow = [false; LANES];
            for l in 0..LANES {
                let c = [q[0][l], q[1][l], q[2][l], q[3][l]];
                let flip = canonical_sign_is_negative(c);
                let sg = if flip { -1.0 } else { 1.0 };
                let v = [c[0] * sg, c[1] * sg, c[2] * sg];
                let w = c[3] * sg;
                let m = v[0].abs().max(v[1].abs()).max(v[2].abs());
                let zero = m == 0.0;
                slow[l] = !(zero || in_fast_domain(m, w));
                // ‖v‖ at pair precision, then θ = 2·atan2(‖v‖, w) to first order in its
                // low part (n² + w² = 1), then θ/‖v‖ as a pair: rounded once at the end.
                let n2 = p_add(
                    p_add(S::two_prod(v[0], v[0]), S::two_prod(v[1], v[1])),
                    S::two_prod(v[2], v[2]),
                );
                let n2 = if zero { (1.0, 0.0) } else { n2 };
                let n = p_sqrt::<S>(n2);
                let h = atan2_pair::<S>(n.0, w);
                let theta = (2.0 * h.0, 2.0 * (h.1 + w * n.1));
                let inv = p_recip::<S>(n);
                let f = p_mul::<S>(theta, inv);
                for c in 0..3 {
                    let (p, e) = S::two_prod(f.0, v[c]);
                    let r = p + (e + f.1 * v[c]);
                    o[c][l] = if zero { 0.0 } else { r * unit };
                }
            }
            slow
        },
        #[inline(always)]
        |_, x, o| {
            let r = quat_of(x).to_rotvec() * unit;
            o.copy_from_slice(&[r.x, r.y, r.z]);
        },
    );
}

dispatch! {
    /// [`Quat::angle`] of every quaternion of `quats` (unit to rounding) into `out`
    /// (1 per item), with ‖v‖ at pair precision (≤ 2 ulp).
    ///
    /// ```
    /// use posekit::batch::{quat_angle, Kernel};
    /// let mut out = [0.0; 1];
    /// quat_angle(Kernel::detect(), &[1.0, 0.0, 0.0, 0.0], &mut out);
    /// assert_eq!(out[0], std::f64::consts::PI);
    /// ```
    pub fn quat_angle(quats: &[f64], out: &mut [f64]) -> () = angle_impl;
}

#[inline(always)]
fn angle_impl<S: Arith>(quats: &[f64], out: &mut [f64]) {
    run_blocks::<4, 1>(
        quats,
        out,
        IDENTITY,
        #[inline(always)]
        |q, o, _| {
            let mut slow = [false; LANES];
            for l in 0..LANES {
                let (x, y, z, w) = (q[0][l], q[1][l], q[2][l], q[3][l]);
                let m = x.abs().max(y.abs()).max(z.abs());
                let zero = m == 0.0;
                // Where the squares would lose bits (tiny or huge), the scalar path.
                slow[l] = !(zero || in_fast_domain(m, w));
                // ‖v‖ at pair precision and atan2 corrected for its low part, as the
                // rotation vector: one rounding at the end.
                let n2 = p_add(
                    p_add(S::two_prod(x, x), S::two_prod(y, y)),
                    S::two_prod(z, z),
                );
                let n2 = if zero { (1.0, 0.0) } else { n2 };
                let n = p_sqrt::<S>(n2);
                let aw = w.abs();
                let h = atan2_pair::<S>(n.0, aw);
                let angle = 2.0 * h.0 + 2.0 * (h.1 + aw * n.1);
                o[0][l] = if zero { 0.0 } else { angle };
            }
            slow
        },
        #[inline(always)]
        |_, x, o| o[0] = quat_of(x).angle(),
    );
}

// =============================================================================================
// Matrix → quaternion
// =============================================================================================

dispatch! {
    /// The quaternion of every row-major 3×3 matrix of `mats` into `out` (4 per item), as
    /// [`Quat::from_matrix_with_tolerance`] (with `validate`) or
    /// [`crate::Rot3::from_rows_unchecked`]`(m).to_quat()` (without).
    ///
    /// # Errors
    /// The first failing item's index and error (only with `validate`); items before it
    /// are written, the rest of `out` is unspecified.
    ///
    /// ```
    /// use posekit::batch::{matrix_to_quat, Kernel};
    /// let mut out = [0.0; 4];
    /// let m = [1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0];
    /// matrix_to_quat(Kernel::detect(), true, f64::INFINITY, &m, &mut out).unwrap();
    /// assert_eq!(out, [1.0, 0.0, 0.0, 0.0]);
    /// ```
    pub fn matrix_to_quat(validate: bool, tolerance: f64, mats: &[f64], out: &mut [f64]) -> Result<(), (usize, Error)> = matrix_impl;
}

#[inline(always)]
fn rows_of(x: &[f64]) -> [[f64; 3]; 3] {
    [[x[0], x[1], x[2]], [x[3], x[4], x[5]], [x[6], x[7], x[8]]]
}

#[inline(always)]
fn matrix_impl<S: Arith>(
    validate: bool,
    tolerance: f64,
    mats: &[f64],
    out: &mut [f64],
) -> Result<(), (usize, Error)> {
    let mut error: Option<(usize, Error)> = None;
    let eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
    // Orthonormal to rounding (as the scalar validation decides): no projection.
    let rounding = 16.0 * f64::EPSILON;
    run_blocks::<9, 4>(
        mats,
        out,
        eye,
        #[inline(always)]
        |mm, o, _| {
            let mut slow = [false; LANES];
            for l in 0..LANES {
                let m = [
                    [mm[0][l], mm[1][l], mm[2][l]],
                    [mm[3][l], mm[4][l], mm[5][l]],
                    [mm[6][l], mm[7][l], mm[8][l]],
                ];
                if validate {
                    let finite = m.iter().flatten().all(|v| v.is_finite()) && !tolerance.is_nan();
                    let det = crate::linalg::mat3_det(&m);
                    let dev = crate::linalg::orthonormality_deviation(&m);
                    slow[l] = !(finite && det > 0.0 && dev <= rounding);
                }
                let q = shepperd_pair::<S>(&m);
                for c in 0..4 {
                    o[c][l] = q[c];
                }
            }
            slow
        },
        #[inline(always)]
        |i, x, o| {
            if error.is_some() {
                return;
            }
            match Quat::from_matrix_with_tolerance(rows_of(x), tolerance) {
                Ok(q) => o.copy_from_slice(&q.to_array()),
                Err(e) => error = Some((i, e)),
            }
        },
    );
    error.map_or(Ok(()), Err)
}

/// Shepperd/Markley's pivoted column of 4qqᵀ (as `QuatPair::from_matrix`, the branches
/// turned into selects), normalised at pair precision and rounded once.
#[inline(always)]
fn shepperd_pair<S: Arith>(m: &[[f64; 3]; 3]) -> [f64; 4] {
    let (m00, m11, m22) = (m[0][0], m[1][1], m[2][2]);
    let tr = m00 + m11 + m22;
    let case_w = tr >= m00 && tr >= m11 && tr >= m22;
    let case_x = !case_w && m00 >= m11 && m00 >= m22;
    let case_y = !case_w && !case_x && m11 >= m22;
    let case_z = !case_w && !case_x && !case_y;
    let d21 = two_sum(m[2][1], -m[1][2]);
    let d02 = two_sum(m[0][2], -m[2][0]);
    let d10 = two_sum(m[1][0], -m[0][1]);
    let s01 = two_sum(m[0][1], m[1][0]);
    let s02 = two_sum(m[0][2], m[2][0]);
    let s12 = two_sum(m[1][2], m[2][1]);
    // 1 ± m00 ± m11 ± m22 with the signs of the case: two exact sums, one pair addition.
    let sa = if case_y || case_z { -m00 } else { m00 };
    let sb = if case_x || case_z { -m11 } else { m11 };
    let sc = if case_x || case_y { -m22 } else { m22 };
    let pivot = p_add(two_sum(1.0, sa), two_sum(sb, sc));
    let case = (case_w, case_x, case_y);
    let col = [
        pick(case, d21, pivot, s01, s02),
        pick(case, d02, s01, pivot, s12),
        pick(case, d10, s02, s12, pivot),
        pick(case, pivot, d21, d02, d10),
    ];
    let n2 = p_add(
        p_add(p_mul::<S>(col[0], col[0]), p_mul::<S>(col[1], col[1])),
        p_add(p_mul::<S>(col[2], col[2]), p_mul::<S>(col[3], col[3])),
    );
    let inv = p_recip::<S>(p_sqrt::<S>(n2));
    let mut q = [0.0; 4];
    for (q, c) in q.iter_mut().zip(col) {
        let r = p_mul::<S>(c, inv);
        *q = r.0 + r.1;
    }
    q
}

/// The pair of the pivot case `(w, x, y)` (else z), as a select.
#[inline(always)]
fn pick(case: (bool, bool, bool), w: P2, x: P2, y: P2, z: P2) -> P2 {
    if case.0 {
        w
    } else if case.1 {
        x
    } else if case.2 {
        y
    } else {
        z
    }
}

// =============================================================================================
// Slerp
// =============================================================================================

dispatch! {
    /// [`Slerp::eval`] at every time of `times` into `out` (4 per item).
    ///
    /// # Errors
    /// The first failing time's index and [`Slerp::eval`]'s error (non-finite or out of
    /// range); items before it are written, the rest of `out` is unspecified.
    ///
    /// ```
    /// use posekit::batch::{slerp_eval, Kernel};
    /// use posekit::{interp::Slerp, Quat};
    /// let s = Slerp::new(&[0.0, 1.0], &[Quat::IDENTITY, Quat::from_xyzw(1.0, 0.0, 0.0, 0.0)?])?;
    /// let mut out = [0.0; 4];
    /// slerp_eval(Kernel::detect(), &s, &[0.5], &mut out).unwrap();
    /// let h = 0.5_f64.sqrt();
    /// assert!((out[0] - h).abs() < 3e-16 && (out[3] - h).abs() < 3e-16);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn slerp_eval(slerp: &Slerp<f64>, times: &[f64], out: &mut [f64]) -> Result<(), (usize, Error)> = slerp_impl;
}

#[inline(always)]
fn slerp_impl<S: Arith>(
    slerp: &Slerp<f64>,
    times: &[f64],
    out: &mut [f64],
) -> Result<(), (usize, Error)> {
    for (i, (t, o)) in times.iter().zip(out.chunks_exact_mut(4)).enumerate() {
        let (seg, alpha) = slerp.locate(*t).map_err(|e| (i, e))?;
        let q = slerp.eval_segment_with(
            seg,
            alpha,
            #[inline(always)]
            |q0, u, half, a| slerp_tail::<S>(q0, u, half, a),
        );
        o.copy_from_slice(&q.to_array());
    }
    Ok(())
}

/// `q0 ⊗ [sin(αφ)·u, cos(αφ)]` normalised, as `interp::slerp` after its logarithm, with
/// this strategy's products.
#[inline(always)]
fn slerp_tail<S: Arith>(q0: Quat, u: [P2; 3], half: P2, alpha: f64) -> Quat {
    let a = p_scale::<S>(half, alpha);
    let (s, c) = a.0.sin_cos();
    let sin_a = fast_two_sum(s, c * a.1);
    let cos_a = fast_two_sum(c, -(s * a.1));
    let b = [
        p_mul::<S>(sin_a, u[0]),
        p_mul::<S>(sin_a, u[1]),
        p_mul::<S>(sin_a, u[2]),
        cos_a,
    ];
    let [ax, ay, az, aw] = q0.to_array();
    let sc = p_scale::<S>;
    let neg = p_neg;
    let [bx, by, bz, bw] = b;
    let r = [
        p_add(
            p_add(sc(bx, aw), sc(bw, ax)),
            p_add(sc(bz, ay), neg(sc(by, az))),
        ),
        p_add(
            p_add(sc(by, aw), neg(sc(bz, ax))),
            p_add(sc(bw, ay), sc(bx, az)),
        ),
        p_add(
            p_add(sc(bz, aw), sc(by, ax)),
            p_add(neg(sc(bx, ay)), sc(bw, az)),
        ),
        p_add(
            p_add(sc(bw, aw), neg(sc(bx, ax))),
            neg(p_add(sc(by, ay), sc(bz, az))),
        ),
    ];
    let n2 = p_add(
        p_add(p_mul::<S>(r[0], r[0]), p_mul::<S>(r[1], r[1])),
        p_add(p_mul::<S>(r[2], r[2]), p_mul::<S>(r[3], r[3])),
    );
    let inv = p_recip::<S>(p_sqrt::<S>(n2));
    let mut q = [0.0; 4];
    for (q, c) in q.iter_mut().zip(r) {
        let p = p_mul::<S>(c, inv);
        *q = p.0 + p.1;
    }
    Quat::from_xyzw_unchecked(q[0], q[1], q[2], q[3])
}

#[cfg(all(test, feature = "std"))]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> f64 {
        let u = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / u
    }

    /// Inputs spread over signs, ratios and magnitudes, plus the hard points.
    fn inputs() -> Vec<(f64, f64)> {
        let mut v = vec![
            (0.0, 0.0),
            (-0.0, 0.0),
            (0.0, -0.0),
            (-0.0, -0.0),
            (1.0, 0.0),
            (-1.0, -0.0),
            (0.0, -1.0),
            (-0.0, -1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (2.0, 1.0),
            (1e-300, 1.0),
            (1.0, 1e-300),
            (1e-310, -3.0),
        ];
        let mut s = 0x9E37_79B9_7F4A_7C15_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for k in 0..400_000 {
            let (a, b) = (next() * 2.0 - 1.0, next() * 2.0 - 1.0);
            let scale = if k % 4 == 0 {
                10f64.powi((next() * 40.0) as i32 - 20)
            } else {
                1.0
            };
            v.push((a * scale, b));
            // near the reduction boundary n = d/2 and the diagonal
            v.push((b * (0.5 + (a - 0.5) * 1e-9), b));
            v.push((b * (1.0 + a * 1e-12), b));
        }
        v
    }

    #[test]
    fn atan2_is_within_an_ulp_of_libm_on_both_kernels() {
        let mut worst = [0.0_f64; 2];
        for (y, x) in inputs() {
            let r = y.atan2(x);
            let a = atan2_pair::<Plain>(y, x).0;
            assert_eq!(
                a.is_sign_negative(),
                r.is_sign_negative(),
                "sign of {y}, {x}"
            );
            worst[0] = worst[0].max(ulps(a, r));
            if fma_available() {
                let b = atan2_pair::<Fused>(y, x).0;
                worst[1] = worst[1].max(ulps(b, r));
            }
        }
        println!(
            "atan2 vs libm: max {:.3} ulp (portable), {:.3} ulp (fma)",
            worst[0], worst[1]
        );
        assert!(worst[0] <= 1.0 && worst[1] <= 1.0, "{worst:?}");
    }
}
