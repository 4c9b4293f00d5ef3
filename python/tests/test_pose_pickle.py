"""Pickling and copying PoseSpline (python/rcubic/_pickle.py): the attitude through its knot
data, the position through its points, moments and end conditions. The copy is the original bit
for bit (evaluations of every order in both frames, J with a length scale, the maxima, retimed
and optimise_times results), it is not solved again, and a pickle of another rcubic version or
with data that are not a pose spline is refused."""

import copy
import pickle

import numpy as np
import pytest

import rcubic
from conftest import pickle_of_another_version, repickled
from test_pose import pose_keys

W0, V1 = np.array([0.3, -0.2, 0.5]), np.array([0.0, 0.3, -0.4])

POSES = {
    "natural": lambda: rcubic.PoseSpline(*pose_keys()),
    "clamped": lambda: rcubic.PoseSpline(*pose_keys(seed=3), "clamped", w0=W0, v0=[0.5, -1, 2],
                                         v1=V1),
    "world": lambda: rcubic.PoseSpline(*pose_keys(seed=4), "clamped", w0=W0, w1=-W0,
                                       w_frame="world"),
    "mixed": lambda: rcubic.PoseSpline(*pose_keys(seed=5), "natural-clamped", v1=V1),
    "periodic": lambda: rcubic.PoseSpline(*pose_keys(closed=True), "periodic"),
    "threads": lambda: rcubic.PoseSpline(*pose_keys(n=60, seed=9), residual_tolerance=1e-12,
                                         threads=2),
}


def evaluations(s):
    """Every number the pose spline gives at every knot and 7 points inside every interval."""
    knots = s.times
    t = np.concatenate([np.linspace(a, b, 8, endpoint=False) for a, b in zip(knots, knots[1:])]
                       + [knots[-1:]])
    r, p = s(t)
    out = [r.as_quat(), p, knots,
           np.array([s.energy(), s.energy(0.37), s.attitude_energy, s.position_energy])]
    for order in (1, 2):
        for frame in ("body", "world"):
            out.extend(s(t, order, frame=frame))
    return out


def maxima(s):
    return [s.max_rate(), s.max_acceleration(), s.max_speed(), s.max_linear_acceleration()]


def assert_same_bits(a, b):
    for x, y in zip(evaluations(a), evaluations(b), strict=True):
        assert x.shape == y.shape
        assert np.array_equal(x, y)  # == on every number: the same bits (up to the sign of 0)


@pytest.mark.parametrize("kind", sorted(POSES))
@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_a_pickled_pose_spline_is_the_original_bit_for_bit(kind, protocol):
    s = POSES[kind]()
    r = pickle.loads(pickle.dumps(s, protocol=protocol))
    assert type(r) is rcubic.PoseSpline
    assert_same_bits(s, r)
    assert maxima(r) == maxima(s)
    assert np.array_equal(r.energy_gradient(0.5), s.energy_gradient(0.5))


@pytest.mark.parametrize("kind", ["clamped", "periodic"])
def test_deepcopy_and_copy_of_a_pose_spline_are_the_original_bit_for_bit(kind):
    s = POSES[kind]()
    for c in (copy.deepcopy(s), copy.copy(s)):
        assert c._spline is not s._spline
        assert_same_bits(s, c)
        assert maxima(c) == maxima(s)


@pytest.mark.parametrize("kind", ["clamped", "periodic", "world"])
def test_planning_on_an_unpickled_pose_spline_gives_the_same_results(kind):
    s = POSES[kind]()
    r = pickle.loads(pickle.dumps(s))
    rate, speed = 0.8 * s.max_rate().value, 0.7 * s.max_speed().value
    for method in ("segments", "uniform"):
        a = s.retimed(max_rate=rate, max_speed=speed, method=method)
        b = r.retimed(max_rate=rate, max_speed=speed, method=method)
        assert_same_bits(a, b)
        assert maxima(a) == maxima(b)
    a = s.optimise_times(length_scale=2.0, max_iterations=3)
    b = r.optimise_times(length_scale=2.0, max_iterations=3)
    assert_same_bits(a, b)
    assert a.optimisation.energy_after == b.optimisation.energy_after
    assert np.array_equal(a.optimisation.gradient, b.optimisation.gradient)
    # A planned pose spline pickles too, with its optimisation report.
    c = pickle.loads(pickle.dumps(a))
    assert_same_bits(a, c)
    assert c.optimisation.iterations == a.optimisation.iterations
    assert np.array_equal(c.optimisation.gradient, a.optimisation.gradient)
    # And a retimed one with its retiming report.
    d = s.retimed(max_rate=rate, max_speed=speed)
    e = pickle.loads(pickle.dumps(d))
    assert_same_bits(d, e)
    assert e.retiming.iterations == d.retiming.iterations and e.retiming.converged
    assert np.array_equal(e.retiming.factors, d.retiming.factors)
    assert pickle.loads(pickle.dumps(s)).optimisation is None


def test_unpickling_a_pose_spline_does_not_solve(monkeypatch):
    s = POSES["natural"]()
    data = pickle.dumps(s)
    assert s.attitude.iterations > 0

    def no_solve(*args, **kwargs):
        raise AssertionError("the spline was solved again")

    # The ways the package fits a pose spline or its attitude: rcubic._core.PoseSpline and
    # rcubic._core.Spline.
    monkeypatch.setattr(rcubic._core, "PoseSpline", no_solve)
    monkeypatch.setattr(rcubic._core, "Spline", no_solve)
    with pytest.raises(AssertionError):
        rcubic.PoseSpline(*pose_keys())
    r = pickle.loads(data)
    assert r.attitude.iterations == 0  # no Newton step: the knot data were integrated as they are
    assert_same_bits(s, r)


def test_a_pose_pickle_of_another_version_is_refused_naming_both():
    data, other = pickle_of_another_version(POSES["natural"]())
    with pytest.raises(ValueError) as e:
        pickle.loads(data)
    message = str(e.value)
    assert f"PoseSpline was pickled by rcubic {other}" in message
    assert f"unpickled by rcubic {rcubic.__version__}" in message


def edited(part, field, change):
    def edit(state):
        state[part][field] = change(copy.copy(state[part][field]))
    return edit


def nudged(i, j, relative):
    def change(a):
        a = a.copy()
        a[i, j] *= 1 + relative
        return a
    return change


FORGED = {
    # a moment off by 1e-12 relative: far above the 64 eps residual bound of the system
    "moment": (edited("position", "moments", nudged(3, 1, 1e-12)), "moments are not the spline's"),
    "point": (edited("position", "points", nudged(2, 0, 1e-9)), "moments are not the spline's"),
    "velocity": (edited("position", "start_velocity", lambda v: v + 1e-6), "clamped start row"),
    "natural end": (edited("position", "start", lambda _: "natural"), "natural start needs M = 0"),
    "periodic part": (edited("position", "end", lambda _: "periodic"), "periodic at both ends"),
    "short moments": (edited("position", "moments", lambda a: a[:-1]), "moments for"),
    "nan moment": (edited("position", "moments", lambda a: a * np.nan), "non-finite"),
    "unknown end": (edited("position", "end", lambda _: "sideways"), "unknown position end"),
    "missing field": (lambda state: state["position"].pop("moments"),
                      "position data lack moments"),
    "attitude": (edited("knot_data", "dV", nudged(4, 1, 1e-6)), "not a spline: segment"),
    "no position": (lambda state: state.pop("position"), "not the state of a pickled"),
}


@pytest.mark.parametrize("forgery", sorted(FORGED))
def test_a_pose_pickle_whose_data_are_not_a_pose_spline_is_refused(forgery, monkeypatch):
    edit, fragment = FORGED[forgery]
    data = repickled(POSES["clamped"](), edit, monkeypatch)
    with pytest.raises(ValueError, match=fragment):
        pickle.loads(data)
