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


def hard_walk(seed, n_keys=12):
    """Keyframes up to 2.5 rad apart at irregular times (intervals 0.3-3), a hard set."""
    rng = np.random.default_rng(seed)
    t = np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 3.0, n_keys - 1))])
    axes = rng.normal(size=(n_keys - 1, 3))
    axes *= rng.uniform(0.5, 2.5, n_keys - 1)[:, None] / np.linalg.norm(axes, axis=1)[:, None]
    rotations = [Rotation.from_rotvec(rng.normal(size=3))]
    for a in axes:
        rotations.append(rotations[-1] * Rotation.from_rotvec(a))
    return t, Rotation.concatenate(rotations)


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_scipy_midpoint_checks_hold_on_hard_sets_at_every_knot_and_end(seed):
    # test_spline_properties' checks (rtol 1e-15 on the rotation vector, 1e-14 on the rate,
    # at t_i and t_i +- 1e-8, the ends continued) on large angles and irregular times, natural
    # ends. The solver's own end mismatches (the residual) are 1e-13 to 1e-11: the knot
    # correction brings them to rounding.
    t, keys = hard_walk(seed)
    s = rcubic.RotationSpline(t, keys)
    assert s.residual > 1e-16  # there is a mismatch to correct
    h = 1e-8
    # scipy's form, with its rtol taken against each vector's norm (as_rotvec rounds to a few
    # ulps of |rv|, up to pi here, not of each component).
    rv0, rvm, rvp = (s(t + d).as_rotvec() for d in (0, -h, h))
    r0, rm, rp = (s(t + d, 1) for d in (0, -h, h))
    def relative(a, b):
        return np.linalg.norm(a - b, axis=1) / np.linalg.norm(a, axis=1)
    assert relative(rv0, 0.5 * (rvp + rvm)).max() <= 1e-15
    assert relative(r0, 0.5 * (rm + rp)).max() <= 1e-14
    # Frame-free, at every knot and both ends: log(x(t)^T x(t +- h)) sum to the jump of x
    # plus h times that of V (O(h^2) otherwise); scipy's quaternion products round to a few
    # eps each.
    x0, xm, xp = (s(t + d) for d in (0, -h, h))
    defect = np.linalg.norm((x0.inv() * xp).as_rotvec() + (x0.inv() * xm).as_rotvec(), axis=1)
    assert defect.max() <= 16 * np.finfo(float).eps
    # The keyframes, including the last, to a few ulps.
    err = (s(t).inv() * keys).magnitude()
    assert err.max() <= 1e-15


def test_scipy_tests_pass_with_natural_ends_but_the_end_acceleration_check():
    # scipy's test file with rcubic's own default (natural) ends: three of its four spline
    # tests pass as they are; test_spline_properties fails only at its acceleration check at
    # t_0 and t_n, which a natural end cannot pass (V' = 0 there, V' = +-1e-8 V'' beside it,
    # compared with rtol 1e-7 and no atol): python_scipy_suite runs it with bc='chord'.
    suite = pytest.importorskip("scipy.spatial.transform.tests.test_rotation_spline")
    saved = suite.RotationSpline
    suite.RotationSpline = rcubic.RotationSpline
    try:
        suite.test_spline_2_rotations()
        suite.test_constant_attitude()
        suite.test_error_handling()
        with pytest.raises(AssertionError, match="rtol=1e-07"):
            suite.test_spline_properties()
    finally:
        suite.RotationSpline = saved


def test_extrapolation_is_the_default_and_extrapolate_false_raises(walk):
    t, keys = walk
    s = rcubic.RotationSpline(t, keys)
    outside = np.array([t[0] - 1.5, t[0] - 1e-3, t[-1] + 1e-3, t[-1] + 2.0])
    assert len(s(outside)) == 4 and s(outside, 2).shape == (4, 3)
    for e in (False,):
        strict = rcubic.RotationSpline(t, keys, extrapolate=e)
        for call in (lambda: strict(outside), lambda: strict(outside, 1),
                     lambda: strict.matrices(outside), lambda: s(outside, extrapolate=False),
                     lambda: s(t[-1] + 1e-6, 2, extrapolate=False)):
            with pytest.raises(ValueError, match="outside"):
                call()
        assert np.array_equal(strict(t, 1), s(t, 1))  # inside, nothing changes
    assert np.array_equal(strict(outside, 1, extrapolate=True), s(outside, 1))
    with pytest.raises(TypeError):
        rcubic.RotationSpline(t, keys, extrapolate="yes")
    # Planning results keep the setting.
    assert s.retimed(max_rate=1.0).extrapolate and not strict.retimed(max_rate=1.0).extrapolate


def test_extrapolated_rates_are_the_derivatives_of_the_continued_attitude(walk):
    # Beyond the ends the curve is the end cubic continued: x' = x hat(V), and V' the
    # derivative of V, by central differences; in one batch bitwise as one time at a time.
    t, keys = walk
    s = rcubic.RotationSpline(t, keys, bc=("clamped", "natural"), w0=[0.3, 0.2, -0.1])
    tt = np.concatenate([np.linspace(t[0] - 2, t[0] - 0.1, 5), np.linspace(t[-1] + 0.1, t[-1] + 2, 5)])
    h = 1e-5
    # The differences' truncation error grows with the rates (|V| reaches 10 at t_0 - 2).
    scale = (1 + np.linalg.norm(s(tt, 1), axis=1)) ** 3
    fd_rate = body_rate_by_differences(lambda u: s.matrices(u), tt, h)
    assert (np.linalg.norm(s(tt, 1) - fd_rate, axis=1) <= 1e-9 * scale).all()
    fd_acc = (s(tt + h, 1) - s(tt - h, 1)) / (2 * h)
    assert (np.linalg.norm(s(tt, 2) - fd_acc, axis=1) <= 1e-9 * scale).all()
    one = np.array([s(u, 1) for u in tt])
    assert np.array_equal(one, s(tt, 1))
    # frame="world" beyond the ends too: omega = x V, omega' = x V'.
    x = s.matrices(tt)
    for order in (1, 2):
        world = np.einsum("nij,nj->ni", x, s(tt, order))
        assert np.abs(s(tt, order, frame="world") - world).max() <= 1e-13 * np.abs(world).max()
    assert np.array_equal(np.array([s.matrices(u) for u in tt]), s.matrices(tt))


@pytest.mark.parametrize("order", ["sorted", "shuffled", "reversed"])
def test_quaternions_of_every_batch_are_sign_continuous(order):
    # A 12-keyframe walk sampled at 5001 times: as_quat() has no sign flip between
    # neighbours in the order given (rcubic::make_sign_continuous, as the C++ stream), the
    # first has w >= 0, and each is the canonical w >= 0 quaternion up to sign. The canonical
    # stream itself flips (its w crosses 0), so the test can fail.
    t, keys = random_walk(12, 1.0, 7)
    s = rcubic.RotationSpline(t, keys)
    tt = np.linspace(t[0], t[-1], 5001)
    if order == "shuffled":
        tt = np.random.default_rng(3).permutation(tt)
    elif order == "reversed":
        tt = tt[::-1].copy()
    q = s(tt).as_quat()
    canonical = Rotation.from_matrix(s.matrices(tt)).as_quat()
    canonical *= np.where(canonical[:, 3] < 0, -1.0, 1.0)[:, None]
    if order == "sorted":
        assert (np.sum(canonical[1:] * canonical[:-1], axis=1) < 0).any()
    assert (np.sum(q[1:] * q[:-1], axis=1) >= 0).all()
    assert q[0, 3] >= 0
    assert np.abs(np.abs(np.sum(q * canonical, axis=1)) - 1).max() <= 1e-14


def test_times_and_rotations_as_scipy(walk):
    t, keys = walk
    ours, theirs = rcubic.RotationSpline(t, keys), ScipySpline(t, keys)
    assert np.array_equal(ours.times, theirs.times)
    assert isinstance(ours.rotations, Rotation) and len(ours.rotations) == len(keys)
    assert (ours.rotations.inv() * theirs.rotations).magnitude().max() <= 1e-15
    # Periodic ends: the last keyframe is exactly the first.
    loop = Rotation.concatenate([keys, keys[0]])
    p = rcubic.RotationSpline(np.append(t, t[-1] + 1.0), loop, bc="periodic")
    assert np.array_equal(p.rotations[-1].as_matrix(), p.rotations[0].as_matrix())


def test_chord_ends_are_scipys_end_rates(walk):
    t, keys = walk
    s = rcubic.RotationSpline(t, keys, bc="chord")
    w0 = (keys[0].inv() * keys[1]).as_rotvec() / (t[1] - t[0])
    w1 = (keys[-2].inv() * keys[-1]).as_rotvec() / (t[-1] - t[-2])
    c = rcubic.RotationSpline(t, keys, bc="clamped", w0=w0, w1=w1)
    tt = np.linspace(t[0], t[-1], 50)
    assert np.abs(s(tt, 1) - c(tt, 1)).max() <= 1e-13  # the same ends up to their rounding
    theirs = ScipySpline(t, keys)
    assert np.abs(s(t[[0, -1]], 1) - theirs(t[[0, -1]], 1)).max() <= 1e-14
    m = rcubic.RotationSpline(t, keys, bc=("natural", "chord"))
    assert np.abs(m(t[-1], 1) - w1).max() <= 1e-14 and np.abs(m(t[0], 2)).max() <= 1e-12
    with pytest.raises(ValueError, match="chord"):
        rcubic.RotationSpline(t, keys, bc="chord", w0=w0)
