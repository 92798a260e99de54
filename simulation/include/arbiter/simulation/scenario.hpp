#pragma once
// Scenarios: objects that are not traffic. Scripted events on the town, triggered by the ego's
// approach (issue #12's emergency situations and #13's events), and obstacles recorded in a
// CommonRoad file, replayed state by state.
//
// Town scenarios (`arbiter drive --scenario NAME`): issue #12's emergency situations and #13's
// scripted events, each on a short route through the place where it happens, the ego starting
// there at speed (townScenarioDrive), so that a drive simulates only the seconds it needs.
// townScenarios() lists them with one line each (`arbiter drive --help` prints it; the table of
// docs/simulation.md and docs/emergency.md says the same):
//   evade-pedestrian  A westbound at 50 km/h, a pedestrian steps out from the kerb 25 m ahead and
//                     walks across; the lane to the left is free; a car follows 18 m behind
//   evade-blocked     the same without the follower, with a truck driving beside the ego in the
//                     lane to the left (evading is blocked)
//   unavoidable       W northbound at 50 km/h in the middle of three lanes: three cars standing
//                     across all lanes come into view 11 m ahead
//   false-alarm       A westbound at 50 km/h: a ghost car 15 m ahead for one decision period
//   cut-in            on the highway at 100 km/h a car from the left lane cuts in 8 m ahead,
//                     15 km/h slower
//   blocked-lane      a construction barrier closes A's right lane 110 m ahead
//   stalled-car       the car 45 m ahead on E southbound brakes to a standstill and stays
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

struct TownScenarioInfo {
  std::string name;
  std::string summary;  ///< one line: the situation
  double duration = 0.0;  ///< s a drive of it needs (its time limit)
};

/// The town scenarios, in the order of the header's list.
const std::vector<TownScenarioInfo>& townScenarios();
/// Their names, in the same order.
std::vector<std::string> townScenarioNames();
/// "evade-pedestrian, evade-blocked, ...": for messages that list the valid names.
std::string townScenarioList();

/// Where a town scenario is driven: the route's waypoints (RoutingGraph::routeThrough), the
/// ego's start on it and its speed there.
struct TownScenarioDrive {
  std::vector<geometry::LaneletRef> via;
  Pose2 start;
  double startSpeed = 0.0;  ///< m/s
};
/// A town scenario by name; nullptr for an unknown one.
const TownScenarioInfo* findTownScenario(const std::string& name);

/// A town scenario's drive; nullopt for an unknown name.
std::optional<TownScenarioDrive> townScenarioDrive(const std::string& name, const TownInfo& town,
                                                   const geometry::LaneletMap& map);
/// A town scenario's objects by name; nullptr for an unknown name.
std::unique_ptr<Scenario> makeTownScenario(const std::string& name, const TownInfo& town,
                                           std::shared_ptr<const behaviors::DrivingMap> map);

/// The obstacles of a CommonRoad scenario, as recorded: each dynamic obstacle exists from its
/// initial time step to its last recorded one, interpolated linearly between states, and carries
/// its recorded future (the ego's perception predicts it exactly: the replay is not reactive);
/// static obstacles stand all the time.
std::unique_ptr<Scenario> recordedObstacles(const geometry::Scenario& scenario);

}  // namespace arbiter::simulation
