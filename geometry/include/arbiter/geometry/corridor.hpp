#pragma once
// Corridors as the paper's behaviors command them: from the ego lanelet along the route, the
// left and right bound polylines and a reference line (the lane's centre line) with arc length
// and the speed limit along it.
//   - followLaneCorridor: consecutive route lanelets of the ego lane; if a lane change is still
//     needed to follow the route, it ends at the last lanelet from which that change is
//     possible (FollowEgoLane).
//   - laneChangeCorridor: includes the adjacent lanelets on one side; the ego lane is cut after
//     a given distance so the change must happen before it (ChangeLaneLeft/Right).

#include <optional>
#include <utility>
#include <vector>

#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/polyline.hpp"
#include "arbiter/geometry/routing.hpp"

namespace arbiter::geometry {

enum class Side { Left, Right };

struct Corridor {
  enum class Kind { FollowLane, LaneChangeLeft, LaneChangeRight };
  Kind kind = Kind::FollowLane;
  std::vector<LaneletRef> lanelets;        ///< ego lane, in driving order
  std::vector<LaneletRef> targetLanelets;  ///< lane-change target lane; empty when following
  Polyline left;
  Polyline right;
  Polyline reference;               ///< centre line to follow (target lane for a lane change)
  std::vector<double> speedLimits;  ///< m/s at each vertex of reference
  /// Arc length along reference where the ego lane ends (the cut for a lane change; the
  /// corridor's length when following).
  double egoLaneEnd = 0.0;
  int laneChangesNeeded = 0;  ///< lane changes still needed at the corridor's end

  double length() const { return reference.length(); }
  /// The corridor's polygon: the left bound, then the right bound backwards.
  std::vector<Point2> outline() const;
  /// Speed limit of the lanelet at arc length s (the lower one at a lanelet border).
  double speedLimitAt(double s) const;
  /// Lateral distance of the left (> 0) and right (< 0) bound from the reference at s.
  std::pair<double, double> lateralLimitsAt(double s) const;
};

struct CorridorOptions {
  double maxLength = 500.0;  ///< stop adding lanelets once the corridor is this long (from its start)
  /// Ego position: when given, the corridor starts `behind` metres before the ego's projection
  /// onto it (instead of at the start of the ego lanelet), maxLength and a lane change's cut
  /// are measured from there, and s = 0 is that start.
  std::optional<Point2> from;
  double behind = 10.0;
};

/// nullopt if ego is not a lanelet of the route.
std::optional<Corridor> followLaneCorridor(const LaneletMap& map, const Route& route,
                                           LaneletRef ego, const CorridorOptions& options = {});

/// nullopt if ego has no same-direction neighbour on that side across which a lane change is
/// allowed. cutAfter is measured from the start of the ego lanelet, or from the ego's
/// position when options.from is given.
std::optional<Corridor> laneChangeCorridor(const LaneletMap& map, const Route& route,
                                           LaneletRef ego, Side side, double cutAfter,
                                           const CorridorOptions& options = {});

/// The lanelet sequence of a lane as a corridor, without a route (e.g. a target lane for a gap
/// check): follows the first successor up to maxLength.
Corridor laneCorridor(const LaneletMap& map, LaneletRef start, const CorridorOptions& options = {});

}  // namespace arbiter::geometry
