"""Pickling and copying RotationSpline through its knot data (python/rcubic/_pickle.py): the
copy is the original bit for bit (evaluations of every order and frame, J, residual, extrema,
planning results), it is not solved again, and a pickle of another rcubic version or with
knot data that are not a spline is refused."""

import copy
import pickle

import numpy as np
import pytest

import rcubic
from conftest import pickle_of_another_version, random_walk, repickled

W0, W1 = np.array([0.3, -0.2, 0.5]), np.array([-0.1, 0.4, 0.2])


def loop(n_keys, seed):
    t, keys = random_walk(n_keys - 1, 0.5, seed)
    return np.append(t, float(n_keys - 1)), np.concatenate([keys.as_matrix(), keys[:1].as_matrix()])


SPLINES = {
    "natural": lambda: rcubic.RotationSpline(*random_walk(11, 0.6, 3, 0.7)),
    "clamped": lambda: rcubic.RotationSpline(*random_walk(11, 0.6, 3), "clamped", W0, W1),
    "clamped_world": lambda: rcubic.RotationSpline(*random_walk(11, 0.6, 3), "clamped", W0, W1,
                                                   w_frame="world"),
    "mixed": lambda: rcubic.RotationSpline(*random_walk(11, 0.6, 3), "natural-clamped", w1=W1),
    "periodic": lambda: rcubic.RotationSpline(*loop(10, 5), "periodic"),
    "threads": lambda: rcubic.RotationSpline(*random_walk(141, 0.4, 11), residual_tolerance=1e-12,
                                             threads=2),
}


def evaluations(s):
    """Every number the spline gives at every knot and 7 points inside every interval."""
    knots = s.times
    t = np.concatenate([np.linspace(a, b, 8, endpoint=False) for a, b in zip(knots, knots[1:])]
                       + [knots[-1:]])
    return [s(t).as_quat(), s.matrices(t), s(t, 1), s(t, 2), s(t, 1, frame="world"),
            s(t, 2, frame="world"), knots, np.array([s.energy, s.residual])]


def assert_same_bits(a, b):
    for x, y in zip(evaluations(a), evaluations(b), strict=True):
        assert x.shape == y.shape
        assert np.array_equal(x, y)  # == on every number: the same bits (up to the sign of 0)


@pytest.mark.parametrize("kind", sorted(SPLINES))
@pytest.mark.parametrize("protocol", range(2, pickle.HIGHEST_PROTOCOL + 1))
def test_a_pickled_spline_is_the_original_bit_for_bit(kind, protocol):
    s = SPLINES[kind]()
    r = pickle.loads(pickle.dumps(s, protocol=protocol))
    assert type(r) is rcubic.RotationSpline
    assert_same_bits(s, r)
    assert r.max_rate() == s.max_rate()
    assert r.max_acceleration() == s.max_acceleration()
    assert np.array_equal(r.energy_gradient(), s.energy_gradient())


@pytest.mark.parametrize("kind", ["clamped", "periodic"])
def test_deepcopy_and_copy_are_the_original_bit_for_bit(kind):
    s = SPLINES[kind]()
    for c in (copy.deepcopy(s), copy.copy(s)):
        assert c._spline is not s._spline
        assert_same_bits(s, c)


@pytest.mark.parametrize("kind", ["clamped_world", "periodic"])
def test_planning_on_an_unpickled_spline_gives_the_same_results(kind):
    s = SPLINES[kind]()
    r = pickle.loads(pickle.dumps(s))
    limit = 0.8 * s.max_rate().value
    for method in ("segments", "uniform"):
        assert_same_bits(s.retimed(max_rate=limit, method=method),
                         r.retimed(max_rate=limit, method=method))
    a, b = s.optimise_times(max_iterations=3), r.optimise_times(max_iterations=3)
    assert_same_bits(a, b)
    assert a.optimisation.energy_after == b.optimisation.energy_after
    assert np.array_equal(a.optimisation.gradient, b.optimisation.gradient)
    # A planned spline pickles too, with its optimisation report.
    c = pickle.loads(pickle.dumps(a))
    assert_same_bits(a, c)
    assert c.optimisation.iterations == a.optimisation.iterations
    assert np.array_equal(c.optimisation.gradient, a.optimisation.gradient)


def test_unpickling_does_not_solve(monkeypatch):
    s = SPLINES["natural"]()
    data = pickle.dumps(s)
    assert s.iterations > 0

    def no_solve(*args, **kwargs):
        raise AssertionError("the spline was solved again")

    # The one way the package solves a spline is rcubic._core.Spline (RotationSpline.__init__).
    monkeypatch.setattr(rcubic._core, "Spline", no_solve)
    with pytest.raises(AssertionError):
        rcubic.RotationSpline(*random_walk(5, 0.5, 1))
    r = pickle.loads(data)
    assert r.iterations == 0  # no Newton step: the knot data were integrated as they are
    assert_same_bits(s, r)


def test_a_pickle_of_another_version_is_refused_naming_both():
    data, other = pickle_of_another_version(SPLINES["natural"]())
    with pytest.raises(ValueError) as e:
        pickle.loads(data)
    message = str(e.value)
    assert f"pickled by rcubic {other}" in message
    assert f"unpickled by rcubic {rcubic.__version__}" in message


def test_a_pickle_whose_knot_data_are_not_a_spline_is_refused(monkeypatch):
    s = SPLINES["clamped"]()

    def nudge_dV(state):
        state["knot_data"]["dV"] = state["knot_data"]["dV"].copy()
        state["knot_data"]["dV"][4, 1] += 1e-6

    with pytest.raises(ValueError, match=r"not a spline: segment [34] .*tolerance"):
        pickle.loads(repickled(s, nudge_dV, monkeypatch))

    def other_end(state):
        state["knot_data"]["end"] = "natural"

    with pytest.raises(ValueError, match="not a spline: segment 9"):
        pickle.loads(repickled(s, other_end, monkeypatch))

    def short_V(state):
        state["knot_data"]["V"] = state["knot_data"]["V"][:-1]

    with pytest.raises(ValueError, match="need 10 V, got 9"):
        pickle.loads(repickled(s, short_V, monkeypatch))

    def unknown_end(state):
        state["knot_data"]["start"] = "sideways"

    with pytest.raises(ValueError, match="unknown end condition 'sideways'"):
        pickle.loads(repickled(s, unknown_end, monkeypatch))

    def no_rotations(state):
        del state["knot_data"]["rotations"]

    with pytest.raises(ValueError, match="lack rotations"):
        pickle.loads(repickled(s, no_rotations, monkeypatch))
