#!/usr/bin/env python3
"""The hybrid evaluator against the integrator alone at the same accuracy, from one benchmark run.

For every BM_hybrid/case:c/tol_exp:e/outputs:n row, the matching integrator is the
BM_geometric_fixed/case:c/steps:N/outputs:n row with the fewest steps per unit time N whose
max error (the larger of max_error_x and max_error_V, against CVODE at rtol 1e-13) is at most
the hybrid's. Prints both errors, both median times (real and CPU) and their ratios
hybrid / integrator; a ratio above 1 is a row where the hybrid is slower.

Usage (medians need repetitions):
  build/bench/bench/rcubic-bench --benchmark_filter='BM_hybrid/|BM_geometric_fixed/' \\
      --benchmark_repetitions=5 --benchmark_out=hybrid.json --benchmark_out_format=json
  /usr/bin/python3 bench/hybrid_vs_integrator.py hybrid.json
Exit status 1 if any ratio of CPU times is above 1. Standard library only.
"""
import json
import re
import sys


def medians(path):
    rows = {}
    with open(path, encoding="utf-8") as f:
        data = json.load(f)
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate" and b.get("aggregate_name") != "median":
            continue
        name = b.get("run_name", b["name"])
        error = max(b.get("max_error_x", 0.0), b.get("max_error_V", 0.0))
        # With repetitions the median row wins; without, the single run.
        if b.get("aggregate_name") == "median" or name not in rows:
            rows[name] = (b["real_time"], b["cpu_time"], b["time_unit"], error)
    return rows


def main() -> int:
    rows = medians(sys.argv[1])
    fixed = {}
    for name, row in rows.items():
        m = re.fullmatch(r"BM_geometric_fixed/case:(\d+)/steps:(\d+)/outputs:(\d+)", name)
        if m:
            fixed.setdefault((m[1], m[3]), []).append((int(m[2]), name, row))
    slower = False
    print(f"{'hybrid row':40s} {'error':>8s} {'fixed steps':>11s} {'error':>8s} "
          f"{'real ratio':>10s} {'cpu ratio':>9s} {'hybrid cpu':>12s} {'fixed cpu':>12s}")
    for name, (real, cpu, unit, error) in sorted(rows.items()):
        m = re.fullmatch(r"BM_hybrid/case:(\d+)/tol_exp:(\d+)/outputs:(\d+)", name)
        if not m:
            continue
        candidates = sorted(fixed.get((m[1], m[3]), []))
        match = next((c for c in candidates if c[2][3] <= error), None)
        if match is None:
            print(f"{name:40s} {error:8.1e} {'none':>11s}  (no fixed row is as accurate)")
            continue
        steps, _, (freal, fcpu, funit, ferror) = match
        assert unit == funit
        slower |= cpu > fcpu
        print(f"{name:40s} {error:8.1e} {steps:11d} {ferror:8.1e} {real / freal:10.2f} "
              f"{cpu / fcpu:9.2f} {cpu:9.0f} {unit} {fcpu:9.0f} {unit}")
    return 1 if slower else 0


if __name__ == "__main__":
    sys.exit(main())
