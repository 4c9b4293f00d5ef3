// rcubic::precompiled: the explicit instantiation definitions of the list in
// rcubic/precompiled/instantiations.hpp, read once with every section enabled.
#include <rcubic/approx.hpp>
#include <rcubic/integrators/geometric.hpp>
#include <rcubic/integrators/hybrid.hpp>
#include <rcubic/planning.hpp>
#include <rcubic/spline.hpp>
#include <rcubic/spline/batch_fit.hpp>

#if defined(RCUBIC_PRECOMPILED)
#error "src/precompiled.cpp defines the instantiations: compile it without RCUBIC_PRECOMPILED"
#endif
#define RCUBIC_EXTERN
#define RCUBIC_PRECOMPILE_SPLINE
#define RCUBIC_PRECOMPILE_BATCH_FIT
#define RCUBIC_PRECOMPILE_PLANNING
#define RCUBIC_PRECOMPILE_GEOMETRIC
#define RCUBIC_PRECOMPILE_HYBRID
#define RCUBIC_PRECOMPILE_APPROX
#include <rcubic/precompiled/instantiations.hpp>
