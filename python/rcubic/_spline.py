"""rcubic.RotationSpline: the Riemannian cubic spline behind scipy's RotationSpline call."""

import numbers
from typing import NamedTuple

import numpy as np
from scipy.spatial.transform import Rotation

from . import _core
from ._arrays import as_float_array, as_matrices, as_times

_KINDS = ("natural", "clamped", "periodic")


def _end_kinds(bc):
    """(start, end) kinds from bc: 'natural', 'clamped', 'periodic', 'natural-clamped',
    'clamped-natural' or a pair such as ('natural', 'clamped')."""
    if isinstance(bc, str):
        kinds = tuple(bc.split("-")) if "-" in bc else (bc, bc)
    else:
        try:
            kinds = tuple(bc)
        except TypeError:
            raise ValueError(f"bc must be a string or a pair of strings, got {bc!r}") from None
    if len(kinds) != 2 or any(not isinstance(k, str) or k not in _KINDS for k in kinds):
        raise ValueError(
            "bc must be 'natural', 'clamped', 'periodic', 'natural-clamped', 'clamped-natural' or "
            f"a pair of 'natural' / 'clamped', got {bc!r}")
    if "periodic" in kinds and kinds != ("periodic", "periodic"):
        raise ValueError(f"periodic ends must be periodic at both ends, got bc={bc!r}")
    return kinds


def _end_velocity(kind, w, name, which):
    if kind != "clamped":
        if w is not None:
            raise ValueError(f"{name} is only valid with a clamped {which} (bc gives a {kind} one)")
        return None
    if w is None:
        raise ValueError(f"a clamped {which} needs {name} (the angular velocity there)")
    return as_float_array(w, name, (3,))


class Extremum(NamedTuple):
    """A maximum of |V| or |V'|: its value, the time t where it occurs (the first if attained
    twice) and the segment i of [t_i, t_{i+1}] that contains t."""
    value: float
    t: float
    segment: int


class TimeOptimisation(NamedTuple):
    """What RotationSpline.optimise_times did: J before and after, dJ/dt_i (i = 1..n-1) at the
    result, max |dJ/dt_i| / max |H_k| (scale-free), quasi-Newton iterations, spline solves, and
    whether that relative gradient reached gradient_tolerance (if not, the spline is the last
    accepted iterate)."""
    energy_before: float
    energy_after: float
    gradient: np.ndarray
    relative_gradient: float
    iterations: int
    solves: int
    converged: bool


class Retiming(NamedTuple):
    """What RotationSpline.retimed did: the factors new interval / old interval, the duration
    t_n - t_0 of the uniform retiming with the same limits, the iterations (spline solves) and
    whether the iteration converged (every segment within 1e-4 of a limit; a uniform retiming
    is exact: 0 iterations, converged). Not converged, the spline still respects the limits
    and is never longer than the uniform one, but has slack left."""
    factors: np.ndarray
    uniform_duration: float
    iterations: int
    converged: bool


def _limit(value, name):
    """None, or a limit as a float (TypeError for non-numbers; the C++ core rejects NaN, inf
    and values <= 0 with ValueError)."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a real number or None, got {type(value).__name__}")
    return float(value)


def _count(value, name):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    return int(value)


class RotationSpline:
    """The C^2 Riemannian cubic spline through the keyframes (critical for J = int |V'|^2 dt).

    Called as scipy.spatial.transform.RotationSpline(times, rotations); rotations is a scipy
    Rotation or an (n, 3, 3) array of rotation matrices. bc: 'natural' (V' = 0 at both ends),
    'clamped' (V = w0 at t_0, V = w1 at t_n: body angular velocities in rad per time unit, or
    world ones, omega = x V, with w_frame='world'), a mix
    ('natural', 'clamped') / 'natural-clamped' and the reverse, or 'periodic' (a closed loop:
    the first and last rotations must be the same to 1e-6 rad, else ValueError; x, V and V'
    are continuous across the wrap). threads (>= 1, else ValueError): the solve's integration
    passes split the segments over that many threads (SplineOptions::threads: ranges of at
    least 64 segments; the same spline to the tolerance, deterministic for a given number).
    """

    def __init__(self, times, rotations, bc="natural", w0=None, w1=None, *, w_frame="body",
                 tolerance=1e-10, max_iterations=50, threads=1):
        if w_frame not in ("body", "world"):
            raise ValueError(f"w_frame must be 'body' or 'world', got {w_frame!r}")
        times = as_float_array(times, "times", (None,))
        matrices = as_matrices(rotations, "rotations", len(times))
        start, end = _end_kinds(bc)
        v0 = _end_velocity(start, w0, "w0", "start")
        v1 = _end_velocity(end, w1, "w1", "end")
        self._spline = _core.Spline(times, matrices, v0, v1, start == "periodic",
                                    w_frame == "world", float(tolerance), int(max_iterations),
                                    int(threads))
        self.optimisation = None
        self.retiming = None

    @classmethod
    def _wrap(cls, core, optimisation=None, retiming=None):
        self = cls.__new__(cls)
        self._spline = core
        self.optimisation = optimisation
        self.retiming = retiming
        return self

    def __call__(self, times, order=0, frame="body"):
        """As scipy's: order 0 gives a Rotation (a single one for a scalar time); orders 1 and 2
        the angular velocity and acceleration, shape (n, 3) or (3,). frame 'body' (default, as
        scipy's): V and V'; 'world': x V and x V'. A time within 4 eps max(|t_0|, |t_n|) outside
        [t_0, t_n] is taken as that end; farther outside, ValueError."""
        if frame not in ("body", "world"):
            raise ValueError(f"frame must be 'body' or 'world', got {frame!r}")
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"order must be 0, 1 or 2, got {order!r}")
        t, scalar = as_times(times)
        if order == 0:
            r = Rotation.from_quat(self._spline.quaternions(t))
            return r[0] if scalar else r
        out = self._spline.rates(t, order, frame == "world")
        return out[0] if scalar else out

    def matrices(self, times):
        """The attitude as rotation matrices, (n, 3, 3) or (3, 3) for a scalar time."""
        t, scalar = as_times(times)
        out = self._spline.matrices(t)
        return out[0] if scalar else out

    @property
    def energy(self):
        """J = int_{t_0}^{t_n} |V'|^2 dt."""
        return self._spline.energy

    @property
    def iterations(self):
        """Newton iterations the fit took."""
        return self._spline.iterations

    @property
    def residual(self):
        """The final max-norm of the scaled Newton residual (radians)."""
        return self._spline.residual

    @property
    def times(self):
        """The knot times t_0..t_n."""
        return self._spline.times

    def max_rate(self):
        """The exact max |V| over [t_0, t_n] (a certified root search on V.V', not sampling) as
        Extremum(value, t, segment); |V| = |omega|, so it holds in either frame."""
        return Extremum(*self._spline.max_rate())

    def max_acceleration(self):
        """The exact max |V'| over [t_0, t_n] as Extremum(value, t, segment)."""
        return Extremum(*self._spline.max_acceleration())

    def retimed(self, max_rate=None, max_acceleration=None, method="segments"):
        """A new RotationSpline through the same rotations, t_0 kept, with |V| <= max_rate and
        |V'| <= max_acceleration everywhere (either limit may be omitted, not both).
        method 'uniform': every interval stretched by the one factor k that attains a limit
        (exact: time scaling maps a cubic to a cubic); 'segments' (default): one factor per
        interval, never longer in total than 'uniform', iterated until every segment is at a
        limit. The end conditions are kept (a clamped velocity is divided by its interval's
        factor). Its `retiming` attribute is a Retiming (factors, iterations, converged, ...).
        Bad limits or method: ValueError; non-numbers: TypeError."""
        if method not in ("segments", "uniform"):
            raise ValueError(f"method must be 'segments' or 'uniform', got {method!r}")
        rate = _limit(max_rate, "max_rate")
        accel = _limit(max_acceleration, "max_acceleration")
        if rate is None and accel is None:
            raise ValueError("retimed needs max_rate, max_acceleration or both")
        core, r = self._spline.retimed(rate, accel, method == "uniform")
        report = Retiming(np.array(r.factors), r.uniform_duration, r.iterations, r.converged)
        return RotationSpline._wrap(core, retiming=report)

    def optimise_times(self, gradient_tolerance=1e-9, max_iterations=100):
        """A new RotationSpline with t_0, t_n, the rotations and the end conditions kept and the
        interior knot times moved to minimise J (quasi-Newton in the logarithms of the
        intervals, with the exact gradient dJ/dt_i). Its `optimisation` attribute is a
        TimeOptimisation (J before and after, the gradient, iterations, converged, ...).
        gradient_tolerance > 0 and max_iterations >= 1, else ValueError."""
        tol = _limit(gradient_tolerance, "gradient_tolerance")
        if tol is None:
            raise TypeError("gradient_tolerance must be a real number, got None")
        core, r = self._spline.optimise_times(tol, _count(max_iterations, "max_iterations"))
        report = TimeOptimisation(r.energy_before, r.energy_after, np.array(r.gradient),
                                  r.relative_gradient, r.iterations, r.solves, r.converged)
        return RotationSpline._wrap(core, report)

    def energy_gradient(self):
        """dJ/dt_i for the interior knots i = 1..n-1, shape (n-1,): the jump of
        2 <V, C_k> - |V'|^2 at knot i (exact for the fitted spline)."""
        return np.array(self._spline.energy_gradient())
