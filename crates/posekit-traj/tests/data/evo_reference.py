#!/usr/bin/env python3
"""Computes with evo 1.38 (PyPI `evo`) the values that posekit-traj must reproduce on
evo's own test data (tests/data/evo/, see SOURCES.md there), and with a Python
transcription of the KITTI devkit's odometry metric the values of posekit's KITTI metric;
writes them to crates/posekit-traj/tests/data/evo_expected.json.

Run it from the repository root with a Python that has evo:

    python3 -m venv target/evo-venv && target/evo-venv/bin/pip install "evo==1.38.*"
    target/evo-venv/bin/python crates/posekit-traj/tests/data/evo_reference.py

Each case runs what the evo_ape / evo_rpe commands run, in their order
(evo/cli/ape.py, rpe.py): file_interface's readers; downsample / motion_filter on each
trajectory; reduce_to_time_range on the reference; sync_with (nearest_time or
interpolation); then main_ape.ape or main_rpe.rpe with the alignment, projection and
metric options. Two cases are also run through the evo_ape and evo_rpe commands
themselves (--save_results) to check that they give the same numbers.

A case's "options" use posekit's names (those of the posekit eval command line); the Rust
test (tests/evo.rs) builds its EvalOptions from them.
"""
import copy
import json
import math
import os
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
import evo
from evo.core import sync
from evo.core.metrics import PoseRelation, Unit
from evo.core.sync_method import SyncMethod
from evo.core.trajectory import Plane, PoseTrajectory3D
from evo.main_ape import ape
from evo.main_rpe import rpe
from evo.tools import file_interface

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "evo")
OUT = os.path.join(HERE, "evo_expected.json")

DATASETS = {
    # name: (reference file, its reader, estimate file, its reader)
    "tum": ("fr2_desk_groundtruth.txt", "tum", "fr2_desk_ORB.txt", "tum"),
    "kitti": ("KITTI_00_gt.txt", "kitti", "KITTI_00_ORB.txt", "kitti"),
    "euroc": ("V102_groundtruth.csv", "euroc", "V102.txt", "tum"),
}
READERS = {
    "tum": file_interface.read_tum_trajectory_file,
    "kitti": file_interface.read_kitti_poses_file,
    "euroc": file_interface.read_euroc_csv_trajectory,
}
RELATIONS = {
    "trans": PoseRelation.translation_part,
    "rot-part": PoseRelation.rotation_part,
    "rot-deg": PoseRelation.rotation_angle_deg,
    "rot-rad": PoseRelation.rotation_angle_rad,
    "full": PoseRelation.full_transformation,
    "point-distance": PoseRelation.point_distance,
    "point-distance-error-ratio": PoseRelation.point_distance_error_ratio,
}
# posekit --align -> evo (align, correct_scale, align_origin)
ALIGN = {
    "none": (False, False, False),
    "se3": (True, False, False),
    "sim3": (True, True, False),
    "scale": (False, True, False),
    "origin": (False, False, True),
}
DELTA_UNITS = {"frames": Unit.frames, "m": Unit.meters, "deg": Unit.degrees, "rad": Unit.radians}
SYNC = {"nearest": SyncMethod.nearest_time, "interpolate": SyncMethod.interpolation}
DEFAULTS = {
    "relation": "trans",
    "align": "none",
    "n_to_align": None,
    "delta": 1,
    "delta_unit": "frames",
    "delta_tol": 0.1,
    "all_pairs": False,
    "pairs_from_reference": False,
    "sync": "nearest",
    "t_max_diff": 0.01,
    "t_offset": 0.0,
    "t_start": None,
    "t_end": None,
    "downsample": None,
    "motion_filter": None,
    "project_to_plane": None,
}


def load(dataset):
    ref_file, ref_kind, est_file, est_kind = DATASETS[dataset]
    return (
        READERS[ref_kind](os.path.join(DATA, ref_file)),
        READERS[est_kind](os.path.join(DATA, est_file)),
    )


def case(name, metric, dataset, keep_errors=True, **options):
    unknown = set(options) - set(DEFAULTS)
    if unknown:
        raise ValueError(f"{name}: unknown options {unknown}")
    o = dict(DEFAULTS, **options)
    ref, est = load(dataset)
    # evo/cli/ape.py: "Downsample or filtering has to be done before synchronization."
    if o["downsample"]:
        ref.downsample(o["downsample"])
        est.downsample(o["downsample"])
    if o["motion_filter"]:
        ref.motion_filter(o["motion_filter"][0], o["motion_filter"][1], True)
        est.motion_filter(o["motion_filter"][0], o["motion_filter"][1], True)
    if isinstance(ref, PoseTrajectory3D) and isinstance(est, PoseTrajectory3D):
        if o["t_start"] is not None or o["t_end"] is not None:
            ref.reduce_to_time_range(o["t_start"], o["t_end"])
        ref, est = ref.sync_with(
            est,
            sync_method=SYNC[o["sync"]],
            max_diff=o["t_max_diff"],
            offset_2=o["t_offset"],
        )
    matched = ref.num_poses
    do_align, correct_scale, align_origin = ALIGN[o["align"]]
    plane = Plane(o["project_to_plane"]) if o["project_to_plane"] else None
    common = dict(
        traj_ref=ref,
        traj_est=est,
        pose_relation=RELATIONS[o["relation"]],
        align=do_align,
        correct_scale=correct_scale,
        n_to_align=-1 if o["n_to_align"] is None else o["n_to_align"],
        align_origin=align_origin,
        project_to_plane=plane,
    )
    if metric == "ape":
        result = ape(**common)
    else:
        # As evo_rpe's parser: --delta is a float, an int for frames.
        delta = float(o["delta"])
        result = rpe(
            delta=int(delta) if o["delta_unit"] == "frames" else delta,
            delta_unit=DELTA_UNITS[o["delta_unit"]],
            rel_delta_tol=o["delta_tol"],
            all_pairs=o["all_pairs"],
            pairs_from_reference=o["pairs_from_reference"],
            **common,
        )
    errors = result.np_arrays["error_array"]
    out = {
        "name": name,
        "metric": metric,
        "dataset": dataset,
        "options": {k: v for k, v in options.items()},
        "matched": matched,
        "count": int(len(errors)),
        "title": result.info["title"],
        "stats": {k: float(v) for k, v in result.stats.items()},
    }
    if keep_errors:
        out["errors"] = [float(e) for e in errors]
    return out


def kitti_devkit(gt_poses, est_poses, lengths=(100, 200, 300, 400, 500, 600, 700, 800), step=10):
    """The KITTI odometry devkit's evaluate_odometry.cpp, transcribed: trajectoryDistances,
    lastFrameFromSegmentLength, calcSequenceErrors (rotationError, translationError) and the
    averages of saveStats — in double precision, on the 4x4 matrices as written, with the
    general inverse (the devkit's Matrix::inv)."""
    dist = [0.0]
    for i in range(1, len(gt_poses)):
        p1, p2 = gt_poses[i - 1], gt_poses[i]
        dx, dy, dz = p1[0, 3] - p2[0, 3], p1[1, 3] - p2[1, 3], p1[2, 3] - p2[2, 3]
        dist.append(dist[i - 1] + math.sqrt(dx * dx + dy * dy + dz * dz))

    def last_frame(first, length):
        for i in range(first, len(dist)):
            if dist[i] > dist[first] + length:
                return i
        return -1

    errors = []
    for first in range(0, len(gt_poses), step):
        for length in lengths:
            last = last_frame(first, length)
            if last == -1:
                continue
            delta_gt = np.linalg.inv(gt_poses[first]) @ gt_poses[last]
            delta_est = np.linalg.inv(est_poses[first]) @ est_poses[last]
            e = np.linalg.inv(delta_est) @ delta_gt
            d = 0.5 * (e[0, 0] + e[1, 1] + e[2, 2] - 1.0)
            r_err = math.acos(max(min(d, 1.0), -1.0))
            t_err = math.sqrt(e[0, 3] ** 2 + e[1, 3] ** 2 + e[2, 3] ** 2)
            errors.append((first, last, float(length), t_err / length, r_err / length))
    t = sum(e[3] for e in errors) / len(errors)
    r = sum(e[4] for e in errors) / len(errors)
    per_length = []
    for length in lengths:
        of = [e for e in errors if e[2] == length]
        if of:
            per_length.append({
                "length": float(length),
                "count": len(of),
                "translation_percent": sum(e[3] for e in of) / len(of) * 100.0,
                "rotation_deg_per_m": math.degrees(sum(e[4] for e in of) / len(of)),
            })
    return {
        "translation_percent": t * 100.0,
        "rotation_deg_per_m": math.degrees(r),
        "segments": len(errors),
        "per_length": per_length,
        "segment_translation_percent": [e[3] * 100.0 for e in errors],
        "segment_first": [e[0] for e in errors],
        "segment_last": [e[1] for e in errors],
    }


def evo_cli_stats(command, argv):
    """Runs an evo command with --save_results; returns its stats."""
    exe = os.path.join(os.path.dirname(sys.executable), command)
    with tempfile.TemporaryDirectory() as tmp:
        zip_path = os.path.join(tmp, "result.zip")
        subprocess.run(
            [exe] + argv + ["--save_results", zip_path, "--no_warnings", "--silent"],
            check=True,
            cwd=DATA,
        )
        with zipfile.ZipFile(zip_path) as z:
            return json.loads(z.read("stats.json"))


def main():
    T, K, E = "tum", "kitti", "euroc"
    cases = [
        # APE on TUM fr2_desk / ORB-SLAM
        case("tum ape trans none", "ape", T),
        case("tum ape trans se3", "ape", T, align="se3"),
        case("tum ape trans sim3", "ape", T, align="sim3"),
        case("tum ape trans scale", "ape", T, align="scale"),
        case("tum ape trans origin", "ape", T, align="origin"),
        case("tum ape rot-deg se3", "ape", T, relation="rot-deg", align="se3"),
        case("tum ape rot-rad sim3", "ape", T, relation="rot-rad", align="sim3"),
        case("tum ape rot-part se3", "ape", T, relation="rot-part", align="se3"),
        case("tum ape full sim3", "ape", T, relation="full", align="sim3"),
        case("tum ape point-distance se3", "ape", T, relation="point-distance", align="se3"),
        case("tum ape trans se3 n100", "ape", T, align="se3", n_to_align=100),
        case("tum ape trans se3 xy", "ape", T, align="se3", project_to_plane="xy"),
        case("tum ape rot-deg se3 xz", "ape", T, relation="rot-deg", align="se3",
             project_to_plane="xz"),
        case("tum ape full sim3 yz", "ape", T, relation="full", align="sim3",
             project_to_plane="yz"),
        case("tum ape trans se3 interpolate", "ape", T, align="se3", sync="interpolate"),
        case("tum ape rot-deg se3 interpolate", "ape", T, relation="rot-deg", align="se3",
             sync="interpolate"),
        case("tum ape trans se3 time range", "ape", T, align="se3", t_start=1311868170.0,
             t_end=1311868190.5),
        case("tum ape trans se3 downsample", "ape", T, align="se3", downsample=1500),
        case("tum ape trans se3 motion filter", "ape", T, align="se3",
             motion_filter=[0.05, 5.0]),
        case("tum ape trans sim3 offset", "ape", T, align="sim3", t_max_diff=0.02,
             t_offset=0.004),
        # RPE on TUM
        case("tum rpe trans d1", "rpe", T),
        case("tum rpe rot-deg d10 all", "rpe", T, relation="rot-deg", delta=10,
             all_pairs=True),
        case("tum rpe full d5 sim3", "rpe", T, relation="full", delta=5, align="sim3"),
        case("tum rpe rot-part d2", "rpe", T, relation="rot-part", delta=2),
        case("tum rpe trans 0.5m", "rpe", T, delta=0.5, delta_unit="m", align="sim3"),
        case("tum rpe trans 0.2m all", "rpe", T, delta=0.2, delta_unit="m", all_pairs=True,
             align="sim3"),
        case("tum rpe trans 0.2m all tol", "rpe", T, delta=0.2, delta_unit="m",
             all_pairs=True, delta_tol=0.02, align="sim3"),
        case("tum rpe trans 0.5m from reference", "rpe", T, delta=0.5, delta_unit="m",
             pairs_from_reference=True, align="sim3"),
        case("tum rpe rot-deg 10deg", "rpe", T, relation="rot-deg", delta=10,
             delta_unit="deg"),
        case("tum rpe rot-deg 5deg all", "rpe", T, relation="rot-deg", delta=5,
             delta_unit="deg", all_pairs=True),
        case("tum rpe rot-rad 0.2rad", "rpe", T, relation="rot-rad", delta=0.2,
             delta_unit="rad", pairs_from_reference=True),
        case("tum rpe point-distance 0.5m", "rpe", T, relation="point-distance", delta=0.5,
             delta_unit="m", align="sim3"),
        case("tum rpe point-distance-error-ratio 0.5m", "rpe", T,
             relation="point-distance-error-ratio", delta=0.5, delta_unit="m",
             align="sim3"),
        case("tum rpe point-distance-error-ratio d1", "rpe", T,
             relation="point-distance-error-ratio", delta=1, align="sim3"),
        case("tum rpe trans d1 interpolate", "rpe", T, sync="interpolate"),
        # KITTI 00 / ORB-SLAM: evo uses the matrices as written.
        case("kitti ape trans none", "ape", K),
        case("kitti ape trans se3", "ape", K, align="se3"),
        case("kitti ape trans sim3", "ape", K, align="sim3"),
        case("kitti ape rot-deg se3", "ape", K, relation="rot-deg", align="se3"),
        case("kitti ape rot-part se3", "ape", K, relation="rot-part", align="se3"),
        case("kitti ape full origin", "ape", K, relation="full", align="origin"),
        case("kitti ape trans se3 xz", "ape", K, align="se3", project_to_plane="xz"),
        case("kitti ape trans se3 downsample", "ape", K, align="se3", downsample=1000),
        case("kitti rpe trans d1", "rpe", K),
        case("kitti rpe rot-deg d10 all sim3", "rpe", K, relation="rot-deg", delta=10,
             all_pairs=True, align="sim3"),
        case("kitti rpe trans 100m", "rpe", K, delta=100, delta_unit="m"),
        case("kitti rpe trans 50m all", "rpe", K, delta=50, delta_unit="m", all_pairs=True),
        case("kitti rpe rot-deg 10deg", "rpe", K, relation="rot-deg", delta=10,
             delta_unit="deg"),
        case("kitti rpe point-distance-error-ratio 100m", "rpe", K,
             relation="point-distance-error-ratio", delta=100, delta_unit="m"),
        # EuRoC V1_02 (ground-truth state CSV) / an estimate in TUM format
        case("euroc ape trans se3", "ape", E, align="se3"),
        case("euroc ape trans sim3", "ape", E, align="sim3"),
        case("euroc ape rot-deg se3", "ape", E, relation="rot-deg", align="se3"),
        case("euroc ape trans se3 interpolate", "ape", E, align="se3", sync="interpolate"),
        case("euroc rpe trans 1m", "rpe", E, delta=1, delta_unit="m", align="se3"),
        case("euroc rpe rot-deg d1", "rpe", E, relation="rot-deg"),
    ]
    # The evo commands themselves, for two cases: the same numbers as the API above.
    checks = [
        ("evo_ape", ["tum", "fr2_desk_groundtruth.txt", "fr2_desk_ORB.txt", "-a", "-s"],
         "tum ape trans sim3"),
        ("evo_rpe", ["kitti", "KITTI_00_gt.txt", "KITTI_00_ORB.txt", "-r", "angle_deg",
                     "--delta", "10", "--delta_unit", "d"], "kitti rpe rot-deg 10deg"),
    ]
    by_name = {c["name"]: c for c in cases}
    cli_checks = []
    for command, argv, name in checks:
        stats = evo_cli_stats(command, argv)
        for k, v in by_name[name]["stats"].items():
            if stats[k] != v:
                raise SystemExit(f"{command} {argv}: {k} = {stats[k]}, API gave {v}")
        cli_checks.append({"command": [command] + argv, "case": name})

    gt, est = load("kitti")
    kitti = kitti_devkit(list(gt.poses_se3), list(est.poses_se3))
    doc = {
        "generator": "crates/posekit-traj/tests/data/evo_reference.py",
        "evo_version": evo.__version__,
        "numpy_version": np.__version__,
        "python_version": sys.version.split()[0],
        "cli_checks": cli_checks,
        "cases": cases,
        "kitti_devkit": {"dataset": "kitti", **kitti},
    }
    with open(OUT, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    print(f"wrote {len(cases)} cases to {os.path.relpath(OUT)}")


if __name__ == "__main__":
    main()
