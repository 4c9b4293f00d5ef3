"""rcubic.fit_splines: many RotationSplines fitted in one call, on C++ threads with the GIL
released (rcubic::try_fit_splines / fit_splines, include/rcubic/spline/batch_fit.hpp)."""

from collections.abc import Mapping

from . import _core
from ._spline import RotationSpline, _count, _flag, core_arguments


def _arguments(problem, defaults):
    """core_arguments of one problem and its extrapolate flag: a (times, rotations) pair (any
    sequence of RotationSpline's positional arguments) or a dict of RotationSpline's
    arguments, over `defaults`."""
    if isinstance(problem, Mapping):
        merged = {**defaults, **problem}
        extrapolate = _flag(merged.pop("extrapolate", True), "extrapolate")
        return core_arguments(**merged), extrapolate
    if isinstance(problem, (tuple, list)):
        merged = dict(defaults)
        extrapolate = _flag(merged.pop("extrapolate", True), "extrapolate")
        return core_arguments(*problem, **merged), extrapolate
    raise TypeError("a problem must be a (times, rotations) tuple or a dict of RotationSpline's "
                    f"arguments, got {type(problem).__name__}")


def _with_index(error, index):
    """`error` as the same exception type with the message prefixed by the problem's index
    (its cause is the original), and its `index` attribute set."""
    message = f"fit_splines: problem {index}: {error}"
    try:
        named = type(error)(message)
    except Exception:  # an exception type that takes other arguments
        named = RuntimeError(message)
    named.index = index
    return named


def fit_splines(problems, threads=1, errors="raise", **defaults):
    """RotationSplines of many problems, in order, fitted in C++ on `threads` threads (>= 1)
    with the GIL released: each the same, bit for bit, as RotationSpline(**problem) alone.

    A problem is a (times, rotations) tuple or a dict of RotationSpline's arguments (times,
    rotations, bc, w0, w1, w_frame, residual_tolerance, max_iterations, threads, globalise,
    extrapolate: a problem's `threads` splits its own segments, SplineOptions::threads); `defaults` are RotationSpline keyword
    arguments for every problem (bc, w_frame, residual_tolerance, max_iterations), which a dict
    overrides. errors="raise" (default): a problem that fails raises its exception (the same
    type: ValueError, TypeError, rcubic.ConvergenceError, ...) with the message prefixed by
    "fit_splines: problem <i>: ", `index` i and the original as its __cause__; i is the
    lowest failed index, and no fit is started after a failure. errors="return": every
    problem is fitted and a failed one's exception is returned in its place.
    """
    if errors not in ("raise", "return"):
        raise ValueError(f"errors must be 'raise' or 'return', got {errors!r}")
    threads = _count(threads, "threads")
    stop = errors == "raise"
    results, arguments, extrapolate = [], [], []
    unreadable = None  # with errors="raise": the first problem whose arguments are rejected
    for i, problem in enumerate(problems):
        try:
            core, flag = _arguments(problem, defaults)
            arguments.append(core)
            extrapolate.append(flag)
            results.append(None)
        except Exception as e:
            if stop:
                unreadable = (i, e)
                break
            arguments.append(None)
            extrapolate.append(True)
            results.append(e)
    fitted = _core.fit_splines(arguments, threads, stop)
    for i, r in enumerate(fitted):
        if isinstance(r, BaseException):
            if stop:
                raise _with_index(r, i) from r
            results[i] = r
        elif r is not None:
            results[i] = RotationSpline._wrap(r, extrapolate[i])
    if unreadable is not None:  # every problem before it was fitted
        raise _with_index(unreadable[1], unreadable[0]) from unreadable[1]
    return results
