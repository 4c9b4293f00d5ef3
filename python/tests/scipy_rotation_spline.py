"""Runs scipy's own RotationSpline tests against rcubic.RotationSpline (ctest python_scipy_suite).

    /usr/bin/python3 python/tests/scipy_rotation_spline.py   (rcubic importable, e.g. by PYTHONPATH)

The test module scipy installs (scipy/spatial/transform/tests/test_rotation_spline.py) is run
where it is, unchanged, by pytest with this file as a plugin: after collection the module's name
RotationSpline is rebound to rcubic's, and the tests of scipy's private helpers (which import
and test functions of scipy's own implementation, not the spline) are deselected by name. Every
other test of the file runs. Exit status 77 (ctest's skip) with the reason on stderr where the
file is absent.

The class is rcubic.RotationSpline with bc='chord', scipy's end conditions (V at each end the
chord rate of the end interval). With rcubic's default natural ends, test_spline_properties
cannot pass: it requires the angular acceleration at t_0 and t_n to equal that 1e-8 before and
after to rtol 1e-7 with no absolute tolerance, but a natural end has V' = 0 exactly there and
V' = +-1e-8 V'' beside it (V'' does not vanish at a natural end). Its other checks and the
other three tests pass with natural ends too (python/tests/test_scipy.py runs them so).
"""

import pathlib
import sys

import pytest

import rcubic

# The tests of scipy's private helpers, _angular_rate_to_rotvec_dot_matrix and the like.
PRIVATE_HELPER_TESTS = {
    "test_angular_rate_to_rotvec_conversions",
    "test_angular_rate_nonlinear_term",
    "test_create_block_3_diagonal_matrix",
}
# What must remain: scipy 1.10's spline tests.
SPLINE_TESTS = {
    "test_spline_2_rotations",
    "test_constant_attitude",
    "test_spline_properties",
    "test_error_handling",
}
SKIP = 77


class RotationSplineWithScipyEnds(rcubic.RotationSpline):
    """rcubic.RotationSpline(times, rotations, bc='chord'): scipy's call and scipy's ends."""

    def __init__(self, times, rotations):
        super().__init__(times, rotations, bc="chord")


def scipy_test_file():
    """The installed scipy's test_rotation_spline.py, or None."""
    try:
        import scipy.spatial.transform as transform
    except ImportError:
        return None
    path = pathlib.Path(transform.__file__).parent / "tests" / "test_rotation_spline.py"
    return path if path.is_file() else None


def pytest_collection_modifyitems(session, config, items):
    kept, deselected = [], []
    for item in items:
        (deselected if item.name in PRIVATE_HELPER_TESTS else kept).append(item)
    names = {item.name for item in kept}
    missing = (PRIVATE_HELPER_TESTS - {item.name for item in deselected}) | (SPLINE_TESTS - names)
    if missing:
        raise pytest.UsageError(f"scipy's test file is not the one this plugin knows: {sorted(missing)} "
                                "not found")
    for module in {item.module for item in kept}:
        assert module.RotationSpline.__module__.startswith("scipy.")
        module.RotationSpline = RotationSplineWithScipyEnds
    config.hook.pytest_deselected(items=deselected)
    items[:] = kept


def main():
    path = scipy_test_file()
    if path is None:
        print("python_scipy_suite skipped: scipy's test_rotation_spline.py is not installed "
              "(Debian's python3-scipy ships it)", file=sys.stderr)
        return SKIP
    return pytest.main(["-q", "-p", "no:cacheprovider", str(path)],
                       plugins=[sys.modules[__name__]])


if __name__ == "__main__":
    sys.exit(main())
