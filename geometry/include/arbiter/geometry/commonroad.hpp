#pragma once
// CommonRoad XML scenarios, formats 2018b and 2020a: the lanelet network (bounds, adjacency,
// predecessors/successors, line markings, traffic signs and lights), static and dynamic
// obstacles with their shapes and recorded trajectories, and the planning problems (initial
// state, goal region). 2018b writes obstacles as <obstacle> with a <role>; 2020a as
// <dynamicObstacle>/<staticObstacle>. Consecutive duplicate bound points are removed.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/map.hpp"

namespace arbiter::geometry {

struct Shape {
  enum class Kind { Rectangle, Circle, Polygon };
  Kind kind = Kind::Rectangle;
  double length = 0.0;  ///< rectangle
  double width = 0.0;   ///< rectangle
  double radius = 0.0;  ///< circle
  Point2 centre;        ///< rectangle and circle, relative to the state position for obstacles
  double orientation = 0.0;
  std::vector<Point2> vertices;  ///< polygon
};

/// A recorded or initial state; time is in time steps as in the file (seconds = step * dt).
struct ObstacleState {
  int timeStep = 0;
  Point2 position;
  double orientation = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
};

struct Obstacle {
  Id id = 0;
  bool dynamic = true;
  std::string type;  ///< car, truck, pedestrian, parkedVehicle, ...
  Shape shape;
  ObstacleState initial;
  std::vector<ObstacleState> trajectory;  ///< recorded states after the initial one
};

struct GoalState {
  std::optional<Interval> timeStep;
  std::optional<Interval> velocity;
  std::optional<Interval> orientation;
  std::vector<Shape> areas;     ///< goal position as shapes
  std::vector<Id> lanelets;     ///< goal position as lanelets
};

struct PlanningProblem {
  Id id = 0;
  ObstacleState initial;
  std::vector<GoalState> goals;
};

struct Scenario {
  std::string file;
  std::string version;      ///< "2018b" or "2020a"
  std::string benchmarkId;
  double timeStep = 0.1;    ///< seconds
  LaneletMap map;
  std::vector<Obstacle> obstacles;
  std::vector<PlanningProblem> planningProblems;
  std::vector<LoadIssue> issues;  ///< warnings (and skipped errors when not strict)
};

Scenario loadCommonRoad(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace arbiter::geometry
