"""posekit.pgo against independent references: the objectives GTSAM 4.3, g2o and SE-Sync
computed on the shipped files (crates/posekit-pgo/tests/data/oracle.json, made by
oracle/objectives.py), the optimum ½χ² GTSAM's LM reaches from its chordal start, and
self-consistency (evaluate of the returned poses, write/re-read, the fixed gauge)."""

import json
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import posekit
from posekit import pgo

ROOT = Path(__file__).resolve().parents[3]
DATA = ROOT / "crates/posekit-pgo/tests/data"
ORACLE = json.loads((DATA / "oracle.json").read_text())["datasets"]
PARKING = ROOT / "examples/parking-garage.g2o"
SHARED = ROOT.parent / "shared/data/pgo"


def rel(a, b):
    return abs(a - b) / abs(b)


def gtsam_optimum(name):
    return ORACLE[name]["gtsam_lm_from_chordal"]["half_chi2"]


@pytest.fixture(scope="module")
def small():
    g = pgo.read_g2o(DATA / "smallGrid3D.g2o")
    return g, pgo.optimize(g)


def test_read_g2o_and_the_graph(tmp_path):
    g = pgo.read_g2o(str(DATA / "tinyGrid3D.g2o"))
    assert (g.dim, g.num_vertices, g.num_edges) == (3, 9, 11)
    assert g.ids.tolist() == list(range(9))
    assert g.initial.shape == (9, 7)
    assert np.allclose(np.linalg.norm(g.initial[:, 3:], axis=1), 1.0)
    assert g.edges.shape == (11, 2) and g.measurements.shape == (11, 7)
    info = g.information
    assert info.shape == (11, 6, 6) and np.array_equal(info, np.swapaxes(info, 1, 2))
    assert "num_vertices=9" in repr(g)
    # the first VERTEX line of the file, parsed independently
    first = next(line for line in (DATA / "tinyGrid3D.g2o").read_text().splitlines() if line.startswith("VERTEX"))
    assert np.allclose(g.initial[0], [float(x) for x in first.split()[2:9]], rtol=0, atol=1e-15)


@pytest.mark.parametrize("name", ["tinyGrid3D.g2o", "smallGrid3D.g2o"])
def test_objectives_at_the_file_poses_equal_gtsam_g2o_and_sesync(name):
    g = pgo.read_g2o(DATA / name)
    ref = ORACLE[name]["initial"]
    assert rel(g.evaluate(g.initial), ref["gtsam_half_chi2"]) < 1e-11
    # g2opy reads the file's quaternions (unit to ~1e-7) as they are, posekit normalises
    # them: 5e-8 relative (the Rust oracle test's tolerance is 1e-7 too)
    assert rel(g.evaluate(g.initial, "g2o"), ref["g2o_chi2"]) < 1e-7
    assert rel(pgo.evaluate(g, g.initial, "chordal"), ref["sesync_f"]) < 1e-11


def test_optimize_reaches_gtsam_optimum_on_small_grid(small):
    g, r = small
    target = gtsam_optimum("smallGrid3D.g2o")
    assert r.cost <= target * (1 + 1e-6)
    assert r.cost >= target * (1 - 1e-4)  # a local optimum, not something else
    assert r.objective == "information" and r.converged
    # the reported cost is the objective at the returned poses, by an independent call
    assert rel(g.evaluate(r.poses), r.cost) < 1e-12
    assert rel(r.evaluate(), r.cost) < 1e-12
    assert rel(pgo.evaluate(g, r.as_rigid_transform()), r.cost) < 1e-12
    assert r.evaluate("chordal") > 0
    assert r.poses.shape == (125, 7)
    assert np.allclose(np.linalg.norm(r.poses[:, 3:], axis=1), 1.0, atol=1e-15)
    assert r.ids.tolist() == g.ids.tolist()
    assert r.graph is g


def test_the_gauge_is_held(small):
    g, r = small
    assert r.gauge_ids == [0]
    assert np.allclose(r.poses[0], g.initial[0], rtol=0, atol=1e-15)
    r2 = pgo.optimize(g, init="file", continuation=False)
    assert np.array_equal(r2.poses[0], g.initial[0])
    assert r2.cost <= gtsam_optimum("smallGrid3D.g2o") * (1 + 1e-6)


def test_written_poses_read_back_give_the_same_cost(small, tmp_path):
    g, r = small
    path = tmp_path / "out.g2o"
    r.write_g2o(path)
    again = pgo.read_g2o(path)
    assert (again.num_vertices, again.num_edges) == (g.num_vertices, g.num_edges)
    assert np.array_equal(again.measurements, g.measurements)
    assert np.allclose(again.initial, r.poses, rtol=0, atol=1e-15)
    assert rel(again.evaluate(again.initial), r.cost) < 1e-12
    # and the graph itself round-trips
    g.write_g2o(tmp_path / "same.g2o")
    same = pgo.read_g2o(tmp_path / "same.g2o")
    assert np.array_equal(same.initial, g.initial)
    assert np.array_equal(same.information, g.information)


def test_report(small):
    g, r = small
    assert [s["objective"] for s in r.stages] == ["chordal", "information"]
    assert sum(s["iterations"] for s in r.stages) == r.iterations
    assert r.stages[-1]["final_cost"] == pytest.approx(r.cost, rel=1e-12)
    assert r.termination in {"relative_decrease", "step_norm"}
    assert set(r.timings) == {"setup", "initialization", "optimization", "total"}
    assert all(v >= 0 for v in r.timings.values())
    assert r.information_repaired == 0
    assert "stage 1 (full)" in r.summary()
    one = pgo.optimize(g, continuation=False)
    assert [s["objective"] for s in one.stages] == ["information"]
    gn = pgo.optimize(g, method="gn")
    assert gn.cost <= gtsam_optimum("smallGrid3D.g2o") * (1 + 1e-6)
    robust = pgo.optimize(g, robust=("huber", 1.0), max_iterations=5)
    assert np.isfinite(robust.cost) and robust.cost >= r.cost * (1 - 1e-9)
    chordal = pgo.optimize(g, objective="chordal")
    assert chordal.objective == "chordal" and len(chordal.stages) == 1


def test_callback_gets_every_iteration_and_its_errors_propagate(small):
    g, _ = small
    reports = []
    r = pgo.optimize(g, callback=reports.append)
    assert len(reports) == r.iterations
    assert [x["stage"] for x in reports] == sorted(x["stage"] for x in reports)
    assert reports[-1]["cost"] == pytest.approx(r.cost, rel=1e-12)
    assert set(reports[0]) == {
        "stage", "objective", "iteration", "cost", "candidate_cost", "step_norm", "lambda",
        "accepted", "elapsed",
    }

    def bad(report):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here"):
        pgo.optimize(g, callback=bad)
    with pytest.raises(TypeError, match="callable"):
        pgo.optimize(g, callback=3)


@pytest.mark.skipif(not PARKING.exists(), reason="examples/parking-garage.g2o absent")
def test_parking_garage_reaches_gtsam_optimum_with_the_gil_released():
    g = pgo.read_g2o(PARKING)
    stamps = []
    done = threading.Event()

    def tick():
        while not done.is_set():
            stamps.append(time.perf_counter())
            time.sleep(0.0005)

    t = threading.Thread(target=tick)
    t.start()
    try:
        t0 = time.perf_counter()
        r = pgo.optimize(g)
        t1 = time.perf_counter()
    finally:
        done.set()
        t.join()
    # the other thread ran in the middle of the call: the solver did not hold the GIL
    lo, hi = t0 + 0.3 * (t1 - t0), t0 + 0.7 * (t1 - t0)
    assert any(lo < s < hi for s in stamps), (t1 - t0, len(stamps))
    target = gtsam_optimum("parking-garage.g2o")
    assert abs(target - 0.6341923996) < 1e-9
    assert r.cost <= target * (1 + 1e-6) and r.cost >= target * (1 - 1e-4)
    assert rel(g.evaluate(r.poses), r.cost) < 1e-12


@pytest.mark.skipif(not (SHARED / "intel.g2o").exists(), reason="shared/data/pgo/intel.g2o absent")
def test_intel_2d():
    g = pgo.read_g2o(SHARED / "intel.g2o")
    assert (g.dim, g.num_vertices, g.num_edges) == (2, 1728, 2512)
    ref = ORACLE["intel.g2o"]["initial"]
    assert rel(g.evaluate(g.initial), ref["gtsam_half_chi2"]) < 1e-11
    r = pgo.optimize(g)
    target = gtsam_optimum("intel.g2o")
    assert abs(target - 22.5021165) < 1e-6
    assert r.cost <= target * (1 + 1e-6) and r.cost >= target * (1 - 1e-4)
    assert r.poses.shape == (1728, 3)
    assert rel(g.evaluate(r.poses), r.cost) < 1e-12
    with pytest.raises(ValueError, match="2D"):
        r.as_rigid_transform()


def test_2d_graph_from_a_small_file(tmp_path):
    # a square with a loop closure, written here; its optimum is exact (zero cost)
    lines = [
        "VERTEX_SE2 0 0 0 0",
        "VERTEX_SE2 1 1.1 0 0",
        "VERTEX_SE2 2 1 1.2 1.5",
        "VERTEX_SE2 3 0 0.9 3.0",
    ]
    info = "1 0 0 1 0 1"
    half = np.pi / 2
    lines += [f"EDGE_SE2 {i} {i + 1} 1 0 {half} {info}" for i in range(3)]
    lines += [f"EDGE_SE2 3 0 1 0 {half} {info}"]
    path = tmp_path / "square.g2o"
    path.write_text("\n".join(lines) + "\n")
    g = pgo.read_g2o(path)
    assert g.dim == 2 and g.initial.shape == (4, 3) and g.information.shape == (4, 3, 3)
    r = pgo.optimize(g)
    assert r.cost < 1e-20
    expect = np.array([[0, 0, 0], [1, 0, half], [1, 1, np.pi], [0, 1, -half]])
    got = r.poses
    assert np.allclose(got[:, :2], expect[:, :2], atol=1e-9)
    assert np.allclose(np.cos(got[:, 2]), np.cos(expect[:, 2]), atol=1e-9)
    assert np.allclose(np.sin(got[:, 2]), np.sin(expect[:, 2]), atol=1e-9)


def test_errors(tmp_path, small):
    g, _ = small
    with pytest.raises(FileNotFoundError, match="nowhere.g2o"):
        pgo.read_g2o(tmp_path / "nowhere.g2o")
    bad = tmp_path / "bad.g2o"
    bad.write_text("VERTEX_SE2 0 0 0 0\nVERTEX_SE2 1 1 0 0\nEDGE_SE2 0 1 1 zero 0 1 0 0 1 0 1\n")
    with pytest.raises(ValueError, match=r"line 3, column \d+"):
        pgo.read_g2o(bad)
    bad.write_text("VERTEX_SE2 0 0 0 0\nFOO 1 2 3\n")
    with pytest.raises(ValueError, match="line 2"):
        pgo.read_g2o(bad)
    with pytest.raises(ValueError, match="objective"):
        pgo.optimize(g, objective="nope")
    with pytest.raises(ValueError, match="method"):
        pgo.optimize(g, method="sgd")
    with pytest.raises(ValueError, match="relative_tolerance"):
        pgo.optimize(g, relative_tolerance=-1.0)
    with pytest.raises(ValueError, match="kernel"):
        pgo.optimize(g, robust=("huber", 0.0))
    with pytest.raises(ValueError, match="huber"):
        pgo.optimize(g, robust=("tukey", 1.0))
    with pytest.raises(TypeError, match="PoseGraph"):
        pgo.optimize("smallGrid3D.g2o")
    with pytest.raises(ValueError, match=r"shape \(125, 7\)"):
        g.evaluate(np.zeros((124, 7)))
    poses = g.initial.copy()
    poses[7, 0] = np.nan
    with pytest.raises(ValueError, match=r"non-finite.*\(at index 7\)"):
        g.evaluate(poses)
    poses = g.initial.copy()
    poses[3, 3:] = 0.0
    with pytest.raises(ValueError, match=r"\(at index 3\)"):
        g.evaluate(poses)
    with pytest.raises(ValueError, match="125 transforms"):
        g.evaluate(posekit.RigidTransform.identity(3))
