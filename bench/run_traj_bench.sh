#!/usr/bin/env bash
# posekit eval vs evo 1.38 at 200,000 poses (APE with SE(3) alignment, RPE delta 1 frame,
# RPE delta 10 m): see bench/traj_bench.py. Not part of the test suite.
#
#   bench/run_traj_bench.sh            # k = 3
#   bench/run_traj_bench.sh -k 5
#
# Sets up what it needs, idempotently: a venv with evo 1.38 (target/evo-venv, or
# $EVO_VENV), the release build of the posekit binary; then runs bench/traj_bench.py,
# which writes bench/results/traj_bench.{md,json}.
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
ROOT="$(dirname "$HERE")"
VENV="${EVO_VENV:-$ROOT/target/evo-venv}"
if ! "$VENV/bin/python" -c "import evo, numpy" 2>/dev/null; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install -q "evo==1.38.*"
fi
cd "$ROOT"
cargo build --release --locked -q -p posekit-cli
exec "$VENV/bin/python" bench/traj_bench.py --evo "$VENV/bin" --posekit target/release/posekit "$@"
