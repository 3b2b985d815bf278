"""posekit on Dask (examples/dask_rotations.py at a small size): the threaded and the
processes schedulers give the bits of one in-memory call, and every class that can cross a
process boundary does so and works there."""

import sys
from pathlib import Path

import numpy as np
import pytest

import dask  # dask[array]: a test dependency (run_tests.sh)

import posekit
from posekit import pgo
from posekit.camera import BrownConrady, Camera, Intrinsics

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "examples"))
from dask_rotations import on_dask, pipeline  # noqa: E402

DATA = Path(__file__).resolve().parents[3] / "examples" / "parking-garage.g2o"


@pytest.mark.parametrize("scheduler", ["threads", "processes"])
def test_map_blocks_is_bit_identical_to_one_call(scheduler):
    q = np.random.default_rng(5).normal(size=(40_000, 4))
    got = on_dask(q, 9_000).compute(scheduler=scheduler, num_workers=2)
    np.testing.assert_array_equal(got, pipeline(q))


def use(obj):
    """Something each object does, as arrays and numbers."""
    t = np.linspace(0.0, 3.0, 7)
    if isinstance(obj, posekit.Rotation):
        return obj.as_euler("ZYX")
    if isinstance(obj, posekit.RigidTransform):
        return obj.apply([1.0, 2.0, 3.0])
    if isinstance(obj, (posekit.Slerp, posekit.RotationSpline)):
        return obj(t).as_quat()
    if isinstance(obj, Camera):
        return obj.project([[0.1, 0.2, 2.0]])
    if isinstance(obj, pgo.PoseGraph):
        return obj.evaluate(obj.initial)
    if isinstance(obj, pgo.OptimizeResult):
        return (obj.poses, obj.cost, obj.evaluate("chordal"))
    raise TypeError(type(obj))


def test_every_class_crosses_a_process_boundary():
    rng = np.random.default_rng(2)
    keys = posekit.Rotation.from_quat(rng.normal(size=(4, 4)))
    g = pgo.read_g2o(DATA)
    objects = [
        posekit.Rotation.from_quat(rng.normal(size=(3, 4))),
        posekit.RigidTransform.from_exp_coords(rng.normal(size=(3, 6))),
        posekit.Slerp(np.arange(4.0), keys),
        posekit.RotationSpline(np.arange(4.0), keys),
        Camera(Intrinsics(500.0, 500.0, 320.0, 240.0), BrownConrady(k1=-0.1)),
        g,
        pgo.optimize(g, max_iterations=3),
    ]
    tasks = [dask.delayed(use)(o) for o in objects]
    # the objects travel to the worker processes (pickled), are used there, results back
    remote = dask.compute(*tasks, scheduler="processes", num_workers=2)
    for o, r in zip(objects, remote):
        local = use(o)
        if isinstance(local, tuple):
            for x, y in zip(local, r):
                np.testing.assert_array_equal(x, y)
        else:
            np.testing.assert_array_equal(local, r)
    # and objects made in a worker come back
    made = dask.compute(dask.delayed(posekit.Rotation.from_rotvec)([0.1, 0.2, 0.3]), scheduler="processes")[0]
    np.testing.assert_array_equal(made.as_quat(), posekit.Rotation.from_rotvec([0.1, 0.2, 0.3]).as_quat())
