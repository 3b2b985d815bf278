//! `posekit convert`: rotations from one representation to another, one rotation per line;
//! and poses from one file format to another (TUM, KITTI, g2o vertices, `pose:REPR` tables).
//!
//! Every conversion goes through posekit's unit quaternion ([`Representation::decode`] then
//! [`Representation::encode`]), so it is exact to a few ulp whatever the pair.

use crate::out::{self, write_failure, JSON_VERSION};
use crate::traj::{self, PoseFormat, ReadSettings, WriteSettings};
use crate::Failure;
use clap::{Args, ValueEnum};
use posekit::{Error, Representation, DEFAULT_ORTHONORMAL_TOLERANCE};
use posekit_traj::format::rotation_column_names as column_names;
use posekit_traj::text::{self as table, Delimiter, LineReader, ReadError};
use serde_json::json;
use std::fmt;
use std::fs::File;
use std::io::{self, BufRead, BufReader, BufWriter, Write};
use std::path::PathBuf;
use std::str::FromStr;

const AFTER_HELP: &str = "\
FORMAT is a rotation representation (REPR) or a pose format; both sides must be of one
kind (rotations to rotations, poses to poses).

Representations (REPR) and their values, one rotation per line:
  quat, quat:xyzw   x y z w (scalar last; any non-zero norm, normalised on input)
  quat:wxyz         w x y z (scalar first)
  matrix            r00 r01 r02 r10 r11 r12 r20 r21 r22 (row-major)
  rotvec            rx ry rz = angle * unit axis
  axis-angle        ux uy uz angle
  mrp               modified Rodrigues parameters p1 p2 p3
  6d                c0x c0y c0z c1x c1y c1z (the first two matrix columns)
  euler:SEQ         three angles; SEQ is one of SciPy's sequences: lower case extrinsic
                    (xyz, zyx, zxz, ...), upper case intrinsic (ZYX, XYZ, ZXZ, ...)

Pose formats and their values, one pose per line:
  tum                 timestamp tx ty tz qx qy qz qw (space-separated)
  kitti               r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz (3x4 [R|t], row-major)
  g2o                 VERTEX_SE3:QUAT id tx ty tz qx qy qz qw; on input also VERTEX_SE2
                      id x y theta (z = 0, rotation about z); other lines (edges, FIX,
                      unknown tags) are skipped; vertices are taken in id order
  pose:REPR           tx ty tz, then the values of REPR (pose:quat, pose:euler:ZYX, ...)
  stamped-pose:REPR   timestamp tx ty tz, then the values of REPR (stamped-pose:quat with
                      --delimiter space is TUM)
  euroc               timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, ... (EuRoC MAV CSV;
                      further columns are ignored on input)
  bag                 a topic of a ROS bag: input BAG:TOPIC (a .bag, .db3, .mcap file or a
                      ROS 2 bag directory; PoseStamped, PoseWithCovarianceStamped,
                      TransformStamped, Odometry, or /tf:PARENT.CHILD for TFMessage);
                      output -o BAG[:TOPIC] (default /pose) as geometry_msgs/PoseStamped:
                      a ROS 1 bag (.bag), an MCAP file (.mcap) or a ROS 2 bag directory
                      (--bag-storage sqlite3 or mcap), with --frame-id
A format without timestamps converted to one with them gets the pose index (g2o: the
vertex id) as its timestamp; g2o output numbers the vertices 0, 1, ... unless the input
was g2o (its ids are kept). Each of these prints a warning. --header writes the column
names (for tum, kitti and g2o as a '#' comment line, which every reader here skips).
The delimiter of pose:/stamped-pose: output is that of a pose:/stamped-pose: input, else
a comma (or --delimiter); tum, kitti and g2o are written with single spaces.

Input: blank lines and lines starting with '#' are skipped; CRLF line endings are accepted.
With --delimiter auto the values are comma-separated if the first data line has a comma,
else separated by spaces or tabs; the output uses the same delimiter (',', one space, or
one tab).

Output: numbers print with the shortest digits that read back to the same double (or
--precision significant digits); integers without a decimal point ('1', '-90'), zero as
'0', and exponent notation only below 1e-4 or from 1e16 on ('6.123233995736766e-17').
Euler angles: first and third in (-180, 180], second in [-90, 90] (Tait-Bryan) or [0, 180]
(proper). At gimbal lock the third angle is set to 0 and a warning names the line.

Exit status: 0 on success (also with warnings), 1 if a file cannot be read or written,
2 for a bad line (the message names the file and line) or a bad command line.

--json (with -o) prints a summary on standard output: {\"posekit_json\": 1, \"command\":
\"convert\", \"input\", \"output\", \"from\", \"to\", \"records\", \"gimbal_locks\", \"warnings\"}.

Examples:
  posekit convert examples/rotations.csv --from quat --to euler:ZYX --degrees
  posekit convert examples/traj_gt.tum --from tum --to kitti -o gt.kitti
  posekit convert examples/traj_gt.tum --from tum --to pose:euler:ZYX --degrees --header";

/// The options of `posekit convert`.
#[derive(Debug, Args)]
#[command(after_long_help = AFTER_HELP)]
pub struct ConvertArgs {
    /// Input file; `-` or nothing reads standard input.
    #[arg(value_name = "INPUT")]
    input: Option<PathBuf>,

    /// Format of the input: a rotation representation (quat, quat:xyzw, quat:wxyz, matrix,
    /// rotvec, axis-angle, mrp, 6d or euler:SEQ, SEQ as in SciPy, e.g. ZYX or xyz) or a pose
    /// format (tum, kitti, g2o, pose:REPR, stamped-pose:REPR).
    #[arg(long, value_name = "FORMAT")]
    from: Format,

    /// Format of the output (same names as --from, of the same kind).
    #[arg(long, value_name = "FORMAT")]
    to: Format,

    /// Angles in degrees, on input and on output (rotvec, axis-angle and euler have angles).
    #[arg(long)]
    degrees: bool,

    /// How values are separated on a line.
    #[arg(long, value_enum, value_name = "DELIM", default_value_t = DelimiterArg::Auto)]
    delimiter: DelimiterArg,

    /// The first non-comment input line is a header: skip it, and write a header naming
    /// the output columns (e.g. qx,qy,qz,qw or Z,Y,X). For poses, only pose: and
    /// stamped-pose: inputs have a header line to skip.
    #[arg(long)]
    header: bool,

    /// Largest accepted max |MᵀM − I| of an input matrix; a matrix within it but not
    /// orthonormal to rounding is replaced by its nearest rotation (--from matrix, kitti or
    /// pose:matrix).
    #[arg(long, value_name = "TOL", default_value_t = DEFAULT_ORTHONORMAL_TOLERANCE,
          value_parser = parse_tolerance)]
    matrix_tolerance: f64,

    /// Write to OUTPUT instead of standard output; it is replaced only when the whole run
    /// succeeds.
    #[arg(short, long, value_name = "OUTPUT")]
    output: Option<PathBuf>,

    /// Print N significant digits instead of the shortest exact digits.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(1..=17))]
    precision: Option<u8>,

    /// Print a JSON summary of the run on standard output (needs -o).
    #[arg(long, requires = "output")]
    json: bool,

    /// --to bag with a ROS 2 bag directory as -o: its storage (sqlite3 or mcap).
    #[arg(long, value_enum, value_name = "STORAGE", default_value_t = BagStorageArg::Sqlite3)]
    bag_storage: BagStorageArg,

    /// --to bag: the frame_id of the messages' headers.
    #[arg(long, value_name = "FRAME", default_value = "world")]
    frame_id: String,
}

/// What `--from` and `--to` name: a rotation representation or a pose format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// One rotation per line.
    Rotation(Representation),
    /// One pose per line.
    Pose(PoseFormat),
}

impl FromStr for Format {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        if matches!(s, "tum" | "kitti" | "g2o" | "euroc" | "bag")
            || s.starts_with("pose:")
            || s.starts_with("stamped-pose:")
        {
            return s.parse().map(Self::Pose);
        }
        s.parse::<Representation>()
            .map(Self::Rotation)
            .map_err(|e| {
                format!("{e} (pose formats: tum, kitti, g2o, pose:REPR, stamped-pose:REPR)")
            })
    }
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Rotation(r) => r.fmt(f),
            Self::Pose(p) => p.fmt(f),
        }
    }
}

/// The `--delimiter` choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum DelimiterArg {
    /// Comma if the first data line has one, else spaces/tabs.
    Auto,
    /// Commas.
    Comma,
    /// Spaces or tabs on input; one space on output.
    Space,
    /// Spaces or tabs on input; one tab on output.
    Tab,
}

impl DelimiterArg {
    const fn fixed(self) -> Option<Delimiter> {
        match self {
            Self::Auto => None,
            Self::Comma => Some(Delimiter::Comma),
            Self::Space => Some(Delimiter::Space),
            Self::Tab => Some(Delimiter::Tab),
        }
    }
}

fn parse_tolerance(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t >= 0.0 => Ok(t),
        _ => Err(format!("'{s}' is not a finite number ≥ 0")),
    }
}

/// Runs `posekit convert`.
///
/// # Errors
/// [`Failure::Input`] for a bad line, [`Failure::Io`] for a file that cannot be read or
/// written, [`Failure::BrokenPipe`] when standard output is closed early.
pub fn run(args: &ConvertArgs) -> Result<(), Failure> {
    let (from, to) = match (args.from, args.to) {
        (Format::Rotation(from), Format::Rotation(to)) => (from, to),
        (Format::Pose(from), Format::Pose(to)) => return run_poses(args, from, to),
        (from, to) => {
            return Err(Failure::Input(format!(
                "--from {from} --to {to}: cannot convert between rotations and poses (give \
                 two rotation representations, or two pose formats: tum, kitti, g2o, \
                 pose:REPR, stamped-pose:REPR)"
            )))
        }
    };
    let (input_name, input): (String, Box<dyn BufRead>) = match &args.input {
        Some(path) if path.as_os_str() != "-" => {
            let file = File::open(path)
                .map_err(|e| Failure::Io(format!("cannot open {}: {e}", path.display())))?;
            (path.display().to_string(), Box::new(BufReader::new(file)))
        }
        _ => ("<stdin>".to_owned(), Box::new(io::stdin().lock())),
    };
    let summary = match &args.output {
        None => {
            let mut out = BufWriter::new(io::stdout().lock());
            let summary = convert(
                args,
                (from, to),
                &input_name,
                input,
                &mut out,
                "standard output",
            )?;
            out.flush()
                .map_err(|e| write_failure("standard output", &e))?;
            summary
        }
        Some(path) => out::write_atomically(path, |out, name| {
            convert(args, (from, to), &input_name, input, out, name)
        })?,
    };
    let mut warnings = Vec::new();
    if summary.gimbal_locks > 0 {
        let w = format!(
            "{} of {} rotations at gimbal lock in {to} (third angle set to 0)",
            summary.gimbal_locks, summary.rows
        );
        eprintln!("warning: {w}");
        warnings.push(w);
    }
    if args.json {
        print_summary(
            args,
            &input_name,
            summary.rows,
            summary.gimbal_locks,
            &warnings,
        )?;
    }
    Ok(())
}

fn print_summary(
    args: &ConvertArgs,
    input_name: &str,
    records: usize,
    gimbal_locks: usize,
    warnings: &[String],
) -> Result<(), Failure> {
    let output = args
        .output
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    out::print_json(&json!({
        "posekit_json": JSON_VERSION,
        "command": "convert",
        "input": input_name,
        "output": output,
        "from": args.from.to_string(),
        "to": args.to.to_string(),
        "records": records,
        "gimbal_locks": gimbal_locks,
        "warnings": warnings,
    }))
}

/// `convert` between two pose formats: the whole file is read, then written.
fn run_poses(args: &ConvertArgs, from: PoseFormat, to: PoseFormat) -> Result<(), Failure> {
    let read_settings = ReadSettings {
        degrees: args.degrees,
        matrix_tolerance: args.matrix_tolerance,
        delimiter: args.delimiter.fixed(),
        skip_header: args.header,
    };
    let trajectory = match &args.input {
        Some(path) if from == PoseFormat::Bag => {
            traj::read_path(path, traj::FormatArg::Fixed(from), &read_settings)?
        }
        Some(path) if path.as_os_str() != "-" => {
            let name = path.display().to_string();
            let bytes =
                std::fs::read(path).map_err(|e| Failure::Io(format!("cannot open {name}: {e}")))?;
            traj::read_bytes(&name, &bytes, from, &read_settings)?
        }
        _ => {
            let bytes = traj::slurp("<stdin>", io::stdin().lock())?;
            traj::read_bytes("<stdin>", &bytes, from, &read_settings)?
        }
    };
    let name = trajectory.name.clone();
    if to == PoseFormat::Bag {
        return write_bag(args, &trajectory);
    }
    let delimiter = args.delimiter.fixed().unwrap_or(match from {
        PoseFormat::Pose(_) | PoseFormat::StampedPose(_) => {
            trajectory.delimiter.unwrap_or(Delimiter::Comma)
        }
        _ => Delimiter::Comma,
    });
    let write_settings = WriteSettings {
        degrees: args.degrees,
        delimiter,
        header: args.header,
        precision: args.precision.map(usize::from),
        matrix_tolerance: args.matrix_tolerance,
    };
    let summary = match &args.output {
        None => {
            let mut out = BufWriter::new(io::stdout().lock());
            let summary = posekit_traj::format::write(
                &trajectory,
                to,
                &write_settings,
                &mut out,
                "standard output",
            )?;
            out.flush()
                .map_err(|e| write_failure("standard output", &e))?;
            summary
        }
        Some(path) => out::write_atomically(path, |out, output_name| {
            Ok(posekit_traj::format::write(
                &trajectory,
                to,
                &write_settings,
                out,
                output_name,
            )?)
        })?,
    };
    for w in &summary.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        print_summary(
            args,
            &name,
            summary.poses,
            summary.gimbal_locks,
            &summary.warnings,
        )?;
    }
    Ok(())
}

/// `convert --to bag -o BAG[:TOPIC]`: `geometry_msgs/PoseStamped` messages on TOPIC
/// (default `/pose`).
fn write_bag(args: &ConvertArgs, trajectory: &traj::Trajectory) -> Result<(), Failure> {
    let Some(output) = &args.output else {
        return Err(Failure::Input(
            "--to bag needs -o BAG[:TOPIC] (a .bag, .mcap or ROS 2 bag directory)".to_owned(),
        ));
    };
    let text = output.to_string_lossy();
    let (path, topic) = match text.rsplit_once(":/") {
        Some((p, t)) => (std::path::PathBuf::from(p), format!("/{t}")),
        None => (output.clone(), "/pose".to_owned()),
    };
    let storage = match args.bag_storage {
        BagStorageArg::Sqlite3 => posekit_traj::format::bag::Ros2Storage::Sqlite,
        BagStorageArg::Mcap => posekit_traj::format::bag::Ros2Storage::Mcap,
    };
    let n =
        posekit_traj::format::bag::write_bag(&path, trajectory, &topic, &args.frame_id, storage)?;
    if args.json {
        print_summary(args, &trajectory.name, n, 0, &[])?;
    }
    Ok(())
}

/// `--bag-storage`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
enum BagStorageArg {
    /// SQLite 3 (.db3).
    Sqlite3,
    /// MCAP.
    Mcap,
}

/// What a run saw, for the closing summary.
struct Summary {
    rows: usize,
    gimbal_locks: usize,
}

/// Converts every data line of `input` into `out`, warning on stderr at gimbal lock.
fn convert(
    args: &ConvertArgs,
    (from, to): (Representation, Representation),
    input_name: &str,
    input: impl BufRead,
    out: &mut impl Write,
    output_name: &str,
) -> Result<Summary, Failure> {
    let degrees = args.degrees;
    let significant_digits = args.precision.map(usize::from);
    let write_error = |e: io::Error| write_failure(output_name, &e);
    let mut lines = LineReader::new(input);
    let mut delimiter = args.delimiter.fixed();
    let mut header_line_delimiter = None;
    let mut skip_header = args.header;
    let mut header_pending = args.header;
    let mut values = Vec::with_capacity(9);
    let mut scratch = String::new();
    let mut summary = Summary {
        rows: 0,
        gimbal_locks: 0,
    };

    while let Some((line, text)) = lines.next_line().map_err(|e| read_failure(input_name, e))? {
        if skip_header {
            skip_header = false;
            header_line_delimiter = Some(Delimiter::detect(text));
            continue;
        }
        let delimiter = *delimiter.get_or_insert_with(|| Delimiter::detect(text));
        if header_pending {
            header_pending = false;
            table::write_fields(out, &column_names(to), delimiter).map_err(write_error)?;
        }
        let bad_line = |what: String| Failure::Input(format!("{input_name}:{line}: {what}"));
        table::parse_values(text, delimiter, &mut values).map_err(|e| bad_line(e.to_string()))?;
        if values.len() != from.value_count() {
            return Err(bad_line(format!(
                "expected {} values for {from}, found {}",
                from.value_count(),
                values.len()
            )));
        }
        // Through posekit's double-precision-pair hub: nothing is rounded twice.
        let encoded = from
            .convert(to, &values, degrees, args.matrix_tolerance)
            .map_err(|e| bad_line(describe(e)))?;
        if encoded.gimbal_lock {
            summary.gimbal_locks += 1;
            eprintln!("warning: {input_name}:{line}: gimbal lock in {to}, third angle set to 0");
        }
        table::write_values(
            out,
            encoded.values(),
            delimiter,
            significant_digits,
            &mut scratch,
        )
        .map_err(write_error)?;
        summary.rows += 1;
    }
    if header_pending {
        let delimiter = delimiter
            .or(header_line_delimiter)
            .unwrap_or(Delimiter::Comma);
        table::write_fields(out, &column_names(to), delimiter).map_err(write_error)?;
    }
    Ok(summary)
}

/// posekit's message for `e`, with a hint where the command line offers a way out.
fn describe(e: Error) -> String {
    match e {
        Error::NotOrthonormal { .. } => format!(
            "{e} (--matrix-tolerance sets it; a matrix within it is replaced by its nearest \
             rotation)"
        ),
        other => other.to_string(),
    }
}

fn read_failure(input_name: &str, e: ReadError) -> Failure {
    match e {
        ReadError::Io(e) => Failure::Io(format!("cannot read {input_name}: {e}")),
        ReadError::Line { line, error } => Failure::Input(format!("{input_name}:{line}: {error}")),
    }
}
