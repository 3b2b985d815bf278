//! Aligning an estimate to its reference before the errors are taken.
//!
//! | method | transform | fitted by | evo |
//! |---|---|---|---|
//! | `se3` | R, t | Umeyama (Kabsch) on the positions | `-a` |
//! | `sim3` | s, R, t | Umeyama with scale | `-a -s` |
//! | `scale` | s | the Umeyama scale alone | `-s` |
//! | `origin` | the first estimate pose moved onto the first reference pose | | `--align_origin` |
//! | `yaw` | R_z(ψ), t | 4-DoF: the rotation about the vertical axis z and the translation | — |
//! | `yaw-scale` | s, R_z(ψ), t | the same with scale | — |
//!
//! The transform is applied to the estimate as T·P: positions s·R·p + t, rotations R·Rᵢ.
//! The 4-DoF alignment is the standard of visual-inertial odometry, whose roll and pitch
//! are observable from gravity (Zhang & Scaramuzza, "A tutorial on quantitative trajectory
//! evaluation for visual(-inertial) odometry", IROS 2018, §III): it minimises
//! Σ‖yᵢ − (s R_z(ψ) xᵢ + t)‖² in closed form — over the centred points x′, y′,
//! ψ = atan2(Σ x′ₓy′ᵧ − x′ᵧy′ₓ, Σ x′ₓy′ₓ + x′ᵧy′ᵧ) (z is unchanged by R_z),
//! s = Σ y′·R x′ / Σ‖x′‖², t = ȳ − s R x̄.

use crate::pose::PoseOps;
use crate::stats::sum;
use crate::{Error, Result};
use posekit::align::align_points;
use posekit::{Pose3, Quat, Vector3};
use std::fmt;
use std::str::FromStr;

/// How the estimate is aligned (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum AlignMethod {
    /// No alignment (the default, as evo).
    #[default]
    None,
    /// Rigid Umeyama alignment.
    Se3,
    /// Umeyama alignment with scale.
    Sim3,
    /// The Umeyama scale only.
    Scale,
    /// The first poses made equal.
    Origin,
    /// 4-DoF: yaw about z and translation.
    Yaw,
    /// 4-DoF with scale.
    YawScale,
}

impl AlignMethod {
    /// The name on the command line and in results.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::Se3 => "se3",
            Self::Sim3 => "sim3",
            Self::Scale => "scale",
            Self::Origin => "origin",
            Self::Yaw => "yaw",
            Self::YawScale => "yaw-scale",
        }
    }

    /// The line evo adds to a title (and posekit's for the 4-DoF methods).
    #[must_use]
    pub const fn title(self) -> &'static str {
        match self {
            Self::None => "(not aligned)",
            Self::Se3 => "(with SE(3) Umeyama alignment)",
            Self::Sim3 => "(with Sim(3) Umeyama alignment)",
            Self::Scale => "(scale corrected)",
            Self::Origin => "(with origin alignment)",
            Self::Yaw => "(with 4-DoF yaw and translation alignment)",
            Self::YawScale => "(with 4-DoF yaw, translation and scale alignment)",
        }
    }

    /// True for the methods fitted on positions (those `n_to_align` applies to).
    #[must_use]
    pub const fn is_fitted(self) -> bool {
        !matches!(self, Self::None | Self::Origin)
    }
}

impl fmt::Display for AlignMethod {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for AlignMethod {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        [
            Self::None,
            Self::Se3,
            Self::Sim3,
            Self::Scale,
            Self::Origin,
            Self::Yaw,
            Self::YawScale,
        ]
        .into_iter()
        .find(|m| m.name() == s)
        .ok_or_else(|| {
            format!(
                "unknown alignment '{s}' (expected none, se3, sim3, scale, origin, yaw or \
                 yaw-scale)"
            )
        })
    }
}

/// The transform applied to the estimate: p ↦ scale·R·p + t, rotations R·Rᵢ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Alignment {
    /// R (for `origin` alignment of matrices used as written: the nearest rotation).
    pub rotation: Quat,
    /// t.
    pub translation: Vector3,
    /// The scale (1 for rigid alignments).
    pub scale: f64,
}

/// The 4-DoF fit `y ≈ s·R_z(ψ)·x + t` of the module documentation.
///
/// # Errors
/// [`Error::Invalid`] for fewer than two points, or points whose horizontal spread does
/// not determine the yaw (all on one vertical line).
///
/// ```
/// use posekit::{Quat, Vector3};
/// use posekit_traj::align::yaw_alignment;
/// let r = Quat::from_rotvec(Vector3::new(0.0, 0.0, 0.7))?;
/// let x = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.2), Vector3::new(0.0, 2.0, 0.0)];
/// let y = x.map(|p| r * p * 1.5 + Vector3::new(1.0, 2.0, 3.0));
/// let a = yaw_alignment(&x, &y, true)?;
/// assert!(a.rotation.angle_to(r) < 1e-15 && (a.scale - 1.5).abs() < 1e-15);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn yaw_alignment(x: &[Vector3], y: &[Vector3], with_scale: bool) -> Result<Alignment> {
    let n = x.len().min(y.len());
    if n < 2 {
        return Err(Error::Invalid(format!(
            "the 4-DoF alignment needs at least 2 matched positions, found {n}"
        )));
    }
    let centroid = |p: &[Vector3]| {
        Vector3::new(
            sum(p[..n].iter().map(|v| v.x)),
            sum(p[..n].iter().map(|v| v.y)),
            sum(p[..n].iter().map(|v| v.z)),
        ) / n as f64
    };
    let (cx, cy) = (centroid(x), centroid(y));
    let xc: Vec<Vector3> = x[..n].iter().map(|&p| p - cx).collect();
    let yc: Vec<Vector3> = y[..n].iter().map(|&p| p - cy).collect();
    let cross = sum(xc.iter().zip(&yc).map(|(a, b)| a.x * b.y - a.y * b.x));
    let dot = sum(xc.iter().zip(&yc).map(|(a, b)| a.x * b.x + a.y * b.y));
    let spread = sum(xc.iter().map(|a| a.x * a.x + a.y * a.y));
    if cross.hypot(dot) <= f64::EPSILON * spread.max(f64::MIN_POSITIVE) * n as f64 {
        return Err(Error::Invalid(format!(
            "the 4-DoF alignment of {n} matched positions failed: their horizontal (x-y) \
             spread does not determine the yaw"
        )));
    }
    let yaw = cross.atan2(dot);
    let rotation = Quat::from_rotvec(Vector3::new(0.0, 0.0, yaw))
        .map_err(|e| Error::Invalid(format!("the 4-DoF alignment: {e}")))?;
    let scale = if with_scale {
        let num = sum(xc.iter().zip(&yc).map(|(a, b)| (rotation * *a).dot(*b)));
        let den = sum(xc.iter().map(|a| a.norm_squared()));
        num / den
    } else {
        1.0
    };
    Ok(Alignment {
        rotation,
        translation: cy - rotation * cx * scale,
        scale,
    })
}

/// Aligns `est` onto `reference` as `method` says (fitted on the first `n` poses if
/// given), in place; returns the transform applied (`None` for [`AlignMethod::None`]).
///
/// # Errors
/// [`Error::Invalid`] when the positions do not determine the alignment.
pub fn align<P: PoseOps>(
    reference: &[P],
    est: &mut [P],
    method: AlignMethod,
    n: Option<usize>,
) -> Result<Option<Alignment>> {
    let count = n.map_or(est.len(), |n| n.min(est.len()));
    let x: Vec<Vector3> = est[..count].iter().map(PoseOps::translation).collect();
    let y: Vec<Vector3> = reference[..count]
        .iter()
        .map(PoseOps::translation)
        .collect();
    let (alignment, transform) = match method {
        AlignMethod::None => return Ok(None),
        AlignMethod::Origin => {
            let (Some(g), Some(e)) = (reference.first(), est.first()) else {
                return Err(Error::Invalid("no poses to align".to_owned()));
            };
            let t = g.compose(&e.inverse());
            let rotation = Quat::nearest_to_matrix(t.rotation_rows()).map_err(|e| {
                Error::Invalid(format!("the origin alignment is not a rotation: {e}"))
            })?;
            let a = Alignment {
                rotation,
                translation: t.translation(),
                scale: 1.0,
            };
            (a, t)
        }
        AlignMethod::Yaw | AlignMethod::YawScale => {
            let a = yaw_alignment(&x, &y, method == AlignMethod::YawScale)?;
            (
                a,
                P::from_pose3(Pose3::from_parts(a.rotation, a.translation)),
            )
        }
        AlignMethod::Se3 | AlignMethod::Sim3 | AlignMethod::Scale => {
            let fit = align_points(&x, &y, None, method != AlignMethod::Se3).map_err(|e| {
                Error::Invalid(format!(
                    "the Umeyama alignment of {count} matched positions failed: {e} (they \
                     must not all lie on one line)"
                ))
            })?;
            let a = if method == AlignMethod::Scale {
                Alignment {
                    rotation: Quat::IDENTITY,
                    translation: Vector3::ZERO,
                    scale: fit.scale,
                }
            } else {
                Alignment {
                    rotation: fit.rotation,
                    translation: fit.translation,
                    scale: fit.scale,
                }
            };
            (
                a,
                P::from_pose3(Pose3::from_parts(a.rotation, a.translation)),
            )
        }
    };
    for p in est.iter_mut() {
        // evo: scale the translations first, then transform.
        let scaled = if alignment.scale == 1.0 {
            *p
        } else {
            p.scaled(alignment.scale)
        };
        *p = if method == AlignMethod::Scale {
            scaled
        } else {
            transform.compose(&scaled)
        };
    }
    Ok(Some(alignment))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::ape_errors;
    use crate::{PoseRelation, Stats};

    fn pose(rv: [f64; 3], t: [f64; 3]) -> Pose3 {
        Pose3::from_parts(
            Quat::from_rotvec(Vector3::from(rv)).unwrap(),
            Vector3::from(t),
        )
    }

    fn square_path() -> Vec<Pose3> {
        (0..12)
            .map(|i| {
                let a = f64::from(i) * 0.5;
                pose([0.0, 0.1 * a, a], [a.cos() * 3.0, a.sin() * 2.0, 0.3 * a])
            })
            .collect()
    }

    fn max_error(gt: &[Pose3], est: &[Pose3], rel: PoseRelation) -> f64 {
        Stats::of(&ape_errors(gt, est, rel).unwrap()).unwrap().max
    }

    #[test]
    fn alignment_without_and_with_scale() {
        let gt = square_path();
        let t = pose([0.3, -0.2, 1.0], [5.0, -1.0, 2.0]);
        let moved: Vec<Pose3> = gt.iter().map(|p| t.compose(*p)).collect();
        // SE(3): the inverse transform is recovered, APE vanishes.
        let mut est = moved.clone();
        let a = align(&gt, &mut est, AlignMethod::Se3, None)
            .unwrap()
            .unwrap();
        assert_eq!(a.scale, 1.0);
        assert!(a.rotation.angle_to(t.rotation().inverse()) < 1e-12);
        for rel in [
            PoseRelation::Trans,
            PoseRelation::RotDeg,
            PoseRelation::Full,
        ] {
            assert!(max_error(&gt, &est, rel) < 1e-10, "{rel:?}");
        }
        // Sim(3): the estimate is also scaled by 0.5; only sim3 undoes it.
        let scaled: Vec<Pose3> = moved.iter().map(|p| p.scaled(0.5)).collect();
        let mut est = scaled.clone();
        let a = align(&gt, &mut est, AlignMethod::Sim3, None)
            .unwrap()
            .unwrap();
        assert!((a.scale - 2.0).abs() < 1e-12);
        assert!(max_error(&gt, &est, PoseRelation::Trans) < 1e-10);
        let mut est = scaled;
        align(&gt, &mut est, AlignMethod::Se3, None).unwrap();
        assert!(max_error(&gt, &est, PoseRelation::Trans) > 0.1);
        // Collinear positions: no unique rotation.
        let line: Vec<Pose3> = (0..5)
            .map(|i| pose([0.0; 3], [f64::from(i), 0.0, 0.0]))
            .collect();
        let mut est = line.clone();
        assert!(align(&line, &mut est, AlignMethod::Se3, None).is_err());
        // Origin: the first poses become equal.
        let mut est = moved;
        align(&gt, &mut est, AlignMethod::Origin, None).unwrap();
        assert!(max_error(&gt[..1], &est[..1], PoseRelation::Full) < 1e-12);
    }

    #[test]
    fn a_known_yaw_and_translation_align_to_zero_error() {
        let gt = square_path();
        // Moved by a yaw of 2.5 rad, a translation and (for yaw-scale) a scale of 0.4.
        let t = pose([0.0, 0.0, 2.5], [5.0, -1.0, 2.0]);
        for (method, s) in [(AlignMethod::Yaw, 1.0), (AlignMethod::YawScale, 0.4)] {
            let mut est: Vec<Pose3> = gt.iter().map(|p| t.compose(p.scaled(s))).collect();
            let a = align(&gt, &mut est, method, None).unwrap().unwrap();
            assert!((a.scale - 1.0 / s).abs() < 1e-13, "{method:?}: {}", a.scale);
            assert!(a.rotation.angle_to(t.rotation().inverse()) < 1e-14);
            for rel in [
                PoseRelation::Trans,
                PoseRelation::RotDeg,
                PoseRelation::Full,
            ] {
                assert!(max_error(&gt, &est, rel) < 1e-12, "{method:?} {rel:?}");
            }
        }
    }

    #[test]
    fn with_pitch_added_only_the_yaw_is_removed() {
        // Positions along the y axis (which a pitch about y leaves in place), orientations
        // anything: est = Rz(ψ)·Ry(β)·gt + t. The 4-DoF fit undoes ψ and t exactly, and
        // the pitch stays in every orientation: each rotation error is exactly β.
        let beta = 0.2;
        let gt: Vec<Pose3> = (0..10)
            .map(|i| {
                let k = f64::from(i);
                pose([0.1 * k, -0.3, 0.05 * k * k], [0.0, 1.5 * k - 4.0, 0.0])
            })
            .collect();
        let pitch = pose([0.0, beta, 0.0], [0.0; 3]);
        let t = pose([0.0, 0.0, -1.2], [3.0, 1.0, -2.0]);
        let mut est: Vec<Pose3> = gt.iter().map(|p| t.compose(pitch.compose(*p))).collect();
        let a = align(&gt, &mut est, AlignMethod::Yaw, None)
            .unwrap()
            .unwrap();
        let axis = a.rotation.vector().normalized().unwrap();
        assert!((axis.z.abs() - 1.0).abs() < 1e-15, "a pure yaw: {axis:?}");
        assert!(a.rotation.angle_to(t.rotation().inverse()) < 1e-14);
        assert!(max_error(&gt, &est, PoseRelation::Trans) < 1e-13);
        for e in ape_errors(&gt, &est, PoseRelation::RotRad).unwrap() {
            assert!((e - beta).abs() < 1e-14, "{e}");
        }
        // SE(3) alignment cannot even start on collinear positions.
        let mut est2: Vec<Pose3> = gt.iter().map(|p| t.compose(pitch.compose(*p))).collect();
        assert!(align(&gt, &mut est2, AlignMethod::Se3, None).is_err());
    }

    #[test]
    fn yaw_fit_minimises_the_cost() {
        // With a pitch on a general trajectory the yaw is a compromise: it must be the
        // minimiser of Σ‖y − (R_z(ψ) x + t(ψ))‖², found here by a fine scan.
        let gt = square_path();
        let pitch = pose([0.0, 0.3, 0.0], [0.0; 3]);
        let t = pose([0.0, 0.0, 0.8], [1.0, 2.0, 3.0]);
        let x: Vec<Vector3> = gt
            .iter()
            .map(|p| t.compose(pitch.compose(*p)).translation())
            .collect();
        let y: Vec<Vector3> = gt.iter().map(|p| p.translation()).collect();
        let cost = |psi: f64| {
            let r = Quat::from_rotvec(Vector3::new(0.0, 0.0, psi)).unwrap();
            let n = x.len() as f64;
            let cx = x.iter().fold(Vector3::ZERO, |a, &b| a + b) / n;
            let cy = y.iter().fold(Vector3::ZERO, |a, &b| a + b) / n;
            x.iter()
                .zip(&y)
                .map(|(&a, &b)| ((b - cy) - r * (a - cx)).norm_squared())
                .sum::<f64>()
        };
        let a = yaw_alignment(&x, &y, false).unwrap();
        let psi = 2.0 * a.rotation.z().atan2(a.rotation.w());
        let (mut best, mut best_cost) = (0.0, f64::INFINITY);
        for k in 0..200_000 {
            let p = -std::f64::consts::PI + f64::from(k) * 2.0 * std::f64::consts::PI / 200_000.0;
            let c = cost(p);
            if c < best_cost {
                (best, best_cost) = (p, c);
            }
        }
        assert!((psi - best).abs() < 5e-5, "{psi} vs scan {best}");
        assert!(cost(psi) <= best_cost * (1.0 + 1e-12));
    }
}
