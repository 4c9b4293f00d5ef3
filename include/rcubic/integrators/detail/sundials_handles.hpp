#pragma once
/// @file integrators/detail/sundials_handles.hpp
/// RAII owners for the SUNDIALS 6.4 objects rcubic uses. Each handle frees exactly what its
/// constructor's C call allocated, in reverse order of creation when members of one class.

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_matrix.h>
#include <sundials/sundials_nonlinearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <type_traits>

namespace rcubic::detail {

struct ContextDeleter {
  void operator()(SUNContext ctx) const noexcept { SUNContext_Free(&ctx); }
};
struct NVectorDeleter {
  void operator()(N_Vector v) const noexcept { N_VDestroy(v); }
};
struct CvodeMemDeleter {
  void operator()(void* mem) const noexcept { CVodeFree(&mem); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix a) const noexcept { SUNMatDestroy(a); }
};
struct LinearSolverDeleter {
  void operator()(SUNLinearSolver ls) const noexcept { SUNLinSolFree(ls); }
};
struct NonlinearSolverDeleter {
  void operator()(SUNNonlinearSolver nls) const noexcept { SUNNonlinSolFree(nls); }
};

using ContextHandle = std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter>;
using NVectorHandle = std::unique_ptr<std::remove_pointer_t<N_Vector>, NVectorDeleter>;
using CvodeMemHandle = std::unique_ptr<void, CvodeMemDeleter>;
using MatrixHandle = std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter>;
using LinearSolverHandle =
    std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, LinearSolverDeleter>;
using NonlinearSolverHandle =
    std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, NonlinearSolverDeleter>;

/// The symbolic name of a CVODE return flag ("CV_TOO_MUCH_WORK"). CVodeGetReturnFlagName
/// returns a malloc'ed string that the caller must free.
inline std::string cvode_flag_name(int flag) {
  char* raw = CVodeGetReturnFlagName(flag);
  if (raw == nullptr) return "flag " + std::to_string(flag);
  std::string name(raw);
  std::free(raw);  // NOLINT(cppcoreguidelines-no-malloc): allocated by SUNDIALS with malloc
  return name;
}

}  // namespace rcubic::detail
