#pragma once
// The driving behaviors of PAPER.md as behavior blocks of the arbitration kernel: each answers
// invocation, commitment and command on the environment snapshot, and its command carries the
// trajectory a planner made (Ipopt corridor planner, OMPL parking planner, stop profiles).
// docs/behaviors.md describes every behavior: conditions, command, parameters, contracts.

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/arbitration/behavior.hpp"
#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"
#include "arbiter/geometry/corridor.hpp"

namespace arbiter::behaviors {

using arbitration::Time;
using DrivingNode = arbitration::Node<Environment, Command>;
using DrivingBehaviorBase = arbitration::Behavior<Environment, Command>;

namespace detail {
class CorridorPlanning;
class ParkingPlanning;
}  // namespace detail

/// What the behaviors of one graph share between ticks: the stop lines at which the ego has
/// already come to a full stop (stop signs, all-way stops). Owned by the graph factory.
struct SharedMemory {
  struct ServedStop {
    Id line = 0;
    double time = 0.0;
  };
  std::vector<ServedStop> servedStops;
  /// The expected damage each emergency option computed last, by behavior name, with the time:
  /// the parts behind the costs of AvoidCollisionInLastResort in the trace.
  struct DamageRecord {
    double time = 0.0;
    DamageEstimate estimate;
  };
  std::map<std::string, DamageRecord> damage;
  /// Notes a stop at a line within reach while the ego stands; forgets lines passed long ago.
  void update(const Environment& env, const IntersectionParameters& params);
  bool served(Id line) const;
};

/// The common base: lifecycle bookkeeping and the corridor command every corridor behavior
/// builds (relevant objects, virtual stops for red lights and stop signs, travel estimate, plan).
class DrivingBehavior : public DrivingBehaviorBase {
 public:
  DrivingBehavior(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory,
                  arbitration::Contracts contracts = {});
  ~DrivingBehavior() override;

  void gainControl(const Environment& env, Time now) override;
  void loseControl(const Environment& env, Time now) override;
  /// True between gainControl and loseControl.
  bool active() const { return active_; }

 protected:
  struct CorridorRequest {
    geometry::Corridor corridor;
    geometry::Maneuver variant = geometry::Maneuver::Follow;
    TurnSignal signal = TurnSignal::Off;
    bool laneChange = false;
    std::optional<double> speedCap;
    std::vector<VirtualStop> extraStops;
    std::vector<RelevantObject> extraObjects;
    std::string note;
  };
  /// Builds and plans a corridor command: objects in the corridor as leaders, stops for red
  /// lights and unserved stop lines ahead on the corridor, v_hat from the corridor.
  Command corridorCommand(const Environment& env, CorridorRequest request);
  /// A command without trajectory that the verifier rejects with `why`.
  static Command failed(std::string why);
  virtual void onGain(const Environment&) {}
  virtual void onLose() {}

  const Parameters& params() const { return *params_; }
  SharedMemory& memory() { return *memory_; }

 private:
  std::shared_ptr<const Parameters> params_;
  std::shared_ptr<SharedMemory> memory_;
  std::unique_ptr<detail::CorridorPlanning> planning_;
  bool active_ = false;
};

enum class RoadMode { Urban, Highway };

/// FollowEgoLane (urban) and FollowHighwayLane (highway). Invocation and commitment: the ego
/// pose matches a lanelet of the route (of that road class). Command: the corridor of consecutive
/// route lanelets from the ego lanelet; if a lane change is still needed, it ends at the last
/// lanelet where that change is possible. Leaders are ACC objects. On the highway the corridor
/// stops where the route leaves the highway (ExitFromHighway takes it from there).
class FollowLane final : public DrivingBehavior {
 public:
  FollowLane(std::string name, RoadMode mode, std::shared_ptr<const Parameters> params,
             std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;

 private:
  /// The corridor back into the ego lane from the neighbour lane the footprint reaches into.
  std::optional<geometry::Corridor> backIntoLane(const Environment& env, const geometry::CorridorOptions& options) const;
  RoadMode mode_;
};

/// ChangeLaneLeft/Right, ChangeHighwayLaneLeft/Right, MergeIntoGapLeft/Right and
/// MergeOntoHighway. Invocation: a same-direction neighbour on that side that the route can use
/// and a safe gap on it (judgeGap). Commitment: until the whole ego shape is in the target lane,
/// or, once the gap closed (abort), until it is wholly back in the start lane. Command: the
/// lane-change corridor with the ego lane cut after d_max_LaneChange; leaders on both lanes.
class ChangeLane : public DrivingBehavior {
 public:
  enum class Kind { Plain, MergeIntoGap, OntoHighway };
  ChangeLane(std::string name, geometry::Side side, RoadMode mode, Kind kind, std::shared_ptr<const Parameters> params,
             std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;

  enum class Phase { Idle, Changing, Aborting };
  Phase phase() const { return phase_; }

 protected:
  void onGain(const Environment& env) override;
  void onLose() override;

 private:
  const LaneChangeParameters& laneParams() const;
  bool roadMatches(const Environment& env) const;
  /// Updates the phase from the snapshot (once per time stamp).
  void track(const Environment& env);

  geometry::Side side_;
  RoadMode mode_;
  Kind kind_;
  Phase phase_ = Phase::Idle;
  std::vector<LaneletRef> startLane_;
  std::vector<LaneletRef> targetLane_;
  std::string abortReason_;
  double trackedAt_ = -1e300;
};

/// The gap chosen by ApproachGap and followed by IndicateIntention (one per side).
struct MergeGap {
  std::optional<Id> front;  ///< object ahead of the gap (none: open end)
  std::optional<Id> rear;   ///< object behind the gap
  double middle = 0.0;      ///< m from the ego to the merge point in the gap (along the target lane), at `time`
  double speed = 0.0;       ///< m/s of the gap along the lane
  double length = 0.0;      ///< m bumper to bumper
  double time = 0.0;
  double indicateSince = -1.0;  ///< when IndicateIntention took control
};

/// ApproachGap (MergeIntoLane's first step): a lane change to this side is needed, the direct gap
/// is not safe, and a usable gap exists within reach. Commitment: until aligned with the gap.
/// Command: the ego lane, at the speed that brings the ego level with the gap.
class ApproachGap final : public DrivingBehavior {
 public:
  ApproachGap(std::string name, geometry::Side side, std::shared_ptr<MergeGap> gap,
              std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;

 private:
  geometry::Side side_;
  std::shared_ptr<MergeGap> gap_;
};

/// IndicateIntention (second step): aligned with the gap. Commitment: for indicateTime while
/// still aligned. Command: keep level with the gap, turn signal on.
class IndicateIntention final : public DrivingBehavior {
 public:
  IndicateIntention(std::string name, geometry::Side side, std::shared_ptr<MergeGap> gap,
                    std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;

 protected:
  void onGain(const Environment& env) override;

 private:
  geometry::Side side_;
  std::shared_ptr<MergeGap> gap_;
};

/// CrossIntersection: takes over before stop lines, traffic lights, conflict zones and
/// crosswalks on the route; yields to traffic with right of way (map rules, signals, conflicting
/// lanelets from the geometry, right before left where the map says nothing), stops for
/// pedestrians on or entering a crosswalk, and creeps at a blocked view. Commitment: until the
/// ego has left the last conflict zone of the intersection.
class CrossIntersection final : public DrivingBehavior {
 public:
  CrossIntersection(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;
};

/// ExitFromHighway: on the highway, the route leaves it within exitDistance along the ego's lane
/// (no lane change needed). Command: the route corridor onto the exit. Commitment: until the ego
/// is off the highway.
class ExitFromHighway final : public DrivingBehavior {
 public:
  ExitFromHighway(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;
};

/// ParkNearGoal and LeaveGarage: slow-speed trajectory commands from the OMPL Reeds-Shepp
/// planner (planners/parking.hpp), forward and reverse.
/// ParkNearGoal. Invocation: nearly stopped (v < v_max_parking), the parking goal closer than
/// r_max_parking, no moving object within r_min_freespace, not yet parked. Commitment: until the
/// parking pose is reached within r_min_parking.
/// LeaveGarage. Invocation: standing in a parking area off the route, with a route to drive.
/// Commitment: until the ego is on the route's first lanelet, aligned with it.
class Parking final : public DrivingBehavior {
 public:
  enum class Kind { ParkNearGoal, LeaveGarage };
  Parking(std::string name, Kind kind, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  ~Parking() override;
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;

 protected:
  void onLose() override;

 private:
  std::optional<Pose2> goal(const Environment& env) const;
  bool reached(const Environment& env) const;
  Kind kind_;
  std::unique_ptr<detail::ParkingPlanning> planning_;
};

/// SafeStop, the last resort (Contracts::lastResort(): always invocable, trusted, no-throw). It
/// brings the vehicle to a standstill in its lane with at most 4 m/s^2 and holds it. It never
/// commits, so that any other applicable option (an emergency maneuver first) takes over.
class SafeStop final : public DrivingBehavior {
 public:
  SafeStop(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;
};

/// The lane centre line the ego drives along (its lanelet's lane, else a straight line along its
/// heading), in the planners' form: what the stop profiles and evasive maneuvers follow.
std::vector<Eigen::Vector2d> egoLanePath(const Environment& env, double length = 150.0);

}  // namespace arbiter::behaviors
