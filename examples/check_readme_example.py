#!/usr/bin/env python3
"""Runs one example program of README.md or docs/user_guide.md and checks every line it prints
against values that do not come from rcubic: the scipy reference solution of Example 10
(tests/data/example10.csv) and exact solutions.
Usage: check_readme_example.py <program> <tests/data directory>.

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
  max |V| = <w> at t = <t>, max |V'| = <a> at t = <t>
  omega(1.7) = (a, b, c)                      the planning example turns about z only (angles
                                              0, 0.8, 2.6 at t = 0, 1, 2.5, natural ends), so
                                              the spline is the Euclidean natural cubic spline
                                              of the angle (computed here): its peaks and rate,
                                              to 1e-8 relative.
  uniform: <U> s, per interval: <P> s, max |V| = <w>, max |V'| = <a>
                                              retiming to |V| <= 0.5, |V'| <= 0.8: both limits
                                              hold and per-interval is never longer than uniform.
  J <a> -> <b>, relative gradient <g>, converged <c>, t_1 = <x>, t_2 = <y>
                                              optimise_times: J does not rise, the gradient is
                                              below 1e-8 relative, and 0 < t_1 < t_2 < 3.
  <N> samples; last q = (w, x, y, z); omega(1.5) = (a, b, c)
                                              100 Hz over [0, 2] (201 samples) of the turn about
                                              z through 0, 2, 4 rad at t = 0, 1, 2 (natural
                                              ends: angle 2t, so omega = (0, 0, 2) and the
                                              sign-continuous last q is (cos 2, 0, 0, sin 2)),
                                              to the printed 3 decimals.
  periodic: t = <t>: V = (a, b, c), V' = (a, b, c)
                                              periodic ends on one turn about z (angles 0, 1.2,
                                              3, 4.5, 2 pi at t = 0, 1, 2.5, 3.5, 5): the
                                              Euclidean periodic cubic spline of the angle
                                              (computed here), to 1e-8.
  world clamp: omega(0) = (a, b, c), V(0) = (a, b, c)
                                              omega = (0, 0, 0.7) as given, and V = R_0^T omega
                                              = (0, 0.7 sin 1.2, 0.7 cos 1.2) for R_0 = exp(1.2
                                              e_x), to 2e-12 (12 printed decimals).
  batch: <N> samples, last t = <t>, max |V - (0, 0, 2)| = <e>
                                              a 1 kHz clock over the steady turn at 2 rad/s
                                              about z ending at t_n = 2.3: 2301 samples, the
                                              last tick (one ulp past 2.3) clamped to 2.3
                                              exactly, and the exact V = (0, 0, 2) to 1e-8.
  pose: max |V| = <w>, max |V'| = <a>, max |p'| = <s>, max |p''| = <l>, p(1.7) = (a, b, c)
                                              the pose example: the planning example's turn and
                                              positions 2 y_i e_x, so both parts are the natural
                                              cubic spline of the angle (computed here), to 1e-8
                                              relative (p(1.7) to 1e-12).
  pose retimed: duration <T>, max |V| = <w>, max |p'| = <s>, max |p''| = <l>
                                              uniform retiming to |V| <= 0.8, |p'| <= 1,
                                              |p''| <= 0.5: the factor k from those peaks gives
                                              T = 2.5 k (1e-8), every limit holds, one attained.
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


def natural_cubic_spline(t, y):
    """Second derivatives M_i of the Euclidean natural cubic spline through (t_i, y_i)."""
    n = len(t) - 1
    h = [t[i + 1] - t[i] for i in range(n)]
    # Tridiagonal system for M_1..M_{n-1} (M_0 = M_n = 0), solved by elimination.
    a = [h[i - 1] for i in range(1, n)]
    b = [2 * (h[i - 1] + h[i]) for i in range(1, n)]
    c = [h[i] for i in range(1, n)]
    d = [6 * ((y[i + 1] - y[i]) / h[i] - (y[i] - y[i - 1]) / h[i - 1]) for i in range(1, n)]
    for i in range(1, n - 1):
        f = a[i] / b[i - 1]
        b[i] -= f * c[i - 1]
        d[i] -= f * d[i - 1]
    m = [0.0] * (n - 1)
    for i in range(n - 2, -1, -1):
        m[i] = (d[i] - (c[i] * m[i + 1] if i + 1 < n - 1 else 0.0)) / b[i]
    return [0.0] + m + [0.0]


def spline_rate(t, y, M, s):
    """First derivative of that spline at s."""
    i = max(k for k in range(len(t) - 1) if t[k] <= s) if s < t[-1] else len(t) - 2
    h = t[i + 1] - t[i]
    A, B = (t[i + 1] - s) / h, (s - t[i]) / h
    return (y[i + 1] - y[i]) / h - (3 * A * A - 1) / 6 * h * M[i] + (3 * B * B - 1) / 6 * h * M[i + 1]


def periodic_cubic_spline(t, y):
    """Second derivatives M_0..M_n (M_n = M_0) of the Euclidean cubic spline through (t_i, y_i)
    whose first and second derivatives are periodic (y_n - y_0 may be a full turn): the cyclic
    moment equations, solved densely by Gaussian elimination with partial pivoting."""
    n = len(t) - 1
    h = [t[i + 1] - t[i] for i in range(n)]
    slope = [(y[i + 1] - y[i]) / h[i] for i in range(n)]
    A = [[0.0] * n for _ in range(n)]
    d = [0.0] * n
    for i in range(n):
        hl, hr = h[i - 1], h[i]  # h[-1] is the last interval: across the wrap
        A[i][(i - 1) % n] += hl
        A[i][i] += 2 * (hl + hr)
        A[i][(i + 1) % n] += hr
        d[i] = 6 * (slope[i] - slope[i - 1])
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(A[r][c]))
        A[c], A[p], d[c], d[p] = A[p], A[c], d[p], d[c]
        for r in range(c + 1, n):
            f = A[r][c] / A[c][c]
            A[r] = [a - f * b for a, b in zip(A[r], A[c])]
            d[r] -= f * d[c]
    m = [0.0] * n
    for r in range(n - 1, -1, -1):
        m[r] = (d[r] - sum(A[r][k] * m[k] for k in range(r + 1, n))) / A[r][r]
    return m + [m[0]]


def spline_acceleration(t, M, s):
    """Second derivative of the spline with moments M at s."""
    i = max(k for k in range(len(t) - 1) if t[k] <= s) if s < t[-1] else len(t) - 2
    h = t[i + 1] - t[i]
    return ((t[i + 1] - s) * M[i] + (s - t[i]) * M[i + 1]) / h


PLANAR_T, PLANAR_Y = [0.0, 1.0, 2.5], [0.0, 0.8, 2.6]


def planar_peaks():
    """(max |y'|, max |y''|, M) of the Euclidean natural cubic spline through the planning
    example's angles (PLANAR_T, PLANAR_Y)."""
    t, y = PLANAR_T, PLANAR_Y
    M = natural_cubic_spline(t, y)
    # |y''| is piecewise linear: its peak is at a knot. |y'| peaks at an end or where y'' = 0
    # inside a segment.
    a_ref = max(abs(m) for m in M)
    candidates = list(t)
    for i in range(len(t) - 1):
        if M[i] * M[i + 1] < 0:
            candidates.append(t[i] + (t[i + 1] - t[i]) * M[i] / (M[i] - M[i + 1]))
    return max(abs(spline_rate(t, y, M, s)) for s in candidates), a_ref, M


def check_planar_extrema(w, tw, a, ta, line):
    t, y = PLANAR_T, PLANAR_Y
    w_ref, a_ref, M = planar_peaks()
    assert abs(w - w_ref) <= 1e-8 * w_ref, f"{line}: max |V| {w_ref!r} (Euclidean spline)"
    assert abs(a - a_ref) <= 1e-8 * a_ref, f"{line}: max |V'| {a_ref!r} (Euclidean spline)"
    assert abs(abs(spline_rate(t, y, M, tw)) - w_ref) <= 1e-8 * w_ref, f"{line}: where |V| peaks"
    assert abs(ta - 1.0) <= 1e-6, f"{line}: |V'| of a natural spline peaks at the knot t = 1"
    return spline_rate(t, y, M, 1.7)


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
        m = re.fullmatch(r"max \|V\| = (\S+) at t = (\S+), max \|V'\| = (\S+) at t = (\S+)", line)
        if m:
            velocity["planar rate at 1.7"] = check_planar_extrema(*(float(g) for g in m.groups()),
                                                                  line)
            checked += 1
            continue
        m = re.fullmatch(r"omega\(1\.7\) = \((\S+), (\S+), (\S+)\)", line)
        if m:
            t, y = [0.0, 1.0, 2.5], [0.0, 0.8, 2.6]
            rate = spline_rate(t, y, natural_cubic_spline(t, y), 1.7)
            assert dist([float(g) for g in m.groups()], [0, 0, rate]) <= 1e-8 * abs(rate), line
            checked += 1
            continue
        m = re.fullmatch(r"uniform: (\S+) s, per interval: (\S+) s, max \|V\| = (\S+), "
                         r"max \|V'\| = (\S+)", line)
        if m:
            uniform, per_interval, w, a = (float(g) for g in m.groups())
            assert 0 < per_interval <= uniform * (1 + 1e-12), f"{line}: longer than uniform"
            assert w <= 0.5 * (1 + 1e-9) and a <= 0.8 * (1 + 1e-9), f"{line}: a limit is exceeded"
            checked += 1
            continue
        m = re.fullmatch(r"J (\S+) -> (\S+), relative gradient (\S+), converged (\d), "
                         r"t_1 = (\S+), t_2 = (\S+)", line)
        if m:
            before, after, gradient, converged, t1, t2 = (float(g) for g in m.groups())
            assert after <= before and gradient <= 1e-8 and converged == 1, line
            assert 0 < t1 < t2 < 3, line
            checked += 1
            continue
        m = re.fullmatch(r"(\d+) samples; last q = \((\S+), (\S+), (\S+), (\S+)\); "
                         r"omega\(1\.5\) = \((\S+), (\S+), (\S+)\)", line)
        if m:
            g = [float(v) for v in m.groups()]
            assert int(g[0]) == 201, line
            assert dist(g[1:5], [math.cos(2), 0, 0, math.sin(2)]) <= 1.5e-3, line
            assert dist(g[5:8], [0, 0, 2]) <= 1.5e-3, line
            checked += 1
            continue
        m = re.fullmatch(r"periodic: t = (\S+): V = \((\S+), (\S+), (\S+)\), "
                         r"V' = \((\S+), (\S+), (\S+)\)", line)
        if m:
            g = [float(v) for v in m.groups()]
            t, y = [0.0, 1.0, 2.5, 3.5, 5.0], [0.0, 1.2, 3.0, 4.5, 2 * math.pi]
            M = periodic_cubic_spline(t, y)
            rate, accel = spline_rate(t, y, M, g[0]), spline_acceleration(t, M, g[0])
            assert dist(g[1:4], [0, 0, rate]) <= 1e-8, f"{line}: V = (0, 0, {rate!r})"
            assert dist(g[4:7], [0, 0, accel]) <= 1e-8, f"{line}: V' = (0, 0, {accel!r})"
            checked += 1
            continue
        m = re.fullmatch(r"world clamp: omega\(0\) = \((\S+), (\S+), (\S+)\), "
                         r"V\(0\) = \((\S+), (\S+), (\S+)\)", line)
        if m:
            g = [float(v) for v in m.groups()]
            assert dist(g[0:3], [0, 0, 0.7]) <= 2e-12, f"{line}: omega(0) = (0, 0, 0.7)"
            V_ref = [0, 0.7 * math.sin(1.2), 0.7 * math.cos(1.2)]
            assert dist(g[3:6], V_ref) <= 2e-12, f"{line}: V(0) = R_0^T omega = {V_ref!r}"
            checked += 1
            continue
        m = re.fullmatch(r"batch: (\d+) samples, last t = (\S+), "
                         r"max \|V - \(0, 0, 2\)\| = (\S+)", line)
        if m:
            assert int(m.group(1)) == 2301, line
            assert float(m.group(2)) == 2.3, line
            assert float(m.group(3)) <= 1e-8, line
            checked += 1
            continue
        m = re.fullmatch(r"pose: max \|V\| = (\S+), max \|V'\| = (\S+), max \|p'\| = (\S+), "
                         r"max \|p''\| = (\S+), p\(1.7\) = \((\S+), (\S+), (\S+)\)", line)
        if m:
            # The pose example: the planning example's turn about z, and the position 2 y(t) e_x
            # (positions 2 y_i along x): both parts are the natural cubic spline of y.
            g = [float(v) for v in m.groups()]
            w_ref, a_ref, M = planar_peaks()
            for got, ref in zip(g[:4], [w_ref, a_ref, 2 * w_ref, 2 * a_ref]):
                assert abs(got - ref) <= 1e-8 * ref, f"{line}: {ref!r} (Euclidean spline)"
            t, y = PLANAR_T, PLANAR_Y
            h = t[2] - t[1]  # 1.7 is in [1, 2.5]
            A, B = (t[2] - 1.7) / h, (1.7 - t[1]) / h
            y17 = A * y[1] + B * y[2] + ((A ** 3 - A) * M[1] + (B ** 3 - B) * M[2]) * h * h / 6
            assert dist(g[4:7], [2 * y17, 0, 0]) <= 1e-12, f"{line}: p(1.7) = ({2 * y17!r}, 0, 0)"
            checked += 1
            continue
        m = re.fullmatch(r"pose retimed: duration (\S+), max \|V\| = (\S+), max \|p'\| = (\S+), "
                         r"max \|p''\| = (\S+)", line)
        if m:
            # uniform retiming to |V| <= 0.8, |p'| <= 1, |p''| <= 0.5: k from the peaks above
            T, w, v, a = (float(x) for x in m.groups())
            w_ref, a_ref, _ = planar_peaks()
            k = max(w_ref / 0.8, 2 * w_ref / 1.0, math.sqrt(2 * a_ref / 0.5))
            assert abs(T - 2.5 * k) <= 1e-8 * T, f"{line}: duration {2.5 * k!r}"
            for got, limit in ((w, 0.8), (v, 1.0), (a, 0.5)):
                assert got <= limit * (1 + 1e-9), f"{line}: a limit exceeded"
            assert max(w / 0.8, v / 1.0, math.sqrt(a / 0.5)) >= 1 - 1e-9, f"{line}: no limit attained"
            checked += 1
            continue
        raise AssertionError(f"unrecognised output line: {line!r}")
    velocity.pop("planar rate at 1.7", None)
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
