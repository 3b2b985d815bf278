//! [`PoseRelation`]: which scalar of an error pose (or of a pair of distances) is measured.

use crate::pose::PoseOps;
use std::fmt;
use std::str::FromStr;

/// The pose relations of evo (`evo.core.metrics.PoseRelation`).
///
/// For an error pose E = (R_E, t_E):
///
/// | relation | error | unit |
/// |---|---|---|
/// | `trans` | ‖t_E‖ (APE: ‖t_P − t_Q‖) | the files' length unit |
/// | `rot-part` | ‖R_E − I‖_F | none |
/// | `rot-deg`, `rot-rad` | the rotation angle of R_E | deg, rad |
/// | `full` | ‖E − I₄‖_F | none |
/// | `point-distance` | RPE: \|‖t_Qj − t_Qi‖ − ‖t_Pj − t_Pi‖\| (APE: as `trans`) | length |
/// | `point-distance-error-ratio` | RPE: that divided by ‖t_Qj − t_Qi‖, in % | % |
///
/// ```
/// use posekit_traj::PoseRelation;
/// let r: PoseRelation = "rot-deg".parse().unwrap();
/// assert_eq!(r, PoseRelation::RotDeg);
/// assert_eq!(r.to_string(), "rot-deg");
/// assert_eq!(r.evo_name(), "rotation angle in degrees");
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PoseRelation {
    /// The translation part (evo `trans_part`).
    Trans,
    /// ‖R − I‖_F (evo `rot_part`).
    RotPart,
    /// The rotation angle in degrees (evo `angle_deg`).
    RotDeg,
    /// The rotation angle in radians (evo `angle_rad`).
    RotRad,
    /// ‖E − I‖_F of the 4×4 matrix (evo `full`).
    Full,
    /// The difference of the two trajectories' distances between a pair's poses (evo
    /// `point_distance`; for APE the same as [`PoseRelation::Trans`]).
    PointDistance,
    /// [`PoseRelation::PointDistance`] relative to the reference's distance, in percent
    /// (evo `point_distance_error_ratio`; RPE only).
    PointDistanceErrorRatio,
}

impl PoseRelation {
    /// Every relation, in the order of the documentation.
    pub const ALL: [Self; 7] = [
        Self::Trans,
        Self::RotPart,
        Self::RotDeg,
        Self::RotRad,
        Self::Full,
        Self::PointDistance,
        Self::PointDistanceErrorRatio,
    ];

    /// posekit's name (`trans`, `rot-deg`, …).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Trans => "trans",
            Self::RotPart => "rot-part",
            Self::RotDeg => "rot-deg",
            Self::RotRad => "rot-rad",
            Self::Full => "full",
            Self::PointDistance => "point-distance",
            Self::PointDistanceErrorRatio => "point-distance-error-ratio",
        }
    }

    /// evo's name of the relation, for titles.
    #[must_use]
    pub const fn evo_name(self) -> &'static str {
        match self {
            Self::Trans => "translation part",
            Self::RotPart => "rotation part",
            Self::RotDeg => "rotation angle in degrees",
            Self::RotRad => "rotation angle in radians",
            Self::Full => "full transformation",
            Self::PointDistance => "point distance",
            Self::PointDistanceErrorRatio => "point distance error ratio",
        }
    }

    /// evo's name of the unit, for titles (`m`, `deg`, `rad`, `%`, `unit-less`).
    #[must_use]
    pub const fn evo_unit(self) -> &'static str {
        match self {
            Self::RotPart | Self::Full => "unit-less",
            _ => self.unit(),
        }
    }

    /// The unit: `m` (the files' length unit), `deg`, `rad`, `%` or `none`.
    #[must_use]
    pub const fn unit(self) -> &'static str {
        match self {
            Self::Trans | Self::PointDistance => "m",
            Self::RotDeg => "deg",
            Self::RotRad => "rad",
            Self::PointDistanceErrorRatio => "%",
            Self::RotPart | Self::Full => "none",
        }
    }

    /// True for the relations measured on positions only (no rotation is used).
    #[must_use]
    pub const fn uses_positions_only(self) -> bool {
        matches!(
            self,
            Self::Trans | Self::PointDistance | Self::PointDistanceErrorRatio
        )
    }

    /// The error of the error pose `e` (for the pose relations; the point-distance
    /// relations take their translation part).
    #[must_use]
    pub fn of<P: PoseOps>(self, e: &P) -> f64 {
        match self {
            Self::Trans | Self::PointDistance | Self::PointDistanceErrorRatio => {
                e.translation().norm()
            }
            Self::RotPart => e.rotation_part_norm(),
            Self::RotRad => e.rotation_angle(),
            Self::RotDeg => e.rotation_angle().to_degrees(),
            Self::Full => e.full_norm(),
        }
    }
}

impl fmt::Display for PoseRelation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for PoseRelation {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        // posekit's names, and evo's command line names.
        let found = Self::ALL.into_iter().find(|r| r.name() == s).or(match s {
            "trans_part" => Some(Self::Trans),
            "rot_part" => Some(Self::RotPart),
            "angle_deg" => Some(Self::RotDeg),
            "angle_rad" => Some(Self::RotRad),
            "point_distance" => Some(Self::PointDistance),
            "point_distance_error_ratio" => Some(Self::PointDistanceErrorRatio),
            _ => None,
        });
        found.ok_or_else(|| {
            format!(
                "unknown pose relation '{s}' (expected one of {})",
                Self::ALL.map(Self::name).join(", ")
            )
        })
    }
}
