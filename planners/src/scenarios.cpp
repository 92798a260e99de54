#include "arbiter/planners/scenarios.hpp"

#include <cmath>

namespace arbiter::planners {

namespace {

// Centre line of the rightmost lane: straight, arc, straight; returns position and heading.
struct Pose {
  Eigen::Vector2d p;
  double heading;
};

Pose centreAt(const RoadScenarioOptions& o, double s) {
  if (s <= o.leadIn || o.radius <= 0.0) {
    return {{s, 0.0}, 0.0};
  }
  const double u = std::min(s - o.leadIn, o.arcLength);
  const double phi = u / o.radius;
  Pose pose{{o.leadIn + o.radius * std::sin(phi), o.radius * (1.0 - std::cos(phi))}, phi};
  if (s > o.leadIn + o.arcLength) {
    const double w = s - o.leadIn - o.arcLength;
    pose.p += w * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  return pose;
}

Eigen::Vector2d offsetAt(const RoadScenarioOptions& o, double s, double d) {
  const Pose c = centreAt(o, s);
  return c.p + d * Eigen::Vector2d(-std::sin(c.heading), std::cos(c.heading));
}

}  // namespace

RoadScenario makeRoadScenario(const RoadScenarioOptions& o) {
  RoadScenario out;
  auto& problem = out.problem;
  const double total = o.leadIn + (o.radius > 0.0 ? o.arcLength : 0.0) + o.leadOut;
  const double step = 2.0;  // vertex spacing as in lanelet maps
  const double half = 0.5 * o.laneWidth;
  const double leftEdge = o.corridorWidth > 0.0 ? 0.5 * o.corridorWidth
                          : o.corridorAllLanes ? half + o.laneWidth * (o.lanes - 1)
                                               : half;
  const double rightEdge = o.corridorWidth > 0.0 ? -0.5 * o.corridorWidth : -half;
  for (double s = 0.0; s <= total + 1e-9; s += step) {
    problem.reference.push_back(offsetAt(o, s, 0.0));
    problem.leftBound.push_back(offsetAt(o, s, leftEdge));
    problem.rightBound.push_back(offsetAt(o, s, rightEdge));
    problem.speedObjective.push_back(o.speedLimit);
  }
  for (int line = 0; line <= o.lanes; ++line) {
    std::vector<Eigen::Vector2d> marking;
    for (double s = 0.0; s <= total + 1e-9; s += step) {
      marking.push_back(offsetAt(o, s, -half + o.laneWidth * line));
    }
    out.laneMarkings.push_back(std::move(marking));
  }
  const double egoS = 10.0;
  const Pose ego = centreAt(o, egoS);
  problem.ego.position = offsetAt(o, egoS, o.egoOffset);
  problem.ego.heading = ego.heading;
  problem.ego.speed = o.egoSpeed;
  problem.ego.curvature = (o.radius > 0.0 && egoS > o.leadIn) ? 1.0 / o.radius : 0.0;
  if (o.leader) {
    ObjectPrediction leader;
    leader.id = "leader";
    // Prediction at constant speed along the lane, 0.1 s apart over 6 s.
    for (int k = 0; k <= 60; ++k) {
      const double t = 0.1 * k;
      const double s = egoS + o.leaderGap + o.leaderSpeed * t;
      const Pose pose = centreAt(o, s);
      leader.poses.push_back({t, pose.p, pose.heading, o.leaderSpeed});
    }
    problem.leaders.push_back(std::move(leader));
  }
  if (o.stopAt >= 0.0) {
    const Pose stop = centreAt(o, egoS + o.stopAt);
    problem.stops.push_back({"stop", stop.p, stop.heading});
  }
  return out;
}

RoadScenarioOptions curvedTwoLaneWithLeader() {
  RoadScenarioOptions o;
  o.radius = 120.0;
  o.arcLength = 160.0;
  o.lanes = 2;
  o.leader = true;
  o.leaderGap = 35.0;
  o.leaderSpeed = 30.0 / 3.6;
  return o;
}

void advanceScenario(CorridorProblem& problem, const EgoState& ego) {
  const double dt = ego.time - problem.ego.time;
  problem.ego = ego;
  for (auto& leader : problem.leaders) {
    for (auto& pose : leader.poses) {
      pose.time -= dt;  // predictions are relative to the ego's time
    }
  }
}

}  // namespace arbiter::planners
