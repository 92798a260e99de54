// trace.jsonl's viewer fields (recording.hpp, TickWriter): the decision's trajectory and corridor
// written only when they change (null for a command without a corridor), the model's predictions
// of the other objects, the expected damage of the emergency options evaluated this tick; all
// rounded and decimated within 5 cm. The replay reads traces with and without them.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "arbiter/simulation/drive.hpp"
#include "arbiter/simulation/recording.hpp"

namespace arbiter::simulation {
namespace {

using Json = nlohmann::ordered_json;

/// A trajectory along a quarter circle of radius 30 m, a point every 0.1 s at 10 m/s.
planners::Trajectory arc() {
  planners::Trajectory t;
  for (int i = 0; i <= 47; ++i) {
    const double a = i * (10.0 * 0.1 / 30.0);
    planners::TrajectoryPoint p;
    p.time = 0.1 * i;
    p.position = {30.0 * std::sin(a), 30.0 - 30.0 * std::cos(a)};
    p.heading = a;
    p.speed = 10.0;
    t.points.push_back(p);
  }
  return t;
}

geometry::Polyline straight(double y, int points) {
  std::vector<Point2> pts;
  for (int i = 0; i < points; ++i) pts.push_back({1.0 * i, y});
  return geometry::Polyline(pts);
}

behaviors::Command corridorCommand(double y) {
  behaviors::Command c;
  c.trajectory = arc();
  behaviors::CorridorCommand cc;
  cc.corridor.left = straight(y + 1.75, 100);
  cc.corridor.right = straight(y - 1.75, 100);
  cc.corridor.reference = straight(y, 100);
  c.corridor = cc;
  return c;
}

double segmentDistance(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = b - a;
  const double u = std::clamp(geometry::dot(p - a, ab) / geometry::dot(ab, ab), 0.0, 1.0);
  return geometry::distance(p, a + ab * u);
}

/// The farthest any original point lies from the decimated polyline.
double deviation(const std::vector<Point2>& original, const Json& rows, std::size_t xAt) {
  double worst = 0.0;
  for (const auto& p : original) {
    double best = 1e9;
    for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
      const Point2 a{rows[k][xAt].get<double>(), rows[k][xAt + 1].get<double>()};
      const Point2 b{rows[k + 1][xAt].get<double>(), rows[k + 1][xAt + 1].get<double>()};
      best = std::min(best, segmentDistance(p, a, b));
    }
    worst = std::max(worst, best);
  }
  return worst;
}

bool centimetres(double v) { return std::abs(v * 100.0 - std::round(v * 100.0)) < 1e-6; }

TEST(Recording, TheCommandsTrajectoryAndCorridorAreWrittenWhenTheyChange) {
  behaviors::Environment env;
  arbitration::DecisionTrace trace;
  TickWriter writer;
  const auto a = corridorCommand(0.0);
  const Json first = Json::parse(writer.write(env, {}, trace, &a, nullptr));
  ASSERT_TRUE(first.contains("trajectory"));
  ASSERT_TRUE(first.contains("corridor"));
  // Decimated within 5 cm of the original, rounded to centimetres: a straight bound keeps its
  // two ends, the arc a handful of its 48 points.
  EXPECT_EQ(first["corridor"]["left"], Json::parse("[[0,1.75],[99,1.75]]"));
  EXPECT_EQ(first["corridor"]["reference"].size(), 2u);
  const Json& rows = first["trajectory"];
  EXPECT_LT(rows.size(), 20u);
  EXPECT_GT(rows.size(), 4u);
  std::vector<Point2> original;
  for (const auto& p : a.trajectory.points) original.push_back({p.position.x(), p.position.y()});
  EXPECT_LE(deviation(original, rows, 1), 0.05 + 0.01);
  for (const auto& r : rows) {
    ASSERT_EQ(r.size(), 6u);  // t, x, y, yaw, v, a
    EXPECT_TRUE(centimetres(r[1].get<double>()) && centimetres(r[2].get<double>())) << r.dump();
  }
  EXPECT_EQ(rows.front()[0].get<double>(), 0.0);
  EXPECT_NEAR(rows.back()[0].get<double>(), 4.7, 1e-9);

  // The same command again: nothing new to write; the last one written stays in force.
  env.time = 0.1;
  const Json same = Json::parse(writer.write(env, {}, trace, &a, nullptr));
  EXPECT_FALSE(same.contains("trajectory"));
  EXPECT_FALSE(same.contains("corridor"));
  // No decision: the simulator keeps driving the last trajectory, so nothing changes either.
  const Json none = Json::parse(writer.write(env, {}, trace, nullptr, nullptr));
  EXPECT_FALSE(none.contains("trajectory"));
  EXPECT_FALSE(none.contains("corridor"));
  // Another corridor is written; a command without one writes null, once.
  const auto b = corridorCommand(3.5);
  const Json moved = Json::parse(writer.write(env, {}, trace, &b, nullptr));
  EXPECT_FALSE(moved.contains("trajectory"));
  EXPECT_EQ(moved["corridor"]["left"], Json::parse("[[0,5.25],[99,5.25]]"));
  behaviors::Command stop;
  stop.kind = behaviors::CommandKind::Trajectory;
  stop.trajectory = arc();
  stop.trajectory.points.resize(10);
  const Json maneuver = Json::parse(writer.write(env, {}, trace, &stop, nullptr));
  ASSERT_TRUE(maneuver.contains("corridor"));
  EXPECT_TRUE(maneuver["corridor"].is_null());
  ASSERT_TRUE(maneuver.contains("trajectory"));
  EXPECT_FALSE(Json::parse(writer.write(env, {}, trace, &stop, nullptr)).contains("corridor"));
  // A value that rounds to zero from below is written as 0, not -0.
  behaviors::Command level = stop;
  for (auto& p : level.trajectory.points) p.heading = -0.0001;
  const std::string text = writer.write(env, {}, trace, &level, nullptr);
  EXPECT_EQ(text.find("-0.0"), std::string::npos) << text.substr(0, 400);
  EXPECT_EQ(text.find("-0,"), std::string::npos) << text.substr(0, 400);
}

TEST(Recording, PredictionsOfTheModelAndTheDamageOfThisTickAreWritten) {
  behaviors::Environment env;
  env.time = 2.0;
  behaviors::Object modelled;
  modelled.id = 7;
  behaviors::Object recorded;
  recorded.id = 8;
  for (int i = 0; i <= 20; ++i) {
    const double t = 2.0 + 0.25 * i;
    modelled.prediction.push_back({t, {{10.0 + 2.5 * i, 3.0}, 0.0}, 10.0});
    recorded.prediction.push_back({t, {{0.0, 1.0 * i}, 1.5707963267948966}, 4.0});
  }
  env.objects = {modelled, recorded};
  behaviors::SharedMemory memory;
  memory.damage["EmergencyStop"] = {2.0, behaviors::DamageEstimate{0.125, 0.0, {}, "stop"}};
  memory.damage["EvadeObject"] = {1.9, behaviors::DamageEstimate{0.5, 0.0, {}, "left"}};  // an earlier tick's
  arbitration::DecisionTrace trace;
  TickWriter writer;
  const Json j = Json::parse(writer.write(env, {false, true}, trace, nullptr, &memory));
  // The model's prediction for the viewer, decimated (a straight line keeps its ends) ...
  EXPECT_EQ(j["objects"][0]["predicted"], Json::parse("[[2,10,3],[7,60,3]]"));
  EXPECT_FALSE(j["objects"][0].contains("prediction"));
  // ... the recorded one exactly, as the replay needs it, and not twice.
  EXPECT_EQ(j["objects"][1]["prediction"].size(), 21u);
  EXPECT_FALSE(j["objects"][1].contains("predicted"));
  EXPECT_EQ(j["damage"], Json::parse(R"({"EmergencyStop":0.125})"));
  env.time = 2.1;
  EXPECT_FALSE(Json::parse(writer.write(env, {false, true}, trace, nullptr, &memory)).contains("damage"));
}

TEST(Recording, TheReplayReadsTracesWithAndWithoutTheViewerFields) {
  DriveRequest request;
  request.graph = behaviors::GraphKind::Experiment;
  SimulationConfig config;
  config.graph = request.graph;
  Simulation sim(makeDriveSetup(request), config);  // the default seed: traffic in sight from the start
  std::vector<std::string> lines;
  sim.setTraceSink([&](const std::string& l) { lines.push_back(l); });
  for (int k = 0; k < 60; ++k) sim.tick();
  ASSERT_EQ(lines.size(), 61u);
  const Json first = Json::parse(lines[1]);
  EXPECT_TRUE(first.contains("trajectory"));
  EXPECT_TRUE(first.contains("corridor"));
  // The traffic's futures by the drive's model are written (a standing pedestrian has none).
  std::size_t predicted = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const Json line = Json::parse(lines[i]);
    for (const auto& o : line["objects"]) {
      if (o.contains("predicted")) ++predicted;
      EXPECT_FALSE(o.contains("prediction")) << "no recorded futures in the town's traffic";
    }
  }
  EXPECT_GT(predicted, 0u);

  const auto path = std::filesystem::temp_directory_path() / "arbiter_recording_test_trace.jsonl";
  const auto replay = [&](bool strip) {
    std::ofstream out(path);
    out << lines[0] << '\n';
    for (std::size_t i = 1; i < lines.size(); ++i) {
      Json j = Json::parse(lines[i]);
      if (strip) {
        // A trace of before the viewer's fields.
        for (const char* key : {"trajectory", "corridor", "damage"}) j.erase(key);
        for (auto& o : j["objects"]) o.erase("predicted");
      }
      out << j.dump() << '\n';
    }
    out.close();
    return replayDriveTrace(path);
  };
  const auto with = replay(false);
  EXPECT_EQ(with.ticks, 60u);
  EXPECT_EQ(with.mismatches, 0u) << with.firstMismatch;
  const auto without = replay(true);
  EXPECT_EQ(without.ticks, 60u);
  EXPECT_EQ(without.mismatches, 0u) << without.firstMismatch;
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace arbiter::simulation

namespace arbiter::simulation {
namespace {

/// The message parseHeader or parseTick throws for `line` ("" if it accepts it).
template <typename Parse>
std::string errorOf(Parse parse, const std::string& line) {
  try {
    parse(line);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

// A damaged trace gets a message naming the element that is wrong (found by the campaign's
// probes of `arbiter drive --replay`, issue #16), never nlohmann-json's own text
// ("[json.exception.type_error.302] type must be string"), which names no element.
TEST(Recording, DamagedTraceLinesNameTheElementThatIsWrong) {
  const auto header = [](const std::string& map) {
    return R"({"format":"arbiter-drive-trace","version":1,"map":)" + map +
           R"(,"origin":[49,8.4],"graph":"full","via":[[1,false]],"replanPeriod":0.5})";
  };
  const auto parseH = [](const std::string& l) { parseHeader(l); };
  EXPECT_EQ(errorOf(parseH, header("\"town\"")), "");
  EXPECT_EQ(errorOf(parseH, header("5")), "line 1 (header): \"map\" is not a string");
  const std::string badVia = R"({"format":"arbiter-drive-trace","map":"town","origin":[49,8.4],"graph":"full","via":[[1]],"replanPeriod":0})";
  EXPECT_NE(errorOf(parseH, badVia).find("an element of \"via\""), std::string::npos) << errorOf(parseH, badVia);

  const auto tick = [](const std::string& objects, const std::string& lights) {
    return R"({"tick":1,"time":0,"ego":{"x":0,"y":0,"yaw":0,"speed":0,"acceleration":0,"curvature":0,"steering":0},"objects":)" +
           objects + R"(,"lights":)" + lights + R"(,"decision":{}})";
  };
  const auto parseT = [](const std::string& l) { parseTick(l); };
  const std::string car = R"({"id":7,"type":"car","length":4.5,"width":1.8,"x":1,"y":2,"yaw":0,"speed":3,"acceleration":0})";
  EXPECT_EQ(errorOf(parseT, tick("[" + car + "]", R"([[3,"red"]])")), "");
  EXPECT_EQ(errorOf(parseT, tick(R"([{"id":7}])", "[]")), "tick line: object 7: missing \"type\"");
  EXPECT_EQ(errorOf(parseT, tick(R"([{"id":7,"type":"car","length":-1,"width":1.8,"x":1,"y":2,"yaw":0,"speed":3,"acceleration":0}])", "[]")),
            "tick line: object 7: \"length\" and \"width\" must be > 0");
  EXPECT_EQ(errorOf(parseT, tick(R"([{"id":7,"type":"car","length":4.5,"width":"x","x":1,"y":2,"yaw":0,"speed":3,"acceleration":0}])", "[]")),
            "tick line: object 7: \"width\" is not a number");
  EXPECT_EQ(errorOf(parseT, tick("[]", "[[1]]")), "tick line: an element of \"lights\" ([id, colour]) is not an array of 2");
  EXPECT_EQ(errorOf(parseT, tick("[]", R"([[1,"red"]])").replace(8, 1, "\"a\"")), "tick line: \"tick\" is not a whole number");
  // A number beyond the range of a double: nlohmann-json's out_of_range, once let through.
  EXPECT_EQ(errorOf(parseT, tick("[]", "[]").replace(8, 1, "1e999")).rfind("not JSON: ", 0), 0u);
  EXPECT_EQ(errorOf(parseH, header("\"town\",\"seed\":1e999")).rfind("line 1: not JSON: ", 0), 0u);
}

}  // namespace
}  // namespace arbiter::simulation
