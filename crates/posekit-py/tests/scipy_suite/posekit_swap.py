"""pytest plugin: SciPy's own ``scipy.spatial.transform`` tests, run against posekit.

Loaded with ``-p posekit_swap`` (see ``run_tests.sh``) before SciPy's test modules are
imported, it puts posekit's classes where those modules import them from, so that every
``from scipy.spatial.transform import Rotation, Slerp, RotationSpline, RigidTransform`` in
SciPy 1.17.1's ``scipy/spatial/transform/tests`` gets posekit's. The tests excluded (SciPy
internals, array-API backends other than NumPy) are listed in ``excluded.py`` beside this
file, each with its reason; a test skipped for any other reason fails the run.
"""

import pytest
import scipy.spatial.transform as _st

import posekit
from excluded import EXCLUDED

SWAPPED = ("Rotation", "Slerp", "RotationSpline", "RigidTransform")


def _swap():
    # SciPy's test modules look their functions up in SciPy's table of array-API
    # capabilities (`make_xp_test_case(Rotation.as_quat)`): give posekit's methods the
    # entries of SciPy's methods of the same names, so the marks (NumPy: none) are SciPy's.
    from scipy._lib._array_api import xp_capabilities_table as table

    for name in SWAPPED:
        ours, theirs = getattr(posekit, name), getattr(_st, name)
        for attr, value in vars(theirs).items():
            key = getattr(value, "__func__", value)
            if key in table and hasattr(ours, attr):
                mine = getattr(ours, attr)
                table[getattr(mine, "__func__", mine)] = table[key]
        setattr(_st, name, ours)


_swap()


def _key(item):
    """`file::test` of a collected item (its parametrization dropped)."""
    return item.nodeid.rsplit("/", 1)[-1].split("[", 1)[0]


def pytest_collection_modifyitems(config, items):
    seen = set()
    for item in items:
        reason = EXCLUDED.get(_key(item))
        if reason is not None:
            seen.add(_key(item))
            item.add_marker(pytest.mark.skip(reason=f"excluded: {reason}"))
    missing = set(EXCLUDED) - seen
    if missing and not config.getoption("keyword"):
        raise pytest.UsageError(f"excluded.py names tests that were not collected: {sorted(missing)}")


def pytest_runtest_logreport(report):
    # only the listed exclusions may skip: anything else skipped is a failure
    if report.skipped and not str(report.longrepr).count("excluded: "):
        report.outcome = "failed"
        report.longrepr = f"skipped without being listed in excluded.py: {report.longrepr}"


def pytest_report_header(config):
    return [
        "posekit_swap: scipy.spatial.transform."
        + ", ".join(SWAPPED)
        + f" are posekit {posekit.__version__}'s (from {posekit.__file__}); "
        + f"{len(EXCLUDED)} tests excluded (excluded.py)"
    ]
