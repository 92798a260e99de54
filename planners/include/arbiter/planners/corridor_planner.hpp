#pragma once
// Optimizing corridor trajectory planner (Ipopt, exact first and second derivatives).
// The formulation is described in docs/planners.md.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/planners/failure_hook.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

/// Weights of the cost and settings of the solver.
struct PlannerOptions {
  int steps = 50;               ///< horizon steps (50 x 0.1 s = 5 s)
  double stepTime = 0.1;        ///< s
  double timeGap = 1.5;         ///< s, to leaders
  double standstillDistance = 4.0;  ///< m, hard minimum distance to leaders
  double stopMargin = 0.5;      ///< m, ego front stays this far behind stop objects
  double footprintMargin = 0.05;  ///< m added to the circle radius (absorbs the
                                  ///< small-angle approximations of the Frenet model)
  double gridSpacing = 1.0;     ///< m, resampling of the reference line
  double frameSmoothing = 2.0;  ///< m, sigma of the Gaussian smoothing of the reference line
  double comfortLateralAcceleration = 2.0;  ///< m/s^2, caps the speed objective in curves

  /// m: a start whose footprint circles lie on or beyond a bound (now or after the first step,
  /// coasting) is planned from the nearest lateral offset inside instead, up to this far; the
  /// trajectory then starts that far from the ego, which its controller closes. A few
  /// centimetres of tracking error against a bound the previous plan kept tight to made every
  /// replan infeasible (the first step's lateral state is fixed by the start). 0: never move it.
  double maxStartProjection = 0.1;
  double stopDeceleration = 3.0;  ///< m/s^2: at the horizon's end the ego must be able to
                                  ///< stop before the stop bound with this deceleration
  double weightJerk = 1.0;
  double weightAcceleration = 0.5;
  double weightLateralJerk = 2.0;
  double weightLateralAcceleration = 0.5;
  double weightSpeed = 1.0;
  double weightOffset = 1.0;    ///< deviation from the reference line
  double weightTerminalLateral = 2.0;  ///< lateral speed and acceleration at the end
  double weightGapSlack = 20.0;  ///< time gap shortfall (soft part of the leader distance)

  double tolerance = 3e-3;      ///< Ipopt `tol` and `compl_inf_tol` (optimality)
  double constraintTolerance = 1e-4;  ///< Ipopt `constr_viol_tol` (feasibility)
  int maxIterations = 300;
  double maxCpuTime = 1.0;      ///< s
  bool warmStart = true;        ///< reuse the previous solution (and multipliers)
  double warmStartMu = 1e-3;    ///< Ipopt `mu_init` of warm-started solves
  double warmStartPush = 1e-3;  ///< `warm_start_bound_push` and `..._mult_bound_push`
  int printLevel = 0;           ///< Ipopt console output
  std::string ipoptOutputFile;  ///< Ipopt's journal to this file, if set
  int ipoptOutputFileLevel = 5;
  /// Extra Ipopt options (e.g. the derivative checker in tests).
  std::vector<std::pair<std::string, std::string>> ipoptStringOptions;
  std::vector<std::pair<std::string, double>> ipoptNumericOptions;
  std::vector<std::pair<std::string, int>> ipoptIntegerOptions;
  /// Fault injection (failure_hook.hpp): empty, the default, is off.
  FailureHook failureHook;
};

enum class PlanStatus {
  kSuccess,         ///< Ipopt converged and the solution satisfies every constraint
  kInvalidInput,    ///< the problem is malformed (too short polylines, ...)
  kSolverFailed,    ///< Ipopt did not converge or reported infeasibility
  kConstraintViolated,  ///< Ipopt claimed success but the result violates a constraint
};

/// Result of one planning call. `trajectory` is set only on kSuccess: a failed solve never
/// hands out a trajectory.
struct PlanResult {
  PlanStatus status = PlanStatus::kSolverFailed;
  std::optional<Trajectory> trajectory;
  int ipoptStatus = 0;            ///< Ipopt's ApplicationReturnStatus as an integer
  std::string ipoptStatusName;    ///< e.g. "Solve_Succeeded", "Infeasible_Problem_Detected"
  std::string message;            ///< human-readable reason of a failure
  int iterations = -1;            ///< -1 when Ipopt gave no statistics
  double cost = 0.0;
  double maxConstraintViolation = 0.0;
  bool warmStarted = false;
  bool ok() const { return status == PlanStatus::kSuccess; }
};

std::string toString(PlanStatus status);

/// Keeps the Ipopt application and the previous solution between calls, so consecutive calls
/// warm-start. Not thread-safe; use one planner per thread.
class CorridorPlanner {
 public:
  explicit CorridorPlanner(VehicleParameters vehicle = {}, PlannerOptions options = {});
  ~CorridorPlanner();
  CorridorPlanner(CorridorPlanner&&) noexcept;
  CorridorPlanner& operator=(CorridorPlanner&&) noexcept;
  CorridorPlanner(const CorridorPlanner&) = delete;
  CorridorPlanner& operator=(const CorridorPlanner&) = delete;

  PlanResult plan(const CorridorProblem& problem);
  /// Forget the previous solution: the next call starts from the heuristic profile.
  void resetWarmStart();

  const VehicleParameters& vehicle() const;
  const PlannerOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace arbiter::planners
