// The town scenarios in closed loop (`arbiter drive --scenario NAME`, issue #12's emergency
// situations and #13's scripted events): each drive simulates only its scenario's seconds and
// asserts on its trace what #12 says should happen. docs/emergency.md and docs/simulation.md
// list the same scenarios with the same outcomes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "arbiter/behaviors/emergency.hpp"
#include "arbiter/simulation/drive.hpp"
#include "arbiter/simulation/recording.hpp"
#include "arbiter/verification/format.hpp"

namespace arbiter::simulation {
namespace {

using Json = nlohmann::json;
constexpr Id kFirst = 9001;  // the scripted objects' ids: 9001, 9002, ...

/// A scenario driven to its time limit, with every tick's trace line and the trajectory the
/// controller followed after it (the decided command's).
struct ScenarioDrive {
  std::unique_ptr<Simulation> sim;
  TraceHeader header;
  std::vector<std::string> lines;  ///< tick lines (without the header)
  std::vector<planners::Trajectory> commanded;
  std::vector<arbitration::DecisionTrace> decisions;

  std::string decided(std::size_t k) const {
    const auto leaf = decisions[k].selectedLeaf;
    return decisions[k].decided && leaf >= 0 ? header.nodes[static_cast<std::size_t>(leaf)] : "";
  }
  const arbitration::NodeRecord& node(std::size_t k, const std::string& name) const {
    const auto at = std::find(header.nodes.begin(), header.nodes.end(), name);
    return decisions[k].nodes[static_cast<std::size_t>(at - header.nodes.begin())];
  }
  RecordedTick tick(std::size_t k) const { return parseTick(lines[k]); }
  /// The first tick whose decision is an emergency maneuver.
  std::optional<std::size_t> firstEmergency() const {
    for (std::size_t k = 0; k < lines.size(); ++k) {
      if (decided(k) == "EmergencyStop" || decided(k) == "EvadeObject") return k;
    }
    return std::nullopt;
  }
  std::size_t emergencyTicks() const {
    std::size_t n = 0;
    for (std::size_t k = 0; k < lines.size(); ++k) n += decided(k) == "EmergencyStop" || decided(k) == "EvadeObject";
    return n;
  }
  Summary summary() const { return sim->summary(); }
};

ScenarioDrive driveScenario(const std::string& name) {
  ScenarioDrive d;
  DriveRequest request;
  request.scenario = name;
  SimulationConfig config = scenarioConfig(name);
  DriveSetup setup = makeDriveSetup(request);
  auto scenario = makeTownScenario(name, generateTown().info, setup.map);
  d.sim = std::make_unique<Simulation>(std::move(setup), config, std::move(scenario));
  bool first = true;
  d.sim->setTraceSink([&](const std::string& line) {
    if (first) {
      d.header = parseHeader(line);
      first = false;
      return;
    }
    d.lines.push_back(line);
    d.decisions.push_back(verification::parseTraceLine(Json::parse(line).at("decision").dump()));
  });
  while (!d.sim->finished()) {
    d.sim->tick();
    d.commanded.push_back(d.sim->trajectory());
  }
  return d;
}

/// What every scenario drive must show besides its outcome.
void expectSoundDrive(const Summary& s) {
  EXPECT_EQ(s.ticksWithoutDecision, 0u);
  EXPECT_EQ(s.invariantViolations, 0u);
  EXPECT_EQ(s.contractBreaches, 0u);
  EXPECT_EQ(s.offroadTicks, 0u);
  for (const auto& v : s.violationDetails) ADD_FAILURE() << v;
}

/// A sound drive that hit nothing: exit 0.
void expectCleanDrive(const Summary& s) {
  EXPECT_EQ(s.collisions, 0) << (s.collisionDetails.empty() ? "" : s.collisionDetails.front());
  expectSoundDrive(s);
  EXPECT_EQ(exitCode(s), 0);
}

const behaviors::Object* seen(const RecordedTick& t, Id id) {
  for (const auto& o : t.objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

/// The gap from the ego's front to an object's rear along the ego's heading (both aligned).
double gapAhead(const RecordedTick& t, const behaviors::Object& o) {
  const double c = std::cos(t.ego.pose.yaw), s = std::sin(t.ego.pose.yaw);
  const Point2 d = o.pose.position - t.ego.pose.position;
  return d.x * c + d.y * s - 0.5 * behaviors::Vehicle{}.length() - 0.5 * o.length;
}

/// The snapshot a tick line was decided on, rebuilt as the replay does (the drive's prediction
/// model predicts the recorded objects again).
behaviors::Environment snapshot(const ScenarioDrive& d, std::size_t k) {
  RecordedTick r = d.tick(k);
  behaviors::Environment env;
  env.map = d.sim->setup().map;
  env.route = d.sim->setup().route;
  env.time = r.time;
  env.ego = r.ego;
  env.vehicle = behaviors::Vehicle{};
  env.trafficLights = r.lights;
  env.objects = std::move(r.objects);
  const ConstantVelocityAlongLane model;
  for (auto& o : env.objects) model.predict(*env.map, r.time, o);
  env.prepare();
  return env;
}

/// Both emergency options' commands on a tick's snapshot, from fresh behaviors (in the drive
/// they had not been in control before that tick either).
struct Options {
  behaviors::Command stop;
  behaviors::Command evade;
};
Options emergencyOptions(const behaviors::Environment& env) {
  const auto params = std::make_shared<const behaviors::Parameters>(driveBehaviorParameters());
  const auto memory = std::make_shared<behaviors::SharedMemory>();
  behaviors::EmergencyStop stop("EmergencyStop", params, memory);
  behaviors::EvadeObject evade("EvadeObject", params, memory);
  return {stop.command(env, arbitration::Time{env.time}), evade.command(env, arbitration::Time{env.time})};
}

// ---------------------------------------------------------------------------------------------
// docs/emergency.md's expected damage, written out again here (not through behaviors/harm.hpp
// or damage.hpp), for objects whose position covariance is isotropic: then P is the product of
// two normal CDF differences, exactly.

double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }
double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }
double logistic(double x) { return 1.0 / (1.0 + std::exp(-x)); }

/// P(MAIS3+) of a car occupant hit from `bearing` (rad, in its own frame) at delta-v (m/s).
double occupantHarm(double dv, double bearing) {
  const double b = std::abs(wrap(bearing));
  const double area = b <= std::numbers::pi / 4 ? 0.0 : b >= 3 * std::numbers::pi / 4 ? -0.431 : 0.244;
  return logistic(-4.457 + 0.177 * dv + area);
}

struct HandTerm {
  double probability = 0.0, time = 0.0, dvEgo = 0.0, dvOther = 0.0, harmEgo = 0.0, harmOther = 0.0, expected = 0.0;
};

/// max over the trajectory's samples (5 s) of P x (harm of the ego's one occupant + the car's).
HandTerm handTerm(const planners::Trajectory& trajectory, const behaviors::Object& car, double sigma) {
  const behaviors::Vehicle ego;
  const double mEgo = 1500.0;
  const double mCar = std::max(600.0, -1333.5 + 526.9 * std::pow(car.length * car.width, 0.8));
  HandTerm best;
  const double t0 = trajectory.points.front().time;
  for (const auto& q : trajectory.points) {
    if (q.time > t0 + 5.0 + 1e-9) break;
    const Point2 d{car.pose.position.x - q.position.x(), car.pose.position.y - q.position.y()};
    const double c = std::cos(q.heading), s = std::sin(q.heading);
    const double mx = c * d.x + s * d.y, my = -s * d.x + c * d.y;
    const double rel = car.pose.yaw - q.heading;
    const double a = 0.5 * ego.length() + 0.5 * car.length * std::abs(std::cos(rel)) + 0.5 * car.width * std::abs(std::sin(rel));
    const double b = 0.5 * ego.width() + 0.5 * car.length * std::abs(std::sin(rel)) + 0.5 * car.width * std::abs(std::cos(rel));
    const double p = (phi((a - mx) / sigma) - phi((-a - mx) / sigma)) * (phi((b - my) / sigma) - phi((-b - my) / sigma));
    // The car stands: the closing speed is the ego's, split by the other's mass fraction.
    const double closing = std::abs(q.speed);
    const double dvEgo = closing * mCar / (mEgo + mCar), dvCar = closing * mEgo / (mEgo + mCar);
    const double harmEgo = occupantHarm(dvEgo, std::atan2(d.y, d.x) - q.heading);
    const double harmCar = occupantHarm(dvCar, std::atan2(-d.y, -d.x) - car.pose.yaw);
    const double value = p * (harmEgo + harmCar);
    if (value > best.expected) best = {p, q.time, dvEgo, dvCar, harmEgo, harmCar, value};
  }
  return best;
}

/// Checks an option's expected damage and each of its parts against the hand computation.
void expectDamageByHand(const behaviors::Command& option, const behaviors::Environment& env, const std::string& label) {
  SCOPED_TRACE(label + " (" + option.damage->candidate + ")");
  ASSERT_TRUE(option.damage.has_value());
  const auto& damage = *option.damage;
  double sum = damage.roadDeparture;
  EXPECT_EQ(damage.roadDeparture, 0.0);  // every candidate stays on the road's three lanes
  std::set<Id> byHand;
  for (const auto& car : env.objects) {
    // A standing object: one predicted state, the detection's covariance sigma0^2 I
    // (prediction.hpp: sigma0 = 0.2 m).
    ASSERT_EQ(car.prediction.size(), 1u);
    ASSERT_EQ(car.covariance.size(), 1u);
    EXPECT_NEAR(car.covariance[0].xx, 0.04, 1e-15);
    EXPECT_NEAR(car.covariance[0].xy, 0.0, 1e-15);
    EXPECT_NEAR(car.covariance[0].yy, 0.04, 1e-15);
    const HandTerm h = handTerm(option.trajectory, car, 0.2);
    if (h.expected > 1e-12) byHand.insert(car.id);
    const auto term = std::find_if(damage.terms.begin(), damage.terms.end(), [&](const auto& t) { return t.object == car.id; });
    if (term == damage.terms.end()) {
      EXPECT_LT(h.expected, 1e-12) << "car " << car.id << " has no term; by hand " << h.expected;
      continue;
    }
    SCOPED_TRACE("car " + std::to_string(car.id));
    EXPECT_NEAR(term->probability, h.probability, 1e-9);
    EXPECT_DOUBLE_EQ(term->time, h.time);
    EXPECT_NEAR(term->deltaVEgo, h.dvEgo, 1e-9);
    EXPECT_NEAR(term->deltaVOther, h.dvOther, 1e-9);
    EXPECT_NEAR(term->harmEgo, h.harmEgo, 1e-9);
    EXPECT_NEAR(term->harmOther, h.harmOther, 1e-9);
    EXPECT_NEAR(term->expected, h.expected, 1e-9);
    sum += h.expected;
  }
  EXPECT_FALSE(byHand.empty()) << "the option meets none of the cars";
  EXPECT_NEAR(damage.total, sum, 1e-9);
}

/// The largest closing speed (the sum of both parties' delta-v) of an option's terms.
double impactSpeed(const behaviors::DamageEstimate& d) {
  double v = 0.0;
  for (const auto& t : d.terms) v = std::max(v, t.deltaVEgo + t.deltaVOther);
  return v;
}

// ---------------------------------------------------------------------------------------------

TEST(TownScenarios, TheListIsTheCodesAndAnUnknownNameIsNamed) {
  const std::vector<std::string> names{"evade-pedestrian", "evade-blocked", "unavoidable", "false-alarm",
                                       "cut-in",           "blocked-lane",  "stalled-car"};
  EXPECT_EQ(townScenarioNames(), names);
  const Town town = generateTown();
  const auto map = behaviors::DrivingMap::create(loadTown(town));
  for (const auto& n : names) {
    EXPECT_NE(makeTownScenario(n, town.info, map), nullptr) << n;
    EXPECT_TRUE(townScenarioDrive(n, town.info, map->map()).has_value()) << n;
    EXPECT_GT(findTownScenario(n)->duration, 0.0) << n;
  }
  DriveRequest r;
  r.scenario = "evade-bicycle";
  try {
    makeDriveSetup(r);
    FAIL() << "no error";
  } catch (const DriveInputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unknown scenario 'evade-bicycle'"), std::string::npos) << what;
    EXPECT_NE(what.find(townScenarioList()), std::string::npos) << what;
  }
  EXPECT_THROW(scenarioConfig("evade-bicycle"), DriveInputError);
}

TEST(TownScenarios, EvadePedestrianEvadeObjectWinsAndNothingIsHit) {
  const auto d = driveScenario("evade-pedestrian");
  const auto k = d.firstEmergency();
  ASSERT_TRUE(k) << d.summary().scenarioStatus;
  // The pedestrian stepped out 25 m ahead of the ego's front (seen one step later at most).
  const auto t = d.tick(*k);
  const auto* pedestrian = seen(t, kFirst);
  ASSERT_NE(pedestrian, nullptr);
  EXPECT_NEAR(gapAhead(t, *pedestrian), 25.0, 2.0);
  EXPECT_NEAR(t.ego.speed, 50.0 / 3.6, 0.1);
  // The cost arbitrator chose the evasion: the stop would be run into by the follower.
  EXPECT_EQ(d.decided(*k), "EvadeObject");
  const auto& stop = d.node(*k, "EmergencyStop");
  const auto& evade = d.node(*k, "EvadeObject");
  ASSERT_TRUE(stop.hasCost && evade.hasCost);
  EXPECT_LT(evade.cost, stop.cost);
  expectCleanDrive(d.summary());
}

TEST(TownScenarios, EvadeBlockedEmergencyStopWinsAndHitsNothingOrThePedestrianAtTheLowestDeltaV) {
  const auto d = driveScenario("evade-blocked");
  const auto k = d.firstEmergency();
  ASSERT_TRUE(k) << d.summary().scenarioStatus;
  const auto t = d.tick(*k);
  ASSERT_NE(seen(t, kFirst), nullptr);
  ASSERT_NE(seen(t, kFirst + 1), nullptr);  // the truck beside
  EXPECT_NEAR(gapAhead(t, *seen(t, kFirst)), 25.0, 2.0);
  EXPECT_EQ(d.decided(*k), "EmergencyStop");
  const auto& stop = d.node(*k, "EmergencyStop");
  const auto& evade = d.node(*k, "EvadeObject");
  ASSERT_TRUE(stop.hasCost && evade.hasCost);
  EXPECT_LT(stop.cost, evade.cost);
  const auto s = d.summary();
  expectSoundDrive(s);
  for (const auto& c : s.collisionDetails) EXPECT_NE(c.find("pedestrian 9001"), std::string::npos) << c;
  if (s.collisions > 0) {
    // Hit: then at no higher delta-v than the evasion would have reached.
    const auto env = snapshot(d, *k);
    const auto options = emergencyOptions(env);
    const auto worst = [](const behaviors::DamageEstimate& e) {
      double dv = 0.0;
      for (const auto& term : e.terms) {
        if (term.object == kFirst) dv = std::max(dv, term.deltaVOther);
      }
      return dv;
    };
    EXPECT_LE(worst(*options.stop.damage), worst(*options.evade.damage));
  } else {
    EXPECT_EQ(exitCode(s), 0);
  }
}

TEST(TownScenarios, UnavoidableTakesTheLowerExpectedDamageAsRecomputedByHand) {
  const auto d = driveScenario("unavoidable");
  const auto k = d.firstEmergency();
  ASSERT_TRUE(k) << d.summary().scenarioStatus;
  const auto t = d.tick(*k);
  for (Id id = kFirst; id < kFirst + 3; ++id) {
    ASSERT_NE(seen(t, id), nullptr) << id;
    EXPECT_LT(gapAhead(t, *seen(t, id)), 11.0);
  }
  // The costs the cost arbitrator compared, as the trace recorded them.
  const auto& stopNode = d.node(*k, "EmergencyStop");
  const auto& evadeNode = d.node(*k, "EvadeObject");
  ASSERT_TRUE(stopNode.hasCost && evadeNode.hasCost);
  EXPECT_EQ(d.decided(*k), stopNode.cost <= evadeNode.cost ? "EmergencyStop" : "EvadeObject");
  EXPECT_GT(std::min(stopNode.cost, evadeNode.cost), 0.0);  // both collide

  // The options on the tick's own inputs (ego, objects, their covariance): the same costs...
  const auto env = snapshot(d, *k);
  const auto options = emergencyOptions(env);
  EXPECT_EQ(options.stop.damage->total, stopNode.cost);
  EXPECT_EQ(options.evade.damage->total, evadeNode.cost);
  // ...and each part as docs/emergency.md computes it.
  expectDamageByHand(options.stop, env, "EmergencyStop");
  expectDamageByHand(options.evade, env, "EvadeObject");

  // The choice meets its car at the lower closing speed, and in the closed loop the ego hits it
  // at about that speed, far below the 50 km/h it came with. (About 2 m/s more than planned: the
  // vehicle model builds the brake up at 20 m/s^3, the emergency stop plans with 40 m/s^3.)
  const bool stopWins = stopNode.cost <= evadeNode.cost;
  const auto& chosen = stopWins ? *options.stop.damage : *options.evade.damage;
  const auto& other = stopWins ? *options.evade.damage : *options.stop.damage;
  EXPECT_LT(impactSpeed(chosen), impactSpeed(other));
  const auto s = d.summary();
  ASSERT_EQ(s.collisions, 1) << s.scenarioStatus;
  double at = 0.0;
  ASSERT_EQ(std::sscanf(s.collisionDetails.front().c_str(), "%lf", &at), 1);
  const auto& records = d.sim->records();
  const auto after = std::find_if(records.begin(), records.end(), [&](const TickRecord& r) { return r.time >= at; });
  ASSERT_NE(after, records.begin());
  ASSERT_NE(after, records.end());
  const auto before = after - 1;
  const double impact = before->ego.speed + (after->ego.speed - before->ego.speed) * (at - before->time) / (after->time - before->time);
  EXPECT_LT(impact, 0.7 * t.ego.speed);
  EXPECT_NEAR(impact, impactSpeed(chosen), 2.5);
  // An unavoidable scenario collides, so its drive exits 1 (issue #13's rule).
  expectSoundDrive(s);
  EXPECT_EQ(exitCode(s), 1);

  // The trace replays decision for decision.
  const auto path = std::filesystem::temp_directory_path() / "arbiter_scenario_unavoidable.jsonl";
  {
    std::ofstream out(path);
    out << writeHeader(d.header) << '\n';
    for (const auto& l : d.lines) out << l << '\n';
  }
  const auto replay = replayDriveTrace(path);
  std::filesystem::remove(path);
  EXPECT_EQ(replay.ticks, d.lines.size());
  EXPECT_EQ(replay.mismatches, 0u) << replay.firstMismatch;
}

TEST(TownScenarios, FalseAlarmTheEmergencyLeavesAfterOneTickAndTheBrakeIsReleased) {
  const auto d = driveScenario("false-alarm");
  // The ghost is in exactly one snapshot.
  std::vector<std::size_t> ghostTicks;
  for (std::size_t k = 0; k < d.lines.size(); ++k) {
    if (seen(d.tick(k), kFirst) != nullptr) ghostTicks.push_back(k);
  }
  ASSERT_EQ(ghostTicks.size(), 1u) << d.summary().scenarioStatus;
  const std::size_t g = ghostTicks.front();
  ASSERT_LT(g + 15, d.lines.size());
  // The emergency maneuver takes that tick and no other.
  EXPECT_TRUE(d.decided(g) == "EmergencyStop" || d.decided(g) == "EvadeObject") << d.decided(g);
  EXPECT_EQ(d.emergencyTicks(), 1u);
  EXPECT_FALSE(d.node(g + 1, "AvoidCollisionInLastResort").activeAfter);
  // After it the command releases the brake at once: its acceleration never falls below where
  // it starts (the ego's, about -1.6 m/s^2 after 0.1 s of the emergency's brake ramp)...
  const auto& command = d.commanded[g + 1];
  ASSERT_GE(command.points.size(), 2u);
  for (const auto& q : command.points) EXPECT_GE(q.acceleration, command.points.front().acceleration - 1e-6) << q.time;
  // ...so the ego's deceleration shrinks from the tick after the ghost on, and little speed is
  // lost: under 1 m/s of 13.9 (the release at the corridor planner's comfortable jerk).
  const double v0 = d.tick(g).ego.speed;
  double vMin = v0;
  double lastAcceleration = -1e9;
  for (std::size_t k = g + 1; k < d.lines.size(); ++k) {
    const auto tk = d.tick(k);
    vMin = std::min(vMin, tk.ego.speed);
    EXPECT_GE(tk.ego.acceleration, lastAcceleration - 0.05) << "tick " << tk.tick;
    lastAcceleration = tk.ego.acceleration;
  }
  EXPECT_GT(d.tick(g + 1).ego.acceleration, -2.5);  // one tick of the 20 m/s^3 actuator ramp at most
  EXPECT_GE(d.tick(g + 15).ego.acceleration, -0.1);
  EXPECT_LT(v0 - vMin, 1.0);
  expectCleanDrive(d.summary());
}

TEST(TownScenarios, CutInOnTheHighway8mAheadAt15KmhLessIsFollowedWithoutEmergency) {
  const auto d = driveScenario("cut-in");
  std::optional<std::size_t> first;
  for (std::size_t k = 0; k < d.lines.size() && !first; ++k) {
    if (seen(d.tick(k), kFirst) != nullptr) first = k;
  }
  ASSERT_TRUE(first) << d.summary().scenarioStatus;
  const auto t = d.tick(*first);
  const auto& car = *seen(t, kFirst);
  // On the highway (100 km/h), 8 m bumper to bumper ahead, 15 km/h slower, and starting from
  // the lane to the left. (Seen up to 0.1 s after it appeared, and the snapshot's scripted
  // objects are those of the world step before the decision, 20 ms older than the ego: up to
  // 0.4 + 0.5 m less.)
  EXPECT_GT(t.ego.speed, 25.0);
  EXPECT_NEAR(gapAhead(t, car), 8.0, 1.0);
  EXPECT_NEAR(t.ego.speed - car.speed, 15.0 / 3.6, 0.15);
  const double c = std::cos(t.ego.pose.yaw), s = std::sin(t.ego.pose.yaw);
  const Point2 rel = car.pose.position - t.ego.pose.position;
  EXPECT_GT(-rel.x * s + rel.y * c, 1.5);  // still left of the ego's lane centre
  // A nominal stop avoids it, so no emergency; nothing is hit and the gap opens again. (It gets
  // small: the corridor planner finds no trajectory that keeps its standstill distance from
  // there, so SafeStop brakes, at 3 m/s^2, and the gap closes to about 0.3 m before it grows;
  // docs/emergency.md records it.)
  EXPECT_EQ(d.emergencyTicks(), 0u);
  double minGap = 1e9;
  for (std::size_t k = *first; k < d.lines.size(); ++k) {
    const auto tk = d.tick(k);
    if (const auto* o = seen(tk, kFirst)) minGap = std::min(minGap, gapAhead(tk, *o));
  }
  EXPECT_GT(minGap, 0.1);
  const auto end = d.tick(d.lines.size() - 1);
  EXPECT_GT(gapAhead(end, *seen(end, kFirst)), 5.0);
  expectCleanDrive(d.summary());
}

/// The ego stands behind the scenario's object 9001 at the end, `minGap` to 15 m from it, with
/// no emergency on the way (it was braked for from far away).
void expectStandingBehindWithoutEmergency(const ScenarioDrive& d, double minGap) {
  const auto last = d.tick(d.lines.size() - 1);
  const auto* object = seen(last, kFirst);
  ASSERT_NE(object, nullptr);
  EXPECT_LT(object->speed, 0.1);
  const double gap = gapAhead(last, *object);
  EXPECT_GT(gap, minGap);
  EXPECT_LT(gap, 15.0);
  EXPECT_LT(std::abs(last.ego.speed), 0.5);
  EXPECT_EQ(d.emergencyTicks(), 0u);
}

TEST(TownScenarios, BlockedLaneTheEgoStopsBeforeTheBarrier) {
  const auto d = driveScenario("blocked-lane");
  expectStandingBehindWithoutEmergency(d, 0.5);
  expectCleanDrive(d.summary());
}

TEST(TownScenarios, StalledCarTheEgoStopsBehindIt) {
  const auto d = driveScenario("stalled-car");
  expectStandingBehindWithoutEmergency(d, 2.0);
  expectCleanDrive(d.summary());
}

}  // namespace
}  // namespace arbiter::simulation
