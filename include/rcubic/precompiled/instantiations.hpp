// No include guard: this list is read once per area, at the end of the area's public header.
/// @file precompiled/instantiations.hpp
/// The one list of what `rcubic::precompiled` (library rcubic_precompiled) instantiates for
/// double: the spline solver, batch fitting, the planning functions on CubicSpline<double>,
/// the geometric and hybrid integrators and the closed forms' batch evaluations.
///
/// Each area's public header ends with
///     #if defined(RCUBIC_PRECOMPILED)
///     #define RCUBIC_PRECOMPILE_<AREA>
///     #include "precompiled/instantiations.hpp"
///     #endif
/// so that a unit linking rcubic::precompiled (which defines RCUBIC_PRECOMPILED) reads the
/// area's entries as explicit instantiation declarations (`extern template`) and compiles only
/// its own code; src/precompiled.cpp defines RCUBIC_EXTERN empty and every RCUBIC_PRECOMPILE_*
/// and reads the list once, as the explicit instantiation definitions. Each section is read
/// once (its macro is undefined here) and names only entities of headers its area's header
/// includes. An entry added here is declared and defined at once; other scalar types, and
/// units without RCUBIC_PRECOMPILED, instantiate from the headers as usual.

#if !defined(RCUBIC_EXTERN)
#define RCUBIC_EXTERN extern
#endif

#if defined(RCUBIC_PRECOMPILE_SPLINE)  // rcubic/spline.hpp
#undef RCUBIC_PRECOMPILE_SPLINE
namespace rcubic {
RCUBIC_EXTERN template class CubicSpline<double>;
RCUBIC_EXTERN template class HermiteSegment<double>;
namespace detail {
RCUBIC_EXTERN template int solve_spline<double>(const char*, const ShootingProblem<double>&,
                                                std::vector<KnotData<double>>&,
                                                const SplineOptions&, StepStore<double>&, double&);
RCUBIC_EXTERN template int resolve_spline<double>(const char*, const ShootingProblem<double>&,
                                                  std::vector<KnotData<double>>&,
                                                  const SplineOptions&, StepStore<double>&, double&,
                                                  const std::vector<KnotData<double>>&);
}  // namespace detail
}  // namespace rcubic
#endif

#if defined(RCUBIC_PRECOMPILE_BATCH_FIT)  // rcubic/spline/batch_fit.hpp
#undef RCUBIC_PRECOMPILE_BATCH_FIT
namespace rcubic {
RCUBIC_EXTERN template std::vector<CubicSpline<double>> fit_splines<double>(
    std::span<const BasicSplineProblem<double>>, const BatchFitOptions&);
RCUBIC_EXTERN template std::vector<BasicFitResult<double>> try_fit_splines<double>(
    std::span<const BasicSplineProblem<double>>, const BatchFitOptions&);
}  // namespace rcubic
#endif

#if defined(RCUBIC_PRECOMPILE_PLANNING)  // rcubic/planning.hpp
#undef RCUBIC_PRECOMPILE_PLANNING
namespace rcubic {
RCUBIC_EXTERN template Extremum max_rate(const CubicSpline<double>&);
RCUBIC_EXTERN template Extremum max_rate(const CubicSpline<double>&, std::size_t);
RCUBIC_EXTERN template Extremum max_acceleration(const CubicSpline<double>&);
RCUBIC_EXTERN template Extremum max_acceleration(const CubicSpline<double>&, std::size_t);
RCUBIC_EXTERN template std::vector<Extremum> segment_max_rates(const CubicSpline<double>&);
RCUBIC_EXTERN template std::vector<Extremum> segment_max_accelerations(const CubicSpline<double>&);
RCUBIC_EXTERN template Retiming<CubicSpline<double>> retimed_uniform(
    const CubicSpline<double>&, const Limits&, const std::optional<SplineEnds>&,
    const SplineOptions&);
RCUBIC_EXTERN template Retiming<CubicSpline<double>> retimed(const CubicSpline<double>&,
                                                             const Limits&,
                                                             const std::optional<SplineEnds>&,
                                                             const RetimeOptions&);
RCUBIC_EXTERN template std::vector<double> energy_gradient(const CubicSpline<double>&);
RCUBIC_EXTERN template double relative_energy_gradient(const CubicSpline<double>&);
RCUBIC_EXTERN template TimeOptimisation<CubicSpline<double>> optimise_times(
    const CubicSpline<double>&, const std::optional<SplineEnds>&, const TimeOptimisationOptions&);
RCUBIC_EXTERN template void sample(const CubicSpline<double>&, std::span<const double>,
                                   std::span<SplineSample>, Extrapolation);
RCUBIC_EXTERN template std::vector<double> uniform_times(const CubicSpline<double>&, std::size_t);
RCUBIC_EXTERN template std::vector<double> times_at_rate(const CubicSpline<double>&, double);
RCUBIC_EXTERN template std::vector<std::array<double, 4>> quaternion_stream(
    std::span<const SplineSample>);
}  // namespace rcubic
#endif

#if defined(RCUBIC_PRECOMPILE_GEOMETRIC)  // rcubic/integrators/geometric.hpp
#undef RCUBIC_PRECOMPILE_GEOMETRIC
namespace rcubic {
RCUBIC_EXTERN template GeometricSolution<double> solve_geometric_fixed<double>(
    const LieQuadratic<double>&, const SO3<double>&, std::span<const double>,
    const GeometricFixedOptions<double>&);
RCUBIC_EXTERN template GeometricSolution<double> solve_geometric_adaptive<double>(
    const LieQuadratic<double>&, const SO3<double>&, std::span<const double>,
    const GeometricAdaptiveOptions<double>&);
}  // namespace rcubic
#endif

#if defined(RCUBIC_PRECOMPILE_HYBRID)  // rcubic/integrators/hybrid.hpp
#undef RCUBIC_PRECOMPILE_HYBRID
namespace rcubic {
RCUBIC_EXTERN template HybridSolution<double> solve_hybrid<double>(const LieQuadratic<double>&,
                                                                   const SO3<double>&,
                                                                   std::span<const double>,
                                                                   const HybridOptions<double>&);
}  // namespace rcubic
#endif

#if defined(RCUBIC_PRECOMPILE_APPROX)  // rcubic/approx.hpp
#undef RCUBIC_PRECOMPILE_APPROX
namespace rcubic {
RCUBIC_EXTERN template class NearlyGeodesic<double>;
}  // namespace rcubic
#endif
