//! Output: files replaced atomically (written beside, renamed on success) without changing
//! what the path is, standard output, and the JSON conventions shared by every command.
//!
//! What an output path names decides how it is written ([`Destination::of`]):
//!
//! | the path is | written |
//! |---|---|
//! | a regular file, or nothing yet | to a temporary file beside it, renamed onto it on success: the old content stays whole until the new one is complete; the old file's permissions (and, where allowed, owner) are kept |
//! | a regular file with several hard links | produced in full in a temporary file beside it first, then copied over the file in place, so every link sees the new content |
//! | a symbolic link | followed: its final target is written as above; the link stays a link |
//! | not a regular file: a device, a FIFO, a terminal | opened and written in place; write errors (`ENOSPC` on a full device) are reported |
//! | `/dev/stdout`, `/dev/stderr` (or `/proc/self/fd/1`, `2`, directly or through links) | written to the inherited descriptor, so a shell's `>>` keeps appending |
//!
//! Temporary files are registered with [`crate::interrupt`], which removes them if a signal
//! ends the process, so none is ever left behind.

use crate::interrupt;
use crate::Failure;
use std::ffi::OsString;
use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Seek, Write};
use std::path::{Path, PathBuf};
use tempfile::NamedTempFile;

/// The version of the JSON documents the commands print with `--json` (the field
/// `posekit_json`). It changes only when a field changes meaning or goes away; new fields
/// may appear without a change.
pub const JSON_VERSION: u64 = 1;

/// The failure of writing to `output_name`: [`Failure::BrokenPipe`] when the reader went
/// away, else [`Failure::Io`].
pub fn write_failure(output_name: &str, e: &io::Error) -> Failure {
    if e.kind() == io::ErrorKind::BrokenPipe {
        Failure::BrokenPipe
    } else {
        Failure::Io(format!("cannot write {output_name}: {e}"))
    }
}

/// How an output path is written; see the module docs.
#[derive(Debug, PartialEq, Eq)]
pub enum Destination {
    /// A regular file (existing or not) at `path` (symbolic links resolved): replaced by
    /// renaming a temporary file onto it.
    Replace {
        /// The file itself, after following symbolic links.
        path: PathBuf,
    },
    /// A regular file with more than one hard link: overwritten in place from a complete
    /// temporary copy.
    Overwrite {
        /// The file itself, after following symbolic links.
        path: PathBuf,
    },
    /// Not a regular file (device, FIFO, socket, terminal): written in place.
    InPlace {
        /// The path as given.
        path: PathBuf,
    },
    /// The process's standard output or error (`/dev/stdout`, `/proc/self/fd/2`, …):
    /// written to the inherited descriptor, so a shell's `>>` keeps appending.
    Inherited(Stream),
}

/// Standard output or standard error.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stream {
    /// File descriptor 1.
    Stdout,
    /// File descriptor 2.
    Stderr,
}

/// Symbolic links followed before giving up (Linux's own limit).
const MAX_SYMLINKS: usize = 40;

impl Destination {
    /// What `path` names.
    ///
    /// # Errors
    /// [`Failure::Io`] for a directory, a symbolic-link loop, or metadata that cannot be read.
    pub fn of(path: &Path) -> Result<Self, Failure> {
        let io_failure =
            |e: io::Error| Failure::Io(format!("cannot write {}: {e}", path.display()));
        // Follow the chain of links by hand: the final name is where the file goes (it may
        // not exist yet), and a chain through /proc/self/fd is a descriptor, not a file.
        let mut target = path.to_path_buf();
        for _ in 0..MAX_SYMLINKS {
            if let Some(stream) = inherited_stream(&target) {
                return Ok(Self::Inherited(stream));
            }
            match fs::symlink_metadata(&target) {
                Ok(m) if m.file_type().is_symlink() => {
                    let link = fs::read_link(&target).map_err(io_failure)?;
                    target = match target.parent() {
                        Some(dir) if link.is_relative() => dir.join(link),
                        _ => link,
                    };
                }
                Ok(m) if m.is_dir() => {
                    return Err(Failure::Io(format!(
                        "cannot write {}: it is a directory",
                        path.display()
                    )))
                }
                Ok(m) if m.is_file() => {
                    return Ok(if hard_links(&m) > 1 {
                        Self::Overwrite { path: target }
                    } else {
                        Self::Replace { path: target }
                    })
                }
                Ok(_) => {
                    return Ok(Self::InPlace {
                        path: path.to_path_buf(),
                    })
                }
                Err(e) if e.kind() == io::ErrorKind::NotFound => {
                    return Ok(Self::Replace { path: target })
                }
                Err(e) => return Err(io_failure(e)),
            }
        }
        Err(Failure::Io(format!(
            "cannot write {}: too many levels of symbolic links",
            path.display()
        )))
    }

    /// Fails now, before any work, if the output could not be created where it is to go:
    /// a temporary file is made (and removed) beside a file that is to be replaced, a
    /// hard-linked file is opened for writing; nothing is opened in place (opening a FIFO
    /// would wait for its reader).
    ///
    /// # Errors
    /// [`Failure::Io`].
    pub fn check(&self) -> Result<(), Failure> {
        match self {
            Self::Replace { path } => drop(Temporary::beside(path)?),
            Self::Overwrite { path } => {
                drop(open_in_place(path, false)?);
            }
            Self::InPlace { .. } | Self::Inherited(_) => {}
        }
        Ok(())
    }
}

/// The stream that `path` names, if it is one of this process's names for them.
fn inherited_stream(path: &Path) -> Option<Stream> {
    let pid = std::process::id();
    [
        (1, Stream::Stdout, "/dev/stdout"),
        (2, Stream::Stderr, "/dev/stderr"),
    ]
    .into_iter()
    .find(|(fd, _, dev)| {
        path == Path::new(dev)
            || path == Path::new(&format!("/proc/self/fd/{fd}"))
            || path == Path::new(&format!("/dev/fd/{fd}"))
            || path == Path::new(&format!("/proc/{pid}/fd/{fd}"))
    })
    .map(|(_, stream, _)| stream)
}

#[cfg(unix)]
fn hard_links(m: &fs::Metadata) -> u64 {
    use std::os::unix::fs::MetadataExt;
    m.nlink()
}

#[cfg(not(unix))]
fn hard_links(_: &fs::Metadata) -> u64 {
    1
}

fn open_in_place(path: &Path, truncate: bool) -> Result<File, Failure> {
    OpenOptions::new()
        .write(true)
        .truncate(truncate)
        .open(path)
        .map_err(|e| Failure::Io(format!("cannot write {}: {e}", path.display())))
}

/// A temporary file beside its destination, registered with [`interrupt`] for removal if a
/// signal ends the process; removed when dropped unless [`Temporary::persist`] renamed it.
struct Temporary {
    file: Option<NamedTempFile>,
    path: PathBuf,
}

impl Temporary {
    /// A temporary file in the directory of `path` (so that renaming it onto `path` is
    /// atomic), with the permissions of the file at `path` if there is one, else those of
    /// a plainly created file (rw for everyone the umask allows, not tempfile's 0600).
    fn beside(path: &Path) -> Result<Self, Failure> {
        let dir = match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() => dir,
            _ => Path::new("."),
        };
        let mut prefix = OsString::from(".");
        prefix.push(path.file_name().unwrap_or_default());
        prefix.push(".");
        let mut builder = tempfile::Builder::new();
        builder.prefix(&prefix).suffix(".tmp");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            builder.permissions(fs::Permissions::from_mode(0o666));
        }
        let cannot = |e: io::Error| Failure::Io(format!("cannot create {}: {e}", path.display()));
        let file = interrupt::register_temporary(|| builder.tempfile_in(dir)).map_err(cannot)?;
        let temporary = Self {
            path: file.path().to_path_buf(),
            file: Some(file),
        };
        if let Ok(old) = fs::metadata(path) {
            let file = temporary.file();
            file.set_permissions(old.permissions()).map_err(cannot)?;
            #[cfg(unix)]
            {
                use std::os::unix::fs::MetadataExt;
                // Keeping the owner needs privileges; without them the file is the caller's,
                // as any newly written file would be.
                let _ = std::os::unix::fs::fchown(file, Some(old.uid()), Some(old.gid()));
            }
        }
        Ok(temporary)
    }

    fn file(&self) -> &File {
        self.file
            .as_ref()
            .expect("present until persisted")
            .as_file()
    }

    /// Renames the file onto `path`.
    fn persist(mut self, path: &Path) -> io::Result<()> {
        let file = self.file.take().expect("present until persisted");
        interrupt::unregister_temporary(&self.path, || {
            file.persist(path).map(drop).map_err(|e| e.error)
        })
    }
}

impl Drop for Temporary {
    fn drop(&mut self) {
        if let Some(file) = self.file.take() {
            let _ = interrupt::unregister_temporary(&self.path, || file.close());
        }
    }
}

impl Write for Temporary {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.file
            .as_mut()
            .expect("present until persisted")
            .write(buf)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.file.as_mut().expect("present until persisted").flush()
    }
}

/// Where [`write_atomically`]'s closure writes: a temporary file, a file or device written
/// in place, or standard output; always buffered.
pub struct Output {
    sink: Sink,
}

enum Sink {
    Temporary(BufWriter<Temporary>),
    File(BufWriter<File>),
    Stdout(BufWriter<io::Stdout>),
    Stderr(BufWriter<io::Stderr>),
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        match &mut self.sink {
            Sink::Temporary(w) => w.write(buf),
            Sink::File(w) => w.write(buf),
            Sink::Stdout(w) => w.write(buf),
            Sink::Stderr(w) => w.write(buf),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match &mut self.sink {
            Sink::Temporary(w) => w.write_all(buf),
            Sink::File(w) => w.write_all(buf),
            Sink::Stdout(w) => w.write_all(buf),
            Sink::Stderr(w) => w.write_all(buf),
        }
    }
    fn flush(&mut self) -> io::Result<()> {
        match &mut self.sink {
            Sink::Temporary(w) => w.flush(),
            Sink::File(w) => w.flush(),
            Sink::Stdout(w) => w.flush(),
            Sink::Stderr(w) => w.flush(),
        }
    }
}

/// Runs `write` on the output `path` and completes it as its [`Destination`] requires: a
/// regular file is replaced only if everything succeeded and is never left half written;
/// anything else is written in place.
///
/// # Errors
/// Those of `write`, and [`Failure::Io`] for the file (a full device included).
pub fn write_atomically<T>(
    path: &Path,
    write: impl FnOnce(&mut Output, &str) -> Result<T, Failure>,
) -> Result<T, Failure> {
    let name = path.display().to_string();
    let destination = Destination::of(path)?;
    let sink = match &destination {
        Destination::Replace { path } | Destination::Overwrite { path } => {
            Sink::Temporary(BufWriter::new(Temporary::beside(path)?))
        }
        Destination::InPlace { path } => Sink::File(BufWriter::new(open_in_place(path, true)?)),
        Destination::Inherited(Stream::Stdout) => Sink::Stdout(BufWriter::new(io::stdout())),
        Destination::Inherited(Stream::Stderr) => Sink::Stderr(BufWriter::new(io::stderr())),
    };
    let mut out = Output { sink };
    let value = write(&mut out, &name)?;
    let fail = |e: io::Error| write_failure(&name, &e);
    match (out.sink, destination) {
        (Sink::Temporary(w), Destination::Replace { path }) => {
            let tmp = w.into_inner().map_err(|e| fail(e.into_error()))?;
            tmp.file().sync_all().map_err(fail)?;
            tmp.persist(&path).map_err(fail)?;
        }
        (Sink::Temporary(w), Destination::Overwrite { path }) => {
            let tmp = w.into_inner().map_err(|e| fail(e.into_error()))?;
            let mut source = tmp.file();
            source.rewind().map_err(fail)?;
            let mut file = open_in_place(&path, true)?;
            io::copy(&mut source, &mut file).map_err(fail)?;
            file.sync_all().map_err(fail)?;
        }
        (Sink::File(w), _) => {
            w.into_inner().map_err(|e| fail(e.into_error()))?;
        }
        (Sink::Stdout(mut w), _) => w.flush().map_err(fail)?,
        (Sink::Stderr(mut w), _) => w.flush().map_err(fail)?,
        (Sink::Temporary(_), _) => unreachable!("a temporary file only for a regular file"),
    }
    Ok(value)
}

/// Writes `bytes` to `path` (see [`write_atomically`]).
///
/// # Errors
/// [`Failure::Io`].
pub fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> Result<(), Failure> {
    write_atomically(path, |out, name| {
        out.write_all(bytes).map_err(|e| write_failure(name, &e))
    })
}

/// Prints `text` on standard output.
///
/// # Errors
/// [`Failure::Io`] or [`Failure::BrokenPipe`].
pub fn print_stdout(text: &str) -> Result<(), Failure> {
    let mut out = io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .map_err(|e| write_failure("standard output", &e))
}

/// Prints a JSON document (pretty, one trailing newline) on standard output.
///
/// # Errors
/// As [`print_stdout`].
pub fn print_json(value: &serde_json::Value) -> Result<(), Failure> {
    let mut text = serde_json::to_string_pretty(value).unwrap_or_else(|_| "null".to_owned());
    text.push('\n');
    print_stdout(&text)
}

/// A float for JSON: non-finite values (which JSON lacks) become `null`.
pub fn json_f64(x: f64) -> serde_json::Value {
    serde_json::Number::from_f64(x).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn destinations_follow_links_and_tell_files_from_devices() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("a.txt");
        assert_eq!(
            Destination::of(&file).unwrap(),
            Destination::Replace { path: file.clone() }
        );
        fs::write(&file, "x").unwrap();
        let link = dir.path().join("link");
        std::os::unix::fs::symlink("a.txt", &link).unwrap();
        assert_eq!(
            Destination::of(&link).unwrap(),
            Destination::Replace {
                path: dir.path().join("a.txt")
            }
        );
        let dangling = dir.path().join("dangling");
        std::os::unix::fs::symlink("sub/../new.txt", &dangling).unwrap();
        assert_eq!(
            Destination::of(&dangling).unwrap(),
            Destination::Replace {
                path: dir.path().join("sub/../new.txt")
            }
        );
        fs::hard_link(&file, dir.path().join("b.txt")).unwrap();
        assert_eq!(
            Destination::of(&file).unwrap(),
            Destination::Overwrite { path: file.clone() }
        );
        let looped = dir.path().join("loop");
        std::os::unix::fs::symlink("loop", &looped).unwrap();
        assert!(
            matches!(Destination::of(&looped), Err(Failure::Io(m)) if m.contains("symbolic links"))
        );
        assert!(
            matches!(Destination::of(dir.path()), Err(Failure::Io(m)) if m.contains("directory"))
        );
        assert_eq!(
            Destination::of(Path::new("/dev/stdout")).unwrap(),
            Destination::Inherited(Stream::Stdout)
        );
        assert_eq!(
            Destination::of(Path::new("/dev/stderr")).unwrap(),
            Destination::Inherited(Stream::Stderr)
        );
    }
}
