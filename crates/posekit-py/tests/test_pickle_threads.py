"""Pickle, copy and deepcopy of every class (Dask, Ray and multiprocessing move objects
between processes by pickling), and threads reading and writing one object (issue 14,
item 2: SciPy raises nothing there)."""

import copy
import pickle
import threading
from pathlib import Path

import numpy as np
import pytest

from posekit import RigidTransform, Rotation, RotationSpline, Slerp, pgo
from posekit.camera import BrownConrady, Camera, Intrinsics, KannalaBrandt

DATA = Path(__file__).resolve().parents[3] / "examples" / "parking-garage.g2o"


def make_objects():
    rng = np.random.default_rng(1)
    keys = Rotation.from_quat(rng.normal(size=(5, 4)))
    graph = pgo.read_g2o(DATA)
    return {
        "Rotation single": Rotation.from_quat(rng.normal(size=4)),
        "Rotation batch": Rotation.from_quat(rng.normal(size=(3, 2, 4))),
        "RigidTransform": RigidTransform.from_exp_coords(rng.normal(size=(4, 6))),
        "RigidTransform normalize=False": RigidTransform(np.eye(4), normalize=False),
        "Slerp": Slerp(np.arange(5.0), keys),
        "RotationSpline": RotationSpline(np.arange(5.0), keys),
        "Intrinsics": Intrinsics(500.0, 510.0, 320.0, 240.0, 0.5),
        "BrownConrady": BrownConrady(-0.1, 0.01, 1e-3, -2e-3, 1e-4),
        "KannalaBrandt": KannalaBrandt(0.1, -0.01, 0.001, 1e-4),
        "Camera": Camera(Intrinsics(500.0, 500.0, 320.0, 240.0), BrownConrady(k1=-0.1)),
        "Camera fisheye": Camera(np.diag([400.0, 400.0, 1.0]), KannalaBrandt(0.1)),
        "Camera pinhole": Camera(np.diag([400.0, 400.0, 1.0])),
        "PoseGraph": graph,
        "OptimizeResult": pgo.optimize(graph, max_iterations=5),
    }


def observe(obj):
    """What an object shows, as plain values (to compare a copy with its original)."""
    t = np.linspace(0.0, 4.0, 9)
    pts = np.array([[0.1, -0.2, 2.0], [0.3, 0.1, 3.0]])
    if isinstance(obj, Rotation):
        return obj.as_quat()
    if isinstance(obj, RigidTransform):
        return obj.as_matrix()
    if isinstance(obj, Slerp):
        return obj(t).as_quat()
    if isinstance(obj, RotationSpline):
        return np.concatenate([obj(t).as_quat().ravel(), obj(t, 1).ravel(), obj(t, 2).ravel()])
    if isinstance(obj, Intrinsics):
        return obj.as_array()
    if isinstance(obj, (BrownConrady, KannalaBrandt)):
        return obj.coeffs
    if isinstance(obj, Camera):
        return obj.project(pts)
    if isinstance(obj, pgo.PoseGraph):
        return (obj.ids, obj.edges, obj.measurements, obj.information, obj.initial,
                obj.fixed_ids, obj.evaluate(obj.initial))
    if isinstance(obj, pgo.OptimizeResult):
        return (obj.poses, obj.ids, obj.cost, obj.initial_cost, obj.objective, obj.iterations,
                obj.termination, obj.converged, obj.stages, obj.timings, obj.gauge_ids,
                obj.information_repaired, obj.summary(), obj.evaluate("chordal"),
                observe(obj.graph))
    raise TypeError(type(obj))


def same(a, b):
    if isinstance(a, (tuple, list)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b)
    return a == b


OBJECTS = make_objects()


@pytest.mark.parametrize("name", list(OBJECTS))
@pytest.mark.parametrize("how", ["pickle", "copy", "deepcopy"])
def test_round_trip_keeps_everything(name, how):
    obj = OBJECTS[name]
    twin = {
        "pickle": lambda o: pickle.loads(pickle.dumps(o, protocol=pickle.HIGHEST_PROTOCOL)),
        "copy": copy.copy,
        "deepcopy": copy.deepcopy,
    }[how](obj)
    assert type(twin) is type(obj)
    assert same(observe(twin), observe(obj))


def test_every_public_class_is_covered():
    import posekit

    classes = {posekit.Rotation, posekit.RigidTransform, posekit.Slerp, posekit.RotationSpline}
    for mod in (posekit.camera, posekit.pgo):
        classes |= {getattr(mod, n) for n in mod.__all__ if isinstance(getattr(mod, n), type)}
    assert classes == {type(o) for o in OBJECTS.values()}


def test_copies_are_independent():
    r = Rotation.from_quat(np.random.default_rng(2).normal(size=(3, 4)))
    c = copy.copy(r)
    c[0] = Rotation.identity()
    assert not np.array_equal(r.as_quat()[0], c.as_quat()[0])


@pytest.mark.parametrize("cls", [Rotation, RigidTransform])
def test_one_writer_and_three_readers(cls):
    # SciPy raises nothing here; posekit raised "Already borrowed" on 99.9 % of the writes
    n = 50_000  # above the threshold where reads release the GIL
    if cls is Rotation:
        a, b = Rotation.identity(n), Rotation.from_rotvec([0.0, 0.0, 0.5])
        read = lambda o: o.as_euler("xyz")  # noqa: E731
    else:
        a, b = RigidTransform.identity(n), RigidTransform.from_translation([1.0, 2.0, 3.0])
        read = lambda o: o.as_matrix()  # noqa: E731
    valid = [read(cls.identity()), read(b)]
    errors, stop = [], threading.Event()

    def writer():
        try:
            for k in range(300):
                a[k % n] = b
                a[(k * 7919) % n] = cls.identity()
        except Exception as e:  # noqa: BLE001
            errors.append(e)
        finally:
            stop.set()

    def reader():
        try:
            while not stop.is_set():
                out = read(a)
                # every item is one of the two values written, never a mix
                for item in out[:: n // 50]:
                    assert any(np.array_equal(item, v) for v in valid)
        except Exception as e:  # noqa: BLE001
            errors.append(e)

    threads = [threading.Thread(target=writer)] + [threading.Thread(target=reader) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []


def test_reading_an_input_array_that_another_thread_writes():
    # the conversion copies what it reads (atomically); each output is a rotation of one of
    # the values the writer stored, and nothing crashes
    q = np.tile([0.0, 0.0, 0.0, 1.0], (200_000, 1))
    stop, errors = threading.Event(), []

    def writer():
        v = 1.0
        while not stop.is_set():
            q[:, 3] = v  # numpy releases the GIL in large assignments
            v = 2.0 if v == 1.0 else 1.0

    w = threading.Thread(target=writer)
    w.start()
    try:
        for _ in range(20):
            r = Rotation.from_quat(q)
            np.testing.assert_array_equal(r.as_quat()[::997], np.tile([0.0, 0, 0, 1], (201, 1)))
    except Exception as e:  # noqa: BLE001
        errors.append(e)
    finally:
        stop.set()
        w.join()
    assert errors == []
