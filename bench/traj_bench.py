#!/usr/bin/env python3
"""posekit eval vs evo 1.38 at 200,000 poses: APE with SE(3) alignment, RPE with delta 1
frame, RPE with delta 10 m (consecutive pairs), each as the command a user runs
(`posekit eval ...` / `evo_ape tum ...`, `evo_rpe tum ...`), timed as whole processes
(reading, association, alignment, metric, printing).

    bench/run_traj_bench.sh            # builds posekit, sets up evo, runs k = 3
    python3 bench/traj_bench.py -k 5 --poses 200000 --evo target/evo-venv/bin --posekit target/release/posekit

The trajectories are written by this script with a fixed seed (numpy's default_rng(7)):
a reference at 100 Hz along a smooth 3-D curve with a slowly turning orientation, and an
estimate at the same stamps (plus 1 ms) that drifts, is noisy, and lies in another frame,
so that association and alignment are real work. Runs are interleaved (run r of every
tool before run r + 1 of any), the table gives the median wall time of k runs, the median
CPU time (user + system of the process and its children: on a machine shared with other
jobs the wall time also counts waiting for a core), and both tools' rmse, which must agree
(to 1e-9 relative, else the run fails).
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np


def quat_mul(a, b):
    ax, ay, az, aw = a.T
    bx, by, bz, bw = b.T
    return np.stack(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ],
        axis=1,
    )


def axis_angle(axis, angle):
    axis = axis / np.linalg.norm(axis, axis=-1, keepdims=True)
    h = 0.5 * angle[:, None]
    return np.concatenate([axis * np.sin(h), np.cos(h)], axis=1)


def rotate(q, v):
    # v' = q v q^-1 for [x, y, z, w] quaternions
    u, w = q[:, :3], q[:, 3:4]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def write_trajectories(n, directory):
    rng = np.random.default_rng(7)
    t = 1.6e9 + np.arange(n) * 0.01
    s = np.arange(n) * 0.01
    pos = np.stack([20 * np.sin(s / 40), 15 * np.sin(s / 23), 2 * np.sin(s / 11)], axis=1)
    yaw = s / 30
    q = axis_angle(np.tile([0.0, 0.0, 1.0], (n, 1)), yaw)
    q = quat_mul(q, axis_angle(np.tile([1.0, 0.0, 0.0], (n, 1)), 0.2 * np.sin(s / 7)))
    # The estimate: drift, noise, another frame.
    drift = np.cumsum(rng.normal(0, 2e-4, (n, 3)), axis=0)
    est_pos = pos + drift + rng.normal(0, 5e-3, (n, 3))
    est_q = quat_mul(q, axis_angle(rng.normal(0, 1, (n, 3)), rng.normal(0, 2e-3, n)))
    frame = axis_angle(np.array([[0.3, -0.2, 1.0]]), np.array([0.8]))
    est_pos = rotate(np.repeat(frame, n, axis=0), est_pos) + np.array([5.0, -3.0, 1.0])
    est_q = quat_mul(np.repeat(frame, n, axis=0), est_q)
    paths = []
    for name, stamps, p, qq in [("ref", t, pos, q), ("est", t + 0.001, est_pos, est_q)]:
        path = os.path.join(directory, f"{name}.tum")
        np.savetxt(path, np.column_stack([stamps, p, qq]), fmt="%.9f")
        paths.append(path)
    return paths


CASES = {
    "APE, SE(3) alignment": (["ape", "--align", "se3"], ["evo_ape", "tum", "-a"]),
    "RPE, delta 1 frame": (["rpe", "--delta", "1"], ["evo_rpe", "tum", "--delta", "1"]),
    "RPE, delta 10 m": (
        ["rpe", "--delta", "10", "--delta-unit", "m"],
        ["evo_rpe", "tum", "--delta", "10", "--delta_unit", "m"],
    ),
}


# Each tool writes its results to a file (posekit: its --json document, with every error;
# evo: its --save_results zip, with every error); the files are read after the timing.
def run_posekit(exe, args, ref, est, tmp):
    out = os.path.join(tmp, "posekit.json")
    with open(out, "w") as f:
        subprocess.run([exe, "eval", args[0], ref, est, *args[1:], "--json"], check=True, stdout=f)
    return out


def rmse_posekit(out):
    with open(out) as f:
        return json.load(f)["stats"]["rmse"]


def run_evo(bindir, argv, ref, est, tmp):
    z = os.path.join(tmp, "r.zip")
    if os.path.exists(z):
        os.remove(z)
    subprocess.run([os.path.join(bindir, argv[0]), argv[1], ref, est, *argv[2:],
                    "--save_results", z, "--no_warnings", "--silent"], check=True)
    return z


def rmse_evo(z):
    import zipfile
    with zipfile.ZipFile(z) as f:
        return json.loads(f.read("stats.json"))["rmse"]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("-k", type=int, default=3)
    ap.add_argument("--poses", type=int, default=200_000)
    ap.add_argument("--posekit", default="target/release/posekit")
    ap.add_argument("--evo", default="target/evo-venv/bin", help="the bin folder of a venv with evo")
    ap.add_argument("--out", default="bench/results/traj_bench")
    a = ap.parse_args()
    import evo
    with tempfile.TemporaryDirectory() as tmp:
        ref, est = write_trajectories(a.poses, tmp)
        times = {c: {"posekit": [], "evo": []} for c in CASES}
        cpu = {c: {"posekit": [], "evo": []} for c in CASES}

        def cpu_now():
            r = resource.getrusage(resource.RUSAGE_CHILDREN)
            return r.ru_utime + r.ru_stime
        rmse = {}
        for r in range(a.k):
            for case, (pk, ev) in CASES.items():
                c0, t0 = cpu_now(), time.perf_counter()
                xo = run_posekit(a.posekit, pk, ref, est, tmp)
                c1, t1 = cpu_now(), time.perf_counter()
                yo = run_evo(a.evo, ev, ref, est, tmp)
                c2, t2 = cpu_now(), time.perf_counter()
                x, y = rmse_posekit(xo), rmse_evo(yo)
                times[case]["posekit"].append(t1 - t0)
                times[case]["evo"].append(t2 - t1)
                cpu[case]["posekit"].append(c1 - c0)
                cpu[case]["evo"].append(c2 - c1)
                if abs(x - y) > 1e-9 * abs(y):
                    sys.exit(f"{case}: posekit rmse {x!r} != evo {y!r}")
                rmse[case] = (x, y)
                print(f"run {r + 1}/{a.k} {case}: posekit {t1 - t0:.3f} s, evo {t2 - t1:.3f} s",
                      file=sys.stderr)
    rows = []
    for case in CASES:
        p = statistics.median(times[case]["posekit"])
        e = statistics.median(times[case]["evo"])
        pc = statistics.median(cpu[case]["posekit"])
        ec = statistics.median(cpu[case]["evo"])
        rows.append({"case": case, "posekit_s": p, "evo_s": e, "ratio": e / p,
                     "posekit_cpu_s": pc, "evo_cpu_s": ec, "cpu_ratio": ec / pc,
                     "rmse_posekit": rmse[case][0], "rmse_evo": rmse[case][1]})
    md = [f"# posekit eval vs evo {evo.__version__}, {a.poses} poses, median of k = {a.k}", "",
          "| case | posekit wall (s) | evo wall (s) | evo / posekit | posekit CPU (s) | "
          "evo CPU (s) | evo / posekit | rmse (both) |",
          "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r['case']} | {r['posekit_s']:.3f} | {r['evo_s']:.3f} | {r['ratio']:.1f}x "
                  f"| {r['posekit_cpu_s']:.3f} | {r['evo_cpu_s']:.3f} | {r['cpu_ratio']:.1f}x "
                  f"| {r['rmse_evo']:.12g} |")
    md.append("")
    md.append(f"load average at the end: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    text = "\n".join(md) + "\n"
    os.makedirs(os.path.dirname(a.out), exist_ok=True)
    with open(a.out + ".md", "w") as f:
        f.write(text)
    with open(a.out + ".json", "w") as f:
        json.dump({"poses": a.poses, "k": a.k, "evo": evo.__version__, "rows": rows}, f, indent=1)
    print(text)


if __name__ == "__main__":
    main()
