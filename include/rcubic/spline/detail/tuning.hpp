#pragma once
/// @file spline/detail/tuning.hpp
/// Every tuning constant of the spline solver, each with the reason for its value. All are
/// dimensionless: the solver works in the nondimensional time of time_scale.hpp, its residuals
/// are in radians (velocity mismatches times a knot's time scale, V' mismatches times its
/// square), and the flow's truncation measure is in the same units, so none of them depends on
/// the unit of the keyframe times.

#include <cstddef>
#include <limits>

namespace rcubic::detail {

/// Highest order of the series. The cost of a step grows like order^2 and its length like
/// (tol order!)^(1/order), so the cost per unit time flattens out near 20.
inline constexpr int kTaylorMaxOrder = 20;
/// Lowest order at which a step may stop (v_0..v_2 are the initial data).
inline constexpr int kTaylorMinOrder = 4;
/// The flow keeps the last two retained terms of its series below this (in the error measure
/// of `term_error_sq`, in the residual's units in the exact pass). Measured: about 1e-12
/// absolute on V, V', V'' and 1e-13 on x over a unit segment with |V|, |V'|, |V''| ~ 1
/// (tests/test_segment_flow.cpp, against CVODE); the spline's exact residual within 2e-12 of
/// a long double re-integration (tests/test_spline.cpp).
template <class S>
inline constexpr S kTaylorTolerance = S(1e-14) * (std::numeric_limits<S>::epsilon() /
                                                  std::numeric_limits<double>::epsilon());
/// The variational equation is summed only to the order at which the same error measure (in
/// the residual's units in the exact pass, like the flow's) is below this: the Jacobian is then
/// accurate to about 3e-6 relative on unit segments (tested against central differences). It is the
/// default of integrate_segment; the spline's Newton iteration, which reuses Jacobians across
/// iterations, sums it more loosely (kNewtonJacobianTolerance, below).
template <class S>
inline constexpr S kJacobianTolerance = S(1e-6);

/// A segment's first step asks for this times the previous segment's step length. 1.25 rather
/// than 1.5: a longer ask more often runs the series to kTaylorMaxOrder before the length is
/// cut back, wasted work on the 0.5 and 1 rad walks (docs/benchmarks.md).
template <class S>
inline constexpr S kStepHintGrowth = S(1.25);
/// A segment needing more steps than this (a diverging Newton trial) counts as failed.
inline constexpr int kMaxStepsPerSegment = 2000;

/// The loosest flow tolerance damped_newton uses, far from the solution.
template <class S>
inline constexpr S kLooseTaylorTolerance = S(1e-6);
/// The variational equation's tolerance in damped_newton's linearisations (see
/// kJacobianTolerance): 1e-3 leaves a Jacobian error of about 3e-3 relative, below the error
/// of a Jacobian reused from an earlier iterate, at less cost per linearised pass than 1e-6
/// (docs/benchmarks.md).
template <class S>
inline constexpr S kNewtonJacobianTolerance = S(1e-3);
/// A trial is integrated with the flow tolerance kFlowToleranceFactor times its predicted
/// residual. The next Newton step inherits the residual's truncation error: with a factor of
/// 1e-3 it was a quarter of the next residual, which made chord steps look like they
/// contracted by 0.04-0.2 when with accurate residuals they contract by 2e-3-7e-3
/// (docs/benchmarks.md). The first trial's prediction uses kFirstContraction.
template <class S>
inline constexpr S kFlowToleranceFactor = S(1e-4);
/// The contraction damped_newton assumes for its first step, to set that trial's flow
/// tolerance. Newton's first step from the refined start contracts by about 1e-3 (0.5 rad
/// walks: 0.013 to 1.3e-5); a guess of 1e-2 integrated it 10 times too loosely, and its
/// truncation error then left the next step at 8e-8 instead of 2e-8, and so a step more.
template <class S>
inline constexpr S kFirstContraction = S(1e-3);
/// The flow tolerance of damped_newton's first, linearised pass (its residual is not known
/// yet): its truncation error, up to about twice it, is a small fraction of the next
/// residual from a start as good as the refined rotation-vector one (residual about 1e-2,
/// the next about 1e-5; initial_guess.hpp).
template <class S>
inline constexpr S kStartFlowTolerance = S(1e-7);

/// The chord iteration of damped_newton linearises its trial afresh when the last step
/// contracted the residual by less than this and one more chord step at that rate would not
/// reach the tolerance (a chord step at 2e-2 finished the n = 1000, 0.1 rad walk, where a
/// refresh cost a linearised pass at full accuracy).
template <class S>
inline constexpr S kChordRefresh = S(0.01);
/// Armijo's sufficient decrease of damped_newton's line search (of the sum of squares of the
/// scaled residual), and the halvings it tries before it reports stagnation (2^-40 of a step
/// is below any resolvable change).
template <class S>
inline constexpr S kArmijo = S(1e-4);
inline constexpr int kLineSearchHalvings = 40;
/// The smallest reciprocal condition number of a factorised block (the 6 x 6 segment blocks,
/// scaled to radians, and the 3 x 3 knot blocks, scaled by the knot's time scale): both are
/// O(1) in any time unit, so below this the Newton system is singular to working precision.
template <class S>
inline constexpr S kMinReciprocalCondition = S(1e-14);
/// A failure names a segment as its cause (with the remedies: a keyframe inside it, or respaced
/// times) only where that segment's residual is at least this many times every other
/// segment's: a residual spread over the spline (a tolerance below what the scalar resolves,
/// a budget too small) is no one segment's fault.
inline constexpr double kBlameDominance = 10;
/// Where the continuation's step collapses, the branch is taken to fold if |dz/ds| there is at
/// least this multiple of |dz/ds| at the first stage (at a fold dz/ds grows without bound; on
/// a branch without one z changes by O(1) over s in [0, 1]).
inline constexpr double kFoldSpeedup = 3;
/// The continuation's first step in s, its largest, and the step in s of the tangent's
/// difference quotient (branch_tangent: its error is O(eps), far below the guard's margin).
inline constexpr double kFirstContinuationStep = 0.25;
inline constexpr double kMaxContinuationStep = 0.5;
inline constexpr double kTangentStep = 1e-4;
/// The stagnation guard of damped_newton: past SplineOptions::max_iterations a solve goes on
/// while its residual fell by kGuardContraction over the last kGuardWindow steps. A converging
/// chord iteration contracts by 1e-2 or better a step, a linear one near a nearly singular
/// Jacobian by 0.1-0.5 (issue 20's 40-keyframe set: 4.7e-8 to 5.6e-9 in its 51st step); a
/// stagnating one, whose line search halves its steps, by 1 - 1e-4 lambda (Armijo). 10 over 3
/// steps (0.46 a step) keeps the first two going and stops the third; the residual then bounds
/// the steps taken: 3 log10(r_start / tolerance) past the budget.
inline constexpr int kGuardWindow = 3;
template <class S>
inline constexpr S kGuardContraction = S(0.1);

/// The flow tolerance of the pass that refine_initial_guess integrates (the residual's truncation
/// error was at most about twice it, far below the model step's own error at the starts it
/// refines).
template <class S>
inline constexpr S kRefineFlowTolerance = S(1e-4);

/// The largest start residual that refine_initial_guess acts on. On the ratio-10 hard families of
/// tests/test_convergence.cpp (residuals 5-100) the model step is erratic (it multiplied some
/// by 4) and moved the direct solve onto other critical splines. Below 0.5 it contracted every
/// start tried: by 2.1-14 on 0.1-0.6 rad walks (tests/test_flat_model.cpp), 2.6 on the
/// benchmarks' 1 rad walk (0.49), and on the 1 rad, ratio-3 family's starts below 0.5, where
/// tests/test_spline_rotvec_start.cpp checks that Newton lands on the flat start's spline.
template <class S>
inline constexpr S kRefineMaxResidual = S(0.5);

/// The largest chord angle at which the direct solve starts from the rotation-vector spline.
inline constexpr double kRotvecStartMaxAngle = 1.25;

/// Smallest step in s before the continuation gives up.
inline constexpr double kMinContinuationStep = 1.0 / 256;
/// Newton steps allowed per intermediate stage, solved to kStageTolerance. From the tangent
/// predictor a stage on the branch converges in a few steps; one that needs more has a step
/// in s too long for the curve's bend, and halving it is cheaper than insisting.
inline constexpr int kStageIterations = 8;
inline constexpr double kStageTolerance = 1e-6;
/// A stage is accepted if Newton's correction |z - z_pred| is at most this fraction of the
/// predicted step |z_pred - z_last| (scaled max-norms, see scaled_distance).
inline constexpr double kBranchGuard = 0.5;

/// Newton steps a re-solve from a previous spline is given before it is abandoned for the
/// solve from the initial guess: a start near the solution takes no more than that solve's
/// 4-8 (n = 100); one that needs more is far away, and Newton from there can reach another
/// critical spline (a previous spline clamped to a 10 rad/s spin did, in 23 steps:
/// tests/test_spline_warm_start.cpp).
inline constexpr int kResolveIterations = 10;

/// Sub-intervals per interval of the first descent, and of the finest.
inline constexpr std::size_t kDescentFirstSamples = 32;
inline constexpr std::size_t kDescentFinestSamples = 128;
static_assert(kDescentFirstSamples >= 5, "knot_data_of fits five sub-interval velocities");
/// Half-bandwidth of the normal equations: 3 unknowns a point, each residual coupling a
/// point to its two neighbours either way.
inline constexpr std::size_t kDescentBandwidth = 8;
/// The largest rotation a sub-interval may take in the descent: a trial step that makes one
/// larger than this and than the current curve's largest is rejected, so that w_m stays away
/// from the logarithm's cut at pi, where J_M jumps. (A tighter bound, 2 pi / 3, and refining
/// a start whose sub-intervals turn by more than 1 rad before descending it, each lost sets
/// of the hard families that the coarse descent solves: 2.5 rad, ratio 10, seeds 6 and 8.)
inline constexpr double kDescentMaxAngle = 3.0;
/// Levenberg-Marquardt iterations at the first level, and at each refined one (which starts
/// from the coarser minimiser, 20-100 iterations on the hard families); each is O(N) in the
/// sample points. The cap bounds the cost of a failure, where every iteration is spent at
/// the finest level.
inline constexpr int kDescentIterations = 400;
inline constexpr int kRefinedDescentIterations = 100;
/// The descent stops when its step moves no point by more than this (radians): far below
/// the discretisation error, which is what limits the start's accuracy.
inline constexpr double kDescentStepTolerance = 1e-9;
/// Newton steps allowed from a descent's start, and the largest relative gap between the
/// polished spline's J and the discrete J_M for it to count as the spline J_M approximates.
inline constexpr int kPolishIterations = 20;
inline constexpr double kPolishEnergyGap = 0.01;

/// The fewest segments a range is given. A thread's start, wake-up and first touch of its
/// stack cost about a range's own work below some 100 segments: with 2 threads on 0.5 rad
/// walks, 100 segments built slower in 2 ranges than in 1, 200 the same, 400 and more faster
/// (BM_spline_build_threads, docs/benchmarks.md). At 64 a spline of fewer than 128 segments
/// is built serially.
inline constexpr std::size_t kMinSegmentsPerRange = 64;

}  // namespace rcubic::detail
