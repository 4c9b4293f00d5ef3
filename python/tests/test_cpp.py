"""The bindings give the C++ library's results: RotationSpline against the rcubic-spline tool
(the same CubicSpline, run as a separate C++ program, its CSV printed with 17 digits)."""

import io
import os
import subprocess

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rcubic
from conftest import random_walk

TOOL = os.environ.get("RCUBIC_SPLINE_TOOL")


def run_tool(times, keys, bc, w0=None, w1=None, samples=37):
    q = keys.as_quat()  # scalar last
    rows = ["t,qw,qx,qy,qz"] + [f"{t!r},{w!r},{x!r},{y!r},{z!r}" for t, (x, y, z, w) in zip(times, q)]
    args = [TOOL, "--keys", "-", "--bc", bc, "--samples", str(samples)]
    if w0 is not None:
        args += ["--w0", ",".join(repr(float(v)) for v in w0)]
    if w1 is not None:
        args += ["--w1", ",".join(repr(float(v)) for v in w1)]
    p = subprocess.run(args, input="\n".join(rows) + "\n", capture_output=True, text=True, check=True)
    table = np.loadtxt(io.StringIO(p.stdout), delimiter=",", skiprows=1)
    energy = float(p.stderr.split("energy=")[1].split()[0])
    iterations = int(p.stderr.split("iterations=")[1].split()[0])
    return table, energy, iterations


@pytest.mark.skipif(TOOL is None, reason="RCUBIC_SPLINE_TOOL is not set (ctest sets it)")
@pytest.mark.parametrize("bc,w0,w1", [("natural", None, None),
                                      ("clamped", [0.3, -0.2, 0.4], [-0.5, 0.1, 0.2]),
                                      ("clamped-natural", [0.3, -0.2, 0.4], None)])
def test_rotation_spline_is_the_cpp_spline(bc, w0, w1):
    times, keys = random_walk(12, 1.0, 5)
    table, energy, iterations = run_tool(times, keys, bc, w0, w1)
    s = rcubic.RotationSpline(times, keys, bc=bc, w0=w0, w1=w1)
    t = table[:, 0]
    # The same solver on the same keyframes, up to the quaternion <-> matrix round trips of the
    # inputs (a few ulps: the tool reads quaternions, the binding scipy's matrices).
    assert s.iterations == iterations
    assert abs(s.energy - energy) <= 1e-13 * energy
    q_tool = table[:, [2, 3, 4, 1]]
    assert np.abs(Rotation.from_quat(q_tool).as_matrix() - s.matrices(t)).max() <= 1e-14
    assert np.abs(table[:, 5:8] - s(t, 1)).max() <= 1e-13
    assert np.abs(table[:, 8:11] - s(t, 2)).max() <= 1e-13
