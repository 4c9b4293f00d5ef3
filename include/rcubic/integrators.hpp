#pragma once
/// @file integrators.hpp
/// The evaluators of a Riemannian cubic from its initial data, each in integrators/:
/// - integrators/geometric.hpp: the geometric integrator RKMK4, fixed-step and adaptive
///   (`solve_geometric_fixed`, `solve_geometric_adaptive`), templated on S;
/// - integrators/hybrid.hpp: `solve_hybrid`, the closed forms where they are trusted and
///   cheaper, RKMK4 elsewhere;
/// - integrators/cvode.hpp: `solve_cvode`, SUNDIALS CVODE, included when the translation unit
///   links `rcubic::cvode` (which defines RCUBIC_WITH_CVODE).

#include "integrators/geometric.hpp"
#include "integrators/hybrid.hpp"

#if defined(RCUBIC_WITH_CVODE)
#include "integrators/cvode.hpp"
#endif
