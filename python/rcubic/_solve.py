"""rcubic.solve and rcubic.NearlyGeodesic: Riemannian cubics from initial data."""

from collections import namedtuple

from . import _core
from ._arrays import as_float_array, as_rotation, as_times

Solution = namedtuple("Solution", "t x V dV ddV")
Solution.__doc__ = ("x (n, 3, 3), V, dV, ddV (n, 3) at the times t (n,); without the leading "
                    "axis for a scalar time.")

ErrorEstimate = namedtuple("ErrorEstimate", "velocity attitude")


def _initial_data(V, dV, ddV, x0):
    return (as_float_array(V, "V", (3,)), as_float_array(dV, "dV", (3,)),
            as_float_array(ddV, "ddV", (3,)), as_rotation(x0, "x0"))


def solve(V, dV, ddV, times, x0=None, t0=0.0, method="cvode", rtol=1e-10, atol=1e-14):
    """The Riemannian cubic with V(t0) = V, V'(t0) = dV, V''(t0) = ddV and x(t0) = x0
    (default I; a (3, 3) matrix or a scipy Rotation), at the given times.

    method: 'cvode' (SUNDIALS CVODE, Adams), 'geometric' (adaptive RKMK4, x stays on SO(3)),
    both with rtol and atol and times >= t0 strictly increasing; or 'approx' (the closed forms:
    x^ of Theorem 4 and V^2 of Theorem 3 with its derivatives; any times, tolerances unused).
    Returns a Solution (t, x, V, dV, ddV) of numpy arrays.
    """
    if not isinstance(method, str):
        raise ValueError(f"method must be 'cvode', 'geometric' or 'approx', got {method!r}")
    V, dV, ddV, x0 = _initial_data(V, dV, ddV, x0)
    t, scalar = as_times(times)
    x, v, dv, ddv = _core.solve(method, float(t0), V, dV, ddV, x0, t, float(rtol), float(atol))
    if scalar:
        return Solution(t[0], x[0], v[0], dv[0], ddv[0])
    return Solution(t, x, v, dv, ddv)


class NearlyGeodesic:
    """The closed-form approximants of the cubic with initial data (t0, V, dV, ddV) and
    x(t0) = x0, about the constant Lie quadratic D (default V): V1 (Theorem 2), V2 (Theorem 3),
    x (Theorem 4) and error_estimate, each vectorised over an array of times."""

    def __init__(self, V, dV, ddV, x0=None, t0=0.0, D=None):
        V, dV, ddV, x0 = _initial_data(V, dV, ddV, x0)
        D = None if D is None else as_float_array(D, "D", (3,))
        self._ng = _core.NearlyGeodesic(float(t0), V, dV, ddV, x0, D)

    @staticmethod
    def _order(order):
        if isinstance(order, bool) or order not in (0, 1, 2, 3):
            raise ValueError(f"order must be 0, 1, 2 or 3, got {order!r}")
        return int(order)

    def V1(self, times, order=0):
        """V^1 or its derivative of the given order (0..3): (n, 3) or (3,)."""
        t, scalar = as_times(times)
        out = self._ng.V1(t, self._order(order))
        return out[0] if scalar else out

    def V2(self, times, order=0):
        """V^2 or its derivative of the given order (0..3): (n, 3) or (3,)."""
        t, scalar = as_times(times)
        out = self._ng.V2(t, self._order(order))
        return out[0] if scalar else out

    def x(self, times):
        """x^ as rotation matrices: (n, 3, 3) or (3, 3)."""
        t, scalar = as_times(times)
        out = self._ng.x(t)
        return out[0] if scalar else out

    def error_estimate(self, times):
        """ErrorEstimate(velocity, attitude): |V^2 - V^1| and the linearised ||x - x^||_F
        estimate, (n,) each, or floats for a scalar time."""
        t, scalar = as_times(times)
        v, a = self._ng.error_estimate(t)
        return ErrorEstimate(float(v[0]), float(a[0])) if scalar else ErrorEstimate(v, a)

    @property
    def t0(self):
        return self._ng.t0

    @property
    def d(self):
        """d = |D|."""
        return self._ng.d
