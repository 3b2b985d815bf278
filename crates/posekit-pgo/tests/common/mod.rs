//! Paths to the data sets, shared by the integration tests.
#![allow(dead_code)] // each test file uses its own subset

use std::path::{Path, PathBuf};

/// A file shipped with the crate (`tests/data/`).
pub fn shipped(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data")
        .join(name)
}

/// A benchmark file of the workplace's shared data (`../../../shared/data/pgo`), or `None`
/// (with a note on stderr) where it is absent, e.g. on a fresh clone elsewhere.
pub fn shared(name: &str) -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/data/pgo")
        .join(name);
    if p.exists() {
        Some(p)
    } else {
        eprintln!(
            "skipped {name}: {} not found (shared data absent)",
            p.display()
        );
        None
    }
}

/// `|a/b − 1|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}
