"""Pickling of rcubic's splines through their knot data (rcubic::CubicSpline::knot_data): the
state is the version of rcubic that wrote it and the knot data (times, rotations, V, V', V''
at every knot, the end conditions, the solve's options), and unpickling rebuilds the spline
from them without a solve (CubicSpline's constructor from knot data, which checks that they
are a spline), bit for bit the pickled one. A pickle holds one version's knot data: another
version refuses it, naming both.

rcubic.PoseSpline pickles the same way: its attitude's knot data, and its position part as the
points, the moments M_i = p''(t_i) and the end conditions (EuclideanCubicSpline's constructor
from moments checks that they solve the spline's tridiagonal system), rebuilt without a solve."""

from . import _core

_FIELDS = ("times", "rotations", "V", "dV", "ddV", "start", "start_velocity", "end",
           "end_velocity", "residual_tolerance", "max_iterations", "threads")


def spline_state(core, optimisation):
    """The state of a RotationSpline around the _core.Spline `core`."""
    return {"rcubic_version": _core.__version__,
            "knot_data": dict(zip(_FIELDS, _core.knot_data(core))),
            "optimisation": optimisation}


_POSITION_FIELDS = ("points", "moments", "start", "start_velocity", "end", "end_velocity")


def spline_from_state(state, what):
    """The _core.Spline of a state written by spline_state (ValueError if it is from another
    rcubic version or malformed; the C++ checks of the knot data raise ValueError too)."""
    _check_version(state, what, ("knot_data",))
    return _spline_from_knot_data(state["knot_data"], what)


def pose_state(core, optimisation):
    """The state of a PoseSpline around the _core.PoseSpline `core`: its attitude's knot data
    and its position part's data."""
    return {"rcubic_version": _core.__version__,
            "knot_data": dict(zip(_FIELDS, _core.knot_data(core.attitude()))),
            "position": dict(zip(_POSITION_FIELDS, _core.pose_position_data(core))),
            "optimisation": optimisation}


def pose_from_state(state, what):
    """The _core.PoseSpline of a state written by pose_state (ValueError as spline_from_state;
    the C++ checks of the moments and of the parts raise ValueError too)."""
    _check_version(state, what, ("knot_data", "position"))
    attitude = _spline_from_knot_data(state["knot_data"], what)
    position = _fields(state["position"], _POSITION_FIELDS, f"the pickled {what}'s position data")
    return _core.pose_from_parts(attitude, *position)


def _check_version(state, what, parts):
    if not isinstance(state, dict) or "rcubic_version" not in state or any(
            p not in state for p in parts):
        raise ValueError(f"not the state of a pickled rcubic {what}")
    version = state["rcubic_version"]
    if version != _core.__version__:
        raise ValueError(
            f"this {what} was pickled by rcubic {version} and cannot be unpickled by rcubic "
            f"{_core.__version__} (a pickle holds the knot data of the version that wrote it): "
            f"unpickle it with rcubic {version}, or fit the spline again")


def _fields(data, names, what):
    if not isinstance(data, dict):
        raise ValueError(f"{what} are not a dict")
    missing = [f for f in names if f not in data]
    if missing:
        raise ValueError(f"{what} lack {', '.join(missing)}")
    return [data[f] for f in names]


def _spline_from_knot_data(knots, what):
    return _core.spline_from_knot_data(*_fields(knots, _FIELDS, f"the pickled {what}'s knot data"))
