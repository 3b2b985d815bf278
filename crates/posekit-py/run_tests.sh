#!/usr/bin/env bash
# Builds the Python bindings as a user would install them and runs their tests, from a fresh
# clone:
#
#   bash crates/posekit-py/run_tests.sh [pytest arguments for tests/]
#
# 1. A build venv under the workspace's target/ (gitignored, created once): maturin, and the
#    test dependencies (numpy, scipy==1.17.1, pytest, hypothesis, dask[array]); their
#    wheels are kept in target/py-wheelhouse, so that step 3 installs offline.
# 2. `maturin build --release` builds the wheel (cargo's incremental cache in target/) into
#    target/wheels/; it is also installed into the build venv (for the benchmarks).
# 3. A fresh venv (target/py-test-venv, recreated every run) gets the wheel and the test
#    dependencies, and the tests run there, against the installed package:
#    - tests/ (posekit's own suite: SciPy as the oracle, property tests, pickling, threads,
#      Dask);
#    - SciPy 1.17.1's own scipy/spatial/transform/tests with SciPy's classes swapped for
#      posekit's (tests/scipy_suite: the plugin and the list of excluded tests).
# Set PYTHON to choose the interpreter (default python3).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
python="${PYTHON:-python3}"
venv="${POSEKIT_PY_VENV:-$root/target/py-venv}"
wheelhouse="$root/target/py-wheelhouse"
test_venv="$root/target/py-test-venv"
test_deps="numpy scipy==1.17.1 pytest hypothesis dask[array]"
deps="maturin>=1.9.4,<2 $test_deps"

if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
stamp="$venv/.posekit-test-deps"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$deps" ]; then
    "$venv/bin/python" -m pip install --quiet --upgrade pip
    # shellcheck disable=SC2086
    "$venv/bin/python" -m pip install --quiet $deps
    # shellcheck disable=SC2086
    "$venv/bin/python" -m pip wheel --quiet --wheel-dir "$wheelhouse" $test_deps
    echo "$deps" > "$stamp"
fi

# The wheel, as `maturin build --release` makes it (the README's build command).
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
wheels="$root/target/wheels"
rm -f "$wheels"/posekit-*.whl
"$venv/bin/maturin" build --release --quiet --manifest-path "$here/Cargo.toml" --out "$wheels" \
    --interpreter "$venv/bin/python"
wheel="$(ls "$wheels"/posekit-*.whl)"
"$venv/bin/python" -m pip install --quiet --no-deps --force-reinstall "$wheel"

# A fresh venv with the wheel: the tests see what a user of the wheel sees.
"$python" -m venv --clear "$test_venv"
# shellcheck disable=SC2086
"$test_venv/bin/python" -m pip install --quiet --no-index --find-links "$wheelhouse" $test_deps
"$test_venv/bin/python" -m pip install --quiet --no-index --no-deps "$wheel"
py="$test_venv/bin/python"

status=0
cd "$here"
# tests/ must import the installed package, not the sources: test_package checks it.
POSEKIT_EXPECT_INSTALLED="$test_venv" "$py" -m pytest -q -p no:cacheprovider tests \
    --ignore=tests/scipy_suite "$@" || status=$?

scipy_dir="$("$py" -c 'import os, scipy; print(os.path.dirname(scipy.__file__))')"
echo "SciPy 1.17.1's scipy/spatial/transform/tests against posekit (tests/scipy_suite):"
(cd "$scipy_dir" && env -u SCIPY_ARRAY_API PYTHONPATH="$here/tests/scipy_suite" "$py" -m pytest \
    -q -p no:cacheprovider -p posekit_swap --rootdir="$scipy_dir" --confcutdir="$scipy_dir" \
    spatial/transform/tests) || status=$?
exit "$status"
