#pragma once
/// @file rcubic.hpp
/// Umbrella header: everything rcubic offers. The geometric integrator and the splines need
/// nothing but the core; the CVODE integrator is included (by integrators.hpp) when the
/// translation unit links `rcubic::cvode` (which defines RCUBIC_WITH_CVODE).

#include "approx.hpp"
#include "cubic_state.hpp"
#include "eigen.hpp"
#include "error.hpp"
#include "frame.hpp"
#include "integrators.hpp"
#include "lie_quadratic.hpp"
#include "mat3.hpp"
#include "planning.hpp"
#include "pose.hpp"
#include "so3.hpp"
#include "spline.hpp"
#include "spline/batch_fit.hpp"
#include "validate.hpp"
#include "vec3.hpp"
#include "version.hpp"
