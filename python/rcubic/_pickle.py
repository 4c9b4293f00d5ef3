"""Pickling of rcubic's splines through their knot data (rcubic::CubicSpline::knot_data): the
state is the version of rcubic that wrote it and the knot data (times, rotations, V, V', V''
at every knot, the end conditions, the solve's options), and unpickling rebuilds the spline
from them without a solve (CubicSpline's constructor from knot data, which checks that they
are a spline), bit for bit the pickled one. A pickle holds one version's knot data: another
version refuses it, naming both."""

from . import _core

_FIELDS = ("times", "rotations", "V", "dV", "ddV", "start", "start_velocity", "end",
           "end_velocity", "tolerance", "max_iterations", "threads")


def spline_state(core, optimisation):
    """The state of a RotationSpline around the _core.Spline `core`."""
    return {"rcubic_version": _core.__version__,
            "knot_data": dict(zip(_FIELDS, _core.knot_data(core))),
            "optimisation": optimisation}


def spline_from_state(state, what):
    """The _core.Spline of a state written by spline_state (ValueError if it is from another
    rcubic version or malformed; the C++ checks of the knot data raise ValueError too)."""
    if not isinstance(state, dict) or "rcubic_version" not in state or "knot_data" not in state:
        raise ValueError(f"not the state of a pickled rcubic {what}")
    version = state["rcubic_version"]
    if version != _core.__version__:
        raise ValueError(
            f"this {what} was pickled by rcubic {version} and cannot be unpickled by rcubic "
            f"{_core.__version__} (a pickle holds the knot data of the version that wrote it): "
            f"unpickle it with rcubic {version}, or fit the spline again")
    knots = state["knot_data"]
    missing = [f for f in _FIELDS if f not in knots]
    if missing:
        raise ValueError(f"the pickled {what}'s knot data lack {', '.join(missing)}")
    return _core.spline_from_knot_data(*(knots[f] for f in _FIELDS))
