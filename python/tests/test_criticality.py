"""The criticality check of tests/test_spline.cpp, redone from Python: along perturbations
x_eps = x exp(eps hat(w(t))) with w = 0 at the knots (so x_eps still interpolates and is C^2),
dJ/deps at eps = 0 vanishes for rcubic's spline and not for scipy's RotationSpline.

J(eps) = int |V_eps'|^2 dt is computed here, independently of rcubic: 20-point Gauss-Legendre on
each segment, from the spline's V and V' (orders 1 and 2 of __call__, body frame for both
libraries, see test_scipy.py) and
    V_eps = exp(-eps hat(w)) V + J_r(eps w) eps w'      (J_r the right Jacobian of SO(3)),
differentiated in t by a complex step (the map is analytic in V, w, w')."""

import numpy as np
import pytest
from scipy.spatial.transform import RotationSpline as ScipySpline

import rcubic
from conftest import random_walk

GAUSS_X, GAUSS_W = np.polynomial.legendre.leggauss(20)


def series(x, k):
    """sum_m (-1)^m x^m / (2m + k)!: sin(th)/th (k=1), (1-cos th)/th^2 (k=2), (th-sin th)/th^3
    (k=3) as functions of x = th^2; analytic, so complex arguments are fine."""
    total, term, f = 0, 1, float(np.prod(np.arange(1, k + 1)))
    for m in range(12):
        total = total + (-1) ** m * term / f
        term = term * x
        f *= (2 * m + k + 1) * (2 * m + k + 2)
    return total


def perturbed_velocity(V, u, du):
    """V_eps for x exp(hat(u)) with u = eps w, du = u'."""
    x = np.sum(u * u, axis=-1)[..., None]
    a, b, c = series(x, 1), series(x, 2), series(x, 3)
    uV = np.cross(u, V)
    udu = np.cross(u, du)
    return V - a * uV + b * np.cross(u, uV) + du - b * udu + c * np.cross(u, udu)


def quadrature_nodes(times):
    a, h = times[:-1, None], np.diff(times)[:, None]
    t = (a + 0.5 * h * (1 + GAUSS_X)).ravel()
    w = (0.5 * h * GAUSS_W).ravel()
    return t, w


def energy(V, dV, waves, eps, times):
    """J(eps) by the quadrature; `waves` = (w, w', w'') at the quadrature nodes."""
    _, weights = quadrature_nodes(times)
    w, dw, ddw = waves
    h = 1e-30  # complex step: d/dt f(V, u, u') = Im f(V + ih V', u + ih u', u' + ih u'') / h
    Ve = perturbed_velocity(V + 1j * h * dV, eps * (w + 1j * h * dw), eps * (dw + 1j * h * ddw))
    dVe = Ve.imag / h
    return float(np.sum(weights * np.sum(dVe * dVe, axis=1)))


def first_variation(V, dV, waves, times):
    """2 int <V', w'' + V x w'> (docs/architecture.md, "Splines")."""
    _, weights = quadrature_nodes(times)
    w, dw, ddw = waves
    return float(np.sum(weights * 2 * np.sum(dV * (ddw + np.cross(V, dw)), axis=1)))


def families(times, rng):
    """(name, w(t) -> (w, w', w'')) with w = 0 at every knot (unit intervals)."""
    k_of = lambda t: np.minimum(np.searchsorted(times, t, side="right") - 1, len(times) - 2)
    amp = rng.normal(size=(len(times), 3))

    def interior(t):  # c_k sin^3(pi s) on segment k: w, w', w'' vanish at the knots
        s = np.pi * (t - times[k_of(t)])
        c = amp[k_of(t)]
        sn, cs = np.sin(s)[:, None], np.cos(s)[:, None]
        return c * sn**3, c * 3 * sn**2 * cs * np.pi, c * (6 * sn * cs**2 - 3 * sn**3) * np.pi**2

    c_knots = rng.normal(size=3)

    def across(t):  # c sin(pi (t - t_0)): w = 0 at the knots, w' != 0 there
        s = np.pi * (t - times[0])[:, None]
        return c_knots * np.sin(s), c_knots * np.pi * np.cos(s), -c_knots * np.pi**2 * np.sin(s)

    n = len(times) - 1

    def ends(t):  # c u (1 - u)^3 from each free end, 0 elsewhere: w' != 0 at t_0 and t_n
        k = k_of(t)
        first, last = k == 0, k == n - 1
        u = np.where(first, t - times[0], times[-1] - t)[:, None]
        sg = np.where(first, 1.0, -1.0)[:, None]
        mask = (first | last)[:, None]
        c = np.where(first[:, None], amp[0], amp[n]) * mask
        g, dg = u * (1 - u) ** 3, (1 - u) ** 3 - 3 * u * (1 - u) ** 2
        ddg = -6 * (1 - u) ** 2 + 6 * u * (1 - u)
        return c * g, c * dg * sg, c * ddg

    return {"interior": interior, "across": across, "ends": ends}


def measure(spline, times, pert, eps=1e-4):
    t, _ = quadrature_nodes(times)
    V, dV = spline(t, 1), spline(t, 2)
    waves = pert(t)
    Jp, Jm, J0 = (energy(V, dV, waves, e, times) for e in (eps, -eps, 0.0))
    dJ = (Jp - Jm) / (2 * eps)
    d2J = (Jp + Jm - 2 * J0) / eps**2
    return J0, dJ, d2J, first_variation(V, dV, waves, times)


def relative(dJ, J, d2J):
    """|dJ| / sqrt(J d2J): scale-free by Cauchy-Schwarz (|dJ| <= 2 sqrt(J) sqrt(int |dV'|^2),
    d2J ~ 2 int |dV'|^2)."""
    return abs(dJ) / np.sqrt(J * d2J)


CRITICAL = 1e-8  # as the C++ test: Newton residual 1e-10 and quadrature rounding


def test_rcubic_spline_is_critical_and_scipy_spline_is_not():
    times, keys = random_walk(9, 0.5, 4242)
    ours, theirs = rcubic.RotationSpline(times, keys), ScipySpline(times, keys)
    rng = np.random.default_rng(9)
    fam = families(times, rng)
    J_ours = measure(ours, times, fam["interior"])[0]
    assert abs(J_ours - ours.energy) <= 1e-12 * ours.energy  # the independent J is energy()
    for name, pert in fam.items():
        J, dJ, d2J, fv = measure(ours, times, pert)
        assert d2J > 0, name
        assert relative(dJ, J, d2J) <= CRITICAL, (name, dJ, J, d2J)
        assert relative(fv, J, d2J) <= CRITICAL, (name, fv)
    # scipy's RotationSpline interpolates and is C^2, but J decreases to first order along -w.
    # The interior family keeps V and V' at every knot, so it is fair whatever scipy's end
    # conditions are; the across-knot family compares among interpolants with free ends, where
    # rcubic's natural spline is critical.
    for name in ("interior", "across"):
        J, dJ, d2J, fv = measure(theirs, times, fam[name])
        assert relative(dJ, J, d2J) > 1000 * CRITICAL, (name, dJ, J, d2J)
        assert relative(fv, J, d2J) > 1000 * CRITICAL, (name, fv)
        assert J > J_ours


@pytest.mark.parametrize("bc,w0,w1", [("clamped", [0.3, -0.2, 0.4], [-0.5, 0.1, 0.2]),
                                      ("natural-clamped", None, [-0.5, 0.1, 0.2])])
def test_clamped_splines_are_critical_among_curves_with_the_same_end_velocities(bc, w0, w1):
    times, keys = random_walk(9, 0.5, 99)
    s = rcubic.RotationSpline(times, keys, bc=bc, w0=w0, w1=w1)
    assert np.abs(s(times[-1], 1) - w1).max() <= 1e-9
    fam = families(times, np.random.default_rng(3))
    # Only the interior family keeps V at the clamped ends (V_eps = V + eps w' there).
    J, dJ, d2J, fv = measure(s, times, fam["interior"])
    assert d2J > 0
    assert relative(dJ, J, d2J) <= CRITICAL, dJ
    assert relative(fv, J, d2J) <= CRITICAL, fv
