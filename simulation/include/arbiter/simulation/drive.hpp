#pragma once
// What `arbiter drive` needs around the Simulation: the drive's setup from the command line's
// choices (the embedded town's default routes, or a map file with --from/--to or a random
// route), the summary as JSON (the keys of issue #13), the pictures (timeline.svg: the active
// behavior over time with the speed below and the decision points marked, as PAPER.md's figure;
// map.svg: the driven path coloured by behavior, the other agents' paths, the lane changes, a
// legend and a scale bar) and the exit code a drive earns.

#include <cstdint>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "arbiter/simulation/simulator.hpp"
#include "arbiter/simulation/town.hpp"

namespace arbiter::simulation {

/// Bad input of a drive (a map, a lanelet or a route that does not exist); the message names it.
class DriveInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DriveRequest {
  std::string mapFile;  ///< empty: the embedded town
  std::optional<geometry::GeoPoint> origin;  ///< projection origin of a Lanelet2 file
  bool lenient = false;
  std::optional<Id> from;  ///< start lanelet (with `to`)
  std::optional<Id> to;
  std::optional<std::uint64_t> randomRoute;  ///< seed of a random route on the map
  behaviors::GraphKind graph = behaviors::GraphKind::Full;
  std::string scenario;  ///< a town scenario (scenario.hpp); it picks the route it happens on
};

/// The setup a request names. Throws DriveInputError for a map that cannot be loaded, an
/// unknown lanelet, two lanelets without a route between them, a map without any route, an
/// unknown scenario (the message lists the valid ones).
DriveSetup makeDriveSetup(const DriveRequest& request);
/// A town scenario's setup (townScenarioDrive): its short route, the ego at its start and speed.
DriveSetup scenarioSetup(const DriveRequest& request);
/// The configuration a scenario drive starts from: the full graph, no random traffic or
/// pedestrians (the scenario's objects only, so that its situation is the one described), and
/// the scenario's duration as the time limit.
SimulationConfig scenarioConfig(const std::string& scenario);

/// The summary with the keys of issue #13 (route_length_m, distance_m, ..., behaviors).
std::string summaryJson(const Summary& summary);

/// 0, or 1 for a collision, leaving the road, a tick without a decision, an invariant violation
/// or a contract breach (issue #13).
int exitCode(const Summary& summary);

void writeTimelineSvg(std::ostream& out, const Simulation& simulation);
void writeMapSvg(std::ostream& out, const Simulation& simulation);

}  // namespace arbiter::simulation
