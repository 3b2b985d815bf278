#!/usr/bin/env bash
# What a release needs beyond the test suite (CI runs it after scripts/test.sh):
# 1. every feature of the core alone — built without `std` too, and tested (the unit tests
#    and tests/interop, the only tests that depend on a feature; the full suite with all
#    features together is scripts/test.sh). The list is read from the manifest, so a new
#    feature is checked without editing this file.
# 2. the minimum supported Rust version of the dependencies (scripts/check-msrv.py).
# 3. `cargo package` of the library crates, which builds each from its packaged sources
#    (posekit-pgo against the packaged posekit, through cargo's temporary local registry).
#
#   bash scripts/check-release.sh
set -euo pipefail
cd "$(dirname "$0")/.."
features=$(cargo metadata --no-deps --format-version 1 --locked | python3 -c '
import json, sys
meta = json.load(sys.stdin)
core = next(p for p in meta["packages"] if p["name"] == "posekit")
print(" ".join(f for f in sorted(core["features"]) if f not in ("default", "std")))')
echo "posekit features: $features"
for feature in $features; do
    echo "== posekit --features $feature (without std: check; with std: unit and interop tests)"
    cargo check -p posekit --no-default-features --features "$feature" --locked
    cargo test -p posekit --features "$feature" --locked --lib --test interop -q
done
python3 scripts/check-msrv.py
cargo package -p posekit -p posekit-pgo --locked
