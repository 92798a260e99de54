#pragma once
// Scenarios: objects that are not traffic. Scripted events on the town, triggered by the ego's
// approach (issue #12's emergency situations and #13's events), and obstacles recorded in a
// CommonRoad file, replayed state by state.
//
// Town scenarios (`arbiter drive --scenario NAME`, on the full graph's default route):
//   evade-pedestrian  on A westbound at 50 km/h, a pedestrian steps out from the kerb 25 m ahead
//                     and walks across; the adjacent lane is free
//   evade-blocked     the same, with a truck in the adjacent lane beside the ego (evading is
//                     blocked)
//   cut-in            on the highway a car from the left lane cuts in 8 m ahead, 15 km/h slower
//   blocked-lane      a construction barrier closes A's right lane ahead (a lane change passes it)
//   stalled-car       the car ahead on E southbound brakes to a standstill and stays (hazards on)
// Each describes itself in status(): when it was triggered and where.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/behaviors/environment.hpp"
#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/simulation/prediction.hpp"
#include "arbiter/simulation/town.hpp"
#include "arbiter/simulation/traffic.hpp"

namespace arbiter::simulation {

class Scenario {
 public:
  virtual ~Scenario() = default;
  virtual std::string name() const = 0;
  /// The scenario's objects at time t (called every simulation step, times increasing).
  virtual std::vector<ObjectState> objects(double t, const EgoView& ego) = 0;
  /// What has happened so far, one line ("triggered at 31.2 s, 25 m ahead of the ego").
  virtual std::string status() const = 0;
};

/// The names of the town scenarios.
std::vector<std::string> townScenarioNames();
/// A town scenario by name; nullptr for an unknown name.
std::unique_ptr<Scenario> makeTownScenario(const std::string& name, const TownInfo& town,
                                           std::shared_ptr<const behaviors::DrivingMap> map);

/// The obstacles of a CommonRoad scenario, as recorded: each dynamic obstacle exists from its
/// initial time step to its last recorded one, interpolated linearly between states, and carries
/// its recorded future (the ego's perception predicts it exactly: the replay is not reactive);
/// static obstacles stand all the time.
std::unique_ptr<Scenario> recordedObstacles(const geometry::Scenario& scenario);

}  // namespace arbiter::simulation
