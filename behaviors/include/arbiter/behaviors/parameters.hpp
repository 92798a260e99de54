#pragma once
// Every parameter of the driving behaviors, with its default and where the value comes from.
// PAPER.md names most of them (d_min_ahead, TTC_min_behind, d_max_LaneChange, v_max_parking,
// r_max_parking, r_min_freespace, r_min_parking) but publishes no values: the defaults below are
// ours, each with the reasoning or the source it follows. docs/behaviors.md has the same table.

#include "arbiter/behaviors/harm.hpp"
#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/evasive.hpp"
#include "arbiter/planners/stop_profiles.hpp"

namespace arbiter::behaviors {

/// Gap acceptance of a lane change (PAPER.md: the leading and following objects on the target
/// lane are farther than d_min_ahead / d_min_behind and TTC_min_ahead / TTC_min_behind).
struct GapAcceptance {
  /// m, bumper to bumper. Urban default: about one car length plus a standstill margin.
  double minGapAhead = 8.0;
  double minGapBehind = 10.0;
  /// s at current speeds. Traffic-conflict studies treat TTC below about 1.5 s as critical
  /// (van der Horst 1990); twice that leaves room for the maneuver itself.
  double minTtcAhead = 3.0;
  double minTtcBehind = 4.0;
  /// s: the follower on the target lane must also have this time headway behind the ego's rear,
  /// so that a fast follower is not cut off (the German rule of thumb "half the speedometer"
  /// in metres is 1.8 s; 1 s is the legal minimum that is fined in Germany).
  double minTimeGapBehind = 1.0;
  /// Abort a running change when the gap shrinks below this fraction of the thresholds (a
  /// hysteresis: a gap accepted at the threshold does not abort at once).
  double abortFraction = 0.5;
};

/// Highway gap acceptance: longer gaps at higher speeds (our choice, twice the urban margins).
inline GapAcceptance highwayGapAcceptance() {
  return GapAcceptance{.minGapAhead = 15.0, .minGapBehind = 20.0, .minTtcAhead = 4.0, .minTtcBehind = 5.0,
                       .minTimeGapBehind = 1.5, .abortFraction = 0.5};
}

/// The expected speed v_hat of a corridor (behaviors/costs.hpp, docs/behaviors.md).
struct TravelParameters {
  /// m/s^2: comfortable acceleration and deceleration of the kinematic speed profile along the
  /// corridor (our choice: ordinary urban driving stays below about 2 m/s^2 either way).
  double comfortAcceleration = 1.5;
  double comfortDeceleration = 2.0;
  /// m/s^2: the lateral acceleration drivers accept in a curve; caps the expected speed there.
  /// Drivers accept more of it in slow, tight turns than at speed (Reymond et al. 2001); 3.5 m/s^2
  /// was chosen so that the town's point E, laid out like the paper's, gives PAPER.md's
  /// 33.4 km/h (test/simulation/point_e_test.cpp). The planner keeps its own comfort value.
  double comfortLateralAcceleration = 3.5;
  /// m: the estimate looks no farther than this (a longer corridor counts as this long). Where a
  /// shorter corridor ends the profile comes to a stop: that is what makes a corridor that ends
  /// early, before a needed lane change, slow.
  double horizon = 250.0;
  /// PAPER.md's J_LCNeeded and J_LCManeuver, km/h.
  double laneChangeNeededCost = 10.0;
  double laneChangeManeuverCost = 5.0;
};

/// FollowEgoLane and FollowHighwayLane.
struct LaneFollowParameters {
  double corridorLength = 250.0;  ///< m ahead of the ego (the travel horizon)
  double corridorBehind = 10.0;   ///< m behind the ego where the corridor starts
  /// m: the ego's centre may be this far outside its lanelet and still "match" it (localization
  /// noise, the ego straddling a border).
  double matchTolerance = 0.5;
  /// rad: the ego's heading may differ this much from the lane's direction and still match.
  double maxHeadingError = 0.8;
};

/// ChangeLaneLeft/Right, ChangeHighwayLaneLeft/Right and MergeIntoGap.
struct LaneChangeParameters {
  GapAcceptance gap;
  /// m: PAPER.md's d_max_LaneChange, the ego lane is cut this far ahead of the ego so that the
  /// change completes within it. 80 m at 50 km/h is about 6 s of driving, enough for a lane
  /// change of 3-5 s (Toledo and Zohar 2007 measured 4.6 s on average).
  double maxLaneChangeDistance = 80.0;
  double corridorLength = 250.0;
  double corridorBehind = 10.0;
  /// m/s: no lane change below this speed (a change at standstill is a turn, not a lane change).
  double minSpeed = 1.0;
  /// A change is only started with at least max(minRoom, speed * minDuration) metres left before
  /// the ego lane ends: a lateral move of 3.5 m takes about 2.7 s at the planner's 3 m/s^2 of
  /// lateral acceleration (a sine profile needs sqrt(2 pi d / a)).
  double minDuration = 2.5;  ///< s
  double minRoom = 10.0;     ///< m
};

inline LaneChangeParameters highwayLaneChangeParameters() {
  LaneChangeParameters p;
  p.gap = highwayGapAcceptance();
  p.maxLaneChangeDistance = 250.0;  // about 8 s at 110 km/h
  p.corridorLength = 400.0;
  p.minSpeed = 5.0;
  return p;
}

/// MergeIntoLane = sequence(ApproachGap, IndicateIntention, MergeIntoGap): lane changes in dense
/// traffic (PAPER.md).
struct MergeParameters {
  LaneChangeParameters laneChange;
  /// m: gaps on the target lane are searched this far ahead of and behind the ego.
  double searchAhead = 60.0;
  double searchBehind = 40.0;
  /// m: a gap is "promising" when it is at least this long (bumper to bumper): the ego's length
  /// plus both minimum gaps, as the merge needs them.
  double minUsableGap = 4.8 + 8.0 + 10.0;
  /// m: the ego is aligned with a gap when its centre is within this distance of the gap's middle.
  double alignTolerance = 4.0;
  /// s: how long IndicateIntention signals before MergeIntoGap may start. 3 s: German StVO
  /// requires signalling "rechtzeitig"; 3 s (five flashes at 1.5 Hz) is the common reading.
  double indicateTime = 3.0;
  /// m/s: the most ApproachGap adapts the speed to the gap's (on top of the gap's speed).
  double maxSpeedOffset = 3.0;
};

/// CrossIntersection: yield to traffic with right of way, care for vulnerable road users, creep
/// when the view is blocked.
struct IntersectionParameters {
  /// m: the behavior takes over this far before the first stop line or conflict zone.
  double approachDistance = 60.0;
  /// s: a vehicle with priority that reaches the conflict zone within this time is waited for.
  /// The critical gaps of the Highway Capacity Manual for two-way stop-controlled intersections
  /// are 6.2-7.1 s for passenger cars turning or crossing from the minor road.
  double acceptedGap = 6.5;
  /// s: the ego's own time to clear the conflict zone is added to the gap check.
  double clearanceMargin = 1.0;
  /// m: a pedestrian within this distance of a crosswalk on the path, moving towards it or
  /// predicted to enter it within `pedestrianHorizon`, blocks the crosswalk (one standing still
  /// only within 0.5 m of the lane: waiting on the kerb is not stepping out).
  double pedestrianMargin = 2.0;
  double pedestrianHorizon = 4.0;
  /// Creep at a blocked view (occlusion): the ego advances at `creepSpeed` to the conflict zone's
  /// edge until it can see `sightDistance` metres up each lane with priority.
  bool handleOcclusion = true;
  double creepSpeed = 1.5;     ///< m/s
  double sightDistance = 50.0; ///< m (50 km/h for 3.6 s)
  /// m/s: the speed below which the ego counts as stopped (stop signs, all-way stops).
  double stoppedSpeed = 0.3;
  /// m before the stop line where a virtual stop object is put (the planner keeps its own
  /// margin on top).
  double stopLineMargin = 0.5;
  /// Conflicts without a rule in the map: the ego yields (Unknown counts as Other) unless this is
  /// set, in which case the right-before-left rule of German StVO §8 decides.
  bool rightBeforeLeft = true;
};

/// MergeOntoHighway, ExitFromHighway.
struct HighwayParameters {
  LaneChangeParameters laneChange = highwayLaneChangeParameters();
  /// m: ExitFromHighway takes over this far before the route leaves the highway.
  double exitDistance = 400.0;
};

/// ParkNearGoal and LeaveGarage (PAPER.md: v_max_parking, r_max_parking, r_min_freespace,
/// r_min_parking).
struct ParkingParameters {
  double maxSpeed = 1.0;         ///< m/s, v_max_parking: "nearly stopped"
  double maxDistance = 40.0;     ///< m, r_max_parking: the goal's parking lot is this close
  double minFreeSpace = 8.0;     ///< m, r_min_freespace: no moving object this close
  double goalTolerance = 0.5;    ///< m, r_min_parking: the parking pose is reached
  double goalHeadingTolerance = 0.15;  ///< rad
  double drivingSpeed = 1.5;     ///< m/s, speed of the slow-speed trajectory
  double acceleration = 0.5;     ///< m/s^2 of the slow-speed profile
  double movingSpeed = 0.3;      ///< m/s: faster objects count as dynamic
  int plannerIterations = 3000;  ///< OMPL iterations (deterministic: no time limit)
  unsigned seed = 1;             ///< OMPL's random seed
  /// Fault injection into the parking planner (planners/failure_hook.hpp); empty: off.
  planners::FailureHook failureHook;
};

/// SafeStop: Contracts::lastResort(); stops in the lane with at most 4 m/s^2 and holds.
struct SafeStopParameters {
  planners::StopProfileOptions profile{.deceleration = 3.0, .jerk = 2.0};
  /// m/s^2: never more than this (the bound for the last resort).
  double maxDeceleration = 4.0;
};

/// AvoidCollisionInLastResort = cost by expected damage {EmergencyStop, EvadeObject}
/// (docs/emergency.md).
struct EmergencyParameters {
  /// s: a collision predicted for the trajectory being driven within this time, that a nominal
  /// stop cannot avoid, calls for an emergency maneuver. 3 s: beyond it the nominal planner has
  /// time to brake or change lanes; forward-collision warnings commonly use 2-3 s.
  double ttcThreshold = 3.0;
  /// s: the horizon of the expected damage and of the nominal-stop check.
  double horizon = 5.0;
  /// The evasive candidates (planners/evasive.hpp): offsets, durations, decelerations.
  planners::EvasiveOptions evasive;
  /// rad: EvadeObject is stable again (may leave control) once the ego's heading is within this
  /// of its lane's.
  double stableHeading = 0.05;
};

/// The verifier's checks (behaviors/verifier.hpp).
struct VerifierParameters {
  double accelerationTolerance = 0.3;  ///< m/s^2 above the vehicle's limits
  double jerkTolerance = 1.0;          ///< m/s^3 (finite differences are noisy)
  double curvatureTolerance = 0.01;    ///< 1/m
  double lateralAccelerationTolerance = 0.3;  ///< m/s^2
  double speedLimitTolerance = 0.5;    ///< m/s above the posted limit
  /// s of the trajectory checked against predicted objects (the planners' horizon is 5 s).
  double collisionHorizon = 5.0;
  /// s: the drivable-area check samples the footprint this often along the trajectory.
  double drivableSampling = 0.5;
  /// m: the footprint may stick out of the drivable area this much (bounds are lines drawn by
  /// hand; curbs are not crossed by centimetres).
  double drivableTolerance = 0.1;
  /// m: tolerance of the stop-line check (the ego's front may touch the line).
  double stopLineTolerance = 0.3;
  /// m/s^2: the lateral acceleration emergency maneuvers may use (tyre-road friction of about
  /// 0.8 g on dry asphalt leaves room for 6 m/s^2 while braking lightly).
  double emergencyLateralAcceleration = 6.0;
};

/// Everything, with the defaults above. `automatedDrivingGraph(params)` and
/// `experimentGraph(params)` take it.
struct Parameters {
  TravelParameters travel;
  LaneFollowParameters follow;
  LaneChangeParameters laneChange;
  MergeParameters merge;
  IntersectionParameters intersection;
  HighwayParameters highway;
  ParkingParameters parking;
  SafeStopParameters safeStop;
  EmergencyParameters emergency;
  HarmParameters harm;
  VerifierParameters verifier;
  /// Ipopt corridor planner (docs/planners.md). A converging warm-started solve takes 2-10
  /// iterations, a cold one 7-25; one that has not converged in 40 fails (its option fails, the next one is
  /// tried). The cap is on iterations, not time, so that a decision does not depend on the
  /// machine's load; the CPU-time cap stays as a safety net only.
  planners::PlannerOptions planner = [] {
    planners::PlannerOptions o;
    o.maxIterations = 40;
    o.maxCpuTime = 1.0;
    return o;
  }();
  /// The planner follows at most this many objects of a corridor, those that enter it nearest
  /// ahead of the ego (each adds a constraint per step; the nearest ones bound the ego anyway,
  /// and the verifier checks the trajectory against every object).
  std::size_t maxLeaders = 3;
  /// s: a behavior reuses its previous trajectory for up to this long when the ego is still on
  /// it and its inputs have not changed (event-triggered replanning; 0 plans every tick).
  double replanPeriod = 0.0;
  /// Hysteresis of the UrbanDriving and HighwayDriving cost arbitrators, km/h of cost.
  double costHysteresis = 1.0;
};

}  // namespace arbiter::behaviors
