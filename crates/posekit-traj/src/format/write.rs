//! Writing a [`Trajectory`] in any pose format.

use super::{describe, PoseFormat};
use crate::text::{self, Delimiter};
use crate::{Error, Result, Trajectory};
use std::io::Write;

/// Options of [`write`].
#[derive(Clone, Copy, Debug)]
pub struct WriteSettings {
    /// Angles in degrees (for `pose:` tables with angles; also how raw angles were read).
    pub degrees: bool,
    /// The delimiter of `pose:` and `stamped-pose:` tables.
    pub delimiter: Delimiter,
    /// Write a header line: the column names (for tum, kitti and g2o as a `#` comment).
    pub header: bool,
    /// Significant digits, or the shortest round-trip digits.
    pub precision: Option<usize>,
    /// Largest accepted max |MᵀM − I| of an input rotation matrix.
    pub matrix_tolerance: f64,
}

impl Default for WriteSettings {
    fn default() -> Self {
        Self {
            degrees: false,
            delimiter: Delimiter::Space,
            header: false,
            precision: None,
            matrix_tolerance: posekit::DEFAULT_ORTHONORMAL_TOLERANCE,
        }
    }
}

/// What [`write`] did that a user should know.
#[derive(Clone, Debug, Default)]
pub struct WriteSummary {
    /// Poses written.
    pub poses: usize,
    /// Euler angles at gimbal lock (third angle set to 0).
    pub gimbal_locks: usize,
    /// Warnings (without a `warning: ` prefix).
    pub warnings: Vec<String>,
}

/// Writes `traj` in `format` to `out` (named `output_name` in messages).
///
/// Each rotation is converted from the values read ([`crate::Entry::raw_rotation`]), so
/// it is rounded once. A format without timestamps written as one with them gets the
/// pose index (g2o: the vertex id) as its timestamp, with a warning.
///
/// # Errors
/// [`Error::Io`] from the writer (its [`std::io::Error`] kept, so that a closed pipe can
/// be told); [`Error::Parse`] if a raw rotation cannot be converted (cannot happen for
/// values that were read successfully).
///
/// ```
/// use posekit_traj::{format::{read_bytes, write, ReadSettings, WriteSettings}, PoseFormat};
/// let t = read_bytes("a", b"0.5 1 2 3 0 0 0 1\n", PoseFormat::Tum, &ReadSettings::default())?;
/// let mut out = Vec::new();
/// write(&t, PoseFormat::Kitti, &WriteSettings::default(), &mut out, "b")?;
/// assert_eq!(out, b"1 0 0 1 0 1 0 2 0 0 1 3\n");
/// # Ok::<(), posekit_traj::Error>(())
/// ```
pub fn write(
    traj: &Trajectory,
    format: PoseFormat,
    settings: &WriteSettings,
    out: &mut impl Write,
    output_name: &str,
) -> Result<WriteSummary> {
    let write_error = |e: std::io::Error| Error::io(format!("cannot write {output_name}"), e);
    if format == PoseFormat::Bag {
        return Err(Error::Invalid(
            "bags are written to a path (format::bag::write_bag), not to a stream".to_owned(),
        ));
    }
    let mut summary = WriteSummary::default();
    let name = &traj.name;
    if format.has_timestamps() && !traj.format.has_timestamps() {
        summary.warnings.push(match traj.format {
            PoseFormat::G2o => {
                format!("{name} has no timestamps: the vertex id is written as the timestamp")
            }
            _ => format!("{name} has no timestamps: the pose index is written as the timestamp"),
        });
    }
    if !format.has_timestamps() && traj.format.has_timestamps() {
        summary
            .warnings
            .push(format!("the timestamps of {name} are not kept in {format}"));
    }
    if let Some(extras) = &traj.g2o {
        if extras.edges > 0 {
            summary.warnings.push(format!(
                "{name}: {} edges not written (only vertex poses are converted)",
                extras.edges
            ));
        }
    }
    let delimiter = match format {
        PoseFormat::Pose(_) | PoseFormat::StampedPose(_) => settings.delimiter,
        PoseFormat::Euroc => Delimiter::Comma,
        _ => Delimiter::Space,
    };
    if settings.header {
        let names = format.column_names();
        match format {
            PoseFormat::Pose(_) | PoseFormat::StampedPose(_) => {
                text::write_fields(out, &names, delimiter).map_err(write_error)?;
            }
            PoseFormat::Euroc => {
                text::write_fields(out, &names, Delimiter::Comma).map_err(write_error)?;
            }
            _ => {
                let line = format!("# {}", names.join(" "));
                text::write_fields(out, &[line], delimiter).map_err(write_error)?;
            }
        }
    }
    let target = format.rotation();
    let mut scratch = String::new();
    let mut fields: Vec<f64> = Vec::with_capacity(13);
    for (index, e) in traj.entries.iter().enumerate() {
        let rotation = traj
            .rotation_repr
            .convert(
                target,
                &e.raw_rotation[..traj.rotation_repr.value_count()],
                settings.degrees,
                settings.matrix_tolerance,
            )
            .map_err(|err| {
                Error::parse(name, e.line, format!("the rotation: {}", describe(err)))
            })?;
        if rotation.gimbal_lock {
            summary.gimbal_locks += 1;
            summary.warnings.push(format!(
                "{name}:{}: gimbal lock in {target}, third angle set to 0",
                e.line
            ));
        }
        let t = e.pose.translation();
        let stamp = e
            .stamp
            .unwrap_or_else(|| e.id.map_or(index as f64, |id| id as f64));
        fields.clear();
        let r = rotation.values();
        match format {
            PoseFormat::Tum | PoseFormat::StampedPose(_) | PoseFormat::Bag => {
                fields.extend([stamp, t.x, t.y, t.z]);
                fields.extend_from_slice(r);
            }
            PoseFormat::Kitti => fields.extend([
                r[0], r[1], r[2], t.x, r[3], r[4], r[5], t.y, r[6], r[7], r[8], t.z,
            ]),
            PoseFormat::Pose(_) => {
                fields.extend([t.x, t.y, t.z]);
                fields.extend_from_slice(r);
            }
            PoseFormat::Euroc => {
                // Nanoseconds as an integer; the quaternion scalar first (the target
                // representation is xyzw).
                scratch.clear();
                scratch.push_str(&format!("{:.0}", (stamp * 1e9).round()));
                for v in [t.x, t.y, t.z, r[3], r[0], r[1], r[2]] {
                    scratch.push(',');
                    text::format_number(v, settings.precision, &mut scratch);
                }
                scratch.push('\n');
                out.write_all(scratch.as_bytes()).map_err(write_error)?;
                summary.poses += 1;
                continue;
            }
            PoseFormat::G2o => {
                let id = e.id.unwrap_or(index as u64);
                scratch.clear();
                scratch.push_str(posekit_pgo::g2o::TAG_VERTEX_SE3);
                scratch.push(' ');
                scratch.push_str(&id.to_string());
                for v in [t.x, t.y, t.z].iter().chain(r) {
                    scratch.push(' ');
                    text::format_number(*v, settings.precision, &mut scratch);
                }
                scratch.push('\n');
                out.write_all(scratch.as_bytes()).map_err(write_error)?;
                summary.poses += 1;
                continue;
            }
        }
        text::write_values(out, &fields, delimiter, settings.precision, &mut scratch)
            .map_err(write_error)?;
        summary.poses += 1;
    }
    Ok(summary)
}
