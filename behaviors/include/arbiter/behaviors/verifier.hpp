#pragma once
// The command verifier of the driving graphs. It judges the concrete trajectory of a command,
// never the intention: each check is one function that returns a verdict with its reason, and
// the graph's verifier runs them in order and returns the first rejection (the decision trace
// shows that reason).
//   1. checkTrajectory     a trajectory exists, is finite, starts now at the ego
//   2. checkKinematics     acceleration, jerk, curvature, lateral acceleration within the limits
//   3. checkCollision      no collision over the horizon with the predicted objects (FCL)
//   4. checkDrivableArea   the whole footprint stays on vehicle lanelets and parking areas
//   5. checkTrafficRules   the speed limit; no crossing of a red light or an unserved stop line
// Emergency maneuvers (Command::damage set) skip the collision and drivable-area checks: their
// cost, the expected damage, weighs collisions and road departure instead (docs/emergency.md);
// they may use the emergency deceleration, jerk and lateral acceleration. The jerk check skips
// the samples where a stop ends (speed below 0.1 m/s): the deceleration ends with the motion.

#include <memory>

#include "arbiter/arbitration/verifier.hpp"
#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"

namespace arbiter::behaviors {

using arbitration::Verdict;

Verdict checkTrajectory(const Environment& env, const Command& command, const VerifierParameters& params);
Verdict checkKinematics(const Environment& env, const Command& command, const VerifierParameters& params);
Verdict checkCollision(const Environment& env, const Command& command, const VerifierParameters& params);
Verdict checkDrivableArea(const Environment& env, const Command& command, const VerifierParameters& params);
struct SharedMemory;
/// `memory` (may be null) tells the stop lines at which the ego already came to a full stop.
Verdict checkTrafficRules(const Environment& env, const Command& command, const VerifierParameters& params,
                          const SharedMemory* memory = nullptr);

/// All five checks in order; accepts with a short summary ("verified: 5.0 s, 62 m"). `memory` is
/// the graph's SharedMemory (the stop lines served), null when there is none.
arbitration::Verifier<Environment, Command> drivingVerifier(VerifierParameters params = {},
                                                            std::shared_ptr<const SharedMemory> memory = nullptr);

}  // namespace arbiter::behaviors
