//! The error of every fallible function of the crate: what was wrong, and where.

use std::fmt;
use std::io;

/// Why reading, writing or evaluating a trajectory failed.
///
/// The messages are sentence fragments a command line tool can print after
/// `error: `; a file's line comes first as `file:line: `.
///
/// ```
/// use posekit_traj::Error;
/// let e = Error::Parse { file: "gt.tum".into(), line: 3, message: "expected 8 values".into() };
/// assert_eq!(e.to_string(), "gt.tum:3: expected 8 values");
/// ```
#[derive(Debug)]
pub enum Error {
    /// A file or stream that cannot be read or written.
    Io {
        /// What was being done, e.g. `cannot read gt.tum`.
        context: String,
        /// The operating system's reason.
        source: io::Error,
    },
    /// A line (or record) of a file that is not what its format expects.
    Parse {
        /// The file, as named in messages.
        file: String,
        /// The 1-based line (or record) number.
        line: usize,
        /// What was expected and found.
        message: String,
    },
    /// A whole file that cannot be used (no data lines, an unknown layout, a missing topic).
    File {
        /// The file, as named in messages.
        file: String,
        /// What is wrong with it.
        message: String,
    },
    /// Data or options that cannot be evaluated: no matches, a degenerate alignment, no
    /// pairs, an option out of range.
    Invalid(String),
}

impl Error {
    /// An [`Error::Io`] for `context` (e.g. `cannot read f.tum`).
    #[must_use]
    pub fn io(context: impl Into<String>, source: io::Error) -> Self {
        Self::Io {
            context: context.into(),
            source,
        }
    }

    /// An [`Error::Parse`] at `file:line`.
    #[must_use]
    pub fn parse(file: &str, line: usize, message: impl Into<String>) -> Self {
        Self::Parse {
            file: file.to_owned(),
            line,
            message: message.into(),
        }
    }

    /// An [`Error::File`] about `file`.
    #[must_use]
    pub fn file(file: &str, message: impl Into<String>) -> Self {
        Self::File {
            file: file.to_owned(),
            message: message.into(),
        }
    }

    /// True for [`Error::Io`] (exit code 1 in the command line tool; the others are bad
    /// input, exit code 2).
    #[must_use]
    pub const fn is_io(&self) -> bool {
        matches!(self, Self::Io { .. })
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Io { context, source } => write!(f, "{context}: {source}"),
            Self::Parse {
                file,
                line,
                message,
            } => write!(f, "{file}:{line}: {message}"),
            Self::File { file, message } => write!(f, "{file}: {message}"),
            Self::Invalid(message) => f.write_str(message),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, Error>;
