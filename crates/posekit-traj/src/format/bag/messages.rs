//! The few ROS messages trajectories come in, decoded from (and `PoseStamped` encoded to)
//! ROS 1 serialisation and ROS 2's CDR.
//!
//! | message | fields read |
//! |---|---|
//! | `geometry_msgs/PoseStamped` | header, pose |
//! | `geometry_msgs/PoseWithCovarianceStamped` | header, pose.pose |
//! | `geometry_msgs/TransformStamped` | header, child_frame_id, transform |
//! | `nav_msgs/Odometry` | header, child_frame_id, pose.pose |
//! | `tf2_msgs/TFMessage` | transforms[] (each a `TransformStamped`) |
//!
//! ROS 1: little endian, no padding, `time` as two `uint32`, strings as `uint32` length
//! and bytes, `std_msgs/Header` with a leading `uint32 seq`. ROS 2 (CDR, OMG DDS-XTypes
//! 1.3 §7.4 "XCDR1"): a 4-byte encapsulation header (`00 01` little, `00 00` big endian),
//! then each primitive aligned to its size from the end of that header, strings with their
//! terminating NUL counted, `builtin_interfaces/Time` as `int32 sec, uint32 nanosec`.

/// A message type this module reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MessageType {
    /// `geometry_msgs/PoseStamped`.
    PoseStamped,
    /// `geometry_msgs/PoseWithCovarianceStamped`.
    PoseWithCovarianceStamped,
    /// `geometry_msgs/TransformStamped`.
    TransformStamped,
    /// `nav_msgs/Odometry`.
    Odometry,
    /// `tf2_msgs/TFMessage`.
    TfMessage,
}

impl MessageType {
    /// The type of a ROS 1 (`pkg/Type`) or ROS 2 (`pkg/msg/Type`) name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Self> {
        Some(match name.replace("/msg/", "/").as_str() {
            "geometry_msgs/PoseStamped" => Self::PoseStamped,
            "geometry_msgs/PoseWithCovarianceStamped" => Self::PoseWithCovarianceStamped,
            "geometry_msgs/TransformStamped" => Self::TransformStamped,
            "nav_msgs/Odometry" => Self::Odometry,
            "tf2_msgs/TFMessage" => Self::TfMessage,
            _ => return None,
        })
    }
}

/// The names of the message types read, for messages.
pub const SUPPORTED: &str = "geometry_msgs/PoseStamped, PoseWithCovarianceStamped, \
                             TransformStamped, nav_msgs/Odometry, tf2_msgs/TFMessage";

/// A stamped pose or transform from a message.
#[derive(Clone, Debug, PartialEq)]
pub struct StampedPose {
    /// `header.stamp.sec`.
    pub sec: i64,
    /// `header.stamp.nanosec`.
    pub nanosec: u32,
    /// `header.frame_id`.
    pub frame_id: String,
    /// `child_frame_id` (transforms and odometry).
    pub child_frame_id: Option<String>,
    /// The position or translation.
    pub translation: [f64; 3],
    /// The orientation or rotation, `[x, y, z, w]`.
    pub rotation: [f64; 4],
}

impl StampedPose {
    /// The stamp in seconds, as evo computes it: `sec + nanosec * 1e-9`.
    #[must_use]
    pub fn seconds(&self) -> f64 {
        self.sec as f64 + f64::from(self.nanosec) * 1e-9
    }
}

/// Why a message could not be decoded.
pub type DecodeError = String;

/// A cursor over serialised bytes.
struct Reader<'a> {
    buf: &'a [u8],
    pos: usize,
    /// CDR: where alignment is counted from; `None` for ROS 1 (no alignment).
    origin: Option<usize>,
    little: bool,
}

impl<'a> Reader<'a> {
    fn ros1(buf: &'a [u8]) -> Self {
        Self {
            buf,
            pos: 0,
            origin: None,
            little: true,
        }
    }

    fn cdr(buf: &'a [u8]) -> Result<Self, DecodeError> {
        let little = match buf.get(..2) {
            Some([0x00, 0x01]) => true,
            Some([0x00, 0x00]) => false,
            Some(h) => {
                return Err(format!(
                    "unknown CDR encapsulation {:02x}{:02x}",
                    h[0], h[1]
                ))
            }
            None => return Err("a message shorter than its CDR header".to_owned()),
        };
        Ok(Self {
            buf,
            pos: 4,
            origin: Some(4),
            little,
        })
    }

    fn take(&mut self, n: usize, align: usize) -> Result<&'a [u8], DecodeError> {
        if let Some(origin) = self.origin {
            let off = (self.pos - origin) % align;
            if off != 0 {
                self.pos += align - off;
            }
        }
        let end = self
            .pos
            .checked_add(n)
            .filter(|&e| e <= self.buf.len())
            .ok_or_else(|| {
                format!(
                    "the message ends early ({} bytes, {} more needed at byte {})",
                    self.buf.len(),
                    n,
                    self.pos
                )
            })?;
        let bytes = &self.buf[self.pos..end];
        self.pos = end;
        Ok(bytes)
    }

    fn u32(&mut self) -> Result<u32, DecodeError> {
        let b: [u8; 4] = self
            .take(4, 4)?
            .try_into()
            .map_err(|_| "4 bytes".to_owned())?;
        Ok(if self.little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        })
    }

    fn i32(&mut self) -> Result<i32, DecodeError> {
        let b: [u8; 4] = self
            .take(4, 4)?
            .try_into()
            .map_err(|_| "4 bytes".to_owned())?;
        Ok(if self.little {
            i32::from_le_bytes(b)
        } else {
            i32::from_be_bytes(b)
        })
    }

    fn f64(&mut self) -> Result<f64, DecodeError> {
        let b: [u8; 8] = self
            .take(8, 8)?
            .try_into()
            .map_err(|_| "8 bytes".to_owned())?;
        Ok(if self.little {
            f64::from_le_bytes(b)
        } else {
            f64::from_be_bytes(b)
        })
    }

    fn string(&mut self) -> Result<String, DecodeError> {
        let n = self.u32()? as usize;
        let bytes = self.take(n, 1)?;
        // CDR counts the terminating NUL; ROS 1 has none.
        let bytes = if self.origin.is_some() {
            bytes.strip_suffix(&[0]).unwrap_or(bytes)
        } else {
            bytes
        };
        String::from_utf8(bytes.to_vec()).map_err(|_| "a string is not UTF-8".to_owned())
    }

    /// `std_msgs/Header`: (sec, nanosec, frame_id).
    fn header(&mut self) -> Result<(i64, u32, String), DecodeError> {
        if self.origin.is_none() {
            let _seq = self.u32()?;
            let sec = self.u32()?;
            let nsec = self.u32()?;
            Ok((i64::from(sec), nsec, self.string()?))
        } else {
            let sec = self.i32()?;
            let nanosec = self.u32()?;
            Ok((i64::from(sec), nanosec, self.string()?))
        }
    }

    /// Seven doubles: a position or translation, then a quaternion `x, y, z, w`.
    fn pose(&mut self) -> Result<([f64; 3], [f64; 4]), DecodeError> {
        let t = [self.f64()?, self.f64()?, self.f64()?];
        let q = [self.f64()?, self.f64()?, self.f64()?, self.f64()?];
        Ok((t, q))
    }

    fn transform_stamped(&mut self) -> Result<StampedPose, DecodeError> {
        let (sec, nanosec, frame_id) = self.header()?;
        let child = self.string()?;
        let (translation, rotation) = self.pose()?;
        Ok(StampedPose {
            sec,
            nanosec,
            frame_id,
            child_frame_id: Some(child),
            translation,
            rotation,
        })
    }
}

/// Decodes a message of type `ty` (ROS 1 serialisation if `ros1`, else CDR) into its
/// stamped poses (one, or a `TFMessage`'s transforms).
///
/// # Errors
/// A message that ends early, an unknown CDR encapsulation, a string that is not UTF-8.
pub fn decode(ty: MessageType, data: &[u8], ros1: bool) -> Result<Vec<StampedPose>, DecodeError> {
    let mut r = if ros1 {
        Reader::ros1(data)
    } else {
        Reader::cdr(data)?
    };
    Ok(match ty {
        MessageType::PoseStamped | MessageType::PoseWithCovarianceStamped => {
            let (sec, nanosec, frame_id) = r.header()?;
            let (translation, rotation) = r.pose()?;
            vec![StampedPose {
                sec,
                nanosec,
                frame_id,
                child_frame_id: None,
                translation,
                rotation,
            }]
        }
        MessageType::Odometry => {
            let (sec, nanosec, frame_id) = r.header()?;
            let child = r.string()?;
            let (translation, rotation) = r.pose()?;
            vec![StampedPose {
                sec,
                nanosec,
                frame_id,
                child_frame_id: Some(child),
                translation,
                rotation,
            }]
        }
        MessageType::TransformStamped => vec![r.transform_stamped()?],
        MessageType::TfMessage => {
            let n = r.u32()? as usize;
            // Each transform has at least 60 bytes: a count beyond that is corrupt.
            if n > data.len() / 60 + 1 {
                return Err(format!(
                    "a TFMessage of {n} transforms in {} bytes",
                    data.len()
                ));
            }
            (0..n)
                .map(|_| r.transform_stamped())
                .collect::<Result<_, _>>()?
        }
    })
}

/// The ROS 1 definition of `geometry_msgs/PoseStamped` (as `gendeps --cat` prints it,
/// the connection header's `message_definition`).
pub const ROS1_POSE_STAMPED_DEFINITION: &str = "std_msgs/Header header\n\
geometry_msgs/Pose pose\n\
================================================================================\n\
MSG: std_msgs/Header\n\
uint32 seq\n\
time stamp\n\
string frame_id\n\
================================================================================\n\
MSG: geometry_msgs/Pose\n\
geometry_msgs/Point position\n\
geometry_msgs/Quaternion orientation\n\
================================================================================\n\
MSG: geometry_msgs/Point\n\
float64 x\n\
float64 y\n\
float64 z\n\
================================================================================\n\
MSG: geometry_msgs/Quaternion\n\
float64 x\n\
float64 y\n\
float64 z\n\
float64 w\n";

/// The MD5 sum ROS 1 gives `geometry_msgs/PoseStamped`.
pub const ROS1_POSE_STAMPED_MD5: &str = "d3812c3cbc69362b77dc0b19b345f8f5";

/// The ROS 2 definition of `geometry_msgs/msg/PoseStamped` (an MCAP `ros2msg` schema,
/// with fully qualified type names as rosbags writes it).
pub const ROS2_POSE_STAMPED_DEFINITION: &str = "std_msgs/Header header\n\
geometry_msgs/Pose pose\n\
================================================================================\n\
MSG: std_msgs/Header\n\
builtin_interfaces/Time stamp\n\
string frame_id\n\
================================================================================\n\
MSG: builtin_interfaces/Time\n\
int32 sec\n\
uint32 nanosec\n\
================================================================================\n\
MSG: geometry_msgs/Pose\n\
geometry_msgs/Point position\n\
geometry_msgs/Quaternion orientation\n\
================================================================================\n\
MSG: geometry_msgs/Point\n\
float64 x\n\
float64 y\n\
float64 z\n\
================================================================================\n\
MSG: geometry_msgs/Quaternion\n\
float64 x\n\
float64 y\n\
float64 z\n\
float64 w\n";

/// ROS 2's type description hash of `geometry_msgs/msg/PoseStamped` (REP 2011).
pub const ROS2_POSE_STAMPED_HASH: &str =
    "RIHS01_10f3786d7d40fd2b54367835614bff85d4ad3b5dab62bf8bca0cc232d73b4cd8";

/// A `geometry_msgs/PoseStamped`, serialised for ROS 1 (`seq` as given) or as
/// little-endian CDR.
#[must_use]
pub fn encode_pose_stamped(p: &StampedPose, seq: u32, ros1: bool) -> Vec<u8> {
    let mut out = Vec::with_capacity(96 + p.frame_id.len());
    let align = |out: &mut Vec<u8>, n: usize| {
        if !ros1 {
            while !(out.len() - 4).is_multiple_of(n) {
                out.push(0);
            }
        }
    };
    if ros1 {
        out.extend_from_slice(&seq.to_le_bytes());
        // ROS 1 time is unsigned; stamps before 1970 are not representable there.
        out.extend_from_slice(
            &u32::try_from(p.sec.max(0))
                .unwrap_or(u32::MAX)
                .to_le_bytes(),
        );
        out.extend_from_slice(&p.nanosec.to_le_bytes());
        out.extend_from_slice(
            &u32::try_from(p.frame_id.len())
                .unwrap_or(u32::MAX)
                .to_le_bytes(),
        );
        out.extend_from_slice(p.frame_id.as_bytes());
    } else {
        out.extend_from_slice(&[0x00, 0x01, 0x00, 0x00]);
        let sec = i32::try_from(p.sec).unwrap_or(if p.sec < 0 { i32::MIN } else { i32::MAX });
        out.extend_from_slice(&sec.to_le_bytes());
        out.extend_from_slice(&p.nanosec.to_le_bytes());
        out.extend_from_slice(
            &u32::try_from(p.frame_id.len() + 1)
                .unwrap_or(u32::MAX)
                .to_le_bytes(),
        );
        out.extend_from_slice(p.frame_id.as_bytes());
        out.push(0);
    }
    align(&mut out, 8);
    for v in p.translation.iter().chain(&p.rotation) {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose() -> StampedPose {
        StampedPose {
            sec: 1_311_868_164,
            nanosec: 363_181_000,
            frame_id: "world".to_owned(),
            child_frame_id: None,
            translation: [1.0, -2.0, 3.5],
            rotation: [0.0, 0.0, 0.6, 0.8],
        }
    }

    #[test]
    fn pose_stamped_round_trips_in_both_encodings() {
        for ros1 in [true, false] {
            let bytes = encode_pose_stamped(&pose(), 7, ros1);
            let back = decode(MessageType::PoseStamped, &bytes, ros1).unwrap();
            assert_eq!(back, [pose()]);
        }
        // CDR: header (4) + sec, nanosec (8) + string "world\0" with its length (10) = 22,
        // padded to 24 (8-aligned from byte 4: 20 bytes of payload → 24), then 56.
        assert_eq!(
            encode_pose_stamped(&pose(), 0, false).len(),
            4 + 20 + 4 + 56
        );
        // ROS 1: seq, secs, nsecs (12) + length and "world" (9) + 56, no padding.
        assert_eq!(encode_pose_stamped(&pose(), 0, true).len(), 12 + 9 + 56);
    }

    #[test]
    fn big_endian_cdr_and_short_messages() {
        let mut be = vec![0x00, 0x00, 0x00, 0x00];
        be.extend_from_slice(&5i32.to_be_bytes());
        be.extend_from_slice(&6u32.to_be_bytes());
        be.extend_from_slice(&2u32.to_be_bytes());
        be.extend_from_slice(b"a\0");
        be.extend_from_slice(&[0; 2]); // 14 payload bytes so far: padded to 16
        for v in [1.0f64, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0] {
            be.extend_from_slice(&v.to_be_bytes());
        }
        let p = decode(MessageType::PoseStamped, &be, false).unwrap();
        assert_eq!(
            (p[0].sec, p[0].nanosec, p[0].frame_id.as_str()),
            (5, 6, "a")
        );
        assert_eq!(p[0].translation, [1.0, 2.0, 3.0]);
        let e = decode(MessageType::PoseStamped, &be[..40], false).unwrap_err();
        assert!(e.contains("ends early"), "{e}");
        assert!(decode(MessageType::PoseStamped, &[1, 2, 3, 4], false).is_err());
        assert_eq!(
            MessageType::from_name("nav_msgs/msg/Odometry"),
            Some(MessageType::Odometry)
        );
        assert_eq!(MessageType::from_name("sensor_msgs/msg/Imu"), None);
    }
}
