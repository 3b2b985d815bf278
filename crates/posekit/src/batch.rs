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
//! - Euler angles → quaternion ([`euler_to_quat`]) takes libm's sine and cosine of each
//!   half angle and composes the eight triple products of the expanded product as pairs,
//!   normalised by a first-order factor that is exact to ~2⁻¹⁰⁶;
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
    /// x86-64 with AVX-512 (F, VL, DQ) besides AVX2 and FMA: [`quat_to_euler`] on eight
    /// lanes (its 32 registers hold the three atan2 without spilling); every other
    /// function runs as [`Kernel::Avx2Fma`]. Re-checked by every function, as that one.
    Avx512,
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
        if Kernel::Avx512.is_available() {
            Kernel::Avx512
        } else if Kernel::Avx2Fma.is_available() {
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
            Kernel::Avx512 => avx512_available(),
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

#[cfg(all(feature = "std", target_arch = "x86_64"))]
fn avx512_available() -> bool {
    fma_available()
        && std::is_x86_feature_detected!("avx512f")
        && std::is_x86_feature_detected!("avx512vl")
        && std::is_x86_feature_detected!("avx512dq")
}

#[cfg(not(all(feature = "std", target_arch = "x86_64")))]
fn avx512_available() -> bool {
    false
}

/// Defines `pub fn $name(kernel, args) -> R` that runs `$imp::<Plain>` or, compiled with
/// AVX2 and FMA enabled, `$imp::<Fused>` (for [`Kernel::Avx2Fma`] and [`Kernel::Avx512`]);
/// the fused variant only where the CPU has them.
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
                if kernel != Kernel::Portable && fma_available() {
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
    let a = atan2_arg(y, x);
    let t = a.num / a.den;
    let rem = atan2_residual::<S>(a, t);
    // atan(t + δ) = atan t + δ/(1 + t²): δ = rem/den, so δ/(1 + t²) = rem/(den + num·t).
    let corr = rem / (a.den + a.num * t);
    atan2_sum::<S>(a, t, t * t, corr)
}

/// atan2(y, x) reduced to t = `num`/(`den` + `den_lo`) (|t| ≤ ½, or t ∈ [−⅓, 0] with π/4
/// added when `reduce`) and the quadrant: the first step of [`atan2_pair`] and
/// [`atan2_finish`], kept apart so that the reciprocals of several denominators can be
/// formed together.
#[derive(Clone, Copy)]
struct Atan2Arg {
    num: f64,
    den: f64,
    den_lo: f64,
    reduce: bool,
    swap: bool,
    neg_x: bool,
    neg_y: bool,
}

/// The reduction of atan2(y, x).
#[inline(always)]
fn atan2_arg(y: f64, x: f64) -> Atan2Arg {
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
    Atan2Arg {
        num,
        den,
        den_lo,
        reduce,
        swap,
        neg_x: x.is_sign_negative(),
        neg_y: y.is_sign_negative(),
    }
}

/// [`atan2_pair`] after [`atan2_arg`], with an approximate reciprocal `r` of `a.den`
/// (relative error up to ~2⁻⁴⁸) in place of its two divisions.
///
/// t = num·r is then off by δ ≈ rem/den (a few ulps of t), where rem = num − t·den is
/// formed as in [`atan2_pair`] (exact, or rounded once: it only feeds the correction), and
/// atan(t + δ) = atan t + δ/(1 + t²) + O(δ²): the correction uses rem·r and 1/(1 + s) by
/// its series to s⁴ (relative error ≤ s⁵ ≤ 2⁻¹⁰ on a term of a few ulps of t, s ≤ ¼).
#[inline(always)]
fn atan2_finish<S: Arith>(a: Atan2Arg, r: f64) -> P2 {
    let t = a.num * r;
    let rem = atan2_residual::<S>(a, t);
    let s = t * t;
    let mut inv1s = s - 1.0;
    inv1s = S::madd(inv1s, s, 1.0);
    inv1s = S::madd(inv1s, s, -1.0);
    inv1s = S::madd(inv1s, s, 1.0);
    let corr = (rem * r) * inv1s;
    atan2_sum::<S>(a, t, s, corr)
}

/// num − t·(den + den_lo): the residual of a rounded quotient t, to first order exact.
#[inline(always)]
fn atan2_residual<S: Arith>(a: Atan2Arg, t: f64) -> f64 {
    let (p, e) = S::two_prod(t, a.den);
    ((a.num - p) - e) - t * a.den_lo
}

/// atan2 from the reduced t (s = t²) and the first-order correction of its rounding: the
/// polynomial, π/4 back where reduced and the quadrant's constant, at pair precision.
#[inline(always)]
fn atan2_sum<S: Arith>(a: Atan2Arg, t: f64, s: f64, corr: f64) -> P2 {
    let mut poly = ATAN[12];
    for c in ATAN[..12].iter().rev() {
        poly = S::madd(poly, s, *c);
    }
    let tail = S::madd(t * s, poly, corr);
    let (r_hi, r_lo) = fast_two_sum(t, tail);
    // Reduced: r ∈ [−atan(1/3), 0] (t ≤ 0) around π/4.
    let (r_hi, r_lo) = if a.reduce {
        let (h, l) = fast_two_sum(FRAC_PI_4, r_hi);
        fast_two_sum(h, l + (FRAC_PI_4_LO + r_lo))
    } else {
        (r_hi, r_lo)
    };
    // Quadrants: atan2 = K + σ·r with (K, σ) = (0, +), (π/2, −) if |y| > |x|, and for
    // x < 0 (or −0) π minus that.
    let (k_hi, k_lo, sigma) = match (a.swap, a.neg_x) {
        (false, false) => (0.0, 0.0, 1.0),
        (true, false) => (FRAC_PI_2, FRAC_PI_2_LO, -1.0),
        (true, true) => (FRAC_PI_2, FRAC_PI_2_LO, 1.0),
        (false, true) => (PI, PI_LO, -1.0),
    };
    let (h, l) = two_sum(k_hi, sigma * r_hi);
    let (h, l) = fast_two_sum(h, l + (k_lo + sigma * r_lo));
    let sign = if a.neg_y { -1.0 } else { 1.0 };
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

#[inline(always)]
fn lanes<const L: usize>(f: impl FnMut(usize) -> f64) -> [f64; L] {
    core::array::from_fn(f)
}

/// Runs `block(inputs, outputs)` over blocks of `L` items of widths `IW`, `OW` (structure
/// of arrays: `inputs[component][lane]`, and the number of real lanes); the last partial
/// block is padded with copies of `pad`. Returns a mask per block of lanes that `block`
/// could not handle, which `fallback(item, input, output)` then redoes.
#[inline(always)]
fn run_blocks<const IW: usize, const OW: usize, const L: usize>(
    input: &[f64],
    out: &mut [f64],
    pad: [f64; IW],
    mut block: impl FnMut(&[[f64; L]; IW], &mut [[f64; L]; OW], usize) -> [bool; L],
    mut fallback: impl FnMut(usize, &[f64], &mut [f64]),
) {
    let n = (input.len() / IW).min(out.len() / OW);
    let full = n / L;
    for (b, (x, o)) in input
        .chunks_exact(IW * L)
        .zip(out.chunks_exact_mut(OW * L))
        .take(full)
        .enumerate()
    {
        run_block(b * L, x, o, L, pad, &mut block, &mut fallback);
    }
    let rest = n - full * L;
    if rest > 0 {
        let base = full * L;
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
fn run_block<const IW: usize, const OW: usize, const L: usize>(
    base: usize,
    x: &[f64],
    o: &mut [f64],
    count: usize,
    pad: [f64; IW],
    block: &mut impl FnMut(&[[f64; L]; IW], &mut [[f64; L]; OW], usize) -> [bool; L],
    fallback: &mut impl FnMut(usize, &[f64], &mut [f64]),
) {
    let mut inp = [[0.0; L]; IW];
    for l in 0..L {
        for c in 0..IW {
            inp[c][l] = if l < count { x[l * IW + c] } else { pad[c] };
        }
    }
    let mut res = [[0.0; L]; OW];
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
pub fn quat_to_euler(
    kernel: Kernel,
    seq: EulerSeq,
    unit: f64,
    quats: &[f64],
    out: &mut [f64],
) -> bool {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    {
        #[target_feature(enable = "avx2,fma,avx512f,avx512vl,avx512dq")]
        unsafe fn wide(seq: EulerSeq, unit: f64, quats: &[f64], out: &mut [f64]) -> bool {
            euler_impl::<Fused, 8>(seq, unit, quats, out)
        }
        #[target_feature(enable = "avx2,fma")]
        unsafe fn fused(seq: EulerSeq, unit: f64, quats: &[f64], out: &mut [f64]) -> bool {
            euler_impl::<Fused, LANES>(seq, unit, quats, out)
        }
        if kernel == Kernel::Avx512 && avx512_available() {
            // SAFETY: the CPU has AVX-512F/VL/DQ, AVX2 and FMA (checked just above).
            return unsafe { wide(seq, unit, quats, out) };
        }
        if kernel != Kernel::Portable && fma_available() {
            // SAFETY: the CPU has AVX2 and FMA (checked just above).
            return unsafe { fused(seq, unit, quats, out) };
        }
    }
    let _ = kernel;
    euler_impl::<Plain, LANES>(seq, unit, quats, out)
}

/// At or below this ratio min(‖(a, b)‖, ‖(c, d)‖) / max(…) an item may be at gimbal lock
/// (the scalar test is min ≤ ε/2·√(ab² + cd²) ≤ ε/√2·max); above it, it is not, and the
/// scalar test's square root is skipped.
const NEAR_LOCK: f64 = f64::EPSILON * 2.0;

#[inline(always)]
fn euler_impl<S: Arith, const L: usize>(
    seq: EulerSeq,
    unit: f64,
    quats: &[f64],
    out: &mut [f64],
) -> bool {
    // As Quat::to_euler: the extrinsic order, the proper-Euler form, the parity.
    let ([i, j, k], proper, even) = seq.computation_axes();
    let extrinsic = seq.is_extrinsic();
    let parity = if even { 1.0 } else { -1.0 };
    let locked_sign = if extrinsic { -1.0 } else { 1.0 };
    let mut any_lock = false;
    run_blocks::<4, 3, L>(
        quats,
        out,
        IDENTITY,
        #[inline(always)]
        |q, o, count| {
            let w = &q[3];
            let (a, b, c, d): ([f64; L], [f64; L], [f64; L], [f64; L]) = if proper {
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
            // The three denominators (recomputed with the rest of the reduction below:
            // kept as plain lanes here, so that both loops vectorise).
            let mut ab = [0.0; L];
            let mut cd = [0.0; L];
            let mut dm = [0.0; L];
            let mut ds = [0.0; L];
            let mut dd = [0.0; L];
            let mut shared = true;
            let mut near = false;
            for l in 0..L {
                // Rounded as the scalar conversion (no FMA): the gimbal test compares them.
                ab[l] = (a[l] * a[l] + b[l] * b[l]).sqrt();
                cd[l] = (c[l] * c[l] + d[l] * d[l]).sqrt();
                dm[l] = atan2_arg(cd[l], ab[l]).den;
                ds[l] = atan2_arg(b[l], a[l]).den;
                dd[l] = atan2_arg(d[l], c[l]).den;
                let lo = dm[l].min(ds[l]).min(dd[l]);
                let hi = dm[l].max(ds[l]).max(dd[l]);
                shared &= lo >= SHARED_MIN && hi <= SHARED_MAX;
                let (mn, mx) = (ab[l].min(cd[l]), ab[l].max(cd[l]));
                near |= !(mn > NEAR_LOCK * mx && (LOCK_TEST_MIN..=LOCK_TEST_MAX).contains(&mx));
            }
            // One division for the three denominators where their product stays normal
            // (every unit quaternion away from exact gimbal lock), else three.
            let mut rm = [0.0; L];
            let mut rs = [0.0; L];
            let mut rd = [0.0; L];
            if shared {
                for l in 0..L {
                    let p = ds[l] * dd[l];
                    let inv = 1.0 / (p * dm[l]);
                    let im = inv * dm[l];
                    rm[l] = inv * p;
                    rs[l] = im * dd[l];
                    rd[l] = im * ds[l];
                }
            } else {
                for l in 0..L {
                    rm[l] = 1.0 / dm[l];
                    rs[l] = 1.0 / ds[l];
                    rd[l] = 1.0 / dd[l];
                }
            }
            // The scalar gimbal test where it may hold; elsewhere it is known false.
            let mut locks = [false; L];
            let mut cd_tiny = [false; L];
            if near {
                for l in 0..L {
                    let tiny = f64::EPSILON * 0.5 * (ab[l] * ab[l] + cd[l] * cd[l]).sqrt();
                    cd_tiny[l] = cd[l] <= tiny;
                    locks[l] = cd_tiny[l] || ab[l] <= tiny;
                }
            }
            for l in 0..L {
                let m = atan2_finish::<S>(atan2_arg(cd[l], ab[l]), rm[l]);
                let hs = atan2_finish::<S>(atan2_arg(b[l], a[l]), rs[l]);
                let hd = atan2_finish::<S>(atan2_arg(d[l], c[l]), rd[l]);
                // The outer angles, each from the pair sum/difference rounded once.
                let (dh, dl) = two_sum(hs.0, -hd.0);
                let diff = dh + (dl + (hs.1 - hd.1));
                let (sh, sl) = two_sum(hs.0, hd.0);
                let sum = sh + (sl + (hs.1 + hd.1));
                // As the scalar conversion: at gimbal lock the first angle from the pair that
                // is left, the third 0; then the Tait–Bryan parity on the third.
                let lock = locks[l];
                let locked = if cd_tiny[l] {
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
            }
            any_lock |= locks[..count].iter().any(|&x| x);
            [false; L]
        },
        #[inline(always)]
        |_, _, _| {},
    );
    any_lock
}

/// The range of the three atan2 denominators in which one reciprocal of their product
/// serves all three (the product and its partial products stay normal and finite).
const SHARED_MIN: f64 = 1.0e-90;
const SHARED_MAX: f64 = 1.0e90;
/// The range of max(‖(a, b)‖, ‖(c, d)‖) in which the scalar gimbal test's squares neither
/// underflow nor overflow, so that [`NEAR_LOCK`] bounds it.
const LOCK_TEST_MIN: f64 = 1.0e-120;
const LOCK_TEST_MAX: f64 = 1.0e150;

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
    run_blocks::<4, 3, LANES>(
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
    run_blocks::<4, 1, LANES>(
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
    run_blocks::<9, 4, LANES>(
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
// Euler angles → quaternion
// =============================================================================================

dispatch! {
    /// [`Quat::from_euler`] of every triple of `angles` in `seq`, each angle times `unit`
    /// first (1 for radians, π/180 rounded for degrees, as `Quat::from_euler(seq,
    /// [a·unit, b·unit, c·unit])`), into `out` (4 per item, `[x, y, z, w]`, the sign the
    /// product of the three elementary quaternions gives, as the scalar conversion).
    ///
    /// The three half-angle sines and cosines are libm's; the eight triple products of the
    /// expanded product are carried as pairs (two error-free products each) and summed
    /// exactly in twos; the normalisation is the exact first-order factor
    /// 1 − (η₁ + η₂ + η₃)/2 with ηₙ = sₙ² + cₙ² − 1 formed without cancellation error
    /// (|q|² is the product of the three norms); each component is rounded once (≤ 2 ulp of
    /// the largest component, tests/accuracy.rs). Any angle (or angle·unit) that is NaN or
    /// infinite is handed to the scalar conversion, which reports it.
    ///
    /// # Errors
    /// The first failing item's index and [`Quat::from_euler`]'s error
    /// ([`Error::NonFinite`]); items before it are written, the rest of `out` is
    /// unspecified.
    ///
    /// ```
    /// use posekit::batch::{euler_to_quat, Kernel};
    /// use posekit::{EulerSeq, Quat};
    /// let seq = EulerSeq::new("xyz")?;
    /// let mut out = [0.0; 8];
    /// euler_to_quat(Kernel::detect(), seq, 1.0, &[0.1, 0.2, 0.3, 0.0, 0.0, 0.0], &mut out)
    ///     .unwrap();
    /// let q = Quat::from_euler(seq, [0.1, 0.2, 0.3])?;
    /// assert!(Quat::from_xyzw(out[0], out[1], out[2], out[3])?.approx_eq(q, 3e-16));
    /// assert_eq!(out[4..], [0.0, 0.0, 0.0, 1.0]);
    ///
    /// // degrees, and the error of a non-finite angle
    /// euler_to_quat(Kernel::detect(), seq, std::f64::consts::PI / 180.0,
    ///     &[0.0, 0.0, 180.0], &mut out[..4]).unwrap();
    /// assert!((out[2] - 1.0).abs() < 1e-16 && out[3].abs() < 1e-16);
    /// let e = euler_to_quat(Kernel::detect(), seq, 1.0, &[0.0, f64::NAN, 0.0], &mut out[..4]);
    /// assert_eq!(e.unwrap_err().0, 0);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn euler_to_quat(seq: EulerSeq, unit: f64, angles: &[f64], out: &mut [f64]) -> Result<(), (usize, Error)> = from_euler_impl;
}

/// How [`euler_to_quat`] assembles the product of the three elementary quaternions of
/// `seq`, taken in the intrinsic order (extrinsic `"abc"` with (α, β, γ) is intrinsic
/// `"cba"` with (γ, β, α)).
#[derive(Clone, Copy)]
struct EulerPlan {
    /// The input angle of the first, second, third factor.
    order: [usize; 3],
    /// Per output component `[x, y, z, w]`: the two triple products (index 4·b₁ + 2·b₂ +
    /// b₃, bit bₙ set for the sine of the n-th half angle, clear for its cosine) and their
    /// signs.
    terms: [(usize, f64, usize, f64); 4],
}

/// The expansion of e₁ ⊗ e₂ ⊗ e₃, eₙ = cₙ + sₙ·e_{aₙ}, with e_a e_a = −1 and e_a e_b = ε e_c:
/// every one of the eight products of one sine or cosine per factor lands in exactly one
/// component.
fn euler_plan(seq: EulerSeq) -> EulerPlan {
    let ax = seq.axes().map(usize::from);
    let (a, order) = if seq.is_extrinsic() {
        ([ax[2], ax[1], ax[0]], [2, 1, 0])
    } else {
        (ax, [0, 1, 2])
    };
    let eps = if (a[0] + 1) % 3 == a[1] { 1.0 } else { -1.0 };
    let mut terms = [(0, 1.0, 0, 1.0); 4];
    if a[0] == a[2] {
        // Proper: k the axis not used; e_a e_b e_a = e_b.
        let k = 3 - a[0] - a[1];
        terms[3] = (0b000, 1.0, 0b101, -1.0);
        terms[a[0]] = (0b100, 1.0, 0b001, 1.0);
        terms[a[1]] = (0b010, 1.0, 0b111, 1.0);
        terms[k] = (0b110, eps, 0b011, -eps);
    } else {
        // Tait–Bryan: e_a e_b e_c = −ε.
        terms[3] = (0b000, 1.0, 0b111, -eps);
        terms[a[0]] = (0b100, 1.0, 0b011, eps);
        terms[a[1]] = (0b010, 1.0, 0b101, -eps);
        terms[a[2]] = (0b001, 1.0, 0b110, eps);
    }
    EulerPlan { order, terms }
}

#[inline(always)]
fn from_euler_impl<S: Arith>(
    seq: EulerSeq,
    unit: f64,
    angles: &[f64],
    out: &mut [f64],
) -> Result<(), (usize, Error)> {
    let plan = euler_plan(seq);
    let mut error: Option<(usize, Error)> = None;
    run_blocks::<3, 4, LANES>(
        angles,
        out,
        [0.0; 3],
        #[inline(always)]
        |x, o, _| {
            let mut slow = [false; LANES];
            // [factor][cos, sin][lane] of the half angles (libm, one lane at a time).
            let mut cs = [[[0.0; LANES]; 2]; 3];
            for l in 0..LANES {
                for f in 0..3 {
                    let a = x[plan.order[f]][l] * unit;
                    let finite = a.is_finite();
                    slow[l] |= !finite;
                    let (s, c) = (if finite { a } else { 0.0 } * 0.5).sin_cos();
                    cs[f][0][l] = c;
                    cs[f][1][l] = s;
                }
            }
            // φ = −(η₁ + η₂ + η₃)/2: with |c| ≥ |s| (swapped otherwise), c² = p + e and
            // s² = ps + es exactly, p − 1 = d + de exactly, and d + ps is exact (Sterbenz:
            // both near ½, opposite signs), so each η is exact to ~2⁻¹⁰⁶;
            // 1/√(1 + η) = 1 − η/2 + O(η²) with |η| ≲ 2⁻⁵¹.
            let mut phi = [0.0; LANES];
            for f in &cs {
                for l in 0..LANES {
                    let (c, s) = (f[0][l], f[1][l]);
                    let swap = s.abs() > c.abs();
                    let (big, small) = if swap { (s, c) } else { (c, s) };
                    let (p, e) = S::two_prod(big, big);
                    let (ps, es) = S::two_prod(small, small);
                    let (d, de) = fast_two_sum(-1.0, p);
                    phi[l] -= 0.5 * ((d + ps) + ((de + e) + es));
                }
            }
            // The eight triple products as pairs: t₁₂ = u·v exactly, then t₁₂·w exactly plus
            // the low part times w.
            let mut hi = [[0.0; LANES]; 8];
            let mut lo = [[0.0; LANES]; 8];
            for b1 in 0..2 {
                for b2 in 0..2 {
                    for l in 0..LANES {
                        let (p, e) = S::two_prod(cs[0][b1][l], cs[1][b2][l]);
                        for (b3, w) in cs[2].iter().enumerate() {
                            let w = w[l];
                            let (pp, pe) = S::two_prod(p, w);
                            let t = 4 * b1 + 2 * b2 + b3;
                            hi[t][l] = pp;
                            lo[t][l] = S::madd(e, w, pe);
                        }
                    }
                }
            }
            // Each component: the two products summed exactly, scaled by 1 + φ, rounded once.
            for (c, &(ia, sa, ib, sb)) in plan.terms.iter().enumerate() {
                for l in 0..LANES {
                    let (h, e) = two_sum(sa * hi[ia][l], sb * hi[ib][l]);
                    let t = e + (sa * lo[ia][l] + sb * lo[ib][l]);
                    o[c][l] = h + S::madd(h, phi[l], t);
                }
            }
            slow
        },
        #[inline(always)]
        |i, x, o| {
            if error.is_some() {
                return;
            }
            match Quat::from_euler(seq, [x[0] * unit, x[1] * unit, x[2] * unit]) {
                Ok(q) => o.copy_from_slice(&q.to_array()),
                Err(e) => error = Some((i, e)),
            }
        },
    );
    error.map_or(Ok(()), Err)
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
    /// The reciprocal form of the Euler kernel: within an ulp of libm with reciprocals off
    /// by up to 8 ulp (the shared one is off by ≤ 5).
    #[test]
    fn atan2_from_an_inexact_reciprocal_is_within_an_ulp_of_libm() {
        let mut worst = 0.0_f64;
        for (k, (y, x)) in inputs().into_iter().enumerate() {
            let arg = atan2_arg(y, x);
            let r = (1.0 / arg.den) * (1.0 + ((k % 17) as f64 - 8.0) * f64::EPSILON);
            let want = y.atan2(x);
            let a = atan2_finish::<Plain>(arg, r).0;
            assert_eq!(a.is_sign_negative(), want.is_sign_negative(), "{y}, {x}");
            worst = worst.max(ulps(a, want));
            if fma_available() {
                worst = worst.max(ulps(atan2_finish::<Fused>(arg, r).0, want));
            }
        }
        println!("atan2 from an inexact reciprocal vs libm: max {worst:.3} ulp");
        assert!(worst <= 1.0, "{worst}");
    }

    /// Every sequence, unit and kernel against [`Quat::from_euler`] of the scaled angles
    /// (≤ 2 ulp of the largest component; the scalar is itself within ≤ 1.2 ulp of mpmath,
    /// tests/accuracy.rs), over magnitudes from 1e-300 to 1e300, in blocks and tails; and
    /// the first non-finite item's index and error.
    #[test]
    fn euler_to_quat_matches_the_scalar_conversion() {
        let mut s = 0x2545_F491_4F6C_DD1D_u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut angles = Vec::new();
        for k in 0..3000 {
            let scale = match k % 5 {
                0 => 10f64.powi((next() * 600.0) as i32 - 300),
                1 => 1e-8,
                _ => 4.0,
            };
            angles.push((next() * 2.0 - 1.0) * scale);
        }
        angles.extend([
            0.0,
            -0.0,
            PI,
            -PI,
            2.0 * PI,
            1e300,
            -1.7e308,
            5e-324,
            90.0,
            180.0,
        ]);
        angles.extend([720.0, -540.0]);
        let n = angles.len() / 3;
        let mut worst = 0.0_f64;
        for seq in EulerSeq::ALL {
            for unit in [1.0, PI / 180.0] {
                for kernel in [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512] {
                    if !kernel.is_available() {
                        continue;
                    }
                    // The whole batch, and a tail of 3 items (a partial block).
                    for len in [n, 3] {
                        let mut out = vec![0.0; 4 * len];
                        euler_to_quat(kernel, seq, unit, &angles[..3 * len], &mut out).unwrap();
                        for (a, o) in angles.chunks_exact(3).zip(out.chunks_exact(4)) {
                            let want =
                                Quat::from_euler(seq, [a[0] * unit, a[1] * unit, a[2] * unit])
                                    .unwrap()
                                    .to_array();
                            let m = want.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
                            for (o, w) in o.iter().zip(want) {
                                worst = worst.max(ulps(*o, w) * ulps_scale(w, m));
                            }
                        }
                    }
                    let mut bad = angles[..30].to_vec();
                    bad[13] = f64::INFINITY;
                    bad[22] = f64::NAN;
                    let mut out = vec![0.0; 40];
                    let (i, e) = euler_to_quat(kernel, seq, unit, &bad, &mut out).unwrap_err();
                    assert_eq!(
                        (i, e),
                        (
                            4,
                            Error::NonFinite {
                                what: "Euler angles"
                            }
                        )
                    );
                    assert_eq!(out[..16], {
                        let mut w = [0.0; 16];
                        euler_to_quat(kernel, seq, unit, &bad[..12], &mut w).unwrap();
                        w
                    });
                }
            }
        }
        // The overflow of a finite angle times the unit is the scalar's error too.
        let e = euler_to_quat(
            Kernel::detect(),
            EulerSeq::ALL[0],
            2.0,
            &[1.0, 1e308, 0.0],
            &mut [0.0; 4],
        );
        assert_eq!(e.unwrap_err().0, 0);
        println!("euler_to_quat vs the scalar conversion: max {worst:.3e} ulp of the largest");
        assert!(worst <= 2.0, "{worst}");
    }

    /// The factor turning an error in ulps of `w` into ulps of `m` (the largest component).
    fn ulps_scale(w: f64, m: f64) -> f64 {
        let u = |x: f64| f64::from_bits(x.abs().to_bits() + 1) - x.abs();
        u(w) / u(m)
    }

    /// The gimbal flag (skipped square root, shared or separate reciprocals) is the scalar
    /// one on every kernel, at and near lock and at extreme magnitudes.
    #[test]
    fn euler_gimbal_flag_matches_the_scalar_test() {
        let mut q = Vec::new();
        let h = 0.5_f64.sqrt();
        for e in [
            0.0_f64, 1e-300, 1e-200, 1e-100, 1e-17, 5e-17, 1e-16, 2e-16, 1e-15, 1e-8,
        ] {
            for (a, b) in [(e, 0.0), (0.0, e), (e, e), (e, -e)] {
                let (c, w) = ((1.0_f64 - a * a - b * b).max(0.0).sqrt(), 0.0);
                q.extend([a, b, c, w, a, b, h, h, h * (1.0 + a), h, h * (1.0 - b), h]);
                q.extend([0.0, 0.0, 0.0, 0.0, 5e-324, 0.0, 0.0, 0.0]);
            }
        }
        let n = q.len() / 4;
        for seq in EulerSeq::ALL {
            for kernel in [Kernel::Portable, Kernel::Avx2Fma, Kernel::Avx512] {
                if !kernel.is_available() {
                    continue;
                }
                for i in 0..n {
                    let x = &q[4 * i..4 * i + 4];
                    let want = quat_of(x).to_euler(seq).gimbal_lock;
                    // Alone, and in a block of unremarkable items (the block-wide branches).
                    let mut block = [0.1, 0.2, 0.3, 0.927_361_849_549_570_4_f64].repeat(7);
                    block.splice(12..16, x.iter().copied());
                    let mut out = vec![0.0; 3 * block.len() / 4];
                    assert_eq!(
                        quat_to_euler(kernel, seq, 1.0, &block, &mut out),
                        want,
                        "{seq} {kernel:?} {x:?}"
                    );
                    assert_eq!(quat_to_euler(kernel, seq, 1.0, x, &mut [0.0; 3]), want);
                }
            }
        }
    }
}
