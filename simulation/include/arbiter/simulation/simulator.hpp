#pragma once
// The closed loop (DESIGN.md, "One tick in closed loop"). Every decisionPeriod (10 Hz):
//   1. the snapshot: the ego's state from the vehicle model, the objects the sensors see with
//      their predictions, the traffic lights' states, the parking goal; Environment::prepare();
//   2. Graph::tick on it; the kernel's run-time checks of I1-I6 and the contracts on its trace;
//   3. the decided command's trajectory goes to the tracking controller (a tick without a
//      decision keeps the last trajectory, which ends at standstill);
//   4. the world advances to the next decision in steps of `step` (50 Hz): scenario objects,
//      traffic (which sees the ego), controller and vehicle model, collision and red-light checks.
// Everything is deterministic for a seed: traffic, pedestrians and tracking noise draw from
// generators derived from SimulationConfig::seed; nothing reads a clock but the wall-time figure.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/geometry/errors.hpp"
#include "arbiter/simulation/controller.hpp"
#include "arbiter/simulation/prediction.hpp"
#include "arbiter/simulation/scenario.hpp"
#include "arbiter/simulation/traffic.hpp"
#include "arbiter/simulation/vehicle_model.hpp"

namespace arbiter::simulation {

/// What is driven: the map, the route and where the ego starts.
struct DriveSetup {
  std::shared_ptr<const behaviors::DrivingMap> map;
  std::shared_ptr<const geometry::Route> route;
  std::vector<geometry::LaneletRef> via;  ///< the waypoints the route was made from (recorded)
  std::string mapName = "town";           ///< "town" or the file, for the summary and replays
  geometry::GeoPoint origin;              ///< projection origin of a Lanelet2 file
  bool lenient = false;
  /// The map file's warnings; with lenient, also the elements left out (as warnings naming them).
  std::vector<geometry::LoadIssue> loadIssues;
  Pose2 start;
  double startSpeed = 0.0;
  std::optional<behaviors::ParkingGoal> parkingGoal;
  /// Recorded road users that drive reactively (traffic.hpp), added to the traffic at the start.
  std::vector<RecordedVehicle> recordedVehicles;
};

/// Seeded noise on the actuators (standard deviations; 0: off).
struct TrackingNoise {
  double acceleration = 0.0;  ///< m/s^2
  double steering = 0.0;      ///< rad
};

/// The behaviors' parameters of a drive: their defaults with replanning every 0.5 s (a behavior
/// reuses its trajectory while the ego follows it and its inputs are unchanged).
behaviors::Parameters driveBehaviorParameters();

struct SimulationConfig {
  behaviors::GraphKind graph = behaviors::GraphKind::Full;
  behaviors::Parameters behaviors = driveBehaviorParameters();
  behaviors::Vehicle vehicle;
  double decisionPeriod = 0.1;  ///< s (10 Hz, as the paper's decision cycle)
  double step = 0.02;           ///< s of the world's integration
  std::uint64_t seed = 1;
  TrafficParameters traffic;
  ControllerGains controller;
  TrackingNoise noise;
  SensorParameters sensors;
  double timeLimit = 0.0;   ///< s; 0: 180 s plus the route at 4 m/s
  double settleTime = 5.0;  ///< s simulated after the goal is reached (SafeStop holds)
  double stuckTime = 150.0; ///< s without 1 m of progress end the drive
  std::string scenario;     ///< name, for the summary
  // Fault injection (the closed-loop fault campaign, docs/reliability.md). Both empty: off.
  /// Builds the graph from the stack instead of stack.graph() (e.g. over decorated behaviors).
  std::function<std::unique_ptr<behaviors::DrivingGraph>(const behaviors::DrivingStack&)> makeGraph;
  /// Changes what the sensors saw (objects dropped, moved, predictions broken) at `time`, before
  /// Environment::prepare().
  std::function<void(double time, std::vector<behaviors::Object>& objects)> perceptionFault;
};

/// One decision tick, as the summary and the pictures need it.
struct TickRecord {
  std::uint64_t tick = 0;
  double time = 0.0;
  behaviors::EgoState ego;
  double distance = 0.0;  ///< m driven so far
  std::string behavior;   ///< the behavior whose command was handed out ("" without decision)
  std::string note;       ///< the command's note
  bool decided = false;
  bool decisionPoint = false;  ///< the active behavior changed in this tick
  std::optional<geometry::LaneletRef> lanelet;
};

struct LaneChangeEvent {
  double time = 0.0;
  Point2 position;
  bool left = true;
};

struct AgentTrack {
  Id id = 0;
  behaviors::ObjectType type = behaviors::ObjectType::Car;
  std::vector<Point2> points;  ///< sampled once a second
};

/// The first contact of the ego's footprint with an object, as both were at that step.
struct CollisionEvent {
  double time = 0.0;
  ObjectState object;
  Pose2 ego;  ///< centre
  double egoSpeed = 0.0;
};

struct Summary {
  std::string map;
  std::string graph;
  std::string scenario;
  std::string scenarioStatus;
  std::uint64_t seed = 0;
  int trafficVehicles = 0;
  int pedestrians = 0;
  double routeLength = 0.0;
  double distance = 0.0;
  double simTime = 0.0;
  double wallTime = 0.0;
  double realtimeFactor = 0.0;
  std::uint64_t ticks = 0;
  std::uint64_t ticksWithoutDecision = 0;
  bool goalReached = false;
  std::string end;  ///< why the drive ended
  int collisions = 0;
  std::vector<std::string> collisionDetails;
  std::vector<CollisionEvent> collisionEvents;  ///< one per collision, in order
  std::uint64_t offroadTicks = 0;
  int redLightViolations = 0;
  std::uint64_t contractBreaches = 0;
  std::uint64_t invariantViolations = 0;
  std::vector<std::string> violationDetails;  ///< the first ones, with their tick
  double minTtc = 0.0;  ///< s, infinity when nothing was ever closing in
  /// m between the ego's footprint and the nearest object's box at a decision tick (0 when they
  /// touch), infinity without objects.
  double minDistance = 0.0;
  double maxAbsJerk = 0.0;
  int laneChanges = 0;
  std::map<std::string, double> behaviors;  ///< seconds active per behavior
};

class Simulation {
 public:
  Simulation(DriveSetup setup, SimulationConfig config, std::unique_ptr<Scenario> scenario = nullptr,
             std::unique_ptr<PredictionModel> prediction = nullptr);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  /// Receives the trace's header, then each tick's line (recording.hpp).
  void setTraceSink(std::function<void(const std::string&)> sink);
  /// One decision tick and the world up to the next one.
  void tick();
  bool finished() const;
  /// Ticks until finished; `progress` is called after every tick.
  void run(const std::function<void(const TickRecord&)>& progress = {});

  const std::vector<TickRecord>& records() const;
  /// The trajectory the controller follows (the last decided one).
  const planners::Trajectory& trajectory() const;
  const std::vector<LaneChangeEvent>& laneChanges() const;
  const std::vector<AgentTrack>& agentTracks() const;
  /// The ego's path, sampled every simulation step of a tick's start.
  Summary summary() const;
  const DriveSetup& setup() const;
  const SimulationConfig& config() const;
  const arbitration::GraphStructure& structure() const;
  const behaviors::DrivingGraph& graph() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace arbiter::simulation
