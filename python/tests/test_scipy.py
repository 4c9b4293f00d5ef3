"""rcubic.RotationSpline against scipy's RotationSpline (scipy 1.10): the same call, exact
agreement on a uniform rotation, and the frames of both rates checked numerically."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation
from scipy.spatial.transform import RotationSpline as ScipySpline

import rcubic
from conftest import body_rate_by_differences, random_walk


def uniform_rotation():
    """x(t) = R0 exp(t hat(w)): constant body rate w about a fixed axis, equally spaced times."""
    t = np.linspace(0.0, 6.0, 13)
    w = np.array([0.3, -0.5, 0.2])
    r0 = Rotation.from_rotvec([0.4, 0.1, -0.7])
    return t, r0 * Rotation.from_rotvec(t[:, None] * w), w, r0


def test_on_a_uniform_rotation_both_splines_are_the_rotation_itself():
    t, keys, w, r0 = uniform_rotation()
    ours, theirs = rcubic.RotationSpline(t, keys), ScipySpline(t, keys)
    tt = np.linspace(t[0], t[-1], 241)
    exact = (r0 * Rotation.from_rotvec(tt[:, None] * w)).as_matrix()
    eps = np.finfo(float).eps
    # Measured: x and V within 5 eps of exact for both, V' within 30 eps of zero.
    for s in (ours, theirs):
        assert np.abs(s(tt).as_matrix() - exact).max() <= 16 * eps
        assert np.abs(s(tt, 1) - w).max() <= 16 * eps
        assert np.abs(s(tt, 2)).max() <= 64 * eps
    assert np.abs(ours(tt).as_matrix() - theirs(tt).as_matrix()).max() <= 16 * eps
    assert np.abs(ours(tt, 1) - theirs(tt, 1)).max() <= 16 * eps
    assert ours.iterations == 0  # the flat warm start is this geodesic
    assert ours.energy <= 1e-25


def test_same_call_and_return_types_as_scipy(walk):
    t, keys = walk
    ours, theirs = rcubic.RotationSpline(t, keys), ScipySpline(t, keys)
    tt = np.linspace(t[0], t[-1], 7)
    for s in (ours, theirs):
        assert isinstance(s(1.5), Rotation) and s(1.5).single
        assert isinstance(s(tt), Rotation) and len(s(tt)) == 7
        assert s(1.5, 1).shape == (3,) and s(tt, 1).shape == (7, 3)
        assert s(1.5, 2).shape == (3,) and s(tt, 2).shape == (7, 3)
        assert s(list(tt), 1).shape == (7, 3)
    # An (n, 3, 3) array of matrices is the same input as the Rotation.
    other = rcubic.RotationSpline(t, keys.as_matrix())
    assert np.array_equal(other(tt, 1), ours(tt, 1))
    # Both interpolate.
    assert np.abs(ours(t).as_matrix() - keys.as_matrix()).max() <= 1e-10
    assert np.abs(ours.times - t).max() == 0


@pytest.mark.parametrize("which", ["rcubic", "scipy"])
def test_both_rates_are_body_frame_and_order_2_is_the_derivative_of_order_1(walk, which):
    t, keys = walk
    s = rcubic.RotationSpline(t, keys) if which == "rcubic" else ScipySpline(t, keys)
    # Inside the segments (the difference quotients must not straddle a knot, where scipy's
    # acceleration is only continuous).
    tt = (t[:-1, None] + np.array([0.2, 0.5, 0.8])).ravel()
    h = 1e-5
    fd_rate = body_rate_by_differences(lambda u: s(u).as_matrix(), tt, h)
    assert np.abs(s(tt, 1) - fd_rate).max() <= 1e-8
    fd_acc = (s(tt + h, 1) - s(tt - h, 1)) / (2 * h)
    assert np.abs(s(tt, 2) - fd_acc).max() <= 1e-8


def test_world_frame_rates_against_numerical_differentiation(walk):
    t, keys = walk
    s = rcubic.RotationSpline(t, keys, bc=("natural", "clamped"), w1=[0.1, 0.2, -0.3])
    tt = np.linspace(t[0] + 0.1, t[-1] - 0.1, 50)
    h = 1e-5
    x = s.matrices(tt)
    dx = (s.matrices(tt + h) - s.matrices(tt - h)) / (2 * h)
    # omega = vee(x' x^T), the world (spatial) angular velocity; omega' by differences of it.
    from conftest import vee
    omega = vee(dx @ np.swapaxes(x, -1, -2))
    assert np.abs(s(tt, 1, frame="world") - omega).max() <= 1e-8
    domega = (s(tt + h, 1, frame="world") - s(tt - h, 1, frame="world")) / (2 * h)
    assert np.abs(s(tt, 2, frame="world") - domega).max() <= 1e-8
    # And they are x V, x V'.
    assert np.allclose(s(tt, 1, frame="world"), np.einsum("nij,nj->ni", x, s(tt, 1)),
                       rtol=0, atol=1e-15)


def test_rcubic_and_scipy_differ_on_a_random_walk_and_rcubic_has_the_lower_energy():
    t, keys = random_walk(30, 0.5, 7)
    ours, theirs = rcubic.RotationSpline(t, keys), ScipySpline(t, keys)
    tt = np.linspace(t[0], t[-1], 2001)
    # scipy's J by the trapezoid rule on a fine grid; rcubic's J is exact.
    def energy(s):
        a = np.sum(s(tt, 2) ** 2, axis=1)
        return np.trapz(a, tt)
    assert abs(energy(ours) - ours.energy) <= 1e-5 * ours.energy
    assert energy(theirs) > ours.energy
    assert np.abs(ours(tt, 1) - theirs(tt, 1)).max() > 1e-3
