#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <optional>
#include <set>
#include <unordered_set>
#include <utility>

#include "arbiter/geometry/lanelet2.hpp"
#include "lanelet_cleaning.hpp"
#include "vehicle_rules.hpp"
#include "xml_util.hpp"

namespace arbiter::geometry {

namespace detail {
std::optional<double> signSpeed(std::string_view sign) {
  // German speed signs (StVO): 274-NN limits to NN km/h; 274 alone is read as 30 km/h, as
  // Lanelet2's German rules do; 274.1 starts a 30 zone; 310 is a town entrance (50 km/h).
  std::string s(sign);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s.rfind("de", 0) == 0) s.erase(0, 2);
  if (s == "274" || s == "274.1" || s == "274_1") return 30.0 / 3.6;
  if (s == "310") return 50.0 / 3.6;
  if (s.rfind("274-", 0) == 0 || s.rfind("274_", 0) == 0) {
    const auto v = parseNumber<double>(std::string_view(s).substr(4));
    if (v && *v > 0.0) return *v / 3.6;
  }
  return std::nullopt;
}

std::optional<double> parseSpeed(std::string_view text) {
  std::string_view number = text;
  double factor = 1.0 / 3.6;  // km/h is Lanelet2's default unit
  auto strip = [&](std::string_view unit, double f) {
    if (number.size() >= unit.size() && number.substr(number.size() - unit.size()) == unit) {
      number.remove_suffix(unit.size());
      factor = f;
      return true;
    }
    return false;
  };
  strip("km/h", 1.0 / 3.6) || strip("kmh", 1.0 / 3.6) || strip("mph", 0.44704) ||
      strip("m/s", 1.0) || strip("mps", 1.0);
  const auto value = parseNumber<double>(number);
  if (!value || *value <= 0.0) return std::nullopt;
  return *value * factor;
}
}  // namespace detail

namespace {

using detail::parseNumber;

std::string tag(const Attributes& tags, const std::string& key) {
  const auto it = tags.find(key);
  return it == tags.end() ? std::string{} : it->second;
}

double signedArea(const std::vector<Point2>& ring) {
  double area = 0.0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    area += cross(ring[i], ring[(i + 1) % ring.size()]);
  }
  return 0.5 * area;
}

class Lanelet2Builder {
 public:
  Lanelet2Builder(const osm::File& file, const Projector& projector, const LoadOptions& options,
                  std::vector<LoadIssue>& issues)
      : file_(file), projector_(projector), options_(options), issues_(issues),
        builder_(file.path, "lanelet2") {}

  LaneletMap build() {
    buildPoints();
    buildLineStrings();
    // Regulatory elements first, so lanelets can check their references against them.
    for (Id id : file_.relationOrder) {
      const osm::Relation& r = file_.relations.at(id);
      if (tag(r.tags, "type") == "regulatory_element") buildRegulatoryElement(r);
    }
    for (Id id : file_.relationOrder) {
      const osm::Relation& r = file_.relations.at(id);
      const std::string type = tag(r.tags, "type");
      if (type == "lanelet") buildLanelet(r);
      else if (type == "multipolygon") buildArea(r);
    }
    return builder_.build(/*inferRelations=*/true);
  }

 private:
  std::set<Id> crossingChecked_;  ///< bound ways already checked for crossing themselves

  void error(const char* element, Id id, std::string message) {
    ++errors_;
    issues_.push_back({LoadIssue::Severity::Error, file_.path, element, id, std::move(message), {}});
  }
  void warning(const char* element, Id id, std::string message) {
    issues_.push_back(
        {LoadIssue::Severity::Warning, file_.path, element, id, std::move(message), {}});
  }

  void buildPoints() {
    for (const auto& [id, node] : file_.nodes) {
      Point2 p;
      try {
        p = projector_.forward({node.lat, node.lon});
      } catch (const std::exception& e) {
        // e.g. UTM is undefined near the poles; the node is then missing for everything using it.
        error("node", id, "cannot be projected (lat " + std::to_string(node.lat) + ", lon " +
                              std::to_string(node.lon) + "): " + e.what());
        continue;
      }
      positions_.emplace(id, p);
      builder_.addPoint({id, p});
    }
  }

  void buildLineStrings() {
    for (Id id : file_.wayOrder) {
      const osm::Way& way = file_.ways.at(id);
      std::vector<Point2> points;
      points.reserve(way.nodes.size());
      bool ok = true;
      for (Id node : way.nodes) {
        const auto it = positions_.find(node);
        if (it == positions_.end()) {
          error("way", id, "refers to missing node " + std::to_string(node));
          ok = false;
          break;
        }
        points.push_back(it->second);
      }
      if (!ok) continue;
      LineString line;
      line.id = id;
      line.type = tag(way.tags, "type");
      line.subtype = tag(way.tags, "subtype");
      line.pointIds = way.nodes;
      line.polyline = Polyline(std::move(points));
      line.attributes = way.tags;
      const std::string laneChange = tag(way.tags, "lane_change");
      if (laneChange == "yes" || laneChange == "true") line.crossing = Crossing::Both;
      else if (laneChange == "no" || laneChange == "false") line.crossing = Crossing::None;
      else line.crossing = detail::lanelet2Crossing(line.type, line.subtype);
      lines_.emplace(id, line);
      builder_.addLineString(std::move(line));
    }
  }

  /// The single way member with this role, with errors for missing, repeated or unknown ones.
  const LineString* boundMember(const osm::Relation& r, const char* role) {
    const osm::Member* found = nullptr;
    for (const osm::Member& m : r.members) {
      if (m.role != role) continue;
      if (found != nullptr) {
        error("lanelet", r.id, std::string("has more than one ") + role + " bound");
        return nullptr;
      }
      found = &m;
    }
    if (found == nullptr) {
      error("lanelet", r.id, std::string("has no ") + role + " bound");
      return nullptr;
    }
    if (found->type != osm::Member::Type::Way) {
      error("lanelet", r.id, std::string(role) + " bound " + std::to_string(found->ref) +
                                 " is not a way");
      return nullptr;
    }
    const auto it = lines_.find(found->ref);
    if (it == lines_.end()) {
      error("lanelet", r.id,
            std::string(role) + " bound refers to " +
                (file_.ways.count(found->ref) ? "way " + std::to_string(found->ref) +
                                                    ", which could not be loaded"
                                              : "missing way " + std::to_string(found->ref)));
      return nullptr;
    }
    if (it->second.polyline.size() < 2) {
      error("lanelet", r.id, std::string(role) + " bound way " + std::to_string(found->ref) +
                                 " is too short: " + std::to_string(it->second.polyline.size()) +
                                 " node(s), needs at least 2");
      return nullptr;
    }
    const Polyline& line = it->second.polyline;
    if (line.length() <= 1e-6) {
      error("lanelet", r.id, std::string(role) + " bound way " + std::to_string(found->ref) +
                                 " has zero length: its " + std::to_string(line.size()) +
                                 " nodes are all at one point");
      return nullptr;
    }
    if (crossingChecked_.insert(found->ref).second) {
      if (const auto crossing = detail::firstSelfCrossing(line.points())) {
        warning("lanelet", r.id, std::string(role) + " bound way " + std::to_string(found->ref) +
                                     " crosses itself (its segments " + std::to_string(crossing->first + 1) +
                                     " and " + std::to_string(crossing->second + 1) + ")");
      }
    }
    return &it->second;
  }

  void buildLanelet(const osm::Relation& r) {
    const std::size_t errorsBefore = errors_;
    const LineString* left = boundMember(r, "left");
    const LineString* right = boundMember(r, "right");
    if (left != nullptr && right != nullptr && left->id == right->id) {
      error("lanelet", r.id, "left and right bound are the same way " + std::to_string(left->id));
    }
    Lanelet l;
    l.id = r.id;
    l.subtype = tag(r.tags, "subtype");
    l.location = tag(r.tags, "location");
    l.attributes = r.tags;
    if (l.subtype.empty()) {
      warning("lanelet", r.id, "has no subtype, assuming road");
      l.subtype = "road";
    }
    const std::string oneWay = tag(r.tags, "one_way");
    if (oneWay == "yes" || oneWay == "true") l.oneWay = true;
    else if (oneWay == "no" || oneWay == "false") l.oneWay = false;
    else {
      if (!oneWay.empty()) warning("lanelet", r.id, "one_way='" + oneWay + "' is not yes/no");
      l.oneWay = detail::lanelet2DefaultOneWay(l.subtype);
    }
    l.vehicleAccess = detail::lanelet2VehicleAccess(l.subtype);
    const std::string vehicle = tag(r.tags, "participant:vehicle");
    if (vehicle == "yes") l.vehicleAccess = true;
    if (vehicle == "no") l.vehicleAccess = false;

    std::optional<double> speed;
    if (const std::string s = tag(r.tags, "speed_limit"); !s.empty()) {
      speed = detail::parseSpeed(s);
      if (!speed) error("lanelet", r.id, "speed_limit='" + s + "' is not a speed");
    }
    for (const osm::Member& m : r.members) {
      if (m.role != "regulatory_element") continue;
      const auto it = regulatory_.find(m.ref);
      if (it == regulatory_.end()) {
        error("lanelet", r.id,
              "refers to " + std::string(file_.relations.count(m.ref)
                                             ? "regulatory element " + std::to_string(m.ref) +
                                                   ", which could not be loaded"
                                             : "missing regulatory element " +
                                                   std::to_string(m.ref)));
        continue;
      }
      l.regulatoryElements.push_back(m.ref);
      if (!speed && it->second.speedLimit) speed = it->second.speedLimit;
    }
    if (errors_ != errorsBefore) {
      return;  // never add a lanelet with a broken bound or reference
    }
    l.speedLimit = speed.value_or(
        detail::lanelet2DefaultSpeedLimit(l.subtype, l.location).value_or(options_.defaultSpeedLimit));

    l.leftBoundId = left->id;
    l.rightBoundId = right->id;
    // Re-orient as Lanelet2 does: first make both bounds run the same way (the left one is
    // reversed when its ends match the right bound's ends crosswise), then pick the direction in
    // which the left bound is on the left. Maps store either bound reversed; in the example
    // map about half the left bounds run against the right ones.
    const Polyline& lp = left->polyline;
    const Polyline& rp = right->polyline;
    const double straight = distance(lp.front(), rp.front()) + distance(lp.back(), rp.back());
    const double crossed = distance(lp.front(), rp.back()) + distance(lp.back(), rp.front());
    l.leftInverted = crossed < straight;
    l.left = l.leftInverted ? lp.reversed() : lp;
    l.right = rp;
    std::vector<Point2> ring = l.left.points();
    ring.insert(ring.end(), l.right.points().rbegin(), l.right.points().rend());
    // Left bound, then right bound backwards, is clockwise when the left bound is on the left.
    if (signedArea(ring) > 0.0) {
      l.left = l.left.reversed();
      l.right = l.right.reversed();
      l.leftInverted = !l.leftInverted;
      l.rightInverted = true;
    }
    for (std::string& w : detail::cleanLaneletBounds(l)) warning("lanelet", r.id, std::move(w));
    l.centre = centreline(l.left, l.right);
    builder_.addLanelet(std::move(l));
  }

  void buildRegulatoryElement(const osm::Relation& r) {
    RegulatoryElement e;
    e.id = r.id;
    e.subtype = tag(r.tags, "subtype");
    e.attributes = r.tags;
    if (e.subtype == "traffic_light") e.kind = RegulatoryElement::Kind::TrafficLight;
    else if (e.subtype == "right_of_way") e.kind = RegulatoryElement::Kind::RightOfWay;
    else if (e.subtype == "speed_limit") e.kind = RegulatoryElement::Kind::SpeedLimit;
    else if (e.subtype == "traffic_sign") e.kind = RegulatoryElement::Kind::TrafficSign;
    else if (e.subtype == "all_way_stop") e.kind = RegulatoryElement::Kind::AllWayStop;
    else warning("regulatory element", r.id, "unknown subtype '" + e.subtype + "'");
    bool ok = true;
    for (const osm::Member& m : r.members) {
      const bool exists = m.type == osm::Member::Type::Node ? file_.nodes.count(m.ref) > 0
                          : m.type == osm::Member::Type::Way ? file_.ways.count(m.ref) > 0
                                                             : file_.relations.count(m.ref) > 0;
      if (!exists) {
        const char* kind = m.type == osm::Member::Type::Node  ? "node"
                           : m.type == osm::Member::Type::Way ? "way"
                                                              : "relation";
        error("regulatory element", r.id,
              "member '" + m.role + "' refers to missing " + kind + " " + std::to_string(m.ref));
        ok = false;
        continue;
      }
      e.members[m.role].push_back(m.ref);
    }
    // The signs it refers to, by their subtype (de205, de301, de274-30, ...).
    for (Id way : e.members["refers"]) {
      const auto it = file_.ways.find(way);
      if (it != file_.ways.end() && tag(it->second.tags, "type") == "traffic_sign") {
        e.signs.push_back(tag(it->second.tags, "subtype"));
      }
    }
    if (e.kind == RegulatoryElement::Kind::SpeedLimit) {
      for (const char* key : {"speed_limit", "sign_type"}) {
        if (const std::string s = tag(r.tags, key); !s.empty() && !e.speedLimit) e.speedLimit = detail::parseSpeed(s);
      }
      // Otherwise the sign it refers to: a German speed sign (de274-30, de274.1 for a 30 zone,
      // ...) or a bare number with or without unit (subtype='30').
      for (Id way : e.members["refers"]) {
        if (e.speedLimit) break;
        const auto it = file_.ways.find(way);
        if (it == file_.ways.end()) continue;
        const std::string subtype = tag(it->second.tags, "subtype");
        e.speedLimit = detail::signSpeed(subtype);
        if (!e.speedLimit) e.speedLimit = detail::parseSpeed(subtype);
      }
      if (!e.speedLimit) {
        warning("regulatory element", r.id,
                "speed limit without a readable value (no speed_limit tag, no known sign); the "
                "lanelets referring to it keep the default limit");
      }
    }
    if (!ok) return;
    regulatory_.emplace(e.id, e);
    builder_.addRegulatoryElement(std::move(e));
  }

  /// Joins the ways of one role into closed rings; errors name the relation and the gap.
  std::optional<std::vector<Polyline>> rings(const osm::Relation& r, const char* role) {
    std::vector<const osm::Way*> ways;
    for (const osm::Member& m : r.members) {
      if (m.role != role) continue;
      const auto it = file_.ways.find(m.ref);
      if (m.type != osm::Member::Type::Way || it == file_.ways.end()) {
        error("area", r.id, std::string(role) + " member refers to missing way " + std::to_string(m.ref));
        return std::nullopt;
      }
      if (!lines_.count(m.ref)) {
        error("area", r.id, std::string(role) + " way " + std::to_string(m.ref) + " could not be loaded");
        return std::nullopt;
      }
      if (it->second.nodes.size() < 2) {
        error("area", r.id, std::string(role) + " way " + std::to_string(m.ref) + " has fewer than 2 nodes");
        return std::nullopt;
      }
      ways.push_back(&it->second);
    }
    std::vector<Polyline> out;
    std::vector<bool> used(ways.size(), false);
    for (std::size_t start = 0; start < ways.size(); ++start) {
      if (used[start]) continue;
      used[start] = true;
      std::vector<Id> ring = ways[start]->nodes;
      while (ring.front() != ring.back()) {
        bool extended = false;
        for (std::size_t j = 0; j < ways.size() && !extended; ++j) {
          if (used[j]) continue;
          const auto& nodes = ways[j]->nodes;
          if (nodes.front() == ring.back()) {
            ring.insert(ring.end(), nodes.begin() + 1, nodes.end());
          } else if (nodes.back() == ring.back()) {
            ring.insert(ring.end(), nodes.rbegin() + 1, nodes.rend());
          } else {
            continue;
          }
          used[j] = true;
          extended = true;
        }
        if (!extended) {
          error("area", r.id, std::string(role) + " ring is not closed: no way continues at node " +
                                  std::to_string(ring.back()));
          return std::nullopt;
        }
      }
      if (ring.size() < 4) {
        error("area", r.id, std::string(role) + " ring has fewer than 3 distinct nodes");
        return std::nullopt;
      }
      std::vector<Point2> points;
      for (Id node : ring) points.push_back(positions_.at(node));
      out.emplace_back(std::move(points));
    }
    return out;
  }

  void buildArea(const osm::Relation& r) {
    Area a;
    a.id = r.id;
    a.subtype = tag(r.tags, "subtype");
    a.attributes = r.tags;
    auto outer = rings(r, "outer");
    if (!outer) return;
    if (outer->empty()) {
      error("area", r.id, "multipolygon has no outer way");
      return;
    }
    auto inner = rings(r, "inner");
    if (!inner) return;
    a.outer = std::move(*outer);
    a.inner = std::move(*inner);
    builder_.addArea(std::move(a));
  }

  const osm::File& file_;
  const Projector& projector_;
  const LoadOptions& options_;
  std::vector<LoadIssue>& issues_;
  MapBuilder builder_;
  std::unordered_map<Id, Point2> positions_;
  std::unordered_map<Id, LineString> lines_;
  std::unordered_map<Id, RegulatoryElement> regulatory_;
  std::size_t errors_ = 0;
};

}  // namespace

MapLoadResult buildLanelet2Map(const osm::File& file, const Projector& projector,
                               const LoadOptions& options, std::vector<LoadIssue> issues) {
  LaneletMap map = Lanelet2Builder(file, projector, options, issues).build();
  if (options.strict && hasErrors(issues)) throw MapLoadError(std::move(issues));
  return {std::move(map), std::move(issues), projector.info()};
}

std::optional<GeoPoint> suggestedOrigin(const osm::File& file) {
  if (file.nodes.empty()) return std::nullopt;
  GeoPoint corner{90.0, 180.0};
  for (const auto& [id, node] : file.nodes) {
    corner.lat = std::min(corner.lat, node.lat);
    corner.lon = std::min(corner.lon, node.lon);
  }
  return GeoPoint{std::floor(corner.lat * 10.0) / 10.0, std::floor(corner.lon * 10.0) / 10.0};
}

namespace {
/// UTM in the origin's zone fits a map if every node projects and none lies more than 4 degrees
/// from the zone's central meridian (UTM's scale error stays below 0.25 % there).
bool utmFits(const osm::File& file, const UtmProjector& utm) {
  for (const auto& [id, node] : file.nodes) {
    if (std::abs(node.lat) > 84.0) return false;
    const double offset = std::remainder(node.lon - utm.centralMeridian(), 360.0);
    if (std::abs(offset) > 4.0) return false;
    try {
      (void)utm.forward({node.lat, node.lon});
    } catch (const std::exception&) {
      return false;
    }
  }
  return true;
}
}  // namespace

MapLoadResult buildLanelet2Map(const osm::File& file, const LoadOptions& options,
                               std::vector<LoadIssue> issues) {
  const GeoPoint origin = options.origin.value_or(suggestedOrigin(file).value_or(GeoPoint{}));
  ProjectionKind kind = options.projection;
  std::optional<UtmProjector> utm;
  if (kind != ProjectionKind::TransverseMercator && std::abs(origin.lat) <= 84.0) utm.emplace(origin);
  if (kind == ProjectionKind::Auto) {
    kind = utm && utmFits(file, *utm) ? ProjectionKind::Utm : ProjectionKind::TransverseMercator;
  }
  if (kind == ProjectionKind::Utm) {
    if (!utm) {
      issues.push_back({LoadIssue::Severity::Error, file.path, "", std::nullopt,
                        "UTM cannot project around lat " + std::to_string(origin.lat) +
                            " (outside the UTM band, |lat| <= 84)",
                        std::nullopt});
      throw MapLoadError(std::move(issues));
    }
    return buildLanelet2Map(file, *utm, options, std::move(issues));
  }
  return buildLanelet2Map(file, LocalProjector(origin), options, std::move(issues));
}

MapLoadResult loadLanelet2(const std::filesystem::path& path, const LoadOptions& options) {
  std::vector<LoadIssue> issues;
  const osm::File file = osm::parse(path, issues);
  if (hasErrors(issues) && file.nodes.empty() && file.ways.empty() && file.relations.empty()) {
    throw MapLoadError(std::move(issues));
  }
  return buildLanelet2Map(file, options, std::move(issues));
}

MapLoadResult loadLanelet2(const std::filesystem::path& path, const Projector& projector,
                           const LoadOptions& options) {
  std::vector<LoadIssue> issues;
  const osm::File file = osm::parse(path, issues);
  // A file that is not even OSM has nothing to build a map from.
  if (hasErrors(issues) && file.nodes.empty() && file.ways.empty() && file.relations.empty()) {
    throw MapLoadError(std::move(issues));
  }
  return buildLanelet2Map(file, projector, options, std::move(issues));
}

}  // namespace arbiter::geometry
