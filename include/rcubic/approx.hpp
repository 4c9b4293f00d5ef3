#pragma once
/// @file approx.hpp
/// Closed-form approximants of nearly geodesic Riemannian cubics (Theorems 2, 3 and 4).
///
/// A Riemannian cubic x with Lie quadratic V near the constant D is written
/// V = D + Y1 + Y2/2 + ..., where (with delta absorbed into the data, docs/approximants.md)
///   Y1 solves the linearised eq. (5) with D fixed:  Y1''' + D x Y1'' = 0,
///      with the initial data Y1(t0) = V(t0) - D, Y1'(t0) = V'(t0), Y1''(t0) = V''(t0);
///   Y2 solves  Y2''' + D x Y2'' = 2 Y1'' x Y1  with zero initial data (eq. 4, n = 2).
/// V^1 = D + Y1 (Theorem 2), V^2 = V^1 + Y2/2 (Theorem 3), and x^ (Theorem 4) is Lemma 1 with
/// the frame of V^2'' and the first-order phase phi^.
///
/// Representation (docs/approximants.md). With F0 = D/d and F0-perp identified with C through
/// F1, F2, the perpendicular parts are complex, ad(F0) is i and e~ is E = e^{-iu}, u = d tau,
/// tau = t - t0. Every term is a polynomial times Phi_k(tau) = tau^k phi_k(-iu), k <= 5
/// (approx/detail/phi_functions.hpp): the paper's L0, L1, M0, M1, M_B (eqs. 11-15) are such
/// combinations with their 1/d^k prefactors cancelled, e.g. M0 = i Phi_3, M1 = i Phi_4, and the
/// term the paper leaves unevaluated is
///   2 d^2 i~ I^2(I(q) e~)(B) = -2 i y2 (Q Phi_2 - 2 Q' Phi_3 + 3 Q'' Phi_4 - 4 Q''' Phi_5),
/// with Q = I(q). Evaluated this way nothing divides by d, so the approximants stay accurate as
/// u -> 0 and for d from 1e-6 to 1e3.

// Each job in its own header: the parameters and the single evaluation, the error indicators
// and the trusted horizon, the batch evaluation (docs/architecture.md).
#include "approx/detail/batch_impl.hpp"
#include "approx/detail/error_indicators_impl.hpp"
#include "approx/nearly_geodesic.hpp"

// rcubic::precompiled: this area's instantiations for double, declared extern.
#if defined(RCUBIC_PRECOMPILED)
#define RCUBIC_PRECOMPILE_APPROX
#include "precompiled/instantiations.hpp"
#endif
