#!/usr/bin/python3
"""Theorem 4 on Example 10 (delta = 0.05), independently of rcubic's C++ code.

Produces the values pinned in tests/test_theorem4.cpp ("x^ starts at x(t0) ... on Example 10"):
the Frobenius error ||x(t) - x^(t)||_F at t = 1, 4, 6.

    /usr/bin/python3 tests/data/theorem4_example10.py

(needs numpy and scipy; mpmath is not required.) Nothing here uses rcubic's Phi-function form:
  - x is the exact Riemannian cubic: V''' = V'' x V, x' = x hat(V), integrated with scipy's
    DOP853 at rtol 1e-13;
  - V^2 = D + Y1 + Y2/2 is built from its defining ODEs (Theorems 2 and 3):
    Y1''' + D x Y1'' = 0 and Y2''' + D x Y2'' = 2 Y1'' x Y1, with Y1 taking the initial data of
    V - D and Y2 zero data, also integrated with DOP853 at rtol 1e-13, so X1 = V^2'' and
    X2 = V^2''' are exact derivatives (this is the corrected X2 of docs/approximants.md: the
    printed one has lost an i~);
  - the frame S(X1, X2) of Definition 3 with the corrected first row unit(X2 - <X2, W3> W3),
    W3 = X1 / |X1| (docs/approximants.md), and R_r of Definition 2 as printed;
  - phi^ as printed in Theorem 4 (delta absorbed into the data), with the paper's parameters
    beta, gamma, rho, a11, a12 of Theorem 2, which the script checks against the printed
    Example 10 values.
"""
import numpy as np
from scipy.integrate import solve_ivp

DELTA = 0.05
V0 = np.array([1.0, DELTA, 0.0])
DV0 = np.array([0.0, 0.0, DELTA / 2])
DDV0 = DELTA * np.array([1.0, 1.0, 1.0]) / 4
D = np.array([1.0, 0.0, 0.0])
TIMES = [1.0, 4.0, 6.0]
RTOL, ATOL = 1e-13, 1e-15


def hat(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def exact_x(times):
    """x(t) of the Riemannian cubic with x(0) = I."""

    def rhs(_, s):
        V, dV, ddV = s[0:3], s[3:6], s[6:9]
        x = s[9:].reshape(3, 3)
        return np.concatenate([dV, ddV, np.cross(ddV, V), (x @ hat(V)).ravel()])

    s0 = np.concatenate([V0, DV0, DDV0, np.eye(3).ravel()])
    sol = solve_ivp(rhs, (0.0, max(times)), s0, method="DOP853", rtol=RTOL, atol=ATOL,
                    t_eval=times)
    return [sol.y[9:, i].reshape(3, 3) for i in range(len(times))]


def v2_accelerations(times):
    """X1 = V^2'' = Y1'' + Y2''/2 and X2 = V^2''' at the given times (t0 = 0)."""

    def rhs(_, s):
        y1, dy1, ddy1 = s[0:3], s[3:6], s[6:9]
        dy2, ddy2 = s[12:15], s[15:18]
        dddy1 = -np.cross(D, ddy1)
        dddy2 = -np.cross(D, ddy2) + 2 * np.cross(ddy1, y1)
        return np.concatenate([dy1, ddy1, dddy1, dy2, ddy2, dddy2])

    s0 = np.concatenate([V0 - D, DV0, DDV0, np.zeros(9)])
    ts = sorted(set([0.0] + list(times)))
    sol = solve_ivp(rhs, (0.0, max(ts)), s0, method="DOP853", rtol=RTOL, atol=ATOL, t_eval=ts)
    out = {}
    for i, t in enumerate(ts):
        s = sol.y[:, i]
        ddy1, ddy2 = s[6:9], s[15:18]
        y1 = s[0:3]
        dddy1 = -np.cross(D, ddy1)
        dddy2 = -np.cross(D, ddy2) + 2 * np.cross(ddy1, y1)
        out[t] = (ddy1 + ddy2 / 2, dddy1 + dddy2 / 2)
    return out


def frame(X1, X2):
    """S(X1, X2), rows W1, W2, W3 (Definition 3 with the corrected first row)."""
    W3 = X1 / np.linalg.norm(X1)
    N = X2 - np.dot(X2, W3) * W3
    W1 = N / np.linalg.norm(N)
    return np.array([W1, np.cross(W3, W1), W3])


def R(r):
    """Definition 2."""
    return np.array([[np.cos(r), np.sin(r), 0.0], [-np.sin(r), np.cos(r), 0.0], [0.0, 0.0, 1.0]])


def theorem2_parameters():
    d = np.linalg.norm(D)
    F0 = D / d
    F1, F2 = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0])  # Example 10's basis
    perp = lambda v: v - np.dot(v, F0) * F0
    c2 = np.dot(DDV0, F0) / 2
    B = -perp(DDV0) / d**2
    A1 = perp(DV0) + d * np.cross(F0, B)
    b1, b2 = np.dot(B, F1), np.dot(B, F2)
    beta = np.hypot(b1, b2)
    gamma = np.arctan2(b2, b1) % (2 * np.pi)
    rho = -2 * c2 / (d**2 * beta)
    return d, c2, beta, gamma, rho, np.dot(A1, F1), np.dot(A1, F2)


def main():
    d, c2, beta, gamma, rho, a11, a12 = theorem2_parameters()
    # The printed Example 10 values (with delta absorbed: c2 = delta/8, beta = delta sqrt(2)/4,
    # a11 = a12 = delta/4, gamma = 5 pi / 4).
    assert np.isclose(c2, DELTA / 8, rtol=1e-15) and np.isclose(beta, DELTA * np.sqrt(2) / 4)
    assert np.isclose(a11, DELTA / 4) and np.isclose(a12, DELTA / 4)
    assert np.isclose(gamma, 5 * np.pi / 4)

    def phi_hat(tau):  # Theorem 4, as printed (delta absorbed)
        u = d * tau
        return np.sqrt(rho**2 + 1) * (tau * beta + (a11 * (np.cos(gamma - u) - np.cos(gamma)) +
                                                    a12 * (np.sin(gamma - u) - np.sin(gamma))) / d**2)

    acc = v2_accelerations(TIMES)
    y0 = R(phi_hat(0.0)) @ frame(*acc[0.0])
    xs = exact_x(TIMES)
    for t, x in zip(TIMES, xs):
        x_hat = y0.T @ (R(phi_hat(t)) @ frame(*acc[t]))  # x(t0) = I
        print(f"t = {t:g}: ||x - x^||_F = {np.linalg.norm(x - x_hat):.4e}")


if __name__ == "__main__":
    main()
