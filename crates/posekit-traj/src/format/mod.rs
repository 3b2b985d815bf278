//! Pose files: TUM, KITTI, g2o vertices and delimited tables of a translation with any
//! rotation representation; read into a [`Trajectory`], written from one.
//!
//! | format | one pose per line |
//! |---|---|
//! | `tum` | `timestamp tx ty tz qx qy qz qw` |
//! | `kitti` | `r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz` (3×4 row-major) |
//! | `g2o` | `VERTEX_SE3:QUAT id tx ty tz qx qy qz qw` (or `VERTEX_SE2 id x y θ`); other lines are skipped |
//! | `pose:REPR` | `tx ty tz` then the values of REPR (e.g. `pose:euler:ZYX`) |
//! | `stamped-pose:REPR` | `timestamp tx ty tz` then the values of REPR |
//! | `euroc` | `timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, …` (EuRoC MAV CSV) |
//! | `bag` | a topic of a ROS bag, named `BAG:TOPIC` ([`bag`]) |
//!
//! Every rotation is kept twice: as posekit's unit quaternion (for the mathematics) and as
//! the values read with their representation, so that a conversion goes straight from the
//! values read to the values written through posekit's double-precision-pair hub
//! ([`Representation::convert`]), rounding once.

pub mod bag;
mod euroc;
mod g2o;
mod tables;
mod write;

pub use g2o::{column_message, trajectory_of_g2o};
pub use write::{write, WriteSettings, WriteSummary};

use crate::text::{self, Delimiter, ReadError, SliceLines};
use crate::{Error, Result, Trajectory};
use posekit::Representation;
use std::fmt;
use std::io::{self, BufRead};
use std::path::Path;
use std::str::FromStr;

/// A file format of poses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PoseFormat {
    /// `timestamp tx ty tz qx qy qz qw`, space-separated.
    Tum,
    /// 12 numbers, the 3×4 matrix `[R | t]` row-major, space-separated.
    Kitti,
    /// g2o vertex lines.
    G2o,
    /// `tx ty tz` and a rotation.
    Pose(Representation),
    /// `timestamp tx ty tz` and a rotation.
    StampedPose(Representation),
    /// EuRoC MAV CSV: nanosecond stamps, position, scalar-first quaternion, anything after.
    Euroc,
    /// A topic of a ROS bag ([`bag`]).
    Bag,
}

impl PoseFormat {
    /// True if a line carries a timestamp.
    ///
    /// ```
    /// use posekit_traj::PoseFormat;
    /// assert!(PoseFormat::Tum.has_timestamps() && !PoseFormat::Kitti.has_timestamps());
    /// ```
    #[must_use]
    pub const fn has_timestamps(self) -> bool {
        matches!(
            self,
            Self::Tum | Self::StampedPose(_) | Self::Euroc | Self::Bag
        )
    }

    /// The number of values on a data line (not for g2o).
    const fn value_count(self) -> usize {
        match self {
            Self::Tum => 8,
            Self::Kitti => 12,
            Self::G2o | Self::Bag => 0,
            Self::Euroc => euroc::EUROC_COLUMNS,
            Self::Pose(r) => 3 + r.value_count(),
            Self::StampedPose(r) => 4 + r.value_count(),
        }
    }

    /// The rotation representation of the values on a line.
    #[must_use]
    pub const fn rotation(self) -> Representation {
        match self {
            Self::Tum | Self::G2o | Self::Euroc | Self::Bag => Representation::Quat,
            Self::Kitti => Representation::Matrix,
            Self::Pose(r) | Self::StampedPose(r) => r,
        }
    }

    /// The names of the columns, for headers and messages.
    ///
    /// ```
    /// use posekit_traj::PoseFormat;
    /// let f: PoseFormat = "pose:euler:ZYX".parse().unwrap();
    /// assert_eq!(f.column_names(), ["tx", "ty", "tz", "Z", "Y", "X"]);
    /// ```
    #[must_use]
    pub fn column_names(self) -> Vec<String> {
        let own = |names: &[&str]| names.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        match self {
            Self::Tum | Self::Bag => own(&["timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"]),
            Self::Kitti => own(&[
                "r00", "r01", "r02", "tx", "r10", "r11", "r12", "ty", "r20", "r21", "r22", "tz",
            ]),
            Self::G2o => own(&[
                "VERTEX_SE3:QUAT",
                "id",
                "tx",
                "ty",
                "tz",
                "qx",
                "qy",
                "qz",
                "qw",
            ]),
            Self::Euroc => own(&[
                "#timestamp [ns]",
                "p_RS_R_x [m]",
                "p_RS_R_y [m]",
                "p_RS_R_z [m]",
                "q_RS_w []",
                "q_RS_x []",
                "q_RS_y []",
                "q_RS_z []",
            ]),
            Self::Pose(r) => {
                let mut names = own(&["tx", "ty", "tz"]);
                names.extend(rotation_column_names(r));
                names
            }
            Self::StampedPose(r) => {
                let mut names = own(&["timestamp", "tx", "ty", "tz"]);
                names.extend(rotation_column_names(r));
                names
            }
        }
    }
}

/// The header of a rotation representation's columns.
///
/// ```
/// use posekit_traj::format::rotation_column_names;
/// let zxz = "euler:zxz".parse().unwrap();
/// assert_eq!(rotation_column_names(zxz), ["z1", "x", "z2"]);
/// assert_eq!(rotation_column_names(posekit::Representation::Quat), ["qx", "qy", "qz", "qw"]);
/// ```
#[must_use]
pub fn rotation_column_names(repr: Representation) -> Vec<String> {
    let fixed: &[&str] = match repr {
        Representation::Quat => &["qx", "qy", "qz", "qw"],
        Representation::QuatWxyz => &["qw", "qx", "qy", "qz"],
        Representation::Matrix => &[
            "r00", "r01", "r02", "r10", "r11", "r12", "r20", "r21", "r22",
        ],
        Representation::RotVec => &["rx", "ry", "rz"],
        Representation::AxisAngle => &["ux", "uy", "uz", "angle"],
        Representation::Mrp => &["p1", "p2", "p3"],
        Representation::SixD => &["c0x", "c0y", "c0z", "c1x", "c1y", "c1z"],
        Representation::Euler(seq) => {
            // The axis letters as in the sequence (the case tells intrinsic from
            // extrinsic); proper sequences repeat an axis, so number its two columns.
            let letters: Vec<char> = seq.to_string().chars().collect();
            let repeated = letters.first() == letters.last();
            return letters
                .iter()
                .enumerate()
                .map(|(i, c)| match (repeated, i) {
                    (true, 0) => format!("{c}1"),
                    (true, 2) => format!("{c}2"),
                    _ => c.to_string(),
                })
                .collect();
        }
    };
    fixed.iter().map(|s| (*s).to_owned()).collect()
}

impl fmt::Display for PoseFormat {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Tum => f.write_str("tum"),
            Self::Kitti => f.write_str("kitti"),
            Self::G2o => f.write_str("g2o"),
            Self::Euroc => f.write_str("euroc"),
            Self::Bag => f.write_str("bag"),
            Self::Pose(r) => write!(f, "pose:{r}"),
            Self::StampedPose(r) => write!(f, "stamped-pose:{r}"),
        }
    }
}

impl FromStr for PoseFormat {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let repr = |r: &str| {
            r.parse::<Representation>()
                .map_err(|e| format!("'{r}' in '{s}': {e}"))
        };
        match s {
            "tum" => Ok(Self::Tum),
            "kitti" => Ok(Self::Kitti),
            "g2o" => Ok(Self::G2o),
            "euroc" => Ok(Self::Euroc),
            "bag" => Ok(Self::Bag),
            _ => {
                if let Some(r) = s.strip_prefix("pose:") {
                    Ok(Self::Pose(repr(r)?))
                } else if let Some(r) = s.strip_prefix("stamped-pose:") {
                    Ok(Self::StampedPose(repr(r)?))
                } else {
                    Err(format!(
                        "unknown pose format '{s}' (expected tum, kitti, euroc, g2o, pose:REPR \
                         or stamped-pose:REPR)"
                    ))
                }
            }
        }
    }
}

/// A pose format, or `auto` (see [`detect`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FormatChoice {
    /// Tell the format from the file name and its first data line.
    Auto,
    /// This format.
    Fixed(PoseFormat),
}

impl fmt::Display for FormatChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Auto => f.write_str("auto"),
            Self::Fixed(p) => p.fmt(f),
        }
    }
}

impl FromStr for FormatChoice {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s == "auto" {
            Ok(Self::Auto)
        } else {
            s.parse().map(Self::Fixed)
        }
    }
}

/// Options of the readers.
#[derive(Clone, Copy, Debug)]
pub struct ReadSettings {
    /// Angles in degrees (for `pose:` tables with angles).
    pub degrees: bool,
    /// Largest accepted max |MᵀM − I| of a rotation matrix.
    pub matrix_tolerance: f64,
    /// The delimiter of tables, or `None` to detect it from the first data line.
    pub delimiter: Option<Delimiter>,
    /// Skip the first data line of a `pose:` or `stamped-pose:` table (its column names).
    pub skip_header: bool,
}

impl Default for ReadSettings {
    fn default() -> Self {
        Self {
            degrees: false,
            matrix_tolerance: posekit::DEFAULT_ORTHONORMAL_TOLERANCE,
            delimiter: None,
            skip_header: false,
        }
    }
}

/// Reads a pose file (`-` is standard input), or a topic of a ROS bag named
/// `BAG:TOPIC` ([`bag::split_bag_argument`]).
///
/// # Errors
/// [`Error::Io`] if it cannot be read, [`Error::Parse`] (naming the file and line) if a
/// line is not what the format expects, [`Error::File`] if `auto` cannot tell the format.
pub fn read_path(path: &Path, format: FormatChoice, settings: &ReadSettings) -> Result<Trajectory> {
    if matches!(
        format,
        FormatChoice::Auto | FormatChoice::Fixed(PoseFormat::Bag)
    ) && !path.exists()
    {
        if let Some((bag_path, topic)) = path.to_str().and_then(bag::split_bag_argument) {
            return bag::read_bag_trajectory(&bag_path, &topic);
        }
    }
    if format == FormatChoice::Fixed(PoseFormat::Bag)
        || (format == FormatChoice::Auto && bag::is_bag_path(path))
    {
        let name = path.display().to_string();
        let topics = bag::open(path).map(|b| {
            b.trajectory_topics()
                .iter()
                .map(|(t, ty, n)| format!("{t} ({ty}, {n})"))
                .collect::<Vec<_>>()
                .join(", ")
        })?;
        return Err(Error::file(
            &name,
            format!("a bag: name the topic as {name}:TOPIC (its trajectory topics: {topics})"),
        ));
    }
    let (name, bytes) = if path.as_os_str() == "-" {
        ("<stdin>".to_owned(), slurp("<stdin>", io::stdin().lock())?)
    } else {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| Error::io(format!("cannot read {name}"), e))?;
        (name, bytes)
    };
    let format = match format {
        FormatChoice::Fixed(f) => f,
        FormatChoice::Auto => detect(&name, path, &bytes)?,
    };
    read_bytes(&name, &bytes, format, settings)
}

/// Tells a pose file's format: `.g2o` → g2o, `.tum` → tum, `.kitti` → kitti; otherwise from
/// the first data line: a g2o tag (a word starting with a letter) → g2o, 8 numbers → tum,
/// 12 numbers → kitti, comma-separated with a nanosecond stamp (an integer of 16 digits or
/// more) and at least 8 values → euroc.
///
/// # Errors
/// [`Error::File`] without data lines, [`Error::Parse`] when the first data line fits none
/// of these.
///
/// ```
/// use posekit_traj::{format::detect, PoseFormat};
/// use std::path::Path;
/// let f = detect("a.txt", Path::new("a.txt"), b"# t x y z qx qy qz qw\n1 0 0 0 0 0 0 1\n")?;
/// assert_eq!(f, PoseFormat::Tum);
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn detect(name: &str, path: &Path, bytes: &[u8]) -> Result<PoseFormat> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("g2o") => return Ok(PoseFormat::G2o),
        Some("tum") => return Ok(PoseFormat::Tum),
        Some("kitti") => return Ok(PoseFormat::Kitti),
        _ => {}
    }
    let mut lines = SliceLines::new(bytes);
    let Some((line, text)) = lines.next_line().map_err(|e| read_error(name, e))? else {
        return Err(Error::file(
            name,
            "no data lines, so the format cannot be told (give --format)",
        ));
    };
    let first_word = text
        .split(|c: char| c.is_whitespace() || c == ',')
        .find(|w| !w.is_empty())
        .unwrap_or("");
    if first_word.parse::<f64>().is_err() {
        return Ok(PoseFormat::G2o);
    }
    if euroc::looks_like_euroc(text) {
        return Ok(PoseFormat::Euroc);
    }
    let delimiter = Delimiter::detect(text);
    let mut values = Vec::new();
    text::parse_values(text, delimiter, &mut values)
        .map_err(|e| Error::parse(name, line, e.to_string()))?;
    match (values.len(), delimiter) {
        (8, Delimiter::Space | Delimiter::Tab) => Ok(PoseFormat::Tum),
        (12, Delimiter::Space | Delimiter::Tab) => Ok(PoseFormat::Kitti),
        (n, _) => Err(Error::parse(
            name,
            line,
            format!(
                "cannot tell the format from a line of {n} values (TUM has 8, KITTI 12, g2o \
                 lines start with a tag); give --format (tum, kitti, euroc, g2o, pose:REPR \
                 or stamped-pose:REPR)"
            ),
        )),
    }
}

/// Parses the text of a pose file.
///
/// # Errors
/// As [`read_path`].
///
/// ```
/// use posekit_traj::{format::{read_bytes, ReadSettings}, PoseFormat};
/// let t = read_bytes("gt.tum", b"0.5 1 2 3 0 0 0 1\n", PoseFormat::Tum, &ReadSettings::default())?;
/// assert_eq!(t.stamps(), Some(vec![0.5]));
/// let e = read_bytes("gt.tum", b"0.5 1 2 3\n", PoseFormat::Tum, &ReadSettings::default());
/// assert!(e.unwrap_err().to_string().starts_with("gt.tum:1: expected 8 values"));
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn read_bytes(
    name: &str,
    bytes: &[u8],
    format: PoseFormat,
    settings: &ReadSettings,
) -> Result<Trajectory> {
    match format {
        PoseFormat::G2o => return g2o::read_g2o(name, bytes),
        PoseFormat::Euroc => return euroc::read_euroc(name, bytes),
        PoseFormat::Bag => {
            return Err(Error::file(
                name,
                "bags are read from a path (BAG:TOPIC), not from a stream",
            ))
        }
        _ => {}
    }
    tables::read_table(name, bytes, format, settings)
}

/// Reads a whole stream for [`read_bytes`] (standard input).
///
/// # Errors
/// [`Error::Io`].
pub fn slurp(name: &str, mut input: impl BufRead) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    input
        .read_to_end(&mut bytes)
        .map_err(|e| Error::io(format!("cannot read {name}"), e))?;
    Ok(bytes)
}

/// The [`Error`] of a line reader's failure in `name`.
#[must_use]
pub fn read_error(name: &str, e: ReadError) -> Error {
    match e {
        ReadError::Io(e) => Error::io(format!("cannot read {name}"), e),
        ReadError::Line { line, error } => Error::parse(name, line, error.to_string()),
    }
}

/// posekit's message for a rotation that could not be built, with the hint for matrices.
pub(crate) fn describe(e: posekit::Error) -> String {
    match e {
        posekit::Error::NotOrthonormal { .. } => format!(
            "{e} (--matrix-tolerance sets it; a matrix within it is replaced by its nearest \
             rotation)"
        ),
        other => other.to_string(),
    }
}

#[cfg(test)]
mod tests;
