// The closed loop: a drive is deterministic for a seed, its trace replays decision for decision,
// its summary and exit code follow from what happened, and bad input is named.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "arbiter/simulation/drive.hpp"
#include "arbiter/simulation/recording.hpp"

namespace arbiter::simulation {
namespace {

std::vector<std::string> drive(std::uint64_t seed, int ticks, SimulationConfig config = {}) {
  DriveRequest request;
  request.graph = behaviors::GraphKind::Experiment;
  config.graph = request.graph;
  config.seed = seed;
  config.traffic.vehicles = 20;
  Simulation sim(makeDriveSetup(request), config);
  std::vector<std::string> lines;
  sim.setTraceSink([&](const std::string& l) { lines.push_back(l); });
  for (int k = 0; k < ticks && !sim.finished(); ++k) sim.tick();
  return lines;
}

TEST(Drive, TheSameSeedGivesTheSameDriveAndAnotherSeedOtherTraffic) {
  const auto a = drive(7, 60);
  const auto b = drive(7, 60);
  ASSERT_EQ(a.size(), 61u);  // the header and 60 ticks
  EXPECT_EQ(a, b);
  const auto c = drive(8, 60);
  EXPECT_NE(a, c);
}

TEST(Drive, TheFullGraphDoesNotArriveWhereItStarts) {
  // Regression: the full route is a loop from a parking lot back to it, and the ego standing in
  // the lot at the start counted as "parked at the goal": the default drive ended after 5 s,
  // 0 m driven, goal reached, exit 0.
  DriveRequest request;
  request.graph = behaviors::GraphKind::Full;
  SimulationConfig config;
  config.graph = request.graph;
  config.seed = 1;
  config.traffic.vehicles = 0;
  Simulation sim(makeDriveSetup(request), config);
  for (int k = 0; k < 120 && !sim.finished(); ++k) sim.tick();
  EXPECT_FALSE(sim.finished()) << "ended after " << sim.summary().simTime << " s";
  EXPECT_FALSE(sim.summary().goalReached);
}

TEST(Drive, TheTraceReplaysDecisionForDecision) {
  const auto lines = drive(3, 80);
  const auto path = std::filesystem::temp_directory_path() / "arbiter_drive_test_trace.jsonl";
  {
    std::ofstream out(path);
    for (const auto& l : lines) out << l << '\n';
  }
  const ReplayReport report = replayDriveTrace(path);
  EXPECT_EQ(report.ticks, 80u);
  EXPECT_EQ(report.mismatches, 0u) << report.firstMismatch;
  // A trace whose decisions were tampered with does not replay.
  std::string tampered = lines[40];
  const auto at = tampered.find("\"decided\":true");
  ASSERT_NE(at, std::string::npos);
  tampered.replace(at, 14, "\"decided\":false");
  {
    std::ofstream out(path);
    for (std::size_t i = 0; i < lines.size(); ++i) out << (i == 40 ? tampered : lines[i]) << '\n';
  }
  EXPECT_EQ(replayDriveTrace(path).mismatches, 1u);
  std::filesystem::remove(path);
}

TEST(Drive, BadInputIsNamed) {
  DriveRequest r;
  r.from = 999999;
  r.to = 320;
  try {
    makeDriveSetup(r);
    FAIL() << "no error";
  } catch (const DriveInputError& e) {
    EXPECT_NE(std::string(e.what()).find("no lanelet 999999 (--from)"), std::string::npos) << e.what();
  }
  r = {};
  r.mapFile = "/nonexistent/map.osm";
  EXPECT_THROW(makeDriveSetup(r), DriveInputError);
}

TEST(Drive, ExitCodeFollowsTheSummary) {
  Summary s;
  EXPECT_EQ(exitCode(s), 0);
  s.collisions = 1;
  EXPECT_EQ(exitCode(s), 1);
  s = {};
  s.ticksWithoutDecision = 1;
  EXPECT_EQ(exitCode(s), 1);
  s = {};
  s.offroadTicks = 2;
  EXPECT_EQ(exitCode(s), 1);
  const std::string json = summaryJson(Summary{});
  for (const char* key : {"map", "route_length_m", "distance_m", "sim_time_s", "wall_time_s", "realtime_factor", "ticks",
                          "ticks_without_decision", "goal_reached", "collisions", "offroad_ticks", "red_light_violations",
                          "contract_breaches", "invariant_violations", "min_ttc_s", "max_abs_jerk", "lane_changes", "behaviors"}) {
    EXPECT_NE(json.find(std::string("\"") + key + "\""), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace arbiter::simulation
