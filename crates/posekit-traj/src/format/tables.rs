//! The line formats: TUM, KITTI and `pose:` / `stamped-pose:` tables.

use super::{describe, read_error, PoseFormat, ReadSettings};
use crate::text::{self, Delimiter, SliceLines};
use crate::{Entry, Error, Result, Trajectory};
use posekit::{Pose3, Vector3};

/// Reads a line format (anything but g2o).
pub(super) fn read_table(
    name: &str,
    bytes: &[u8],
    format: PoseFormat,
    settings: &ReadSettings,
) -> Result<Trajectory> {
    let repr = format.rotation();
    let expected = format.value_count();
    let mut lines = SliceLines::new(bytes);
    let mut delimiter: Option<Delimiter> = settings.delimiter;
    let mut values = Vec::with_capacity(expected);
    let mut entries = Vec::with_capacity(lines.size_hint());
    let mut skip =
        settings.skip_header && matches!(format, PoseFormat::Pose(_) | PoseFormat::StampedPose(_));
    while let Some((line, text)) = lines.next_line().map_err(|e| read_error(name, e))? {
        if std::mem::take(&mut skip) {
            continue;
        }
        let bad = |what: String| Error::parse(name, line, what);
        let delim = *delimiter.get_or_insert_with(|| Delimiter::detect(text));
        text::parse_values(text, delim, &mut values).map_err(|e| bad(e.to_string()))?;
        if values.len() != expected {
            return Err(bad(format!(
                "expected {expected} values for {format} ({}), found {}",
                format.column_names().join(" "),
                values.len()
            )));
        }
        if let Some(column) = values.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!(
                "expected a finite number, found '{}' (column {})",
                values[column],
                column + 1
            )));
        }
        let v = &values;
        let kitti_rotation;
        let (stamp, translation, rotation): (Option<f64>, [f64; 3], &[f64]) = match format {
            PoseFormat::Kitti => {
                kitti_rotation = [v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]];
                (None, [v[3], v[7], v[11]], &kitti_rotation)
            }
            PoseFormat::Tum | PoseFormat::StampedPose(_) => {
                (Some(v[0]), [v[1], v[2], v[3]], &v[4..])
            }
            PoseFormat::Pose(_) => (None, [v[0], v[1], v[2]], &v[3..]),
            PoseFormat::G2o => return super::g2o::read_g2o(name, bytes),
            PoseFormat::Euroc | PoseFormat::Bag => {
                return super::read_bytes(name, bytes, format, settings)
            }
        };
        let q = repr
            .decode_with_tolerance(rotation, settings.degrees, settings.matrix_tolerance)
            .map_err(|e| bad(format!("the rotation ({repr}): {}", describe(e))))?;
        let mut raw_rotation = [0.0; 9];
        raw_rotation[..rotation.len()].copy_from_slice(rotation);
        entries.push(Entry {
            pose: Pose3::from_parts(q, Vector3::from(translation)),
            raw_rotation,
            stamp,
            id: None,
            line,
        });
    }
    Ok(Trajectory {
        name: name.to_owned(),
        format,
        rotation_repr: repr,
        entries,
        delimiter,
        g2o: None,
    })
}
