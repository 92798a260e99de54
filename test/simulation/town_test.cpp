// The embedded town (simulation/town.hpp): it is a real Lanelet2 map that the project's loader
// reads without a single warning, it holds what issue #13 lists, and its routes and point E are
// what the experiment needs.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/osm.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/simulation/town.hpp"

namespace arbiter::simulation {
namespace {

namespace geo = arbiter::geometry;

class simulation_Town : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    town_ = new Town(generateTown());
    map_ = new geo::LaneletMap(loadTown(*town_));
    graph_ = new geo::RoutingGraph(*map_);
    locator_ = new geo::LaneletLocator(*map_);
  }
  static void TearDownTestSuite() {
    delete locator_;
    delete graph_;
    delete map_;
    delete town_;
  }
  static const TownInfo& info() { return town_->info; }
  static const geo::LaneletMap& map() { return *map_; }

  static Town* town_;
  static geo::LaneletMap* map_;
  static geo::RoutingGraph* graph_;
  static geo::LaneletLocator* locator_;
};
Town* simulation_Town::town_ = nullptr;
geo::LaneletMap* simulation_Town::map_ = nullptr;
geo::RoutingGraph* simulation_Town::graph_ = nullptr;
geo::LaneletLocator* simulation_Town::locator_ = nullptr;

TEST_F(simulation_Town, LoadsStrictlyWithoutErrorsOrWarnings) {
  std::vector<geo::LoadIssue> issues;
  const auto file = geo::osm::parseString(town_->osm, "town.osm", issues);
  EXPECT_TRUE(issues.empty());
  const auto projector = townProjector();
  const auto result = geo::buildLanelet2Map(file, *projector, geo::LoadOptions{}, issues);
  for (const auto& issue : result.issues) ADD_FAILURE() << issue.describe();
  EXPECT_GT(result.map.lanelets().size(), 500u);
  // Every polygon is simple: no lanelet crosses itself.
  for (const auto& l : map().lanelets()) EXPECT_TRUE(locator_->isSimple(l.id)) << "lanelet " << l.id;
}

TEST_F(simulation_Town, GenerationIsDeterministic) { EXPECT_EQ(generateTown().osm, town_->osm); }

TEST_F(simulation_Town, CoordinatesAreLatLonAroundTheOrigin) {
  // The file holds WGS84 coordinates (Karlsruhe), not metres.
  const auto lat = town_->osm.find("lat='49.0");
  const auto lon = town_->osm.find("lon='8.3");
  EXPECT_NE(lat, std::string::npos);
  EXPECT_NE(lon, std::string::npos);
}

TEST_F(simulation_Town, HasTwelveIntersectionsWithRightOfWayAndSomeWithLights) {
  int withRightOfWay = 0, signalized = 0, withCrosswalk = 0;
  for (const auto& x : info().intersections) {
    if (!x.rightOfWay.empty()) ++withRightOfWay;
    if (!x.trafficLights.empty()) ++signalized;
    if (!x.crosswalks.empty()) ++withCrosswalk;
    for (const Id id : x.rightOfWay) {
      const auto* e = map().regulatoryElement(id);
      ASSERT_NE(e, nullptr);
      EXPECT_EQ(e->kind, geo::RegulatoryElement::Kind::RightOfWay);
      EXPECT_FALSE(e->members.at("right_of_way").empty());
      EXPECT_FALSE(e->members.at("yield").empty());
      for (const char* role : {"right_of_way", "yield"}) {
        for (const Id l : e->members.at(role)) {
          ASSERT_NE(map().lanelet(l), nullptr) << "element " << id << " " << role << " " << l;
          // The lanelet refers back to its element, as Lanelet2 needs it.
          const auto& regs = map().lanelet(l)->regulatoryElements;
          EXPECT_NE(std::find(regs.begin(), regs.end(), id), regs.end());
        }
      }
      if (e->members.count("ref_line")) {
        EXPECT_EQ(map().lineString(e->members.at("ref_line").front())->type, "stop_line");
      }
    }
    for (const Id id : x.trafficLights) {
      const auto* e = map().regulatoryElement(id);
      ASSERT_NE(e, nullptr);
      EXPECT_EQ(e->kind, geo::RegulatoryElement::Kind::TrafficLight);
      EXPECT_EQ(map().lineString(e->members.at("refers").front())->type, "traffic_light");
      EXPECT_EQ(map().lineString(e->members.at("ref_line").front())->type, "stop_line");
    }
  }
  EXPECT_GE(withRightOfWay, 12);
  EXPECT_GE(signalized, 3);
  EXPECT_GE(withCrosswalk, 3);
  // Minor approaches stop at a line: at least one element per unsignalized junction has one.
  int withStopLine = 0;
  for (const auto& x : info().intersections) {
    for (const Id id : x.rightOfWay) {
      if (map().regulatoryElement(id)->members.count("ref_line")) {
        ++withStopLine;
        break;
      }
    }
  }
  EXPECT_GE(withStopLine, 12);
}

TEST_F(simulation_Town, HasSpeedLimitsOf30And50And60) {
  std::set<int> limits;
  for (const auto& l : map().lanelets()) {
    if (l.vehicleAccess) limits.insert(static_cast<int>(std::lround(l.speedLimit * 3.6)));
  }
  for (const int kmh : {30, 50, 60}) EXPECT_TRUE(limits.count(kmh)) << kmh << " km/h";
}

TEST_F(simulation_Town, HasCrosswalkLanelets) {
  EXPECT_GE(info().crosswalks.size(), 5u);
  for (const Id id : info().crosswalks) {
    const auto* l = map().lanelet(id);
    ASSERT_NE(l, nullptr);
    EXPECT_EQ(l->subtype, "crosswalk");
    EXPECT_FALSE(l->vehicleAccess);
    EXPECT_FALSE(l->oneWay);
  }
}

TEST_F(simulation_Town, ParkingLotsTouchTheRoadSoThatACarCanDriveOut) {
  ASSERT_EQ(info().parkingAreas.size(), 3u);
  for (const auto& spot : info().parkingSpots) {
    const auto* area = map().area(spot.area);
    ASSERT_NE(area, nullptr);
    EXPECT_EQ(area->subtype, "parking");
    // The spot lies in its lot.
    const auto inside = locator_->areasContaining(spot.pose.position);
    EXPECT_NE(std::find(inside.begin(), inside.end(), spot.area), inside.end()) << spot.lot;
    // The lot's edge is the low kerb of a vehicle lanelet: a point just across it is on the road.
    bool sharesKerb = false;
    for (const auto& l : map().lanelets()) {
      if (!l.vehicleAccess) continue;
      const auto* kerb = map().lineString(l.rightBoundId);
      if (kerb == nullptr || kerb->type != "curbstone" || kerb->subtype != "low") continue;
      const auto& ring = area->outer.front().points();
      const geo::Point2 mid = geo::lerp(kerb->polyline.front(), kerb->polyline.back(), 0.5);
      for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
        const geo::Polyline edge({ring[i], ring[i + 1]});
        if (edge.project(mid).distance < 1e-3) sharesKerb = true;
      }
    }
    EXPECT_TRUE(sharesKerb) << spot.lot;
  }
}

TEST_F(simulation_Town, HasARoundaboutWhoseRingIsACycle) {
  const auto& ring = info().roundabout;
  ASSERT_GE(ring.size(), 4u);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const auto& succ = map().directedAt({ring[i], false}).successors;
    const Id next = ring[(i + 1) % ring.size()];
    EXPECT_NE(std::find_if(succ.begin(), succ.end(), [&](const geo::LaneletRef& r) { return r.id == next; }), succ.end());
  }
  EXPECT_EQ(info().roundaboutRightOfWay.size(), 3u);  // one per entering arm
}

TEST_F(simulation_Town, HasAHighwayWithTwoLanesAndRamps) {
  ASSERT_FALSE(info().onRamp.empty());
  ASSERT_FALSE(info().exitRamp.empty());
  for (const Id id : info().onRamp) {
    const auto* l = map().lanelet(id);
    EXPECT_EQ(l->subtype, "highway");
    EXPECT_EQ(l->attributes.at("ramp"), "on");
  }
  for (const Id id : info().exitRamp) EXPECT_EQ(map().lanelet(id)->attributes.at("ramp"), "off");
  // A highway lane beside the merge: a same-direction neighbour, lane changes allowed.
  const auto& d = map().directedAt({info().place("highway east lane 0 at the merge"), false});
  EXPECT_EQ(d.lanelet->subtype, "highway");
  ASSERT_TRUE(d.leftNeighbour);
  EXPECT_TRUE(d.leftNeighbour->sameDirection);
  EXPECT_TRUE(d.leftNeighbour->laneChangeAllowed);
  EXPECT_EQ(map().lanelet(d.leftNeighbour->lanelet.id)->subtype, "highway");
}

TEST_F(simulation_Town, DefaultRoutesLoopFromTheLotBackToIt) {
  const auto experiment = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(experiment);
  EXPECT_NEAR(experiment->length(), 5700.0, 200.0);  // PAPER.md: 5.7 km
  const auto full = townRoute(*graph_, info().full);
  ASSERT_TRUE(full);
  EXPECT_GT(full->length(), experiment->length());
  for (const auto* route : {&*experiment, &*full}) {
    // Ends beside the lot P1: the goal lanelet's end is within ParkNearGoal's reach (40 m).
    const auto& goal = map().directedAt(route->goal());
    EXPECT_LT(geo::distance(goal.centre.back(), info().experiment.parking.pose.position), 40.0);
    // Two in a row on W (right after a turn, before the next one) and one at point E.
    EXPECT_GE(route->laneChanges(), 3);
  }
  // Only the full route takes the highway, from the on-ramp to the exit.
  auto uses = [](const geo::Route& r, Id id) {
    return std::any_of(r.path().begin(), r.path().end(), [&](const geo::Route::Step& s) { return s.lanelet.id == id; });
  };
  EXPECT_TRUE(uses(*full, info().onRamp.front()));
  EXPECT_TRUE(uses(*full, info().exitRamp.back()));
  EXPECT_FALSE(uses(*experiment, info().onRamp.front()));
  int highwaySteps = 0;
  for (const auto& s : full->path()) highwaySteps += map().lanelet(s.lanelet.id)->subtype == "highway" ? 1 : 0;
  EXPECT_GE(highwaySteps, 8);
  // The experiment passes at least twelve intersections and the roundabout.
  std::set<std::string> passed;
  for (const auto& s : experiment->path()) {
    for (const auto& x : info().intersections) {
      if (std::find(x.lanelets.begin(), x.lanelets.end(), s.lanelet.id) != x.lanelets.end()) passed.insert(x.name);
    }
  }
  EXPECT_GE(passed.size(), 12u);
  EXPECT_TRUE(std::any_of(info().roundabout.begin(), info().roundabout.end(), [&](Id id) { return uses(*experiment, id); }));
}

TEST_F(simulation_Town, LaneChangesAreAllowedWhereTheRouteNeedsThem) {
  for (const auto* r : {&info().experiment, &info().full}) {
    const auto route = townRoute(*graph_, *r);
    ASSERT_TRUE(route);
    // Each lane change of the path crosses a dashed line between same-direction lanes.
    const auto& path = route->path();
    for (std::size_t i = 1; i < path.size(); ++i) {
      if (path[i].via == geo::Maneuver::Follow) continue;
      const auto& from = map().directedAt(path[i - 1].lanelet);
      const auto& n = path[i].via == geo::Maneuver::LaneChangeLeft ? from.leftNeighbour : from.rightNeighbour;
      ASSERT_TRUE(n);
      EXPECT_TRUE(n->sameDirection && n->laneChangeAllowed);
      const auto& l = *from.lanelet;
      const Id bound = path[i].via == geo::Maneuver::LaneChangeLeft ? l.leftBoundId : l.rightBoundId;
      EXPECT_EQ(map().lineString(bound)->subtype, "dashed") << "lanelet " << l.id;
    }
    // Wherever the route still needs a lane change, a lanelet ahead on the ego's lane allows it:
    // FollowEgoLane's corridor from there ends where the change is still possible, never at a
    // dead end that needs one.
    for (const auto& rl : route->lanelets()) {
      if (rl.laneChangesNeeded == 0) continue;
      geo::CorridorOptions unlimited;
      unlimited.maxLength = 1e5;
      const auto c = geo::followLaneCorridor(map(), *route, rl.lanelet, unlimited);
      ASSERT_TRUE(c);
      const auto& last = map().directedAt(c->lanelets.back());
      bool reduces = false;
      for (const auto& n : {last.leftNeighbour, last.rightNeighbour}) {
        if (n && n->sameDirection && n->laneChangeAllowed) {
          const auto there = route->laneChangesNeeded(n->lanelet);
          reduces = reduces || (there && *there < rl.laneChangesNeeded);
        }
      }
      EXPECT_TRUE(reduces) << r->name << ": lanelet " << rl.lanelet.id;
    }
  }
}

TEST_F(simulation_Town, FollowLaneCorridorFarBeforeTheNeededChangeIsNotCut) {
  // At the start the route needs four lane changes, all of them on W and B after turns more than
  // 250 m ahead: no lanelet within reach can make one, so the corridor runs its full length
  // (a bug in geometry's routeLane cut it to two lanelets, 108 m, ending before the junction).
  const auto route = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(route);
  const geo::LaneletRef start = route->start();
  ASSERT_GT(*route->laneChangesNeeded(start), 0);
  geo::CorridorOptions options;
  options.maxLength = 250.0;
  options.from = info().experiment.start.position;
  const auto c = geo::followLaneCorridor(map(), *route, start, options);
  ASSERT_TRUE(c);
  EXPECT_GE(c->length(), 250.0);
}

TEST_F(simulation_Town, TwoTurnsInARowNeedTwoLaneChangesInARow) {
  // Right onto W (lane 0), then left at C from lane 2: two changes to the left right after a turn.
  const auto route = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(route);
  const geo::LaneletRef w{info().place("W north lane 0 after the right turn"), false};  // past the solid start
  ASSERT_TRUE(route->contains(w));
  const auto here = *route->laneChangesNeeded(w);
  const auto& d = map().directedAt(w);
  ASSERT_TRUE(d.leftNeighbour && d.leftNeighbour->laneChangeAllowed);
  EXPECT_EQ(route->laneChangesNeeded(d.leftNeighbour->lanelet), here - 1);
  const auto& middle = map().directedAt(d.leftNeighbour->lanelet);
  ASSERT_TRUE(middle.leftNeighbour && middle.leftNeighbour->laneChangeAllowed);
  EXPECT_EQ(route->laneChangesNeeded(middle.leftNeighbour->lanelet), here - 2);
}

// The corridors of point E, measured as the behaviors build them: from the ego's position, 250 m
// long at most (behaviors::LaneFollowParameters), ChangeLaneRight's ego lane cut after 80 m.
geo::CorridorOptions pointEOptions(const PointE& e) {
  geo::CorridorOptions options;
  options.maxLength = 250.0;
  options.from = e.pose.position;
  options.behind = 10.0;
  return options;
}
double aheadOf(const geo::Corridor& c, const Pose2& pose) { return c.length() - c.reference.project(pose.position).s; }

TEST_F(simulation_Town, PointEHasThePapersCorridorLengths) {
  // PAPER.md: J_FollowEgoLane = -25.0 + 1 * 10.0, J_ChangeLaneRight = -33.4 + 0 * 10.0 + 5.0.
  const auto route = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(route);
  const auto& e = info().pointE;
  const geo::LaneletRef ego{e.lanelet, false};
  ASSERT_TRUE(route->contains(ego));
  // The ego is on the left one of two lanes and the route needs it on the right one.
  const auto& d = map().directedAt(ego);
  EXPECT_FALSE(d.leftNeighbour && d.leftNeighbour->sameDirection);
  ASSERT_TRUE(d.rightNeighbour && d.rightNeighbour->sameDirection && d.rightNeighbour->laneChangeAllowed);
  const auto& right = map().directedAt(d.rightNeighbour->lanelet);
  EXPECT_FALSE(right.rightNeighbour && right.rightNeighbour->sameDirection);
  EXPECT_EQ(route->laneChangesNeeded(ego), 1);
  EXPECT_EQ(route->laneChangesNeeded(right.ref), 0);
  // The ego pose lies on the lanelet, heading along it.
  EXPECT_EQ(locator_->locate(e.pose, &*route), ego);

  const auto options = pointEOptions(e);
  const auto follow = geo::followLaneCorridor(map(), *route, ego, options);
  ASSERT_TRUE(follow);
  EXPECT_NEAR(aheadOf(*follow, e.pose), e.followLaneLength, 0.05);
  EXPECT_EQ(follow->laneChangesNeeded, 1);
  const auto change = geo::laneChangeCorridor(map(), *route, ego, geo::Side::Right, 80.0, options);
  ASSERT_TRUE(change);
  EXPECT_NEAR(aheadOf(*change, e.pose), e.changeLaneRightLength, 0.05);
  EXPECT_EQ(change->laneChangesNeeded, 0);
  // Its end is the route's goal, not the corridors' length limit.
  EXPECT_EQ(change->targetLanelets.back().id, route->goal().id);
  EXPECT_LT(change->length(), options.maxLength);
}

TEST_F(simulation_Town, PointEIsWhereChangeLaneRightFirstBecomesApplicable) {
  // From the left turn onto B up to E's lanelet a solid line keeps the ego on the left lane, so
  // the cost arbitrator first weighs both corridors at E (with the paper's lengths).
  const auto route = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(route);
  geo::LaneletRef ref{info().pointE.lanelet, false};
  int before = 0;
  for (;;) {
    const auto& preds = map().directedAt(ref).predecessors;
    const auto on =
        std::find_if(preds.begin(), preds.end(), [&](const geo::LaneletRef& p) { return route->contains(p); });
    ASSERT_NE(on, preds.end());
    ref = *on;
    const auto& p = map().directedAt(ref);
    if (p.lanelet->attributes.count("turn_direction")) {
      EXPECT_EQ(p.lanelet->attributes.at("turn_direction"), "left");
      break;
    }
    ++before;
    EXPECT_EQ(route->laneChangesNeeded(ref), 1);
    ASSERT_TRUE(p.rightNeighbour && p.rightNeighbour->sameDirection);
    EXPECT_FALSE(p.rightNeighbour->laneChangeAllowed) << "lanelet " << ref.id;
  }
  EXPECT_GE(before, 1);
}

TEST_F(simulation_Town, PointEsChangeLaneRightCorridorRunsThroughTheRightTurn) {
  // The curve is what makes ChangeLaneRight's expected speed lower than on a straight road.
  const auto route = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(route);
  const auto& e = info().pointE;
  const auto change =
      geo::laneChangeCorridor(map(), *route, {e.lanelet, false}, geo::Side::Right, 80.0, pointEOptions(e));
  ASSERT_TRUE(change);
  int rightTurns = 0;
  for (const auto& ref : change->targetLanelets) {
    const auto& attributes = map().lanelet(ref.id)->attributes;
    const auto it = attributes.find("turn_direction");
    if (it != attributes.end()) rightTurns += it->second == "right" ? 1 : 100;
  }
  EXPECT_EQ(rightTurns, 1);
  // The reference turns a quarter to the right: from south to west.
  const auto& ref = change->reference;
  EXPECT_NEAR(geo::normalizeAngle(ref.headingAt(ref.length()) - ref.headingAt(0.0)), -std::numbers::pi / 2, 0.02);
  // Speed limits along it: B's 60 km/h, then 50 from the turn on.
  EXPECT_NEAR(change->speedLimits.front() * 3.6, 60.0, 1e-6);
  EXPECT_NEAR(change->speedLimits.back() * 3.6, 50.0, 1e-6);
}

TEST_F(simulation_Town, StartsAndParkingSpotsAreWhereTheDrivesNeedThem) {
  const auto route = townRoute(*graph_, info().experiment);
  ASSERT_TRUE(route);
  // The experiment starts on its first lanelet, the full drive parked in the lot.
  EXPECT_EQ(locator_->locate(info().experiment.start, &*route), route->start());
  EXPECT_FALSE(locator_->locate(info().full.start, &*route));
  const auto inside = locator_->areasContaining(info().full.start.position);
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_EQ(map().area(inside.front())->subtype, "parking");
}

}  // namespace
}  // namespace arbiter::simulation
