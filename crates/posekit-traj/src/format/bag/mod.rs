//! ROS bags: trajectories read from a topic of a ROS 1 bag (`.bag`), a ROS 2 bag (a
//! directory with `metadata.yaml` and SQLite `.db3` or MCAP `.mcap` storage, or one such
//! file), and written back as `geometry_msgs/PoseStamped`.
//!
//! A trajectory is named `BAG:TOPIC` (e.g. `run.bag:/odom`); the topic's messages are
//! taken in the order of their log time (as rosbags yields them to evo), each pose at its
//! header stamp `sec + nanosec·1e-9`. Topics of `tf2_msgs/TFMessage` are read as evo's
//! TF ids `/tf:PARENT.CHILD` (optionally `:/STATIC_TOPIC`, default `/tf_static`): the
//! transform from PARENT to CHILD composed along the TF tree, at each stamp at which a
//! moving (non-static) transform of the chain was published, within the time span all of
//! them cover; each moving transform between two of its stamps is interpolated as tf2
//! does (positions linearly, rotations by slerp). evo instead resamples at 10 Hz through
//! ROS's tf2; posekit reads the stamps as published.

mod messages;
mod ros1;
mod rosbag2;

pub use messages::{
    decode, encode_pose_stamped, MessageType, StampedPose, ROS1_POSE_STAMPED_DEFINITION,
    ROS1_POSE_STAMPED_MD5, ROS2_POSE_STAMPED_DEFINITION, ROS2_POSE_STAMPED_HASH,
};

use crate::{Entry, Error, PoseFormat, Result, Trajectory};
use posekit::{Pose3, Quat, Representation, Vector3};
use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

/// A topic of a bag (a ROS 1 connection, a rosbag2 topic, an MCAP channel).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Connection {
    /// posekit's id of it (unique in a [`Bag`]).
    pub id: u32,
    /// The topic.
    pub topic: String,
    /// The message type, as the container names it (`geometry_msgs/PoseStamped`,
    /// `geometry_msgs/msg/PoseStamped`).
    pub msgtype: String,
    /// ROS 1: the MD5 sum of its definition.
    pub md5sum: String,
}

/// One message.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BagMessage {
    /// Its [`Connection::id`].
    pub connection: u32,
    /// The time it was logged, in nanoseconds.
    pub log_time: u64,
    /// The serialised message.
    pub data: Vec<u8>,
}

/// The container of a bag.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BagKind {
    /// ROS 1, format 2.0.
    Ros1,
    /// ROS 2 with SQLite 3 storage.
    Ros2Sqlite,
    /// ROS 2 with MCAP storage (or a lone MCAP file).
    Ros2Mcap,
}

impl BagKind {
    /// True for ROS 1 serialisation (else CDR).
    #[must_use]
    pub const fn is_ros1(self) -> bool {
        matches!(self, Self::Ros1)
    }
}

/// A whole bag in memory.
#[derive(Clone, Debug)]
pub struct Bag {
    /// The path, as named in messages.
    pub name: String,
    /// The container.
    pub kind: BagKind,
    /// Its topics.
    pub connections: Vec<Connection>,
    /// Its messages, in log-time order.
    pub messages: Vec<BagMessage>,
}

/// True if `path` names a bag: a `.bag`, `.db3` or `.mcap` file, or a directory with a
/// `metadata.yaml`.
#[must_use]
pub fn is_bag_path(path: &Path) -> bool {
    if path.is_dir() {
        return path.join("metadata.yaml").is_file();
    }
    matches!(
        path.extension().and_then(|e| e.to_str()),
        Some("bag" | "db3" | "mcap")
    )
}

/// Splits a `BAG:TOPIC` argument at the first `:` after which the part before names a
/// bag (topics and TF ids contain `:` themselves).
///
/// ```
/// use posekit_traj::format::bag::split_bag_argument;
/// assert_eq!(split_bag_argument("run.bag:/tf:map.base_link"),
///            Some(("run.bag".into(), "/tf:map.base_link".to_owned())));
/// assert_eq!(split_bag_argument("gt.tum"), None);
/// ```
#[must_use]
pub fn split_bag_argument(arg: &str) -> Option<(PathBuf, String)> {
    arg.match_indices(':').find_map(|(i, _)| {
        let (path, topic) = (Path::new(&arg[..i]), &arg[i + 1..]);
        let named = matches!(
            path.extension().and_then(|e| e.to_str()),
            Some("bag" | "db3" | "mcap")
        );
        (!topic.is_empty() && (named || is_bag_path(path)))
            .then(|| (path.to_path_buf(), topic.to_owned()))
    })
}

/// Reads a whole bag.
///
/// # Errors
/// [`Error::Io`] if it cannot be read, [`Error::File`] if it is not a bag this module
/// reads.
pub fn open(path: &Path) -> Result<Bag> {
    let name = path.display().to_string();
    let bad = |m: String| Error::file(&name, m);
    let mut connections = Vec::new();
    let mut messages = Vec::new();
    let mut kind = BagKind::Ros2Sqlite;
    for file in rosbag2::storage_files(path).map_err(bad)? {
        let first_id = u32::try_from(connections.len()).unwrap_or(u32::MAX);
        let (c, m) = if file.extension().and_then(|e| e.to_str()) == Some("db3") {
            if !file.is_file() {
                return Err(Error::io(
                    format!("cannot read {}", file.display()),
                    std::io::ErrorKind::NotFound.into(),
                ));
            }
            rosbag2::read_sqlite(&file, first_id).map_err(bad)?
        } else {
            let bytes = std::fs::read(&file)
                .map_err(|e| Error::io(format!("cannot read {}", file.display()), e))?;
            if ros1::is_ros1(&bytes) {
                kind = BagKind::Ros1;
                ros1::read(&bytes).map_err(bad)?
            } else {
                kind = BagKind::Ros2Mcap;
                rosbag2::read_mcap(&bytes, first_id).map_err(bad)?
            }
        };
        connections.extend(c);
        messages.extend(m);
    }
    // As rosbags yields them: by log time (stable: file order among equal times).
    messages.sort_by_key(|m| m.log_time);
    Ok(Bag {
        name,
        kind,
        connections,
        messages,
    })
}

impl Bag {
    /// The topics with a message type this module reads, with their counts.
    #[must_use]
    pub fn trajectory_topics(&self) -> Vec<(String, String, usize)> {
        let mut out: BTreeMap<String, (String, usize)> = BTreeMap::new();
        for c in &self.connections {
            if MessageType::from_name(&c.msgtype).is_some() {
                let count = self
                    .messages
                    .iter()
                    .filter(|m| m.connection == c.id)
                    .count();
                let e = out.entry(c.topic.clone()).or_insert((c.msgtype.clone(), 0));
                e.1 += count;
            }
        }
        out.into_iter().map(|(t, (ty, n))| (t, ty, n)).collect()
    }

    fn topic_help(&self) -> String {
        let topics = self.trajectory_topics();
        if topics.is_empty() {
            return format!("it has no topic of {}", messages::SUPPORTED);
        }
        let list: Vec<String> = topics
            .iter()
            .map(|(t, ty, n)| format!("{t} ({ty}, {n})"))
            .collect();
        format!("its trajectory topics: {}", list.join(", "))
    }

    /// The decoded messages of `topic`, with the number (1-based) of each message.
    fn decoded(&self, topic: &str) -> Result<Vec<(usize, StampedPose)>> {
        let conns: HashMap<u32, MessageType> = self
            .connections
            .iter()
            .filter(|c| c.topic == topic)
            .map(|c| {
                MessageType::from_name(&c.msgtype)
                    .map(|t| (c.id, t))
                    .ok_or_else(|| {
                        Error::file(
                            &self.name,
                            format!(
                                "topic {topic} is of {}, not of {} ({})",
                                c.msgtype,
                                messages::SUPPORTED,
                                self.topic_help()
                            ),
                        )
                    })
            })
            .collect::<Result<_>>()?;
        if conns.is_empty() {
            return Err(Error::file(
                &self.name,
                format!("no topic {topic} ({})", self.topic_help()),
            ));
        }
        let mut out = Vec::new();
        for (k, m) in self.messages.iter().enumerate() {
            if let Some(&ty) = conns.get(&m.connection) {
                let poses = decode(ty, &m.data, self.kind.is_ros1())
                    .map_err(|e| Error::parse(&self.name, k + 1, format!("{topic}: {e}")))?;
                out.extend(poses.into_iter().map(|p| (k + 1, p)));
            }
        }
        Ok(out)
    }

    /// The trajectory of `topic` (a pose topic or a TF id `/tf:PARENT.CHILD`).
    ///
    /// # Errors
    /// [`Error::File`] for a missing topic (the message lists those there are), one of
    /// another type, or one without messages; [`Error::Parse`] (with the message's number)
    /// for a message that does not decode or has a zero quaternion.
    pub fn trajectory(&self, topic: &str) -> Result<Trajectory> {
        let is_tf_topic = |t: &str| {
            self.connections.iter().any(|c| {
                c.topic == t && MessageType::from_name(&c.msgtype) == Some(MessageType::TfMessage)
            })
        };
        let tf = if is_tf_topic(topic) {
            None
        } else {
            topic.split_once(':').filter(|(t, _)| is_tf_topic(t))
        };
        if let Some((tf_topic, rest)) = tf {
            return self.tf_trajectory(topic, tf_topic, rest);
        }
        if is_tf_topic(topic) {
            return Err(Error::file(
                &self.name,
                format!(
                    "{topic} is a TF topic: name a transform as {topic}:PARENT.CHILD (e.g. \
                     {topic}:map.base_link)"
                ),
            ));
        }
        let decoded = self.decoded(topic)?;
        let name = format!("{}:{topic}", self.name);
        let mut entries = Vec::with_capacity(decoded.len());
        for (k, p) in decoded {
            entries.push(entry(&self.name, k, &p, p.seconds())?);
        }
        if entries.is_empty() {
            return Err(Error::file(
                &self.name,
                format!("no messages on topic {topic}"),
            ));
        }
        Ok(bag_trajectory(name, entries))
    }

    fn tf_trajectory(&self, id: &str, tf_topic: &str, rest: &str) -> Result<Trajectory> {
        let (frames, static_topic) = match rest.rsplit_once(':') {
            Some((f, s)) => (f, s),
            None => (rest, "/tf_static"),
        };
        let Some((parent, child)) = frames
            .split_once('.')
            .filter(|(p, c)| !p.is_empty() && !c.is_empty())
        else {
            return Err(Error::file(
                &self.name,
                format!("'{id}' is not a TF id: expected {tf_topic}:PARENT.CHILD(:/tf_static)"),
            ));
        };
        let mut tree = TfTree::default();
        for (k, p) in self.decoded(tf_topic)? {
            tree.add(&self.name, k, &p, false)?;
        }
        if self.connections.iter().any(|c| c.topic == static_topic) {
            for (k, p) in self.decoded(static_topic)? {
                tree.add(&self.name, k, &p, true)?;
            }
        }
        tree.sort();
        let entries = tree
            .trajectory(parent, child)
            .map_err(|m| Error::file(&self.name, format!("{id}: {m}")))?;
        Ok(bag_trajectory(format!("{}:{id}", self.name), entries))
    }
}

fn bag_trajectory(name: String, entries: Vec<Entry>) -> Trajectory {
    Trajectory {
        name,
        format: PoseFormat::Bag,
        rotation_repr: Representation::Quat,
        entries,
        delimiter: None,
        g2o: None,
    }
}

fn pose_of(name: &str, k: usize, p: &StampedPose) -> Result<Pose3> {
    let [x, y, z, w] = p.rotation;
    let q = Quat::from_xyzw(x, y, z, w)
        .map_err(|e| Error::parse(name, k, format!("message {k}: the quaternion: {e}")))?;
    if !p.translation.iter().all(|v| v.is_finite()) {
        return Err(Error::parse(
            name,
            k,
            format!("message {k}: a position that is not finite"),
        ));
    }
    Ok(Pose3::from_parts(q, Vector3::from(p.translation)))
}

fn entry(name: &str, k: usize, p: &StampedPose, stamp: f64) -> Result<Entry> {
    let mut e = Entry::new(pose_of(name, k, p)?, Some(stamp));
    e.line = k;
    Ok(e)
}

/// The transforms of a TF tree: for each child frame its parent and either one fixed
/// transform or a time series, `parent_from_child`.
#[derive(Default)]
struct TfTree {
    edges: HashMap<String, (String, Edge)>,
}

enum Edge {
    Static(Pose3),
    Moving(Vec<(f64, Pose3)>),
}

impl TfTree {
    fn add(&mut self, name: &str, k: usize, p: &StampedPose, is_static: bool) -> Result<()> {
        let child = p.child_frame_id.clone().unwrap_or_default();
        let pose = pose_of(name, k, p)?;
        let parent = p.frame_id.trim_start_matches('/').to_owned();
        let child = child.trim_start_matches('/').to_owned();
        let slot = self.edges.entry(child).or_insert_with(|| {
            (
                parent.clone(),
                if is_static {
                    Edge::Static(pose)
                } else {
                    Edge::Moving(Vec::new())
                },
            )
        });
        slot.0 = parent;
        match (&mut slot.1, is_static) {
            (Edge::Static(s), true) => *s = pose,
            (Edge::Moving(v), false) => v.push((p.seconds(), pose)),
            (e, true) => *e = Edge::Static(pose),
            (e, false) => *e = Edge::Moving(vec![(p.seconds(), pose)]),
        }
        Ok(())
    }

    /// Each moving transform's series in time order.
    fn sort(&mut self) {
        for (_, edge) in self.edges.values_mut() {
            if let Edge::Moving(v) = edge {
                v.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
        }
    }

    /// The frames from `frame` up to the root.
    fn ancestors<'a>(&'a self, mut frame: &'a str) -> Vec<&'a str> {
        let mut out = vec![frame];
        while let Some((parent, _)) = self.edges.get(frame) {
            if out.contains(&parent.as_str()) {
                break; // a loop in a corrupt tree
            }
            out.push(parent);
            frame = parent;
        }
        out
    }

    /// `ancestor_from_frame` at `t`: the edges from `frame` up to `ancestor` composed.
    fn chain(&self, frame: &str, ancestor: &str, t: f64) -> Pose3 {
        let mut pose = Pose3::IDENTITY;
        let mut f = frame;
        while f != ancestor {
            let Some((parent, edge)) = self.edges.get(f) else {
                break;
            };
            pose = edge_at(edge, t).compose(pose);
            f = parent;
        }
        pose
    }

    fn trajectory(&self, parent: &str, child: &str) -> std::result::Result<Vec<Entry>, String> {
        let (parent, child) = (
            parent.trim_start_matches('/'),
            child.trim_start_matches('/'),
        );
        let up_child = self.ancestors(child);
        let up_parent = self.ancestors(parent);
        let Some(&common) = up_child.iter().find(|f| up_parent.contains(f)) else {
            let mut frames: Vec<&String> = self.edges.keys().collect();
            frames.sort();
            return Err(format!(
                "frames {parent} and {child} are not connected in the TF tree (its child \
                 frames: {})",
                frames
                    .iter()
                    .map(|s| s.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        };
        let on_chain = |f: &&&str| **f != common;
        let moving: Vec<&Vec<(f64, Pose3)>> = up_child
            .iter()
            .take_while(on_chain)
            .chain(up_parent.iter().take_while(on_chain))
            .filter_map(|f| match self.edges.get(*f) {
                Some((_, Edge::Moving(v))) if !v.is_empty() => Some(v),
                _ => None,
            })
            .collect();
        let mut stamps: Vec<f64> = if moving.is_empty() {
            vec![0.0]
        } else {
            let lo = moving
                .iter()
                .map(|v| v[0].0)
                .fold(f64::NEG_INFINITY, f64::max);
            let hi = moving
                .iter()
                .map(|v| v[v.len() - 1].0)
                .fold(f64::INFINITY, f64::min);
            moving
                .iter()
                .flat_map(|v| v.iter().map(|s| s.0))
                .filter(|&t| lo <= t && t <= hi)
                .collect()
        };
        stamps.sort_by(f64::total_cmp);
        stamps.dedup();
        if stamps.is_empty() {
            return Err("the moving transforms of the chain never overlap in time".to_owned());
        }
        Ok(stamps
            .into_iter()
            .map(|t| {
                let common_from_child = self.chain(child, common, t);
                let common_from_parent = self.chain(parent, common, t);
                Entry::new(
                    common_from_parent.inverse().compose(common_from_child),
                    Some(t),
                )
            })
            .collect())
    }
}

/// A transform at `t`: the published one, or tf2's interpolation between the two around
/// it (clamped to the first and last).
fn edge_at(edge: &Edge, t: f64) -> Pose3 {
    match edge {
        Edge::Static(p) => *p,
        Edge::Moving(v) => {
            let i = v.partition_point(|s| s.0 < t);
            if i < v.len() && v[i].0 == t {
                return v[i].1;
            }
            if i == 0 {
                return v[0].1;
            }
            if i == v.len() {
                return v[v.len() - 1].1;
            }
            let ((t0, a), (t1, b)) = (v[i - 1], v[i]);
            let f = (t - t0) / (t1 - t0);
            let (ta, tb) = (a.translation(), b.translation());
            Pose3::from_parts(a.rotation().slerp(b.rotation(), f), ta + (tb - ta) * f)
        }
    }
}

/// Reads the trajectory `topic` of the bag at `path`.
///
/// # Errors
/// As [`open`] and [`Bag::trajectory`].
pub fn read_bag_trajectory(path: &Path, topic: &str) -> Result<Trajectory> {
    open(path)?.trajectory(topic)
}

/// A stamp in seconds as ROS time: whole seconds and nanoseconds (rounded).
#[must_use]
pub fn ros_time(t: f64) -> (i64, u32) {
    let sec = t.floor();
    let mut ns = ((t - sec) * 1e9).round();
    let mut sec = sec as i64;
    if ns >= 1e9 {
        sec += 1;
        ns -= 1e9;
    }
    (sec, ns as u32)
}

/// The storage of a ROS 2 bag written by [`write_bag`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Ros2Storage {
    /// SQLite 3 (`.db3`), rosbag2's default up to ROS 2 Humble.
    #[default]
    Sqlite,
    /// MCAP, the default from ROS 2 Iron on.
    Mcap,
}

/// Writes `traj` as `geometry_msgs/PoseStamped` messages on `topic` (header stamps from
/// the trajectory's, `frame_id` as given): a ROS 1 bag if `path` ends in `.bag`, a lone
/// MCAP file if in `.mcap`, else a ROS 2 bag directory (`metadata.yaml` and one storage
/// file of `storage`). The file (or directory) must not exist yet.
///
/// # Errors
/// [`Error::Invalid`] for a trajectory without timestamps or an existing path;
/// [`Error::Io`] if it cannot be written.
pub fn write_bag(
    path: &Path,
    traj: &Trajectory,
    topic: &str,
    frame_id: &str,
    storage: Ros2Storage,
) -> Result<usize> {
    let stamps = traj.stamps().ok_or_else(|| {
        Error::Invalid(format!(
            "{} has no timestamps, which a bag needs",
            traj.name
        ))
    })?;
    if path.exists() {
        return Err(Error::Invalid(format!(
            "{} exists already; a bag is not overwritten",
            path.display()
        )));
    }
    let ext = path.extension().and_then(|e| e.to_str());
    let ros1 = ext == Some("bag");
    let mut messages = Vec::with_capacity(traj.len());
    for (i, (e, &t)) in traj.entries.iter().zip(&stamps).enumerate() {
        let (sec, nanosec) = ros_time(t);
        // A quaternion as read is written as read (a bag of a TUM file has its numbers).
        let rotation = if traj.rotation_repr == Representation::Quat {
            [
                e.raw_rotation[0],
                e.raw_rotation[1],
                e.raw_rotation[2],
                e.raw_rotation[3],
            ]
        } else {
            e.pose.rotation().to_array()
        };
        let p = StampedPose {
            sec,
            nanosec,
            frame_id: frame_id.to_owned(),
            child_frame_id: None,
            translation: e.pose.translation().to_array(),
            rotation,
        };
        let log_time = u64::try_from(sec).unwrap_or(0) * 1_000_000_000 + u64::from(nanosec);
        messages.push((
            log_time,
            encode_pose_stamped(&p, u32::try_from(i).unwrap_or(u32::MAX), ros1),
        ));
    }
    let io = |what: &Path| {
        let what = what.display().to_string();
        move |e: std::io::Error| Error::io(format!("cannot write {what}"), e)
    };
    let text = |e: String| Error::Invalid(format!("cannot write {}: {e}", path.display()));
    if ros1 {
        let bytes = ros1::write(&[ros1::TopicToWrite {
            topic,
            msgtype: "geometry_msgs/PoseStamped",
            md5sum: messages::ROS1_POSE_STAMPED_MD5,
            definition: messages::ROS1_POSE_STAMPED_DEFINITION,
            messages: &messages,
        }]);
        std::fs::write(path, bytes).map_err(io(path))?;
        return Ok(messages.len());
    }
    let info = rosbag2::Topic {
        name: topic,
        msgtype: "geometry_msgs/msg/PoseStamped",
        hash: messages::ROS2_POSE_STAMPED_HASH,
        definition: messages::ROS2_POSE_STAMPED_DEFINITION,
    };
    if ext == Some("mcap") {
        let bytes = rosbag2::write_mcap(&info, &messages).map_err(text)?;
        std::fs::write(path, bytes).map_err(io(path))?;
        return Ok(messages.len());
    }
    std::fs::create_dir(path).map_err(io(path))?;
    let stem = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("bag")
        .to_owned();
    let (identifier, file) = match storage {
        Ros2Storage::Sqlite => ("sqlite3", format!("{stem}_0.db3")),
        Ros2Storage::Mcap => ("mcap", format!("{stem}_0.mcap")),
    };
    let storage_path = path.join(&file);
    match storage {
        Ros2Storage::Sqlite => {
            rosbag2::write_sqlite(&storage_path, &info, &messages).map_err(text)?
        }
        Ros2Storage::Mcap => {
            let bytes = rosbag2::write_mcap(&info, &messages).map_err(text)?;
            std::fs::write(&storage_path, bytes).map_err(io(&storage_path))?;
        }
    }
    let meta = path.join("metadata.yaml");
    std::fs::write(
        &meta,
        rosbag2::metadata_yaml(identifier, &file, &info, &messages),
    )
    .map_err(io(&meta))?;
    Ok(messages.len())
}
