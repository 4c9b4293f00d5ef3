#pragma once
/// @file integrators/cvode.hpp
/// Numerical Riemannian cubics: the Lie quadratic (eq. 3) V''' = V'' x V together with the
/// reconstruction x' = x hat(V), integrated by SUNDIALS CVODE (6.4) in one pass over any
/// sorted set of output times.
///
/// The only rcubic header that needs SUNDIALS; link `rcubic::cvode`.
///
/// State (18 reals): V, V', V'' and x (row-major). CVODE does not keep x on SO(3): the drift
/// ||x^T x - I||_F is reported for every sample (`CvodeSolution::drift`), before x is
/// projected onto SO(3) (polar factor) for the returned `SO3`. Precision is double (SUNDIALS
/// realtype).

#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "../cubic_state.hpp"
#include "../error.hpp"
#include "../lie_quadratic.hpp"
#include "../so3.hpp"
#include "../validate.hpp"
#include "detail/sundials_handles.hpp"

namespace rcubic {

/// Linear multistep family. Adams-Moulton (with fixed-point iteration) suits this nonstiff
/// problem; BDF (with Newton and the exact dense Jacobian) is offered for comparison.
enum class CvodeMethod { adams, bdf };

struct CvodeOptions {
  double rtol = 1e-10;  ///< relative tolerance, > 0
  double atol = 1e-14;  ///< absolute tolerance on every state component, > 0
  CvodeMethod method = CvodeMethod::adams;
  /// Most internal CVODE steps between two consecutive output times, > 0 (CVODE's mxstep).
  long max_steps_between_outputs = 100000;
};

struct CvodeStats {
  long steps = 0;
  long rhs_evals = 0;
  long error_test_failures = 0;
  long nonlinear_iterations = 0;
};

struct CvodeSolution {
  std::vector<CubicState<double>> samples;  ///< one per output time, x projected onto SO(3)
  std::vector<double> drift;                ///< ||x^T x - I||_F of samples[i] before projection
  CvodeStats stats;
  double max_drift = 0;  ///< max over samples of the drift before projection
};

/// A reusable CVODE integrator. Owns every SUNDIALS object (RAII); not copyable. One object
/// must not be used by two threads at once; separate objects are independent.
class CvodeSolver {
 public:
  /// @throws rcubic::invalid_argument for non-positive or non-finite tolerances or step limit.
  /// @throws rcubic::solver_error if SUNDIALS cannot be set up.
  explicit CvodeSolver(const CvodeOptions& options = {})
      : options_(options), last_message_(std::make_unique<std::string>()) {
    const char* who = "CvodeSolver";
    detail::require_positive(who, "CvodeOptions::rtol (must be finite and > 0)", options.rtol);
    detail::require_positive(who, "CvodeOptions::atol (must be finite and > 0)", options.atol);
    detail::require_positive_count(who, "CvodeOptions::max_steps_between_outputs (must be > 0)",
                                   options.max_steps_between_outputs);
    SUNContext raw_ctx = nullptr;
    check(SUNContext_Create(nullptr, &raw_ctx), "SUNContext_Create", 0.0);
    ctx_.reset(raw_ctx);
    y_.reset(N_VNew_Serial(kStateSize, ctx_.get()));
    if (!y_) throw solver_error(-1, "N_VNew_Serial", 0.0, "allocation failed");
    const int lmm = options.method == CvodeMethod::adams ? CV_ADAMS : CV_BDF;
    mem_.reset(CVodeCreate(lmm, ctx_.get()));
    if (!mem_) throw solver_error(-1, "CVodeCreate", 0.0, "allocation failed");
  }

  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;
  CvodeSolver(CvodeSolver&&) noexcept = default;
  CvodeSolver& operator=(CvodeSolver&&) noexcept = default;
  ~CvodeSolver() = default;

  [[nodiscard]] const CvodeOptions& options() const noexcept { return options_; }

  /// Integrates from (t0, x0) with the Lie quadratic data `lq` and returns the state at every
  /// time in `times` (which must be finite, >= t0 and strictly increasing; a time equal to t0
  /// returns the initial data).
  /// @throws rcubic::invalid_argument for bad `times`.
  /// @throws rcubic::solver_error on any CVODE failure (flag name and time reached).
  CvodeSolution solve(const LieQuadratic<double>& lq, const SO3<double>& x0,
                      std::span<const double> times) {
    detail::validate_output_times("CvodeSolver::solve", lq.t0(), times);
    CvodeSolution out;
    out.samples.reserve(times.size());
    out.drift.reserve(times.size());

    double* y = N_VGetArrayPointer(y_.get());
    store_state(y, lq.V0(), lq.dV0(), lq.ddV0(), x0.matrix());
    require_representable(lq);
    initialise(lq.t0());

    double t_reached = lq.t0();
    for (double tout : times) {
      if (tout > lq.t0()) {
        last_message_->clear();
        const int flag = CVode(mem_.get(), tout, y_.get(), &t_reached, CV_NORMAL);
        if (flag < 0) {
          throw solver_error(flag, detail::cvode_flag_name(flag), t_reached, *last_message_);
        }
      }
      double drift = 0;
      out.samples.push_back(make_sample(tout, y, drift));
      if (!is_finite_sample(out.samples.back(), drift)) {
        throw solver_error(CV_RHSFUNC_FAIL, "CV_RHSFUNC_FAIL", t_reached,
                           "the solution is no longer finite");
      }
      out.drift.push_back(drift);
      if (drift > out.max_drift) out.max_drift = drift;
    }
    out.stats = statistics(t_reached);
    return out;
  }

  static constexpr int kStateSize = 18;

 private:
  /// CVODE's norms square the state and its derivative; if those squares overflow, CVODE can
  /// return the initial state as if it had integrated (seen at |V| = 1e150). Reject such data.
  static void require_representable(const LieQuadratic<double>& lq) {
    const double squares = squared_norm(lq.V0()) + squared_norm(lq.dV0()) +
                           squared_norm(lq.ddV0()) + squared_norm(lq.dddV0());
    if (!detail::isfinite(squares * 1e4)) {
      throw invalid_argument(
          "CvodeSolver::solve: initial data too large for double precision "
          "(|V|^2 + |V'|^2 + |V''|^2 + |V'''|^2 overflows); " +
          detail::describe("|V(t0)|", norm(lq.V0())) + ", " +
          detail::describe("|V''(t0)|", norm(lq.ddV0())));
    }
  }

  static void store_state(double* y, const Vec3<double>& V, const Vec3<double>& dV,
                          const Vec3<double>& ddV, const Mat3<double>& x) noexcept {
    for (std::size_t i = 0; i < 3; ++i) {
      y[i] = V[i];
      y[3 + i] = dV[i];
      y[6 + i] = ddV[i];
    }
    for (std::size_t i = 0; i < 9; ++i)
      y[9 + i] = x.m[i];
  }

  /// The state at t from CVODE's vector y, and in `drift` ||x^T x - I||_F before projection
  /// (infinite when x is not finite).
  static CubicState<double> make_sample(double t, const double* y, double& drift) {
    Mat3<double> x;
    for (std::size_t i = 0; i < 9; ++i)
      x.m[i] = y[9 + i];
    drift = SO3<double>::orthonormality_error(x);
    SO3<double> rotation;
    if (isfinite(x) && drift < 0.1) {
      rotation = SO3<double>::from_orthonormal_unchecked(SO3<double>::project(x));
    } else {
      drift = detail::isfinite(drift) ? drift : std::numeric_limits<double>::infinity();
    }
    return make_cubic_state(t, rotation, Vec3<double>{y[0], y[1], y[2]},
                            Vec3<double>{y[3], y[4], y[5]}, Vec3<double>{y[6], y[7], y[8]});
  }

  static bool is_finite_sample(const CubicState<double>& s, double drift) noexcept {
    return isfinite(s.V) && isfinite(s.dV) && isfinite(s.ddV) && drift < 0.1;
  }

  void check(int flag, const char* what, double t) const {
    if (flag < 0) throw solver_error(flag, detail::cvode_flag_name(flag), t, what);
  }

  void initialise(double t0) {
    void* mem = mem_.get();
    if (!initialised_) {
      check(CVodeInit(mem, &CvodeSolver::rhs, t0, y_.get()), "CVodeInit", t0);
      check(CVodeSetErrHandlerFn(mem, &CvodeSolver::on_error, last_message_.get()),
            "CVodeSetErrHandlerFn", t0);
      check(CVodeSStolerances(mem, options_.rtol, options_.atol), "CVodeSStolerances", t0);
      check(CVodeSetMaxNumSteps(mem, options_.max_steps_between_outputs), "CVodeSetMaxNumSteps",
            t0);
      if (options_.method == CvodeMethod::adams) {
        nls_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get()));
        if (!nls_) throw solver_error(-1, "SUNNonlinSol_FixedPoint", t0, "allocation failed");
        check(CVodeSetNonlinearSolver(mem, nls_.get()), "CVodeSetNonlinearSolver", t0);
      } else {
        matrix_.reset(SUNDenseMatrix(kStateSize, kStateSize, ctx_.get()));
        if (!matrix_) throw solver_error(-1, "SUNDenseMatrix", t0, "allocation failed");
        ls_.reset(SUNLinSol_Dense(y_.get(), matrix_.get(), ctx_.get()));
        if (!ls_) throw solver_error(-1, "SUNLinSol_Dense", t0, "allocation failed");
        check(CVodeSetLinearSolver(mem, ls_.get(), matrix_.get()), "CVodeSetLinearSolver", t0);
        check(CVodeSetJacFn(mem, &CvodeSolver::jacobian), "CVodeSetJacFn", t0);
      }
      initialised_ = true;
    } else {
      check(CVodeReInit(mem, t0, y_.get()), "CVodeReInit", t0);
    }
  }

  CvodeStats statistics(double t) const {
    CvodeStats s;
    void* mem = mem_.get();
    check(CVodeGetNumSteps(mem, &s.steps), "CVodeGetNumSteps", t);
    check(CVodeGetNumRhsEvals(mem, &s.rhs_evals), "CVodeGetNumRhsEvals", t);
    check(CVodeGetNumErrTestFails(mem, &s.error_test_failures), "CVodeGetNumErrTestFails", t);
    check(CVodeGetNumNonlinSolvIters(mem, &s.nonlinear_iterations), "CVodeGetNumNonlinSolvIters",
          t);
    return s;
  }

  /// f(t, y) for eq. (3) and x' = x hat(V): each row r of x obeys r' = r x V.
  static int rhs(realtype /*t*/, N_Vector yv, N_Vector ydotv, void* /*user*/) noexcept {
    const double* y = N_VGetArrayPointer(yv);
    double* f = N_VGetArrayPointer(ydotv);
    for (int i = 0; i < 18; ++i) {
      if (!detail::isfinite(y[i])) return -1;  // unrecoverable: CV_RHSFUNC_FAIL
    }
    const Vec3<double> V{y[0], y[1], y[2]};
    const Vec3<double> ddV{y[6], y[7], y[8]};
    const Vec3<double> dddV = cross(ddV, V);
    for (int i = 0; i < 3; ++i) {
      f[i] = y[3 + i];
      f[3 + i] = y[6 + i];
      f[6 + i] = dddV[static_cast<std::size_t>(i)];
    }
    for (int r = 0; r < 3; ++r) {
      const Vec3<double> row{y[9 + 3 * r], y[10 + 3 * r], y[11 + 3 * r]};
      const Vec3<double> drow = cross(row, V);
      for (int c = 0; c < 3; ++c)
        f[9 + 3 * r + c] = drow[static_cast<std::size_t>(c)];
    }
    return 0;
  }

  /// The exact Jacobian of `rhs`, for BDF/Newton. d(a x b) = -hat(b) da + hat(a) db.
  static int jacobian(realtype /*t*/, N_Vector yv, N_Vector /*fy*/, SUNMatrix J, void* /*user*/,
                      N_Vector, N_Vector, N_Vector) noexcept {
    const double* y = N_VGetArrayPointer(yv);
    SUNMatZero(J);
    auto set = [J](int i, int j, double v) { SM_ELEMENT_D(J, i, j) = v; };
    for (int i = 0; i < 3; ++i) {
      set(i, 3 + i, 1.0);
      set(3 + i, 6 + i, 1.0);
    }
    const Vec3<double> V{y[0], y[1], y[2]};
    const Vec3<double> ddV{y[6], y[7], y[8]};
    const Mat3<double> minus_hat_V = -1.0 * hat(V);
    const Mat3<double> hat_ddV = hat(ddV);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
        set(6 + i, 6 + j, minus_hat_V(ui, uj));  // d(ddV x V)/d ddV
        set(6 + i, j, hat_ddV(ui, uj));          // d(ddV x V)/dV
      }
    }
    for (int r = 0; r < 3; ++r) {
      const Vec3<double> row{y[9 + 3 * r], y[10 + 3 * r], y[11 + 3 * r]};
      const Mat3<double> hat_row = hat(row);
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
          const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
          set(9 + 3 * r + i, 9 + 3 * r + j, minus_hat_V(ui, uj));  // d(row x V)/d row
          set(9 + 3 * r + i, j, hat_row(ui, uj));                  // d(row x V)/dV
        }
      }
    }
    return 0;
  }

  /// Keeps CVODE's message for the exception instead of printing it to stderr.
  static void on_error(int /*code*/, const char* module, const char* function, char* msg,
                       void* buffer) noexcept {
    try {
      *static_cast<std::string*>(buffer) = std::string(module) + "::" + function + ": " + msg;
    } catch (...) {  // NOLINT(bugprone-empty-catch): never let an exception cross into C
    }
  }

  CvodeOptions options_;
  // Heap-allocated so that its address, given to CVODE, survives a move of the solver.
  std::unique_ptr<std::string> last_message_;
  // Declaration order matters: members are destroyed in reverse, so CVODE memory goes first
  // and the context last.
  detail::ContextHandle ctx_;
  detail::NVectorHandle y_;
  detail::MatrixHandle matrix_;
  detail::LinearSolverHandle ls_;
  detail::NonlinearSolverHandle nls_;
  detail::CvodeMemHandle mem_;
  bool initialised_ = false;
};

/// One-shot convenience: `CvodeSolver(options).solve(lq, x0, times)`.
inline CvodeSolution solve_cvode(const LieQuadratic<double>& lq, const SO3<double>& x0,
                                 std::span<const double> times, const CvodeOptions& options = {}) {
  CvodeSolver solver(options);
  return solver.solve(lq, x0, times);
}

}  // namespace rcubic
