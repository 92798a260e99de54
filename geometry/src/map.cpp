#include "arbiter/geometry/map.hpp"

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace arbiter::geometry {

std::string toString(RegulatoryElement::Kind kind) {
  switch (kind) {
    case RegulatoryElement::Kind::TrafficLight: return "traffic_light";
    case RegulatoryElement::Kind::RightOfWay: return "right_of_way";
    case RegulatoryElement::Kind::SpeedLimit: return "speed_limit";
    case RegulatoryElement::Kind::TrafficSign: return "traffic_sign";
    case RegulatoryElement::Kind::AllWayStop: return "all_way_stop";
    case RegulatoryElement::Kind::Other: return "other";
  }
  return "other";
}

std::string toString(SignalColor color) {
  switch (color) {
    case SignalColor::Red: return "red";
    case SignalColor::RedYellow: return "red_yellow";
    case SignalColor::Yellow: return "yellow";
    case SignalColor::Green: return "green";
    case SignalColor::Inactive: return "inactive";
  }
  return "inactive";
}

double SignalProgram::cycleLength() const {
  double total = 0.0;
  for (const SignalPhase& p : phases) total += p.duration;
  return total;
}

SignalColor SignalProgram::colorAt(double t) const {
  const double cycle = cycleLength();
  if (phases.empty() || !(cycle > 0.0) || !std::isfinite(t)) return SignalColor::Inactive;
  double into = std::fmod(t - timeOffset, cycle);
  if (into < 0.0) into += cycle;
  for (const SignalPhase& p : phases) {
    if (into < p.duration) return p.color;
    into -= p.duration;
  }
  return phases.back().color;  // rounding at the very end of the cycle
}

struct LaneletMap::Data {
  std::string source;
  std::string format;
  std::vector<MapPoint> points;
  std::vector<LineString> lines;
  std::vector<Lanelet> lanelets;
  std::vector<Area> areas;
  std::vector<RegulatoryElement> regulatoryElements;
  std::vector<Intersection> intersections;
  std::unordered_map<Id, std::size_t> lineIndex;
  std::unordered_map<Id, std::size_t> laneletIndex;
  std::unordered_map<Id, std::size_t> areaIndex;
  std::unordered_map<Id, std::size_t> regulatoryIndex;
  std::vector<DirectedLanelet> directed;
  /// Index into directed for {forward, inverted}; -1 where not drivable that way.
  std::unordered_map<Id, std::array<long, 2>> directedIndex;
  BoundingBox bounds;
};

LaneletMap::LaneletMap() : data_(std::make_unique<Data>()) {}
LaneletMap::~LaneletMap() = default;
LaneletMap::LaneletMap(LaneletMap&&) noexcept = default;
LaneletMap& LaneletMap::operator=(LaneletMap&&) noexcept = default;

const std::vector<MapPoint>& LaneletMap::points() const { return data_->points; }
const std::vector<LineString>& LaneletMap::lineStrings() const { return data_->lines; }
const std::vector<Lanelet>& LaneletMap::lanelets() const { return data_->lanelets; }
const std::vector<Area>& LaneletMap::areas() const { return data_->areas; }
const std::vector<RegulatoryElement>& LaneletMap::regulatoryElements() const {
  return data_->regulatoryElements;
}
const std::vector<Intersection>& LaneletMap::intersections() const { return data_->intersections; }

namespace {
template <typename T>
const T* find(const std::unordered_map<Id, std::size_t>& index, const std::vector<T>& items, Id id) {
  const auto it = index.find(id);
  return it == index.end() ? nullptr : &items[it->second];
}
}  // namespace

const Lanelet* LaneletMap::lanelet(Id id) const {
  return find(data_->laneletIndex, data_->lanelets, id);
}
const LineString* LaneletMap::lineString(Id id) const {
  return find(data_->lineIndex, data_->lines, id);
}
const Area* LaneletMap::area(Id id) const { return find(data_->areaIndex, data_->areas, id); }
const RegulatoryElement* LaneletMap::regulatoryElement(Id id) const {
  return find(data_->regulatoryIndex, data_->regulatoryElements, id);
}
const Lanelet& LaneletMap::laneletAt(Id id) const {
  const Lanelet* l = lanelet(id);
  if (l == nullptr) throw std::out_of_range("lanelet " + std::to_string(id) + " is not in the map");
  return *l;
}

const std::vector<DirectedLanelet>& LaneletMap::directedLanelets() const { return data_->directed; }

const DirectedLanelet* LaneletMap::directed(LaneletRef ref) const {
  const auto it = data_->directedIndex.find(ref.id);
  if (it == data_->directedIndex.end()) return nullptr;
  const long i = it->second[ref.inverted ? 1 : 0];
  return i < 0 ? nullptr : &data_->directed[static_cast<std::size_t>(i)];
}

const DirectedLanelet& LaneletMap::directedAt(LaneletRef ref) const {
  const DirectedLanelet* d = directed(ref);
  if (d == nullptr) {
    throw std::out_of_range("lanelet " + std::to_string(ref.id) +
                            (ref.inverted ? " (inverted)" : "") + " is not drivable in the map");
  }
  return *d;
}

BoundingBox LaneletMap::bounds() const { return data_->bounds; }
const std::string& LaneletMap::source() const { return data_->source; }
const std::string& LaneletMap::format() const { return data_->format; }

// ---------------------------------------------------------------------------------------------

MapBuilder::MapBuilder(std::string source, std::string format) {
  map_.data_->source = std::move(source);
  map_.data_->format = std::move(format);
}

void MapBuilder::addPoint(MapPoint point) { map_.data_->points.push_back(point); }
void MapBuilder::addLineString(LineString line) { map_.data_->lines.push_back(std::move(line)); }
void MapBuilder::addLanelet(Lanelet lanelet) { map_.data_->lanelets.push_back(std::move(lanelet)); }
void MapBuilder::addArea(Area area) { map_.data_->areas.push_back(std::move(area)); }
void MapBuilder::addRegulatoryElement(RegulatoryElement element) {
  map_.data_->regulatoryElements.push_back(std::move(element));
}
void MapBuilder::addIntersection(Intersection intersection) {
  map_.data_->intersections.push_back(std::move(intersection));
}
void MapBuilder::addSuccessor(Id from, Id to) { successors_.emplace_back(from, to); }
void MapBuilder::addNeighbour(Id from, Side side, Id to, bool sameDirection,
                              bool laneChangeAllowed) {
  neighbours_.push_back({from, side, to, sameDirection, laneChangeAllowed});
}

namespace {

/// A bound of a directed lanelet: the line it uses and whether it runs along the line.
struct BoundUse {
  Id line = 0;
  bool alongLine = true;
  friend bool operator==(const BoundUse&, const BoundUse&) = default;
};

struct BoundUseHash {
  std::size_t operator()(const BoundUse& b) const {
    return std::hash<Id>{}(b.line) * 2 + (b.alongLine ? 1 : 0);
  }
};

struct PairHash {
  std::size_t operator()(const std::pair<Id, Id>& p) const {
    return std::hash<Id>{}(p.first) * 1'000'003u ^ std::hash<Id>{}(p.second);
  }
};

/// Lanelet2's vehicle rule for crossing a line from one side.
bool mayCross(Crossing crossing, bool fromLeftSideOfLine) {
  switch (crossing) {
    case Crossing::Both: return true;
    case Crossing::FromLeft: return fromLeftSideOfLine;
    case Crossing::FromRight: return !fromLeftSideOfLine;
    case Crossing::None: return false;
  }
  return false;
}

}  // namespace

LaneletMap MapBuilder::build(bool inferRelations) {
  LaneletMap::Data& d = *map_.data_;
  for (std::size_t i = 0; i < d.lines.size(); ++i) d.lineIndex[d.lines[i].id] = i;
  for (std::size_t i = 0; i < d.lanelets.size(); ++i) d.laneletIndex[d.lanelets[i].id] = i;
  for (std::size_t i = 0; i < d.areas.size(); ++i) d.areaIndex[d.areas[i].id] = i;
  for (std::size_t i = 0; i < d.regulatoryElements.size(); ++i) {
    d.regulatoryIndex[d.regulatoryElements[i].id] = i;
  }

  // Directed lanelets; the bound uses and end point ids drive the inference below.
  std::vector<BoundUse> leftUse;
  std::vector<BoundUse> rightUse;
  std::vector<std::pair<Id, Id>> startKey;
  std::vector<std::pair<Id, Id>> endKey;
  auto lineEnds = [&](Id lineId, bool along) -> std::pair<Id, Id> {
    const LineString* line = find(d.lineIndex, d.lines, lineId);
    if (line == nullptr || line->pointIds.empty()) return {0, 0};
    return along ? std::pair{line->pointIds.front(), line->pointIds.back()}
                 : std::pair{line->pointIds.back(), line->pointIds.front()};
  };
  for (const Lanelet& l : d.lanelets) {
    d.bounds.extend(l.left.bounds());
    d.bounds.extend(l.right.bounds());
    std::array<long, 2> index{-1, -1};
    for (const bool inverted : {false, true}) {
      if (inverted && l.oneWay) continue;
      DirectedLanelet dl;
      dl.ref = {l.id, inverted};
      dl.lanelet = &l;
      BoundUse left{l.leftBoundId, !l.leftInverted};
      BoundUse right{l.rightBoundId, !l.rightInverted};
      if (!inverted) {
        dl.left = l.left;
        dl.right = l.right;
        dl.centre = l.centre;
      } else {
        // Driving the other way swaps the bounds and reverses them.
        dl.left = l.right.reversed();
        dl.right = l.left.reversed();
        dl.centre = l.centre.reversed();
        std::swap(left, right);
        left.alongLine = !left.alongLine;
        right.alongLine = !right.alongLine;
      }
      const auto [leftFirst, leftLast] = lineEnds(left.line, left.alongLine);
      const auto [rightFirst, rightLast] = lineEnds(right.line, right.alongLine);
      startKey.emplace_back(leftFirst, rightFirst);
      endKey.emplace_back(leftLast, rightLast);
      leftUse.push_back(left);
      rightUse.push_back(right);
      index[inverted ? 1 : 0] = static_cast<long>(d.directed.size());
      d.directed.push_back(std::move(dl));
    }
    d.directedIndex[l.id] = index;
  }
  for (const Area& a : d.areas) {
    for (const Polyline& ring : a.outer) d.bounds.extend(ring.bounds());
  }

  if (inferRelations) {
    // Successor: our bounds end where its bounds start (Lanelet2's "follows", by point id).
    std::unordered_multimap<std::pair<Id, Id>, std::size_t, PairHash> byStart;
    for (std::size_t i = 0; i < d.directed.size(); ++i) {
      if (startKey[i].first != 0 || startKey[i].second != 0) byStart.emplace(startKey[i], i);
    }
    for (std::size_t i = 0; i < d.directed.size(); ++i) {
      const auto [begin, end] = byStart.equal_range(endKey[i]);
      for (auto it = begin; it != end; ++it) {
        DirectedLanelet& to = d.directed[it->second];
        if (to.ref.id == d.directed[i].ref.id) continue;  // not our own other direction
        d.directed[i].successors.push_back(to.ref);
        to.predecessors.push_back(d.directed[i].ref);
      }
    }
    // Neighbours: a lanelet whose right bound is our left bound, in the same direction, is our
    // left neighbour; one whose left bound is our left bound reversed is oncoming traffic.
    std::unordered_multimap<BoundUse, std::size_t, BoundUseHash> byLeft;
    std::unordered_multimap<BoundUse, std::size_t, BoundUseHash> byRight;
    for (std::size_t i = 0; i < d.directed.size(); ++i) {
      byLeft.emplace(leftUse[i], i);
      byRight.emplace(rightUse[i], i);
    }
    auto findNeighbour = [&](std::size_t i, bool leftSide) -> std::optional<Neighbour> {
      const BoundUse bound = leftSide ? leftUse[i] : rightUse[i];
      const DirectedLanelet& self = d.directed[i];
      const auto& sameIndex = leftSide ? byRight : byLeft;
      const auto& oppositeIndex = leftSide ? byLeft : byRight;
      const LineString* line = find(d.lineIndex, d.lines, bound.line);
      std::optional<Neighbour> best;
      for (auto [it, end] = sameIndex.equal_range(bound); it != end; ++it) {
        const DirectedLanelet& other = d.directed[it->second];
        if (other.ref.id == self.ref.id) continue;
        // Our side of the line, read along the line: a left bound has us on its right.
        const bool usOnLeftOfLine = leftSide ? !bound.alongLine : bound.alongLine;
        const bool allowed = line != nullptr && self.lanelet->vehicleAccess &&
                             other.lanelet->vehicleAccess && mayCross(line->crossing, usOnLeftOfLine);
        Neighbour n{other.ref, true, allowed};
        // Prefer a drivable neighbour when several lanelets share the line.
        if (!best || (!best->laneChangeAllowed && allowed)) best = n;
      }
      if (best) return best;
      for (auto [it, end] = oppositeIndex.equal_range(BoundUse{bound.line, !bound.alongLine});
           it != end; ++it) {
        const DirectedLanelet& other = d.directed[it->second];
        if (other.ref.id == self.ref.id) continue;
        return Neighbour{other.ref, false, false};
      }
      return std::nullopt;
    };
    for (std::size_t i = 0; i < d.directed.size(); ++i) {
      d.directed[i].leftNeighbour = findNeighbour(i, true);
      d.directed[i].rightNeighbour = findNeighbour(i, false);
    }
  } else {
    auto index = [&](LaneletRef ref) -> long {
      const auto it = d.directedIndex.find(ref.id);
      return it == d.directedIndex.end() ? -1 : it->second[ref.inverted ? 1 : 0];
    };
    auto link = [&](LaneletRef from, LaneletRef to) {
      const long a = index(from);
      const long b = index(to);
      if (a < 0 || b < 0) return;  // the loader reports unknown references
      auto& succ = d.directed[static_cast<std::size_t>(a)].successors;
      if (std::find(succ.begin(), succ.end(), to) != succ.end()) return;
      succ.push_back(to);
      d.directed[static_cast<std::size_t>(b)].predecessors.push_back(from);
    };
    for (const auto& [from, to] : successors_) {
      link({from, false}, {to, false});
      // Two lanelets both drivable both ways: driven back, the successor leads into us.
      link({to, true}, {from, true});
    }
    for (const ExplicitNeighbour& n : neighbours_) {
      const long a = index({n.from, false});
      if (a < 0 || index({n.to, false}) < 0) continue;
      DirectedLanelet& self = d.directed[static_cast<std::size_t>(a)];
      (n.side == Side::Left ? self.leftNeighbour : self.rightNeighbour) =
          Neighbour{{n.to, false}, n.sameDirection, n.laneChangeAllowed};
      // Our other direction sees the neighbour on its other side, in the other direction
      // relative to it (or the neighbour's own other direction, which then runs with it). A
      // lane change there needs the markings, which only the loader knows: not allowed.
      const long back = index({n.from, true});
      if (back < 0) continue;
      DirectedLanelet& inverted = d.directed[static_cast<std::size_t>(back)];
      const LaneletRef target{n.to, n.sameDirection && index({n.to, true}) >= 0};
      const bool same = n.sameDirection == target.inverted;
      (n.side == Side::Left ? inverted.rightNeighbour : inverted.leftNeighbour) = Neighbour{target, same, false};
    }
  }
  return std::move(map_);
}

}  // namespace arbiter::geometry
