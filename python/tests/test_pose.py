"""rcubic.PoseSpline: the position part against scipy.interpolate.CubicSpline (natural,
clamped, periodic) at the same knots, the attitude part against RotationSpline alone, the
frames, retiming against the limits by dense sampling, and the errors."""

import os
import subprocess

import numpy as np
import pytest
from scipy.interpolate import CubicSpline as ScipyCubicSpline
from scipy.spatial.transform import Rotation

import rcubic
from conftest import random_walk


def pose_keys(n=8, seed=7, closed=False):
    t, rotations = random_walk(n, 0.6, seed, dt=0.9)
    rng = np.random.default_rng(seed + 1)
    t = t + np.concatenate([[0.0], np.cumsum(rng.uniform(-0.3, 0.3, size=n - 1))])  # uneven
    p = np.cumsum(rng.normal(size=(n, 3)), axis=0)
    if closed:
        rotations = Rotation.concatenate([rotations[:-1], rotations[0]])
        p[-1] = p[0]
    return t, rotations, p


def dense(t, count=801):
    return np.union1d(np.linspace(t[0], t[-1], count), t)


CASES = {
    "natural": (dict(bc="natural"), dict(bc_type="natural")),
    "clamped": (dict(bc="clamped", v0=[0.5, -1.0, 2.0], v1=[0.0, 0.3, -0.4]),
                dict(bc_type=((1, [0.5, -1.0, 2.0]), (1, [0.0, 0.3, -0.4])))),
    "natural-clamped": (dict(bc="natural-clamped", v1=[1.0, 1.0, 0.0]),
                        dict(bc_type=((2, [0.0, 0.0, 0.0]), (1, [1.0, 1.0, 0.0])))),
    "periodic": (dict(bc="periodic"), dict(bc_type="periodic")),
}


@pytest.mark.parametrize("case", list(CASES))
def test_position_part_is_scipys_cubic_spline(case):
    ours_kw, scipy_kw = CASES[case]
    t, rotations, p = pose_keys(closed=case == "periodic")
    pose = rcubic.PoseSpline(t, rotations, p, **ours_kw)
    ref = ScipyCubicSpline(t, p, **scipy_kw)
    tt = dense(t)
    scale = np.abs(p).max()
    _, pos = pose(tt)
    _, vel = pose(tt, 1, frame="world")
    _, acc = pose(tt, 2, frame="world")
    # scipy solves for the first derivatives with a banded LU, rcubic for the second ones by
    # elimination: the two agree to rounding (measured: at most 1.9e-15 of the scale, p'' of
    # natural-clamped).
    assert np.abs(pos - ref(tt)).max() <= 1e-14 * scale
    assert np.abs(vel - ref(tt, 1)).max() <= 1e-14 * scale
    assert np.abs(acc - ref(tt, 2)).max() <= 1e-14 * scale
    # J_pos = int |p''|^2 dt from scipy's second derivative (piecewise linear: Simpson is exact)
    J = 0.0
    for a, b in zip(t[:-1], t[1:]):
        f = lambda s: np.sum(ref(s, 2) ** 2)
        J += (b - a) / 6 * (f(a) + 4 * f((a + b) / 2) + f(b))
    assert abs(pose.position_energy - J) <= 1e-12 * J


def test_attitude_part_is_the_rotation_spline_alone():
    t, rotations, p = pose_keys()
    w0 = [0.1, 0.2, -0.3]
    pose = rcubic.PoseSpline(t, rotations, p, bc="clamped", w0=w0, v1=[1.0, 0.0, 0.0])
    alone = rcubic.RotationSpline(t, rotations, bc="clamped-natural", w0=w0)
    tt = dense(t)
    r, _ = pose(tt)
    assert np.array_equal(r.as_quat(), alone(tt).as_quat())
    for order in (1, 2):
        for frame in ("body", "world"):
            assert np.array_equal(pose(tt, order, frame=frame)[0], alone(tt, order, frame=frame))
    assert np.array_equal(pose.attitude(tt, 1), alone(tt, 1))
    assert pose.attitude_energy == alone.energy
    assert pose.energy(2.0) == alone.energy + pose.position_energy / 4


def test_body_frame_is_the_world_frame_in_body_axes():
    t, rotations, p = pose_keys()
    pose = rcubic.PoseSpline(t, rotations, p)
    tt = dense(t, 101)
    x = pose(tt)[0].as_matrix()
    for order in (1, 2):
        _, world = pose(tt, order, frame="world")
        _, body = pose(tt, order, frame="body")
        assert np.abs(np.einsum("nji,nj->ni", x, world) - body).max() <= 1e-13 * np.abs(world).max()
    r, q = pose(1.3)
    assert isinstance(r, Rotation) and r.single and q.shape == (3,)


def sampled(pose, count=4001):
    tt = dense(pose.times, count)
    w, v = pose(tt, 1)
    dw, a = pose(tt, 2)
    return [np.linalg.norm(x, axis=1).max() for x in (w, dw, v, a)]


@pytest.mark.parametrize("method", ["uniform", "segments"])
def test_retimed_pose_respects_every_limit(method):
    t, rotations, p = pose_keys()
    pose = rcubic.PoseSpline(t, rotations, p, bc="clamped-natural", w0=[0.2, 0.0, 0.1],
                             v0=[1.0, 0, 0])
    limits = dict(max_rate=0.8 * pose.max_rate().value,
                  max_acceleration=0.5 * pose.max_acceleration().value,
                  max_speed=0.6 * pose.max_speed().value,
                  max_linear_acceleration=0.4 * pose.max_linear_acceleration().value)
    r = pose.retimed(**limits, method=method)
    assert r.times[0] == t[0]
    names = ["max_rate", "max_acceleration", "max_speed", "max_linear_acceleration"]
    exact = [getattr(r, n)().value for n in names]
    for name, s, e in zip(names, sampled(r), exact):
        assert s <= limits[name] * (1 + 1e-9), name
        assert e <= limits[name] * (1 + 1e-9), name
        assert s <= e * (1 + 1e-9), name
    if method == "uniform":
        assert max(e / limits[n] if "acc" not in n else np.sqrt(e / limits[n])
                   for n, e in zip(names, exact)) == pytest.approx(1.0, abs=1e-9)
    # the report: the factors are the new intervals over the old ones; uniform is exact
    assert isinstance(r.retiming, rcubic.Retiming) and r.retiming.converged
    np.testing.assert_allclose(r.retiming.factors, np.diff(r.times) / np.diff(t), rtol=1e-12)
    if method == "uniform":
        assert r.retiming.iterations == 0
        assert r.retiming.uniform_duration == pytest.approx(r.times[-1] - t[0], rel=1e-12)
    else:
        assert r.retiming.iterations >= 1
        assert r.times[-1] - t[0] <= r.retiming.uniform_duration * (1 + 1e-12)
    # the keyframes are kept: the retimed spline passes through them at its own knots
    rr, pp = r(r.times)
    assert np.abs(pp - p).max() <= 1e-12 * np.abs(p).max()
    assert np.abs((rr * rotations.inv()).magnitude()).max() <= 1e-9


def test_energy_gradient_matches_central_differences():
    t, rotations, p = pose_keys(n=5)
    rho = 0.7
    pose = rcubic.PoseSpline(t, rotations, p, residual_tolerance=1e-13)
    g = pose.energy_gradient(rho)
    assert g.shape == (len(t) - 2,)
    for i in range(1, len(t) - 1):
        d = 1e-4 * (t[i + 1] - t[i - 1])
        J = []
        for s in (d, -d):
            tt = t.copy()
            tt[i] += s
            J.append(rcubic.PoseSpline(tt, rotations, p, residual_tolerance=1e-13).energy(rho))
        fd = (J[0] - J[1]) / (2 * d)
        assert abs(g[i - 1] - fd) <= 1e-6 * (abs(fd) + pose.energy(rho)), i


def test_errors():
    t, rotations, p = pose_keys()
    with pytest.raises(ValueError, match="positions must have shape"):
        rcubic.PoseSpline(t, rotations, p[:-1])
    bad = p.copy()
    bad[3, 1] = np.nan
    with pytest.raises(ValueError, match="position of keyframe 3"):
        rcubic.PoseSpline(t, rotations, bad)
    closed_t, closed_r, closed_p = pose_keys(closed=True)
    closed_p[-1] += 1e-3
    with pytest.raises(ValueError, match="first and last positions"):
        rcubic.PoseSpline(closed_t, closed_r, closed_p, bc="periodic")
    # The C++ checks of periodic ends, raised as ValueError with their message.
    with pytest.raises(ValueError, match="periodic ends close both parts at both ends"):
        rcubic.PoseSpline(closed_t, closed_r, pose_keys(closed=True)[2], bc="periodic-natural")
    with pytest.raises(ValueError, match=r"a periodic start takes no velocity \(w0 and v0 must"):
        rcubic.PoseSpline(*pose_keys(closed=True), bc="periodic", v0=[0, 0, 0])
    with pytest.raises(ValueError, match="needs w0"):
        rcubic.PoseSpline(t, rotations, p, bc="clamped", w1=[0, 0, 0])
    with pytest.raises(ValueError, match="v1 is only valid"):
        rcubic.PoseSpline(t, rotations, p, v1=[0, 0, 0])
    with pytest.raises(ValueError, match="at least one"):
        rcubic.PoseSpline(t, rotations, p).retimed()


def test_optimise_times_reaches_a_minimum_of_the_pose_energy():
    t, rotations, p = pose_keys(n=11, seed=17)
    rho = 0.8
    pose = rcubic.PoseSpline(t, rotations, p, bc="clamped", w0=[0, 0, 0], v0=[0, 0, 0],
                             w1=[0, 0, 0], v1=[0, 0, 0])
    o = pose.optimise_times(length_scale=rho)
    report = o.optimisation
    assert isinstance(o, rcubic.PoseSpline) and pose.optimisation is None
    assert isinstance(report, rcubic.TimeOptimisation)
    assert report.converged and report.relative_energy_gradient <= 1e-9
    assert report.energy_before == pose.energy(rho)
    assert report.energy_after == o.energy(rho) < pose.energy(rho)
    assert np.array_equal(report.gradient, o.energy_gradient(rho))
    assert o.times[0] == t[0] and o.times[-1] == t[-1]
    # the keyframes and the rest-to-rest ends kept
    r_k, p_k = o(o.times)
    assert np.abs(p_k - p).max() <= 1e-12 * np.abs(p).max()
    assert (r_k * rotations.inv()).magnitude().max() <= 1e-9
    for at in (o.times[0], o.times[-1]):
        w, v = o(at, 1)
        assert np.abs(w).max() <= 1e-10 and np.abs(v).max() <= 1e-12
    # a minimum, from cold solves: J rises when a knot moves by 1e-3 of an interval either way
    tk = o.times
    J = o.energy(rho)
    for i in range(1, len(tk) - 1):
        for s in (-1, 1):
            tt = tk.copy()
            tt[i] += s * 1e-3 * (tk[i + 1] - tk[i] if s > 0 else tk[i] - tk[i - 1])
            cold = rcubic.PoseSpline(tt, rotations, p, bc="clamped", w0=[0, 0, 0], v0=[0, 0, 0],
                                     w1=[0, 0, 0], v1=[0, 0, 0], residual_tolerance=1e-12)
            assert cold.energy(rho) > J, (i, s)


def test_optimise_times_with_large_length_scale_gives_the_attitudes_times():
    t, rotations, p = pose_keys(n=10, seed=23)
    pose = rcubic.PoseSpline(t, rotations, p)
    attitude = pose.attitude.optimise_times()
    far = pose.optimise_times(length_scale=1e5)  # J_pos weighted by 1e-10
    near = pose.optimise_times(length_scale=0.5)
    T = t[-1] - t[0]
    # both optima to the relative gradient 1e-9 (the C++ test's argument, tests/test_pose.cpp)
    assert np.abs(far.times - attitude.times).max() <= 1e-6 * T
    assert np.abs(near.times - attitude.times).max() > 1e-2 * T  # rho matters here


def test_optimise_times_errors():
    t, rotations, p = pose_keys()
    pose = rcubic.PoseSpline(t, rotations, p)
    for rho in (0.0, -1.0, np.inf, np.nan):
        with pytest.raises(ValueError, match="length scale"):
            pose.optimise_times(length_scale=rho)
    with pytest.raises(TypeError, match="length_scale"):
        pose.optimise_times(length_scale=None)
    with pytest.raises(ValueError):
        pose.optimise_times(gradient_tolerance=0.0)
    with pytest.raises(ValueError):
        pose.optimise_times(max_iterations=0)


TOOL = os.environ.get("RCUBIC_SPLINE_TOOL")


@pytest.mark.skipif(TOOL is None, reason="RCUBIC_SPLINE_TOOL is not set (ctest sets it)")
def test_optimise_times_is_the_tools(tmp_path):
    t, rotations, p = pose_keys(n=10, seed=29)
    rho = 0.5
    q = rotations.as_quat()  # scalar last
    rows = ["t,qw,qx,qy,qz,px,py,pz"] + [
        ",".join(repr(float(v)) for v in (ti, w, x, y, z, *pi))
        for ti, (x, y, z, w), pi in zip(t, q, p)]
    knots = tmp_path / "knots.csv"
    run = subprocess.run([TOOL, "--keys", "-", "--bc", "natural", "--samples", "5",
                          "--optimise-times", "--length-scale", repr(rho), "--knots-out",
                          str(knots)], input="\n".join(rows) + "\n", capture_output=True,
                         text=True, check=True)
    tool_times = np.loadtxt(knots, delimiter=",", skiprows=1)[:, 0]
    energy = float(run.stderr.split("energy=")[1].split()[0])
    o = rcubic.PoseSpline(t, rotations, p).optimise_times(length_scale=rho)
    # the same optimiser from the same keyframes, up to the quaternion <-> matrix round trips
    # of the inputs (a few ulps): the same iterations and times to far below the optimum's
    # own spread (1e-6 of T, test above)
    assert int(run.stderr.split("opt_iterations=")[1].split()[0]) == o.optimisation.iterations
    assert np.abs(tool_times - o.times).max() <= 1e-9 * (t[-1] - t[0])
    assert abs(energy - o.energy(rho)) <= 1e-12 * energy


def half_turns():
    """A pose spline turning 5 rad about a tilted axis (through the angle pi, where the
    canonical w >= 0 quaternion flips sign), and its rotation at a time by single evaluation."""
    t = np.arange(6.0)
    axis = np.array([1.0, 2.0, 2.0]) / 3
    rotations = Rotation.from_rotvec(np.outer(t, axis))
    return rcubic.PoseSpline(t, rotations, np.outer(t, [1.0, 0.0, -1.0]))


def assert_sign_continuous(pose, t):
    q = pose(t)[0].as_quat()
    assert q[0, 3] >= 0
    assert np.all(np.sum(q[1:] * q[:-1], axis=1) >= 0)  # no flip between neighbours
    single = np.array([pose(tk)[0].as_quat() for tk in t])
    assert np.allclose(np.abs(np.sum(q * single, axis=1)), 1, rtol=0, atol=1e-15)  # the same
    # rotations; RotationSpline's stream of the same attitude, bit for bit
    assert np.array_equal(q, pose.attitude(t).as_quat())
    return q, single


def test_pose_batch_quaternions_are_sign_continuous_sorted_shuffled_and_across_chunks():
    pose = half_turns()
    # Sorted, 600 times: the angle passes pi near t = 3.14 (index ~ 314), so the chunk boundary
    # at 256 is before the crossing; a second batch puts the crossing before the boundary.
    t = np.linspace(0.0, 5.0, 600)
    q, single = assert_sign_continuous(pose, t)
    assert (single[:, 3] >= 0).all()  # the canonical quaternions ...
    assert np.any(np.sum(single[1:] * single[:-1], axis=1) < 0)  # ... flip once
    assert q[-1, 3] < 0
    late = np.linspace(3.0, 5.0, 600)  # the crossing at index ~ 42, then 256 and 512 boundaries
    q, single = assert_sign_continuous(pose, late)
    assert q[255, 3] < 0 and q[256, 3] < 0 and q[512, 3] < 0  # carried across the chunks
    # Shuffled: the stream in the order given, whatever it is.
    shuffled = np.random.default_rng(5).permutation(t)
    q, _ = assert_sign_continuous(pose, shuffled)
    assert np.any(q[:, 3] < 0)  # flipped where its neighbour needs it
