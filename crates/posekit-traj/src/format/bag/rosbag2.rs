//! ROS 2 bags: a directory with `metadata.yaml` and its storage files, SQLite 3 (`.db3`,
//! the tables `topics` and `messages` of rosbag2's sqlite3 storage plugin) or MCAP
//! (`.mcap`, schemas `ros2msg`, messages `cdr`); a lone `.db3` or `.mcap` file is read as
//! well. Read with `rusqlite` (SQLite bundled) and the `mcap` crate.

use super::{BagMessage, Connection};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The storage files of a rosbag2 directory (`*.db3`, `*.mcap`, sorted), or the file.
///
/// # Errors
/// A message when the directory cannot be listed or holds no storage file.
pub fn storage_files(path: &Path) -> Result<Vec<PathBuf>, String> {
    if !path.is_dir() {
        return Ok(vec![path.to_path_buf()]);
    }
    let mut files: Vec<PathBuf> = std::fs::read_dir(path)
        .map_err(|e| format!("cannot list the bag directory: {e}"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| matches!(p.extension().and_then(|e| e.to_str()), Some("db3" | "mcap")))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err("a directory without .db3 or .mcap storage files (not a ROS 2 bag)".to_owned());
    }
    Ok(files)
}

/// Every connection (topic) and message of a rosbag2 SQLite file.
///
/// # Errors
/// A message when it is not such a database.
pub fn read_sqlite(
    path: &Path,
    first_id: u32,
) -> Result<(Vec<Connection>, Vec<BagMessage>), String> {
    let db =
        rusqlite::Connection::open_with_flags(path, rusqlite::OpenFlags::SQLITE_OPEN_READ_ONLY)
            .map_err(|e| format!("not an SQLite database: {e}"))?;
    let sql_error = |e: rusqlite::Error| format!("not a rosbag2 database: {e}");
    let mut ids = BTreeMap::new();
    let mut connections = Vec::new();
    {
        let mut st = db
            .prepare("SELECT id, name, type FROM topics ORDER BY id")
            .map_err(sql_error)?;
        let rows = st
            .query_map([], |r| {
                Ok((
                    r.get::<_, i64>(0)?,
                    r.get::<_, String>(1)?,
                    r.get::<_, String>(2)?,
                ))
            })
            .map_err(sql_error)?;
        for row in rows {
            let (db_id, topic, msgtype) = row.map_err(sql_error)?;
            let id = first_id + u32::try_from(connections.len()).unwrap_or(u32::MAX);
            ids.insert(db_id, id);
            connections.push(Connection {
                id,
                topic,
                msgtype,
                md5sum: String::new(),
            });
        }
    }
    let mut messages = Vec::new();
    let mut st = db
        .prepare("SELECT topic_id, timestamp, data FROM messages ORDER BY timestamp, id")
        .map_err(sql_error)?;
    let rows = st
        .query_map([], |r| {
            Ok((
                r.get::<_, i64>(0)?,
                r.get::<_, i64>(1)?,
                r.get::<_, Vec<u8>>(2)?,
            ))
        })
        .map_err(sql_error)?;
    for row in rows {
        let (topic_id, time, data) = row.map_err(sql_error)?;
        let Some(&connection) = ids.get(&topic_id) else {
            return Err(format!(
                "a message of topic id {topic_id}, which the topics table lacks"
            ));
        };
        messages.push(BagMessage {
            connection,
            log_time: u64::try_from(time).unwrap_or(0),
            data,
        });
    }
    Ok((connections, messages))
}

/// Every channel and message of an MCAP file.
///
/// # Errors
/// A message when it is not a valid MCAP file.
pub fn read_mcap(
    bytes: &[u8],
    first_id: u32,
) -> Result<(Vec<Connection>, Vec<BagMessage>), String> {
    let mut ids: BTreeMap<u16, u32> = BTreeMap::new();
    let mut connections = Vec::new();
    let mut messages = Vec::new();
    let stream = mcap::MessageStream::new(bytes).map_err(|e| format!("not an MCAP file: {e}"))?;
    for m in stream {
        let m = m.map_err(|e| format!("a bad MCAP record: {e}"))?;
        let ch = &m.channel;
        let id = *ids.entry(ch.id).or_insert_with(|| {
            let id = first_id + u32::try_from(connections.len()).unwrap_or(u32::MAX);
            connections.push(Connection {
                id,
                topic: ch.topic.clone(),
                msgtype: ch
                    .schema
                    .as_ref()
                    .map(|s| s.name.clone())
                    .unwrap_or_default(),
                md5sum: String::new(),
            });
            id
        });
        messages.push(BagMessage {
            connection: id,
            log_time: m.log_time,
            data: m.data.into_owned(),
        });
    }
    Ok((connections, messages))
}

/// The one topic of a bag posekit writes.
pub struct Topic<'a> {
    /// Its name.
    pub name: &'a str,
    /// The ROS 2 message type.
    pub msgtype: &'a str,
    /// Its type description hash.
    pub hash: &'a str,
    /// Its `ros2msg` definition.
    pub definition: &'a str,
}

/// The `metadata.yaml` of a rosbag2 (version 9) with one topic.
#[must_use]
pub fn metadata_yaml(
    storage: &str,
    file: &str,
    topic: &Topic<'_>,
    messages: &[(u64, Vec<u8>)],
) -> String {
    let start_ns = messages.first().map_or(0, |m| m.0);
    let end_ns = messages.iter().map(|m| m.0).max().unwrap_or(start_ns);
    let count = messages.len();
    let (topic, msgtype, hash) = (topic.name, topic.msgtype, topic.hash);
    let duration = end_ns.saturating_sub(start_ns);
    // Topic names are ROS names (letters, digits, '_' and '/'): no YAML quoting needed.
    format!(
        "rosbag2_bagfile_information:\n  version: 9\n  storage_identifier: {storage}\n  \
         duration:\n    nanoseconds: {duration}\n  starting_time:\n    \
         nanoseconds_since_epoch: {start_ns}\n  message_count: {count}\n  \
         topics_with_message_count:\n  - topic_metadata:\n      name: {topic}\n      \
         type: {msgtype}\n      serialization_format: cdr\n      offered_qos_profiles: []\n      \
         type_description_hash: {hash}\n    message_count: {count}\n  compression_format: ''\n  \
         compression_mode: ''\n  relative_file_paths:\n  - {file}\n  files:\n  - path: {file}\n    \
         starting_time:\n      nanoseconds_since_epoch: {start_ns}\n    duration:\n      \
         nanoseconds: {duration}\n    message_count: {count}\n  custom_data: null\n  ros_distro: posekit\n"
    )
}

/// Writes a rosbag2 SQLite file of one topic.
///
/// # Errors
/// SQLite's message.
pub fn write_sqlite(
    path: &Path,
    topic: &Topic<'_>,
    messages: &[(u64, Vec<u8>)],
) -> Result<(), String> {
    let (msgtype, hash, definition) = (topic.msgtype, topic.hash, topic.definition);
    let topic = topic.name;
    let mut db = rusqlite::Connection::open(path).map_err(|e| e.to_string())?;
    let tx = db.transaction().map_err(|e| e.to_string())?;
    tx.execute_batch(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
         INSERT INTO schema(schema_version, ros_distro) VALUES (4, 'posekit');
         CREATE TABLE metadata(id INTEGER PRIMARY KEY, metadata_version INTEGER NOT NULL,
                               metadata TEXT NOT NULL);
         CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
                             serialization_format TEXT NOT NULL,
                             offered_qos_profiles TEXT NOT NULL,
                             type_description_hash TEXT NOT NULL);
         CREATE TABLE message_definitions(id INTEGER PRIMARY KEY, topic_type TEXT NOT NULL,
                                          encoding TEXT NOT NULL,
                                          encoded_message_definition TEXT NOT NULL,
                                          type_description_hash TEXT NOT NULL);
         CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
                               timestamp INTEGER NOT NULL, data BLOB NOT NULL);
         CREATE INDEX timestamp_idx ON messages (timestamp ASC);",
    )
    .map_err(|e| e.to_string())?;
    tx.execute(
        "INSERT INTO topics(id, name, type, serialization_format, offered_qos_profiles, \
         type_description_hash) VALUES (1, ?1, ?2, 'cdr', '[]', ?3)",
        (topic, msgtype, hash),
    )
    .map_err(|e| e.to_string())?;
    tx.execute(
        "INSERT INTO message_definitions(id, topic_type, encoding, encoded_message_definition, \
         type_description_hash) VALUES (1, ?1, 'ros2msg', ?2, ?3)",
        (msgtype, definition, hash),
    )
    .map_err(|e| e.to_string())?;
    {
        let mut st = tx
            .prepare("INSERT INTO messages(topic_id, timestamp, data) VALUES (1, ?1, ?2)")
            .map_err(|e| e.to_string())?;
        for (time, data) in messages {
            st.execute((i64::try_from(*time).unwrap_or(i64::MAX), data))
                .map_err(|e| e.to_string())?;
        }
    }
    tx.commit().map_err(|e| e.to_string())
}

/// An MCAP file of one topic (`ros2msg` schema, `cdr` messages).
///
/// # Errors
/// The mcap crate's message.
pub fn write_mcap(topic: &Topic<'_>, messages: &[(u64, Vec<u8>)]) -> Result<Vec<u8>, String> {
    let (msgtype, definition) = (topic.msgtype, topic.definition);
    let topic = topic.name;
    let mut out = std::io::Cursor::new(Vec::new());
    {
        let mut w = mcap::WriteOptions::new()
            .profile("ros2")
            .library("posekit")
            .create(&mut out)
            .map_err(|e| e.to_string())?;
        let schema = w
            .add_schema(msgtype, "ros2msg", definition.as_bytes())
            .map_err(|e| e.to_string())?;
        let channel = w
            .add_channel(schema, topic, "cdr", &BTreeMap::new())
            .map_err(|e| e.to_string())?;
        for (seq, (time, data)) in messages.iter().enumerate() {
            let header = mcap::records::MessageHeader {
                channel_id: channel,
                sequence: u32::try_from(seq).unwrap_or(u32::MAX),
                log_time: *time,
                publish_time: *time,
            };
            w.write_to_known_channel(&header, data)
                .map_err(|e| e.to_string())?;
        }
        w.finish().map_err(|e| e.to_string())?;
    }
    Ok(out.into_inner())
}
