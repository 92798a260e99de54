#pragma once
// The semantic lanelet map: points, line strings (lane markings, curbs, virtual lines...),
// lanelets with oriented bounds, areas and regulatory elements, plus the lanelet relations
// derived once at construction: successors, left/right neighbours (shared bound) and whether
// a lane change across that bound is allowed, for each driving direction of a lanelet.
//
// A lanelet that may be driven both ways (Lanelet2 one_way=no) appears twice in the relations,
// as LaneletRef{id, false} and LaneletRef{id, true}; the inverted one swaps and reverses its
// bounds. Maps are built by the loaders (lanelet2.hpp, commonroad.hpp) through MapBuilder.

#include <compare>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "arbiter/geometry/polyline.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

using Attributes = std::map<std::string, std::string>;

struct MapPoint {
  Id id = 0;
  Point2 position;
};

/// Which sides a line may be crossed from, read along the line's own direction (Lanelet2's
/// traffic rules for vehicles: dashed both ways, dashed_solid only from its left side,
/// solid_dashed only from its right side, solid/virtual/curbs never).
enum class Crossing { None, Both, FromLeft, FromRight };

struct LineString {
  Id id = 0;
  std::string type;     ///< Lanelet2 type: line_thin, line_thick, curbstone, virtual, ...
  std::string subtype;  ///< solid, dashed, solid_dashed, dashed_solid, low, high, ...
  std::vector<Id> pointIds;  ///< empty for CommonRoad bounds (they have no point ids)
  Polyline polyline;
  Crossing crossing = Crossing::None;
  Attributes attributes;
};

/// A stop line that a CommonRoad lanelet declares itself (<stopLine>). Lanelet2 stop lines are
/// line strings referenced by regulatory elements (ref_line) instead.
struct LaneletStopLine {
  /// The line as in the file; empty when the file gives no points: the stop line is then the
  /// lanelet's end (CommonRoad 2020a).
  Polyline line;
  std::string marking;      ///< solid, dashed, ... as in the file
  std::vector<Id> signs;    ///< traffic signs that the stop line belongs to (stop, yield)
  std::vector<Id> lights;   ///< traffic lights that the stop line belongs to
};

/// A lanelet in its stored orientation, bounds already re-oriented to run the same way.
struct Lanelet {
  Id id = 0;
  std::string subtype;   ///< Lanelet2 subtype (road, highway, crosswalk...) or CommonRoad laneletType
  std::string location;  ///< urban / nonurban when known
  bool oneWay = true;
  bool vehicleAccess = true;  ///< passable for cars (traffic rules: road, highway, ...)
  double speedLimit = 0.0;    ///< m/s, from the lanelet, its regulatory elements or the rules
  Id leftBoundId = 0;
  Id rightBoundId = 0;
  bool leftInverted = false;   ///< the stored left way runs against the lanelet
  bool rightInverted = false;
  Polyline left;
  Polyline right;
  Polyline centre;
  std::vector<Id> regulatoryElements;
  std::optional<LaneletStopLine> stopLine;  ///< CommonRoad only
  /// Its bounds could not be cleaned at load: a bound of zero length, or bounds that cross each
  /// other. The loader warns, and the routing graph leaves it out (nothing routes through it).
  bool degenerate = false;
  Attributes attributes;
};

struct Area {
  Id id = 0;
  std::string subtype;  ///< parking, keepout, vegetation, walkway, building, ...
  std::vector<Polyline> outer;  ///< closed rings (first point repeated at the end)
  std::vector<Polyline> inner;
  Attributes attributes;
};

enum class SignalColor { Red, RedYellow, Yellow, Green, Inactive };
std::string toString(SignalColor color);

/// One phase of a fixed-time traffic light program.
struct SignalPhase {
  SignalColor color = SignalColor::Red;
  double duration = 0.0;  ///< seconds
};

/// A fixed-time program (CommonRoad <cycle>): the phases repeat forever, and the first phase
/// starts at t = timeOffset (as commonroad-io reads it), so at time t the light shows the phase
/// that contains (t - timeOffset) modulo the cycle length, for any t, also t < timeOffset.
struct SignalProgram {
  std::vector<SignalPhase> phases;
  double timeOffset = 0.0;  ///< seconds
  double cycleLength() const;
  /// Colour at time t (seconds); Inactive for a program without phases or of zero length.
  SignalColor colorAt(double t) const;
};

struct RegulatoryElement {
  enum class Kind { TrafficLight, RightOfWay, SpeedLimit, TrafficSign, AllWayStop, Other };
  Id id = 0;
  Kind kind = Kind::Other;
  std::string subtype;  ///< as in the file (traffic_light, right_of_way, R2-1, 274, ...)
  /// Referenced element ids by role (refers, ref_line, right_of_way, yield, ...).
  std::map<std::string, std::vector<Id>> members;
  std::optional<double> speedLimit;  ///< m/s, for speed limits
  std::optional<Point2> position;    ///< CommonRoad signs and lights
  /// Sign ids as in the file, one per sign element (CommonRoad trafficSignID, e.g. 205, R1-1;
  /// Lanelet2: the subtypes of the sign ways it refers to, e.g. de205).
  std::vector<std::string> signs;
  /// Traffic lights: the fixed-time program when the file has one (CommonRoad <cycle>),
  /// whether the light is in operation, and the directions it shows (CommonRoad <direction>).
  std::optional<SignalProgram> program;
  bool active = true;
  std::string direction;
  Attributes attributes;
};

/// One arm of an intersection (CommonRoad <incoming>): the lanelets that lead into it, the
/// lanelets by which they turn right, go straight or turn left, and the incoming on its left.
struct IntersectionIncoming {
  Id id = 0;
  std::vector<Id> lanelets;
  std::vector<Id> successorsRight;
  std::vector<Id> successorsStraight;
  std::vector<Id> successorsLeft;
  /// CommonRoad isLeftOf, read as commonroad-io does: the incoming that lies on the left of
  /// this one (the right-before-left rule then gives this incoming priority over that one).
  std::optional<Id> leftOf;
};

/// An intersection declared by the map (CommonRoad <intersection>).
struct Intersection {
  Id id = 0;
  std::vector<IntersectionIncoming> incomings;
  std::vector<Id> crossings;  ///< lanelets (usually crosswalks) that cross the intersection
};

std::string toString(RegulatoryElement::Kind kind);

/// One driving direction of a lanelet.
struct LaneletRef {
  Id id = 0;
  bool inverted = false;
  friend auto operator<=>(const LaneletRef&, const LaneletRef&) = default;
  LaneletRef opposite() const { return {id, !inverted}; }
};

struct Neighbour {
  LaneletRef lanelet;
  bool sameDirection = true;
  bool laneChangeAllowed = false;  ///< traffic rules across the shared bound, from our side
};

/// A lanelet seen in one driving direction: bounds and centre line oriented along it.
struct DirectedLanelet {
  LaneletRef ref;
  const Lanelet* lanelet = nullptr;
  Polyline left;
  Polyline right;
  Polyline centre;
  std::vector<LaneletRef> successors;
  std::vector<LaneletRef> predecessors;
  std::optional<Neighbour> leftNeighbour;
  std::optional<Neighbour> rightNeighbour;
};

class LaneletMap {
 public:
  LaneletMap();
  ~LaneletMap();
  LaneletMap(LaneletMap&&) noexcept;
  LaneletMap& operator=(LaneletMap&&) noexcept;
  LaneletMap(const LaneletMap&) = delete;
  LaneletMap& operator=(const LaneletMap&) = delete;

  const std::vector<MapPoint>& points() const;
  const std::vector<LineString>& lineStrings() const;
  const std::vector<Lanelet>& lanelets() const;
  const std::vector<Area>& areas() const;
  const std::vector<RegulatoryElement>& regulatoryElements() const;
  /// Intersections the file declares (CommonRoad); Lanelet2 maps declare none.
  const std::vector<Intersection>& intersections() const;

  /// Lookups by id; nullptr if absent.
  const Lanelet* lanelet(Id id) const;
  const LineString* lineString(Id id) const;
  const Area* area(Id id) const;
  const RegulatoryElement* regulatoryElement(Id id) const;
  /// Lookup that throws std::out_of_range naming the id.
  const Lanelet& laneletAt(Id id) const;

  /// Every drivable direction: each lanelet once, two-way lanelets twice.
  const std::vector<DirectedLanelet>& directedLanelets() const;
  /// The directed lanelet, or nullptr if the lanelet is absent or not drivable that way.
  const DirectedLanelet* directed(LaneletRef ref) const;
  const DirectedLanelet& directedAt(LaneletRef ref) const;

  /// Bounding box of all lanelets and areas.
  BoundingBox bounds() const;

  /// File it came from and its format ("lanelet2", "commonroad 2020a", ...).
  const std::string& source() const;
  const std::string& format() const;

 private:
  friend class MapBuilder;
  struct Data;
  std::unique_ptr<Data> data_;
};

/// Builds a LaneletMap: the loaders add elements, then build() derives the relations. With
/// inferRelations (Lanelet2), successors and neighbours come from shared points and shared
/// bounds; otherwise (CommonRoad) from the explicit relations added here.
class MapBuilder {
 public:
  MapBuilder(std::string source, std::string format);
  void addPoint(MapPoint point);
  void addLineString(LineString line);
  void addLanelet(Lanelet lanelet);
  void addArea(Area area);
  void addRegulatoryElement(RegulatoryElement element);
  void addIntersection(Intersection intersection);
  void addSuccessor(Id from, Id to);
  enum class Side { Left, Right };
  void addNeighbour(Id from, Side side, Id to, bool sameDirection, bool laneChangeAllowed);
  LaneletMap build(bool inferRelations);

 private:
  struct ExplicitNeighbour {
    Id from;
    Side side;
    Id to;
    bool sameDirection;
    bool laneChangeAllowed;
  };
  LaneletMap map_;
  std::vector<std::pair<Id, Id>> successors_;
  std::vector<ExplicitNeighbour> neighbours_;
};

}  // namespace arbiter::geometry
