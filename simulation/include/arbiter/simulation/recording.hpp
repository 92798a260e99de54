#pragma once
// trace.jsonl, the record of a drive: a header line, then one line per decision tick with the
// snapshot the graph decided on (time, ego state, objects, traffic-light states) and the
// decision trace (verification::writeTraceLine's JSON). Numbers are written in their shortest
// round-trip form, so a replay rebuilds every snapshot bit for bit.
//
//   {"format":"arbiter-drive-trace","version":1,"map":"town","origin":[49,8.4],"graph":"full",
//    "via":[[12,false],...],"parkingGoal":{"x":..,"y":..,"yaw":..,"area":..},"replanPeriod":0.5,
//    "seed":1,"scenario":"","prediction":"constant velocity along the lane","nodes":[names]}
//   {"tick":1,"time":0,"ego":{"x":..,"y":..,"yaw":..,"speed":..,"acceleration":..,"curvature":..,
//    "steering":..},"objects":[{"id":1001,"type":"car","length":4.5,"width":1.8,"x":..,"y":..,
//    "yaw":..,"speed":..,"acceleration":..}],"lights":[[7001,"green"],...],"parkingGoal":false,
//    "decision":{...}}
// "parkingGoal" says whether the header's parking goal was in the snapshot (the simulator hands
// it to the behaviors once the ego reaches the route's goal lanelet).
// An object whose future is known (a recorded CommonRoad obstacle) carries "prediction":
// [[t,x,y,yaw,v],...]; the others are predicted again by the drive's prediction model.
//
// For the viewer (docs/viewer.md), TickWriter adds what the replay does not read: the other
// objects' predictions by the drive's model ("predicted": [[t,x,y],...]), the decision's
// trajectory ("trajectory": [[t,x,y,yaw,v,a],...]) and corridor ("corridor": {"left","right",
// "reference"}: [[x,y],...], null for a command without one), each written only when it differs
// from the last one written (the last one written stays in force, as the simulator keeps driving
// its last trajectory), and the expected damage of the emergency options evaluated this tick
// ("damage": {"EmergencyStop": 0.12, ...}). These are rounded (positions to centimetres) and
// decimated: a polyline keeps only the points that leave it more than 5 cm off its shape.
//
// replayDriveTrace runs the recorded snapshots through a fresh graph of the same kind and
// parameters and compares each tick's decision trace with the recorded one.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/trace.hpp"
#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/geometry/projection.hpp"

namespace arbiter::simulation {

struct TraceHeader {
  std::string map = "town";  ///< "town" (the embedded map) or a map file
  geometry::GeoPoint origin;
  bool lenient = false;
  std::string graph = "full";
  std::vector<geometry::LaneletRef> via;  ///< the route: geometry::RoutingGraph::routeThrough(via)
  std::optional<behaviors::ParkingGoal> parkingGoal;
  double replanPeriod = 0.0;
  std::uint64_t seed = 0;
  std::string scenario;
  std::string prediction;
  std::vector<std::string> nodes;  ///< the graph's node names, in index order
};

std::string writeHeader(const TraceHeader& header);
/// Throws std::runtime_error naming the problem.
TraceHeader parseHeader(std::string_view line);

/// One tick's line. `known` flags the objects whose prediction was known (written out).
std::string writeTick(const behaviors::Environment& env, const std::vector<bool>& known,
                      const arbitration::DecisionTrace& trace);

/// The tick lines of one drive with the viewer's fields. `command` is the decision's (null
/// without a decision); `memory` the stack's, whose damage records of this tick's time are the
/// emergency options evaluated this tick (null: no "damage").
class TickWriter {
 public:
  std::string write(const behaviors::Environment& env, const std::vector<bool>& known,
                    const arbitration::DecisionTrace& trace, const behaviors::Command* command,
                    const behaviors::SharedMemory* memory);

 private:
  std::string lastTrajectory_;
  std::string lastCorridor_ = "null";  ///< nothing written yet counts as no corridor
};

struct RecordedTick {
  std::uint64_t tick = 0;
  double time = 0.0;
  behaviors::EgoState ego;
  std::vector<behaviors::Object> objects;  ///< predictions only where recorded
  std::vector<bool> known;
  std::vector<behaviors::TrafficLightState> lights;
  bool parkingGoal = true;  ///< the header's parking goal was known to the behaviors this tick
  std::string decision;  ///< the decision trace's JSON, re-serialized canonically
  // The viewer's fields are accepted and not read: the replay recomputes all of them.
};

/// Throws std::runtime_error naming the problem.
RecordedTick parseTick(std::string_view line);

/// The canonical text of a decision trace line (parsed and dumped, for comparisons).
std::string canonicalDecision(std::string_view traceLineJson);

struct ReplayReport {
  std::size_t ticks = 0;
  std::size_t mismatches = 0;
  std::string firstMismatch;  ///< "tick 812: node 'ChangeLaneRight' ..." or ""
};

/// Loads the map a header names ("town" or a file, projected around the header's origin).
using MapLoader = std::function<std::shared_ptr<const behaviors::DrivingMap>(const TraceHeader&)>;
MapLoader defaultMapLoader();

/// Replays a trace file. Throws std::runtime_error for a file that is not a drive trace, with
/// the file, the line and what is wrong.
ReplayReport replayDriveTrace(const std::filesystem::path& trace, const MapLoader& loader = defaultMapLoader());

}  // namespace arbiter::simulation
