//! EuRoC MAV CSV files: `timestamp [ns], p_x, p_y, p_z, q_w, q_x, q_y, q_z, …` with a
//! `#` header line — the ground-truth state files
//! (`mav0/state_groundtruth_estimate0/data.csv`, 17 columns: velocities and biases
//! follow, and are ignored) and estimates written in the same layout (at least 8
//! columns). As evo's `read_euroc_csv_trajectory`: the stamp is the nanosecond count read
//! as a double and divided by 10⁹, the quaternion is scalar first.

use super::{describe, read_error};
use crate::text::{self, Delimiter, SliceLines};
use crate::{Entry, Error, PoseFormat, Result, Trajectory};
use posekit::{Pose3, Quat, Representation, Vector3};

/// The columns a EuRoC line needs (velocities and biases may follow).
pub(super) const EUROC_COLUMNS: usize = 8;

/// Reads a EuRoC CSV file.
pub(super) fn read_euroc(name: &str, bytes: &[u8]) -> Result<Trajectory> {
    let mut lines = SliceLines::new(bytes);
    let mut values = Vec::with_capacity(17);
    let mut entries = Vec::with_capacity(lines.size_hint());
    while let Some((line, text)) = lines.next_line().map_err(|e| read_error(name, e))? {
        let bad = |what: String| Error::parse(name, line, what);
        text::parse_values(text, Delimiter::Comma, &mut values).map_err(|e| bad(e.to_string()))?;
        if values.len() < EUROC_COLUMNS {
            return Err(bad(format!(
                "expected at least {EUROC_COLUMNS} values for euroc (timestamp [ns], p_x, p_y, \
                 p_z, q_w, q_x, q_y, q_z, ...), found {}",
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
        let [w, x, y, z] = [values[4], values[5], values[6], values[7]];
        let q = Quat::from_wxyz(w, x, y, z)
            .map_err(|e| bad(format!("the rotation (quat:wxyz): {}", describe(e))))?;
        let mut raw_rotation = [0.0; 9];
        raw_rotation[..4].copy_from_slice(&[x, y, z, w]);
        entries.push(Entry {
            pose: Pose3::from_parts(q, Vector3::new(values[1], values[2], values[3])),
            raw_rotation,
            stamp: Some(values[0] / 1e9),
            id: None,
            line,
        });
    }
    Ok(Trajectory {
        name: name.to_owned(),
        format: PoseFormat::Euroc,
        rotation_repr: Representation::Quat,
        entries,
        delimiter: Some(Delimiter::Comma),
        g2o: None,
    })
}

/// True if the first data line of a file looks like EuRoC: comma-separated, at least 8
/// values, the first an integer count of nanoseconds (16 digits or more).
pub(super) fn looks_like_euroc(first_line: &str) -> bool {
    let fields: Vec<&str> = first_line.split(',').map(str::trim).collect();
    fields.len() >= EUROC_COLUMNS
        && fields[0].len() >= 16
        && fields[0].bytes().all(|b| b.is_ascii_digit())
        && fields[1..].iter().all(|f| f.parse::<f64>().is_ok())
}
