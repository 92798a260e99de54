#pragma once
// The embedded town: arbiter's own map, written as a real Lanelet2 OSM file (`arbiter map
// generate --out town.osm`) and read back by geometry::loadLanelet2 like any other map, so the
// paper's experiment needs no download. docs/simulation.md draws it and lists what it holds.
//
// Layout (local metres, x east, y north; the OSM file has WGS84 coordinates around kTownOrigin):
//   - a grid of six north-south streets (x = -370 ... 1480) and three east-west ones
//     (y = 0, 360, 680): arterials with 2 or 3 lanes per direction at 50 and 60 km/h, side
//     streets with one lane at 30 km/h; fifteen T and four-way junctions with right_of_way
//     regulatory elements (stop lines as their ref_line), four of them with traffic lights
//     (traffic_light elements: refers = the light, ref_line = the stop line) and crosswalks;
//   - a one-lane roundabout where the eastern street crosses the middle one;
//   - a highway (two carriageways of two lanes, 100 km/h) north of the town, with an on-ramp
//     from the western street and an exit ramp onto the eastern one (lanelets tagged ramp=on /
//     ramp=off, subtype highway);
//   - three parking lots (multipolygons, subtype parking) whose edge is the low kerb of a road
//     lane, so a car drives from the lot onto the road.
// The generator is deterministic: the same build writes the same file with the same ids.

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/projection.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::simulation {

using geometry::Id;
using geometry::Point2;
using geometry::Pose2;

/// Where the town lies: Lanelet2's example origin (Karlsruhe, UTM zone 32N), so that the
/// default projection of `arbiter map` reads the file in the town's own frame.
inline constexpr geometry::GeoPoint kTownOrigin{49.0, 8.4};

/// A parking space inside one of the lots.
struct ParkingSpot {
  std::string lot;
  Id area = 0;
  Pose2 pose;
};

/// A route through the town, as the lanelets it must pass in order (geometry::RoutingGraph::
/// routeThrough joins them by shortest paths): the first is where the drive starts, the last is
/// its goal lanelet, beside the parking lot.
struct TownRoute {
  std::string name;
  std::vector<Id> via;
  Pose2 start;               ///< the ego's start (on the first lanelet, or in the lot)
  bool startsInLot = false;  ///< the full graph leaves the lot (LeaveGarage)
  ParkingSpot parking;       ///< where ParkNearGoal parks at the end
  std::string description;
};

/// PAPER.md's point E: the ego on the left one of the two southbound lanes of B, 1 m into the
/// only stretch where it may change to the right lane; ahead, the route turns right onto A from
/// the right lane and ends beside the lot P1. From `pose`, FollowEgoLane's corridor
/// (geometry::followLaneCorridor: it ends at the last lanelet from which the needed lane change
/// is still possible) reaches 74 m ahead with one lane change still needed; ChangeLaneRight's
/// (geometry::laneChangeCorridor) runs through the right turn to the route's goal, 243 m ahead,
/// with none needed. Before the stretch a solid line keeps the ego on its lane, so E is where
/// ChangeLaneRight first becomes applicable.
struct PointE {
  Pose2 pose;
  Id lanelet = 0;
  double followLaneLength = 74.0;
  double changeLaneRightLength = 243.0;
};

struct TownIntersection {
  std::string name;
  Point2 centre;
  int arms = 0;
  bool signalized = false;
  std::vector<Id> rightOfWay;     ///< right_of_way regulatory elements
  std::vector<Id> trafficLights;  ///< traffic_light regulatory elements
  std::vector<Id> crosswalks;     ///< crosswalk lanelets
  std::vector<Id> lanelets;       ///< the junction's connector lanelets
};

struct TownInfo {
  geometry::GeoPoint origin = kTownOrigin;
  TownRoute experiment;  ///< the experiment graph's default route, about 5.7 km
  TownRoute full;        ///< the full graph's default route: the same with the highway
  PointE pointE;
  std::vector<TownIntersection> intersections;  ///< junctions with three or more arms
  std::vector<Id> roundabout;                   ///< its ring lanelets
  std::vector<Id> roundaboutRightOfWay;         ///< its entries yield to the ring
  std::vector<Id> parkingAreas;
  std::vector<ParkingSpot> parkingSpots;
  std::vector<Id> crosswalks;
  std::vector<Id> onRamp;   ///< lanelets tagged ramp=on
  std::vector<Id> exitRamp; ///< lanelets tagged ramp=off
  std::vector<int> speedLimitsKmh;  ///< the distinct posted limits
  /// Named lanelets for scenarios and tests, e.g. "B south lane 1 at E", "A west lane 0 at P1".
  std::map<std::string, Id> places;
  Id place(const std::string& name) const;
};

struct Town {
  std::string osm;  ///< the Lanelet2 OSM document
  TownInfo info;
};

/// Builds the town (about 30 ms).
Town generateTown();

/// The projector the town's coordinates are given in (UTM around kTownOrigin).
std::unique_ptr<geometry::Projector> townProjector();

/// Loads the town's OSM text with the project's Lanelet2 loader (strict), as a file would be.
geometry::LaneletMap loadTown(const Town& town, const std::string& source = "town");

/// The route of a TownRoute on the loaded town (nullopt if a leg has no route).
std::optional<geometry::Route> townRoute(const geometry::RoutingGraph& graph, const TownRoute& route);

}  // namespace arbiter::simulation
