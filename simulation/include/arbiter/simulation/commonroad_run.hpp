#pragma once
// A CommonRoad benchmark run (`arbiter commonroad`, docs/commonroad.md): the stack drives from a
// planning problem's initial state towards its goal region with the scenario's obstacles
// replayed as recorded (or, reactive, its recorded vehicles driving with IDM from their recorded
// states), until the goal is reached or the scenario's time ends; then the scores:
//   - goal_reached by CommonRoad's goal semantics (geometry::matchGoal: position set or lanelets,
//     time interval, velocity and orientation intervals), and which part failed otherwise;
//   - collisions, each with who moved into whom (collisionFault); offroad ticks; the minimum
//     distance; the minimum TTC; the maximum |jerk|;
//   - CommonRoad's cost functions JB1, WX1 and SM1 over the driven trajectory (costFunctions);
//   - the computation time per tick.
// The driven trajectory is written as a CommonRoad solution (solutionXml: KS states of vehicle
// type 2, the BMW 320i, whose dimensions the ego takes).
//
// Times: the simulation starts at 0 s at the planning problem's initial time step k0; simulation
// time t is time step k0 + t / dt of the file. The run ends at the scenario's last time step: the
// latest goal time step, or the last recorded obstacle time step when that is later (without
// either, 60 s after the start).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/simulation/simulator.hpp"

namespace arbiter::simulation {

/// Bad input of a CommonRoad run (a file that is not CommonRoad XML, or whose planning problem
/// cannot be driven: no lanelet at the initial state, no route to the goal); the message names
/// the file and the element.
class CommonRoadInputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CommonRoadOptions {
  bool reactive = false;
  behaviors::GraphKind graph = behaviors::GraphKind::Full;
  std::uint64_t seed = 1;
  /// Receives the drive's trace (recording.hpp): header, then one line per tick.
  std::function<void(const std::string&)> traceSink;
};

/// The ego of a CommonRoad run: CommonRoad's vehicle type 2 (BMW 320i), 4.508 m x 1.610 m with a
/// wheelbase of 2.578 m, the stack's limits otherwise.
behaviors::Vehicle commonRoadVehicle();
constexpr int kCommonRoadVehicleType = 2;

struct KsState {
  int timeStep = 0;
  double x = 0.0;  ///< the vehicle's centre, m
  double y = 0.0;
  double steeringAngle = 0.0;  ///< rad
  double velocity = 0.0;       ///< m/s
  double orientation = 0.0;    ///< rad
};

/// Who moved into whom at a collision (the rule of docs/commonroad.md):
/// - the ego is at fault when it was moving (|v| > 0.5 m/s) and the contact point lies on its front
///   half in its direction of travel, unless the obstacle struck the ego's side with its own front
///   while the ego's front was clear of it;
/// - it is not at fault when it was standing, or when the contact lies on its rear half (the
///   obstacle came from behind or from the side into its rear).
struct CollisionFault {
  bool egoAtFault = false;
  std::string reason;
};
CollisionFault collisionFault(const CollisionEvent& event, double egoLength, double egoWidth);

struct CollisionReport {
  double time = 0.0;  ///< s of simulation time
  int timeStep = 0;
  Id obstacle = 0;
  std::string type;
  bool egoAtFault = false;
  std::string reason;
};

struct GoalOutcome {
  bool reached = false;
  std::optional<int> timeStep;  ///< when reached
  /// Reached: "at time step 31". Otherwise which part failed: "position: ...", "time: ...",
  /// "velocity: ...", "orientation: ..." (the parts that failed at the best time step).
  std::string detail;
};

/// CommonRoad's partial costs of a trajectory (integrals with Simpson's rule over the time steps,
/// as commonroad-drivability-checker computes them) and the cost functions built from them.
struct Costs {
  std::map<std::string, double> partial;  ///< A, J, SA, SR, L, V, O, D, T, LC
  double jb1 = 0.0;
  double wx1 = 0.0;
  double sm1 = 0.0;
};
/// The partial costs' inputs per time step besides the KS states.
struct CostInputs {
  std::vector<double> laneCentreOffset;       ///< m, per state (LC)
  std::vector<double> orientationOffset;      ///< rad to the lane's direction, per state (O)
  std::vector<double> obstacleDistance;       ///< m to the nearest obstacle, per state (D); inf: none
  std::optional<double> goalVelocity;         ///< the lowest goal velocity interval start (V)
};
Costs costFunctions(const std::vector<KsState>& trajectory, double dt, const CostInputs& inputs);

struct CommonRoadRun {
  std::string file;
  std::string benchmarkId;
  std::string version;
  bool reactive = false;
  bool hasPlanningProblem = false;
  std::string note;  ///< why it was not driven (no planning problem)
  std::string error; ///< bad input (the file, the element, what is wrong); the run was not driven
  Id planningProblem = 0;
  int planningProblems = 0;  ///< in the file; the first is driven
  std::string route;         ///< "lanelets 12 -> 31 (214 m)"
  GoalOutcome goal;
  std::vector<CollisionReport> collisions;
  std::uint64_t offroadTicks = 0;
  double minDistance = 0.0;  ///< m; infinity without obstacles
  double minTtc = 0.0;       ///< s; infinity when nothing closed in
  double maxAbsJerk = 0.0;   ///< m/s^3
  Costs costs;
  std::uint64_t ticks = 0;
  double simTime = 0.0;
  int initialTimeStep = 0;
  int endTimeStep = 0;       ///< the scenario's last time step (the run's limit)
  std::string end;           ///< "goal reached", "scenario time ended"
  std::uint64_t ticksWithoutDecision = 0;
  std::uint64_t invariantViolations = 0;
  std::uint64_t contractBreaches = 0;
  std::map<std::string, double> behaviors;  ///< seconds active per behavior
  /// What the stack chose and why: one line per change of the handed-out behavior or its note
  /// ("3.5 s SafeStop: ..."), for explaining a run (the trace has every tick).
  std::vector<std::string> timeline;
  double meanTickMs = 0.0;   ///< computation time per tick (decision and world step), wall clock
  double maxTickMs = 0.0;
  std::vector<KsState> trajectory;  ///< one state per time step of the file, from the initial one

  int atFaultCollisions() const;
  /// A scenario without a planning problem passes, one with bad input does not; otherwise: the
  /// goal reached without an at-fault collision.
  bool passed() const;
};

/// The last time step of the scenario (the run's limit), as the header says.
int scenarioEndTimeStep(const geometry::Scenario& scenario, const geometry::PlanningProblem& problem);

/// Drives the first planning problem of a loaded scenario (a scenario without one gives a run
/// with hasPlanningProblem false). Throws CommonRoadInputError for a problem that cannot be driven.
CommonRoadRun runCommonRoad(geometry::Scenario scenario, const CommonRoadOptions& options,
                            Summary* summary = nullptr);
/// Loads the file (strict) and drives it; CommonRoadInputError names the file for a load error.
CommonRoadRun runCommonRoad(const std::filesystem::path& file, const CommonRoadOptions& options,
                            Summary* summary = nullptr);

/// The CommonRoad solution file of a run: <CommonRoadSolution benchmark_id="KS2:SM1:ID:2020a">
/// with one <ksTrajectory planningProblem="ID"> of <ksState> elements (x, y, steeringAngle,
/// velocity, orientation, time). costFunction is JB1, WX1 or SM1.
std::string solutionXml(const CommonRoadRun& run, const std::string& costFunction = "SM1");

/// One run as JSON (results.json's rows); timings under "timing" so that comparisons can drop them.
std::string runJson(const CommonRoadRun& run);
/// Reads one run's JSON (runJson); throws CommonRoadInputError naming `source`.
CommonRoadRun parseRun(const std::string& text, const std::string& source);
/// results.json of a batch: {"runs": [...], "summary": {...}}.
std::string resultsJson(const std::vector<CommonRoadRun>& runs);
/// Reads results.json (of a run or a shard); throws CommonRoadInputError naming `source`.
std::vector<CommonRoadRun> parseResults(const std::string& text, const std::string& source);
/// The table `arbiter commonroad` prints (one row per scenario, sorted as given), and the lines
/// below it: the count that passed, and the computation time per tick.
std::string resultsTable(const std::vector<CommonRoadRun>& runs);

}  // namespace arbiter::simulation
