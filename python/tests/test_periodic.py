"""bc="periodic" on RotationSpline: closed loops, against scipy's periodic cubic spline of the
angle (about one fixed axis the Riemannian cubic spline is the Euclidean spline of the angle),
the constant-rate rotation, continuity across the wrap, and the errors."""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation

import rcubic


def test_about_one_axis_it_is_the_periodic_spline_of_the_angle():
    # Uneven angles and times about a fixed axis a, closing after one turn. theta(t) minus the
    # mean rate is periodic in value, so scipy's periodic CubicSpline of it plus that rate is
    # the C^2 cubic spline of the angle with theta' and theta'' periodic.
    t = np.array([0.0, 1.0, 2.5, 3.5, 5.0])
    theta = np.array([0.0, 1.2, 3.0, 4.5, 2 * np.pi])
    a = np.array([2.0, -1.0, 2.0]) / 3.0
    base = Rotation.from_rotvec([0.3, -0.7, 0.2])
    keys = base * Rotation.from_rotvec(theta[:, None] * a)
    s = rcubic.RotationSpline(t, keys, bc="periodic", residual_tolerance=1e-12)
    w = 2 * np.pi / (t[-1] - t[0])
    g = CubicSpline(t, theta - w * t, bc_type="periodic")
    tt = np.linspace(t[0], t[-1], 401)
    ref_x = base * Rotation.from_rotvec((g(tt) + w * tt)[:, None] * a)
    assert np.max((s(tt).inv() * ref_x).magnitude()) <= 1e-10
    assert np.max(np.abs(s(tt, 1) - (g(tt, 1) + w)[:, None] * a)) <= 1e-9
    assert np.max(np.abs(s(tt, 2) - g(tt, 2)[:, None] * a)) <= 1e-9


def test_keyframes_on_a_circle_give_the_constant_rate_rotation():
    n, h = 6, 0.4
    a = np.array([0.0, 0.6, 0.8])
    t = h * np.arange(n + 1)
    keys = Rotation.from_rotvec((2 * np.pi * np.arange(n + 1) / n)[:, None] * a)
    s = rcubic.RotationSpline(t, keys, bc="periodic")
    tt = np.linspace(0, n * h, 97)
    w = 2 * np.pi / (n * h)
    assert np.max(np.abs(s(tt, 1) - w * a)) <= 1e-13
    assert np.max(np.abs(s(tt, 2))) <= 1e-13
    assert s.energy <= 1e-26


def closed_loop(n, seed):
    rng = np.random.default_rng(seed)
    phi = 2 * np.pi * np.arange(n + 1) / n
    r = np.stack([0.9 * np.cos(phi), 0.9 * np.sin(phi), 0.3 * np.sin(2 * phi)], axis=1)
    r[1:-1] += rng.uniform(-0.15, 0.15, size=(n - 1, 3))
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.5, 1.5, size=n))])
    return t, Rotation.from_rotvec(r)


def test_a_loop_is_continuous_across_the_wrap_and_stays_so_when_retimed():
    t, keys = closed_loop(7, 3)
    s = rcubic.RotationSpline(t, keys, bc="periodic", residual_tolerance=1e-12)
    for spline in (s, s.retimed(max_rate=0.5 * s.max_rate().value),
                   s.retimed(max_acceleration=0.5 * s.max_acceleration().value, method="uniform"),
                   s.optimise_times()):
        a, b = spline.times[0], spline.times[-1]
        assert (spline(a).inv() * spline(b)).magnitude() <= 1e-10
        for order in (1, 2):
            assert np.max(np.abs(spline(a, order) - spline(b, order))) <= 1e-9
        # Not natural ends: V' does not vanish at t_0.
        assert np.linalg.norm(spline(a, 2)) > 1e-3
        # Rates near the wrap by differences of the attitude: the motion continued past t_n is
        # the motion from t_0 (body rate vee(x^T x') from both sides).
        d = 1e-5 * (b - a)
        x = spline([a, a + d, b - d, b]).as_matrix()
        before = x[3].T @ (x[3] - x[2]) / d
        after = x[0].T @ (x[1] - x[0]) / d
        assert np.max(np.abs(before - after)) <= 1e-3 * np.linalg.norm(spline(a, 1))


def test_q_and_minus_q_close_the_loop():
    t, keys = closed_loop(5, 4)
    q = keys.as_quat()
    q[-1] = -q[0]
    s = rcubic.RotationSpline(t, Rotation.from_quat(q), bc="periodic")
    # x(t_n) is the last segment's integrated end: it meets keyframe n = keyframe 0 to the
    # solver's rotation residual (radians, max-norm per component, so sqrt(3) in the norm).
    assert s.residual <= 1e-10
    assert (s(t[0]).inv() * s(t[-1])).magnitude() <= np.sqrt(3) * s.residual


def test_periodic_needs_the_same_first_and_last_rotation():
    t, keys = closed_loop(5, 5)
    open_ = Rotation.concatenate([keys[:-1], keys[0] * Rotation.from_rotvec([0, 0, 1e-5])])
    with pytest.raises(ValueError, match="same rotation"):
        rcubic.RotationSpline(t, open_, bc="periodic")
    with pytest.raises(ValueError, match="periodic at both ends"):
        rcubic.RotationSpline(t, keys, bc="periodic-natural")
    with pytest.raises(ValueError, match=r"a periodic end takes no velocity \(w1 must be None\)"):
        rcubic.RotationSpline(t, keys, bc="periodic", w1=[0.0, 0.0, 0.0])
