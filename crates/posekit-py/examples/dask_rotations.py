"""posekit on Dask: more rotations than one call (or one machine) holds.

    python crates/posekit-py/examples/dask_rotations.py [--n 10000000] [--chunk 1000000]
        [--scheduler threads|processes] [--repeat 3]

Each Dask block of quaternions `(chunk, 4)` is turned into a `posekit.Rotation`, composed
with a fixed rotation, converted to Euler angles and back, and returned as quaternions:
`da.map_blocks` over the whole array. posekit's objects pickle (Dask's processes and
distributed schedulers move them that way), and one call releases the GIL and uses rayon's
threads, so Dask's threaded scheduler runs blocks side by side without contention.

Prints the time of the Dask graph and of the same work as one in-memory call, their
ratio, and checks that both give the same bits. `bench` in BENCHMARKS.md records a run at
10⁷ (not run in CI; the test suite runs `pipeline` at a small size in
tests/test_dask.py).
"""

import argparse
import time

import numpy as np

import posekit

FIXED = posekit.Rotation.from_euler("zyx", [30.0, -20.0, 10.0], degrees=True)


def pipeline(quats, fixed=FIXED):
    """The per-block work: compose with `fixed`, to Euler angles and back, as quaternions."""
    r = fixed * posekit.Rotation.from_quat(quats)
    return posekit.Rotation.from_euler("xyz", r.as_euler("xyz")).as_quat()


def on_dask(q, chunk, fixed=FIXED):
    import dask.array as da

    x = da.from_array(q, chunks=(chunk, 4))
    return x.map_blocks(pipeline, fixed, dtype=np.float64)


def bench(n, chunk, scheduler, repeat):
    q = np.random.default_rng(0).normal(size=(n, 4))
    graph = on_dask(q, chunk)
    graph.compute(scheduler=scheduler)  # warm up (processes: start the workers' imports)
    t_dask, t_mem = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        got = graph.compute(scheduler=scheduler)
        t_dask.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        expected = pipeline(q)
        t_mem.append(time.perf_counter() - t0)
    assert np.array_equal(got, expected), "Dask and the in-memory call differ"
    d, m = min(t_dask), min(t_mem)
    print(f"n = {n:.0e}, chunk = {chunk:.0e}, scheduler = {scheduler}, best of {repeat}")
    print(f"  one in-memory call  {m:8.3f} s")
    print(f"  Dask map_blocks     {d:8.3f} s   ratio {d / m:.2f}x   bit-identical: yes")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--n", type=int, default=10_000_000)
    ap.add_argument("--chunk", type=int, default=1_000_000)
    ap.add_argument("--scheduler", default="threads", choices=["threads", "processes", "synchronous"])
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    bench(a.n, a.chunk, a.scheduler, a.repeat)


if __name__ == "__main__":
    main()
