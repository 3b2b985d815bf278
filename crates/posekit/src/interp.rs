//! Interpolation of rotations: slerp between two rotations, piecewise slerp through keys, and
//! the C² rotation spline.
//!
//! | item | what | semantics |
//! |---|---|---|
//! | [`slerp`], [`Quat::slerp`] | the geodesic from `q0` (t = 0) to `q1` (t = 1), shortest arc | \[Shoemake85\], in the robust form of ALGORITHMS.md A.8 |
//! | [`Slerp`] | piecewise slerp through timed keys | SciPy 1.17 `scipy.spatial.transform.Slerp` |
//! | [`RotationSpline`] | cubic in the rotation vector per interval, continuous angular rate and acceleration | SciPy 1.17 `scipy.spatial.transform.RotationSpline` \[Mayorov19\] |
//!
//! [`Slerp`] and [`RotationSpline`] hold their keys in a `Vec`, so they need the `std`
//! feature (the default); [`slerp`] allocates nothing and is always there.
//!
//! ## Frames
//!
//! Angular rates and accelerations are in the **body frame** of the interpolated rotation,
//! as in SciPy: for `R(t) = world_from_body(t)`, the rate ω satisfies `Ṙ = R [ω]×`, that is
//! `ω^ = R⁻¹ Ṙ`; the acceleration is `dω/dt` (\[Sola18\] eq. 143 is the Jacobian that maps the
//! rotation-vector derivative to ω).
//!
//! ## References
//! - \[Shoemake85\] K. Shoemake, "Animating rotation with quaternion curves", SIGGRAPH 1985.
//! - \[Mayorov19\] N. Mayorov, "Smooth attitude interpolation", 2019, the note behind SciPy's
//!   `RotationSpline` (<https://github.com/scipy/scipy/files/2932755/attitude_interpolation.pdf>);
//!   the algorithm as implemented in scipy/scipy `scipy/spatial/transform/_rotation_spline.py`.
//! - \[Sola18\] J. Solà, J. Deray, D. Atchuthan, "A micro Lie theory for state estimation in
//!   robotics", arXiv:1812.01537 v9: eq. 143 (right Jacobian J_r), eq. 144 (its inverse).
//! - \[Shewchuk97\] J. R. Shewchuk, "Adaptive precision floating-point arithmetic and fast
//!   robust geometric predicates", *Discrete Comput. Geom.* 18, 1997: exact sums (Grow-Expansion).
//! - \[Bullo95\] F. Bullo, R. M. Murray, "Proportional derivative (PD) control on the Euclidean
//!   group", ECC 1995: the derivative of the exponential map in rotation-vector form.

use crate::exact::{two_prod, two_sum, Pair};
use crate::so3::quat::canonical_sign_is_negative;
use crate::so3::quat_pair::QuatPair;
use crate::{Quat, Real};

#[cfg(feature = "std")]
use crate::{linalg::Mat3, Error, Vector3};

// =============================================================================================
// slerp
// =============================================================================================

/// Spherical linear interpolation (slerp, \[Shoemake85\]) from `q0` at `t = 0` to `q1` at
/// `t = 1` along the **shorter** arc: `q0 ⊗ exp(t · log(q0⁻¹ ⊗ q1))`.
///
/// The relative rotation `r = q0⁻¹ ⊗ q1` is taken with `w ≥ 0` (so it turns by at most π)
/// and its logarithm by the atan2 form (ALGORITHMS.md A.8): with the half angle
/// `φ = atan2(‖v‖, w) ∈ [0, π/2]` and the unit axis `u = v/‖v‖`, the result is
/// `q0 ⊗ [sin(tφ)·u, cos(tφ)]` — the exponential of the rotation vector `t·2φ·u`. Nothing
/// divides by sin φ, so there is no 0/0 as `q1 → q0` and no normalised-lerp fallback.
/// `r`, `φ` and the final product are carried at twice the working precision and rounded
/// once (the sign of `w` near π is decided by an exact sum), so for `t ∈ [0, 1]` the result
/// is within 2 ulp of the exact slerp of the normalised inputs — near 0, near π, at π and in
/// between (measured ≤ 1.6 ulp against mpmath, `tests/interp.rs`). Outside `[0, 1]` the
/// error grows like `|t|/2` ulp: atan2 gives φ to ½ ulp, and `t` multiplies that.
///
/// - `t = 0` returns `q0` and `t = 1` returns `q1` exactly (`q1` negated when the shorter
///   arc ends at `−q1`, so that the curve is continuous in `t`); `q1 = ±q0` gives `q0` for
///   every `t`.
/// - `t` outside `[0, 1]` extrapolates along the same geodesic (at constant angular rate).
/// - **Exactly π apart** (`w = 0` in `r`): both arcs are equally short. posekit takes the
///   one of the canonical rotation vector at π ([`Quat::to_rotvec`]): `r` is used with its
///   first non-zero vector component positive, so the curve turns about that axis in the
///   positive sense. SciPy's `Slerp` makes the same choice (its `as_rotvec` applies the same
///   rule at π). Consequence: at exactly π, `slerp(q1, q0, 1 − t)` is the *other* arc.
///
/// A non-finite `t` (or one so large that `t·φ` overflows) gives a non-finite quaternion:
/// NaN in, NaN out. [`Slerp::eval`] checks its time argument and returns an
/// [`Error`] instead.
///
/// ```
/// use posekit::{interp::slerp, Quat, Vector3};
/// let q0 = Quat::from_rotvec(Vector3::new(0.0, 0.0, 0.2))?;
/// let q1 = Quat::from_rotvec(Vector3::new(0.0, 0.0, 1.0))?;
/// // About one fixed axis, slerp interpolates the angle linearly.
/// let q = slerp(q0, q1, 0.25);
/// assert!((q.to_rotvec() - Vector3::new(0.0, 0.0, 0.4)).norm() < 1e-16);
/// // The shorter arc: -q1 is the same rotation and gives the same curve.
/// assert!(slerp(q0, -q1, 0.25).approx_eq(q, 1e-16));
/// assert_eq!(slerp(q0, q1, 0.0), q0);
/// assert_eq!(slerp(q0, q1, 1.0), q1);
/// # Ok::<(), posekit::Error>(())
/// ```
#[must_use]
pub fn slerp<T: Real>(q0: Quat<T>, q1: Quat<T>, t: T) -> Quat<T> {
    if t == T::ZERO {
        return q0;
    }
    slerp_on(q0, q1, &Segment::new(q0, q1), t, slerp_tail)
}

/// The logarithm of an interval's relative rotation `q0⁻¹ ⊗ q1` (shortest arc), which
/// slerp scales by t: computed once per interval by [`Slerp`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Segment<T> {
    /// The unit axis and the half angle φ ∈ [0, π/2], or `None` for q1 = ±q0.
    log: Option<([Pair<T>; 3], Pair<T>)>,
    /// Whether the shorter arc ends at −q1.
    flipped: bool,
}

impl<T: Real> Segment<T> {
    fn new(q0: Quat<T>, q1: Quat<T>) -> Self {
        let (rel, flipped) = relative_rotation(q0, q1);
        Self {
            log: rel.axis_half_angle(),
            flipped,
        }
    }
}

/// slerp from `q0` to `q1` at `t ≠ 0`, the relative rotation's logarithm given, with
/// `tail(q0, u, φ, t)` for the rest (`q0 ⊗ exp(t·log)`, rounded once).
#[inline(always)]
fn slerp_on<T: Real>(
    q0: Quat<T>,
    q1: Quat<T>,
    seg: &Segment<T>,
    t: T,
    tail: impl FnOnce(Quat<T>, [Pair<T>; 3], Pair<T>, T) -> Quat<T>,
) -> Quat<T> {
    if t == T::ONE {
        return if seg.flipped { -q1 } else { q1 };
    }
    let Some((u, half_angle)) = seg.log else {
        // q1 = ±q0: the relative rotation is the identity.
        return q0;
    };
    tail(q0, u, half_angle, t)
}

/// `q0 ⊗ exp(t·(φ, u))`: the second half of [`slerp`].
fn slerp_tail<T: Real>(q0: Quat<T>, u: [Pair<T>; 3], half_angle: Pair<T>, t: T) -> Quat<T> {
    // The angle tφ as a pair, and sin/cos of it corrected to first order for the low part.
    let a = half_angle.scale(t);
    let (s, c) = a.hi.sin_cos();
    let sin_a = Pair::new(s, c * a.lo);
    let cos_a = Pair::new(c, -(s * a.lo));
    // r_t = exp(t·log r) = [sin(tφ)·u, cos(tφ)]
    let rt = [sin_a.mul(u[0]), sin_a.mul(u[1]), sin_a.mul(u[2]), cos_a];
    let out = hamilton_left(q0.to_array(), rt);
    // |q0| = 1 only to rounding: normalise, so that the result is the slerp of q0/|q0|.
    QuatPair::normalized(out).round()
}

impl<T: Real> Quat<T> {
    /// Spherical linear interpolation from `self` (t = 0) to `other` (t = 1) along the
    /// shorter arc; the same as [`slerp(self, other, t)`](slerp), which documents the
    /// algorithm, the choice at exactly π and extrapolation.
    ///
    /// ```
    /// use posekit::{Quat, Vector3};
    /// let a = Quat::from_rotvec(Vector3::new(0.3_f64, 0.0, 0.0))?;
    /// let b = Quat::from_rotvec(Vector3::new(0.0, 0.4, 0.0))?;
    /// let mid = a.slerp(b, 0.5);
    /// // Half-way along the geodesic.
    /// assert!((a.angle_to(mid) - 0.5 * a.angle_to(b)).abs() < 1e-15);
    /// assert!((mid.angle_to(b) - 0.5 * a.angle_to(b)).abs() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn slerp(self, other: Self, t: T) -> Self {
        slerp(self, other, t)
    }
}

/// The relative rotation `r = q0⁻¹ ⊗ q1` at twice the working precision, with the sign of
/// the shorter arc (w ≥ 0, canonical at w = 0), and whether `q0⁻¹ ⊗ q1` had to be negated
/// for it. Its logarithm is [`QuatPair::axis_half_angle`] (`r = [sin φ · u, cos φ]`,
/// φ ∈ [0, π/2]) or [`QuatPair::to_rotvec`]; both are invariant to the norm of `r`, which
/// is 1 only to rounding.
fn relative_rotation<T: Real>(q0: Quat<T>, q1: Quat<T>) -> (QuatPair<T>, bool) {
    let [x, y, z, w] = q0.to_array();
    // r = q0* ⊗ q1, each component an exact-product sum (seed eq. 4.4, 4.5).
    let mut r = hamilton_left([-x, -y, -z, w], q1.to_array().map(Pair::from));
    // Near π the sign of w = q0·q1 picks the arc, and the pair sum above is exact only to
    // ~ε²: there, sum the four exact products exactly, so that w = 0 is recognised
    // exactly and a non-zero w has its true sign.
    if r[3].hi.abs() < T::EPSILON {
        r[3] = exact_dot4(q0.to_array(), q1.to_array());
    }
    // Shortest arc: w ≥ 0. At w = 0 exactly (relative rotation of π) both arcs are
    // equally short; take the canonical sign (first non-zero of x, y, z positive), the
    // sign of the canonical rotation vector at π.
    let flipped = canonical_sign_is_negative(r.map(|c| c.hi));
    if flipped {
        r = r.map(Pair::neg);
    }
    // Not normalised: the logarithm does not need it (atan2 and the axis are invariant to
    // the norm), and another rounding of r would only move the rotation vectors by noise.
    (QuatPair::from_pairs(r), flipped)
}

/// The Hamilton product `a ⊗ b` (seed eq. 4.4) of a working-precision `a` and a pair-precision
/// `b`, every term exact to the pair's precision.
#[inline]
fn hamilton_left<T: Real>(a: [T; 4], b: [Pair<T>; 4]) -> [Pair<T>; 4] {
    let [ax, ay, az, aw] = a;
    let [bx, by, bz, bw] = b;
    [
        bx.scale(aw)
            .add(bw.scale(ax))
            .add(bz.scale(ay))
            .sub(by.scale(az)),
        by.scale(aw)
            .sub(bz.scale(ax))
            .add(bw.scale(ay))
            .add(bx.scale(az)),
        bz.scale(aw)
            .add(by.scale(ax))
            .sub(bx.scale(ay))
            .add(bw.scale(az)),
        bw.scale(aw)
            .sub(bx.scale(ax))
            .sub(by.scale(ay))
            .sub(bz.scale(az)),
    ]
}

/// `a · b` for 4-vectors, from the exact sum of the eight halves of the exact products: a
/// nonoverlapping expansion grown term by term (\[Shewchuk97\], Grow-Expansion), then added up
/// from the smallest component. The result is 0 exactly when `a · b` is, and otherwise has
/// its sign and ~2⁻²ᵖ relative accuracy (barring underflow in the products).
fn exact_dot4<T: Real>(a: [T; 4], b: [T; 4]) -> Pair<T> {
    let mut e = [T::ZERO; 8];
    let mut len = 0;
    for k in 0..4 {
        let (p, err) = two_prod(a[k], b[k]);
        for term in [p, err] {
            let mut q = term;
            for c in e.iter_mut().take(len) {
                let (s, h) = two_sum(q, *c);
                *c = h;
                q = s;
            }
            e[len] = q;
            len += 1;
        }
    }
    // Increasing magnitude (with zeros): the smaller components together are below the
    // largest one, so the sum has the sign of the exact value.
    e.iter()
        .fold(Pair::from(T::ZERO), |acc, c| acc.add(Pair::from(*c)))
}

// =============================================================================================
// Key validation, shared by Slerp and RotationSpline
// =============================================================================================

/// Checks keys as SciPy does, in SciPy's order, plus finiteness: at least 2 rotations, as
/// many times as rotations, finite times and quaternions, strictly increasing times.
#[cfg(feature = "std")]
fn validate_keys<T: Real>(times: &[T], rotations: &[Quat<T>]) -> Result<(), Error> {
    if rotations.len() < 2 {
        // SciPy: "`rotations` must be a sequence of at least 2 rotations".
        return Err(Error::TooFewKeys {
            found: rotations.len(),
            needed: 2,
        });
    }
    if times.len() != rotations.len() {
        return Err(Error::WrongLength {
            expected: rotations.len(),
            found: times.len(),
        });
    }
    if !times.iter().all(|t| t.is_finite()) {
        return Err(Error::NonFinite { what: "key times" });
    }
    if !rotations
        .iter()
        .all(|q| q.to_array().iter().all(|c| c.is_finite()))
    {
        return Err(Error::NonFinite {
            what: "key rotations",
        });
    }
    // SciPy: "Times must be in strictly increasing order".
    if let Some(i) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::NotIncreasing { index: i + 1 });
    }
    Ok(())
}

// =============================================================================================
// Slerp: piecewise slerp through keys
// =============================================================================================

/// Piecewise slerp through timed key rotations, with the semantics of SciPy 1.17's
/// `scipy.spatial.transform.Slerp`: between `times[i]` and `times[i + 1]` the rotation turns
/// about a fixed axis at constant rate, along the shorter arc from `rotations[i]` to
/// `rotations[i + 1]` (SciPy takes the relative rotation's rotation vector, of angle ≤ π,
/// which is the same choice as [`slerp`], including the canonical axis at exactly π).
///
/// Evaluation at `t ∈ (times[i], times[i + 1]]` uses interval `i` with
/// `α = (t − times[i]) / (times[i + 1] − times[i])`, as SciPy; `t = times[0]` uses the
/// first interval. Each interval is [`slerp`] (≤ 2 ulp), and at a key time the result is the
/// key itself (up to sign). Times outside `[times[0], times[n]]` are an error, as in SciPy.
///
/// Requires the `std` feature (it holds its keys in a `Vec`).
///
/// ```
/// use posekit::{interp::Slerp, Quat, Vector3};
/// let keys = [
///     Quat::IDENTITY,
///     Quat::from_rotvec(Vector3::new(0.0, 0.0, 1.0))?,
///     Quat::from_rotvec(Vector3::new(1.0, 0.0, 0.0))?,
/// ];
/// let s = Slerp::new(&[0.0, 1.0, 3.0], &keys)?;
/// let q = s.eval(0.5)?;
/// assert!((q.to_rotvec() - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-16);
/// assert!(s.eval(3.0)?.approx_eq(keys[2], 1e-16));
/// // Outside the keys: an error, as in SciPy.
/// assert!(matches!(s.eval(3.5), Err(posekit::Error::OutOfRange { .. })));
/// # Ok::<(), posekit::Error>(())
/// ```
#[cfg(feature = "std")]
#[derive(Clone, Debug, PartialEq)]
pub struct Slerp<T = f64> {
    times: Vec<T>,
    rotations: Vec<Quat<T>>,
    /// The logarithm of each interval, computed once.
    segments: Vec<Segment<T>>,
    /// Interval lookup: `times[0]`, buckets per unit time, and for each of the equal
    /// buckets spanning the keys the first interval that can contain a time in it.
    buckets: (T, T, Vec<usize>),
}

#[cfg(feature = "std")]
impl<T: Real> Slerp<T> {
    /// The interpolator through `rotations[i]` at `times[i]`.
    ///
    /// # Errors
    /// In SciPy's order:
    /// - fewer than 2 rotations: [`Error::TooFewKeys`] with `needed: 2` (SciPy: "must be a
    ///   sequence of at least 2 rotations");
    /// - `times.len() != rotations.len()`: [`Error::WrongLength`] with `expected` the number of
    ///   rotations and `found` the number of times;
    /// - a NaN or infinite time or quaternion component: [`Error::NonFinite`] (SciPy accepts
    ///   them and returns NaN later);
    /// - times not strictly increasing: [`Error::NotIncreasing`] with the `index` of the first
    ///   time that is not greater than the one before it (SciPy: "Times must be in strictly
    ///   increasing order").
    ///
    /// ```
    /// use posekit::{interp::Slerp, Error, Quat};
    /// let q = [Quat::<f64>::IDENTITY; 2];
    /// assert!(Slerp::new(&[0.0, 1.0], &q).is_ok());
    /// assert_eq!(
    ///     Slerp::new(&[0.0], &q[..1]).unwrap_err(),
    ///     Error::TooFewKeys { found: 1, needed: 2 }
    /// );
    /// assert_eq!(
    ///     Slerp::new(&[0.0, 1.0, 2.0], &q).unwrap_err(),
    ///     Error::WrongLength { expected: 2, found: 3 }
    /// );
    /// assert_eq!(
    ///     Slerp::new(&[1.0, 1.0], &q).unwrap_err(),
    ///     Error::NotIncreasing { index: 1 }
    /// );
    /// ```
    pub fn new(times: &[T], rotations: &[Quat<T>]) -> Result<Self, Error> {
        validate_keys(times, rotations)?;
        let segments = rotations
            .windows(2)
            .map(|w| Segment::new(w[0], w[1]))
            .collect();
        Ok(Self {
            times: times.to_vec(),
            rotations: rotations.to_vec(),
            segments,
            buckets: buckets(times),
        })
    }

    /// The interpolated rotation at time `t ∈ [times[0], times[n]]`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a NaN or infinite `t`; [`Error::OutOfRange`] with
    /// `min: times[0]`, `max: times[n]` for `t` outside that range, where SciPy raises
    /// "Interpolation times must be within the range".
    ///
    /// ```
    /// use posekit::{interp::Slerp, Error, Quat, Vector3};
    /// let a = Quat::from_rotvec(Vector3::new(0.0, 0.3, 0.0))?;
    /// let b = Quat::from_rotvec(Vector3::new(0.0, 0.9, 0.0))?;
    /// let s = Slerp::new(&[10.0, 12.0], &[a, b])?;
    /// assert!((s.eval(11.0)?.to_rotvec() - Vector3::new(0.0, 0.6, 0.0)).norm() < 1e-15);
    /// assert!(matches!(s.eval(f64::NAN), Err(Error::NonFinite { .. })));
    /// assert_eq!(s.eval(9.0), Err(Error::OutOfRange { value: 9.0, min: 10.0, max: 12.0 }));
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn eval(&self, t: T) -> Result<Quat<T>, Error> {
        let (i, alpha) = self.locate(t)?;
        Ok(self.eval_at(i, alpha, slerp_tail))
    }

    /// The interval of `t` and the fraction of it, with [`Slerp::eval`]'s checks.
    #[inline]
    pub(crate) fn locate(&self, t: T) -> Result<(usize, T), Error> {
        if !t.is_finite() {
            return Err(Error::NonFinite {
                what: "interpolation time",
            });
        }
        let n = self.times.len() - 1;
        if t < self.times[0] || t > self.times[n] {
            // SciPy: "Interpolation times must be within the range [t₀, tₙ], both inclusive".
            return Err(Error::OutOfRange {
                value: t.to_f64(),
                min: self.times[0].to_f64(),
                max: self.times[n].to_f64(),
            });
        }
        Ok(self.locate_checked(t))
    }

    /// The interval of `t` (finite, in range) and the fraction α of it, as SciPy:
    /// `searchsorted(times, t, side="left") − 1`, with `t = times[0]` in interval 0.
    #[inline]
    fn locate_checked(&self, t: T) -> (usize, T) {
        let i = self.interval(t);
        let alpha = (t - self.times[i]) / (self.times[i + 1] - self.times[i]);
        (i, alpha)
    }

    /// `partition_point(|x| x < t).max(1) − 1`, searching only the keys of `t`'s bucket
    /// (and its neighbours) when that range provably brackets it.
    #[inline]
    fn interval(&self, t: T) -> usize {
        let times = &self.times;
        let (t0, per, starts) = &self.buckets;
        let nb = starts.len();
        let b = ((t - *t0) * *per).to_f64();
        // In range by the caller's check; the cast saturates (NaN → 0).
        let b = (b as usize).min(nb - 1);
        let lo = starts[b.saturating_sub(1)];
        let hi = if b + 2 < nb {
            starts[b + 2]
        } else {
            times.len() - 1
        };
        // times[lo − 1] < t ≤ times[hi]: the answer is in lo..=hi.
        let found = if (lo == 0 || times[lo - 1] < t) && times[hi] >= t {
            lo + times[lo..hi].partition_point(|&x| x < t)
        } else {
            times.partition_point(|&x| x < t)
        };
        found.max(1) - 1
    }

    /// slerp on interval `i` at fraction `alpha`, with `tail` after the logarithm (inlined
    /// always, so that a batch kernel's `tail` gets the kernel's target features).
    #[inline(always)]
    fn eval_at(
        &self,
        i: usize,
        alpha: T,
        tail: impl FnOnce(Quat<T>, [Pair<T>; 3], Pair<T>, T) -> Quat<T>,
    ) -> Quat<T> {
        let q0 = self.rotations[i];
        if alpha == T::ZERO {
            return q0;
        }
        slerp_on(q0, self.rotations[i + 1], &self.segments[i], alpha, tail)
    }

    /// The key times.
    ///
    /// ```
    /// use posekit::{interp::Slerp, Quat};
    /// let s = Slerp::new(&[0.0, 2.0], &[Quat::<f64>::IDENTITY; 2])?;
    /// assert_eq!(s.times(), &[0.0, 2.0]);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn times(&self) -> &[T] {
        &self.times
    }

    /// The key rotations, as given.
    ///
    /// ```
    /// use posekit::{interp::Slerp, Quat};
    /// let s = Slerp::new(&[0.0, 2.0], &[Quat::<f64>::IDENTITY; 2])?;
    /// assert_eq!(s.rotations(), &[Quat::IDENTITY; 2]);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn rotations(&self) -> &[Quat<T>] {
        &self.rotations
    }
}

/// The bucket table of [`Slerp::interval`]: twice as many equal buckets as intervals
/// between the first and last key, each with the first key at or after the bucket's start
/// (up to rounding, which the lookup's bracket check absorbs).
#[cfg(feature = "std")]
fn buckets<T: Real>(times: &[T]) -> (T, T, Vec<usize>) {
    let n = times.len() - 1;
    let (t0, span) = (times[0], times[n] - times[0]);
    let nb = 2 * n + 1;
    let per = T::from_f64(nb as f64) / span;
    // A span that overflows (or keys so dense that per does): one bucket, a full search.
    if !(per.is_finite() && span.is_finite()) || per == T::ZERO {
        return (t0, T::ZERO, vec![0]);
    }
    let mut starts = Vec::with_capacity(nb);
    let mut i = 0;
    for b in 0..nb {
        let start = t0 + T::from_f64(b as f64) / per;
        while i < n && times[i] < start {
            i += 1;
        }
        starts.push(i);
    }
    (t0, per, starts)
}

#[cfg(feature = "std")]
impl Slerp<f64> {
    /// [`Slerp::eval`] on interval `i` at `alpha`, with `tail(q0, u, φ, α)` (pairs as
    /// `(hi, lo)`) computing `q0 ⊗ exp(α·(φ, u))`.
    #[inline(always)]
    pub(crate) fn eval_segment_with(
        &self,
        i: usize,
        alpha: f64,
        tail: impl FnOnce(Quat<f64>, [(f64, f64); 3], (f64, f64), f64) -> Quat<f64>,
    ) -> Quat<f64> {
        self.eval_at(
            i,
            alpha,
            #[inline(always)]
            |q0, u, h, a| {
                let u = [(u[0].hi, u[0].lo), (u[1].hi, u[1].lo), (u[2].hi, u[2].lo)];
                tail(q0, u, (h.hi, h.lo), a)
            },
        )
    }
}

// =============================================================================================
// RotationSpline
// =============================================================================================

/// The rotation spline of SciPy 1.17's `scipy.spatial.transform.RotationSpline`
/// (\[Mayorov19\]): through key rotations `R_i` at times `t_i`, with continuous angular rate and
/// angular acceleration.
///
/// ## Definition (SciPy's)
///
/// On interval i, `R(t) = R_i · exp(ρ_i(t))` where the rotation vector `ρ_i` is a cubic in
/// `s = t − t_i` with `ρ_i(0) = 0` and `ρ_i(h_i) = log(R_i⁻¹ R_{i+1})` (angle ≤ π, so each
/// interval takes the shorter arc; h_i = t_{i+1} − t_i). Its end derivatives come from the
/// angular rates ω_i at the keys: `ρ̇_i(0) = ω_i` and `ρ̇_i(h_i) = J_r⁻¹(ρ_i(h_i)) ω_{i+1}`
/// (\[Sola18\] eq. 144; \[Bullo95\]). The interior rates are the solution of the C² conditions
/// — equal angular acceleration `J_r(ρ)ρ̈ + (d/dt J_r(ρ))ρ̇` on both sides of every interior
/// key — a block-tridiagonal system whose right-hand side depends on the rates. SciPy solves
/// it by fixed-point iteration: start from the mean rates `ρ_i(h_i)/h_i`, solve the linear
/// system with the nonlinear term of the previous iterate, stop when every component changed
/// by less than `1e-9·(1 + |ω|)` or after 10 iterations. posekit runs the same iteration with
/// the same start, test and limit (for `f32` the tolerance is raised to `4ε` where `1e-9`
/// is unreachable), so its spline is SciPy's, not the fully converged fixed point. When the
/// iteration stops at its limit, which is common for keys far apart (see
/// [`RotationSpline::converged`]), the acceleration jumps at the interior keys, in SciPy and
/// here alike.
///
/// **Boundary conditions.** SciPy does not use natural (zero-acceleration) ends: it fixes the
/// end rates to the mean rates of the end intervals, `ω_0 = ρ_0(h_0)/h_0` and
/// `ω_n = ρ_{n−1}(h_{n−1})/h_{n−1}`. posekit does the same. With two keys the spline is
/// slerp.
///
/// ## Evaluation
///
/// Like SciPy (a `PPoly`), evaluation at `t ∈ [t_i, t_{i+1})` uses interval i, and times
/// outside `[t_0, t_n]` **extrapolate** the first or last cubic (SciPy does not raise there,
/// unlike its `Slerp`). At every key time [`RotationSpline::eval`] returns the key itself
/// (SciPy returns the last key only to rounding, from the cubic's end value). Rates and
/// accelerations are in the body frame (`ω^ = R⁻¹Ṙ`, see the module docs), as SciPy's
/// `spline(t, 1)` and `spline(t, 2)`.
///
/// ## Accuracy
///
/// The relative key rotation vectors are computed at twice the working precision (as in
/// [`slerp`]), and the coefficient functions of J_r, J_r⁻¹ and the acceleration's quadratic
/// term without cancellation at any angle (series below a switch point, closed forms above).
/// SciPy forms the relative rotations in working precision, which costs ε/|ρ| of relative
/// accuracy on short steps, and uses closed forms down to θ = 1e-4, where they lose ~ε/θ².
/// Measured on `tests/fixtures/interp.jsonl`: where SciPy's iteration converges, posekit is
/// within 1e-15 of the fully converged mpmath spline (rotation, rate and acceleration,
/// relative to their scale); it agrees with SciPy to 4e-15 except on steps of ~1e-5 rad,
/// where SciPy is off by 4e-12.
///
/// Requires the `std` feature (it holds its keys and coefficients in `Vec`s).
///
/// ```
/// use posekit::{interp::RotationSpline, Quat, Vector3};
/// let keys = [
///     Quat::IDENTITY,
///     Quat::from_rotvec(Vector3::new(0.0, 0.0, 1.0))?,
///     Quat::from_rotvec(Vector3::new(0.5, 0.2, 1.5))?,
///     Quat::from_rotvec(Vector3::new(1.0, 1.0, 1.0))?,
/// ];
/// let times = [0.0, 1.0, 2.5, 3.0];
/// let spline = RotationSpline::new(&times, &keys)?;
/// assert_eq!(spline.eval(1.0)?, keys[1]); // through the keys
/// let w = spline.angular_rate(1.3)?; // body frame, rad/s
/// // The body rate is R⁻¹Ṙ: compare a central difference.
/// let h = 1e-6;
/// let d = (spline.eval(1.3 - h)?.inverse() * spline.eval(1.3 + h)?).to_rotvec() / (2.0 * h);
/// assert!((d - w).norm() < 1e-8);
/// // SciPy 1.17.1 gives, for the same input:
/// let scipy = Vector3::new(-0.09960184, -0.26842516, 0.75504238);
/// assert!((w - scipy).norm() < 1e-8);
/// # Ok::<(), posekit::Error>(())
/// ```
#[cfg(feature = "std")]
#[derive(Clone, Debug, PartialEq)]
pub struct RotationSpline<T = f64> {
    times: Vec<T>,
    rotations: Vec<Quat<T>>,
    /// Per interval: the cubic `ρ(s) = c[0]s³ + c[1]s² + c[2]s`.
    coefficients: Vec<[Vector3<T>; 3]>,
    /// Whether the angular-rate iteration met SciPy's tolerance.
    converged: bool,
}

#[cfg(feature = "std")]
impl<T: Real> RotationSpline<T> {
    /// SciPy's iteration limit for the angular rates.
    const MAX_ITER: usize = 10;

    /// The spline through `rotations[i]` at `times[i]` (see the type's docs for the
    /// definition).
    ///
    /// # Errors
    /// As [`Slerp::new`] (the same checks in SciPy's order); in addition
    /// [`Error::NonFinite`] if the coefficients overflow, which only happens for time steps
    /// so extreme (below ~1e-100 or spans above ~1e100) that `1/h³` or `h³` is not finite.
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat, Vector3};
    /// // About one fixed axis with keys on a straight line in angle, the spline is linear.
    /// let q = |a: f64| Quat::from_rotvec(Vector3::new(a, 0.0, 0.0)).unwrap();
    /// let s = RotationSpline::new(&[0.0, 1.0, 2.0, 3.0], &[q(0.0), q(0.5), q(1.0), q(1.5)])?;
    /// assert!((s.eval(2.25)?.to_rotvec().x - 1.125).abs() < 1e-12);
    /// assert_eq!(
    ///     RotationSpline::new(&[0.0, 0.0], &[q(0.0), q(1.0)]),
    ///     Err(posekit::Error::NotIncreasing { index: 1 })
    /// );
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn new(times: &[T], rotations: &[Quat<T>]) -> Result<Self, Error> {
        validate_keys(times, rotations)?;
        let n = rotations.len() - 1; // intervals
        let dt: Vec<T> = times.windows(2).map(|w| w[1] - w[0]).collect();
        // ρ_i = log(R_i⁻¹ R_{i+1}), θ ≤ π (shortest arc, canonical at π).
        let rotvecs: Vec<Vector3<T>> = rotations
            .windows(2)
            .map(|w| relative_rotation(w[0], w[1]).0.to_rotvec())
            .collect();
        // The mean rates, SciPy's start (and, at the ends, its boundary conditions).
        let mut rates: Vec<Vector3<T>> = rotvecs.iter().zip(&dt).map(|(r, h)| *r / *h).collect();
        if n == 1 {
            // Two keys: the cubic is the straight line ρ(s) = ρ₀ s/h₀ (slerp). SciPy's formulas
            // give the same with rounding residues in the s³ and s² coefficients; posekit
            // writes the exact zeros, so that ρ̈ = 0 exactly.
            let w = rates[0];
            if !w.is_finite() {
                return Err(Self::extreme_steps());
            }
            return Ok(Self {
                times: times.to_vec(),
                rotations: rotations.to_vec(),
                coefficients: vec![[Vector3::ZERO, Vector3::ZERO, w]],
                converged: true,
            });
        }
        let (start_rates, end_derivs, converged) =
            solve_for_angular_rates(&dt, &mut rates, &rotvecs, Self::MAX_ITER);
        let mut coefficients = Vec::with_capacity(n);
        for i in 0..n {
            let (h, rho, w, rd) = (dt[i], rotvecs[i], start_rates[i], end_derivs[i]);
            // The cubic Hermite with ρ(0) = 0, ρ̇(0) = ω_i, ρ(h) = ρ_i, ρ̇(h) = ρ̇_i.
            let c0 = (rho * -T::TWO + w * h + rd * h) / (h * h * h);
            let c1 = (rho * T::from_f64(3.0) - w * (T::TWO * h) - rd * h) / (h * h);
            if !(c0.is_finite() && c1.is_finite() && w.is_finite()) {
                return Err(Self::extreme_steps());
            }
            coefficients.push([c0, c1, w]);
        }
        Ok(Self {
            times: times.to_vec(),
            rotations: rotations.to_vec(),
            coefficients,
            converged,
        })
    }

    fn extreme_steps() -> Error {
        Error::NonFinite {
            what: "spline coefficients (the key time steps are too extreme)",
        }
    }

    /// True if SciPy's angular-rate iteration met its tolerance (every rate changed by less
    /// than `1e-9·(1 + |ω|)` in the last step), so that the angular acceleration is
    /// continuous at the interior keys to about that accuracy; always true for two keys.
    ///
    /// False when the iteration stopped at SciPy's limit of 10 steps. The spline is then
    /// still SciPy's (posekit returns what SciPy returns), but its acceleration jumps at the
    /// interior keys by about the last change. That happens when consecutive keys are far
    /// apart — relative angles approaching π, or very uneven time steps: for keys drawn
    /// uniformly from SO(3) it is the common case, and the iteration can even diverge (rates
    /// growing without bound). Denser keys fix it.
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat, Vector3};
    /// let q = |x: f64, y: f64| Quat::from_rotvec(Vector3::new(x, y, 0.0)).unwrap();
    /// let smooth = RotationSpline::new(&[0.0, 1.0, 2.0, 3.0], &[q(0.0, 0.0), q(0.1, 0.0), q(0.2, 0.1), q(0.2, 0.3)])?;
    /// assert!(smooth.converged());
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn converged(&self) -> bool {
        self.converged
    }

    /// The interval of `t` (SciPy's `PPoly`: `[t_i, t_{i+1})`, clamped to the first and last
    /// for extrapolation) and `s = t − t_i`.
    fn locate(&self, t: T) -> Result<(usize, T), Error> {
        if !t.is_finite() {
            return Err(Error::NonFinite {
                what: "interpolation time",
            });
        }
        let n = self.coefficients.len();
        let i = self
            .times
            .partition_point(|&x| x <= t)
            .clamp(1, n)
            .saturating_sub(1);
        Ok((i, t - self.times[i]))
    }

    /// ρ, ρ̇ and ρ̈ on interval i at s.
    fn rotvec_derivatives(&self, i: usize, s: T) -> [Vector3<T>; 3] {
        let [c0, c1, c2] = self.coefficients[i];
        let three = T::from_f64(3.0);
        let rho = ((c0 * s + c1) * s + c2) * s;
        let rho_dot = (c0 * (three * s) + c1 * T::TWO) * s + c2;
        let rho_ddot = c0 * (T::from_f64(6.0) * s) + c1 * T::TWO;
        [rho, rho_dot, rho_ddot]
    }

    /// The interpolated rotation at `t`: `R_i · exp(ρ_i(t − t_i))`; the key itself at a key
    /// time; extrapolated outside `[t_0, t_n]`.
    ///
    /// # Errors
    /// [`Error::NonFinite`] for a non-finite `t`, or when extrapolating so far that the
    /// rotation vector overflows.
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat, Vector3};
    /// let q = |a: f64| Quat::from_rotvec(Vector3::new(0.0, a, 0.0)).unwrap();
    /// let s = RotationSpline::new(&[0.0, 1.0, 2.0], &[q(0.0), q(0.4), q(1.2)])?;
    /// assert_eq!(s.eval(2.0)?, q(1.2));
    /// assert!(s.eval(2.5).is_ok()); // extrapolation, as in SciPy
    /// assert!(s.eval(f64::INFINITY).is_err());
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn eval(&self, t: T) -> Result<Quat<T>, Error> {
        let (i, s) = self.locate(t)?;
        if s == T::ZERO {
            return Ok(self.rotations[i]);
        }
        if t == self.times[self.times.len() - 1] {
            return Ok(self.rotations[i + 1]);
        }
        let [rho, _, _] = self.rotvec_derivatives(i, s);
        let step = Quat::from_rotvec(rho).map_err(|_| Error::NonFinite {
            what: "extrapolated spline value",
        })?;
        Ok(self.rotations[i] * step)
    }

    /// The angular rate at `t` in rad per unit of time, in the body frame (`ω^ = R⁻¹Ṙ`, as
    /// SciPy's `spline(t, 1)`): `J_r(ρ) ρ̇` (\[Sola18\] eq. 143).
    ///
    /// # Errors
    /// As [`RotationSpline::eval`].
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat, Vector3};
    /// // Constant rate about z: 0.5 rad/s.
    /// let q = |a: f64| Quat::from_rotvec(Vector3::new(0.0, 0.0, a)).unwrap();
    /// let s = RotationSpline::new(&[0.0, 1.0, 2.0], &[q(0.0), q(0.5), q(1.0)])?;
    /// assert!((s.angular_rate(1.5)? - Vector3::new(0.0, 0.0, 0.5)).norm() < 1e-15);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn angular_rate(&self, t: T) -> Result<Vector3<T>, Error> {
        let (i, s) = self.locate(t)?;
        let [rho, rho_dot, _] = self.rotvec_derivatives(i, s);
        finite(right_jacobian_times(rho, rho_dot))
    }

    /// The angular acceleration at `t` (the derivative of [`RotationSpline::angular_rate`],
    /// body frame, as SciPy's `spline(t, 2)`): `J_r(ρ) ρ̈ + (d/dt J_r(ρ)) ρ̇`.
    ///
    /// # Errors
    /// As [`RotationSpline::eval`].
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat, Vector3};
    /// let q = |a: f64| Quat::from_rotvec(Vector3::new(0.0, 0.0, a)).unwrap();
    /// let s = RotationSpline::new(&[0.0, 1.0, 2.0], &[q(0.0), q(0.1), q(1.0)])?;
    /// let h = 1e-6;
    /// let d = (s.angular_rate(0.7 + h)? - s.angular_rate(0.7 - h)?) / (2.0 * h);
    /// assert!((s.angular_acceleration(0.7)? - d).norm() < 1e-8);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    pub fn angular_acceleration(&self, t: T) -> Result<Vector3<T>, Error> {
        let (i, s) = self.locate(t)?;
        let [rho, rho_dot, rho_ddot] = self.rotvec_derivatives(i, s);
        finite(right_jacobian_times(rho, rho_ddot) + acceleration_quadratic_term(rho, rho_dot))
    }

    /// The key times.
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat};
    /// let s = RotationSpline::new(&[0.0, 2.0], &[Quat::<f64>::IDENTITY; 2])?;
    /// assert_eq!(s.times(), &[0.0, 2.0]);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn times(&self) -> &[T] {
        &self.times
    }

    /// The key rotations, as given.
    ///
    /// ```
    /// use posekit::{interp::RotationSpline, Quat};
    /// let s = RotationSpline::new(&[0.0, 2.0], &[Quat::<f64>::IDENTITY; 2])?;
    /// assert_eq!(s.rotations().len(), 2);
    /// # Ok::<(), posekit::Error>(())
    /// ```
    #[must_use]
    pub fn rotations(&self) -> &[Quat<T>] {
        &self.rotations
    }
}

#[cfg(feature = "std")]
fn finite<T: Real>(v: Vector3<T>) -> Result<Vector3<T>, Error> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(Error::NonFinite {
            what: "extrapolated spline value",
        })
    }
}

/// SciPy's `_solve_for_angular_rates`: the interior key rates from the C² conditions, by
/// fixed-point iteration on the nonlinear term ([Mayorov19]).
///
/// On entry `rates[j] = ρ_j/h_j` for the n intervals. The unknowns are the rates at the
/// interior keys 1…n−1, stored in `rates[0..n−1]` during the iteration; `rates[n−1]` holds
/// the fixed end rate ω_n. Returns the rate at the start of each interval
/// `[ω_0, ω_1, …, ω_{n−1}]` and the rotation-vector derivative at the end of each interval
/// `J_r⁻¹(ρ_j) ω_{j+1}`, and whether the iteration met its tolerance.
///
/// Row j (key j + 1) of the system, from equal angular acceleration at the end of interval j
/// and the start of interval j + 1 with the cubic Hermite second derivatives:
/// `2 J_r(ρ_j) ω_j / h_j + 4 (1/h_j + 1/h_{j+1}) ω_{j+1} + 2 J_r⁻¹(ρ_{j+1}) ω_{j+2} / h_{j+1}
///  = 6 ρ_j / h_j² + 6 ρ_{j+1} / h_{j+1}² − β(ρ_j, J_r⁻¹(ρ_j) ω_{j+1})`, β the quadratic term.
#[cfg(feature = "std")]
fn solve_for_angular_rates<T: Real>(
    dt: &[T],
    rates: &mut [Vector3<T>],
    rotvecs: &[Vector3<T>],
    max_iter: usize,
) -> (Vec<Vector3<T>>, Vec<Vector3<T>>, bool) {
    let n = rotvecs.len();
    let m = n - 1; // unknown block count
    let first = rates[0];
    let last = rates[n - 1];
    let a: Vec<Mat3<T>> = rotvecs.iter().map(|r| inverse_right_jacobian(*r)).collect();
    let a_inv: Vec<Mat3<T>> = rotvecs.iter().map(|r| right_jacobian(*r)).collect();
    let two = T::TWO;
    let four = T::from_f64(4.0);
    let six = T::from_f64(6.0);
    let diag: Vec<T> = (0..m)
        .map(|j| four * (T::ONE / dt[j] + T::ONE / dt[j + 1]))
        .collect();
    // lower[j] multiplies ω_j in row j (j ≥ 1), upper[j] multiplies ω_{j+2} (j ≤ m − 2).
    let lower: Vec<Mat3<T>> = (0..m).map(|j| mat_scale(&a_inv[j], two / dt[j])).collect();
    let upper: Vec<Mat3<T>> = (0..m)
        .map(|j| mat_scale(&a[j + 1], two / dt[j + 1]))
        .collect();
    let mut b0: Vec<Vector3<T>> = (0..m)
        .map(|j| {
            rotvecs[j] * (six / (dt[j] * dt[j])) + rotvecs[j + 1] * (six / (dt[j + 1] * dt[j + 1]))
        })
        .collect();
    b0[0] -= mat_vec(&a_inv[0], first) * (two / dt[0]);
    b0[m - 1] -= mat_vec(&a[n - 1], last) * (two / dt[n - 1]);

    let system = BlockTridiagonal::factor(&diag, &lower[1..], &upper[..m - 1]);
    let tol = T::from_f64(1e-9).max(T::from_f64(4.0) * T::EPSILON);
    let mut b = vec![Vector3::ZERO; m];
    let mut converged = false;
    for _ in 0..max_iter {
        for j in 0..m {
            let rho_dot = mat_vec(&a[j], rates[j]);
            b[j] = b0[j] - acceleration_quadratic_term(rotvecs[j], rho_dot);
        }
        let x = system.solve(&b);
        converged = true;
        for j in 0..m {
            let (new, old) = (x[j].to_array(), rates[j].to_array());
            for k in 0..3 {
                // A NaN compares false: it never counts as converged.
                converged &= (new[k] - old[k]).abs() < tol * (T::ONE + new[k].abs());
            }
            rates[j] = x[j];
        }
        if converged {
            break;
        }
    }
    let end_derivs: Vec<Vector3<T>> = (0..n).map(|j| mat_vec(&a[j], rates[j])).collect();
    let mut start_rates = Vec::with_capacity(n);
    start_rates.push(first);
    start_rates.extend_from_slice(&rates[..m]);
    (start_rates, end_derivs, converged)
}

/// A block-tridiagonal matrix with scalar diagonal blocks `d_j I`, factored by the block
/// Thomas algorithm (block LU without pivoting). The spline's system is strictly block
/// diagonally dominant — ‖J_r‖ ≤ 1 and ‖J_r⁻¹‖ ≤ π/2 for θ ≤ π, so
/// ‖L_j‖ + ‖U_j‖ ≤ 2/h_j + π/h_{j+1} < 4/h_j + 4/h_{j+1} = d_j — which makes the
/// elimination stable without pivoting.
#[cfg(feature = "std")]
struct BlockTridiagonal<T> {
    /// The sub-diagonal blocks L_j (row j multiplies x_{j−1}), j = 1…m−1, as `lower[j − 1]`.
    lower: Vec<Mat3<T>>,
    /// (D_j − L_j C_{j−1})⁻¹.
    pivot_inv: Vec<Mat3<T>>,
    /// C_j = (D_j − L_j C_{j−1})⁻¹ U_j.
    c: Vec<Mat3<T>>,
}

#[cfg(feature = "std")]
impl<T: Real> BlockTridiagonal<T> {
    fn factor(diag: &[T], lower: &[Mat3<T>], upper: &[Mat3<T>]) -> Self {
        let m = diag.len();
        let mut pivot_inv = Vec::with_capacity(m);
        let mut c: Vec<Mat3<T>> = Vec::with_capacity(m.saturating_sub(1));
        for j in 0..m {
            let mut p = scaled_identity(diag[j]);
            if j > 0 {
                let lc = crate::linalg::mat3_mul(&lower[j - 1], &c[j - 1]);
                p = mat_sub(&p, &lc);
            }
            let inv = mat3_inverse(&p);
            if j + 1 < m {
                c.push(crate::linalg::mat3_mul(&inv, &upper[j]));
            }
            pivot_inv.push(inv);
        }
        Self {
            lower: lower.to_vec(),
            pivot_inv,
            c,
        }
    }

    fn solve(&self, b: &[Vector3<T>]) -> Vec<Vector3<T>> {
        let m = b.len();
        let mut y: Vec<Vector3<T>> = Vec::with_capacity(m);
        for j in 0..m {
            let rhs = if j == 0 {
                b[0]
            } else {
                b[j] - mat_vec(&self.lower[j - 1], y[j - 1])
            };
            y.push(mat_vec(&self.pivot_inv[j], rhs));
        }
        for j in (0..m.saturating_sub(1)).rev() {
            y[j] = y[j] - mat_vec(&self.c[j], y[j + 1]);
        }
        y
    }
}

// ---------------------------------------------------------------------------------------------
// The rotation-vector kinematics: J_r, J_r⁻¹ and the acceleration's quadratic term
// ---------------------------------------------------------------------------------------------

/// Evaluates `Σ c_k x^k` by Horner's rule.
#[cfg(feature = "std")]
#[inline]
fn horner<T: Real>(coeffs: &[f64], x: T) -> T {
    coeffs
        .iter()
        .rev()
        .fold(T::ZERO, |acc, &c| acc * x + T::from_f64(c))
}

/// `(θ − sin θ)/θ³ = Σ (−1)^m θ^{2m}/(2m+3)!`: series for θ < 1 (ten terms reach ε), the
/// closed form above, where it cancels at most 6×.
#[cfg(feature = "std")]
fn theta_minus_sin_over_cube<T: Real>(theta: T) -> T {
    const SERIES: [f64; 10] = [
        0.16666666666666666,
        -0.008333333333333333,
        0.0001984126984126984,
        -2.7557319223985893e-06,
        2.505210838544172e-08,
        -1.6059043836821613e-10,
        7.647163731819816e-13,
        -2.8114572543455206e-15,
        8.22063524662433e-18,
        -1.9572941063391263e-20,
    ];
    if theta < T::ONE {
        horner(&SERIES, theta * theta)
    } else {
        (theta - theta.sin()) / (theta * theta * theta)
    }
}

/// `(1 − cos θ)/θ² = ½ (sin(θ/2)/(θ/2))²` (no cancellation anywhere; ½ at 0).
#[cfg(feature = "std")]
fn one_minus_cos_over_square<T: Real>(theta: T) -> T {
    let x = theta * T::HALF;
    let sinc = if x == T::ZERO { T::ONE } else { x.sin() / x };
    T::HALF * sinc * sinc
}

/// `(1 − (θ/2) cot(θ/2))/θ² = Σ_{k≥1} |B_{2k}|/(2k)! θ^{2k−2}` (B the Bernoulli numbers): series
/// for θ < 1 (twelve terms reach ε; the terms fall by (θ/2π)²), the closed form above (for
/// θ ≤ π, its use here, it cancels at most 12×).
#[cfg(feature = "std")]
fn one_minus_half_cot_over_square<T: Real>(theta: T) -> T {
    const SERIES: [f64; 12] = [
        0.08333333333333333,
        0.001388888888888889,
        3.306878306878307e-05,
        8.267195767195768e-07,
        2.08767569878681e-08,
        5.284190138687493e-10,
        1.3382536530684679e-11,
        3.3896802963225827e-13,
        8.586062056277845e-15,
        2.174868698558062e-16,
        5.5090028283602295e-18,
        1.3954464685812522e-19,
    ];
    if theta < T::ONE {
        horner(&SERIES, theta * theta)
    } else {
        let x = theta * T::HALF;
        let (s, c) = x.sin_cos();
        (T::ONE - x * c / s) / (theta * theta)
    }
}

/// `(2(1 − cos θ) − θ sin θ)/θ⁴ = Σ (−1)^m (2m+2)/(2m+4)! θ^{2m}`: series for θ < 1, the
/// closed form (with `1 − cos θ = 2 sin²(θ/2)`) above, where it cancels at most 12×.
#[cfg(feature = "std")]
fn accel_k1<T: Real>(theta: T) -> T {
    const SERIES: [f64; 10] = [
        0.08333333333333333,
        -0.005555555555555556,
        0.00014880952380952382,
        -2.204585537918871e-06,
        2.08767569878681e-08,
        -1.376489471727567e-10,
        6.691268265342339e-13,
        -2.499073114973796e-15,
        7.398571721961897e-18,
        -1.7793582784901146e-20,
    ];
    if theta < T::ONE {
        horner(&SERIES, theta * theta)
    } else {
        let sh = (theta * T::HALF).sin();
        let t2 = theta * theta;
        (T::from_f64(4.0) * sh * sh - theta * theta.sin()) / (t2 * t2)
    }
}

/// `(3 sin θ − θ cos θ − 2θ)/θ⁵ = Σ (−1)^{m+1} (2m+2)/(2m+5)! θ^{2m}`: series for θ < 2
/// (thirteen terms reach ε), the closed form above, where it cancels at most 10×.
#[cfg(feature = "std")]
fn accel_k2<T: Real>(theta: T) -> T {
    const SERIES: [f64; 13] = [
        -0.016666666666666666,
        0.0007936507936507937,
        -1.6534391534391536e-05,
        2.0041686708353376e-07,
        -1.6059043836821615e-09,
        9.17659647818378e-12,
        -3.936040156083729e-14,
        1.3153016394598927e-16,
        -3.523129391410427e-19,
        7.736340341261368e-22,
        -1.4183290625645841e-24,
        2.204085567310931e-27,
        -2.9405903504764064e-30,
    ];
    if theta < T::TWO {
        horner(&SERIES, theta * theta)
    } else {
        let (s, c) = theta.sin_cos();
        let t2 = theta * theta;
        (T::from_f64(3.0) * s - theta * c - T::TWO * theta) / (t2 * t2 * theta)
    }
}

/// `k I`.
#[cfg(feature = "std")]
fn scaled_identity<T: Real>(k: T) -> Mat3<T> {
    let z = T::ZERO;
    [[k, z, z], [z, k, z], [z, z, k]]
}

/// `[ρ]×`, the skew-symmetric matrix with `[ρ]× p = ρ × p`.
#[cfg(feature = "std")]
fn skew<T: Real>(r: Vector3<T>) -> Mat3<T> {
    let z = T::ZERO;
    [[z, -r.z, r.y], [r.z, z, -r.x], [-r.y, r.x, z]]
}

/// `I + a [ρ]× + b [ρ]×²`.
#[cfg(feature = "std")]
fn identity_plus_skew<T: Real>(r: Vector3<T>, a: T, b: T) -> Mat3<T> {
    let s = skew(r);
    let s2 = crate::linalg::mat3_mul(&s, &s);
    let mut out = [[T::ZERO; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let id = if i == j { T::ONE } else { T::ZERO };
            out[i][j] = id + a * s[i][j] + b * s2[i][j];
        }
    }
    out
}

/// The right Jacobian `J_r(ρ) = I − (1 − cos θ)/θ² [ρ]× + (θ − sin θ)/θ³ [ρ]×²`
/// (\[Sola18\] eq. 143): the body angular rate of `exp(ρ(t))` is `J_r(ρ) ρ̇`.
#[cfg(feature = "std")]
fn right_jacobian<T: Real>(r: Vector3<T>) -> Mat3<T> {
    let theta = r.norm();
    identity_plus_skew(
        r,
        -one_minus_cos_over_square(theta),
        theta_minus_sin_over_cube(theta),
    )
}

/// `J_r(ρ) p` without forming the matrix.
#[cfg(feature = "std")]
fn right_jacobian_times<T: Real>(r: Vector3<T>, p: Vector3<T>) -> Vector3<T> {
    let theta = r.norm();
    let cp = r.cross(p);
    p - cp * one_minus_cos_over_square(theta) + r.cross(cp) * theta_minus_sin_over_cube(theta)
}

/// `J_r⁻¹(ρ) = I + ½[ρ]× + (1 − (θ/2)cot(θ/2))/θ² [ρ]×²` (\[Sola18\] eq. 144), for θ ≤ π.
#[cfg(feature = "std")]
fn inverse_right_jacobian<T: Real>(r: Vector3<T>) -> Mat3<T> {
    identity_plus_skew(r, T::HALF, one_minus_half_cot_over_square(r.norm()))
}

/// The quadratic term of the angular acceleration, `(d/dt J_r(ρ)) ρ̇`:
/// `(ρ·ρ̇)(k₁ ρ×ρ̇ + k₂ ρ×(ρ×ρ̇)) + k₃ ρ̇×(ρ×ρ̇)` with k₁ = (2(1 − cos θ) − θ sin θ)/θ⁴,
/// k₂ = (3 sin θ − θ cos θ − 2θ)/θ⁵, k₃ = (θ − sin θ)/θ³ (SciPy's
/// `_angular_acceleration_nonlinear_term`; its small-θ series has 1/12604 for 1/1260 in k₂,
/// which is invisible at its 1e-4 switch point).
#[cfg(feature = "std")]
fn acceleration_quadratic_term<T: Real>(r: Vector3<T>, r_dot: Vector3<T>) -> Vector3<T> {
    let theta = r.norm();
    let dp = r.dot(r_dot);
    let cp = r.cross(r_dot);
    let ccp = r.cross(cp);
    let dccp = r_dot.cross(cp);
    (cp * accel_k1(theta) + ccp * accel_k2(theta)) * dp + dccp * theta_minus_sin_over_cube(theta)
}

#[cfg(feature = "std")]
fn mat_vec<T: Real>(m: &Mat3<T>, v: Vector3<T>) -> Vector3<T> {
    Vector3::new(
        m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
        m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
        m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z,
    )
}

#[cfg(feature = "std")]
fn mat_scale<T: Real>(m: &Mat3<T>, k: T) -> Mat3<T> {
    m.map(|row| row.map(|v| v * k))
}

#[cfg(feature = "std")]
fn mat_sub<T: Real>(a: &Mat3<T>, b: &Mat3<T>) -> Mat3<T> {
    let mut out = *a;
    for i in 0..3 {
        for j in 0..3 {
            out[i][j] -= b[i][j];
        }
    }
    out
}

/// The inverse of a 3×3 matrix by Gauss–Jordan elimination with partial pivoting (the spline
/// system's pivot blocks are strictly diagonally dominant, so the pivots are never small).
#[cfg(feature = "std")]
#[allow(clippy::needless_range_loop)] // row/column indices are the algorithm
fn mat3_inverse<T: Real>(m: &Mat3<T>) -> Mat3<T> {
    let mut a = *m;
    let mut inv = scaled_identity(T::ONE);
    for col in 0..3 {
        let mut p = col;
        for r in col + 1..3 {
            if a[r][col].abs() > a[p][col].abs() {
                p = r;
            }
        }
        a.swap(col, p);
        inv.swap(col, p);
        let d = a[col][col];
        for j in 0..3 {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for r in 0..3 {
            if r != col {
                let f = a[r][col];
                for j in 0..3 {
                    a[r][j] -= f * a[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    inv
}
