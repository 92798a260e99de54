// CommonRoad benchmark runs (simulation/commonroad_run.hpp, docs/commonroad.md): the cost
// functions against hand computations, the at-fault rule, the solution file's element names and
// required fields, and runs of files the runner has not seen: a goal only by position, only by
// lanelet, a time interval already passed, a velocity goal missed, no obstacles, no planning
// problem, a 2018b file, a file that is not CommonRoad; one real scenario of ../shared/data.

#include "arbiter/simulation/commonroad_run.hpp"

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "../geometry/test_support.hpp"

namespace arbiter::simulation {
namespace {

namespace fs = std::filesystem;

// ---------------------------------------------------------------------------------------------
// Costs

std::vector<KsState> constantSpeed(int states, double v, double dt) {
  std::vector<KsState> t;
  for (int k = 0; k < states; ++k) t.push_back({k, v * k * dt, 0.0, 0.0, v, 0.0});
  return t;
}

CostInputs plainInputs(std::size_t n) {
  CostInputs in;
  in.laneCentreOffset.assign(n, 0.0);
  in.orientationOffset.assign(n, 0.0);
  in.obstacleDistance.assign(n, std::numeric_limits<double>::infinity());
  return in;
}

// 31 states of 0.1 s at 10 m/s: T = 3 s, no acceleration or jerk, path length 30 m. JB1 is T;
// WX1 = 10 T + 10 L = 330; SM1 = L = 30 (no steering, no goal velocity, no offsets).
TEST(simulation_CommonRoadCosts, ConstantSpeedByHand) {
  const auto tr = constantSpeed(31, 10.0, 0.1);
  const auto c = costFunctions(tr, 0.1, plainInputs(tr.size()));
  EXPECT_DOUBLE_EQ(c.partial.at("T"), 3.0);
  EXPECT_DOUBLE_EQ(c.partial.at("A"), 0.0);
  EXPECT_DOUBLE_EQ(c.partial.at("J"), 0.0);
  EXPECT_NEAR(c.partial.at("L"), 30.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.jb1, 3.0);
  EXPECT_NEAR(c.wx1, 330.0, 1e-9);
  EXPECT_NEAR(c.sm1, 30.0, 1e-9);
}

// Velocity 0, 1, 2, ... 10 m/s in 0.1 s steps: acceleration 10 m/s^2 at each of the 10 differences,
// A = integral of 100 over 9 intervals of 0.1 s (Simpson over the 10 samples, the last interval
// by the trapezoid) = 90; the goal velocity 4 gives V = integral of (4 - v)^2 over the 11 samples
// (Simpson exact for this quadratic: integral from 0 to 1 s of (4 - 10 t)^2 dt = 16 - 40 + 100/3).
TEST(simulation_CommonRoadCosts, AccelerationAndVelocityOffsetByHand) {
  std::vector<KsState> tr;
  for (int k = 0; k <= 10; ++k) tr.push_back({k, 0.0, 0.0, 0.0, static_cast<double>(k), 0.0});
  auto in = plainInputs(tr.size());
  in.goalVelocity = 4.0;
  const auto c = costFunctions(tr, 0.1, in);
  EXPECT_NEAR(c.partial.at("A"), 90.0, 1e-9);
  EXPECT_NEAR(c.partial.at("V"), 16.0 - 40.0 + 100.0 / 3.0, 1e-9);
  // Obstacles 10 m away all the time: D = integral of exp(-1) over 1 s.
  in.obstacleDistance.assign(tr.size(), 10.0);
  EXPECT_NEAR(costFunctions(tr, 0.1, in).partial.at("D"), std::exp(-1.0), 1e-9);
  // A steering angle of 0.1 rad held: SA = 0.01 * 1 s, no steering rate.
  for (auto& s : tr) s.steeringAngle = 0.1;
  const auto steered = costFunctions(tr, 0.1, in);
  EXPECT_NEAR(steered.partial.at("SA"), 0.01, 1e-12);
  EXPECT_NEAR(steered.partial.at("SR"), 0.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Who moved into whom

CollisionEvent event(Pose2 ego, double egoSpeed, Pose2 other, double otherSpeed) {
  CollisionEvent e;
  e.ego = ego;
  e.egoSpeed = egoSpeed;
  e.object.pose = other;
  e.object.speed = otherSpeed;
  e.object.length = 4.5;
  e.object.width = 1.8;
  return e;
}

TEST(simulation_CollisionFault, TheMovingEgoIsAtFaultWithItsFront) {
  // Into a car standing 4.4 m ahead (bumpers 0.1 m into each other).
  const auto f = collisionFault(event({{0, 0}, 0}, 8.0, {{4.4, 0}, 0}, 0.0), 4.508, 1.61);
  EXPECT_TRUE(f.egoAtFault) << f.reason;
  // Reversing into a car behind it: its direction of travel is backwards.
  EXPECT_TRUE(collisionFault(event({{0, 0}, 0}, -2.0, {{-4.4, 0}, 0}, 0.0), 4.508, 1.61).egoAtFault);
}

TEST(simulation_CollisionFault, AStandingEgoOrARearContactIsNot) {
  const auto standing = collisionFault(event({{0, 0}, 0}, 0.0, {{4.4, 0}, std::numbers::pi}, 5.0), 4.508, 1.61);
  EXPECT_FALSE(standing.egoAtFault);
  EXPECT_NE(standing.reason.find("stood"), std::string::npos) << standing.reason;
  // A faster car from behind into the moving ego's rear.
  const auto rear = collisionFault(event({{0, 0}, 0}, 5.0, {{-4.4, 0}, 0}, 9.0), 4.508, 1.61);
  EXPECT_FALSE(rear.egoAtFault);
  EXPECT_NE(rear.reason.find("behind"), std::string::npos) << rear.reason;
  // A crossing car's front into the ego's side (the ego's front clear of it).
  const auto side = collisionFault(event({{0, 0}, 0}, 5.0, {{0.3, -3.0}, 0.5 * std::numbers::pi}, 6.0), 4.508, 1.61);
  EXPECT_FALSE(side.egoAtFault) << side.reason;
}

// ---------------------------------------------------------------------------------------------
// Files the runner has not seen

/// A straight road along x: lanelet 1 (0..40 m) then lanelet 2 (40..140 m), 3.5 m wide around y 0.
std::string road() {
  return R"(  <lanelet id="1">
    <leftBound><point><x>0</x><y>1.75</y></point><point><x>40</x><y>1.75</y></point></leftBound>
    <rightBound><point><x>0</x><y>-1.75</y></point><point><x>40</x><y>-1.75</y></point></rightBound>
    <successor ref="2"/>
    <laneletType>urban</laneletType>
  </lanelet>
  <lanelet id="2">
    <leftBound><point><x>40</x><y>1.75</y></point><point><x>140</x><y>1.75</y></point></leftBound>
    <rightBound><point><x>40</x><y>-1.75</y></point><point><x>140</x><y>-1.75</y></point></rightBound>
    <predecessor ref="1"/>
    <laneletType>urban</laneletType>
  </lanelet>
)";
}

std::string problem(const std::string& goal, int initialStep = 0, double speed = 8.0, double x = 5.0) {
  return R"(  <planningProblem id="7">
    <initialState>
      <position><point><x>)" + std::to_string(x) + R"(</x><y>0</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>)" + std::to_string(initialStep) + R"(</exact></time>
      <velocity><exact>)" + std::to_string(speed) + R"(</exact></velocity>
      <yawRate><exact>0</exact></yawRate>
      <slipAngle><exact>0</exact></slipAngle>
    </initialState>
    <goalState>
)" + goal + R"(    </goalState>
  </planningProblem>
)";
}

fs::path writeScenario(const std::string& name, const std::string& body, const std::string& version = "2020a") {
  const fs::path dir = fs::temp_directory_path() / "arbiter-commonroad-test";
  fs::create_directories(dir);
  const fs::path file = dir / (name + ".xml");
  std::ofstream(file) << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<commonRoad timeStepSize=\"0.1\" commonRoadVersion=\""
                      << version << "\" author=\"arbiter\" affiliation=\"arbiter tests\" source=\"handmade\" benchmarkID=\"ZAM_"
                      << name << "-1_1_T-1\" date=\"2026-12-15\">\n"
                      << road() << body << "</commonRoad>\n";
  return file;
}

TEST(simulation_CommonRoadRun, AGoalOnlyByPositionIsLocatedOnTheMapAndReached) {
  // A rectangle 30..50 m along the road, no time, no obstacles: the run ends at the goal.
  const auto file = writeScenario("PositionGoal", problem(R"(      <position><rectangle><length>20</length><width>4</width><orientation>0</orientation><center><x>40</x><y>0</y></center></rectangle></position>
)"));
  Summary summary;
  const auto run = runCommonRoad(file, {}, &summary);
  ASSERT_TRUE(run.hasPlanningProblem);
  EXPECT_EQ(run.planningProblem, 7);
  // summary.json says what the run decided, not the drive's own route goal.
  EXPECT_TRUE(summary.goalReached);
  EXPECT_EQ(summary.end.rfind("goal reached at time step ", 0), 0u) << summary.end;
  EXPECT_TRUE(run.goal.reached) << run.goal.detail;
  EXPECT_EQ(run.end, "goal reached");
  EXPECT_NE(run.route.find("lanelets 1 -> "), std::string::npos) << run.route;
  EXPECT_TRUE(run.collisions.empty());
  EXPECT_TRUE(std::isinf(run.minDistance));
  // The ego's centre entered the goal (from 5 m at 8 m/s, the rectangle begins at 30 m).
  ASSERT_FALSE(run.trajectory.empty());
  EXPECT_GE(run.trajectory.back().x, 30.0);
  EXPECT_LE(run.trajectory.back().x, 50.0);
  EXPECT_EQ(run.trajectory.front().timeStep, 0);
  EXPECT_EQ(run.trajectory.back().timeStep, *run.goal.timeStep);
  EXPECT_TRUE(run.passed());
}

TEST(simulation_CommonRoadRun, AGoalOnlyByLaneletIsReachedWhenTheEgoIsOnIt) {
  const auto file = writeScenario("LaneletGoal", problem("      <position><lanelet ref=\"2\"/></position>\n"));
  const auto run = runCommonRoad(file, {});
  EXPECT_TRUE(run.goal.reached) << run.goal.detail;
  EXPECT_NE(run.route.find("lanelets 1 -> 2 ("), std::string::npos) << run.route;
  // On lanelet 2 means its centre beyond x = 40 (the outline counts).
  EXPECT_GE(run.trajectory.back().x, 40.0 - 1e-6);
}

TEST(simulation_CommonRoadRun, ATimeIntervalAlreadyPassedIsMissedAndSaysSo) {
  const auto file = writeScenario("PassedTime", problem(R"(      <position><lanelet ref="2"/></position>
      <time><intervalStart>0</intervalStart><intervalEnd>5</intervalEnd></time>
)", /*initialStep=*/10));
  const auto run = runCommonRoad(file, {});
  EXPECT_FALSE(run.goal.reached);
  EXPECT_EQ(run.end, "scenario time ended");
  EXPECT_NE(run.goal.detail.find("time: the goal's interval [0, 5] ended before the initial time step 10"), std::string::npos)
      << run.goal.detail;
  EXPECT_FALSE(run.passed());
  EXPECT_EQ(run.initialTimeStep, 10);
  EXPECT_EQ(run.trajectory.front().timeStep, 10);
}

TEST(simulation_CommonRoadRun, AMissedVelocityIsNamed) {
  // On lanelet 2 between 4 and 6 s, but at most 1 m/s there: the ego drives on at speed.
  const auto file = writeScenario("VelocityGoal", problem(R"(      <position><lanelet ref="2"/></position>
      <time><intervalStart>40</intervalStart><intervalEnd>60</intervalEnd></time>
      <velocity><intervalStart>0</intervalStart><intervalEnd>1</intervalEnd></velocity>
)"));
  const auto run = runCommonRoad(file, {});
  EXPECT_FALSE(run.goal.reached);
  EXPECT_EQ(run.endTimeStep, 60);
  EXPECT_EQ(run.trajectory.back().timeStep, 60);
  EXPECT_NE(run.goal.detail.find("velocity: "), std::string::npos) << run.goal.detail;
  EXPECT_EQ(run.goal.detail.find("position"), std::string::npos) << run.goal.detail;
  // V of SM1 measures against the goal interval's start (0: no offset, as the checker does).
  EXPECT_DOUBLE_EQ(run.costs.partial.at("V"), 0.0);
}

TEST(simulation_CommonRoadRun, AScenarioWithoutAPlanningProblemIsARowNotAFailure) {
  const auto file = writeScenario("NoProblem", "");
  const auto run = runCommonRoad(file, {});
  EXPECT_FALSE(run.hasPlanningProblem);
  EXPECT_EQ(run.note, "no planning problem");
  EXPECT_TRUE(run.passed());
  EXPECT_NE(resultsTable({run}).find("no planning problem"), std::string::npos);
}

TEST(simulation_CommonRoadRun, A2018bFileWithAStandingObstacleRuns) {
  // 2018b writes obstacles as <obstacle> with a role; a parked car on lanelet 2 at 120 m, the
  // goal lanelet 2 within 3 s: the ego reaches it long before the car.
  const std::string body = R"(  <obstacle id="11">
    <role>static</role>
    <type>parkedVehicle</type>
    <shape><rectangle><length>4.0</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position><point><x>120</x><y>0</y></point></position>
      <orientation><exact>0.0</exact></orientation>
      <time><exact>0</exact></time>
    </initialState>
  </obstacle>
)" + problem(R"(      <position><lanelet ref="2"/></position>
      <time><intervalStart>0</intervalStart><intervalEnd>60</intervalEnd></time>
)");
  const auto file = writeScenario("Static2018b", body, "2018b");
  const auto run = runCommonRoad(file, {});
  EXPECT_EQ(run.version, "2018b");
  EXPECT_TRUE(run.goal.reached) << run.goal.detail;
  EXPECT_TRUE(run.collisions.empty());
  EXPECT_GT(run.minDistance, 50.0);
  EXPECT_LT(run.minDistance, 120.0);
}

TEST(simulation_CommonRoadRun, AFileThatIsNotCommonRoadIsBadInputNamingIt) {
  const fs::path file = fs::temp_directory_path() / "arbiter-commonroad-test" / "not-commonroad.xml";
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n";
  try {
    runCommonRoad(file, {});
    FAIL() << "no error";
  } catch (const CommonRoadInputError& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

// A recorded car at 12 m/s from 2 m along the road, straight through where the ego starts from a
// standstill at 30 m: replayed, it drives into the ego's rear (not the ego's fault); reactive, it
// is an IDM agent that brakes behind the ego.
TEST(simulation_CommonRoadRun, AFasterCarFromBehindHitsTheReplayButNotTheReactiveRun) {
  std::string states;
  for (int k = 1; k <= 60; ++k) {
    states += "      <state><position><point><x>" + std::to_string(2.0 + 1.2 * k) +
              "</x><y>0</y></point></position><orientation><exact>0</exact></orientation><time><exact>" +
              std::to_string(k) + "</exact></time><velocity><exact>12</exact></velocity></state>\n";
  }
  const std::string body = R"(  <dynamicObstacle id="40">
    <type>car</type>
    <shape><rectangle><length>4.5</length><width>1.8</width></rectangle></shape>
    <initialState>
      <position><point><x>2</x><y>0</y></point></position>
      <orientation><exact>0</exact></orientation>
      <time><exact>0</exact></time>
      <velocity><exact>12</exact></velocity>
    </initialState>
    <trajectory>
)" + states + R"(    </trajectory>
  </dynamicObstacle>
)" + problem(R"(      <position><lanelet ref="2"/></position>
      <time><intervalStart>50</intervalStart><intervalEnd>60</intervalEnd></time>
)", 0, 0.0, 30.0);
  const auto file = writeScenario("FromBehind", body);
  const auto replayed = runCommonRoad(file, {});
  ASSERT_FALSE(replayed.collisions.empty());
  EXPECT_EQ(replayed.collisions.front().obstacle, 40);
  EXPECT_FALSE(replayed.collisions.front().egoAtFault) << replayed.collisions.front().reason;
  EXPECT_EQ(replayed.atFaultCollisions(), 0);
  CommonRoadOptions reactive;
  reactive.reactive = true;
  const auto run = runCommonRoad(file, reactive);
  EXPECT_TRUE(run.reactive);
  EXPECT_TRUE(run.collisions.empty()) << run.collisions.front().reason;
  EXPECT_GT(run.minDistance, 0.0);
  EXPECT_LT(run.minDistance, 20.0);  // it came close: it was there, as an agent
}

// ---------------------------------------------------------------------------------------------
// The solution file

TEST(simulation_CommonRoadSolution, HasTheElementsAndFieldsCommonRoadRequires) {
  const auto file = writeScenario("Solution", problem("      <position><lanelet ref=\"2\"/></position>\n"));
  const auto run = runCommonRoad(file, {});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(solutionXml(run, "WX1").c_str()));
  const auto root = doc.child("CommonRoadSolution");
  ASSERT_TRUE(root);
  // benchmark_id: vehicle model and type, cost function, scenario id, version.
  EXPECT_STREQ(root.attribute("benchmark_id").value(), "KS2:WX1:ZAM_Solution-1_1_T-1:2020a");
  EXPECT_TRUE(root.attribute("computation_time"));
  const auto trajectories = root.children("ksTrajectory");
  ASSERT_EQ(std::distance(trajectories.begin(), trajectories.end()), 1);
  const auto tr = root.child("ksTrajectory");
  EXPECT_STREQ(tr.attribute("planningProblem").value(), "7");
  int expected = 0;
  for (const auto& s : tr.children()) {
    EXPECT_STREQ(s.name(), "ksState");
    std::vector<std::string> names;
    for (const auto& f : s.children()) names.emplace_back(f.name());
    EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "steeringAngle", "velocity", "orientation", "time"}));
    for (const auto& f : s.children()) {
      char* end = nullptr;
      std::strtod(f.child_value(), &end);
      EXPECT_EQ(*end, '\0') << f.name() << " '" << f.child_value() << "' is not a number";
    }
    // Consecutive integer time steps from the initial one.
    EXPECT_EQ(s.child("time").text().as_int(-1), expected++);
  }
  EXPECT_EQ(expected, static_cast<int>(run.trajectory.size()));
  EXPECT_GT(expected, 1);
}

// ---------------------------------------------------------------------------------------------
// A real scenario (../shared/data) and the JSON round trip merge relies on

TEST(simulation_CommonRoadRun, AngletReachesItsGoalAndItsResultsRoundTrip) {
  const auto path = geometry::test::sharedData("commonroad/FRA_Anglet-1_1_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const auto run = runCommonRoad(path, {});
  EXPECT_EQ(run.planningProblem, 1);
  // Its goal is only a time step (33): reached if the ego is anywhere then.
  EXPECT_TRUE(run.goal.reached) << run.goal.detail;
  EXPECT_EQ(run.goal.timeStep, 33);
  EXPECT_EQ(run.atFaultCollisions(), 0);
  EXPECT_EQ(run.ticksWithoutDecision, 0u);
  EXPECT_EQ(run.invariantViolations, 0u);
  const auto back = parseResults(resultsJson({run}), "results.json");
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(resultsTable(back), resultsTable({run}));
  EXPECT_EQ(runJson(back.front()), runJson(run));
}

// The initial state of USA_Peach lies where the straight lanelet 43634 (no successor) and the left
// turn 43648 overlap; the goal is beyond the turn. The best-aligned lanelet was the straight one,
// and the run was refused ("no route from lanelet 43634").
TEST(simulation_CommonRoadRun, PeachStartsOnTheTurnThatLeadsToItsGoal) {
  const auto path = geometry::test::sharedData("commonroad/USA_Peach-4_8_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const auto run = runCommonRoad(path, {});
  ASSERT_TRUE(run.hasPlanningProblem);
  EXPECT_EQ(run.route.rfind("lanelets 43648 -> 43616", 0), 0u) << run.route;
}

}  // namespace
}  // namespace arbiter::simulation
