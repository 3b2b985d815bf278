//! [`Trajectory`]: the poses of a file (or of a program) in order, with their timestamps
//! or ids and, for a conversion, the rotation values as read.

use crate::format::PoseFormat;
use crate::text::Delimiter;
use posekit::{Pose3, Representation};

/// One pose of a trajectory.
#[derive(Clone, Copy, Debug)]
pub struct Entry {
    /// The pose, `world_from_body`.
    pub pose: Pose3,
    /// The rotation's values as read, in [`Trajectory::rotation_repr`] (at most 9): what
    /// a conversion starts from, so that it rounds once.
    pub raw_rotation: [f64; 9],
    /// The timestamp in seconds, for stamped formats.
    pub stamp: Option<f64>,
    /// The vertex id, for g2o.
    pub id: Option<u64>,
    /// The 1-based line (or message) it was read from; 0 for poses made in memory.
    pub line: usize,
}

impl Entry {
    /// An entry made in memory: the rotation values are the pose's quaternion.
    ///
    /// ```
    /// use posekit::Pose3;
    /// use posekit_traj::Entry;
    /// let e = Entry::new(Pose3::IDENTITY, Some(1.5));
    /// assert_eq!(e.raw_rotation[..4], [0.0, 0.0, 0.0, 1.0]);
    /// ```
    #[must_use]
    pub fn new(pose: Pose3, stamp: Option<f64>) -> Self {
        let mut raw_rotation = [0.0; 9];
        raw_rotation[..4].copy_from_slice(&pose.rotation().to_array());
        Self {
            pose,
            raw_rotation,
            stamp,
            id: None,
            line: 0,
        }
    }
}

/// What a g2o file held besides its vertices, for `posekit info` and warnings.
#[derive(Clone, Debug, Default)]
pub struct G2oExtras {
    /// `EDGE_SE3:QUAT` and `EDGE_SE2` lines.
    pub edges: usize,
    /// `VERTEX_SE2` lines (their poses are planar: z = 0, a rotation about z).
    pub se2_vertices: usize,
}

/// The poses of a file, in file order (g2o: by id).
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// The file (or topic), as named in messages.
    pub name: String,
    /// Its format.
    pub format: PoseFormat,
    /// The representation of [`Entry::raw_rotation`].
    pub rotation_repr: Representation,
    /// The poses.
    pub entries: Vec<Entry>,
    /// The delimiter of a table format (None for g2o and bags).
    pub delimiter: Option<Delimiter>,
    /// For g2o files.
    pub g2o: Option<G2oExtras>,
}

impl Trajectory {
    /// A trajectory made in memory from poses and, optionally, one timestamp per pose
    /// (its format is then TUM, else a `pose:quat` table).
    ///
    /// # Errors
    /// [`Error::Invalid`](crate::Error::Invalid) if `stamps` is not as long as `poses`
    /// or holds a non-finite number.
    ///
    /// ```
    /// use posekit::Pose3;
    /// use posekit_traj::Trajectory;
    /// let t = Trajectory::from_poses("est", vec![Pose3::IDENTITY; 3], Some(vec![0.0, 0.1, 0.2]))?;
    /// assert_eq!(t.stamps(), Some(vec![0.0, 0.1, 0.2]));
    /// assert!(Trajectory::from_poses("est", vec![Pose3::IDENTITY], Some(vec![])).is_err());
    /// # Ok::<(), posekit_traj::Error>(())
    /// ```
    pub fn from_poses(
        name: &str,
        poses: Vec<Pose3>,
        stamps: Option<Vec<f64>>,
    ) -> crate::Result<Self> {
        if let Some(s) = &stamps {
            if s.len() != poses.len() {
                return Err(crate::Error::Invalid(format!(
                    "{name}: {} timestamps for {} poses",
                    s.len(),
                    poses.len()
                )));
            }
            if let Some(i) = s.iter().position(|t| !t.is_finite()) {
                return Err(crate::Error::Invalid(format!(
                    "{name}: timestamp {i} is {}, expected a finite number",
                    s[i]
                )));
            }
        }
        let format = if stamps.is_some() {
            PoseFormat::Tum
        } else {
            PoseFormat::Pose(Representation::Quat)
        };
        let entries = poses
            .into_iter()
            .enumerate()
            .map(|(i, pose)| Entry::new(pose, stamps.as_ref().map(|s| s[i])))
            .collect();
        Ok(Self {
            name: name.to_owned(),
            format,
            rotation_repr: Representation::Quat,
            entries,
            delimiter: None,
            g2o: None,
        })
    }

    /// The number of poses.
    #[must_use]
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// True without poses.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The timestamps, if every pose has one.
    #[must_use]
    pub fn stamps(&self) -> Option<Vec<f64>> {
        self.entries.iter().map(|e| e.stamp).collect()
    }

    /// The vertex ids, for g2o.
    #[must_use]
    pub fn ids(&self) -> Option<Vec<u64>> {
        self.entries.iter().map(|e| e.id).collect()
    }

    /// The poses.
    #[must_use]
    pub fn poses(&self) -> Vec<Pose3> {
        self.entries.iter().map(|e| e.pose).collect()
    }

    /// The entries at `indices`, in that order (an index may repeat).
    #[must_use]
    pub fn select(&self, indices: &[usize]) -> Self {
        Self {
            entries: indices.iter().map(|&i| self.entries[i]).collect(),
            ..self.clone_empty()
        }
    }

    /// The same trajectory without entries (name, format and layout kept).
    #[must_use]
    pub fn clone_empty(&self) -> Self {
        Self {
            name: self.name.clone(),
            format: self.format,
            rotation_repr: self.rotation_repr,
            entries: Vec::new(),
            delimiter: self.delimiter,
            g2o: self.g2o.clone(),
        }
    }
}
