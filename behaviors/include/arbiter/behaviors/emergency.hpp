#pragma once
// AvoidCollisionInLastResort = cost by expected damage {EmergencyStop, EvadeObject}
// (PAPER.md; docs/emergency.md). Both options share one invocation: a collision is predicted
// within EmergencyParameters::ttcThreshold for the trajectory being driven, and a nominal stop
// in the lane (within the corridor planner's deceleration and jerk bounds) cannot avoid it, so
// no nominal behavior's verified trajectory can. Each option's command carries its expected
// damage (damage.hpp) with the parts, which the cost arbitrator compares.

#include <map>
#include <memory>
#include <optional>
#include <string>

#include "arbiter/arbitration/arbitrator.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"

namespace arbiter::behaviors {

/// What the emergency check found.
struct Threat {
  bool needed = false;     ///< a collision is predicted, and a nominal stop does not avoid it
  bool predicted = false;  ///< a collision is predicted (whatever a nominal stop would do)
  std::optional<Id> object;      ///< the object of the first predicted collision
  double timeToCollision = 0.0;  ///< s
  std::string why;               ///< one line, e.g. "collision with pedestrian 7 in 1.6 s; a nominal stop hits it too"
};

/// Which trajectory the emergency check judges.
enum class ThreatBasis {
  Driven,   ///< the one the ego drives now (Environment::driving), else constant speed along its lane
  Coasting, ///< constant speed along the lane: what happens without the emergency maneuver
};

/// The shared invocation (`needed`, basis Driven) and the commitments (basis Coasting) of the
/// emergency maneuvers. The commitments judge the coasting ego, not the trajectory driven now
/// (the maneuver's own, which avoids the collision by construction). EmergencyStop holds while a
/// collision is `predicted` at all: judging whether a nominal stop would avoid it (true once it
/// has braked) ended the stop after one tick, SafeStop's gentler braking took over, and the next
/// tick was an emergency again. EvadeObject holds while the threat is `needed` (see there).
Threat emergencyThreat(const Environment& env, const Parameters& params, ThreatBasis basis = ThreatBasis::Driven);
/// The trajectory the ego drives now: the snapshot's, else constant speed along its lane.
planners::Trajectory drivenTrajectory(const Environment& env, double horizon);
/// Constant speed along the ego's lane over the horizon.
planners::Trajectory coastingTrajectory(const Environment& env, double horizon);
/// A stop in the lane within the nominal planner's bounds (its minimum acceleration and jerk).
planners::Trajectory nominalStop(const Environment& env);

/// EmergencyStop: full braking along the lane (VehicleParameters::emergencyDeceleration and
/// emergencyJerk, 8 m/s^2 and 40 m/s^3 by default); never fails to produce a trajectory.
/// Commitment: while a nominal stop still cannot avoid the predicted collision.
class EmergencyStop final : public DrivingBehavior {
 public:
  EmergencyStop(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;
};

/// EvadeObject: lateral evasive trajectories (planners/evasive.hpp: left and right, several
/// offsets, durations and decelerations, also off the lane into any drivable space); each is
/// judged by the same expected damage (with the road-departure harm where it leaves the drivable
/// area), and the command is the best one. Commitment: while the threat lasts, and until the
/// maneuver has ended (heading back along the lane).
class EvadeObject final : public DrivingBehavior {
 public:
  EvadeObject(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;

 protected:
  void onLose() override { maneuverEnd_.reset(); }

 private:
  std::optional<double> maneuverEnd_;
};

/// The cost of AvoidCollisionInLastResort: the command's expected damage (NaN, so a failed
/// option, when the command carries none).
arbitration::CostEstimator<Environment, Command> expectedDamageEstimator();

}  // namespace arbiter::behaviors
