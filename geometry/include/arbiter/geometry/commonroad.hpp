#pragma once
// CommonRoad XML scenarios, formats 2018b and 2020a: the lanelet network (bounds, adjacency,
// predecessors/successors, line markings, traffic signs and lights), static and dynamic
// obstacles with their shapes and recorded trajectories, and the planning problems (initial
// state, goal region). 2018b writes obstacles as <obstacle> with a <role>; 2020a as
// <dynamicObstacle>/<staticObstacle>. Consecutive duplicate bound points are removed. States may
// be set-based (a position set, value intervals): their centre is the value, the set is kept.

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

/// Area and centroid of a shape in its own frame (rectangles and circles: their centre;
/// polygons: the centroid of their area, or of their vertices if the area is zero).
double area(const Shape& shape);
Point2 centroid(const Shape& shape);

/// A recorded or initial state; time is in time steps as in the file (seconds = step * dt).
/// Set-based states (CommonRoad 2018b and 2020a allow a position as rectangles, circles or
/// polygons, and an orientation, velocity or acceleration as an interval): the value is the
/// set's centre (the area-weighted centroid of the shapes, the interval's middle) and the set
/// is kept beside it as the state's uncertainty.
struct ObstacleState {
  int timeStep = 0;
  Point2 position;
  double orientation = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  std::vector<Shape> positionSet;  ///< absolute shapes; empty for an exact position
  std::optional<Interval> orientationSet;
  std::optional<Interval> velocitySet;
  std::optional<Interval> accelerationSet;
  bool exact() const {
    return positionSet.empty() && !orientationSet && !velocitySet && !accelerationSet;
  }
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

/// How a state meets a goal state, by CommonRoad's goal semantics: every property the goal gives
/// must hold — the time step in its interval, the velocity in its interval, the orientation in its
/// interval (modulo 2 pi), the position in one of its shapes or goal lanelets (outline included);
/// a property the goal leaves out holds. A set-based state is judged by its sets too:
/// - `Whole`: the state's whole set meets the goal (for an exact state: the state meets it);
/// - `CentreOnly`: the state's value (the set's centre) meets it, but not provably the whole set;
/// - `No`: the value does not meet it (parts of the set still may).
/// "Whole" is conservative: a position set must lie inside one goal shape or one goal lanelet
/// (circles taken as the 16-gon around them; goal circles as the 16-gon inside them).
enum class GoalMatch { No, CentreOnly, Whole };
GoalMatch matchGoal(const GoalState& goal, const ObstacleState& state, const LaneletMap& map);
/// The best match over the planning problem's goal states (CommonRoad: any one of them).
GoalMatch matchGoal(const PlanningProblem& problem, const ObstacleState& state, const LaneletMap& map);
std::string toString(GoalMatch match);

}  // namespace arbiter::geometry
