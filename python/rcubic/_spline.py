"""rcubic.RotationSpline: the Riemannian cubic spline behind scipy's RotationSpline call."""

from scipy.spatial.transform import Rotation

from . import _core
from ._arrays import as_float_array, as_matrices, as_times

_KINDS = ("natural", "clamped")


def _end_kinds(bc):
    """(start, end) kinds from bc: 'natural', 'clamped', 'natural-clamped', 'clamped-natural'
    or a pair such as ('natural', 'clamped')."""
    if isinstance(bc, str):
        if bc == "periodic":
            raise ValueError("periodic ends are not supported yet (rcubic has natural and clamped ends)")
        kinds = tuple(bc.split("-")) if "-" in bc else (bc, bc)
    else:
        try:
            kinds = tuple(bc)
        except TypeError:
            raise ValueError(f"bc must be a string or a pair of strings, got {bc!r}") from None
    if len(kinds) != 2 or any(not isinstance(k, str) or k not in _KINDS for k in kinds):
        if any(k == "periodic" for k in kinds if isinstance(k, str)):
            raise ValueError("periodic ends are not supported yet (rcubic has natural and clamped ends)")
        raise ValueError(
            "bc must be 'natural', 'clamped', 'natural-clamped', 'clamped-natural' or a pair of "
            f"'natural' / 'clamped', got {bc!r}")
    return kinds


def _end_velocity(kind, w, name, which):
    if kind == "natural":
        if w is not None:
            raise ValueError(f"{name} is only valid with a clamped {which} (bc gives a natural one)")
        return None
    if w is None:
        raise ValueError(f"a clamped {which} needs {name} (the body angular velocity there)")
    return as_float_array(w, name, (3,))


class RotationSpline:
    """The C^2 Riemannian cubic spline through the keyframes (critical for J = int |V'|^2 dt).

    Called as scipy.spatial.transform.RotationSpline(times, rotations); rotations is a scipy
    Rotation or an (n, 3, 3) array of rotation matrices. bc: 'natural' (V' = 0 at both ends),
    'clamped' (V = w0 at t_0, V = w1 at t_n: body angular velocities), or a mix
    ('natural', 'clamped') / 'natural-clamped' and the reverse. Periodic ends are not supported
    yet (ValueError).
    """

    def __init__(self, times, rotations, bc="natural", w0=None, w1=None, *, tolerance=1e-10,
                 max_iterations=50):
        times = as_float_array(times, "times", (None,))
        matrices = as_matrices(rotations, "rotations", len(times))
        start, end = _end_kinds(bc)
        v0 = _end_velocity(start, w0, "w0", "start")
        v1 = _end_velocity(end, w1, "w1", "end")
        self._spline = _core.Spline(times, matrices, v0, v1, float(tolerance), int(max_iterations))

    def __call__(self, times, order=0, frame="body"):
        """As scipy's: order 0 gives a Rotation (a single one for a scalar time); orders 1 and 2
        the angular velocity and acceleration, shape (n, 3) or (3,). frame 'body' (default, as
        scipy's): V and V'; 'world': x V and x V'. Times outside [t_0, t_n] raise ValueError."""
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
