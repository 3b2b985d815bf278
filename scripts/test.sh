#!/usr/bin/env bash
# The whole posekit test suite, from a fresh clone: everything it needs is installed here
# (Rust crates by cargo from the lock file; a Python venv under target/ with maturin,
# pytest, numpy and SciPy for the bindings).
#
#   bash scripts/test.sh
#
# 1. Rust: unit, property (proptest), accuracy (mpmath/SciPy/OpenCV fixtures), compile-fail,
#    CLI integration (evo reference values), pose-graph and documentation tests of every crate.
#    The core crate also builds without `std` (its `no_std` configuration).
# 2. Python: builds the bindings (crates/posekit-py) and runs their pytest suite against SciPy.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo test --workspace --all-features --locked
cargo check -p posekit --no-default-features --locked
bash crates/posekit-py/run_tests.sh
