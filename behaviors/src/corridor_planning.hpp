#pragma once
// Internal: turns a corridor command into a trajectory with the Ipopt corridor planner (one
// planner per behavior, so each keeps its own warm start), and reuses the previous trajectory
// while it is still valid (Parameters::replanPeriod).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"
#include "arbiter/planners/corridor_planner.hpp"

namespace arbiter::behaviors::detail {

/// How far (m) the ego's footprint (the planner's covering circles) sticks out of the corridor's
/// bounds now; 0 or less when it is inside.
double outsideCorridor(const Environment& env, const geometry::Corridor& corridor);
/// The same for the ego's footprint at `pose`.
double outsideCorridor(const Environment& env, const geometry::Pose2& pose, const geometry::Corridor& corridor);

class CorridorPlanning {
 public:
  CorridorPlanning(planners::PlannerOptions options, double replanPeriod)
      : options_(std::move(options)), replanPeriod_(replanPeriod) {}

  /// Fills command.trajectory and command.plan from command.corridor (objects with the leader
  /// roles become the planner's leaders, the virtual stops its stops). Never throws for a
  /// planner failure: the command then has no trajectory and plan.message says why (the
  /// verifier rejects it with that reason).
  void plan(const Environment& env, Command& command);
  void forget();

 private:
  struct Previous {
    planners::Trajectory trajectory;
    std::vector<LaneletRef> lanelets;
    std::vector<LaneletRef> targetLanelets;
    std::vector<Id> leaders;
    std::vector<std::string> stops;
    std::optional<double> speedCap;
    double time = 0.0;
  };
  bool reusable(const Environment& env, const Command& command, const std::vector<Id>& leaders,
                const std::vector<std::string>& stops) const;

  planners::PlannerOptions options_;
  double replanPeriod_ = 0.0;
  std::unique_ptr<planners::CorridorPlanner> planner_;
  planners::VehicleParameters plannerVehicle_;
  std::optional<Previous> previous_;
};

}  // namespace arbiter::behaviors::detail
