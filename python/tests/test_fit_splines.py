"""rcubic.fit_splines: a batch of RotationSplines fitted on C++ threads, each the spline
RotationSpline fits alone bit for bit, and a failing problem in the middle reported by its
index (errors="raise") or in its place (errors="return")."""

import numpy as np
import pytest

import rcubic
from conftest import random_walk
from test_pickle import assert_same_bits

W0, W1 = np.array([0.2, -0.1, 0.3]), np.array([0.0, 0.4, -0.2])


def problems():
    """Nine problems, as (times, rotations) tuples and as dicts with every kind of end."""
    out = []
    for i in range(9):
        t, keys = random_walk(6 + i, 0.3 + 0.05 * i, 100 + i, 0.5 + 0.1 * i)
        if i % 3 == 0:
            out.append((t, keys))
        elif i % 3 == 1:
            out.append(dict(times=t, rotations=keys, bc="clamped", w0=W0, w1=W1,
                            residual_tolerance=1e-12))
        else:
            out.append(dict(times=t, rotations=keys.as_matrix(), bc="natural-clamped", w1=W1,
                            w_frame="world"))
    return out


def alone(problem):
    if isinstance(problem, dict):
        return rcubic.RotationSpline(**problem)
    return rcubic.RotationSpline(*problem)


@pytest.mark.parametrize("threads", [1, 2, 4])
def test_each_spline_is_the_one_fitted_alone_bit_for_bit(threads):
    ps = problems()
    fitted = rcubic.fit_splines(ps, threads=threads)
    assert len(fitted) == len(ps)
    for f, p in zip(fitted, ps):
        s = alone(p)
        assert type(f) is rcubic.RotationSpline
        assert f.iterations == s.iterations  # the same solve, step for step
        assert_same_bits(f, s)
    returned = rcubic.fit_splines(ps, threads=threads, errors="return")
    for f, p in zip(returned, ps):
        assert_same_bits(f, alone(p))


def test_defaults_apply_to_every_problem_and_a_dict_overrides_them():
    t, keys = random_walk(7, 0.4, 1)
    a, b = rcubic.fit_splines([(t, keys), dict(times=t, rotations=keys, residual_tolerance=1e-9)],
                              bc="clamped", w0=W0, w1=W1, residual_tolerance=1e-12)
    assert_same_bits(a, rcubic.RotationSpline(t, keys, "clamped", W0, W1, residual_tolerance=1e-12))
    assert_same_bits(b, rcubic.RotationSpline(t, keys, "clamped", W0, W1, residual_tolerance=1e-9))


def test_a_problem_overriding_the_ends_must_fit_its_own_arguments():
    t, keys = random_walk(7, 0.4, 1)
    with pytest.raises(ValueError, match="problem 0: w0 is only valid with a clamped start"):
        rcubic.fit_splines([dict(times=t, rotations=keys, bc="natural")], w0=W0)
    # A generator of problems, and no problems at all.
    out = rcubic.fit_splines((random_walk(5, 0.3, seed) for seed in range(3)), threads=2)
    assert len(out) == 3 and all(isinstance(s, rcubic.RotationSpline) for s in out)
    assert rcubic.fit_splines([]) == []


def failing_batch():
    """problems() with three failures: equal knot times at 2 (ValueError), a tolerance below
    what double resolves without the globalisers at 4 (ConvergenceError: the iteration budget
    stops a solve only once it no longer contracts), and an unknown argument at 7
    (TypeError)."""
    ps = problems()
    t, keys = ps[2]["times"].copy(), ps[2]["rotations"]
    t[3] = t[2]
    ps[2] = dict(ps[2], times=t)
    ps[4] = dict(zip(("times", "rotations"), random_walk(9, 1.2, 3)), residual_tolerance=1e-300,
                 globalise=False)
    ps[7] = dict(ps[7], smoothing=0.5)
    return ps


@pytest.mark.parametrize("threads", [1, 3])
def test_errors_raise_names_the_lowest_failed_index(threads):
    ps = failing_batch()
    with pytest.raises(ValueError) as e:
        rcubic.fit_splines(ps, threads=threads)
    assert str(e.value).startswith("fit_splines: problem 2: CubicSpline: keyframe times must be "
                                   "strictly increasing")
    assert e.value.index == 2
    assert type(e.value.__cause__) is ValueError
    del ps[2]
    with pytest.raises(rcubic.ConvergenceError, match=r"^fit_splines: problem 3: CubicSpline: "
                       r"Newton's method stopped after \d+ iterations") as e:
        rcubic.fit_splines(ps, threads=threads)
    assert e.value.index == 3
    del ps[3]
    with pytest.raises(TypeError, match="^fit_splines: problem 5: .*smoothing") as e:
        rcubic.fit_splines(ps, threads=threads)
    assert e.value.index == 5


@pytest.mark.parametrize("threads", [1, 2])
def test_errors_return_puts_each_exception_in_its_place(threads):
    ps = failing_batch()
    out = rcubic.fit_splines(ps, threads=threads, errors="return")
    assert len(out) == len(ps)
    assert type(out[2]) is ValueError and "strictly increasing" in str(out[2])
    assert type(out[4]) is rcubic.ConvergenceError
    assert type(out[7]) is TypeError and "smoothing" in str(out[7])
    for i in (0, 1, 3, 5, 6, 8):
        assert_same_bits(out[i], alone(ps[i]))


def test_bad_batch_arguments():
    ps = problems()[:2]
    with pytest.raises(ValueError, match="errors must be 'raise' or 'return'"):
        rcubic.fit_splines(ps, errors="ignore")
    with pytest.raises(ValueError, match="BatchFitOptions::threads"):
        rcubic.fit_splines(ps, threads=0)
    with pytest.raises(TypeError, match="threads must be an integer"):
        rcubic.fit_splines(ps, threads=1.5)
    with pytest.raises(TypeError, match="problem 1: a problem must be"):
        rcubic.fit_splines([ps[0], "keys.csv"])
    out = rcubic.fit_splines([ps[0], 42], errors="return")
    assert isinstance(out[0], rcubic.RotationSpline) and type(out[1]) is TypeError
