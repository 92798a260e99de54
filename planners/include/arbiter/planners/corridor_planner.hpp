#pragma once
// Optimizing corridor trajectory planner (Ipopt, exact first and second derivatives).
// The formulation is described in docs/planners.md.

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

/// Weights of the cost and settings of the solver.
struct PlannerOptions {
  int steps = 50;               ///< horizon steps (50 x 0.1 s = 5 s)
  double step_time = 0.1;       ///< s
  double time_gap = 1.5;        ///< s, to leaders
  double standstill_distance = 4.0;  ///< m, hard minimum distance to leaders
  double stop_margin = 0.5;     ///< m, ego front stays this far behind stop objects
  double footprint_margin = 0.05;  ///< m added to the circle radius (absorbs the
                                   ///< small-angle approximations of the Frenet model)
  double grid_spacing = 1.0;    ///< m, resampling of the reference line
  double frame_smoothing = 2.0;  ///< m, sigma of the Gaussian smoothing of the reference line
  double comfort_lateral_acceleration = 2.0;  ///< m/s^2, caps the speed objective in curves

  double stop_deceleration = 3.0;  ///< m/s^2: at the horizon's end the ego must be able to
                                   ///< stop before the stop bound with this deceleration
  double weight_jerk = 1.0;
  double weight_acceleration = 0.5;
  double weight_lateral_jerk = 2.0;
  double weight_lateral_acceleration = 0.5;
  double weight_speed = 1.0;
  double weight_offset = 1.0;   ///< deviation from the reference line
  double weight_terminal_lateral = 2.0;  ///< lateral speed and acceleration at the end
  double weight_gap_slack = 20.0;  ///< time gap shortfall (soft part of the leader distance)

  double tolerance = 3e-3;      ///< Ipopt `tol` and `compl_inf_tol` (optimality)
  double constraint_tolerance = 1e-4;  ///< Ipopt `constr_viol_tol` (feasibility)
  int max_iterations = 300;
  double max_cpu_time = 1.0;    ///< s
  bool warm_start = true;       ///< reuse the previous solution (and multipliers)
  double warm_start_mu = 1e-3;  ///< Ipopt `mu_init` of warm-started solves
  double warm_start_push = 1e-3;  ///< `warm_start_bound_push` and `..._mult_bound_push`
  int print_level = 0;          ///< Ipopt console output
  std::string ipopt_output_file;    ///< Ipopt's journal to this file, if set
  int ipopt_output_file_level = 5;
  /// Extra Ipopt options (e.g. the derivative checker in tests).
  std::vector<std::pair<std::string, std::string>> ipopt_string_options;
  std::vector<std::pair<std::string, double>> ipopt_numeric_options;
  std::vector<std::pair<std::string, int>> ipopt_integer_options;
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
  int ipopt_status = 0;           ///< Ipopt's ApplicationReturnStatus as an integer
  std::string ipopt_status_name;  ///< e.g. "Solve_Succeeded", "Infeasible_Problem_Detected"
  std::string message;            ///< human-readable reason of a failure
  int iterations = -1;            ///< -1 when Ipopt gave no statistics
  double cost = 0.0;
  double max_constraint_violation = 0.0;
  bool warm_started = false;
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
