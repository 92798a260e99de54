#pragma once
// Situation analysis shared by the behaviors: where the ego is, which lanes it can change to,
// the gaps on a lane, the objects a corridor must respect. Pure functions of the snapshot.

#include <optional>
#include <string>
#include <vector>

#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"
#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/corridor.hpp"

namespace arbiter::behaviors {

/// The directed lanelet under the pose whose direction matches its heading; route lanelets are
/// preferred. nullopt off the drivable lanelets.
std::optional<LaneletRef> locateEgo(const DrivingMap& map, const geometry::Route* route, const Pose2& pose,
                                    double maxHeadingError = 0.8);

/// Highway-class lanelets: Lanelet2 subtype "highway", CommonRoad types highway,
/// mainCarriageWay, accessRamp, exitRamp, interstate (and a `highway=yes` attribute).
bool isHighway(const geometry::Lanelet& lanelet);
bool isHighway(const Environment& env, LaneletRef ref);

/// The same-direction neighbour on that side across which the rules allow a lane change and that
/// cars may use.
std::optional<LaneletRef> changeTarget(const geometry::LaneletMap& map, LaneletRef from, geometry::Side side);

/// The lane through `ref` as a corridor: from `behind` metres before the ego along the first
/// vehicle successors, `length` metres long (no route needed).
geometry::Corridor laneAround(const Environment& env, LaneletRef ref, double length = 150.0, double behind = 30.0);

/// The whole ego footprint lies inside the union of the lane's lanelets and their predecessors.
bool footprintInLane(const Environment& env, const std::vector<LaneletRef>& lane);
/// The ego's centre lies inside one of the lanelets.
bool centreInLane(const Environment& env, const std::vector<LaneletRef>& lane);

/// Leader and follower of the ego on a lane (geometry::laneGaps at the snapshot's time).
geometry::LaneGaps gapsOn(const Environment& env, const geometry::Corridor& lane);

struct GapVerdict {
  bool safe = false;
  std::string why;  ///< e.g. "gap ahead 6.2 m < 8.0 m" or "safe: ahead 24 m / 5.1 s, behind 30 m"
};
/// PAPER.md's gap test: leader and follower farther than the minimum distances and TTCs (each
/// threshold multiplied by `fraction`: 1 to accept, GapAcceptance::abortFraction to abort).
GapVerdict judgeGap(const geometry::LaneGaps& gaps, const GapAcceptance& acceptance, double egoSpeed,
                    double fraction = 1.0);

/// Objects a corridor command must respect: those whose prediction enters the corridor ahead of
/// the ego within the planner's horizon (moving or not), the `limit` that enter nearest first.
/// `role` is their role in the command.
std::vector<RelevantObject> objectsInCorridor(const Environment& env, const geometry::Corridor& corridor,
                                              ObjectRole role, double horizon = 5.0, std::size_t limit = 3);

/// The ego's arc length on a corridor's reference line.
double egoArcLength(const Environment& env, const geometry::Corridor& corridor);

/// Lane changes still needed from the ego's lanelet (0 when not on the route or no route).
int laneChangesNeededHere(const Environment& env);

/// The side of a lane change that reduces the lane changes the route needs (nullopt: none needed
/// or none possible from here).
std::optional<geometry::Side> neededChangeSide(const Environment& env);

struct PredictedCollision {
  Id object = 0;
  double time = 0.0;  ///< absolute
};
/// The first collision of the ego moving along `ego` (absolute times) with a predicted object
/// (FCL, time-aligned). A follower predicted at constant speed into the ego's rear is not the
/// ego's doing: such objects are left out (rear end: behind the ego's rear quarter, heading
/// within 45 degrees of the ego's, faster than it).
std::optional<PredictedCollision> firstCollision(const Environment& env, const std::vector<geometry::TimedPose>& ego);
/// The trajectory as the collision checker takes it, up to `horizon` seconds after its start.
std::vector<geometry::TimedPose> timedPoses(const planners::Trajectory& trajectory, double horizon);

/// Drivable space: vehicle lanelets, parking areas and exits (driveways).
bool drivableAt(const Environment& env, Point2 p);
/// The footprint, shrunk by `inset` on every side, lies on drivable space (its corners and edge
/// midpoints are tested).
bool footprintDrivable(const Environment& env, const geometry::OrientedBox& box, double inset);

/// A pose inside the parking area where the ego's footprint is free (ParkNearGoal's validity
/// test), aligned with the area's long axis, as near the area's centre as possible; nullopt when
/// the ego fits nowhere. For choosing a parking goal in a lot.
std::optional<Pose2> freeParkingPose(const Environment& env, Id area);

}  // namespace arbiter::behaviors
