"""Errors: rcubic's C++ exceptions arrive as ValueError / rcubic.ConvergenceError with the C++
message, and no input crashes the interpreter (a bounded, seeded fuzz of every entry point)."""

import threading
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

import rcubic
from conftest import random_walk

EX10 = ([1.0, 0.05, 0.0], [0.0, 0.0, 0.025], [0.0125, 0.0125, 0.0125])


def test_invalid_arguments_are_value_errors_with_the_cpp_message():
    t, keys = random_walk(4, 0.5, 1)
    s = rcubic.RotationSpline(t, keys)
    with pytest.raises(ValueError, match=r"CubicSpline::evaluate: t = 4 is outside \[0, 3\]"):
        s(4.0, extrapolate=False)  # outside: extrapolated by default, as scipy
    with pytest.raises(ValueError, match="keyframe times must be strictly increasing"):
        rcubic.RotationSpline([0.0, 2.0, 1.0, 3.0], keys)
    with pytest.raises(ValueError, match="need at least 2 keyframes"):
        rcubic.RotationSpline([0.0], keys[:1])
    with pytest.raises(ValueError, match=r"keyframe 1: SO3::from_matrix: matrix is not orthonormal"):
        m = keys.as_matrix()
        m[1] *= 1.01
        rcubic.RotationSpline(t, m)
    with pytest.raises(ValueError, match="keyframe 0: SO3::from_matrix: determinant"):
        rcubic.RotationSpline(t, -keys.as_matrix())
    with pytest.raises(ValueError, match=r"t = nan is not a finite time"):
        s(np.nan)  # extrapolated by default, but no extrapolation takes a NaN
    with pytest.raises(ValueError, match="not strictly increasing"):
        rcubic.solve(*EX10, [1.0, 0.5], method="geometric")
    with pytest.raises(ValueError, match="is before"):
        rcubic.solve(*EX10, [-1.0], method="cvode" if rcubic.has_cvode else "geometric")
    with pytest.raises(ValueError, match="method must be"):
        rcubic.solve(*EX10, [1.0], method="rk4")
    with pytest.raises(ValueError, match=r"V\(t0\)"):
        rcubic.solve([np.nan, 0, 0], EX10[1], EX10[2], [1.0])
    with pytest.raises(ValueError, match="d = |D| = 0"):
        rcubic.NearlyGeodesic(*EX10, D=[0.0, 0.0, 0.0])


def test_end_conditions_are_checked():
    t, keys = random_walk(4, 0.5, 1)
    with pytest.raises(ValueError, match="first and last keyframes to be the same rotation"):
        rcubic.RotationSpline(t, keys, bc="periodic")
    with pytest.raises(ValueError, match="periodic at both ends"):
        rcubic.RotationSpline(t, keys, bc=("periodic", "natural"))
    with pytest.raises(ValueError, match=r"a periodic start takes no velocity \(w0 must be None\)"):
        rcubic.RotationSpline(t, keys, bc="periodic", w0=[0, 0, 0])
    with pytest.raises(ValueError, match="a clamped start needs w0"):
        rcubic.RotationSpline(t, keys, bc="clamped", w1=[0, 0, 0])
    with pytest.raises(ValueError, match="w1 is only valid with a clamped end"):
        rcubic.RotationSpline(t, keys, w1=[0, 0, 0])
    with pytest.raises(ValueError, match="bc must be"):
        rcubic.RotationSpline(t, keys, bc="not-a-knot")
    with pytest.raises(ValueError, match=r"clamped start velocity = \(nan"):
        rcubic.RotationSpline(t, keys, bc="clamped", w0=[np.nan, 0, 0], w1=[0, 0, 0])
    with pytest.raises(ValueError, match=r"w0 must have shape \(3,\)"):
        rcubic.RotationSpline(t, keys, bc="clamped", w0=[0, 0], w1=[0, 0, 0])
    # The pair form and the string form are the same spline.
    a = rcubic.RotationSpline(t, keys, bc=("natural", "clamped"), w1=[0.1, 0, 0])
    b = rcubic.RotationSpline(t, keys, bc="natural-clamped", w1=[0.1, 0, 0])
    assert a.energy == b.energy


def test_convergence_errors_are_rcubic_convergence_error_a_runtime_error():
    assert issubclass(rcubic.ConvergenceError, RuntimeError)
    t, keys = random_walk(20, 1.0, 2)
    with pytest.raises(rcubic.ConvergenceError, match="CubicSpline") as info:
        rcubic.RotationSpline(t, keys, max_iterations=1, globalise=False)
    assert "iteration" in str(info.value)


def test_threads_build_the_same_spline_and_below_one_is_a_value_error():
    t, keys = random_walk(200, 0.5, 4)  # 2 ranges of at least 64 segments with 2 threads
    tt = np.linspace(t[0], t[-1], 2001)
    serial = rcubic.RotationSpline(t, keys)
    for threads in (2, 3):
        s = rcubic.RotationSpline(t, keys, threads=threads)
        assert s.residual <= 1e-10
        # Two solves to the tolerance of the same spline (tests/test_spline_threads.cpp).
        assert np.max(np.abs(s(tt).as_matrix() - serial(tt).as_matrix())) <= 1e-8
        assert abs(s.energy - serial.energy) <= 1e-9 * serial.energy
    for threads in (0, -2):
        with pytest.raises(ValueError, match=r"SplineOptions::threads \(must be >= 1\)"):
            rcubic.RotationSpline(t, keys, threads=threads)


def test_integrator_failures_are_runtime_errors():
    with pytest.raises(RuntimeError, match="geometric integrator failed"):
        rcubic.solve([1e150, 0, 0], [0, 0, 0], [0, 1, 0], [1.0], method="geometric")


def test_threads_share_a_spline_and_get_the_single_threaded_results():
    t, keys = random_walk(50, 0.5, 3)
    s = rcubic.RotationSpline(t, keys)
    tt = np.linspace(t[0], t[-1], 20001)
    expected = s(tt, 1)
    results = [None] * 4

    def work(i):
        results[i] = s(tt, 1)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        assert np.array_equal(r, expected)


# --- fuzz -------------------------------------------------------------------------------------

OK_ERRORS = (ValueError, TypeError, RuntimeError)


def random_value(rng, good_shape):
    """An argument that is right half of the time, else of a wrong shape, dtype, layout or with
    NaN / inf."""
    choice = rng.integers(18)
    shape = good_shape
    if choice == 0:  # wrong shape
        shape = tuple(int(k) for k in rng.integers(0, 5, size=rng.integers(0, 4)))
    a = rng.normal(scale=10.0 ** rng.integers(-3, 2), size=shape)
    if choice == 1 and a.size:  # NaN / inf / huge
        a.flat[rng.integers(a.size)] = rng.choice([np.nan, np.inf, -np.inf, 1e300])
    if choice == 2:
        return a.astype(rng.choice([np.float32, np.int64, np.complex128, np.bool_, object]))
    if choice == 3:
        return a.astype(str)
    if choice == 4:  # non-contiguous view of the right shape
        big = np.zeros(tuple(2 * k for k in shape) if shape else (2,))
        view = big[tuple(slice(None, None, 2) for _ in shape)] if shape else big[0]
        view[...] = a
        return view
    if choice == 5:
        return a.tolist()
    if choice == 6:
        return None
    if choice == 7 and len(shape) >= 2:  # a transposed (Fortran-ordered) array
        return np.asfortranarray(a)
    return a


def random_rotations(rng, n):
    r = random_walk(n, 1.0, int(rng.integers(1 << 30)))[1].as_matrix() if n else np.zeros((0, 3, 3))
    return r if rng.integers(4) else random_value(rng, (n, 3, 3))


def random_times(rng, n):
    t = np.cumsum(rng.uniform(0.1, 2.0, size=n))
    return t if rng.integers(4) else random_value(rng, (n,))


def check_finite(result):
    if isinstance(result, rcubic.RotationSpline):
        result = (result.energy, result.residual, result.times)
    elif isinstance(result, rcubic.NearlyGeodesic):
        result = (result.d, result.t0)
    values = result if isinstance(result, tuple) else (result,)
    for v in values:
        if isinstance(v, Rotation):
            v = v.as_quat()
        assert np.all(np.isfinite(np.asarray(v, dtype=float)))


def call(f, *args, **kwargs):
    try:
        r = f(*args, **kwargs)
    except OK_ERRORS:
        return None
    check_finite(r)
    return r


def test_fuzz_every_entry_point_raises_python_exceptions_only():
    rng = np.random.default_rng(20261216)
    bcs = ["natural"] * 4 + ["clamped", "natural-clamped", ("clamped", "natural"), "periodic", 3]
    splines = 0
    for _ in range(400):
        n = int(rng.choice([0, 1, 2, 3, 4, 5, 6, 7]))
        bc = bcs[rng.integers(len(bcs))]
        w0, w1 = (None if rng.integers(2) else random_value(rng, (3,)) for _ in range(2))
        s = call(rcubic.RotationSpline, random_times(rng, n), random_rotations(rng, n), bc=bc,
                 w0=w0, w1=w1)
        if s is None:
            continue
        splines += 1
        t0, t1 = s.times[0], s.times[-1]
        for _ in range(4):
            tt = rng.uniform(t0 - 0.5, t1 + 0.5, size=int(rng.integers(0, 5)))
            arg = tt if rng.integers(2) else random_value(rng, tt.shape)
            call(s, arg, order=int(rng.integers(-1, 4)), frame=rng.choice(["body", "world", "x"]))
    methods = ["cvode", "geometric", "approx", "nope", None]
    for _ in range(300):
        args = [random_value(rng, (3,)) for _ in range(3)]
        times = np.sort(rng.uniform(0, 5, size=int(rng.integers(0, 4))))
        times = times if rng.integers(2) else random_value(rng, times.shape)
        x0 = None if rng.integers(2) else random_value(rng, (3, 3))
        call(rcubic.solve, *args, times, x0=x0, method=methods[rng.integers(len(methods))])
        ng = call(rcubic.NearlyGeodesic, *args, x0=x0, D=None if rng.integers(2) else args[0])
        if ng is not None:
            call(ng.x, times)
            call(ng.V1, times, order=int(rng.integers(-1, 5)))
            call(ng.V2, times)
            call(ng.error_estimate, times)
    assert splines >= 30  # the fuzz reached evaluation often enough


# --- the GIL ----------------------------------------------------------------------------------


def main_thread_progress_during(call):
    """Runs `call` in a worker thread while this thread keeps executing Python; returns (the
    call's duration, the span of this thread's timestamps that fall inside the call). If the
    call held the GIL, this thread could not run inside it and the span would be about 0."""
    stamps, window = [], {}
    started, done = threading.Event(), threading.Event()

    def worker():
        started.set()
        window["start"] = time.perf_counter()
        call()
        window["end"] = time.perf_counter()
        done.set()

    th = threading.Thread(target=worker)
    th.start()
    started.wait()
    while not done.is_set():
        stamps.append(time.perf_counter())
    th.join()
    inside = [s for s in stamps if window["start"] <= s <= window["end"]]
    duration = window["end"] - window["start"]
    return duration, (max(inside) - min(inside)) if inside else 0.0


@pytest.mark.parametrize("what", ["evaluate", "build", "solve", "extrema", "retime", "optimise",
                                  "fit_splines"])
def test_long_calls_release_the_gil(what):
    # Each check is ONE call lasting well over the interpreter's switch interval (5 ms): between
    # several short calls the main thread would run even if each call held the GIL.
    t, keys = random_walk(400, 0.5, 4)
    s = rcubic.RotationSpline(t, keys)
    tt = np.linspace(t[0], t[-1], 1_000_000)
    big = random_walk(8000, 0.5, 5) if what in ("build", "extrema") else None
    calls = {
        "evaluate": lambda: s(tt, 1),
        "build": lambda: rcubic.RotationSpline(*big),
        "solve": lambda: rcubic.solve(*EX10, np.linspace(0, 10, 200_000), method="approx"),
        "extrema": lambda: big_spline.max_acceleration(),
        "retime": lambda: s.retimed(max_rate=0.5),
        "optimise": lambda: s.optimise_times(max_iterations=3),
        "fit_splines": lambda: rcubic.fit_splines(batch, threads=2),
    }
    if what == "fit_splines":  # the arguments are read with the GIL, the fits run without it
        batch = [(t, keys.as_matrix()) for t, keys in (random_walk(50, 0.5, k) for k in range(300))]
    if what == "extrema":
        big_spline = rcubic.RotationSpline(*big)
    duration, span = main_thread_progress_during(calls[what])
    assert duration > 0.02, "the call is too short to tell"
    assert span > 0.5 * duration, (duration, span)
