//! SIGINT and SIGTERM: what a signal does to a running command.
//!
//! A thread of its own waits for the signals (signal-hook's iterator, so nothing runs in a
//! signal handler). On a signal, every temporary output file still registered here is
//! removed and the process ends by the signal, as it would have without a handler. So no
//! half-written `.tmp` file is ever left behind.

use std::io;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

/// Temporary files to remove if a signal ends the process.
static TEMPORARIES: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

fn temporaries() -> MutexGuard<'static, Vec<PathBuf>> {
    TEMPORARIES.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Starts the thread that handles SIGINT and SIGTERM. Without it (or if it cannot start)
/// the signals keep their default action.
pub fn install() {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
            return;
        };
        let _ = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    end_by(signal);
                }
            });
    }
}

/// Removes the registered temporary files and ends the process by `signal` (its default
/// action), holding the registry's lock so that no new temporary file appears meanwhile.
#[cfg(unix)]
fn end_by(signal: i32) -> ! {
    let files = temporaries();
    for path in files.iter() {
        let _ = std::fs::remove_file(path);
    }
    let _ = signal_hook::low_level::emulate_default_handler(signal);
    // The default action of SIGINT and SIGTERM ends the process; should it not have:
    std::process::exit(128 + signal);
}

/// Creates a temporary file with `create` and registers its path, under the registry's lock
/// (a signal cannot end the process between the two).
///
/// # Errors
/// Those of `create`.
pub fn register_temporary(
    create: impl FnOnce() -> io::Result<tempfile::NamedTempFile>,
) -> io::Result<tempfile::NamedTempFile> {
    let mut files = temporaries();
    let file = create()?;
    files.push(file.path().to_path_buf());
    Ok(file)
}

/// Runs `finish` (which renames or removes the temporary file at `path`) and unregisters
/// `path`, under the registry's lock.
///
/// # Errors
/// Those of `finish`.
pub fn unregister_temporary<T>(
    path: &Path,
    finish: impl FnOnce() -> io::Result<T>,
) -> io::Result<T> {
    let mut files = temporaries();
    let result = finish();
    files.retain(|p| p != path);
    result
}
