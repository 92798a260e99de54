#pragma once
// The traffic rules of a map, answered per directed lanelet (LaneletRef) as plain values: the
// speed limit, the stop lines on it and why, the traffic lights that control it, the lanelets
// it conflicts with (crossing or merging) and who has priority there, the crosswalks that cross
// it, and the intersection it belongs to. Built once per map from what the file says (Lanelet2
// regulatory elements; CommonRoad signs, lights, stop lines and intersections) and from the
// lanelet geometry (where areas overlap). Behaviors only ask; nothing here changes over time
// except a light's colour, which TrafficLight::program gives for any time when the file has it.
//
// Conflicts: two directed lanelets conflict where their areas overlap by more than
// TrafficRuleOptions::minOverlapWidth across and along both, unless they are the same lanelet, successor and
// predecessor, lateral neighbours (either direction) or diverge from a common predecessor.
// Lanelets that share a successor merge; all others cross. Priority is what the map says:
// Lanelet2 right_of_way / all_way_stop elements and traffic lights, CommonRoad traffic lights,
// priority/yield/stop signs and intersections (isLeftOf: right before left), and between
// opposite approaches of equal standing the rule that a left turn yields to oncoming traffic;
// Unknown otherwise (the behavior applies its documented default). Right-hand traffic.
// docs/geometry.md ("Traffic rules") has the details.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/polyline.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

namespace detail {
class TrafficRuleBuilder;
}

enum class StopReason {
  TrafficLight,  ///< stop while the light is red (or yellow, when it is safe to stop)
  Yield,         ///< wait here if conflicting traffic with priority comes (yield sign / role)
  Stop,          ///< stop sign: always stop, then go when the way is clear
  AllWayStop,    ///< stop; the first to stop goes first
  StopLine,      ///< a stop line marking that no sign or light explains (CommonRoad)
};
std::string toString(StopReason reason);

struct StopLine {
  /// The line as the map gives it; for a stop line at the lanelet's end (the map gives no line)
  /// the segment from the end of the left bound to the end of the right bound.
  Polyline line;
  /// Arc length along the directed lanelet's centre line where the line crosses it.
  double s = 0.0;
  StopReason reason = StopReason::StopLine;
  std::optional<Id> trafficLight;  ///< for TrafficLight: the light (see TrafficRuleIndex::trafficLight)
  /// What makes it: the regulatory element (Lanelet2), the sign or light (CommonRoad), or the
  /// lanelet itself for a CommonRoad <stopLine> without references.
  Id source = 0;
  /// The map gives no line: the lanelet's end is the stop line (Lanelet2's and CommonRoad's
  /// default), or, for a lanelet inside an intersection, its start: its end lies past the
  /// conflicts it has to stop before.
  bool atLaneletEnd = false;
  /// Applies only while the traffic lights are out of order (Lanelet2 fallback=yes).
  bool fallback = false;
  bool atLaneletStart = false;  ///< see atLaneletEnd
};

/// A traffic light (a signal group): every lanelet that stops at it sees the same colour.
struct TrafficLight {
  Id id = 0;  ///< Lanelet2: the traffic_light regulatory element; CommonRoad: the trafficLight
  std::optional<Point2> position;  ///< CommonRoad position; Lanelet2: middle of its first light way
  std::vector<Id> bulbs;           ///< Lanelet2: the light ways (line strings) it refers to
  std::optional<SignalProgram> program;  ///< CommonRoad's fixed-time cycle; Lanelet2 has none
  bool active = true;              ///< false: switched off (CommonRoad <active>false, or no cycle)
  std::string direction;           ///< CommonRoad <direction> (all, left, straight, ...)
  std::vector<LaneletRef> controls;  ///< the lanelets that stop at it, in map order
  /// Other lights with a lanelet that crosses or merges with one of ours (so the two should not
  /// show green together), and whether every such conflict is permissive: settled by the rule
  /// that a left turn yields to oncoming traffic (signal plans often give both green).
  struct Conflicting {
    Id light = 0;
    bool permissive = false;
  };
  std::vector<Conflicting> conflicting;
};

enum class RightOfWay {
  Unknown,     ///< the map does not say (the behavior's default applies)
  Ours,        ///< this lanelet has priority over the other
  Theirs,      ///< this lanelet yields to the other
  BySignal,    ///< traffic lights decide: whoever has green goes
  AllWayStop,  ///< both stop; the first to stop goes first
};
std::string toString(RightOfWay who);

/// Where a priority comes from.
enum class PriorityBasis {
  None,
  RightOfWayElement,  ///< Lanelet2 right_of_way (roles right_of_way / yield)
  AllWayStopElement,  ///< Lanelet2 all_way_stop
  TrafficLights,      ///< both approaches have traffic lights
  Signs,              ///< priority / yield / stop signs on the approaches
  RightBeforeLeft,    ///< CommonRoad intersection: isLeftOf, the approach on the right goes first
  TurnRule,           ///< opposite approaches of equal standing: a left turn yields
};
std::string toString(PriorityBasis basis);

struct Priority {
  RightOfWay who = RightOfWay::Unknown;
  PriorityBasis basis = PriorityBasis::None;
  std::optional<Id> source;  ///< the element, sign or intersection that decides
  friend bool operator==(const Priority&, const Priority&) = default;
};

struct Conflict {
  enum class Kind { Crossing, Merging };
  LaneletRef other;
  Kind kind = Kind::Crossing;
  Interval ours;    ///< arc lengths on this directed lanelet's centre line where the areas overlap
  Interval theirs;  ///< the same on the other directed lanelet's centre line
  Priority priority;  ///< the rule in force
  /// For BySignal only: who yields when both lights show green at once (permissive turns),
  /// and when the lights are out of order (Lanelet2 fallback elements, signs).
  Priority bothGreen;
  Priority lightsOff;
  std::vector<Id> ourLights;    ///< lights of our approach
  std::vector<Id> theirLights;  ///< lights of theirs
};

/// A pedestrian crossing (a crosswalk lanelet) over this lanelet.
struct CrosswalkCrossing {
  Id crosswalk = 0;
  Interval s;  ///< arc lengths on this directed lanelet's centre line covered by the crosswalk
  std::vector<Point2> polygon;  ///< the crosswalk's outline: left bound, then right bound backwards
};

enum class Turn { Unknown, Straight, Left, Right };
std::string toString(Turn turn);

struct IntersectionInfo {
  Id id = 0;  ///< CommonRoad: the intersection's id; derived: the smallest member lanelet id
  bool declared = false;  ///< CommonRoad <intersection>; false: a cluster of conflicts (Lanelet2)
  std::vector<LaneletRef> lanelets;  ///< inside: the turning and crossing lanelets
  std::vector<LaneletRef> incoming;  ///< the lanelets that lead into it
  std::vector<Id> trafficLights;
  std::vector<Id> crosswalks;
};

struct LaneletRules {
  LaneletRef lanelet;
  double speedLimit = 0.0;               ///< m/s (Lanelet::speedLimit)
  std::vector<StopLine> stopLines;       ///< by s
  std::vector<Id> trafficLights;         ///< lights this lanelet stops at
  std::vector<Conflict> conflicts;       ///< by ours.min
  std::vector<CrosswalkCrossing> crosswalks;  ///< by s.min
  std::optional<Id> intersection;        ///< the intersection it lies inside
  std::optional<Id> approaches;          ///< the intersection it leads into (an incoming lanelet)
  /// Inside an intersection: how it turns, as the map declares it (CommonRoad successorsLeft/
  /// Right/Straight, Lanelet2 turn_direction) or else from its heading change (over 35 degrees).
  Turn turn = Turn::Unknown;
};

struct TrafficRuleOptions {
  /// Overlaps narrower than this across the lanelet, or shorter along it (metres), are
  /// touching bounds, not conflicts or crossings.
  double minOverlapWidth = 0.1;
  /// Spacing of the cross-sections that measure overlaps (metres); ends are refined to 2 cm.
  double sampleSpacing = 0.5;
  /// How far back (metres along predecessors) the rules of an intersection lanelet's approach
  /// are searched: the nearest lanelets behind it that refer to lights, right-of-way elements,
  /// signs or a CommonRoad incoming decide.
  double approachDistance = 100.0;
  /// A derived intersection (a cluster of conflicting lanelets) takes in the lanelets without
  /// conflicts that link it, over at most this many metres, to an approach's stop line or to
  /// another conflicting lanelet.
  double intersectionReach = 20.0;
};

/// Holds no reference to the map after construction: every answer is a copy.
class TrafficRuleIndex {
 public:
  explicit TrafficRuleIndex(const LaneletMap& map, const TrafficRuleOptions& options = {});
  ~TrafficRuleIndex();
  TrafficRuleIndex(TrafficRuleIndex&&) noexcept;
  TrafficRuleIndex& operator=(TrafficRuleIndex&&) noexcept;

  /// Rules of a directed lanelet; throws std::out_of_range naming it if the map has no such one.
  const LaneletRules& at(LaneletRef lanelet) const;
  const LaneletRules* find(LaneletRef lanelet) const;
  /// Every directed lanelet of the map, in the map's order.
  const std::vector<LaneletRules>& lanelets() const;

  const std::vector<TrafficLight>& trafficLights() const;
  const TrafficLight* trafficLight(Id id) const;
  const std::vector<IntersectionInfo>& intersections() const;
  const IntersectionInfo* intersection(Id id) const;

  /// Rules that could not be read as the map wrote them (a stop line that crosses none of its
  /// lanelets, an isLeftOf that contradicts the geometry, ...): warnings naming the element.
  const std::vector<LoadIssue>& issues() const;

 private:
  friend class detail::TrafficRuleBuilder;
  struct Data;
  std::unique_ptr<Data> data_;
};

}  // namespace arbiter::geometry
