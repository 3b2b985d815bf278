//! The vertices of g2o files (edges and other lines are counted, not read).

use super::describe;
use crate::trajectory::G2oExtras;
use crate::{Entry, Error, PoseFormat, Result, Trajectory};
use posekit::{Pose3, Quat, Representation, Vector3};
use posekit_pgo::g2o::{G2oFile, ReadOptions, Record, UnknownTags};

/// The vertices of a g2o file, sorted by id.
pub(super) fn read_g2o(name: &str, bytes: &[u8]) -> Result<Trajectory> {
    let options = ReadOptions {
        unknown_tags: UnknownTags::Skip,
    };
    let file = G2oFile::parse_bytes(bytes, &options)
        .map_err(|e| Error::parse(name, e.line, column_message(&e)))?;
    trajectory_of_g2o(name, &file)
}

/// A g2o parse error's message without its line (which the caller puts first).
#[must_use]
pub fn column_message(e: &posekit_pgo::ParseError) -> String {
    format!("column {}: {}", e.column, e.kind)
}

/// The vertices of a parsed g2o file as a trajectory, sorted by id.
///
/// # Errors
/// [`Error::Parse`] for a repeated vertex id or a quaternion of zero norm.
pub fn trajectory_of_g2o(name: &str, file: &G2oFile) -> Result<Trajectory> {
    let mut extras = G2oExtras::default();
    let mut entries = Vec::new();
    for r in &file.records {
        let line = r.line();
        let bad = |what: String| Error::parse(name, line, what);
        match r {
            Record::VertexSe3(v) => {
                let [x, y, z, w] = v.quaternion_xyzw;
                let q = Quat::from_xyzw(x, y, z, w)
                    .map_err(|e| bad(format!("the quaternion: {}", describe(e))))?;
                entries.push(Entry {
                    pose: Pose3::from_parts(q, Vector3::from(v.translation)),
                    raw_rotation: pad(&v.quaternion_xyzw),
                    stamp: None,
                    id: Some(v.id),
                    line,
                });
            }
            Record::VertexSe2(v) => {
                extras.se2_vertices += 1;
                let [x, y, theta] = v.pose;
                let q = Quat::from_rotvec(Vector3::new(0.0, 0.0, theta))
                    .map_err(|e| bad(format!("the angle: {}", describe(e))))?;
                entries.push(Entry {
                    pose: Pose3::from_parts(q, Vector3::new(x, y, 0.0)),
                    raw_rotation: pad(&q.to_array()),
                    stamp: None,
                    id: Some(v.id),
                    line,
                });
            }
            Record::EdgeSe3(_) | Record::EdgeSe2(_) => extras.edges += 1,
            _ => {}
        }
    }
    entries.sort_by_key(|e| e.id);
    for pair in entries.windows(2) {
        if pair[0].id == pair[1].id {
            let (a, b) = (
                pair[0].line.min(pair[1].line),
                pair[0].line.max(pair[1].line),
            );
            return Err(Error::parse(
                name,
                b,
                format!(
                    "vertex id {} repeated (first at line {a}); expected one vertex line per id",
                    pair[0].id.unwrap_or(0)
                ),
            ));
        }
    }
    Ok(Trajectory {
        name: name.to_owned(),
        format: PoseFormat::G2o,
        rotation_repr: Representation::Quat,
        entries,
        delimiter: None,
        g2o: Some(extras),
    })
}

fn pad(v: &[f64]) -> [f64; 9] {
    let mut out = [0.0; 9];
    out[..v.len()].copy_from_slice(v);
    out
}
