#pragma once
// Internal: what the traffic model needs of a map, derived once: the drivable directed lanelets
// as nodes with successors and lane-change neighbours, the conflict zones between lanelets that
// cross or merge (with who yields), the stop lines of traffic lights and the crosswalks each
// lanelet crosses, and the signal groups (traffic-light elements of one junction).
//
// Who yields at a conflict, in this order:
//   1. the map's right_of_way elements: a lanelet (or its approach, the lanelet before it) among
//      an element's `yield` members yields to one among its `right_of_way` members;
//   2. both controlled by traffic lights: the signals separate them (first come, first served);
//   3. otherwise German StVO: right before left (the one that has the other coming from its
//      right yields); head-on, the one that turns more yields.

#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "arbiter/behaviors/environment.hpp"
#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/polyline.hpp"

namespace arbiter::simulation::detail {

using geometry::Id;
using geometry::LaneletRef;
using geometry::Point2;

struct Conflict {
  int other = -1;     ///< node index of the other lanelet
  double s0 = 0.0;    ///< zone on this lanelet (arc length of its centre)
  double s1 = 0.0;
  double o0 = 0.0;    ///< zone on the other lanelet
  double o1 = 0.0;
  int yield = 0;      ///< +1 this one yields, -1 the other yields, 0 first come first served
  bool merge = false;
};

struct CrosswalkCrossing {
  int crosswalk = -1;  ///< index into Network::crosswalks
  double s = 0.0;      ///< where this lanelet's centre crosses the crosswalk's centre
  double u = 0.0;      ///< where along the crosswalk
};

struct LaneNode {
  LaneletRef ref;
  const geometry::DirectedLanelet* lanelet = nullptr;
  double length = 0.0;
  double speedLimit = 13.9;
  double width = 3.5;
  std::vector<int> successors;
  std::vector<int> predecessors;
  int left = -1;   ///< same-direction neighbour across a line that may be crossed
  int right = -1;
  double turn = 0.0;  ///< heading change from start to end (rad, left > 0)
  double maxCurvature = 0.0;
  std::vector<Conflict> conflicts;
  Id light = 0;       ///< traffic_light element whose stop line ends this lanelet
  std::vector<CrosswalkCrossing> crosswalks;
  bool highway = false;
  bool rampOn = false;
};

struct Crosswalk {
  Id lanelet = 0;
  geometry::Polyline centre;  ///< along the walking direction
  int group = -1;             ///< signal group whose pedestrian phase it follows (-1: zebra)
  std::vector<std::pair<int, double>> lanes;  ///< vehicle nodes crossing it, with their s
};

struct SignalGroup {
  Point2 centre;
  std::vector<Id> elements;  ///< traffic_light elements, in phase order (counter-clockwise)
  std::vector<std::vector<Id>> lights;  ///< per element: its traffic light ways
  double offset = 0.0;       ///< s, phase shift of this group's cycle
};

class Network {
 public:
  explicit Network(const geometry::LaneletMap& map);

  const std::vector<LaneNode>& nodes() const { return nodes_; }
  const LaneNode& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  int index(LaneletRef ref) const;  ///< -1 if not a drivable node
  const std::vector<Crosswalk>& crosswalks() const { return crosswalks_; }
  const std::vector<SignalGroup>& groups() const { return groups_; }
  /// The group of a traffic_light element (-1 if none).
  int groupOf(Id element) const;
  const geometry::LaneletMap& map() const { return map_; }

 private:
  void buildNodes();
  void buildConflicts();
  void buildSignals();
  void buildCrosswalks();

  const geometry::LaneletMap& map_;
  std::vector<LaneNode> nodes_;
  std::map<LaneletRef, int> index_;
  std::vector<Crosswalk> crosswalks_;
  std::vector<SignalGroup> groups_;
  std::map<Id, int> groupOf_;
};

/// First crossing of two polylines: arc lengths on both.
std::optional<std::pair<double, double>> firstCrossing(const geometry::Polyline& a, const geometry::Polyline& b);

}  // namespace arbiter::simulation::detail
