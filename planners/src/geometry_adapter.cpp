#include "arbiter/planners/geometry_adapter.hpp"

namespace arbiter::planners {

namespace {

std::vector<Eigen::Vector2d> toPoints(const geometry::Polyline& line) {
  std::vector<Eigen::Vector2d> out;
  out.reserve(line.size());
  for (const auto& p : line.points()) out.emplace_back(p.x, p.y);
  return out;
}

}  // namespace

CorridorProblem toCorridorProblem(const geometry::Corridor& corridor, const EgoState& ego) {
  CorridorProblem problem;
  problem.leftBound = toPoints(corridor.left);
  problem.rightBound = toPoints(corridor.right);
  problem.reference = toPoints(corridor.reference);
  problem.speedObjective = corridor.speedLimits;
  // A corridor without per-vertex limits still plans (at the limit of its first lanelet).
  if (problem.speedObjective.size() != problem.reference.size()) {
    const double limit = problem.reference.empty() ? 0.0 : corridor.speedLimitAt(0.0);
    problem.speedObjective.assign(problem.reference.size(), limit);
  }
  problem.ego = ego;
  return problem;
}

ObjectPrediction toObjectPrediction(const geometry::PredictedObject& object, double egoTime) {
  ObjectPrediction out;
  out.id = std::to_string(object.id);
  out.length = object.length;
  out.width = object.width;
  for (const auto& s : object.prediction) {
    out.poses.push_back({s.t - egoTime, {s.pose.position.x, s.pose.position.y}, s.pose.yaw, s.speed});
  }
  return out;
}

}  // namespace arbiter::planners
