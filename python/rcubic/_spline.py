"""rcubic.RotationSpline: the Riemannian cubic spline behind scipy's RotationSpline call."""

import numbers
from collections import namedtuple
from typing import NamedTuple

import numpy as np
from scipy.spatial.transform import Rotation

from . import _core, _pickle
from ._arrays import as_float_array, as_matrices, as_times

_KINDS = ("natural", "clamped", "chord", "periodic")


def _end_kinds(bc):
    """(start, end) kinds from bc: 'natural', 'clamped', 'chord', 'periodic', 'natural-clamped',
    'clamped-natural' or a pair such as ('natural', 'clamped') (any two of natural, clamped,
    chord)."""
    if isinstance(bc, str):
        kinds = tuple(bc.split("-")) if "-" in bc else (bc, bc)
    else:
        try:
            kinds = tuple(bc)
        except TypeError:
            raise ValueError(f"bc must be a string or a pair of strings, got {bc!r}") from None
    if len(kinds) != 2 or any(not isinstance(k, str) or k not in _KINDS for k in kinds):
        raise ValueError(
            "bc must be 'natural', 'clamped', 'chord', 'periodic', 'natural-clamped', "
            f"'clamped-natural' or a pair of 'natural' / 'clamped' / 'chord', got {bc!r}")
    return kinds


def _chord_rate(matrices, times, end):
    """The body angular velocity of the geodesic over the first (end 0) or last interval:
    log(R_i^T R_{i+1}) / h_i (scipy's RotationSpline clamps its ends to these)."""
    i = 0 if end == 0 else len(times) - 2
    rv = Rotation.from_matrix(matrices[i].T @ matrices[i + 1]).as_rotvec()
    return np.ascontiguousarray(rv / (times[i + 1] - times[i]))


def _end_velocity(kind, w, name, which):
    if kind == "periodic":  # the C++ core rejects a velocity at a periodic end
        return None if w is None else as_float_array(w, name, (3,))
    if kind == "chord":
        if w is not None:
            raise ValueError(f"{name} is only valid with a clamped {which} (bc gives a chord one)")
        return None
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


# The fields are rcubic::TimeOptimisation's (besides the spline), named by the binding.
TimeOptimisation = namedtuple("TimeOptimisation", _core.time_optimisation_fields,
                              module=__name__)
TimeOptimisation.__doc__ = """What RotationSpline.optimise_times did: J before and after
(energy_before, energy_after), dJ/dt_i (i = 1..n-1) at the result (gradient, a numpy array),
max |dJ/dt_i| / max |H_k| (relative_energy_gradient, scale-free), quasi-Newton iterations,
spline solves, and whether that relative gradient reached gradient_tolerance (converged; if
not, the spline is the last accepted iterate)."""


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


def _flag(value, name):
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name} must be True or False, got {type(value).__name__}")
    return bool(value)


def _count(value, name):
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer, got {type(value).__name__}")
    return int(value)


def _optimise_times(optimise, gradient_tolerance, max_iterations, *leading):
    """optimise(*leading, gradient_tolerance, max_iterations), a core spline's optimise_times,
    with those two checked: (the core spline, its TimeOptimisation)."""
    tol = _limit(gradient_tolerance, "gradient_tolerance")
    if tol is None:
        raise TypeError("gradient_tolerance must be a real number, got None")
    core, values = optimise(*leading, tol, _count(max_iterations, "max_iterations"))
    return core, TimeOptimisation(*values)


def core_arguments(times, rotations, bc="natural", w0=None, w1=None, *, w_frame="body",
                   residual_tolerance=1e-10, max_iterations=50, threads=1, globalise=True):
    """RotationSpline's arguments checked and converted into those of rcubic._core.Spline (and
    of each problem of rcubic.fit_splines)."""
    if w_frame not in ("body", "world"):
        raise ValueError(f"w_frame must be 'body' or 'world', got {w_frame!r}")
    times = as_float_array(times, "times", (None,))
    matrices = as_matrices(rotations, "rotations", len(times))
    start, end = _end_kinds(bc)
    v0 = _end_velocity(start, w0, "w0", "start")
    v1 = _end_velocity(end, w1, "w1", "end")
    if "chord" in (start, end):
        if len(times) < 2:
            raise ValueError(f"need at least 2 keyframes, got {len(times)}")
        if w_frame != "body":
            raise ValueError("chord ends are body angular velocities (w_frame must be 'body')")
        v0 = _chord_rate(matrices, times, 0) if start == "chord" else v0
        v1 = _chord_rate(matrices, times, 1) if end == "chord" else v1
    return (times, matrices, v0, v1, start == "periodic", end == "periodic", w_frame == "world",
            float(residual_tolerance), int(max_iterations), int(threads), bool(globalise))


class RotationSpline:
    """The C^2 Riemannian cubic spline through the keyframes (critical for J = int |V'|^2 dt).

    Called as scipy.spatial.transform.RotationSpline(times, rotations); rotations is a scipy
    Rotation or an (n, 3, 3) array of rotation matrices. bc: 'natural' (V' = 0 at both ends),
    'clamped' (V = w0 at t_0, V = w1 at t_n: body angular velocities in rad per time unit, or
    world ones, omega = x V, with w_frame='world'), 'chord' (scipy's ends: V clamped to the
    chord rate log(R_0^T R_1) / h_0 at t_0 and log(R_{n-1}^T R_n) / h_{n-1} at t_n), a mix
    ('natural', 'clamped') / 'natural-clamped' and the reverse, or 'periodic' (a closed loop:
    the first and last rotations must be the same to 1e-6 rad, else ValueError; x, V and V'
    are continuous across the wrap). threads (>= 1, else ValueError): the solve's integration
    passes split the segments over that many threads (SplineOptions::threads: ranges of at
    least 64 segments; the same spline to the tolerance, deterministic for a given number).
    max_iterations: the Newton steps after which a solve stops unless it is still converging
    (SplineOptions::max_iterations). globalise=False leaves out the continuation and the energy
    descent where the direct solve stalls (SplineOptions::globalise): its error is raised.

    extrapolate (default True, as scipy's): outside [t_0, t_n] the end segment's cubic is
    continued (Extrapolation::continue_cubic); False: ValueError there. The curve meets every
    keyframe, and x, V, V' are continuous across the knots, to rounding (the knot correction
    of CubicSpline::evaluate). Attributes as scipy's: times, rotations (the keyframes, a
    Rotation).
    """

    def __init__(self, times, rotations, bc="natural", w0=None, w1=None, *, w_frame="body",
                 residual_tolerance=1e-10, max_iterations=50, threads=1, globalise=True,
                 extrapolate=True):
        self._spline = _core.Spline(*core_arguments(times, rotations, bc, w0, w1, w_frame=w_frame,
                                                    residual_tolerance=residual_tolerance,
                                                    max_iterations=max_iterations,
                                                    threads=threads, globalise=globalise))
        self.extrapolate = _flag(extrapolate, "extrapolate")
        self.optimisation = None
        self.retiming = None

    def __getstate__(self):
        """The pickled state (protocol 2 and up, copy.deepcopy): the rcubic version and the
        knot data; unpickling rebuilds the spline from them without a solve, bit for bit this
        one (rcubic._pickle)."""
        state = _pickle.spline_state(self._spline, self.optimisation)
        state["extrapolate"] = self.extrapolate
        state["retiming"] = self.retiming
        return state

    def __setstate__(self, state):
        self._spline = _pickle.spline_from_state(state, "RotationSpline")
        self.optimisation = state.get("optimisation")
        self.extrapolate = _flag(state.get("extrapolate", True), "extrapolate")
        self.retiming = state.get("retiming")

    @classmethod
    def _wrap(cls, core, extrapolate, optimisation=None, retiming=None):
        self = cls.__new__(cls)
        self._spline = core
        self.extrapolate = extrapolate
        self.optimisation = optimisation
        self.retiming = retiming
        return self

    def _extrapolates(self, extrapolate):
        return self.extrapolate if extrapolate is None else _flag(extrapolate, "extrapolate")

    def __call__(self, times, order=0, frame="body", extrapolate=None):
        """As scipy's: order 0 gives a Rotation (a single one for a scalar time); orders 1 and 2
        the angular velocity and acceleration, shape (n, 3) or (3,). frame 'body' (default, as
        scipy's): V and V'; 'world': x V and x V'. Outside [t_0, t_n] the end cubics continued
        if extrapolate (None: the spline's own setting), else ValueError (a time within
        4 eps max(|t_0|, |t_n|) outside is taken as that end). The quaternions of a batch are
        sign-continuous in the order given (no flip between neighbours; the first has w >= 0)."""
        if frame not in ("body", "world"):
            raise ValueError(f"frame must be 'body' or 'world', got {frame!r}")
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"order must be 0, 1 or 2, got {order!r}")
        t, scalar = as_times(times)
        e = self._extrapolates(extrapolate)
        if order == 0:
            r = Rotation.from_quat(self._spline.quaternions(t, e))
            return r[0] if scalar else r
        out = self._spline.rates(t, order, frame == "world", e)
        return out[0] if scalar else out

    def matrices(self, times, extrapolate=None):
        """The attitude as rotation matrices, (n, 3, 3) or (3, 3) for a scalar time
        (extrapolate as for a call)."""
        t, scalar = as_times(times)
        out = self._spline.matrices(t, self._extrapolates(extrapolate))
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

    @property
    def rotations(self):
        """The keyframes as a Rotation (with periodic ends the last is exactly the first)."""
        return Rotation.from_matrix(self._spline.keyframes)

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
        return RotationSpline._wrap(core, self.extrapolate, retiming=report)

    def optimise_times(self, gradient_tolerance=1e-9, max_iterations=100):
        """A new RotationSpline with t_0, t_n, the rotations and the end conditions kept and the
        interior knot times moved to minimise J (quasi-Newton in the logarithms of the
        intervals, with the exact gradient dJ/dt_i). Its `optimisation` attribute is a
        TimeOptimisation (J before and after, the gradient, iterations, converged, ...).
        gradient_tolerance > 0 and max_iterations >= 1, else ValueError."""
        core, report = _optimise_times(self._spline.optimise_times, gradient_tolerance,
                                       max_iterations)
        return RotationSpline._wrap(core, self.extrapolate, report)

    def energy_gradient(self):
        """dJ/dt_i for the interior knots i = 1..n-1, shape (n-1,): the jump of
        2 <V, C_k> - |V'|^2 at knot i (exact for the fitted spline)."""
        return np.array(self._spline.energy_gradient())
