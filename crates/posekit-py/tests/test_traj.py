"""posekit.traj against evo 1.38's values (the committed evo_expected.json of posekit-traj,
made by evo itself) and against NumPy on small cases."""

import json
import pathlib

import numpy as np
import pytest

import posekit
import posekit.traj as pt

DATA = pathlib.Path(__file__).resolve().parents[2] / "posekit-traj" / "tests" / "data"
EXPECTED = json.loads((DATA / "evo_expected.json").read_text())


def case(name):
    return next(c for c in EXPECTED["cases"] if c["name"] == name)


def close(actual, expected, rtol=1e-9):
    actual, expected = np.asarray(actual, float), np.asarray(expected, float)
    assert actual.shape == expected.shape
    assert np.all(np.abs(actual - expected) <= rtol * np.abs(expected) + 1e-15), (
        np.max(np.abs(actual - expected) / np.maximum(np.abs(expected), 1e-300)))


@pytest.fixture(scope="module")
def fr2():
    return pt.read(DATA / "evo" / "fr2_desk_groundtruth.txt", "tum"), pt.read(
        DATA / "evo" / "fr2_desk_ORB.txt", "tum")


def test_ape_and_rpe_are_evos(fr2):
    gt, est = fr2
    for name, kwargs, fn in [
        ("tum ape trans sim3", dict(align="sim3"), pt.ape),
        ("tum ape rot-deg se3 interpolate", dict(relation="rot-deg", align="se3",
                                                 sync="interpolate"), pt.ape),
        ("tum rpe trans 0.5m", dict(delta=0.5, delta_unit="m", align="sim3"), pt.rpe),
        ("tum rpe rot-deg 5deg all", dict(relation="rot-deg", delta=5, delta_unit="deg",
                                          all_pairs=True), pt.rpe),
    ]:
        want = case(name)
        r = fn(gt, est, **kwargs)
        assert r.title == want["title"]
        assert r.matched == want["matched"]
        close(r.errors, want["errors"])
        for k, v in want["stats"].items():
            close(r.stats[k], v)


def test_kitti_as_written_and_the_devkit():
    gt = pt.read(DATA / "evo" / "KITTI_00_gt.txt")
    est = pt.read(DATA / "evo" / "KITTI_00_ORB.txt")
    assert gt.stamps is None and gt.format == "kitti"
    want = case("kitti ape rot-part se3")
    r = pt.ape(gt, est, relation="rot-part", align="se3", matrices="as-written")
    close(r.errors, want["errors"])
    k = pt.kitti(gt, est, matrices="as-written").kitti
    close(k["translation_percent"], EXPECTED["kitti_devkit"]["translation_percent"])
    close(k["rotation_deg_per_m"], EXPECTED["kitti_devkit"]["rotation_deg_per_m"])


def test_trajectories_are_stamps_and_rigid_transforms(tmp_path):
    rng = np.random.default_rng(3)
    q = rng.normal(size=(20, 4))
    t = rng.normal(size=(20, 3))
    poses = posekit.RigidTransform.from_components(t, posekit.Rotation.from_quat(q))
    stamps = np.arange(20) * 0.1 + 5.0
    traj = pt.Trajectory(poses, stamps, name="mine")
    assert len(traj) == 20 and traj.name == "mine"
    np.testing.assert_array_equal(traj.stamps, stamps)
    np.testing.assert_allclose(traj.positions, t, rtol=0, atol=0)
    # Written as TUM and read back: the same numbers (shortest round-trip digits).
    path = tmp_path / "a.tum"
    assert pt.write(traj, path, "tum") == 20
    back = pt.read(path)
    np.testing.assert_array_equal(back.stamps, stamps)
    np.testing.assert_array_equal(back.poses.as_matrix(), traj.poses.as_matrix())
    # A bag too.
    pt.write(traj, tmp_path / "a.bag", "bag", topic="/p")
    bag = pt.read(f"{tmp_path / 'a.bag'}:/p")
    np.testing.assert_array_equal(bag.positions, traj.positions)
    # A known offset: APE = its length; SE(3) alignment removes it.
    moved = pt.Trajectory(posekit.RigidTransform.from_translation([0.3, 0.4, 0]) * poses, stamps)
    r = pt.ape(traj, moved)
    close(r.errors, np.full(20, 0.5), 1e-15)
    assert pt.ape(traj, moved, align="se3").stats["max"] < 1e-12
    with pytest.raises(ValueError, match="no matching timestamps"):
        pt.ape(traj, pt.Trajectory(poses, stamps + 100.0))
    with pytest.raises(ValueError, match="unknown alignment"):
        pt.ape(traj, moved, align="se4")


def test_association_is_nearest_within_the_tolerance():
    pairs = pt.associate([0.0, 1.0], [0.0, 0.004, 0.996, 1.0, 2.0], 0.01)
    np.testing.assert_array_equal(pairs, [[0, 0], [1, 3]])


def test_missing_files_and_bad_lines(tmp_path):
    with pytest.raises(FileNotFoundError):
        pt.read(tmp_path / "nope.tum")
    bad = tmp_path / "bad.tum"
    bad.write_text("0 0 0 0 0 0 0 1\n1 2 3\n")
    with pytest.raises(ValueError, match="bad.tum:2: expected 8 values"):
        pt.read(bad)
