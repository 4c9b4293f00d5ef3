// The translation unit that clang-tidy and cppcheck analyse (.ci/run): every public header of
// include/rcubic/, with the templates instantiated for float, double and long double so that
// the checks see their bodies. Also compiled by the test build (target rcubic_all_headers), so
// that it cannot rot.
#include <rcubic/approx.hpp>
#include <rcubic/cubic_state.hpp>
#include <rcubic/eigen.hpp>
#include <rcubic/error.hpp>
#include <rcubic/frame.hpp>
#include <rcubic/integrators/geometric.hpp>
#include <rcubic/integrators/hybrid.hpp>
#include <rcubic/lie_quadratic.hpp>
#include <rcubic/mat3.hpp>
#include <rcubic/planning.hpp>
#include <rcubic/pose.hpp>
#include <rcubic/rcubic.hpp>
#include <rcubic/so3.hpp>
#include <rcubic/validate.hpp>
#include <rcubic/vec3.hpp>
#ifdef RCUBIC_WITH_CVODE
#include <rcubic/integrators/cvode.hpp>
#endif
#if __has_include(<rcubic/spline.hpp>)
#include <rcubic/spline.hpp>
#endif

#include <span>
#include <vector>

template struct rcubic::Vec3<float>;
template struct rcubic::Vec3<double>;
template struct rcubic::Vec3<long double>;
template struct rcubic::Mat3<float>;
template struct rcubic::Mat3<double>;
template struct rcubic::Mat3<long double>;
template class rcubic::SO3<float>;
template class rcubic::SO3<double>;
template class rcubic::SO3<long double>;
template class rcubic::LieQuadratic<float>;
template class rcubic::LieQuadratic<double>;
template class rcubic::LieQuadratic<long double>;
template class rcubic::NearlyGeodesic<float>;
template class rcubic::NearlyGeodesic<double>;
template class rcubic::NearlyGeodesic<long double>;
template struct rcubic::CubicState<float>;
template struct rcubic::CubicState<double>;
template struct rcubic::CubicState<long double>;
// The spline is a template since it became one on its scalar type: instantiate it so that the
// analysers see its bodies (double, the default, and long double, which is tested).
template class rcubic::CubicSpline<double>;
template class rcubic::CubicSpline<long double>;
template class rcubic::HermiteSegment<double>;
template class rcubic::HermiteSegment<long double>;
// Batch fits (spline/batch_fit.hpp, included by rcubic.hpp).
template class rcubic::BasicFitResult<double>;
template std::vector<rcubic::CubicSpline<double>> rcubic::fit_splines<double>(
    std::span<const rcubic::BasicSplineProblem<double>>, const rcubic::BatchFitOptions&);
template std::vector<rcubic::BasicFitResult<double>> rcubic::try_fit_splines<double>(
    std::span<const rcubic::BasicSplineProblem<double>>, const rcubic::BatchFitOptions&);
template class rcubic::EuclideanCubicSpline<float>;
template class rcubic::EuclideanCubicSpline<double>;
template class rcubic::EuclideanCubicSpline<long double>;
template class rcubic::PoseSpline<double>;
template class rcubic::PoseSpline<long double>;

namespace rcubic_static {

template <class S>
void use_functions() {
  using V3 = rcubic::Vec3<S>;
  const rcubic::LieQuadratic<S> lq(S(0), V3{S(1), S(0), S(0)}, V3{S(0), S(0.1), S(0)},
                                   V3{S(0), S(0), S(0.01)});
  const auto x0 = rcubic::SO3<S>::identity();
  const std::vector<S> times{S(1), S(2)};
  (void)rcubic::solve_geometric_fixed(lq, x0, times);
  (void)rcubic::solve_geometric_adaptive(lq, x0, times);
  (void)rcubic::solve_hybrid(lq, x0, times);
  (void)rcubic::try_frame(V3{S(1), S(0), S(0)}, V3{S(0), S(1), S(0)});
  (void)rcubic::frame(V3{S(1), S(0), S(0)}, V3{S(0), S(1), S(0)});
  (void)rcubic::to_eigen(x0);
  (void)rcubic::make_cubic_state(S(0), x0, lq.V0(), lq.dV0(), lq.ddV0());
  rcubic::detail::validate_output_times("use_functions", S(0), std::span<const S>(times));
  rcubic::detail::require_finite("use_functions", "V", lq.V0());
  rcubic::detail::require_positive("use_functions", "tolerance", S(1));
  rcubic::detail::require_at_least("use_functions", "rtol", S(1), S(0));
  rcubic::detail::require_nonnegative("use_functions", "step", S(0));
  rcubic::detail::require_positive_count("use_functions", "steps", 1L);
}

}  // namespace rcubic_static

template void rcubic_static::use_functions<float>();
template void rcubic_static::use_functions<double>();
template void rcubic_static::use_functions<long double>();

#ifdef RCUBIC_WITH_CVODE
[[maybe_unused]] static auto numeric = [] {
  using V3 = rcubic::Vec3<double>;
  const rcubic::LieQuadratic<double> lq(0.0, V3{1, 0, 0}, V3{0, 0.1, 0}, V3{0, 0, 0.01});
  const std::vector<double> times{1.0};
  return rcubic::solve_cvode(lq, rcubic::SO3<double>::identity(), times).samples.size();
};
#endif
