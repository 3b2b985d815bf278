//! ROS 1 bags, format 2.0 (ROS wiki "Bags/Format/2.0"): `#ROSBAG V2.0\n`, then records
//! of a header (length-prefixed `name=value` fields, `op` the record kind) and data.
//!
//! Reading walks every record in file order: chunks (uncompressed, `lz4` frames or `bz2`)
//! are unpacked and their connection and message records read; the index records are
//! skipped. Writing produces an indexed bag (bag header at 4096 bytes, one uncompressed
//! chunk, index data, then the connection and chunk-info records the index points at), as
//! `rosbag` and rosbags read.

use super::{BagMessage, Connection};
use std::collections::BTreeMap;
use std::io::Read;

const MAGIC: &[u8] = b"#ROSBAG V2.0\n";
const OP_MESSAGE: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_INDEX: u8 = 0x04;
const OP_CHUNK: u8 = 0x05;
const OP_CHUNK_INFO: u8 = 0x06;
const OP_CONNECTION: u8 = 0x07;

/// True if `bytes` start like a ROS 1 bag.
#[must_use]
pub fn is_ros1(bytes: &[u8]) -> bool {
    bytes.starts_with(MAGIC)
}

/// A record: its header fields and data.
struct Record<'a> {
    fields: BTreeMap<&'a str, &'a [u8]>,
    data: &'a [u8],
}

fn u32_at(b: &[u8], pos: usize) -> Option<u32> {
    Some(u32::from_le_bytes(b.get(pos..pos + 4)?.try_into().ok()?))
}

/// The records of `bytes` (a bag's body or a chunk's contents), in order.
fn records(bytes: &[u8]) -> Result<Vec<Record<'_>>, String> {
    let mut out = Vec::new();
    let mut pos = 0;
    while pos < bytes.len() {
        let bad = |what: &str| format!("record at byte {pos}: {what}");
        let header_len = u32_at(bytes, pos).ok_or_else(|| bad("truncated header length"))? as usize;
        let header = bytes
            .get(pos + 4..pos + 4 + header_len)
            .ok_or_else(|| bad("truncated header"))?;
        let data_pos = pos + 4 + header_len;
        let data_len =
            u32_at(bytes, data_pos).ok_or_else(|| bad("truncated data length"))? as usize;
        let data = bytes
            .get(data_pos + 4..data_pos + 4 + data_len)
            .ok_or_else(|| bad("truncated data"))?;
        out.push(Record {
            fields: fields(header).map_err(|e| bad(&e))?,
            data,
        });
        pos = data_pos + 4 + data_len;
    }
    Ok(out)
}

/// The `name=value` fields of a record header (or a connection's data).
fn fields(mut b: &[u8]) -> Result<BTreeMap<&str, &[u8]>, String> {
    let mut out = BTreeMap::new();
    while !b.is_empty() {
        let n = u32_at(b, 0).ok_or("truncated field length")? as usize;
        let field = b.get(4..4 + n).ok_or("truncated field")?;
        let eq = field
            .iter()
            .position(|&c| c == b'=')
            .ok_or("a field without '='")?;
        let name = std::str::from_utf8(&field[..eq]).map_err(|_| "a field name is not UTF-8")?;
        out.insert(name, &field[eq + 1..]);
        b = &b[4 + n..];
    }
    Ok(out)
}

fn text<'a>(r: &BTreeMap<&str, &'a [u8]>, name: &str) -> Result<&'a str, String> {
    let v = r.get(name).ok_or_else(|| format!("no '{name}' field"))?;
    std::str::from_utf8(v).map_err(|_| format!("the '{name}' field is not UTF-8"))
}

fn op(r: &Record<'_>) -> Option<u8> {
    r.fields.get("op").and_then(|v| v.first()).copied()
}

/// Every connection and message of a ROS 1 bag, messages in file order.
///
/// # Errors
/// A message saying what is wrong with the file.
pub fn read(bytes: &[u8]) -> Result<(Vec<Connection>, Vec<BagMessage>), String> {
    if !is_ros1(bytes) {
        return Err("not a ROS 1 bag (no '#ROSBAG V2.0' line)".to_owned());
    }
    let mut connections: BTreeMap<u32, Connection> = BTreeMap::new();
    let mut messages = Vec::new();
    let mut visit =
        |r: &Record<'_>, connections: &mut BTreeMap<u32, Connection>| -> Result<(), String> {
            match op(r) {
                Some(OP_CONNECTION) => {
                    let id = u32::from_le_bytes(
                        r.fields
                            .get("conn")
                            .and_then(|v| (*v).try_into().ok())
                            .ok_or("a connection without id")?,
                    );
                    let topic = text(&r.fields, "topic")?.to_owned();
                    let data = fields(r.data)?;
                    connections.entry(id).or_insert(Connection {
                        id,
                        topic,
                        msgtype: text(&data, "type")?.to_owned(),
                        md5sum: text(&data, "md5sum").unwrap_or("").to_owned(),
                    });
                }
                Some(OP_MESSAGE) => {
                    let id = u32::from_le_bytes(
                        r.fields
                            .get("conn")
                            .and_then(|v| (*v).try_into().ok())
                            .ok_or("a message without a connection")?,
                    );
                    let time: [u8; 8] = r
                        .fields
                        .get("time")
                        .and_then(|v| (*v).try_into().ok())
                        .ok_or("a message without time")?;
                    let sec = u64::from(u32::from_le_bytes([time[0], time[1], time[2], time[3]]));
                    let nsec = u64::from(u32::from_le_bytes([time[4], time[5], time[6], time[7]]));
                    messages.push(BagMessage {
                        connection: id,
                        log_time: sec * 1_000_000_000 + nsec,
                        data: r.data.to_vec(),
                    });
                }
                _ => {}
            }
            Ok(())
        };
    for r in records(&bytes[MAGIC.len()..])? {
        match op(&r) {
            Some(OP_CHUNK) => {
                let compression = text(&r.fields, "compression")?;
                let size = r
                    .fields
                    .get("size")
                    .and_then(|v| (*v).try_into().ok())
                    .map(u32::from_le_bytes)
                    .unwrap_or(0) as usize;
                let unpacked = unpack(compression, r.data, size)?;
                for inner in records(&unpacked)? {
                    visit(&inner, &mut connections)?;
                }
            }
            Some(OP_CONNECTION | OP_MESSAGE) => visit(&r, &mut connections)?,
            _ => {}
        }
    }
    Ok((connections.into_values().collect(), messages))
}

fn unpack(compression: &str, data: &[u8], size: usize) -> Result<Vec<u8>, String> {
    let mut out = Vec::with_capacity(size);
    match compression {
        "none" => out.extend_from_slice(data),
        "lz4" => {
            lz4_flex::frame::FrameDecoder::new(data)
                .read_to_end(&mut out)
                .map_err(|e| format!("an lz4 chunk does not unpack: {e}"))?;
        }
        "bz2" => {
            bzip2::read::BzDecoder::new(data)
                .read_to_end(&mut out)
                .map_err(|e| format!("a bz2 chunk does not unpack: {e}"))?;
        }
        other => {
            return Err(format!(
                "a chunk compressed with '{other}' (expected none, lz4 or bz2)"
            ))
        }
    }
    if out.len() != size {
        return Err(format!(
            "a chunk unpacked to {} bytes, its header says {size}",
            out.len()
        ));
    }
    Ok(out)
}

/// Appends a record of `fields` and `data` to `out`.
fn push_record(out: &mut Vec<u8>, fields: &[(&str, &[u8])], data: &[u8]) {
    let header = encode_fields(fields);
    out.extend_from_slice(&len32(header.len()));
    out.extend_from_slice(&header);
    out.extend_from_slice(&len32(data.len()));
    out.extend_from_slice(data);
}

fn len32(n: usize) -> [u8; 4] {
    u32::try_from(n).unwrap_or(u32::MAX).to_le_bytes()
}

fn encode_fields(fields: &[(&str, &[u8])]) -> Vec<u8> {
    let mut out = Vec::new();
    for (name, value) in fields {
        out.extend_from_slice(&len32(name.len() + 1 + value.len()));
        out.extend_from_slice(name.as_bytes());
        out.push(b'=');
        out.extend_from_slice(value);
    }
    out
}

fn time_bytes(ns: u64) -> [u8; 8] {
    let sec = u32::try_from(ns / 1_000_000_000).unwrap_or(u32::MAX);
    let nsec = (ns % 1_000_000_000) as u32;
    let mut b = [0; 8];
    b[..4].copy_from_slice(&sec.to_le_bytes());
    b[4..].copy_from_slice(&nsec.to_le_bytes());
    b
}

/// One topic to write: its name, ROS 1 type, MD5 sum and definition, and its messages
/// `(log time in ns, serialised data)` in time order.
pub struct TopicToWrite<'a> {
    /// The topic.
    pub topic: &'a str,
    /// The ROS 1 type (`geometry_msgs/PoseStamped`).
    pub msgtype: &'a str,
    /// Its MD5 sum.
    pub md5sum: &'a str,
    /// Its full definition.
    pub definition: &'a str,
    /// The messages.
    pub messages: &'a [(u64, Vec<u8>)],
}

/// An indexed ROS 1 bag of `topics` (one chunk, uncompressed).
#[must_use]
pub fn write(topics: &[TopicToWrite<'_>]) -> Vec<u8> {
    let conn_record = |out: &mut Vec<u8>, id: u32, t: &TopicToWrite<'_>| {
        let data = encode_fields(&[
            ("topic", t.topic.as_bytes()),
            ("type", t.msgtype.as_bytes()),
            ("md5sum", t.md5sum.as_bytes()),
            ("message_definition", t.definition.as_bytes()),
        ]);
        push_record(
            out,
            &[
                ("op", &[OP_CONNECTION]),
                ("conn", &id.to_le_bytes()),
                ("topic", t.topic.as_bytes()),
            ],
            &data,
        );
    };
    // The chunk's contents, and where each message record starts in it.
    let mut chunk = Vec::new();
    let mut offsets: Vec<Vec<(u64, u32)>> = Vec::new();
    let (mut start, mut end) = (u64::MAX, 0);
    for (id, t) in topics.iter().enumerate() {
        let id = u32::try_from(id).unwrap_or(u32::MAX);
        conn_record(&mut chunk, id, t);
        let mut own = Vec::new();
        for (time, data) in t.messages {
            own.push((*time, u32::try_from(chunk.len()).unwrap_or(u32::MAX)));
            push_record(
                &mut chunk,
                &[
                    ("op", &[OP_MESSAGE]),
                    ("conn", &id.to_le_bytes()),
                    ("time", &time_bytes(*time)),
                ],
                data,
            );
            start = start.min(*time);
            end = end.max(*time);
        }
        offsets.push(own);
    }
    if start == u64::MAX {
        start = 0;
    }
    let mut out = MAGIC.to_vec();
    let header_pos = out.len();
    // The bag header is rewritten once the index position is known: 4096 bytes in all.
    let bag_header = |index_pos: u64, conns: u32| {
        let fields = encode_fields(&[
            ("op", &[OP_BAG_HEADER]),
            ("index_pos", &index_pos.to_le_bytes()),
            ("conn_count", &conns.to_le_bytes()),
            ("chunk_count", &1u32.to_le_bytes()),
        ]);
        let mut rec = Vec::new();
        rec.extend_from_slice(&len32(fields.len()));
        rec.extend_from_slice(&fields);
        let pad = 4096 - rec.len() - 4;
        rec.extend_from_slice(&len32(pad));
        rec.extend(std::iter::repeat_n(b' ', pad));
        rec
    };
    let conns = u32::try_from(topics.len()).unwrap_or(u32::MAX);
    out.extend(bag_header(0, conns));
    let chunk_pos = out.len() as u64;
    push_record(
        &mut out,
        &[
            ("op", &[OP_CHUNK]),
            ("compression", b"none"),
            ("size", &len32(chunk.len())),
        ],
        &chunk,
    );
    for (id, own) in offsets.iter().enumerate() {
        let id = u32::try_from(id).unwrap_or(u32::MAX);
        let mut data = Vec::new();
        for (time, offset) in own {
            data.extend_from_slice(&time_bytes(*time));
            data.extend_from_slice(&offset.to_le_bytes());
        }
        push_record(
            &mut out,
            &[
                ("op", &[OP_INDEX]),
                ("ver", &1u32.to_le_bytes()),
                ("conn", &id.to_le_bytes()),
                ("count", &len32(own.len())),
            ],
            &data,
        );
    }
    let index_pos = out.len() as u64;
    for (id, t) in topics.iter().enumerate() {
        conn_record(&mut out, u32::try_from(id).unwrap_or(u32::MAX), t);
    }
    let mut counts = Vec::new();
    for (id, own) in offsets.iter().enumerate() {
        counts.extend_from_slice(&u32::try_from(id).unwrap_or(u32::MAX).to_le_bytes());
        counts.extend_from_slice(&len32(own.len()));
    }
    push_record(
        &mut out,
        &[
            ("op", &[OP_CHUNK_INFO]),
            ("ver", &1u32.to_le_bytes()),
            ("chunk_pos", &chunk_pos.to_le_bytes()),
            ("start_time", &time_bytes(start)),
            ("end_time", &time_bytes(end)),
            ("count", &conns.to_le_bytes()),
        ],
        &counts,
    );
    let header = bag_header(index_pos, conns);
    out[header_pos..header_pos + header.len()].copy_from_slice(&header);
    out
}
