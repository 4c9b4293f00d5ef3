"""rcubic: Riemannian cubics in SO(3).

RotationSpline   the C^2 Riemannian cubic spline, called as scipy's RotationSpline; planning:
                 max_rate, max_acceleration, retimed, optimise_times, energy_gradient; pickles
                 (and deep-copies) through its knot data, without a solve
fit_splines      many RotationSplines fitted in one call on C++ threads, the GIL released
PoseSpline       attitude and position through one set of keyframes (the attitude a
                 RotationSpline, the position the Euclidean cubic spline), retimed to angular
                 and linear limits with one time law
solve            a cubic from initial data by CVODE, the geometric integrator or the closed forms
NearlyGeodesic   the closed-form approximants V^1, V^2, x^ and their error estimate

Errors: ValueError for bad input (the C++ message), ConvergenceError (a RuntimeError) when a
spline's Newton iteration does not converge, RuntimeError when an integrator fails.
"""

from ._core import ConvergenceError, __version__, has_cvode
from ._fit import fit_splines
from ._pose import PoseSpline
from ._solve import ErrorEstimate, NearlyGeodesic, Solution, solve
from ._spline import Extremum, Retiming, RotationSpline, TimeOptimisation

__all__ = ["RotationSpline", "PoseSpline", "fit_splines", "Extremum", "Retiming",
           "TimeOptimisation", "solve", "NearlyGeodesic", "Solution", "ErrorEstimate",
           "ConvergenceError", "has_cvode", "__version__"]
