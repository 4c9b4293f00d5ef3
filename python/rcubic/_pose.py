"""rcubic.PoseSpline: attitude and position through one set of keyframes, one time law."""

import numpy as np
from scipy.spatial.transform import Rotation

from . import _core, _pickle
from ._arrays import as_float_array, as_matrices, as_times
from ._spline import Extremum, Retiming, RotationSpline, _end_kinds, _limit, _optimise_times


def _end_velocities(kind, w, v, w_name, v_name, which):
    """(w, v) as arrays or None: a clamped end takes either or both (the other part is natural
    there), a natural end neither (the C++ core rejects them at a periodic end)."""
    if kind not in ("clamped", "periodic"):
        for value, name in ((w, w_name), (v, v_name)):
            if value is not None:
                raise ValueError(f"{name} is only valid with a clamped {which} (bc gives a {kind} one)")
        return None, None
    if kind == "clamped" and w is None and v is None:
        raise ValueError(f"a clamped {which} needs {w_name} (angular velocity), {v_name} (linear "
                         "velocity) or both")
    return (None if w is None else as_float_array(w, w_name, (3,)),
            None if v is None else as_float_array(v, v_name, (3,)))


class PoseSpline:
    """Attitude and position through keyframes (t_i, R_i, p_i): the attitude is the Riemannian
    cubic spline (rcubic.RotationSpline, critical for int |V'|^2 dt), the position the Euclidean
    cubic spline with the same knots (as scipy.interpolate.CubicSpline), so the pose is critical
    for J = int |V'|^2 + |p''|^2 / rho^2 dt for any length scale rho.

    rotations: a scipy Rotation or (n, 3, 3) matrices; positions: (n, 3). bc as RotationSpline's
    ('natural', 'clamped', 'periodic', or a pair / 'natural-clamped'). A clamped end takes the
    angular velocity w0 / w1 (body frame, or world with w_frame='world'), the linear velocity
    v0 / v1 (world frame), or both; a part not given a velocity is natural there. 'periodic'
    closes both parts: the first and last rotations and positions must be the same."""

    def __init__(self, times, rotations, positions, bc="natural", w0=None, w1=None, v0=None,
                 v1=None, *, w_frame="body", residual_tolerance=1e-10, max_iterations=50,
                 threads=1):
        if w_frame not in ("body", "world"):
            raise ValueError(f"w_frame must be 'body' or 'world', got {w_frame!r}")
        times = as_float_array(times, "times", (None,))
        matrices = as_matrices(rotations, "rotations", len(times))
        positions = as_float_array(positions, "positions", (len(times), 3))
        start, end = _end_kinds(bc)
        w0, v0 = _end_velocities(start, w0, v0, "w0", "v0", "start")
        w1, v1 = _end_velocities(end, w1, v1, "w1", "v1", "end")
        self._spline = _core.PoseSpline(times, matrices, positions, w0, w1, v0, v1,
                                        start == "periodic", end == "periodic",
                                        w_frame == "world",
                                        float(residual_tolerance), int(max_iterations),
                                        int(threads))
        self.optimisation = None
        self.retiming = None

    def __getstate__(self):
        """The pickled state (protocol 2 and up, copy.deepcopy): the rcubic version, the
        attitude's knot data and the position's points, moments and end conditions; unpickling
        rebuilds the spline from them without a solve, bit for bit this one (rcubic._pickle)."""
        state = _pickle.pose_state(self._spline, self.optimisation)
        state["retiming"] = self.retiming
        return state

    def __setstate__(self, state):
        self._spline = _pickle.pose_from_state(state, "PoseSpline")
        self.optimisation = state.get("optimisation")
        self.retiming = state.get("retiming")

    @classmethod
    def _wrap(cls, core, optimisation=None, retiming=None):
        self = cls.__new__(cls)
        self._spline = core
        self.optimisation = optimisation
        self.retiming = retiming
        return self

    def __call__(self, times, order=0, frame="body"):
        """order 0: (Rotation, positions (n, 3)); order 1: (angular velocity, velocity); order 2:
        (angular acceleration, acceleration), each (n, 3), or single values for a scalar time.
        frame "body" (default, as RotationSpline): V, x^T p' (V', x^T p''); "world": x V, p'
        (x V', p'')."""
        if frame not in ("body", "world"):
            raise ValueError(f"frame must be 'body' or 'world', got {frame!r}")
        if order not in (0, 1, 2) or isinstance(order, bool):
            raise ValueError(f"order must be 0, 1 or 2, got {order!r}")
        t, scalar = as_times(times)
        a, b = self._spline.evaluate(t, order, frame == "world")
        if order == 0:
            r = Rotation.from_quat(a)
            return (r[0], b[0]) if scalar else (r, b)
        return (a[0], b[0]) if scalar else (a, b)

    @property
    def attitude(self):
        """The attitude part as a RotationSpline (the same spline RotationSpline would fit)."""
        return RotationSpline._wrap(self._spline.attitude(), extrapolate=True)  # its default

    @property
    def times(self):
        """The knot times t_0..t_n."""
        return self._spline.times

    def energy(self, length_scale=1.0):
        """J = int |V'|^2 dt + int |p''|^2 dt / length_scale^2."""
        return self._spline.energy(float(length_scale))

    @property
    def attitude_energy(self):
        return self._spline.attitude_energy

    @property
    def position_energy(self):
        return self._spline.position_energy

    def energy_gradient(self, length_scale=1.0):
        """dJ/dt_i (i = 1..n-1, shape (n-1,)) of J = J_att + J_pos / length_scale^2: the jumps of
        2 <V, C> - |V'|^2 and of 2 p'.p''' - |p''|^2 at the interior knots (exact)."""
        return np.array(self._spline.energy_gradient(float(length_scale)))

    def max_rate(self):
        """The exact max |V| as Extremum(value, t, segment)."""
        return Extremum(*self._spline.max_rate())

    def max_acceleration(self):
        """The exact max |V'|."""
        return Extremum(*self._spline.max_acceleration())

    def max_speed(self):
        """The exact max |p'| (a certified root search on p'.p'')."""
        return Extremum(*self._spline.max_speed())

    def max_linear_acceleration(self):
        """The exact max |p''| (at a knot: |p''|^2 is convex on every segment)."""
        return Extremum(*self._spline.max_linear_acceleration())

    def retimed(self, max_rate=None, max_acceleration=None, max_speed=None,
                max_linear_acceleration=None, method="segments"):
        """A new PoseSpline through the same keyframes, t_0 kept, with one time law for both
        parts and every given limit respected everywhere (any subset, not none). method as
        RotationSpline.retimed ('uniform' or 'segments'). Its `retiming` attribute is a
        rcubic.Retiming (factors, uniform_duration, iterations, converged)."""
        if method not in ("segments", "uniform"):
            raise ValueError(f"method must be 'segments' or 'uniform', got {method!r}")
        limits = [_limit(max_rate, "max_rate"), _limit(max_acceleration, "max_acceleration"),
                  _limit(max_speed, "max_speed"),
                  _limit(max_linear_acceleration, "max_linear_acceleration")]
        if all(v is None for v in limits):
            raise ValueError("retimed needs at least one of max_rate, max_acceleration, max_speed "
                             "and max_linear_acceleration")
        core, r = self._spline.retimed(*limits, method == "uniform")
        report = Retiming(np.array(r.factors), r.uniform_duration, r.iterations, r.converged)
        return PoseSpline._wrap(core, retiming=report)

    def optimise_times(self, length_scale=1.0, gradient_tolerance=1e-9, max_iterations=100):
        """A new PoseSpline with t_0, t_n, the keyframes and both parts' end conditions kept and
        the interior knot times moved to minimise J = J_att + J_pos / length_scale^2 (the
        optimiser of RotationSpline.optimise_times, with this J's exact gradient). Its
        `optimisation` attribute is a rcubic.TimeOptimisation of this J. length_scale finite and
        > 0, gradient_tolerance > 0 and max_iterations >= 1, else ValueError."""
        rho = _limit(length_scale, "length_scale")
        if rho is None:
            raise TypeError("length_scale must be a real number, got None")
        core, report = _optimise_times(self._spline.optimise_times, gradient_tolerance,
                                       max_iterations, rho)
        return PoseSpline._wrap(core, report)
