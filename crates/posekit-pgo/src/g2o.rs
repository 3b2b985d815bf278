//! g2o files: read and write, losslessly.
//!
//! A [`G2oFile`] is the file's content as records, with every number exactly as written
//! (quaternions are *not* normalised here; [`crate::PoseGraph3::from_g2o`] does that).
//! Writing prints every float in its shortest round-trip form, so read → write → read gives
//! bit-identical numbers; comments and spacing are not kept.
//!
//! ## Line types
//!
//! | tag | fields |
//! |---|---|
//! | `VERTEX_SE3:QUAT` | `id x y z qx qy qz qw` |
//! | `EDGE_SE3:QUAT` | `i j x y z qx qy qz qw` + 21 upper-triangular information entries, order `[tx ty tz rx ry rz]` |
//! | `VERTEX_SE2` | `id x y θ` |
//! | `EDGE_SE2` | `i j dx dy dθ` + 6 upper-triangular information entries, order `[x y θ]` |
//! | `FIX` | one or more vertex ids |
//!
//! The quaternion is written scalar last (`qx qy qz qw`), as posekit stores it. The upper
//! triangle is row-major: `I11 I12 … I16 I22 … I66`.
//!
//! ## What is tolerated, what is refused
//!
//! Blank lines, `#` comments (from `#` to the end of the line), spaces and tabs in any
//! number, CRLF line ends and a UTF-8 byte-order mark are accepted. A number is anything
//! Rust's `f64` parser takes (`1`, `-2.5e-3`, `.5`), except NaN and infinities, which are
//! refused. Ids are non-negative integers (`u64`).
//!
//! An unknown tag is an error by default, naming the tag and the line;
//! [`UnknownTags::Skip`] skips such lines instead and lists them in
//! [`G2oFile::skipped`] (so a caller can warn with their count). Every other problem is a
//! [`ParseError`] with the line, the column (1-based, in characters; a tab is one column)
//! and what was expected:
//!
//! ```
//! use posekit_pgo::G2oFile;
//! let e = G2oFile::parse("EDGE_SE2 0 1 1 0 0 1 0 0 abc 0 1\n").unwrap_err();
//! assert_eq!(
//!     e.to_string(),
//!     "line 1, column 26: expected a number for the information matrix entry 4 of 6, found 'abc'"
//! );
//! ```
//!
//! No input makes the reader panic (a test feeds it arbitrary bytes).

use core::fmt;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

/// The tag of an SE(3) vertex line.
pub const TAG_VERTEX_SE3: &str = "VERTEX_SE3:QUAT";
/// The tag of an SE(3) edge line.
pub const TAG_EDGE_SE3: &str = "EDGE_SE3:QUAT";
/// The tag of an SE(2) vertex line.
pub const TAG_VERTEX_SE2: &str = "VERTEX_SE2";
/// The tag of an SE(2) edge line.
pub const TAG_EDGE_SE2: &str = "EDGE_SE2";
/// The tag of a line that fixes vertices (the gauge).
pub const TAG_FIX: &str = "FIX";

/// A `VERTEX_SE3:QUAT` line: a 3D pose's initial value.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexSe3 {
    /// The 1-based line number.
    pub line: usize,
    /// The vertex id.
    pub id: u64,
    /// `x y z`.
    pub translation: [f64; 3],
    /// `qx qy qz qw` as written (scalar last, not normalised).
    pub quaternion_xyzw: [f64; 4],
}

/// An `EDGE_SE3:QUAT` line: a relative 3D pose measurement `from_T_to` with its information.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeSe3 {
    /// The 1-based line number.
    pub line: usize,
    /// The first vertex id `i`.
    pub from: u64,
    /// The second vertex id `j`.
    pub to: u64,
    /// `x y z` of the measurement.
    pub translation: [f64; 3],
    /// `qx qy qz qw` of the measurement as written (scalar last, not normalised).
    pub quaternion_xyzw: [f64; 4],
    /// The 21 upper-triangular entries of the 6×6 information, row-major, order
    /// `[tx ty tz rx ry rz]`.
    pub information_upper: [f64; 21],
}

/// A `VERTEX_SE2` line: a 2D pose's initial value.
#[derive(Clone, Debug, PartialEq)]
pub struct VertexSe2 {
    /// The 1-based line number.
    pub line: usize,
    /// The vertex id.
    pub id: u64,
    /// `x y θ`.
    pub pose: [f64; 3],
}

/// An `EDGE_SE2` line: a relative 2D pose measurement with its information.
#[derive(Clone, Debug, PartialEq)]
pub struct EdgeSe2 {
    /// The 1-based line number.
    pub line: usize,
    /// The first vertex id `i`.
    pub from: u64,
    /// The second vertex id `j`.
    pub to: u64,
    /// `dx dy dθ`.
    pub measurement: [f64; 3],
    /// The 6 upper-triangular entries of the 3×3 information, row-major, order `[x y θ]`.
    pub information_upper: [f64; 6],
}

/// A `FIX` line: vertices held constant (the gauge).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fix {
    /// The 1-based line number.
    pub line: usize,
    /// The ids, one or more.
    pub ids: Vec<u64>,
}

/// One line of a g2o file.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum Record {
    /// `VERTEX_SE3:QUAT`.
    VertexSe3(VertexSe3),
    /// `EDGE_SE3:QUAT`.
    EdgeSe3(EdgeSe3),
    /// `VERTEX_SE2`.
    VertexSe2(VertexSe2),
    /// `EDGE_SE2`.
    EdgeSe2(EdgeSe2),
    /// `FIX`.
    Fix(Fix),
}

impl Record {
    /// The 1-based line number the record came from (or will be written to).
    ///
    /// ```
    /// use posekit_pgo::G2oFile;
    /// let f = G2oFile::parse("# header\nFIX 0\n")?;
    /// assert_eq!(f.records[0].line(), 2);
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    #[must_use]
    pub fn line(&self) -> usize {
        match self {
            Self::VertexSe3(r) => r.line,
            Self::EdgeSe3(r) => r.line,
            Self::VertexSe2(r) => r.line,
            Self::EdgeSe2(r) => r.line,
            Self::Fix(r) => r.line,
        }
    }

    /// The record's tag, as written in the file.
    ///
    /// ```
    /// use posekit_pgo::G2oFile;
    /// let f = G2oFile::parse("VERTEX_SE2 0 0 0 0\n")?;
    /// assert_eq!(f.records[0].tag(), "VERTEX_SE2");
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    #[must_use]
    pub const fn tag(&self) -> &'static str {
        match self {
            Self::VertexSe3(_) => TAG_VERTEX_SE3,
            Self::EdgeSe3(_) => TAG_EDGE_SE3,
            Self::VertexSe2(_) => TAG_VERTEX_SE2,
            Self::EdgeSe2(_) => TAG_EDGE_SE2,
            Self::Fix(_) => TAG_FIX,
        }
    }
}

/// A line skipped under [`UnknownTags::Skip`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SkippedLine {
    /// The 1-based line number.
    pub line: usize,
    /// Its tag (the first word).
    pub tag: String,
}

/// What to do with a line whose tag is not one of the five this reader knows.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum UnknownTags {
    /// Refuse the file with [`ParseErrorKind::UnknownTag`] (the default: a landmark or a
    /// prior silently dropped changes the problem).
    #[default]
    Error,
    /// Skip the line and list it in [`G2oFile::skipped`].
    Skip,
}

/// Options of the reader.
///
/// ```
/// use posekit_pgo::{G2oFile, ReadOptions, UnknownTags};
/// let text = "VERTEX_XY 7 1 2\nVERTEX_SE2 0 0 0 0\n";
/// assert!(G2oFile::parse(text).is_err());
/// let opts = ReadOptions { unknown_tags: UnknownTags::Skip };
/// let f = G2oFile::parse_with(text, &opts)?;
/// assert_eq!((f.records.len(), f.skipped.len(), f.skipped[0].tag.as_str()), (1, 1, "VERTEX_XY"));
/// # Ok::<(), posekit_pgo::ParseError>(())
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Unknown tags: an error (default) or skipped.
    pub unknown_tags: UnknownTags,
}

/// Which pose space the records of a file belong to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Space {
    /// No vertex or edge records (only `FIX` lines, or nothing).
    Empty,
    /// Only `VERTEX_SE2` / `EDGE_SE2`.
    Se2,
    /// Only `VERTEX_SE3:QUAT` / `EDGE_SE3:QUAT`.
    Se3,
    /// Both: such a file cannot become one pose graph.
    Mixed {
        /// The first SE(2) line.
        first_se2_line: usize,
        /// The first SE(3) line.
        first_se3_line: usize,
    },
}

/// The field a parse error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Field {
    /// The id of a vertex line.
    VertexId,
    /// The first id `i` of an edge.
    FromId,
    /// The second id `j` of an edge.
    ToId,
    /// An id of a `FIX` line.
    FixId,
    /// Translation component 0, 1, 2 (x, y, z) of an SE(3) vertex or edge.
    Translation(u8),
    /// Quaternion component 0…3 (qx, qy, qz, qw).
    Quaternion(u8),
    /// Component 0, 1, 2 (x, y, θ) of an SE(2) vertex or edge.
    Se2(u8),
    /// Information entry `entry` (1-based) of `of` (21 or 6).
    Information {
        /// 1-based position in the upper triangle.
        entry: u8,
        /// 21 (SE(3)) or 6 (SE(2)).
        of: u8,
    },
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let pick =
            |names: &[&'static str], i: u8| names.get(usize::from(i)).copied().unwrap_or("?");
        match *self {
            Self::VertexId => f.write_str("the vertex id"),
            Self::FromId => f.write_str("the first vertex id"),
            Self::ToId => f.write_str("the second vertex id"),
            Self::FixId => f.write_str("a vertex id to fix"),
            Self::Translation(i) => write!(f, "the translation {}", pick(&["x", "y", "z"], i)),
            Self::Quaternion(i) => {
                write!(
                    f,
                    "the quaternion component {}",
                    pick(&["qx", "qy", "qz", "qw"], i)
                )
            }
            Self::Se2(i) => write!(f, "the {}", pick(&["x", "y", "angle θ"], i)),
            Self::Information { entry, of } => {
                write!(f, "the information matrix entry {entry} of {of}")
            }
        }
    }
}

/// What stood where a field was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Found {
    /// A word (truncated to 40 characters).
    Token(String),
    /// Nothing: the line (or its part before a `#`) ended.
    EndOfLine,
}

impl fmt::Display for Found {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Token(t) => write!(f, "'{t}'"),
            Self::EndOfLine => f.write_str("the end of the line"),
        }
    }
}

/// What was wrong at a [`ParseError`]'s position.
#[derive(Clone, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum ParseErrorKind {
    /// A field that must be a number was not.
    ExpectedNumber {
        /// The field.
        field: Field,
        /// What stood there.
        found: Found,
    },
    /// A number that is NaN or infinite (or overflows to infinity).
    NonFiniteNumber {
        /// The field.
        field: Field,
        /// The word as written.
        found: String,
    },
    /// A field that must be a non-negative integer id was not.
    ExpectedId {
        /// The field.
        field: Field,
        /// What stood there.
        found: Found,
    },
    /// More words after the last field of a fixed-length line.
    ExpectedEndOfLine {
        /// The line's tag.
        tag: &'static str,
        /// How many words such a line has, its tag included.
        words: usize,
        /// The first extra word.
        found: String,
    },
    /// A tag this reader does not know (see [`UnknownTags`]).
    UnknownTag {
        /// The tag.
        tag: String,
    },
}

impl fmt::Display for ParseErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::ExpectedNumber { field, found } => {
                write!(f, "expected a number for {field}, found {found}")
            }
            Self::NonFiniteNumber { field, found } => {
                write!(f, "expected a finite number for {field}, found '{found}'")
            }
            Self::ExpectedId { field, found } => {
                write!(
                    f,
                    "expected a non-negative integer for {field}, found {found}"
                )
            }
            Self::ExpectedEndOfLine { tag, words, found } => write!(
                f,
                "expected the end of the line ({tag} lines have {words} words), found '{found}'"
            ),
            Self::UnknownTag { tag } => write!(
                f,
                "unknown tag '{tag}' (known: {TAG_VERTEX_SE3}, {TAG_EDGE_SE3}, {TAG_VERTEX_SE2}, \
                 {TAG_EDGE_SE2}, {TAG_FIX}; ReadOptions can skip unknown tags)"
            ),
        }
    }
}

/// A malformed line: where, and what was expected.
///
/// ```
/// use posekit_pgo::{G2oFile, ParseErrorKind};
/// let e = G2oFile::parse("VERTEX_SE2 0 1 2\n").unwrap_err();
/// assert_eq!((e.line, e.column), (1, 17));
/// assert!(matches!(e.kind, ParseErrorKind::ExpectedNumber { .. }));
/// assert_eq!(e.to_string(), "line 1, column 17: expected a number for the angle θ, found the end of the line");
/// ```
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ParseError {
    /// 1-based line number.
    pub line: usize,
    /// 1-based column, in characters (for [`Found::EndOfLine`]: just after the last word).
    pub column: usize,
    /// What was wrong.
    pub kind: ParseErrorKind,
}

impl fmt::Display for ParseError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "line {}, column {}: {}",
            self.line, self.column, self.kind
        )
    }
}

impl std::error::Error for ParseError {}

/// Why [`G2oFile::read`] failed.
#[derive(Debug)]
#[non_exhaustive]
pub enum ReadError {
    /// The file could not be read.
    Io {
        /// The path.
        path: PathBuf,
        /// The I/O error.
        source: io::Error,
    },
    /// The file was read but is malformed.
    Parse {
        /// The path.
        path: PathBuf,
        /// Where and what.
        error: ParseError,
    },
}

impl fmt::Display for ReadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Self::Parse { path, error } => write!(f, "{}: {error}", path.display()),
        }
    }
}

impl std::error::Error for ReadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            Self::Parse { error, .. } => Some(error),
        }
    }
}

/// The records of a g2o file, numbers exactly as written.
///
/// ```
/// use posekit_pgo::{G2oFile, Record};
/// let text = "VERTEX_SE2 0 0 0 0\r\nVERTEX_SE2 1\t1 0 0 # a comment\n\nEDGE_SE2 0 1 1 0 0 1 0 0 1 0 1\n";
/// let f = G2oFile::parse(text)?;
/// assert_eq!(f.records.len(), 3);
/// let again = G2oFile::parse(&f.to_g2o_string())?;
/// // the same numbers, bit for bit (line numbers differ: the blank line is gone)
/// assert!(matches!(&again.records[2], Record::EdgeSe2(e) if e.measurement == [1.0, 0.0, 0.0]));
/// # Ok::<(), posekit_pgo::ParseError>(())
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct G2oFile {
    /// The records, in file order.
    pub records: Vec<Record>,
    /// Lines skipped under [`UnknownTags::Skip`] (empty otherwise).
    pub skipped: Vec<SkippedLine>,
}

impl G2oFile {
    /// Parses g2o text with the default [`ReadOptions`] (unknown tags are errors).
    ///
    /// # Errors
    /// A [`ParseError`] for the first malformed line.
    ///
    /// ```
    /// use posekit_pgo::G2oFile;
    /// let f = G2oFile::parse("VERTEX_SE3:QUAT 0 1 2 3 0 0 0 1\n")?;
    /// assert_eq!(f.records.len(), 1);
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    pub fn parse(text: &str) -> Result<Self, ParseError> {
        Self::parse_with(text, &ReadOptions::default())
    }

    /// Parses g2o text.
    ///
    /// # Errors
    /// A [`ParseError`] for the first malformed line.
    ///
    /// ```
    /// use posekit_pgo::{G2oFile, ReadOptions};
    /// let f = G2oFile::parse_with("FIX 0 1 2\n", &ReadOptions::default())?;
    /// assert_eq!(f.records.len(), 1);
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    pub fn parse_with(text: &str, options: &ReadOptions) -> Result<Self, ParseError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut out = Self::default();
        for (k, raw) in text.split('\n').enumerate() {
            let line = k + 1;
            let content = raw.split('#').next().unwrap_or("");
            let mut words = Words {
                text: content,
                pos: 0,
                line,
            };
            let Some((tag_at, tag)) = words.next_word() else {
                continue;
            };
            let record = match tag {
                TAG_VERTEX_SE3 => {
                    let id = words.id(Field::VertexId)?;
                    let translation = words.numbers(Field::Translation)?;
                    let quaternion_xyzw = words.numbers(Field::Quaternion)?;
                    words.end(TAG_VERTEX_SE3, 9)?;
                    Record::VertexSe3(VertexSe3 {
                        line,
                        id,
                        translation,
                        quaternion_xyzw,
                    })
                }
                TAG_EDGE_SE3 => {
                    let from = words.id(Field::FromId)?;
                    let to = words.id(Field::ToId)?;
                    let translation = words.numbers(Field::Translation)?;
                    let quaternion_xyzw = words.numbers(Field::Quaternion)?;
                    let information_upper = words.information()?;
                    words.end(TAG_EDGE_SE3, 31)?;
                    Record::EdgeSe3(EdgeSe3 {
                        line,
                        from,
                        to,
                        translation,
                        quaternion_xyzw,
                        information_upper,
                    })
                }
                TAG_VERTEX_SE2 => {
                    let id = words.id(Field::VertexId)?;
                    let pose = words.numbers(Field::Se2)?;
                    words.end(TAG_VERTEX_SE2, 5)?;
                    Record::VertexSe2(VertexSe2 { line, id, pose })
                }
                TAG_EDGE_SE2 => {
                    let from = words.id(Field::FromId)?;
                    let to = words.id(Field::ToId)?;
                    let measurement = words.numbers(Field::Se2)?;
                    let information_upper = words.information()?;
                    words.end(TAG_EDGE_SE2, 12)?;
                    Record::EdgeSe2(EdgeSe2 {
                        line,
                        from,
                        to,
                        measurement,
                        information_upper,
                    })
                }
                TAG_FIX => {
                    let mut ids = vec![words.id(Field::FixId)?];
                    while words.peek_is_word() {
                        ids.push(words.id(Field::FixId)?);
                    }
                    Record::Fix(Fix { line, ids })
                }
                _ => match options.unknown_tags {
                    UnknownTags::Error => {
                        return Err(ParseError {
                            line,
                            column: column_of(content, tag_at),
                            kind: ParseErrorKind::UnknownTag { tag: shorten(tag) },
                        })
                    }
                    UnknownTags::Skip => {
                        out.skipped.push(SkippedLine {
                            line,
                            tag: shorten(tag),
                        });
                        continue;
                    }
                },
            };
            out.records.push(record);
        }
        Ok(out)
    }

    /// Parses bytes: invalid UTF-8 is replaced by U+FFFD first (it can only stand in
    /// comments or in words that are errors anyway).
    ///
    /// # Errors
    /// A [`ParseError`] for the first malformed line.
    ///
    /// ```
    /// use posekit_pgo::{G2oFile, ReadOptions};
    /// let f = G2oFile::parse_bytes(b"# \xff\xfe\nFIX 3\n", &ReadOptions::default())?;
    /// assert_eq!(f.records.len(), 1);
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    pub fn parse_bytes(bytes: &[u8], options: &ReadOptions) -> Result<Self, ParseError> {
        Self::parse_with(&String::from_utf8_lossy(bytes), options)
    }

    /// Reads and parses a file.
    ///
    /// # Errors
    /// [`ReadError::Io`] if it cannot be read, [`ReadError::Parse`] if it is malformed.
    ///
    /// ```
    /// use posekit_pgo::{G2oFile, ReadOptions};
    /// let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/tinyGrid3D.g2o");
    /// let f = G2oFile::read(path, &ReadOptions::default())?;
    /// assert_eq!(f.records.len(), 9 + 11);
    /// # Ok::<(), posekit_pgo::ReadError>(())
    /// ```
    pub fn read(path: impl AsRef<Path>, options: &ReadOptions) -> Result<Self, ReadError> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|source| ReadError::Io {
            path: path.into(),
            source,
        })?;
        Self::parse_bytes(&bytes, options).map_err(|error| ReadError::Parse {
            path: path.into(),
            error,
        })
    }

    /// Which pose space the records belong to.
    ///
    /// ```
    /// use posekit_pgo::{G2oFile, Space};
    /// assert_eq!(G2oFile::parse("VERTEX_SE2 0 0 0 0\n")?.space(), Space::Se2);
    /// assert_eq!(G2oFile::parse("FIX 0\n")?.space(), Space::Empty);
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    #[must_use]
    pub fn space(&self) -> Space {
        let mut se2 = None;
        let mut se3 = None;
        for r in &self.records {
            match r {
                Record::VertexSe2(_) | Record::EdgeSe2(_) => {
                    se2.get_or_insert(r.line());
                }
                Record::VertexSe3(_) | Record::EdgeSe3(_) => {
                    se3.get_or_insert(r.line());
                }
                Record::Fix(_) => {}
            }
        }
        match (se2, se3) {
            (None, None) => Space::Empty,
            (Some(_), None) => Space::Se2,
            (None, Some(_)) => Space::Se3,
            (Some(first_se2_line), Some(first_se3_line)) => Space::Mixed {
                first_se2_line,
                first_se3_line,
            },
        }
    }

    /// Writes the records, one per line, `\n` line ends, every number in its shortest
    /// round-trip form (see [`format_f64`]).
    ///
    /// # Errors
    /// Those of the writer.
    ///
    /// ```
    /// use posekit_pgo::G2oFile;
    /// let f = G2oFile::parse("VERTEX_SE2   0  1.50  -0.0  3e-7\n")?;
    /// let mut out = Vec::new();
    /// f.write(&mut out).unwrap();
    /// assert_eq!(String::from_utf8(out).unwrap(), "VERTEX_SE2 0 1.5 -0 3e-7\n");
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    pub fn write<W: Write>(&self, writer: W) -> io::Result<()> {
        let mut w = io::BufWriter::new(writer);
        for r in &self.records {
            write_record(&mut w, r)?;
        }
        w.flush()
    }

    /// The text [`G2oFile::write`] writes.
    ///
    /// ```
    /// use posekit_pgo::G2oFile;
    /// let f = G2oFile::parse("FIX 0 1\n")?;
    /// assert_eq!(f.to_g2o_string(), "FIX 0 1\n");
    /// # Ok::<(), posekit_pgo::ParseError>(())
    /// ```
    #[must_use]
    pub fn to_g2o_string(&self) -> String {
        let mut out = Vec::new();
        // Writing to a Vec cannot fail.
        let _ = self.write(&mut out);
        String::from_utf8(out).unwrap_or_default()
    }

    /// Writes the records to a file (created or truncated).
    ///
    /// # Errors
    /// Those of creating and writing the file.
    ///
    /// ```no_run
    /// use posekit_pgo::G2oFile;
    /// G2oFile::parse("FIX 0\n").unwrap().write_file("/tmp/out.g2o")?;
    /// # Ok::<(), std::io::Error>(())
    /// ```
    pub fn write_file(&self, path: impl AsRef<Path>) -> io::Result<()> {
        self.write(std::fs::File::create(path)?)
    }
}

/// A float in its shortest round-trip decimal form: plain (`44.72136`, `-0`, `1`) for
/// magnitudes in \[1e-5, 1e16) and zero, scientific (`3e-7`, `1.5e20`) otherwise. Parsing the
/// text gives back the same bits.
///
/// ```
/// use posekit_pgo::g2o::format_f64;
/// assert_eq!(format_f64(0.1).to_string(), "0.1");
/// assert_eq!(format_f64(1e-300).to_string(), "1e-300");
/// let x = 0.1 + 0.2;
/// assert_eq!(format_f64(x).to_string().parse::<f64>().unwrap().to_bits(), x.to_bits());
/// ```
#[must_use]
pub fn format_f64(x: f64) -> impl fmt::Display {
    struct Shortest(f64);
    impl fmt::Display for Shortest {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            let a = self.0.abs();
            if a == 0.0 || (1e-5..1e16).contains(&a) || !a.is_finite() {
                write!(f, "{}", self.0)
            } else {
                write!(f, "{:e}", self.0)
            }
        }
    }
    Shortest(x)
}

fn write_numbers<W: Write>(w: &mut W, xs: &[f64]) -> io::Result<()> {
    for &x in xs {
        write!(w, " {}", format_f64(x))?;
    }
    Ok(())
}

fn write_record<W: Write>(w: &mut W, r: &Record) -> io::Result<()> {
    match r {
        Record::VertexSe3(v) => {
            write!(w, "{TAG_VERTEX_SE3} {}", v.id)?;
            write_numbers(w, &v.translation)?;
            write_numbers(w, &v.quaternion_xyzw)?;
        }
        Record::EdgeSe3(e) => {
            write!(w, "{TAG_EDGE_SE3} {} {}", e.from, e.to)?;
            write_numbers(w, &e.translation)?;
            write_numbers(w, &e.quaternion_xyzw)?;
            write_numbers(w, &e.information_upper)?;
        }
        Record::VertexSe2(v) => {
            write!(w, "{TAG_VERTEX_SE2} {}", v.id)?;
            write_numbers(w, &v.pose)?;
        }
        Record::EdgeSe2(e) => {
            write!(w, "{TAG_EDGE_SE2} {} {}", e.from, e.to)?;
            write_numbers(w, &e.measurement)?;
            write_numbers(w, &e.information_upper)?;
        }
        Record::Fix(f) => {
            w.write_all(TAG_FIX.as_bytes())?;
            for id in &f.ids {
                write!(w, " {id}")?;
            }
        }
    }
    w.write_all(b"\n")
}

/// The 1-based character column of byte offset `at` in `line`.
fn column_of(line: &str, at: usize) -> usize {
    line.get(..at).map_or(at, |s| s.chars().count()) + 1
}

/// A word for an error message: at most 40 characters.
fn shorten(word: &str) -> String {
    let mut chars = word.chars();
    let mut s: String = chars.by_ref().take(40).collect();
    if chars.next().is_some() {
        s.push('…');
    }
    s
}

/// The whitespace-separated words of one line (its part before any `#`).
struct Words<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
}

impl<'a> Words<'a> {
    /// g2o's separators, all ASCII: a byte test never splits a UTF-8 sequence.
    fn is_space(b: u8) -> bool {
        matches!(b, b' ' | b'\t' | b'\r' | 0x0b | 0x0c)
    }

    /// The next word and its byte offset.
    fn next_word(&mut self) -> Option<(usize, &'a str)> {
        let bytes = self.text.as_bytes();
        let mut start = self.pos;
        while start < bytes.len() && Self::is_space(bytes[start]) {
            start += 1;
        }
        if start == bytes.len() {
            self.pos = start;
            return None;
        }
        let mut end = start + 1;
        while end < bytes.len() && !Self::is_space(bytes[end]) {
            end += 1;
        }
        self.pos = end;
        // Both ends sit next to an ASCII separator or at the ends of the text.
        self.text.get(start..end).map(|w| (start, w))
    }

    fn peek_is_word(&self) -> bool {
        self.text.as_bytes()[self.pos..]
            .iter()
            .any(|&b| !Self::is_space(b))
    }

    /// The column just after the last word read.
    fn end_column(&self) -> usize {
        column_of(self.text, self.pos)
    }

    fn error(&self, at: Option<usize>, kind: ParseErrorKind) -> ParseError {
        let column = at.map_or_else(|| self.end_column(), |a| column_of(self.text, a));
        ParseError {
            line: self.line,
            column,
            kind,
        }
    }

    fn number(&mut self, field: Field) -> Result<f64, ParseError> {
        // The column of "end of line" errors is counted only when one is built.
        let after_last_word = self.pos;
        match self.next_word() {
            None => Err(ParseError {
                line: self.line,
                column: column_of(self.text, after_last_word),
                kind: ParseErrorKind::ExpectedNumber {
                    field,
                    found: Found::EndOfLine,
                },
            }),
            Some((at, w)) => match w.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                Ok(_) => Err(self.error(
                    Some(at),
                    ParseErrorKind::NonFiniteNumber {
                        field,
                        found: shorten(w),
                    },
                )),
                Err(_) => Err(self.error(
                    Some(at),
                    ParseErrorKind::ExpectedNumber {
                        field,
                        found: Found::Token(shorten(w)),
                    },
                )),
            },
        }
    }

    fn numbers<const K: usize>(&mut self, field: fn(u8) -> Field) -> Result<[f64; K], ParseError> {
        let mut out = [0.0; K];
        for (i, v) in out.iter_mut().enumerate() {
            *v = self.number(field(i as u8))?;
        }
        Ok(out)
    }

    fn information<const K: usize>(&mut self) -> Result<[f64; K], ParseError> {
        let mut out = [0.0; K];
        for (i, v) in out.iter_mut().enumerate() {
            *v = self.number(Field::Information {
                entry: i as u8 + 1,
                of: K as u8,
            })?;
        }
        Ok(out)
    }

    fn id(&mut self, field: Field) -> Result<u64, ParseError> {
        // The column of "end of line" errors is counted only when one is built.
        let after_last_word = self.pos;
        match self.next_word() {
            None => Err(ParseError {
                line: self.line,
                column: column_of(self.text, after_last_word),
                kind: ParseErrorKind::ExpectedId {
                    field,
                    found: Found::EndOfLine,
                },
            }),
            Some((at, w)) => w.parse::<u64>().map_err(|_| {
                self.error(
                    Some(at),
                    ParseErrorKind::ExpectedId {
                        field,
                        found: Found::Token(shorten(w)),
                    },
                )
            }),
        }
    }

    fn end(&mut self, tag: &'static str, words: usize) -> Result<(), ParseError> {
        match self.next_word() {
            None => Ok(()),
            Some((at, w)) => Err(self.error(
                Some(at),
                ParseErrorKind::ExpectedEndOfLine {
                    tag,
                    words,
                    found: shorten(w),
                },
            )),
        }
    }
}
