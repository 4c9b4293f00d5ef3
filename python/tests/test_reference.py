"""rcubic.solve, rcubic.NearlyGeodesic and RotationSpline against the independent reference
solutions of tests/data (the paper's Examples 9 and 10 integrated by scipy's DOP853 outside
this project, accurate to about 3e-13 in x and 2e-15 in V)."""

import numpy as np
import pytest

import rcubic
from conftest import read_reference

EXAMPLES = ["example9.csv", "example10.csv"]


@pytest.mark.parametrize("name", EXAMPLES)
@pytest.mark.parametrize("method", ["cvode", "geometric"])
def test_integrators_match_the_reference(name, method):
    if method == "cvode" and not rcubic.has_cvode:
        pytest.skip("rcubic was built without CVODE")
    t, V, dV, ddV, x = read_reference(name)
    assert len(t) > 40
    s = rcubic.solve(V[0], dV[0], ddV[0], t, method=method, rtol=1e-12, atol=1e-14)
    assert np.array_equal(s.t, t)
    assert s.x.shape == (len(t), 3, 3) and s.V.shape == (len(t), 3)
    assert np.abs(s.x - x).max() <= 1e-9
    for got, ref in ((s.V, V), (s.dV, dV), (s.ddV, ddV)):
        assert np.abs(got - ref).max() <= 1e-9


@pytest.mark.parametrize("name", EXAMPLES)
def test_closed_forms_and_their_error_estimate_against_the_reference(name):
    t, V, dV, ddV, x = read_reference(name)
    ng = rcubic.NearlyGeodesic(V[0], dV[0], ddV[0])
    est = ng.error_estimate(t)
    attitude_error = np.linalg.norm(ng.x(t) - x, axis=(1, 2))
    velocity_error = np.linalg.norm(ng.V2(t) - V, axis=1)
    # The estimates are those of the C++ NearlyGeodesic::error_estimate: the linearised attitude
    # error and |V^2 - V^1| as an upper estimate of |V - V^2|. Where the linearisation holds
    # (estimated attitude error below 0.1) the attitude estimate is the actual error to 10 %.
    linear = (est.attitude < 0.1) & (t > 0)
    assert linear.sum() >= 10
    ratio = attitude_error[linear] / est.attitude[linear]
    assert np.all((ratio > 0.9) & (ratio < 1.1)), ratio
    assert np.all(velocity_error[linear] <= est.velocity[linear])
    # At t0 the closed forms are the initial data.
    assert np.abs(ng.x(t[0]) - x[0]).max() <= 1e-15
    assert np.abs(ng.V1(t[0]) - V[0]).max() == 0 and np.abs(ng.V2(t[0], 1) - dV[0]).max() <= 1e-15
    # solve(method="approx") is x^ and V^2 with its first two derivatives.
    s = rcubic.solve(V[0], dV[0], ddV[0], t, method="approx")
    assert np.array_equal(s.x, ng.x(t))
    assert np.array_equal(s.V, ng.V2(t)) and np.array_equal(s.dV, ng.V2(t, 1))
    assert np.array_equal(s.ddV, ng.V2(t, 2))


def test_a_clamped_spline_through_samples_of_example_10_is_that_cubic():
    # As tests/test_spline.cpp: keyframes at t = 0, 1, ..., 10 of the reference cubic and its own
    # V at both ends; the clamped spline is the cubic itself.
    t, V, dV, ddV, x = read_reference("example10.csv")
    keys = np.isclose(t, np.round(t), atol=1e-12, rtol=0)
    assert keys.sum() == 11
    s = rcubic.RotationSpline(t[keys], x[keys], bc="clamped", w0=V[0], w1=V[-1])
    assert np.abs(s.matrices(t) - x).max() <= 1e-9
    assert np.abs(s(t, 1) - V).max() <= 1e-9
    assert np.abs(s(t, 2) - dV).max() <= 1e-9
    assert np.abs(s(t).as_matrix() - x).max() <= 1e-9


def test_a_time_shift_and_an_initial_attitude_move_the_solution_accordingly():
    # x(t) = x0 x_ref(t - t0) for the same V data started at t0 (left invariance).
    t, V, dV, ddV, x = read_reference("example9.csv")
    x0 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    s = rcubic.solve(V[0], dV[0], ddV[0], t + 3.0, x0=x0, t0=3.0, method="geometric",
                     rtol=1e-12, atol=1e-14)
    assert np.abs(s.x - x0 @ x).max() <= 1e-9
    assert np.abs(s.V - V).max() <= 1e-9
