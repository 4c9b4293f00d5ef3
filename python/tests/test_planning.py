"""The planning API on RotationSpline (max_rate, max_acceleration, retimed, optimise_times,
energy_gradient), each checked against a value computed here: dense sampling of the spline's
own order-1/2 evaluation refined by a bounded scalar search, exact fixed-axis cubics, rebuilt
splines at perturbed knot times, and the input keyframes."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rcubic
from conftest import random_walk

SAMPLES = 20001


def sampled_max(spline, order, samples=SAMPLES):
    """max |V| (order 1) or |V'| (order 2) by dense sampling (the knots included: |V'| can peak
    at a knot, where V'' jumps), then a golden-section search to 1e-14 on the two sample
    intervals around the best sample (a maximum there is unimodal): (value, t)."""
    knots = spline.times
    t = np.union1d(np.linspace(knots[0], knots[-1], samples), knots)
    f = np.linalg.norm(spline(t, order), axis=1)
    i = int(np.argmax(f))
    g = lambda s: np.linalg.norm(spline(s, order))
    a, b = t[max(i - 1, 0)], t[min(i + 1, len(t) - 1)]
    r = (np.sqrt(5) - 1) / 2
    c, d = b - r * (b - a), a + r * (b - a)
    fc, fd = g(c), g(d)
    while b - a > 1e-14 * max(1.0, abs(b)):
        if fc >= fd:
            b, d, fd = d, c, fc
            c = b - r * (b - a)
            fc = g(c)
        else:
            a, c, fc = c, d, fd
            d = a + r * (b - a)
            fd = g(d)
    best = max((f[i], t[i]), (fc, c), (fd, d))
    return best[0], best[1]


def fixed_axis_keys(angles, axis=(0.0, 0.0, 1.0)):
    axis = np.asarray(axis) / np.linalg.norm(axis)
    return Rotation.from_rotvec(np.outer(angles, axis))


@pytest.fixture(params=["natural", "clamped"])
def spline(request):
    # tolerance 1e-13: V' is continuous at a knot only to the Newton residual, and a sample just
    # left of a knot sees the left segment's V' (at 1e-10 it exceeds the reported knot value,
    # taken from the right segment, by about 1e-14 relative)
    t, keys = random_walk(7, 0.7, 77, dt=0.8)
    if request.param == "natural":
        return rcubic.RotationSpline(t, keys, residual_tolerance=1e-13)
    return rcubic.RotationSpline(t, keys, bc="clamped", w0=[0.3, -0.2, 0.5], w1=[0.0, 0.4, 0.1],
                                 residual_tolerance=1e-13)


@pytest.mark.parametrize("order", [1, 2])
def test_extrema_match_refined_dense_sampling(spline, order):
    e = spline.max_rate() if order == 1 else spline.max_acceleration()
    assert isinstance(e, rcubic.Extremum)
    value, _ = sampled_max(spline, order)
    # at least as large as every sample, and equal to the refined sample maximum
    assert e.value >= value * (1 - 1e-14)
    assert abs(e.value - value) <= 1e-9 * value
    # the reported place is where the spline attains the value, in the reported segment
    assert abs(np.linalg.norm(spline(e.t, order)) - e.value) <= 1e-12 * e.value
    assert spline.times[e.segment] <= e.t <= spline.times[e.segment + 1]


def test_uniform_rotation_has_constant_rate_angle_over_time():
    # R_i = exp(i 0.4 z) at t_i = 0.5 i, clamped to the uniform velocity: the uniform rotation
    # itself, |V| = 0.4 / 0.5 everywhere and V' = 0.
    w = 0.4 / 0.5
    t = 0.5 * np.arange(6)
    s = rcubic.RotationSpline(t, fixed_axis_keys(0.4 * np.arange(6)), bc="clamped",
                              w0=[0, 0, w], w1=[0, 0, w])
    assert s.max_rate().value == pytest.approx(w, rel=1e-12)
    assert s.max_acceleration().value <= 1e-9


def test_fixed_axis_rest_to_rest_cubic_peaks_at_the_known_places():
    # Two keyframes about one axis, clamped to rest: V' x V = 0, so the angle is the Euclidean
    # cubic theta = A (3 s^2 - 2 s^3), s = t / h: |V| peaks at s = 1/2 with 1.5 A / h, and
    # |V'| = |theta''| peaks at both ends with 6 A / h^2 (the first, t = 0, is reported).
    A, h = 1.2, 2.0
    s = rcubic.RotationSpline([0.0, h], fixed_axis_keys([0.0, A], axis=(1, 2, 2)), bc="clamped",
                              w0=[0, 0, 0], w1=[0, 0, 0])
    rate, accel = s.max_rate(), s.max_acceleration()
    assert rate.value == pytest.approx(1.5 * A / h, rel=1e-12)
    assert rate.t == pytest.approx(h / 2, abs=1e-7)  # a flat maximum: t to sqrt(eps)
    assert rate.segment == 0
    assert accel.value == pytest.approx(6 * A / h ** 2, rel=1e-12)
    assert accel.t == pytest.approx(0.0, abs=1e-12)


LIMITS = [dict(max_rate=0.6), dict(max_acceleration=0.4), dict(max_rate=0.9, max_acceleration=0.5)]


@pytest.mark.parametrize("limits", LIMITS, ids=["rate", "acceleration", "both"])
def test_retimed_respects_the_limits_and_keeps_t0_and_the_keyframes(spline, limits):
    t0 = spline.times
    keys = spline.matrices(t0)
    uniform = spline.retimed(**limits, method="uniform")
    segments = spline.retimed(**limits)
    attained = []
    for new in (uniform, segments):
        assert isinstance(new, rcubic.RotationSpline)
        assert new.times[0] == t0[0]
        assert np.all(np.diff(new.times) > 0)
        np.testing.assert_allclose(new.matrices(new.times), keys, rtol=0, atol=1e-12)
        ratios = []
        for name, order in (("max_rate", 1), ("max_acceleration", 2)):
            if name in limits:
                # the solves' tolerance (1e-10) bounds how far a rebuilt spline's peaks move
                value, _ = sampled_max(new, order)
                assert value <= limits[name] * (1 + 1e-9), (name, value)
                ratios.append(value / limits[name])
        attained.append(max(ratios))
    assert attained[0] == pytest.approx(1.0, abs=1e-9)  # uniform: one limit attained
    # the reports: the factors are the new intervals over the old ones; uniform is exact, the
    # per-segment iteration converged
    for new in (uniform, segments):
        assert isinstance(new.retiming, rcubic.Retiming)
        np.testing.assert_allclose(new.retiming.factors, np.diff(new.times) / np.diff(t0),
                                   rtol=1e-12)
        assert new.retiming.uniform_duration == pytest.approx(uniform.times[-1] - t0[0],
                                                              rel=1e-12)
    assert uniform.retiming.iterations == 0 and uniform.retiming.converged
    assert segments.retiming.converged and segments.retiming.iterations >= 1
    assert segments.times[-1] <= uniform.times[-1] * (1 + 1e-12)
    # uniform: every interval stretched by the same factor
    k = np.diff(uniform.times) / np.diff(t0)
    np.testing.assert_allclose(k, k[0], rtol=1e-12)


def test_retimed_keeps_the_end_conditions():
    t, keys = random_walk(5, 0.6, 5)
    w0, w1 = np.array([0.3, -0.2, 0.5]), np.array([0.0, 0.4, 0.1])
    clamped = rcubic.RotationSpline(t, keys, bc="clamped", w0=w0, w1=w1)
    for method in ("uniform", "segments"):
        new = clamped.retimed(max_rate=0.5, method=method)
        first = (new.times[1] - new.times[0]) / (t[1] - t[0])
        last = (new.times[-1] - new.times[-2]) / (t[-1] - t[-2])
        # a clamped velocity is divided by its interval's stretch factor (V/k under t -> k t)
        np.testing.assert_allclose(new(new.times[0], 1), w0 / first, rtol=0, atol=1e-9)
        np.testing.assert_allclose(new(new.times[-1], 1), w1 / last, rtol=0, atol=1e-9)
        # the result can be retimed again: its end conditions are the ones it was built with
        new.retimed(max_rate=0.4, method=method)
    natural = rcubic.RotationSpline(t, keys).retimed(max_acceleration=0.3)
    assert np.linalg.norm(natural(natural.times[[0, -1]], 2), axis=1).max() <= 1e-9


def test_world_frame_clamped_ends_are_the_body_clamp_rotated():
    # omega = x V at each end: a world-frame clamp equals the body clamp V = R^T omega (the
    # same spline), and the world rate there is omega, the body rate R^T omega.
    t, keys = random_walk(6, 0.6, 11)
    om0, om1 = np.array([0.2, 0.5, -0.3]), np.array([-0.4, 0.1, 0.2])
    world = rcubic.RotationSpline(t, keys, bc="clamped", w0=om0, w1=om1, w_frame="world")
    r = keys.as_matrix()
    body = rcubic.RotationSpline(t, keys, bc="clamped", w0=r[0].T @ om0, w1=r[-1].T @ om1)
    # The start's V is knot data (exact to rounding); the end's clamp is a residual row, met to
    # the solve's tolerance 1e-10 (measured 2.6e-12).
    ends = t[[0, -1]]
    np.testing.assert_allclose(world(ends, 1, frame="world"), [om0, om1], rtol=0, atol=1e-10)
    np.testing.assert_allclose(world(ends, 1), [r[0].T @ om0, r[-1].T @ om1], rtol=0, atol=1e-10)
    tt = np.linspace(t[0], t[-1], 57)
    np.testing.assert_allclose(world(tt, 2), body(tt, 2), rtol=0, atol=1e-9)
    assert abs(world.energy - body.energy) <= 1e-9 * body.energy
    # the mix: world-frame w1 with a natural start
    mixed = rcubic.RotationSpline(t, keys, bc="natural-clamped", w1=om1, w_frame="world")
    np.testing.assert_allclose(mixed(t[-1], 1, frame="world"), om1, rtol=0, atol=1e-10)
    with pytest.raises(ValueError, match="w_frame must be 'body' or 'world'"):
        rcubic.RotationSpline(t, keys, bc="clamped", w0=om0, w1=om1, w_frame="inertial")


def test_optimise_times_lowers_j_to_a_minimum_over_the_interior_knots():
    t, keys = random_walk(6, 0.8, 3)
    s = rcubic.RotationSpline(t, keys)
    o = s.optimise_times()
    report = o.optimisation
    assert isinstance(report, rcubic.TimeOptimisation)
    assert report.converged
    assert report.energy_before == s.energy
    assert report.energy_after == o.energy
    assert o.energy < s.energy
    assert o.times[0] == t[0] and o.times[-1] == t[-1]
    np.testing.assert_allclose(o.matrices(o.times), keys.as_matrix(), rtol=0, atol=1e-12)
    np.testing.assert_array_equal(report.gradient, o.energy_gradient())
    # moving any interior knot by +-1e-3 of its interval raises J (rebuilt independently)
    tt = o.times
    for i in range(1, len(tt) - 1):
        for sign in (-1, 1):
            moved = tt.copy()
            h = (tt[i + 1] - tt[i]) if sign > 0 else (tt[i] - tt[i - 1])
            moved[i] += sign * 1e-3 * h
            J = rcubic.RotationSpline(moved, keys, residual_tolerance=1e-12).energy
            assert J > o.energy, (i, sign, J - o.energy)


def mild_walk(seed, n_keys=30):
    """Issue 20's mild data, drawn here: angle per interval uniform in [0.3, 1.2] rad, mean
    angular speed a clamped random walk in log with adjacent ratios up to 2."""
    rng = np.random.default_rng(seed)
    angles = rng.uniform(0.3, 1.2, n_keys - 1)
    log_speed = np.clip(np.cumsum(np.log(2.0) * rng.uniform(-1, 1, n_keys - 1)), -np.log(2.0),
                        np.log(2.0))
    axes = rng.normal(size=(n_keys - 1, 3))
    axes *= (angles / np.linalg.norm(axes, axis=1))[:, None]
    rotations = [Rotation.from_rotvec(rng.normal(size=3))]
    for a in axes:
        rotations.append(rotations[-1] * Rotation.from_rotvec(a))
    t = np.concatenate([[0.0], np.cumsum(angles / np.exp(log_speed))])
    return t, Rotation.concatenate(rotations)


def test_optimise_times_converges_on_mild_data_and_says_when_it_does_not():
    t, keys = mild_walk(4)
    s = rcubic.RotationSpline(t, keys)
    o = s.optimise_times()
    report = o.optimisation
    assert report.converged
    assert 1 <= report.iterations <= 40
    assert report.solves > report.iterations
    assert report.relative_energy_gradient <= 1e-9
    # a local minimum, checked on splines rebuilt here at perturbed times
    tt = o.times
    for i in range(1, len(tt) - 1):
        for sign in (-1, 1):
            moved = tt.copy()
            h = (tt[i + 1] - tt[i]) if sign > 0 else (tt[i] - tt[i - 1])
            moved[i] += sign * 1e-3 * h
            moved_J = rcubic.RotationSpline(moved, keys, residual_tolerance=1e-12).energy
            assert moved_J > o.energy, (i, sign)
    # one iteration is not enough, and the report says so
    short = s.optimise_times(max_iterations=1).optimisation
    assert not short.converged and short.iterations == 1
    assert short.relative_energy_gradient > 1e-9
    assert short.energy_after < short.energy_before


def test_energy_gradient_matches_central_differences_of_j():
    t, keys = random_walk(5, 0.7, 9)
    s = rcubic.RotationSpline(t, keys, residual_tolerance=1e-12)
    g = s.energy_gradient()
    assert g.shape == (len(t) - 2,)
    h = 1e-5
    for i in range(1, len(t) - 1):
        Jp, Jm = (rcubic.RotationSpline(t + d * h * np.eye(len(t))[i], keys,
                                        residual_tolerance=1e-12).energy
                  for d in (1, -1))
        # central difference error O(h^2) plus solve noise 1e-12 J / h
        assert g[i - 1] == pytest.approx((Jp - Jm) / (2 * h), rel=1e-5, abs=1e-6)


BAD_LIMITS = [(np.nan, ValueError), (-1.0, ValueError), (0.0, ValueError), (np.inf, ValueError),
              ("1", TypeError), ([1.0], TypeError), (True, TypeError), (1 + 0j, TypeError)]


@pytest.mark.parametrize("value,error", BAD_LIMITS, ids=[repr(v) for v, _ in BAD_LIMITS])
@pytest.mark.parametrize("name", ["max_rate", "max_acceleration"])
@pytest.mark.parametrize("method", ["uniform", "segments"])
def test_bad_limits_are_rejected(walk, name, value, error, method):
    s = rcubic.RotationSpline(*walk)
    with pytest.raises(error, match=name):
        s.retimed(**{name: value}, method=method)


def test_bad_planning_arguments_are_rejected(walk):
    s = rcubic.RotationSpline(*walk)
    with pytest.raises(ValueError, match="needs max_rate, max_acceleration or both"):
        s.retimed()
    for method in ("fast", "Uniform", None, 1):
        with pytest.raises(ValueError, match="method must be"):
            s.retimed(max_rate=1.0, method=method)
    with pytest.raises(ValueError, match="must be finite and > 0"):
        s.retimed(max_rate=1.0, max_acceleration=np.nan)
    for tol, error in ((np.nan, ValueError), (-1.0, ValueError), (0.0, ValueError),
                       ("x", TypeError), (None, TypeError)):
        with pytest.raises(error, match="gradient_tolerance"):
            s.optimise_times(gradient_tolerance=tol)
    for it, error in ((0, ValueError), (-3, ValueError), (1.5, TypeError), ("2", TypeError),
                      (True, TypeError)):
        with pytest.raises(error, match="max_iterations"):
            s.optimise_times(max_iterations=it)
    # numpy scalars are numbers
    assert s.retimed(max_rate=np.float32(0.5), method="uniform").max_rate().value == \
        pytest.approx(0.5, rel=1e-6)
    s.optimise_times(max_iterations=np.int64(2))


def test_a_spline_at_rest_cannot_be_retimed():
    keys = Rotation.from_rotvec([[0.1, 0.2, 0.3]] * 4)
    s = rcubic.RotationSpline([0.0, 1.0, 2.0, 3.0], keys)
    for method in ("uniform", "segments"):
        with pytest.raises(ValueError, match="does not move"):
            s.retimed(max_rate=1.0, method=method)
