//! The interoperability features (src/interop/), each against the library it speaks with:
//! round trips, and agreement with that library's own conversions on the mpmath accuracy
//! fixtures (tests/fixtures/rotations.jsonl). One module per feature, compiled with it;
//! `cargo test -p posekit --test interop --all-features` runs them all.

mod fixtures;

#[cfg(feature = "approx")]
mod approx;
#[cfg(feature = "bytemuck")]
mod bytemuck;
#[cfg(feature = "glam")]
mod glam;
#[cfg(feature = "mint")]
mod mint;
#[cfg(feature = "nalgebra")]
mod nalgebra;
#[cfg(feature = "serde")]
mod serde;
