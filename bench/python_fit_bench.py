#!/usr/bin/python3
"""Throughput of fitting many RotationSplines (issue 25): a Python loop, rcubic.fit_splines on
1 and 2 threads, and a distributed.LocalCluster of 2 worker processes (1 thread each) mapping
rcubic.fit_splines over partitions, in trajectories per second.

--trajectories random walks of --keys keyframes (--step rad a step, unit time steps). Each
round runs every configuration once, in turn, so that they see the same machine load; the
table gives the median of --rounds rounds and each row's ratio to the Python loop, taken within
each round (the median of the per-round ratios). The cluster is started once, before the
rounds, and its start is reported apart; the Dask rows map rcubic.fit_splines over the
partitions, which travel with the tasks. Two Dask rows: "gathered" brings every spline back
to the client (pickled on the worker, rebuilt from its knot data on the client: no solve, but
the exact integration pass), "reduced on the workers" sends back one number a spline (its
energy), as a pipeline that keeps the splines where they were fitted does. Also measured:
pickle.dumps and pickle.loads of the splines (the loads is the rebuild), per spline. Prints a
Markdown table (docs/benchmarks.md, "Scale-out").

    PYTHONPATH=build/default/python /usr/bin/python3 bench/python_fit_bench.py
"""

import argparse
import os
import pickle
import platform
import statistics
import time
import warnings

import numpy as np
from scipy.spatial.transform import Rotation

import rcubic


def trajectories(count, n_keys, step, seed):
    """`count` random walks: (times, (n_keys, 3, 3) matrices)."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        axes = rng.normal(size=(n_keys - 1, 3))
        axes *= step / np.linalg.norm(axes, axis=1)[:, None]
        r = [Rotation.from_rotvec(rng.normal(size=3))]
        for a in axes:
            r.append(r[-1] * Rotation.from_rotvec(a))
        out.append((np.arange(n_keys, dtype=float), Rotation.concatenate(r).as_matrix()))
    return out


def energies(problems):
    """The task of the "reduced on the workers" row: the fits' energies only."""
    return [s.energy for s in rcubic.fit_splines(problems)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trajectories", type=int, default=10_000)
    parser.add_argument("--keys", type=int, default=50)
    parser.add_argument("--step", type=float, default=0.3)
    parser.add_argument("--partition", type=int, default=250,
                        help="trajectories per Dask task")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--no-dask", action="store_true")
    args = parser.parse_args()

    data = trajectories(args.trajectories, args.keys, args.step, 25)
    partitions = [data[i:i + args.partition] for i in range(0, len(data), args.partition)]
    reference = [rcubic.RotationSpline(t, k) for t, k in data[:50]]  # warm up; checked below

    configs = {
        "Python loop, `RotationSpline(t, R)`": lambda: [rcubic.RotationSpline(t, k) for t, k in data],
        "`fit_splines(threads=1)`": lambda: rcubic.fit_splines(data, threads=1),
        "`fit_splines(threads=2)`": lambda: rcubic.fit_splines(data, threads=2),
    }
    cluster = client = None
    start_seconds = None
    if not args.no_dask:
        import distributed
        warnings.filterwarnings("ignore", "Large object of size")  # see dask_gathered
        began = time.perf_counter()
        cluster = distributed.LocalCluster(n_workers=2, processes=True, threads_per_worker=1,
                                           dashboard_address=":0")
        client = distributed.Client(cluster)
        client.run(rcubic.fit_splines, data[:2])  # the workers import rcubic
        start_seconds = time.perf_counter() - began

        # The partitions travel in the task graph (about 1 MB each at the defaults: distributed
        # suggests client.scatter, but mapping over scattered partitions with fresh keys
        # crashed the workers of distributed 2022.12 here).
        def dask_gathered():
            return [s for part in client.gather(client.map(rcubic.fit_splines, partitions,
                                                           pure=False)) for s in part]

        def dask_reduced():
            return [e for part in client.gather(client.map(energies, partitions, pure=False))
                    for e in part]

        configs["Dask, 2 worker processes, splines gathered"] = dask_gathered
        configs["Dask, 2 worker processes, reduced on the workers"] = dask_reduced

    seconds = {name: [] for name in configs}
    ratios = {name: [] for name in configs}
    pickling = {"dumps": [], "loads": []}
    for _ in range(args.rounds):
        for name, run in configs.items():
            began = time.perf_counter()
            result = run()
            seconds[name].append(time.perf_counter() - began)
            assert len(result) == len(data)
            if isinstance(result[0], rcubic.RotationSpline):  # the same splines everywhere
                for a, b in zip(result, reference):
                    assert a.energy == b.energy and np.array_equal(a.times, b.times)
                splines = result
            else:
                assert all(e == s.energy for e, s in zip(result, reference))
        began = time.perf_counter()
        blob = pickle.dumps(splines)
        pickling["dumps"].append(time.perf_counter() - began)
        began = time.perf_counter()
        pickle.loads(blob)
        pickling["loads"].append(time.perf_counter() - began)
        loop = seconds[next(iter(configs))][-1]
        for name in configs:
            ratios[name].append(loop / seconds[name][-1])
    if client is not None:
        client.close()
        cluster.close()

    n = len(data)
    print(f"{n} trajectories of {args.keys} keyframes ({args.step} rad steps), "
          f"{args.rounds} rounds, Dask partitions of {args.partition}; "
          f"{platform.python_implementation()} {platform.python_version()}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f} at the end\n")
    print("| configuration | median time (s) | trajectories / s | ratio to the loop |")
    print("|---|---|---|---|")
    for name in configs:
        t = statistics.median(seconds[name])
        print(f"| {name} | {t:.2f} | {n / t:.0f} | {statistics.median(ratios[name]):.2f} |")
    if start_seconds is not None:
        print(f"\nCluster start (2 worker processes, rcubic imported): {start_seconds:.1f} s")
    dumps, loads = (statistics.median(pickling[k]) / n * 1e6 for k in ("dumps", "loads"))
    fit = statistics.median(seconds["`fit_splines(threads=1)`"]) / n * 1e6
    print(f"Per spline: fit {fit:.0f} us (fit_splines, 1 thread), pickle.dumps {dumps:.0f} us, "
          f"pickle.loads {loads:.0f} us (the rebuild: {loads / fit:.2f} of a fit), "
          f"{len(blob) / n:.0f} bytes")


if __name__ == "__main__":
    main()
