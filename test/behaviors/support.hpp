#pragma once
// Situations for the behavior tests: the shared real maps (skipped where ../shared/data is
// absent), the ego placed on a lanelet, objects placed on lanelets with constant-velocity
// predictions along their lane.

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <string>

#include "arbiter/arbitration/print.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/geometry/load.hpp"

namespace arbiter::behaviors::test {

inline std::filesystem::path sharedData(const std::string& name) {
  return std::filesystem::path(ARBITER_SHARED_DATA_DIR) / name;
}

/// The map of a shared data file, loaded once per process; nullptr when the file is absent.
std::shared_ptr<const DrivingMap> sharedMap(const std::string& name);

/// The pose at arc length s of a directed lanelet's centre line, heading along it.
Pose2 poseOn(const DrivingMap& map, LaneletRef lanelet, double s, double lateral = 0.0);

/// A snapshot with the ego on `lanelet` at arc length s and `speed`, a route from there to `goal`
/// (nullopt: no route), the time t. prepare() is called.
Environment situation(std::shared_ptr<const DrivingMap> map, LaneletRef lanelet, double s, double speed,
                      std::optional<LaneletRef> goal, double t = 0.0);

/// A vehicle on `lanelet` at arc length s driving along the lane at `speed`, predicted for 5 s at
/// constant speed along the lanelet's centre line and its first successors.
Object vehicleOn(const DrivingMap& map, Id id, LaneletRef lanelet, double s, double speed, double t = 0.0,
                 ObjectType type = ObjectType::Car);

/// Adds the object and prepares the snapshot again.
void add(Environment& env, Object object);

/// The decision trace of the graph's last tick, as text (for failure messages).
std::string traceText(const DrivingGraph& graph);

}  // namespace arbiter::behaviors::test

#define ARBITER_REQUIRE_MAP(map, name)                                          \
  auto map = ::arbiter::behaviors::test::sharedMap(name);                       \
  if (!map) GTEST_SKIP() << "real data absent: " << ::arbiter::behaviors::test::sharedData(name)
