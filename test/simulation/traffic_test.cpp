// Traffic's road users among themselves and with the ego (simulation/traffic.hpp).

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "arbiter/simulation/town.hpp"
#include "arbiter/simulation/traffic.hpp"

namespace arbiter::simulation {
namespace {

namespace geo = arbiter::geometry;

/// Where a vehicle lanelet's centre crosses the crosswalk's centre: the lanelet and the arc
/// length on it; nothing if none does.
std::optional<std::pair<geo::LaneletRef, double>> laneAcross(const geo::LaneletMap& map, const geo::Lanelet& crosswalk) {
  for (const auto& d : map.directedLanelets()) {
    if (!d.lanelet->vehicleAccess || d.centre.size() < 2) continue;
    for (double u = 0.0; u <= crosswalk.centre.length(); u += 0.25) {
      const auto p = d.centre.project(crosswalk.centre.pointAt(u));
      if (p.distance < 0.2 && p.s > 8.0 && p.s < d.centre.length() - 1.0) return std::make_pair(d.ref, p.s);
    }
  }
  return std::nullopt;
}

// An ego standing before a zebra crossing yields to the pedestrians there: they must cross. The
// pedestrians once waited for every vehicle near the crossing, the standing ego too, while the
// ego waited for them: the experiment drive stood 150 s at the first crosswalk (a deadlock).
TEST(simulation_Traffic, PedestriansCrossBeforeAStandingEgo) {
  const Town town = generateTown();
  const auto map = behaviors::DrivingMap::create(loadTown(town));
  int checked = 0;
  for (const auto& junction : town.info.intersections) {
    if (junction.signalized) continue;  // zebra crossings only: lights decide the others
    for (const Id id : junction.crosswalks) {
      const auto* crosswalk = map->map().lanelet(id);
      ASSERT_NE(crosswalk, nullptr);
      const auto across = laneAcross(map->map(), *crosswalk);
      if (!across) continue;
      const auto& lane = map->map().directedAt(across->first);
      // The ego stands with its front 1 m before the crossing's near edge (it is 4 m deep).
      const double sEgo = across->second - 2.0 - 1.0 - 2.4;
      if (sEgo < 0.0) continue;
      EgoView ego;
      ego.pose = {lane.centre.pointAt(sEgo), lane.centre.headingAt(sEgo)};
      ego.speed = 0.0;
      ego.ahead = {lane.ref};
      for (const auto& s : lane.successors) ego.ahead.push_back(s);
      TrafficParameters params;
      params.vehicles = 0;
      params.pedestrians = 60;
      Traffic traffic(map, params, 7);
      traffic.populate(ego);
      bool crossed = false;
      for (double t = 0.0; t < 60.0 && !crossed; t += 0.05) {
        traffic.step(t, 0.05, ego);
        for (const auto& o : traffic.objects()) {
          if (o.type != behaviors::ObjectType::Pedestrian || o.speed <= 0.0) continue;
          if (crosswalk->centre.project(o.pose.position).distance < 0.5 &&
              lane.centre.project(o.pose.position).distance < 1.5) {
            crossed = true;
          }
        }
      }
      EXPECT_TRUE(crossed) << "nobody crossed crosswalk " << id << " in 60 s before the standing ego";
      ++checked;
    }
  }
  EXPECT_GE(checked, 1) << "the town has no zebra crossing the test could stand before";
}

}  // namespace
}  // namespace arbiter::simulation
