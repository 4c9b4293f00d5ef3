#!/usr/bin/env python3
"""Runs one README example program and checks every line it prints against values that do not
come from rcubic: the scipy reference solution of Example 10 (tests/data/example10.csv) and
exact solutions. Usage: check_readme_example.py <program> <tests/data directory>.

Fails (exit status 1, reason on stdout) if the program exits non-zero, prints nothing, or prints
a line that no rule below recognises or whose values are off. Standard library only.

Line formats (one rule each):
  t=<t> angle=<rad> rad |V'|=<v> rad/s^2     CVODE on Example 10: the rotation angle of x(t) and
                                              |V'(t)| against the reference, to 1e-7 (CVODE at
                                              its default rtol 1e-10).
  V1(<t>)=a,b,c   V2(<t>)=a,b,c               Theorems 2 and 3 on Example 10 (delta = 0.05,
                                              D = (1,0,0)): |V - V^1| must be O(delta^2), i.e.
                                              below 2 delta^2 = 5e-3, and V^2, of order delta^3,
                                              at least 10 times closer to V than V^1 is.
  x(<t>)=9 numbers (row-major)                Theorem 4: ||x - x^||_F of order delta^2 (between
                                              delta^2 / 4 and 2 delta^2; about 3e-3 at t = 1).
  estimate(<t>) velocity=<e> attitude=<e>     finite and positive (an estimate, not a bound).
  spline(<t>) / hermite(<t>) q=w,x,y,z V=a,b,c dV=a,b,c
                                              keyframes of a steady turn about z at 0.5 rad/s:
                                              the spline is that turn (exact), to 1e-8.
  energy=<J>                                  0 for that turn (V' = 0), to 1e-12.
"""
import csv
import math
import pathlib
import re
import subprocess
import sys

DELTA = 0.05
OMEGA = 0.5  # rad/s about z, the README spline's keyframes


def numbers(text):
    return [float(v) for v in text.split(",")]


def reference(data_dir):
    rows = {}
    with open(pathlib.Path(data_dir) / "example10.csv", encoding="utf-8") as f:
        lines = [line for line in f if not line.startswith("#")]
    for row in csv.DictReader(lines):
        rows[float(row["t"])] = {k: float(v) for k, v in row.items()}
    return rows


def ref_at(rows, t):
    if t not in rows:
        raise AssertionError(f"t = {t} is not on the reference grid of example10.csv")
    r = rows[t]
    V = [r["V1"], r["V2"], r["V3"]]
    dV = [r["dV1"], r["dV2"], r["dV3"]]
    x = [r[f"x{i}{j}"] for i in (1, 2, 3) for j in (1, 2, 3)]
    return V, dV, x


def dist(a, b):
    return math.sqrt(sum((p - q) ** 2 for p, q in zip(a, b)))


def check(lines, rows):
    checked = 0
    velocity = {}
    for line in lines:
        m = re.fullmatch(r"t=(\S+) angle=(\S+) rad \|V'\|=(\S+) rad/s\^2", line)
        if m:
            t, angle, dv = (float(g) for g in m.groups())
            _, dV_ref, x = ref_at(rows, t)
            angle_ref = math.acos(max(-1.0, min(1.0, (x[0] + x[4] + x[8] - 1) / 2)))
            assert abs(angle - angle_ref) <= 1e-7, f"{line}: reference angle {angle_ref!r}"
            assert abs(dv - math.hypot(*dV_ref)) <= 1e-7, f"{line}: reference |V'| {math.hypot(*dV_ref)!r}"
            checked += 1
            continue
        m = re.fullmatch(r"(V1|V2)\((\S+)\)=(\S+)", line)
        if m:
            t = float(m.group(2))
            V_ref, _, _ = ref_at(rows, t)
            velocity[(m.group(1), t)] = dist(numbers(m.group(3)), V_ref)
            continue
        m = re.fullmatch(r"x\((\S+)\)=(\S+)", line)
        if m:
            t = float(m.group(1))
            _, _, x_ref = ref_at(rows, t)
            err = dist(numbers(m.group(2)), x_ref)
            assert DELTA**2 / 4 <= err <= 2 * DELTA**2, f"{line}: ||x - x^||_F = {err:.3g}"
            checked += 1
            continue
        m = re.fullmatch(r"estimate\((\S+)\) velocity=(\S+) attitude=(\S+)", line)
        if m:
            for e in (float(m.group(2)), float(m.group(3))):
                assert math.isfinite(e) and e > 0, f"{line}: not a finite positive estimate"
            checked += 1
            continue
        m = re.fullmatch(r"(spline|hermite)\((\S+)\) q=(\S+) V=(\S+) dV=(\S+)", line)
        if m:
            t = float(m.group(2))
            half = OMEGA * t / 2
            assert dist(numbers(m.group(3)), [math.cos(half), 0, 0, math.sin(half)]) <= 1e-8, line
            assert dist(numbers(m.group(4)), [0, 0, OMEGA]) <= 1e-8, line
            assert dist(numbers(m.group(5)), [0, 0, 0]) <= 1e-8, line
            checked += 1
            continue
        m = re.fullmatch(r"energy=(\S+)", line)
        if m:
            assert abs(float(m.group(1))) <= 1e-12, line
            checked += 1
            continue
        raise AssertionError(f"unrecognised output line: {line!r}")
    for (order, t), err in velocity.items():
        if order == "V1":
            assert err <= 2 * DELTA**2, f"|V - V^1|({t}) = {err:.3g}"
            other = velocity.get(("V2", t))
            assert other is not None, f"V1({t}) printed without V2({t})"
            assert other <= err / 10, f"|V - V^2|({t}) = {other:.3g} vs |V - V^1| = {err:.3g}"
            checked += 1
        elif ("V1", t) not in velocity:
            raise AssertionError(f"V2({t}) printed without V1({t})")
    return checked


def main():
    program, data_dir = sys.argv[1], sys.argv[2]
    run = subprocess.run([program], capture_output=True, text=True, timeout=300)
    sys.stdout.write(run.stdout)
    if run.returncode != 0:
        print(f"FAIL: {program} exited with {run.returncode}: {run.stderr.strip()}")
        return 1
    lines = [line.strip() for line in run.stdout.splitlines() if line.strip()]
    try:
        checked = check(lines, reference(data_dir))
    except AssertionError as e:
        print(f"FAIL: {e}")
        return 1
    if checked == 0:
        print("FAIL: the program printed nothing that could be checked")
        return 1
    print(f"OK: {checked} checks")
    return 0


if __name__ == "__main__":
    sys.exit(main())
