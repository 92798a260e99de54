#pragma once
// The commands of the driving behaviors (PAPER.md, "Environment model and commands"): a
// corridor command for structured roads and a trajectory command for unstructured areas
// (parking). Every command carries the trajectory a planner made from it, so the verifier
// judges a concrete trajectory, not an intention; it also carries what the cost estimators
// read (the travel estimate, and the expected damage of emergency maneuvers).

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/types.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::behaviors {

enum class CommandKind : std::uint8_t { Corridor, Trajectory };
enum class TurnSignal : std::uint8_t { Off, Left, Right, Hazard };
std::string_view toString(CommandKind kind);
std::string_view toString(TurnSignal signal);

/// Why an object is part of a corridor command.
enum class ObjectRole : std::uint8_t {
  Leader,          ///< ahead on the ego lane: followed with ACC
  TargetLeader,    ///< ahead on a lane-change target lane: followed with ACC
  TargetFollower,  ///< behind on the target lane (watched, not followed)
  Yield,           ///< has priority at a conflict: the ego stops before the conflict zone
  Pedestrian,      ///< on or entering a crosswalk on the path
};
std::string_view toString(ObjectRole role);

struct RelevantObject {
  geometry::Id id = 0;
  ObjectRole role = ObjectRole::Leader;
};

/// A virtual stop object with its cause, e.g. "red light 4711" or "yield to 12 at lanelet 30".
struct VirtualStop {
  planners::StopObject stop;  ///< the line the ego's front must stay behind
  double s = 0.0;             ///< arc length along the corridor's reference
  std::string reason;
};

/// The corridor command: bounds and reference line with velocity objectives (in `corridor`),
/// the relevant objects with their roles, the virtual stop objects, the maneuver variant (which
/// side of the lane change: the homotopy class) and a speed cap (creeping, approaching a gap).
struct CorridorCommand {
  geometry::Corridor corridor;
  std::vector<RelevantObject> objects;
  std::vector<VirtualStop> stops;
  geometry::Maneuver variant = geometry::Maneuver::Follow;
  std::optional<double> speedCap;  ///< m/s, caps the velocity objective everywhere
};

/// What the travel cost (J = -v_hat + n_LCNeeded * J_LCNeeded + J_LCManeuver) reads.
struct TravelEstimate {
  double vHat = 0.0;            ///< expected speed on the corridor, m/s (behaviors/costs.hpp)
  double corridorLength = 0.0;  ///< m from the ego to the corridor's end
  int laneChangesNeeded = 0;    ///< at the corridor's end, to follow the route
  bool laneChange = false;      ///< the command is a lane-change maneuver
};

/// How the trajectory was made: planner, status, effort.
struct PlanInfo {
  bool ok = false;           ///< a trajectory was made (else `trajectory` is empty)
  std::string planner;       ///< "ipopt corridor", "safe stop profile", "ompl reeds-shepp", ...
  std::string status;        ///< the planner's status, e.g. "Solve_Succeeded"
  std::string message;       ///< why it failed, when it failed
  int iterations = -1;
  bool reused = false;       ///< the previous plan was still valid and was reused
};

/// One object's part of an expected-damage estimate (docs/emergency.md).
struct DamageTerm {
  geometry::Id object = 0;
  double probability = 0.0;  ///< collision probability at the worst time step
  double time = 0.0;         ///< absolute time of the worst time step, s
  double deltaVEgo = 0.0;    ///< m/s
  double deltaVOther = 0.0;  ///< m/s
  double harmEgo = 0.0;      ///< injury probability (MAIS3+) of the ego's occupants
  double harmOther = 0.0;    ///< injury probability of the other party
  double expected = 0.0;     ///< probability x weighted harm: this object's expected damage
};

struct DamageEstimate {
  double total = 0.0;  ///< sum over objects of the expected damage (+ road departure)
  double roadDeparture = 0.0;
  std::vector<DamageTerm> terms;  ///< objects with a non-zero term
  std::string candidate;          ///< which candidate of the option this is ("stop", "left 2.5 m / 2.5 s")
};

struct Command {
  CommandKind kind = CommandKind::Corridor;
  std::optional<CorridorCommand> corridor;  ///< set for CommandKind::Corridor
  /// The trajectory a planner made from the command; absolute times, speeds negative where the
  /// vehicle reverses (trajectory commands for parking). Empty when planning failed.
  planners::Trajectory trajectory;
  TurnSignal turnSignal = TurnSignal::Off;
  TravelEstimate travel;
  PlanInfo plan;
  std::optional<DamageEstimate> damage;  ///< emergency options: their expected damage
  std::string note;  ///< one line for the trace, e.g. "aborting: gap closed"

  bool hasTrajectory() const { return !trajectory.points.empty(); }
};

}  // namespace arbiter::behaviors
