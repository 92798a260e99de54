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
  if (s <= o.lead_in || o.radius <= 0.0) {
    return {{s, 0.0}, 0.0};
  }
  const double u = std::min(s - o.lead_in, o.arc_length);
  const double phi = u / o.radius;
  Pose pose{{o.lead_in + o.radius * std::sin(phi), o.radius * (1.0 - std::cos(phi))}, phi};
  if (s > o.lead_in + o.arc_length) {
    const double w = s - o.lead_in - o.arc_length;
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
  const double total = o.lead_in + (o.radius > 0.0 ? o.arc_length : 0.0) + o.lead_out;
  const double step = 2.0;  // vertex spacing as in lanelet maps
  const double half = 0.5 * o.lane_width;
  const double leftEdge = o.corridor_width > 0.0 ? 0.5 * o.corridor_width
                          : o.corridor_all_lanes ? half + o.lane_width * (o.lanes - 1)
                                                 : half;
  const double rightEdge = o.corridor_width > 0.0 ? -0.5 * o.corridor_width : -half;
  for (double s = 0.0; s <= total + 1e-9; s += step) {
    problem.reference.push_back(offsetAt(o, s, 0.0));
    problem.left_bound.push_back(offsetAt(o, s, leftEdge));
    problem.right_bound.push_back(offsetAt(o, s, rightEdge));
    problem.speed_objective.push_back(o.speed_limit);
  }
  for (int line = 0; line <= o.lanes; ++line) {
    std::vector<Eigen::Vector2d> marking;
    for (double s = 0.0; s <= total + 1e-9; s += step) {
      marking.push_back(offsetAt(o, s, -half + o.lane_width * line));
    }
    out.lane_markings.push_back(std::move(marking));
  }
  const double egoS = 10.0;
  const Pose ego = centreAt(o, egoS);
  problem.ego.position = offsetAt(o, egoS, o.ego_offset);
  problem.ego.heading = ego.heading;
  problem.ego.speed = o.ego_speed;
  problem.ego.curvature = (o.radius > 0.0 && egoS > o.lead_in) ? 1.0 / o.radius : 0.0;
  if (o.leader) {
    ObjectPrediction leader;
    leader.id = "leader";
    // Prediction at constant speed along the lane, 0.1 s apart over 6 s.
    for (int k = 0; k <= 60; ++k) {
      const double t = 0.1 * k;
      const double s = egoS + o.leader_gap + o.leader_speed * t;
      const Pose pose = centreAt(o, s);
      leader.poses.push_back({t, pose.p, pose.heading, o.leader_speed});
    }
    problem.leaders.push_back(std::move(leader));
  }
  if (o.stop_at >= 0.0) {
    const Pose stop = centreAt(o, egoS + o.stop_at);
    problem.stops.push_back({"stop", stop.p, stop.heading});
  }
  return out;
}

RoadScenarioOptions curvedTwoLaneWithLeader() {
  RoadScenarioOptions o;
  o.radius = 120.0;
  o.arc_length = 160.0;
  o.lanes = 2;
  o.leader = true;
  o.leader_gap = 35.0;
  o.leader_speed = 30.0 / 3.6;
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
