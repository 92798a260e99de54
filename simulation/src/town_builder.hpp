#pragma once
// Internal: the building blocks of the embedded town (town.cpp lays the town out with them).
// Everything is written as Lanelet2 elements into an OsmDocument:
//   - Road: a reference polyline with lanes on its right (forward, driving along it) and on its
//     left (backward, driving against it). Its boundary lines are split into ways at stations,
//     and each lane is one lanelet per segment between stations, so that lane markings can
//     change along the road (dashed: lane changes allowed; solid: not).
//   - Junction: the arms are road ends; connector lanelets join incoming lanes to outgoing lanes
//     by Lanelet2's topology (a connector starts at the end nodes of its incoming lanelet and
//     ends at the start nodes of its outgoing one), with stop lines, right-of-way and
//     traffic-light regulatory elements and crosswalks.
//   - Roundabout: a one-lane ring with entries that yield and exits.
// Coordinates are local metres (x east, y north).

#include <array>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "osm_document.hpp"

namespace arbiter::simulation::detail {

struct Pose {
  Point2 p;
  double h = 0.0;  ///< heading, rad
};

/// A path sampled densely: points with headings and arc lengths.
struct Path {
  std::vector<Point2> points;
  std::vector<double> headings;
  std::vector<double> arc;
  double length() const { return arc.empty() ? 0.0 : arc.back(); }
  void push(Point2 p, double h);
  /// Point and heading at arc length s (linear between samples).
  Pose at(double s) const;
};

/// Straight line from a to b.
Path straightPath(Point2 a, Point2 b);
/// From `from` to `to` with tangents at both ends: straight - circular arc - straight where the
/// tangent lines meet ahead of `from` and behind `to`, else a cubic Hermite curve.
Path connectPath(Pose from, Pose to, double step = 1.0);
/// The circle arc around `centre` from angle a0 to a1 (counter-clockwise when a1 > a0).
Path arcPath(Point2 centre, double radius, double a0, double a1, double step = 1.0);
/// The path shifted sideways (left > 0) by an offset interpolated linearly along it.
std::vector<Point2> offsetPath(const Path& path, double startOffset, double endOffset);

/// One lane's cross-section at a road end, read in the lane's driving direction.
struct LaneEnd {
  Id left = 0;     ///< node of the left bound
  Id right = 0;    ///< node of the right bound
  Id lanelet = 0;  ///< the lanelet ending (incoming) or starting (outgoing) there
  double width = 0.0;
};

enum class Marking { Solid, Dashed };

struct RoadSpec {
  std::string name;
  std::vector<Point2> reference;  ///< at least two points; forward lanes lie on its right
  int forward = 1;                ///< lanes driving along the reference
  int backward = 1;               ///< lanes driving against it (0: one-way)
  double width = 3.5;
  int speedKmh = 50;
  std::string subtype = "road";
  std::string location = "urban";
  /// The line between the two directions (two-way) or the left edge (one-way).
  std::string centreType = "line_thin";
  std::string centreSubtype = "solid";
  std::string outerType = "curbstone";
  std::string outerSubtype = "high";
  std::string dividerType = "line_thin";
  /// Marking of divider d (between lanes d and d+1 counted from the right) of a direction on
  /// the segment [u0, u1], u measured in that direction's driving direction from where it
  /// enters the road, L the road's length. Default: solid for the first 10 m and the last
  /// 30 m, dashed between.
  std::function<Marking(bool forward, int divider, double u0, double u1, double length)> marking;
  /// Extra split points (arc lengths along the reference).
  std::vector<double> stations;
  /// Extra tags of a lane's lanelets: (forward, lane counted from the right) -> tags.
  std::function<Tags(bool forward, int lane)> laneTags;
  /// Existing nodes for the boundaries at the road's start (one-way roads only: boundary 0 is
  /// the left edge, boundary j the right bound of lane j-1 counted from the left), so that a
  /// road continues another one.
  std::vector<Id> startNodes;
  struct Frontage {
    bool forward = true;  ///< which side's outer bound
    double s0 = 0.0;      ///< along the reference
    double s1 = 0.0;
  };
  /// Stretches of the outer bound with a low curb (parking lot entrances).
  std::vector<Frontage> frontages;
  /// Segments longer than this are split (corridors are built from whole lanelets, so short
  /// lanelets keep them close to their requested length).
  double maxSegment = 100.0;
};

struct Road {
  std::string name;
  double length = 0.0;
  std::vector<double> stations;  ///< 0 ... length
  Path reference;
  int forward = 0;
  int backward = 0;
  double width = 0.0;
  int speedKmh = 0;
  /// lanelets[0 forward / 1 backward][lane counted from the right][segment in driving order].
  std::array<std::vector<std::vector<Id>>, 2> lanelets;
  /// Boundary nodes at each station: nodes[0 forward side / 1 backward side][boundary][station];
  /// boundary 0 is the reference line (shared by both sides).
  std::array<std::vector<std::vector<Id>>, 2> nodes;
  /// Boundary ways per segment: ways[side][boundary][segment along the reference].
  std::array<std::vector<std::vector<Id>>, 2> ways;
  /// Lane ends, [0] = rightmost lane: at the start (s = 0) and the end (s = length).
  std::vector<LaneEnd> startIn, startOut, endIn, endOut;
  struct FrontageWay {
    Id way = 0;
    Id first = 0;  ///< node at s0
    Id last = 0;   ///< node at s1
  };
  std::vector<FrontageWay> frontageWays;  ///< in RoadSpec::frontages order

  /// The lanelet of a lane (counted from the right) containing driving distance u.
  Id laneletAt(bool forwardDirection, int lane, double u) const;
};

Road buildRoad(OsmDocument& doc, const RoadSpec& spec);

enum class Turn { Straight, Left, Right };

/// A road end at a junction.
struct Arm {
  const Road* road = nullptr;
  bool atStart = false;  ///< the road's start (s = 0) lies at this junction
  int rank = 1;          ///< priority class: the arms with the highest rank have right of way
  std::vector<LaneEnd> in() const;   ///< lanes entering the junction, [0] = rightmost
  std::vector<LaneEnd> out() const;  ///< lanes leaving it
  double inHeading() const;          ///< heading of the traffic entering the junction here
  Point2 endPoint() const;           ///< the reference line's end at the junction
};

struct JunctionSpec {
  std::string name;
  Point2 centre;
  std::vector<Arm> arms;
  bool signalized = false;
  std::vector<int> crosswalkArms;  ///< arms that get a crosswalk across them
};

struct Movement {
  int fromArm = 0;
  int toArm = 0;
  int fromLane = 0;  ///< counted from the right
  int toLane = 0;
  Turn turn = Turn::Straight;
  Id lanelet = 0;
};

struct Junction {
  std::string name;
  Point2 centre;
  bool signalized = false;
  int arms = 0;
  std::vector<Arm> armList;
  std::vector<Movement> movements;
  std::vector<Id> approaches;    ///< the incoming road lanelets
  std::vector<Id> stopLines;     ///< stop line ways
  std::vector<Id> rightOfWay;    ///< right_of_way regulatory elements
  std::vector<Id> trafficLights; ///< traffic_light regulatory elements
  std::vector<Id> lightWays;     ///< traffic light ways
  std::vector<Id> crosswalks;    ///< crosswalk lanelets
  /// Movement lanelet from lane `fromLane` of arm a to arm b (0 when there is none).
  Id movement(int fromArm, int toArm, int fromLane) const;
};

Junction buildJunction(OsmDocument& doc, const JunctionSpec& spec);

/// A one-lane roundabout (counter-clockwise) around `centre`. Each arm's road end lies
/// `armDistance` from the centre; the entry of an arm leaves from its rightmost incoming lane
/// and yields to the ring, the exit feeds every outgoing lane.
struct RoundaboutSpec {
  std::string name;
  Point2 centre;
  double radius = 16.0;      ///< of the ring lane's centre line
  double laneWidth = 5.5;
  int speedKmh = 30;
  std::vector<Arm> arms;
};

struct Roundabout {
  std::string name;
  Point2 centre;
  std::vector<Id> ring;        ///< ring lanelets, counter-clockwise
  std::vector<Id> entries;     ///< per arm (0: none)
  std::vector<std::vector<Id>> exits;  ///< per arm, per outgoing lane
  std::vector<Id> rightOfWay;
  std::vector<Id> stopLines;
};

Roundabout buildRoundabout(OsmDocument& doc, const RoundaboutSpec& spec);

/// A connector lanelet with its own (virtual) bounds from the end of lane `a` to the start of
/// lane `b`; returns the lanelet id.
Id buildConnector(OsmDocument& doc, const LaneEnd& a, const LaneEnd& b, double headingA, double headingB,
                  Tags tags, const std::string& leftType = "virtual", const std::string& rightType = "virtual");

/// Tags of a vehicle lanelet.
Tags laneletTags(const std::string& subtype, const std::string& location, int speedKmh);

}  // namespace arbiter::simulation::detail
