//! The error type of every fallible posekit constructor.

use core::fmt;

/// What was wrong with an input. Every constructor that can receive bad input returns
/// `Result<_, Error>`; nothing in posekit panics on user input or returns NaN silently.
///
/// ```
/// use posekit::{Error, Quat};
/// assert_eq!(Quat::from_xyzw(0.0, 0.0, 0.0, 0.0), Err(Error::ZeroNorm));
/// let e = Quat::from_xyzw(f64::NAN, 0.0, 0.0, 1.0).unwrap_err();
/// assert_eq!(e.to_string(), "non-finite value (NaN or infinity) in the quaternion");
///
/// use posekit::stats::chordal_mean;
/// let q = [Quat::IDENTITY; 2];
/// let e = chordal_mean(&q, Some(&[1.0, -2.0])).unwrap_err();
/// assert_eq!(e, Error::NegativeWeight { index: 1 });
/// assert_eq!(e.to_string(), "weight 1 is negative: weights must be ≥ 0");
/// assert_eq!(
///     chordal_mean::<f64>(&[], None).unwrap_err().to_string(),
///     "empty input: no rotations given"
/// );
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A NaN or an infinity in the input; `what` names the input.
    NonFinite {
        /// The input that held the value ("quaternion", "rotation matrix", …).
        what: &'static str,
    },
    /// A quaternion (or axis, or 6D column) of norm zero: it has no direction.
    ZeroNorm,
    /// A matrix whose columns are not orthonormal within the tolerance.
    NotOrthonormal {
        /// max |(MᵀM − I)ᵢⱼ| of the input.
        deviation: f64,
        /// The tolerance it was checked against.
        tolerance: f64,
    },
    /// A quaternion (or axis, or unit complex number) from a source that promises a unit
    /// norm, off by more than the tolerance: |‖q‖² − 1| (the quaternion's `q q* − 1`, as
    /// `MᵀM − I` is a matrix's). See the `interop` module for where it applies.
    NotUnit {
        /// What was not unit ("quaternion", "axis", …).
        what: &'static str,
        /// |‖q‖² − 1| of the input.
        deviation: f64,
        /// The tolerance it was checked against.
        tolerance: f64,
    },
    /// A matrix with determinant ≤ 0: a reflection (or singular), not a rotation.
    NotRightHanded {
        /// The determinant of the input.
        determinant: f64,
    },
    /// A matrix whose nearest rotation is not unique (for example the zero matrix).
    NoUniqueNearestRotation,
    /// The two 6D columns are parallel, so Gram–Schmidt has no second direction.
    DegenerateSixD,
    /// An Euler sequence that is not one of SciPy's 24 strings.
    InvalidEulerSequence {
        /// Why it was refused.
        reason: EulerSequenceError,
    },
    /// A 4×4 matrix whose last row is not `[0, 0, 0, 1]`: not a rigid-body transform.
    NotHomogeneous,
    /// A rotation representation name that posekit does not know.
    UnknownRepresentation,
    /// The wrong number of values: for a representation, or two inputs (points and
    /// weights, times and rotations, …) that must have the same length and do not.
    WrongLength {
        /// The number of values required.
        expected: usize,
        /// The number of values given.
        found: usize,
    },
    /// No input at all where at least one item is needed (the mean of no rotations, the
    /// alignment of no vectors).
    Empty {
        /// What was missing ("rotations", "vectors", "points").
        what: &'static str,
    },
    /// A negative weight: weights must be ≥ 0 (zero leaves an item out).
    NegativeWeight {
        /// The position of the first negative weight.
        index: usize,
    },
    /// More than one infinite weight (SciPy: "Only one infinite weight is allowed"). An
    /// infinite weight pins its pair exactly; two of them would be two hard constraints
    /// that cannot both hold in general.
    MultipleInfiniteWeights {
        /// The position of the first +∞ weight.
        first: usize,
        /// The position of the second +∞ weight.
        second: usize,
    },
    /// Fewer keys than an interpolator needs (SciPy: "must be a sequence of at least 2
    /// rotations").
    TooFewKeys {
        /// The number of keys given.
        found: usize,
        /// The least number of keys accepted.
        needed: usize,
    },
    /// Key times that are not strictly increasing.
    NotIncreasing {
        /// The position of the first time that is not greater than the one before it
        /// (≥ 1).
        index: usize,
    },
    /// A value outside the closed range `[min, max]` where it is defined (an interpolation
    /// time outside the key times).
    OutOfRange {
        /// The value given (as `f64`, exact for `f32` too).
        value: f64,
        /// The lower end of the range.
        min: f64,
        /// The upper end of the range.
        max: f64,
    },
    /// An iterative method that did not meet its tolerance within its iteration limit.
    NotConverged {
        /// The number of iterations run (the limit).
        iterations: usize,
    },
    /// A point that is not in front of a camera: its depth (the OpenCV z, along the optical
    /// axis) is ≤ 0, so it has no pinhole projection.
    BehindCamera {
        /// The depth of the point in the camera frame (OpenCV convention).
        depth: f64,
    },
    /// A value outside the domain where a model is valid and invertible (a distortion model
    /// past the radius where its radial map stops increasing, a fisheye angle ≥ π/2, a pixel
    /// whose undistortion would leave that domain).
    OutsideDomain {
        /// What the value is ("normalized radius", "fisheye angle θ", …).
        what: &'static str,
        /// The value given (as `f64`).
        value: f64,
        /// The limit it must stay below.
        limit: f64,
    },
    /// A parameter that must be strictly positive and is not (a focal length, a depth).
    NotPositive {
        /// The parameter ("fx", "depth", …).
        what: &'static str,
        /// The value given (as `f64`).
        value: f64,
    },
    /// A geometric input without a unique answer (`look_at` with the eye at the target, or
    /// with `up` parallel to the viewing direction).
    Degenerate {
        /// What was degenerate.
        what: &'static str,
    },
}

/// Why an Euler sequence string was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EulerSequenceError {
    /// Not three characters long.
    Length,
    /// A character other than x, y, z (in either case).
    UnknownAxis,
    /// Upper and lower case mixed: intrinsic (upper) and extrinsic (lower) are exclusive.
    MixedCase,
    /// Two consecutive axes are the same, so one angle would be lost.
    RepeatedAxis,
}

impl fmt::Display for EulerSequenceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Length => "it must have exactly three axes",
            Self::UnknownAxis => "its axes must be x, y or z",
            Self::MixedCase => "it mixes upper case (intrinsic) and lower case (extrinsic) axes",
            Self::RepeatedAxis => "two consecutive axes are the same",
        })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NonFinite { what } => {
                write!(f, "non-finite value (NaN or infinity) in the {what}")
            }
            Self::ZeroNorm => f.write_str("zero-norm input: it defines no rotation"),
            Self::NotOrthonormal {
                deviation,
                tolerance,
            } => write!(
                f,
                "matrix is not orthonormal: max |MᵀM − I| = {deviation:e} exceeds the \
                 tolerance {tolerance:e}"
            ),
            Self::NotUnit {
                what,
                deviation,
                tolerance,
            } => write!(
                f,
                "{what} is not unit: |‖q‖² − 1| = {deviation:e} exceeds the tolerance \
                 {tolerance:e}"
            ),
            Self::NotRightHanded { determinant } => write!(
                f,
                "matrix has determinant {determinant} ≤ 0: a reflection, not a rotation"
            ),
            Self::NoUniqueNearestRotation => {
                f.write_str("matrix has no unique nearest rotation (it is degenerate)")
            }
            Self::DegenerateSixD => f.write_str("6D representation has parallel (or zero) columns"),
            Self::InvalidEulerSequence { reason } => write!(
                f,
                "invalid Euler sequence: {reason} (use one of SciPy's strings such as \
                 \"xyz\" for extrinsic or \"ZYX\" for intrinsic)"
            ),
            Self::NotHomogeneous => {
                f.write_str("4×4 matrix is not homogeneous: its last row must be [0, 0, 0, 1]")
            }
            Self::UnknownRepresentation => f.write_str(
                "unknown rotation representation (expected quat, quat:wxyz, matrix, rotvec, \
                 axis-angle, mrp, 6d or euler:SEQ)",
            ),
            Self::WrongLength { expected, found } => {
                write!(f, "expected {expected} values, found {found}")
            }
            Self::Empty { what } => write!(f, "empty input: no {what} given"),
            Self::NegativeWeight { index } => {
                write!(f, "weight {index} is negative: weights must be ≥ 0")
            }
            Self::MultipleInfiniteWeights { first, second } => write!(
                f,
                "weights {first} and {second} are both infinite: at most one weight may be \
                 infinite"
            ),
            Self::TooFewKeys { found, needed } => {
                write!(f, "too few keys: {found} given, at least {needed} needed")
            }
            Self::NotIncreasing { index } => write!(
                f,
                "times are not strictly increasing: time {index} is not greater than the \
                 one before it"
            ),
            Self::OutOfRange { value, min, max } => {
                write!(f, "value {value} is outside the range [{min}, {max}]")
            }
            Self::NotConverged { iterations } => {
                write!(
                    f,
                    "iteration limit {iterations} reached without convergence"
                )
            }
            Self::BehindCamera { depth } => write!(
                f,
                "point is not in front of the camera: depth {depth} (it must be > 0)"
            ),
            Self::OutsideDomain { what, value, limit } => write!(
                f,
                "{what} {value} is outside the valid domain of the model (it must be below \
                 {limit})"
            ),
            Self::NotPositive { what, value } => {
                write!(f, "{what} = {value}: it must be > 0")
            }
            Self::Degenerate { what } => write!(f, "degenerate input: {what}"),
        }
    }
}

impl core::error::Error for Error {}
