#!/usr/bin/python3
"""rcubic.RotationSpline against scipy's RotationSpline in the same process (issue 12).

100 keyframes of a random walk with 0.5 rad steps at unit time steps; times: the build, and 10^4
sorted evaluation times for the attitude (order 0, a scipy Rotation) and the body rate
(order 1). Then the build alone for --build-keys keyframes (default 100 to 10^5) and each of
--build-steps (issue 26: the cost of long trajectories). Each measurement is the median of
--repeats runs (of fewer for the long builds: about 2 10^5 keyframes' worth, at least 3), the
two libraries alternating so that they see the same machine load. Prints Markdown tables
(docs/benchmarks.md, "Python").

    PYTHONPATH=build/default/python /usr/bin/python3 bench/python_spline_bench.py
"""

import argparse
import platform
import statistics
import time

import numpy as np
import scipy
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipySpline

import rcubic


def keyframes(n_keys, step, seed):
    rng = np.random.default_rng(seed)
    axes = rng.normal(size=(n_keys - 1, 3))
    axes *= step / np.linalg.norm(axes, axis=1)[:, None]
    rotations = [Rotation.identity()]
    for a in axes:
        rotations.append(rotations[-1] * Rotation.from_rotvec(a))
    return np.arange(n_keys, dtype=float), Rotation.concatenate(rotations)


def median_seconds(tasks, repeats):
    """{name: median wall time} with the tasks interleaved in every round."""
    samples = {name: [] for name in tasks}
    for _ in range(repeats):
        for name, task in tasks.items():
            start = time.perf_counter()
            task()
            samples[name].append(time.perf_counter() - start)
    return {name: statistics.median(s) for name, s in samples.items()}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, default=100)
    parser.add_argument("--step", type=float, default=0.5)
    parser.add_argument("--evaluations", type=int, default=10_000)
    parser.add_argument("--repeats", type=int, default=31)
    parser.add_argument("--build-keys", type=int, nargs="*", default=[100, 1000, 10_000, 100_000])
    parser.add_argument("--build-steps", type=float, nargs="*", default=[0.1, 0.5])
    args = parser.parse_args()

    t, keys = keyframes(args.keys, args.step, 12)
    tt = np.linspace(t[0], t[-1], args.evaluations)
    ours, theirs = rcubic.RotationSpline(t, keys), ScipySpline(t, keys)
    for s in (ours, theirs):  # warm up both (first calls import and allocate)
        s(tt), s(tt, 1)

    build = median_seconds({"rcubic": lambda: rcubic.RotationSpline(t, keys),
                            "scipy": lambda: ScipySpline(t, keys)}, args.repeats)
    attitude = median_seconds({"rcubic": lambda: ours(tt), "scipy": lambda: theirs(tt)},
                              args.repeats)
    rate = median_seconds({"rcubic": lambda: ours(tt, 1), "scipy": lambda: theirs(tt, 1)},
                          args.repeats)
    both = median_seconds({"rcubic": lambda: (ours(tt), ours(tt, 1)),
                           "scipy": lambda: (theirs(tt), theirs(tt, 1))}, args.repeats)

    print(f"{args.keys} keyframes, {args.step} rad steps, {args.evaluations} sorted times; "
          f"medians of {args.repeats} runs; Python {platform.python_version()}, numpy "
          f"{np.__version__}, scipy {scipy.__version__}, rcubic {rcubic.__version__} "
          f"({ours.iterations} Newton iterations)")
    print()
    print("| measurement | rcubic (ms) | scipy (ms) | rcubic / scipy |")
    print("|---|---|---|---|")
    for name, m in (("build", build), ("evaluate attitude, order 0", attitude),
                    ("evaluate rate, order 1", rate), ("attitude and rate", both)):
        print(f"| {name} | {1e3 * m['rcubic']:.3f} | {1e3 * m['scipy']:.3f} | "
              f"{m['rcubic'] / m['scipy']:.2f} |")
    if not args.build_keys:
        return
    print()
    print("The build alone, random walks with each step (the same generator, unit time steps):")
    print()
    print("| step (rad) | keyframes | runs | rcubic (ms) | scipy (ms) | rcubic / scipy | "
          "rcubic µs per keyframe | scipy µs per keyframe | Newton iterations |")
    print("|---|---|---|---|---|---|---|---|---|")
    for step in args.build_steps:
        for n in args.build_keys:
            t, keys = keyframes(n, step, 12)
            repeats = max(3, min(args.repeats, 200_000 // n))
            spline = rcubic.RotationSpline(t, keys)  # warm-up, and its iteration count
            m = median_seconds({"rcubic": lambda: rcubic.RotationSpline(t, keys),
                                "scipy": lambda: ScipySpline(t, keys)}, repeats)
            print(f"| {step} | {n} | {repeats} | {1e3 * m['rcubic']:.2f} | "
                  f"{1e3 * m['scipy']:.2f} | {m['rcubic'] / m['scipy']:.2f} | "
                  f"{1e6 * m['rcubic'] / n:.2f} | {1e6 * m['scipy'] / n:.2f} | "
                  f"{spline.iterations} |")


if __name__ == "__main__":
    main()
