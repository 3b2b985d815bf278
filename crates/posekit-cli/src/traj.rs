//! The command line's side of `posekit-traj`: its errors as exit codes, and the readers
//! with those errors.

use crate::Failure;
pub use posekit_traj::format::{
    column_message, read_bytes, FormatChoice as FormatArg, ReadSettings, WriteSettings,
};
pub use posekit_traj::{PoseFormat, Trajectory};
use std::io::BufRead;
use std::path::Path;

impl From<posekit_traj::Error> for Failure {
    fn from(e: posekit_traj::Error) -> Self {
        match &e {
            posekit_traj::Error::Io { source, .. }
                if source.kind() == std::io::ErrorKind::BrokenPipe =>
            {
                Self::BrokenPipe
            }
            posekit_traj::Error::Io { .. } => Self::Io(e.to_string()),
            _ => Self::Input(e.to_string()),
        }
    }
}

/// Reads a pose file (`-` is standard input); see [`posekit_traj::format::read_path`].
///
/// # Errors
/// [`Failure::Io`] or [`Failure::Input`].
pub fn read_path(
    path: &Path,
    format: FormatArg,
    settings: &ReadSettings,
) -> Result<Trajectory, Failure> {
    Ok(posekit_traj::format::read_path(path, format, settings)?)
}

/// Tells a pose file's format; see [`posekit_traj::format::detect`].
///
/// # Errors
/// [`Failure::Input`].
pub fn detect(name: &str, path: &Path, bytes: &[u8]) -> Result<PoseFormat, Failure> {
    Ok(posekit_traj::format::detect(name, path, bytes)?)
}

/// Reads a whole stream (standard input).
///
/// # Errors
/// [`Failure::Io`].
pub fn slurp(name: &str, input: impl BufRead) -> Result<Vec<u8>, Failure> {
    Ok(posekit_traj::format::slurp(name, input)?)
}

/// The vertices of a parsed g2o file; see [`posekit_traj::format::trajectory_of_g2o`].
///
/// # Errors
/// [`Failure::Input`].
pub fn trajectory_of_g2o(
    name: &str,
    file: &posekit_pgo::g2o::G2oFile,
) -> Result<Trajectory, Failure> {
    Ok(posekit_traj::format::trajectory_of_g2o(name, file)?)
}
