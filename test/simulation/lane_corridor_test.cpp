// The town's lane corridors hold an ego driving on its lane's centre line: every FollowEgoLane
// corridor on the experiment route (its path and the lanes beside it) admits the planner's covering circles of an ego centred on
// the lane (a closed-loop drive found A westbound at x = 519 m rejecting such an ego by 0.31 m).

#include <gtest/gtest.h>

#include <cmath>

#include "arbiter/behaviors/parameters.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/simulation/town.hpp"

namespace arbiter::simulation {
namespace {

TEST(TownCorridors, FollowLaneCorridorsAdmitAnEgoOnTheLaneCentre) {
  const Town town = generateTown();
  const auto map = behaviors::DrivingMap::create(loadTown(town));
  const auto route = townRoute(map->routing(), town.info.experiment);
  ASSERT_TRUE(route);
  const behaviors::Vehicle vehicle;
  const auto& v = vehicle.limits;
  const double segment = v.length / v.coveringCircles;
  const double radius = std::hypot(0.5 * segment, 0.5 * v.width);
  const behaviors::Parameters params;
  int checked = 0;
  for (const auto& step : route->lanelets()) {  // the path and the lanes beside it
    const auto& d = map->map().directedAt(step.lanelet);
    if (d.centre.length() < 12.0) continue;  // junction connectors are checked by their approaches
    for (double s = 0.5 * v.length + 0.5; s < d.centre.length() - 0.5 * v.length - 0.5; s += 4.0) {
      geometry::CorridorOptions o;
      o.maxLength = params.follow.corridorLength;
      o.from = d.centre.pointAt(s);
      o.behind = params.follow.corridorBehind;
      const auto corridor = geometry::followLaneCorridor(map->map(), *route, step.lanelet, o);
      ASSERT_TRUE(corridor) << "lanelet " << step.lanelet.id << " at s " << s;
      const double yaw = d.centre.headingAt(s);
      double worst = 0.0;
      for (int k = 0; k < v.coveringCircles; ++k) {
        const double offset = -0.5 * v.length + segment * (k + 0.5);
        const Point2 c = d.centre.pointAt(s) + Point2{std::cos(yaw), std::sin(yaw)} * offset;
        const auto p = corridor->reference.project(c);
        const auto [left, right] = corridor->lateralLimitsAt(p.s);
        worst = std::max({worst, p.lateral + radius - left, right - (p.lateral - radius)});
      }
      EXPECT_LE(worst, 0.05) << "lanelet " << step.lanelet.id << " at s " << s << " of " << d.centre.length()
                             << ", centre (" << d.centre.pointAt(s).x << ", " << d.centre.pointAt(s).y << ")";
      ++checked;
    }
  }
  EXPECT_GT(checked, 500);
}

}  // namespace
}  // namespace arbiter::simulation
