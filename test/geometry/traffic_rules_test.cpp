// The traffic-rule index (traffic_rules.hpp) on the real maps of ../shared/data, on the
// handmade CommonRoad crossing test/geometry/data/cr_crossing.xml and on small maps built in
// code. Expectations come from the files: which lanelets refer to which light or right-of-way
// element, which ways are the stop lines, what the CommonRoad cycles and intersections say.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/traffic_rules.hpp"
#include "test_support.hpp"

namespace arbiter::geometry {
namespace {

using test::corpus;
using test::sharedData;

const Conflict* conflictWith(const LaneletRules& r, Id other) {
  const auto it = std::find_if(r.conflicts.begin(), r.conflicts.end(),
                               [&](const Conflict& c) { return c.other.id == other; });
  return it == r.conflicts.end() ? nullptr : &*it;
}

std::set<Id> ids(const std::vector<LaneletRef>& refs) {
  std::set<Id> out;
  for (const LaneletRef& r : refs) out.insert(r.id);
  return out;
}

RightOfWay mirrored(RightOfWay who) {
  if (who == RightOfWay::Ours) return RightOfWay::Theirs;
  if (who == RightOfWay::Theirs) return RightOfWay::Ours;
  return who;
}

/// The cross-section of a directed lanelet whose midpoint lies at arc length s of its centre
/// line (bounds cut at the same fraction of their lengths, as the index measures overlaps).
std::pair<Point2, Point2> crossSection(const DirectedLanelet& d, double s) {
  auto at = [&](double f) {
    return std::pair{d.left.pointAt(f * d.left.length()), d.right.pointAt(f * d.right.length())};
  };
  double lo = 0.0;
  double hi = 1.0;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    const auto [a, b] = at(mid);
    (d.centre.project(lerp(a, b, 0.5)).s < s ? lo : hi) = mid;
  }
  return at(0.5 * (lo + hi));
}

/// Properties every index must have, whatever the map: conflicts are symmetric with mirrored
/// priorities, never between related lanelets, and lie where the two areas really overlap;
/// stop lines and crossings lie on their lanelet.
void expectConsistent(const LaneletMap& map, const TrafficRuleIndex& index) {
  const LaneletLocator locator(map);
  ASSERT_EQ(index.lanelets().size(), map.directedLanelets().size());
  for (const LaneletRules& r : index.lanelets()) {
    const DirectedLanelet& d = map.directedAt(r.lanelet);
    const double length = d.centre.length();
    for (const StopLine& s : r.stopLines) {
      EXPECT_GE(s.s, 0.0) << r.lanelet.id;
      EXPECT_LE(s.s, length + 1e-6) << r.lanelet.id;
      EXPECT_GE(s.line.size(), 2u) << r.lanelet.id;
    }
    for (const Conflict& c : r.conflicts) {
      SCOPED_TRACE("lanelet " + std::to_string(r.lanelet.id) + " vs " + std::to_string(c.other.id));
      EXPECT_NE(c.other.id, r.lanelet.id);
      for (const auto* list : {&d.successors, &d.predecessors}) {
        EXPECT_EQ(std::count_if(list->begin(), list->end(), [&](const LaneletRef& x) { return x.id == c.other.id; }), 0);
      }
      EXPECT_FALSE(d.leftNeighbour && d.leftNeighbour->lanelet.id == c.other.id);
      EXPECT_FALSE(d.rightNeighbour && d.rightNeighbour->lanelet.id == c.other.id);
      EXPECT_LE(c.ours.min, c.ours.max);
      EXPECT_GE(c.ours.min, -1e-6);
      EXPECT_LE(c.ours.max, length + 1e-6);
      // The other lanelet has the mirror image of this conflict.
      const LaneletRules& o = index.at(c.other);
      const auto back = std::find_if(o.conflicts.begin(), o.conflicts.end(),
                                     [&](const Conflict& x) { return x.other == r.lanelet; });
      ASSERT_NE(back, o.conflicts.end());
      EXPECT_EQ(back->ours, c.theirs);
      EXPECT_EQ(back->theirs, c.ours);
      EXPECT_EQ(back->kind, c.kind);
      EXPECT_EQ(back->priority.who, mirrored(c.priority.who));
      EXPECT_EQ(back->priority.basis, c.priority.basis);
      EXPECT_EQ(back->bothGreen.who, mirrored(c.bothGreen.who));
      EXPECT_EQ(back->lightsOff.who, mirrored(c.lightsOff.who));
      // Near both ends of the interval our cross-section reaches into the other lanelet.
      const Lanelet& other = *map.directedAt(c.other).lanelet;
      for (const double s : {c.ours.min + 0.03, c.ours.max - 0.03}) {
        const auto [a, b] = crossSection(d, s);
        bool reaches = false;
        for (int k = 0; k <= 100 && !reaches; ++k) reaches = locator.contains(other.id, lerp(a, b, k / 100.0));
        EXPECT_TRUE(reaches) << "at s = " << s;
      }
    }
    for (const CrosswalkCrossing& c : r.crosswalks) {
      EXPECT_LT(c.s.min, c.s.max);
      const auto [a, b] = crossSection(d, c.s.centre());
      bool reaches = false;
      for (int k = 0; k <= 100 && !reaches; ++k) reaches = locator.contains(c.crosswalk, lerp(a, b, k / 100.0));
      EXPECT_TRUE(reaches) << "crosswalk " << c.crosswalk << " over lanelet " << r.lanelet.id;
    }
  }
  for (const TrafficLight& light : index.trafficLights()) {
    for (const LaneletRef& ref : light.controls) {
      const auto& lights = index.at(ref).trafficLights;
      EXPECT_NE(std::find(lights.begin(), lights.end(), light.id), lights.end());
    }
  }
}

// --- Lanelet2 example map -------------------------------------------------------------------

class geometry_TrafficRulesExampleMap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto path = sharedData("lanelet2/mapping_example.osm");
    if (!std::filesystem::exists(path)) return;
    map_ = new LaneletMap(loadLanelet2(path, UtmProjector()).map);
    index_ = new TrafficRuleIndex(*map_);
  }
  static void TearDownTestSuite() {
    delete index_;
    delete map_;
    index_ = nullptr;
    map_ = nullptr;
  }
  void SetUp() override { ARBITER_REQUIRE_DATA(sharedData("lanelet2/mapping_example.osm")); }
  static LaneletMap* map_;
  static TrafficRuleIndex* index_;
};
LaneletMap* geometry_TrafficRulesExampleMap::map_ = nullptr;
TrafficRuleIndex* geometry_TrafficRulesExampleMap::index_ = nullptr;

TEST_F(geometry_TrafficRulesExampleMap, LightsAreTheSixTrafficLightElementsWithTheLaneletsThatReferToThem) {
  // From the file: each traffic_light relation and the lanelets that list it.
  const std::map<Id, std::set<Id>> expected{{45218, {45134, 45136}}, {45222, {44972}},
                                            {45224, {44968, 44970}}, {45226, {45014, 45016}},
                                            {45232, {45070}},        {45234, {45082, 45088}}};
  ASSERT_EQ(index_->trafficLights().size(), 6u);
  for (const auto& [id, lanelets] : expected) {
    const TrafficLight* light = index_->trafficLight(id);
    ASSERT_NE(light, nullptr) << id;
    EXPECT_EQ(ids(light->controls), lanelets) << id;
    EXPECT_FALSE(light->program) << "Lanelet2 has no signal programs";
    EXPECT_TRUE(light->position);
  }
  EXPECT_EQ(index_->trafficLight(45218)->bulbs, (std::vector<Id>{49639, 44960}));
  // The position is on the light's first way.
  const LineString& bulb = *map_->lineString(49639);
  EXPECT_LT(bulb.polyline.project(*index_->trafficLight(45218)->position).distance, 1e-6);
}

TEST_F(geometry_TrafficRulesExampleMap, TrafficLightStopLinesAreTheirRefLines) {
  // 45224 has ref_line 43728, 45226 has 43584, 45234 has 43548 (ways of type stop_line).
  for (const auto& [lanelet, light, way] : {std::tuple{44968, 45224, 43728}, std::tuple{44970, 45224, 43728},
                                            std::tuple{45014, 45226, 43584}, std::tuple{45016, 45226, 43584},
                                            std::tuple{45082, 45234, 43548}, std::tuple{45088, 45234, 43548}}) {
    SCOPED_TRACE("lanelet " + std::to_string(lanelet));
    const LaneletRules& r = index_->at({lanelet, false});
    const auto stop = std::find_if(r.stopLines.begin(), r.stopLines.end(), [&](const StopLine& s) {
      return s.reason == StopReason::TrafficLight && s.trafficLight == light;
    });
    ASSERT_NE(stop, r.stopLines.end());
    EXPECT_EQ(stop->source, light);
    EXPECT_FALSE(stop->atLaneletEnd);
    EXPECT_EQ(stop->line.points(), map_->lineString(way)->polyline.points());
    // s is where the centre line meets the stop line.
    const Point2 at = map_->directedAt({lanelet, false}).centre.pointAt(stop->s);
    EXPECT_LT(stop->line.project(at).distance, 1e-6);
  }
}

TEST_F(geometry_TrafficRulesExampleMap, FallbackRightOfWayGivesYieldStopLinesAndWarnsWhereItsLineMissesTheLanelet) {
  // 45230 (fallback=yes) has 45014 and 45016 in its yield role and ref_line 43584.
  for (const Id lanelet : {45014, 45016}) {
    const auto& stops = index_->at({lanelet, false}).stopLines;
    const auto yield = std::find_if(stops.begin(), stops.end(), [](const StopLine& s) { return s.reason == StopReason::Yield; });
    ASSERT_NE(yield, stops.end()) << lanelet;
    EXPECT_EQ(yield->source, 45230);
    EXPECT_TRUE(yield->fallback);
    EXPECT_EQ(yield->line.points(), map_->lineString(43584)->polyline.points());
  }
  // 45236 (fallback) makes 45134 and 45136 yield, but its ref_line 43548 lies at the other
  // end of the intersection: the lanelets' ends are taken, and each is reported.
  std::size_t warnings = 0;
  for (const LoadIssue& issue : index_->issues()) {
    if (issue.id == 45236 && issue.message.find("crosses lanelet 4513") != std::string::npos) ++warnings;
  }
  EXPECT_EQ(warnings, 2u);
  for (const Id lanelet : {45134, 45136}) {
    const auto& stops = index_->at({lanelet, false}).stopLines;
    const auto yield = std::find_if(stops.begin(), stops.end(), [](const StopLine& s) { return s.source == 45236; });
    ASSERT_NE(yield, stops.end());
    EXPECT_TRUE(yield->atLaneletEnd);
    EXPECT_DOUBLE_EQ(yield->s, map_->directedAt({lanelet, false}).centre.length());
  }
}

TEST_F(geometry_TrafficRulesExampleMap, SignalledConflictsFallBackOnTheRightOfWayElementWhenTheLightsAreOff) {
  // 45030 turns left behind 45014 (light 45226, yield in 45230); 44992 goes straight behind
  // 44968 (light 45224, right_of_way in 45230).
  const Conflict* c = conflictWith(index_->at({45030, false}), 44992);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->kind, Conflict::Kind::Crossing);
  EXPECT_EQ(c->priority.who, RightOfWay::BySignal);
  EXPECT_EQ(c->priority.basis, PriorityBasis::TrafficLights);
  EXPECT_EQ(c->ourLights, std::vector<Id>{45226});
  EXPECT_EQ(c->theirLights, std::vector<Id>{45224});
  EXPECT_EQ(c->lightsOff, (Priority{RightOfWay::Theirs, PriorityBasis::RightOfWayElement, 45230}));
  // Perpendicular approaches: no rule for both green.
  EXPECT_EQ(c->bothGreen.who, RightOfWay::Unknown);
  EXPECT_EQ(index_->at({45030, false}).turn, Turn::Left);
}

TEST_F(geometry_TrafficRulesExampleMap, OppositeLeftTurnYieldsWhenBothAreGreen) {
  // 45112 turns left from the north approach (light 45218); 45032 goes straight from the south
  // (light 45226).
  const Conflict* c = conflictWith(index_->at({45112, false}), 45032);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->priority.who, RightOfWay::BySignal);
  EXPECT_EQ(c->bothGreen, (Priority{RightOfWay::Theirs, PriorityBasis::TurnRule, std::nullopt}));
  EXPECT_EQ(index_->at({45112, false}).turn, Turn::Left);
  EXPECT_EQ(index_->at({45032, false}).turn, Turn::Straight);
  // So the two lights may show green together; north and east may not.
  const auto& conflicting = index_->trafficLight(45218)->conflicting;
  auto find = [&](Id light) {
    return std::find_if(conflicting.begin(), conflicting.end(), [&](const auto& x) { return x.light == light; });
  };
  ASSERT_NE(find(45226), conflicting.end());
  EXPECT_TRUE(find(45226)->permissive);
  ASSERT_NE(find(45234), conflicting.end());
  EXPECT_FALSE(find(45234)->permissive);
}

TEST_F(geometry_TrafficRulesExampleMap, TheSignalledIntersectionIsOneClusterWithAllSixLights) {
  const LaneletRules& inside = index_->at({45030, false});
  ASSERT_TRUE(inside.intersection);
  const IntersectionInfo* x = index_->intersection(*inside.intersection);
  ASSERT_NE(x, nullptr);
  EXPECT_FALSE(x->declared);
  EXPECT_EQ(x->trafficLights, (std::vector<Id>{45218, 45222, 45224, 45226, 45232, 45234}));
  // Every lanelet with a light leads into it.
  const std::set<Id> incoming = ids(x->incoming);
  for (const Id id : {45134, 45136, 44968, 44970, 44972, 45014, 45016, 45070, 45082, 45088}) {
    EXPECT_TRUE(incoming.count(id)) << id;
    EXPECT_EQ(index_->at({id, false}).approaches, x->id) << id;
  }
  for (const Id id : {45112, 45032, 44992}) EXPECT_EQ(index_->at({id, false}).intersection, x->id) << id;
  // The crosswalks over its lanelets: 44986 (west arm) and 45174 (north arm).
  EXPECT_EQ(x->crosswalks, (std::vector<Id>{44986, 45174}));
}

TEST_F(geometry_TrafficRulesExampleMap, CrosswalksOverRoadsAreThreeOfTheEight) {
  // 45170, 45174 cross the north arm, 44986 the west arm; the five others lie beside the
  // roads (the traffic island, and along the building to the north).
  std::set<Id> crossing;
  for (const LaneletRules& r : index_->lanelets()) {
    for (const CrosswalkCrossing& c : r.crosswalks) {
      crossing.insert(c.crosswalk);
      EXPECT_EQ(map_->laneletAt(c.crosswalk).subtype, "crosswalk");
      EXPECT_GE(c.polygon.size(), 4u);
    }
  }
  EXPECT_EQ(crossing, (std::set<Id>{44986, 45170, 45174}));
  // 44986 crosses the three lanes of the west arm just behind their stop line (44968, 44970,
  // 44972 lead into 44978, 44974, 44976 and on into these).
  for (const Id id : {44980, 44982, 44984}) {
    const auto& west = index_->at({id, false}).crosswalks;
    ASSERT_EQ(west.size(), 1u) << id;
    EXPECT_EQ(west.front().crosswalk, 44986);
    EXPECT_NEAR(west.front().s.min, 0.0, 0.05);
    EXPECT_GT(west.front().s.length(), 4.0);  // the crosswalk is about 4.2-4.5 m wide there
  }
}

TEST_F(geometry_TrafficRulesExampleMap, SpeedLimitsAreTheLanelets) {
  for (const LaneletRules& r : index_->lanelets()) {
    EXPECT_DOUBLE_EQ(r.speedLimit, map_->laneletAt(r.lanelet.id).speedLimit);
  }
  // The speed limit element 45390 refers to sign de274_1 (a 30 zone), but no lanelet refers
  // to it, so it limits nothing.
  const RegulatoryElement* limit = map_->regulatoryElement(45390);
  ASSERT_NE(limit, nullptr);
  ASSERT_TRUE(limit->speedLimit);
  EXPECT_NEAR(*limit->speedLimit, 30.0 / 3.6, 1e-9);
  EXPECT_EQ(limit->signs, std::vector<std::string>{"de274_1"});
}

TEST_F(geometry_TrafficRulesExampleMap, IsConsistent) { expectConsistent(*map_, *index_); }

// --- CommonRoad ----------------------------------------------------------------------------

TEST(geometry_TrafficRulesCommonRoad, PeachtreeLightsHaveTheirCyclesAndStopLines) {
  const auto path = sharedData("commonroad/USA_Peach-4_8_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  const TrafficRuleIndex index(s.map);
  // Each light: 400 steps green, 30 yellow, 570 red, offset 590 or 1090 steps of 0.1 s.
  const std::map<Id, std::pair<double, std::set<Id>>> expected{
      {43918, {59.0, {43402, 43404, 43406}}},
      {43919, {109.0, {43466, 43468, 43470, 43472}}},
      {43920, {59.0, {43208, 43343, 43349}}},
      {43921, {109.0, {43490, 43492, 43494}}}};
  ASSERT_EQ(index.trafficLights().size(), 4u);
  for (const auto& [id, value] : expected) {
    const TrafficLight* light = index.trafficLight(id);
    ASSERT_NE(light, nullptr);
    EXPECT_EQ(ids(light->controls), value.second) << id;
    EXPECT_TRUE(light->active);
    EXPECT_EQ(light->direction, "all");
    ASSERT_TRUE(light->program);
    const SignalProgram& p = *light->program;
    ASSERT_EQ(p.phases.size(), 3u);
    EXPECT_DOUBLE_EQ(p.phases[0].duration, 40.0);
    EXPECT_DOUBLE_EQ(p.timeOffset, value.first);
    EXPECT_DOUBLE_EQ(p.cycleLength(), 100.0);
    const double t0 = value.first;
    EXPECT_EQ(p.colorAt(t0), SignalColor::Green);
    EXPECT_EQ(p.colorAt(t0 + 39.9), SignalColor::Green);
    EXPECT_EQ(p.colorAt(t0 + 41.0), SignalColor::Yellow);
    EXPECT_EQ(p.colorAt(t0 + 43.0), SignalColor::Red);
    EXPECT_EQ(p.colorAt(t0 - 1.0), SignalColor::Red);  // the cycle repeats backwards too
    EXPECT_EQ(p.colorAt(t0 + 100.0), SignalColor::Green);
    for (const Id lanelet : value.second) {
      // <stopLine> without points: the lanelet's end.
      const auto& stops = index.at({lanelet, false}).stopLines;
      ASSERT_EQ(stops.size(), 1u) << lanelet;
      EXPECT_EQ(stops.front().reason, StopReason::TrafficLight);
      EXPECT_EQ(stops.front().trafficLight, id);
      EXPECT_TRUE(stops.front().atLaneletEnd);
      EXPECT_DOUBLE_EQ(stops.front().s, s.map.directedAt({lanelet, false}).centre.length());
    }
  }
  expectConsistent(s.map, index);
}

TEST(geometry_TrafficRulesCommonRoad, PeachtreeIntersectionFollowsItsIncomings) {
  const auto path = sharedData("commonroad/USA_Peach-4_8_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  const TrafficRuleIndex index(s.map);
  EXPECT_TRUE(index.issues().empty()) << index.issues().front().describe();
  ASSERT_EQ(s.map.intersections().size(), 1u);
  const Intersection& declared = s.map.intersections().front();
  EXPECT_EQ(declared.id, 43922);
  ASSERT_EQ(declared.incomings.size(), 4u);
  EXPECT_EQ(declared.incomings[0].id, 43923);
  EXPECT_EQ(declared.incomings[0].lanelets, (std::vector<Id>{43402, 43404, 43406}));
  EXPECT_EQ(declared.incomings[0].successorsLeft, std::vector<Id>{43834});
  EXPECT_EQ(declared.incomings[0].leftOf, 43924);

  ASSERT_EQ(index.intersections().size(), 1u);
  const IntersectionInfo& x = index.intersections().front();
  EXPECT_TRUE(x.declared);
  EXPECT_EQ(x.trafficLights, (std::vector<Id>{43918, 43919, 43920, 43921}));
  EXPECT_EQ(x.incoming.size(), 13u);
  // The 16 lanelets the incomings list, and the pieces after them (43620...) inside too.
  const std::set<Id> inside = ids(x.lanelets);
  for (const IntersectionIncoming& in : declared.incomings) {
    for (const auto* list : {&in.successorsLeft, &in.successorsRight, &in.successorsStraight}) {
      for (const Id id : *list) EXPECT_TRUE(inside.count(id)) << id;
    }
  }
  EXPECT_GT(inside.size(), 16u);
  EXPECT_EQ(index.at({43834, false}).turn, Turn::Left);
  EXPECT_EQ(index.at({43646, false}).turn, Turn::Right);
  EXPECT_EQ(index.at({43836, false}).turn, Turn::Straight);

  // Every conflict inside is signalled; with the lights off, isLeftOf decides between
  // neighbouring arms: 43923 (from the south) names 43924 (from the west) as its left, so
  // the south arm goes first.
  std::size_t rightBeforeLeft = 0;
  std::size_t turnRule = 0;
  for (const LaneletRef& ref : x.lanelets) {
    for (const Conflict& c : index.at(ref).conflicts) {
      if (c.ourLights.empty() || c.theirLights.empty()) continue;
      const bool shared = c.ourLights == c.theirLights;
      if (!shared) {
        EXPECT_EQ(c.priority.who, RightOfWay::BySignal);
      }
      if (c.lightsOff.basis == PriorityBasis::RightBeforeLeft) {
        ++rightBeforeLeft;
        EXPECT_EQ(c.lightsOff.source, 43922);
        if (c.ourLights == std::vector<Id>{43918} && c.theirLights == std::vector<Id>{43919}) {
          EXPECT_EQ(c.lightsOff.who, RightOfWay::Ours);
        }
      }
      if (c.bothGreen.basis == PriorityBasis::TurnRule) {
        ++turnRule;
        // Only opposite arms share a green: 43918/43920 (offset 59 s), 43919/43921 (109 s).
        const std::set<Id> pair{c.ourLights.front(), c.theirLights.front()};
        EXPECT_TRUE(pair == (std::set<Id>{43918, 43920}) || pair == (std::set<Id>{43919, 43921}));
        EXPECT_EQ(c.bothGreen.who, index.at(ref).turn == Turn::Left ? RightOfWay::Theirs : RightOfWay::Ours);
      }
    }
  }
  EXPECT_GT(rightBeforeLeft, 0u);
  EXPECT_GT(turnRule, 0u);
}

TEST(geometry_TrafficRulesCommonRoad, SynthesizedTJunctionsIsLeftOfThatNamesLaneletsIsReported) {
  for (const char* file : {"ZAM_Tjunction-1_23_T-1.xml", "ZAM_Tjunction-1_24_T-1.xml"}) {
    const auto path = sharedData(std::string("commonroad/") + file);
    ARBITER_REQUIRE_DATA(path);
    const Scenario s = loadCommonRoad(path);
    // Incomings 50230 and 50232 name lanelets 50203 and 50197 instead of incomings.
    std::size_t warnings = 0;
    for (const LoadIssue& i : s.issues) {
      if (i.element == "intersection" && i.id == 50233 && i.message.find("isLeftOf refers to") != std::string::npos) {
        ++warnings;
        EXPECT_TRUE(i.message.find("50203") != std::string::npos || i.message.find("50197") != std::string::npos);
      }
    }
    EXPECT_EQ(warnings, 2u) << file;
    ASSERT_EQ(s.map.intersections().size(), 1u);
    for (const IntersectionIncoming& in : s.map.intersections().front().incomings) EXPECT_FALSE(in.leftOf);
    const TrafficRuleIndex index(s.map);
    expectConsistent(s.map, index);
    // 50209 turns left from the west arm (50195) into the north arm; it crosses 50215, the
    // right turn from the east arm (50201) into the same arm: opposite arms of equal standing.
    const Conflict* c = conflictWith(index.at({50209, false}), 50215);
    ASSERT_NE(c, nullptr) << file;
    EXPECT_EQ(c->kind, Conflict::Kind::Merging);
    EXPECT_EQ(c->priority, (Priority{RightOfWay::Theirs, PriorityBasis::TurnRule, std::nullopt}));
  }
}

TEST(geometry_TrafficRulesCommonRoad, AngletIntersectionHasFourArms) {
  const auto path = sharedData("commonroad/FRA_Anglet-1_1_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  const TrafficRuleIndex index(s.map);
  ASSERT_EQ(index.intersections().size(), 1u);
  const IntersectionInfo& x = index.intersections().front();
  EXPECT_EQ(x.id, 88248);
  EXPECT_EQ(ids(x.incoming), (std::set<Id>{85601, 85603, 85819, 85821}));
  EXPECT_TRUE(x.trafficLights.empty());
  EXPECT_EQ(index.at({86786, false}).turn, Turn::Left);
  expectConsistent(s.map, index);
}

TEST(geometry_TrafficRulesCommonRoad, HighwayHasNoRules) {
  const auto path = sharedData("commonroad/USA_US101-3_3_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  const TrafficRuleIndex index(s.map);
  EXPECT_TRUE(index.intersections().empty());
  EXPECT_TRUE(index.trafficLights().empty());
  for (const LaneletRules& r : index.lanelets()) {
    EXPECT_TRUE(r.conflicts.empty()) << r.lanelet.id;
    EXPECT_TRUE(r.stopLines.empty()) << r.lanelet.id;
  }
}

// The handmade crossing: numbers from the file's coordinates (see its header comment).
TEST(geometry_TrafficRulesCommonRoad, HandmadeCrossingSignsStopLineLightAndCrosswalk) {
  const Scenario s = loadCommonRoad(corpus("cr_crossing.xml"));
  const TrafficRuleIndex index(s.map);
  EXPECT_TRUE(index.issues().empty());
  expectConsistent(s.map, index);

  // Eastbound 2 (x -5..5) crosses northbound 12 (y -5..5) where x in 0..3.5, y in -3.5..0.
  const Conflict* c = conflictWith(index.at({2, false}), 12);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->kind, Conflict::Kind::Crossing);
  EXPECT_NEAR(c->ours.min, 5.0, 0.02);
  EXPECT_NEAR(c->ours.max, 8.5, 0.02);
  EXPECT_NEAR(c->theirs.min, 1.5, 0.02);
  EXPECT_NEAR(c->theirs.max, 5.0, 0.02);
  // Priority road (306) against a stop sign (206): the signs win over isLeftOf, which alone
  // would give the south arm (302 names 301 as its left) priority.
  EXPECT_EQ(c->priority, (Priority{RightOfWay::Ours, PriorityBasis::Signs, 100}));
  // The westbound lane with the light has no sign, so it too goes before the stop sign.
  const Conflict* d = conflictWith(index.at({12, false}), 22);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->priority, (Priority{RightOfWay::Theirs, PriorityBasis::Signs, 101}));
  EXPECT_EQ(d->theirLights, std::vector<Id>{200});

  // Stop line of lanelet 11 at y = -6, with its stop sign.
  const auto& stops = index.at({11, false}).stopLines;
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(stops.front().reason, StopReason::Stop);
  EXPECT_EQ(stops.front().source, 101);
  EXPECT_NEAR(stops.front().s, 44.0, 1e-9);
  EXPECT_FALSE(stops.front().atLaneletEnd);
  // The light: at lanelet 21's end; 30 s green from t = 10 s, 3 s yellow, 27 s red.
  const auto& lightStops = index.at({21, false}).stopLines;
  ASSERT_EQ(lightStops.size(), 1u);
  EXPECT_EQ(lightStops.front().trafficLight, 200);
  EXPECT_TRUE(lightStops.front().atLaneletEnd);
  EXPECT_NEAR(lightStops.front().s, 45.0, 1e-9);
  const TrafficLight* light = index.trafficLight(200);
  ASSERT_NE(light, nullptr);
  ASSERT_TRUE(light->program);
  EXPECT_EQ(light->program->colorAt(10.0), SignalColor::Green);
  EXPECT_EQ(light->program->colorAt(41.0), SignalColor::Yellow);
  EXPECT_EQ(light->program->colorAt(45.0), SignalColor::Red);
  EXPECT_EQ(light->program->colorAt(5.0), SignalColor::Red);
  EXPECT_EQ(light->program->colorAt(70.0), SignalColor::Green);

  // Crosswalk 50 (x 10..13) over lanelet 3 (from x = 5): s 5..8.
  const auto& walks = index.at({3, false}).crosswalks;
  ASSERT_EQ(walks.size(), 1u);
  EXPECT_EQ(walks.front().crosswalk, 50);
  EXPECT_NEAR(walks.front().s.min, 5.0, 0.02);
  EXPECT_NEAR(walks.front().s.max, 8.0, 0.02);

  ASSERT_EQ(index.intersections().size(), 1u);
  const IntersectionInfo& x = index.intersections().front();
  EXPECT_EQ(x.id, 300);
  EXPECT_EQ(ids(x.lanelets), (std::set<Id>{2, 12, 22}));
  EXPECT_EQ(ids(x.incoming), (std::set<Id>{1, 11, 21}));
  EXPECT_EQ(x.crosswalks, std::vector<Id>{50});
  EXPECT_EQ(x.trafficLights, std::vector<Id>{200});
  EXPECT_EQ(index.at({1, false}).approaches, 300);
  EXPECT_EQ(index.at({2, false}).turn, Turn::Straight);
}

// --- Maps built in code -----------------------------------------------------------------------

/// A straight one-way lanelet from a to b, width 3.5 m, bounds with their own point ids.
Lanelet straightLanelet(MapBuilder& builder, Id id, Point2 a, Point2 b, std::vector<Id> regulatory = {}) {
  const Point2 dir = (b - a) * (1.0 / distance(a, b));
  const Point2 left{-dir.y * 1.75, dir.x * 1.75};
  Lanelet l;
  l.id = id;
  l.subtype = "road";
  l.speedLimit = 50.0 / 3.6;
  l.left = Polyline({a + left, b + left});
  l.right = Polyline({a - left, b - left});
  l.centre = centreline(l.left, l.right);
  l.leftBoundId = id * 10 + 1;
  l.rightBoundId = id * 10 + 2;
  for (const auto& [boundId, line] : {std::pair{l.leftBoundId, l.left}, std::pair{l.rightBoundId, l.right}}) {
    LineString s;
    s.id = boundId;
    s.polyline = line;
    s.pointIds = {boundId * 10, boundId * 10 + 1};
    builder.addLineString(s);
  }
  l.regulatoryElements = std::move(regulatory);
  builder.addLanelet(l);
  return l;
}

TEST(geometry_TrafficRulesBuilt, AllWayStopElementMakesBothStop) {
  MapBuilder builder("built", "lanelet2");
  RegulatoryElement stop;
  stop.id = 900;
  stop.kind = RegulatoryElement::Kind::AllWayStop;
  stop.subtype = "all_way_stop";
  stop.members["yield"] = {1, 2};
  builder.addRegulatoryElement(stop);
  straightLanelet(builder, 1, {-20, 0}, {20, 0}, {900});
  straightLanelet(builder, 2, {0, -20}, {0, 20}, {900});
  const LaneletMap map = builder.build(true);
  const TrafficRuleIndex index(map);
  expectConsistent(map, index);
  const Conflict* c = conflictWith(index.at({1, false}), 2);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->priority, (Priority{RightOfWay::AllWayStop, PriorityBasis::AllWayStopElement, 900}));
  EXPECT_NEAR(c->ours.min, 18.25, 0.02);
  EXPECT_NEAR(c->ours.max, 21.75, 0.02);
  for (const Id id : {1, 2}) {
    // No ref_line, and the lanelets are the crossing ones themselves: they stop at their start,
    // before the conflict (their end lies past it).
    const auto& stops = index.at({id, false}).stopLines;
    ASSERT_EQ(stops.size(), 1u);
    EXPECT_EQ(stops.front().reason, StopReason::AllWayStop);
    EXPECT_TRUE(stops.front().atLaneletStart);
    EXPECT_DOUBLE_EQ(stops.front().s, 0.0);
  }
  // A derived intersection of the two.
  ASSERT_EQ(index.intersections().size(), 1u);
  EXPECT_FALSE(index.intersections().front().declared);
  EXPECT_EQ(index.intersections().front().id, 1);
}

TEST(geometry_TrafficRulesBuilt, RightOfWayElementDecidesAndItsRefLineStopsTheYieldingLane) {
  MapBuilder builder("built", "lanelet2");
  RegulatoryElement row;
  row.id = 901;
  row.kind = RegulatoryElement::Kind::RightOfWay;
  row.subtype = "right_of_way";
  row.members["right_of_way"] = {1};
  row.members["yield"] = {2};
  row.members["ref_line"] = {77};
  builder.addRegulatoryElement(row);
  LineString line;
  line.id = 77;
  line.type = "stop_line";
  line.polyline = Polyline({{-1.75, -4.0}, {1.75, -4.0}});
  builder.addLineString(line);
  straightLanelet(builder, 1, {-20, 0}, {20, 0}, {901});
  straightLanelet(builder, 2, {0, -20}, {0, 20}, {901});
  // Unrelated to the element: a lanelet far away.
  straightLanelet(builder, 3, {100, 0}, {140, 0});
  const LaneletMap map = builder.build(true);
  const TrafficRuleIndex index(map);
  expectConsistent(map, index);
  EXPECT_EQ(conflictWith(index.at({1, false}), 2)->priority,
            (Priority{RightOfWay::Ours, PriorityBasis::RightOfWayElement, 901}));
  EXPECT_EQ(conflictWith(index.at({2, false}), 1)->priority,
            (Priority{RightOfWay::Theirs, PriorityBasis::RightOfWayElement, 901}));
  const auto& stops = index.at({2, false}).stopLines;
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(stops.front().reason, StopReason::Yield);
  EXPECT_NEAR(stops.front().s, 16.0, 1e-9);  // y = -4 on a lanelet from y = -20
  EXPECT_FALSE(stops.front().fallback);
  EXPECT_TRUE(index.at({1, false}).stopLines.empty());  // the priority lane does not stop
  EXPECT_TRUE(index.at({3, false}).conflicts.empty());
  EXPECT_FALSE(index.at({3, false}).intersection);
}

/// Two straight lanelets a -> b in a row, sharing their junction's point ids (so that b is a's
/// successor).
void laneInRow(MapBuilder& builder, Id first, Id second, Point2 from, Point2 mid, Point2 to,
               std::vector<Id> firstRules, std::vector<Id> secondRules) {
  const Lanelet a = straightLanelet(builder, first, from, mid, std::move(firstRules));
  Lanelet b;
  b.id = second;
  b.subtype = "road";
  b.speedLimit = 50.0 / 3.6;
  const Point2 dir = (to - mid) * (1.0 / distance(mid, to));
  const Point2 left{-dir.y * 1.75, dir.x * 1.75};
  b.left = Polyline({mid + left, to + left});
  b.right = Polyline({mid - left, to - left});
  b.centre = centreline(b.left, b.right);
  b.leftBoundId = second * 10 + 1;
  b.rightBoundId = second * 10 + 2;
  // The junction's point ids are a's end points.
  for (const auto& [boundId, line, startId] : {std::tuple{b.leftBoundId, b.left, a.leftBoundId * 10 + 1},
                                               std::tuple{b.rightBoundId, b.right, a.rightBoundId * 10 + 1}}) {
    LineString ls;
    ls.id = boundId;
    ls.polyline = line;
    ls.pointIds = {startId, boundId * 10 + 1};
    builder.addLineString(ls);
  }
  b.regulatoryElements = std::move(secondRules);
  builder.addLanelet(b);
}

TEST(geometry_TrafficRulesBuilt, EachKindOfRuleIsSearchedOnItsOwnAlongTheApproach) {
  // Light 800 stands on the approach lanelets 1 and 3; the (fallback) right-of-way element 801
  // is put on the intersection lanelets 2 and 4 themselves, as the embedded town does. Both
  // must be found for the conflict of 2 and 4.
  MapBuilder builder("built", "lanelet2");
  RegulatoryElement light;
  light.id = 800;
  light.kind = RegulatoryElement::Kind::TrafficLight;
  builder.addRegulatoryElement(light);
  RegulatoryElement light2 = light;
  light2.id = 802;
  builder.addRegulatoryElement(light2);
  RegulatoryElement row;
  row.id = 801;
  row.kind = RegulatoryElement::Kind::RightOfWay;
  row.members["right_of_way"] = {2};
  row.members["yield"] = {4};
  row.attributes["fallback"] = "yes";
  builder.addRegulatoryElement(row);
  laneInRow(builder, 1, 2, {-40, 0}, {-10, 0}, {10, 0}, {800}, {801});
  laneInRow(builder, 3, 4, {0, -40}, {0, -10}, {0, 10}, {802}, {801});
  const LaneletMap map = builder.build(true);
  ASSERT_EQ(map.directedAt({1, false}).successors, (std::vector<LaneletRef>{{2, false}}));
  const TrafficRuleIndex index(map);
  expectConsistent(map, index);
  const Conflict* c = conflictWith(index.at({4, false}), 2);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->priority.who, RightOfWay::BySignal);
  EXPECT_EQ(c->ourLights, std::vector<Id>{802});
  EXPECT_EQ(c->theirLights, std::vector<Id>{800});
  EXPECT_EQ(c->lightsOff, (Priority{RightOfWay::Theirs, PriorityBasis::RightOfWayElement, 801}));
  // 4 yields (when the lights are off) with no ref_line: inside the intersection, the stop line
  // of the yield lanelet is its start (its end lies past the conflict).
  const auto& stops = index.at({4, false}).stopLines;
  ASSERT_EQ(stops.size(), 1u);
  EXPECT_EQ(stops.front().reason, StopReason::Yield);
  EXPECT_TRUE(stops.front().fallback);
  EXPECT_DOUBLE_EQ(stops.front().s, 0.0);
  EXPECT_FALSE(stops.front().atLaneletEnd);
  EXPECT_TRUE(stops.front().atLaneletStart);
  EXPECT_LT(stops.front().s, c->ours.min);
}

TEST(geometry_TrafficRulesBuilt, NeighboursAndSuccessorsThatTouchAreNoConflicts) {
  // Two lanes side by side sharing their bound (drawn slightly overlapping, by 5 cm), each
  // with a successor that starts where it ends.
  MapBuilder builder("built", "lanelet2");
  straightLanelet(builder, 1, {0, 0}, {30, 0});
  straightLanelet(builder, 2, {0, 3.45}, {30, 3.45});
  straightLanelet(builder, 3, {30, 0}, {60, 0});
  const LaneletMap map = builder.build(true);
  const TrafficRuleIndex index(map);
  for (const LaneletRules& r : index.lanelets()) EXPECT_TRUE(r.conflicts.empty()) << r.lanelet.id;
  EXPECT_TRUE(index.intersections().empty());
}

TEST(geometry_TrafficRulesBuilt, UnknownLaneletThrowsNamingIt) {
  MapBuilder builder("built", "lanelet2");
  straightLanelet(builder, 1, {0, 0}, {30, 0});
  const LaneletMap map = builder.build(true);
  const TrafficRuleIndex index(map);
  EXPECT_EQ(index.find({1, true}), nullptr);
  try {
    (void)index.at({7, false});
    FAIL();
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("lanelet 7"), std::string::npos);
  }
  EXPECT_THROW(TrafficRuleIndex(map, TrafficRuleOptions{.sampleSpacing = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace arbiter::geometry
