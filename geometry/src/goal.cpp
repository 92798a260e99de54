// CommonRoad goal checks (commonroad.hpp: matchGoal), with set-based states judged by their sets.

#include <algorithm>
#include <cmath>
#include <numbers>

#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/locator.hpp"

namespace arbiter::geometry {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr int kCircleSides = 16;

/// A circle as a regular 16-gon: inside it (inscribed) or around it (circumscribed).
std::vector<Point2> circleRing(Point2 centre, double radius, bool around) {
  const double r = around ? radius / std::cos(std::numbers::pi / kCircleSides) : radius;
  std::vector<Point2> ring;
  for (int i = 0; i < kCircleSides; ++i) {
    const double a = kTwoPi * i / kCircleSides;
    ring.push_back(centre + Point2{r * std::cos(a), r * std::sin(a)});
  }
  return ring;
}

/// The outline of an absolute shape; circles as 16-gons around them (a set: covers it) or inside
/// them (a goal: inside it), so that containment of one ring in the other is conservative.
std::vector<Point2> ringOf(const Shape& shape, bool around) {
  switch (shape.kind) {
    case Shape::Kind::Rectangle: {
      const auto c = OrientedBox{shape.centre, shape.orientation, shape.length, shape.width}.corners();
      return {c.begin(), c.end()};
    }
    case Shape::Kind::Circle:
      return circleRing(shape.centre, shape.radius, around);
    case Shape::Kind::Polygon:
      return shape.vertices;
  }
  return {};
}

std::vector<Point2> laneletRing(const Lanelet& l) {
  std::vector<Point2> ring = l.left.points();
  ring.insert(ring.end(), l.right.points().rbegin(), l.right.points().rend());
  return removeConsecutiveDuplicates(ring);
}

/// Whether the angle lies in the interval modulo 2 pi.
bool angleIn(const Interval& goal, double angle) {
  if (goal.length() >= kTwoPi) return true;
  double a = angle;
  while (a < goal.min) a += kTwoPi;
  while (a >= goal.min + kTwoPi) a -= kTwoPi;
  return a <= goal.max;
}

bool angleIntervalIn(const Interval& goal, const Interval& set) {
  if (goal.length() >= kTwoPi) return true;
  if (set.length() > goal.length()) return false;
  double a = set.min;
  while (a < goal.min) a += kTwoPi;
  while (a >= goal.min + kTwoPi) a -= kTwoPi;
  return a + set.length() <= goal.max;
}

bool intervalIn(const Interval& goal, const Interval& set) { return set.min >= goal.min && set.max <= goal.max; }

/// Every goal region as a ring: the goal shapes (circles as the 16-gon inside them), then the
/// goal lanelets. For whole-set containment, where smaller is conservative.
std::vector<std::vector<Point2>> goalRings(const GoalState& goal, const LaneletMap& map) {
  std::vector<std::vector<Point2>> rings;
  for (const Shape& s : goal.areas) rings.push_back(ringOf(s, false));
  for (Id id : goal.lanelets) {
    if (const Lanelet* l = map.lanelet(id)) rings.push_back(laneletRing(*l));
  }
  return rings;
}

/// Whether a point lies in the goal's position (outline included), on the exact shapes.
bool pointInGoal(const GoalState& goal, const LaneletMap& map, Point2 p) {
  for (const Shape& s : goal.areas) {
    if (s.kind == Shape::Kind::Circle ? distance(s.centre, p) <= s.radius : polygonContains(ringOf(s, false), p)) return true;
  }
  for (Id id : goal.lanelets) {
    if (const Lanelet* l = map.lanelet(id); l != nullptr && polygonContains(laneletRing(*l), p)) return true;
  }
  return false;
}

/// A set ring lies inside a goal ring: its closed outline starts inside and crosses no edge of
/// the goal's outline (exact predicates).
bool ringInside(const std::vector<Point2>& goal, const std::vector<Point2>& set) {
  if (set.empty()) return false;
  std::vector<Point2> closed = set;
  closed.push_back(set.front());
  return polygonContainsPolyline(goal, closed);
}

}  // namespace

std::string toString(GoalMatch match) {
  switch (match) {
    case GoalMatch::No:
      return "no";
    case GoalMatch::CentreOnly:
      return "centre_only";
    case GoalMatch::Whole:
      return "whole";
  }
  return "no";
}

GoalMatch matchGoal(const GoalState& goal, const ObstacleState& state, const LaneletMap& map) {
  bool whole = true;
  if (goal.timeStep && !goal.timeStep->contains(state.timeStep)) return GoalMatch::No;
  if (goal.velocity) {
    if (!goal.velocity->contains(state.velocity)) return GoalMatch::No;
    if (state.velocitySet && !intervalIn(*goal.velocity, *state.velocitySet)) whole = false;
  }
  if (goal.orientation) {
    if (!angleIn(*goal.orientation, state.orientation)) return GoalMatch::No;
    if (state.orientationSet && !angleIntervalIn(*goal.orientation, *state.orientationSet)) whole = false;
  }
  if (!goal.areas.empty() || !goal.lanelets.empty()) {
    if (!pointInGoal(goal, map, state.position)) return GoalMatch::No;
    const auto rings = goalRings(goal, map);
    for (const Shape& part : state.positionSet) {
      const std::vector<Point2> set = ringOf(part, true);
      if (std::none_of(rings.begin(), rings.end(), [&](const auto& r) { return ringInside(r, set); })) whole = false;
    }
  }
  return whole ? GoalMatch::Whole : GoalMatch::CentreOnly;
}

GoalMatch matchGoal(const PlanningProblem& problem, const ObstacleState& state, const LaneletMap& map) {
  GoalMatch best = GoalMatch::No;
  for (const GoalState& goal : problem.goals) best = std::max(best, matchGoal(goal, state, map));
  return best;
}

}  // namespace arbiter::geometry
