#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "arbiter/geometry/commonroad.hpp"
#include "lanelet_cleaning.hpp"
#include "xml_util.hpp"

namespace arbiter::geometry {

namespace {

using detail::parseNumber;

/// CommonRoad lanelet types that cars may not use.
bool commonRoadVehicleAccess(const std::string& type) {
  return type != "sidewalk" && type != "crosswalk" && type != "bicycleLane" &&
         type != "busLane" && type != "busStop";
}

/// Speed-limit signs of the countries in CommonRoad's sign catalogue; value in m/s.
bool isSpeedLimitSign(std::string_view id) {
  return id == "274" || id == "R2-1" || id == "ZAM274" || id == "DEU274";
}

class CommonRoadReader {
 public:
  CommonRoadReader(std::string file, const std::string& text, const LoadOptions& options,
                   std::vector<LoadIssue>& issues)
      : file_(std::move(file)), text_(text), options_(options), issues_(issues) {}

  Scenario read() {
    Scenario scenario;
    scenario.file = file_;
    pugi::xml_document doc;
    const pugi::xml_parse_result parsed = doc.load_buffer(text_.data(), text_.size());
    if (!parsed) {
      issues_.push_back({LoadIssue::Severity::Error, file_, "", std::nullopt,
                         std::string("not well-formed XML: ") + parsed.description(),
                         detail::lineOfOffset(text_.data(), text_.size(), parsed.offset)});
      return scenario;
    }
    const pugi::xml_node root = doc.child("commonRoad");
    if (!root) {
      fail(doc.first_child(), "", std::nullopt,
           std::string("root element is <") + doc.first_child().name() + ">, expected <commonRoad>");
      return scenario;
    }
    scenario.version = root.attribute("commonRoadVersion").value();
    if (scenario.version != "2018b" && scenario.version != "2020a") {
      fail(root, "commonRoad", std::nullopt,
           "commonRoadVersion '" + scenario.version + "' is not supported (2018b or 2020a)");
      return scenario;
    }
    scenario.benchmarkId = root.attribute("benchmarkID").value();
    const auto dt = parseNumber<double>(root.attribute("timeStepSize").value());
    if (!dt || *dt <= 0.0) {
      fail(root, "commonRoad", std::nullopt,
           std::string("timeStepSize '") + root.attribute("timeStepSize").value() +
               "' is not a positive number");
    } else {
      scenario.timeStep = *dt;
    }

    // Ids first: every reference is checked against them, in any order of the file.
    for (const pugi::xml_node n : root.children("lanelet")) {
      if (auto id = idOf(n, "lanelet")) {
        if (!laneletIds_.insert(*id).second) fail(n, "lanelet", *id, "duplicate id");
      }
    }
    for (const pugi::xml_node n : root.children()) maxId_ = std::max(maxId_, idValue(n));

    MapBuilder builder(file_, "commonroad " + scenario.version);
    readSigns(root, builder, scenario.timeStep);
    for (const pugi::xml_node n : root.children("lanelet")) readLanelet(n, builder);
    readIntersections(root, builder);
    scenario.map = builder.build(/*inferRelations=*/false);

    for (const pugi::xml_node n : root.children()) {
      const std::string_view name = n.name();
      if (name == "obstacle") {
        // 2018b: one element for both kinds, told apart by <role>.
        const std::string role = childText(n, "role");
        if (role != "static" && role != "dynamic") {
          fail(n, "obstacle", idOf(n, "obstacle"), "role '" + role + "' is not static or dynamic");
          continue;
        }
        readObstacle(n, "obstacle", role == "dynamic", scenario);
      } else if (name == "dynamicObstacle") {
        readObstacle(n, "dynamicObstacle", true, scenario);
      } else if (name == "staticObstacle") {
        readObstacle(n, "staticObstacle", false, scenario);
      } else if (name == "planningProblem") {
        readPlanningProblem(n, scenario);
      }
    }
    return scenario;
  }

 private:
  std::optional<long> lineOf(const pugi::xml_node& node) const {
    if (!node || node.offset_debug() < 0) return std::nullopt;
    return detail::lineOfOffset(text_.data(), text_.size(), node.offset_debug());
  }
  void fail(const pugi::xml_node& node, std::string element, std::optional<Id> id,
            std::string message) {
    issues_.push_back({LoadIssue::Severity::Error, file_, std::move(element), id, std::move(message),
                       lineOf(node)});
  }
  void warn(const pugi::xml_node& node, std::string element, std::optional<Id> id,
            std::string message) {
    issues_.push_back({LoadIssue::Severity::Warning, file_, std::move(element), id,
                       std::move(message), lineOf(node)});
  }

  static Id idValue(const pugi::xml_node& n) {
    return parseNumber<Id>(n.attribute("id").value()).value_or(0);
  }
  std::optional<Id> idOf(const pugi::xml_node& n, const char* element) {
    const auto id = parseNumber<Id>(n.attribute("id").value());
    if (!id) fail(n, element, std::nullopt, std::string("id '") + n.attribute("id").value() + "' is not an integer");
    return id;
  }
  static std::string childText(const pugi::xml_node& n, const char* child) {
    std::string text = n.child(child).text().get();
    text.erase(0, text.find_first_not_of(" \t\r\n"));
    text.erase(text.find_last_not_of(" \t\r\n") + 1);
    return text;
  }

  /// <x>..</x><y>..</y> of a <point>.
  std::optional<Point2> point(const pugi::xml_node& p, const char* element, Id id) {
    const auto x = parseNumber<double>(p.child("x").text().get());
    const auto y = parseNumber<double>(p.child("y").text().get());
    if (!x || !y) {
      fail(p, element, id, std::string("point has invalid coordinates x='") + p.child("x").text().get() +
                               "' y='" + p.child("y").text().get() + "'");
      return std::nullopt;
    }
    return Point2{*x, *y};
  }

  /// A value given as <exact> or as an interval; exact values give a zero-width interval.
  std::optional<Interval> interval(const pugi::xml_node& n, const char* element, Id id,
                                   const char* what) {
    if (const pugi::xml_node exact = n.child("exact")) {
      const auto v = parseNumber<double>(exact.text().get());
      if (!v) {
        fail(exact, element, id, std::string(what) + " '" + exact.text().get() + "' is not a number");
        return std::nullopt;
      }
      return Interval{*v, *v};
    }
    const auto lo = parseNumber<double>(n.child("intervalStart").text().get());
    const auto hi = parseNumber<double>(n.child("intervalEnd").text().get());
    if (!lo || !hi || *lo > *hi) {
      fail(n, element, id, std::string(what) + " has neither a number nor a valid interval");
      return std::nullopt;
    }
    return Interval{*lo, *hi};
  }

  /// A <cycle> of a traffic light; durations and offset are in time steps in the file.
  std::optional<SignalProgram> program(const pugi::xml_node& cycle, Id id, double timeStep) {
    SignalProgram p;
    for (const pugi::xml_node element : cycle.children("cycleElement")) {
      const auto duration = parseNumber<double>(childText(element, "duration"));
      const std::string color = childText(element, "color");
      if (!duration || *duration <= 0.0) {
        fail(element, "trafficLight", id,
             "cycle element duration '" + childText(element, "duration") + "' is not a positive number");
        return std::nullopt;
      }
      SignalColor c = SignalColor::Inactive;
      if (color == "red") c = SignalColor::Red;
      else if (color == "redYellow") c = SignalColor::RedYellow;
      else if (color == "yellow") c = SignalColor::Yellow;
      else if (color == "green") c = SignalColor::Green;
      else if (color != "inactive") {
        fail(element, "trafficLight", id, "cycle element color '" + color +
                                              "' is not red, redYellow, yellow, green or inactive");
        return std::nullopt;
      }
      p.phases.push_back({c, *duration * timeStep});
    }
    if (const std::string offset = childText(cycle, "timeOffset"); !offset.empty()) {
      const auto v = parseNumber<double>(offset);
      if (!v) {
        fail(cycle, "trafficLight", id, "timeOffset '" + offset + "' is not a number");
        return std::nullopt;
      }
      p.timeOffset = *v * timeStep;
    }
    return p;
  }

  /// <intersection>: incomings with their lanelets, turn successors and isLeftOf, crossings.
  void readIntersections(const pugi::xml_node& root, MapBuilder& builder) {
    for (const pugi::xml_node n : root.children("intersection")) {
      const auto id = idOf(n, "intersection");
      if (!id) continue;
      Intersection x;
      x.id = *id;
      bool ok = true;
      auto lanelets = [&](const pugi::xml_node& parent, const char* tag, std::vector<Id>& out) {
        for (const pugi::xml_node r : parent.children(tag)) {
          const auto ref = parseNumber<Id>(r.attribute("ref").value());
          if (!ref || !laneletIds_.count(*ref)) {
            fail(r, "intersection", *id, std::string(tag) + " refers to unknown lanelet " +
                                             r.attribute("ref").value());
            ok = false;
            continue;
          }
          out.push_back(*ref);
        }
      };
      std::vector<std::pair<pugi::xml_node, Id>> leftOf;
      for (const pugi::xml_node inc : n.children("incoming")) {
        const auto incomingId = idOf(inc, "intersection");
        if (!incomingId) {
          ok = false;
          continue;
        }
        IntersectionIncoming in;
        in.id = *incomingId;
        lanelets(inc, "incomingLanelet", in.lanelets);
        lanelets(inc, "successorsRight", in.successorsRight);
        lanelets(inc, "successorsStraight", in.successorsStraight);
        lanelets(inc, "successorsLeft", in.successorsLeft);
        if (const pugi::xml_node l = inc.child("isLeftOf")) {
          const auto ref = parseNumber<Id>(l.attribute("ref").value());
          if (!ref) {
            fail(l, "intersection", *id, "isLeftOf reference '" + std::string(l.attribute("ref").value()) +
                                             "' is not an id");
            ok = false;
          } else {
            leftOf.emplace_back(l, *ref);
            in.leftOf = *ref;
          }
        }
        if (in.lanelets.empty()) {
          fail(inc, "intersection", *id, "incoming " + std::to_string(in.id) + " has no incomingLanelet");
          ok = false;
        }
        x.incomings.push_back(std::move(in));
      }
      // isLeftOf names another incoming of the same intersection. Some synthesized files name
      // a lanelet instead; that cannot be read as intended, so it is dropped with a warning.
      for (IntersectionIncoming& in : x.incomings) {
        if (!in.leftOf) continue;
        const bool known = std::any_of(x.incomings.begin(), x.incomings.end(),
                                       [&](const IntersectionIncoming& o) { return o.id == *in.leftOf; });
        if (!known) {
          const auto node = std::find_if(leftOf.begin(), leftOf.end(),
                                         [&](const auto& p) { return p.second == *in.leftOf; });
          warn(node == leftOf.end() ? n : node->first, "intersection", *id,
               "incoming " + std::to_string(in.id) + ": isLeftOf refers to " + std::to_string(*in.leftOf) +
                   (laneletIds_.count(*in.leftOf) ? ", a lanelet," : "") +
                   " which is not an incoming of this intersection; ignored (no right-before-left "
                   "priority from it)");
          in.leftOf.reset();
        }
      }
      for (const pugi::xml_node c : n.children("crossing")) {
        if (c.attribute("ref")) {
          const auto ref = parseNumber<Id>(c.attribute("ref").value());
          if (ref && laneletIds_.count(*ref)) x.crossings.push_back(*ref);
          else {
            fail(c, "intersection", *id, std::string("crossing refers to unknown lanelet ") + c.attribute("ref").value());
            ok = false;
          }
        }
        lanelets(c, "crossingLanelet", x.crossings);
      }
      if (x.incomings.empty()) {
        fail(n, "intersection", *id, "has no <incoming>");
        ok = false;
      }
      if (ok) builder.addIntersection(std::move(x));
    }
  }

  void readSigns(const pugi::xml_node& root, MapBuilder& builder, double timeStep) {
    for (const pugi::xml_node n : root.children("trafficSign")) {
      const auto id = idOf(n, "trafficSign");
      if (!id) continue;
      RegulatoryElement e;
      e.id = *id;
      e.kind = RegulatoryElement::Kind::TrafficSign;
      for (const pugi::xml_node element : n.children("trafficSignElement")) {
        const std::string signId = childText(element, "trafficSignID");
        if (e.subtype.empty()) e.subtype = signId;
        e.signs.push_back(signId);
        if (isSpeedLimitSign(signId)) {
          const auto v = parseNumber<double>(childText(element, "additionalValue"));
          if (!v || *v <= 0.0) {
            fail(element, "trafficSign", *id, "speed limit sign " + signId + " has no valid value");
          } else {
            e.speedLimit = *v;
          }
        }
      }
      if (const pugi::xml_node p = n.child("position").child("point")) e.position = point(p, "trafficSign", *id);
      signs_.emplace(*id, e.speedLimit);
      builder.addRegulatoryElement(std::move(e));
    }
    for (const pugi::xml_node n : root.children("trafficLight")) {
      const auto id = idOf(n, "trafficLight");
      if (!id) continue;
      RegulatoryElement e;
      e.id = *id;
      e.kind = RegulatoryElement::Kind::TrafficLight;
      e.subtype = "traffic_light";
      if (const pugi::xml_node p = n.child("position").child("point")) e.position = point(p, "trafficLight", *id);
      if (const pugi::xml_node cycle = n.child("cycle")) e.program = program(cycle, *id, timeStep);
      e.direction = childText(n, "direction");
      if (const std::string active = childText(n, "active"); !active.empty()) {
        if (active != "true" && active != "false") {
          fail(n.child("active"), "trafficLight", *id, "active '" + active + "' is not true/false");
        }
        e.active = active != "false";
      }
      // As commonroad-io: a light without a cycle shows nothing.
      if (!e.program || e.program->phases.empty()) e.active = false;
      lights_.insert(*id);
      builder.addRegulatoryElement(std::move(e));
    }
  }

  struct Bound {
    Polyline polyline;
    std::string marking;
  };
  std::optional<Bound> bound(const pugi::xml_node& lanelet, const char* which, Id id) {
    const pugi::xml_node b = lanelet.child(which);
    if (!b) {
      fail(lanelet, "lanelet", id, std::string("has no <") + which + ">");
      return std::nullopt;
    }
    std::vector<Point2> points;
    for (const pugi::xml_node p : b.children("point")) {
      const auto pt = point(p, "lanelet", id);
      if (!pt) return std::nullopt;
      points.push_back(*pt);
    }
    const std::size_t raw = points.size();
    points = removeConsecutiveDuplicates(points);
    if (points.size() < 2) {
      fail(b, "lanelet", id, std::string(which) + " is too short: " + std::to_string(points.size()) +
                                 " distinct point(s) of " + std::to_string(raw) + ", needs at least 2");
      return std::nullopt;
    }
    return Bound{Polyline(std::move(points)), childText(b, "lineMarking")};
  }

  /// <stopLine>: two points or none (then it is the lanelet's end), marking, sign and light refs.
  std::optional<LaneletStopLine> stopLine(const pugi::xml_node& n, Id lanelet) {
    LaneletStopLine stop;
    std::vector<Point2> points;
    for (const pugi::xml_node p : n.children("point")) {
      const auto pt = point(p, "lanelet", lanelet);
      if (!pt) return std::nullopt;
      points.push_back(*pt);
    }
    if (points.size() == 1 || (points.size() >= 2 && removeConsecutiveDuplicates(points).size() < 2)) {
      fail(n, "lanelet", lanelet, "stopLine needs two distinct points or none");
      return std::nullopt;
    }
    stop.line = Polyline(std::move(points));
    stop.marking = childText(n, "lineMarking");
    for (const pugi::xml_node s : n.children("trafficSignRef")) {
      const auto ref = parseNumber<Id>(s.attribute("ref").value());
      if (!ref || !signs_.count(*ref)) {
        fail(s, "lanelet", lanelet, std::string("stopLine refers to unknown traffic sign ") + s.attribute("ref").value());
        return std::nullopt;
      }
      stop.signs.push_back(*ref);
    }
    for (const pugi::xml_node s : n.children("trafficLightRef")) {
      const auto ref = parseNumber<Id>(s.attribute("ref").value());
      if (!ref || !lights_.count(*ref)) {
        fail(s, "lanelet", lanelet, std::string("stopLine refers to unknown traffic light ") + s.attribute("ref").value());
        return std::nullopt;
      }
      stop.lights.push_back(*ref);
    }
    return stop;
  }

  std::optional<Id> reference(const pugi::xml_node& n, Id lanelet, const char* what) {
    const auto ref = parseNumber<Id>(n.attribute("ref").value());
    if (!ref) {
      fail(n, "lanelet", lanelet, std::string(what) + " reference '" + n.attribute("ref").value() + "' is not an id");
      return std::nullopt;
    }
    if (!laneletIds_.count(*ref)) {
      fail(n, "lanelet", lanelet, std::string(what) + " refers to unknown lanelet " + std::to_string(*ref));
      return std::nullopt;
    }
    return ref;
  }

  void readLanelet(const pugi::xml_node& n, MapBuilder& builder) {
    const auto id = parseNumber<Id>(n.attribute("id").value());
    if (!id) return;  // reported with the ids
    const std::size_t before = issues_.size();
    auto left = bound(n, "leftBound", *id);
    auto right = bound(n, "rightBound", *id);
    std::vector<std::pair<Id, Id>> successors;
    for (const pugi::xml_node s : n.children("successor")) {
      if (auto ref = reference(s, *id, "successor")) successors.emplace_back(*id, *ref);
    }
    for (const pugi::xml_node p : n.children("predecessor")) {
      if (auto ref = reference(p, *id, "predecessor")) successors.emplace_back(*ref, *id);
    }
    struct Adjacent {
      MapBuilder::Side side;
      Id to;
      bool same;
    };
    std::vector<Adjacent> adjacent;
    for (const auto& [tagName, side] : {std::pair{"adjacentLeft", MapBuilder::Side::Left},
                                        std::pair{"adjacentRight", MapBuilder::Side::Right}}) {
      const pugi::xml_node a = n.child(tagName);
      if (!a) continue;
      const auto ref = reference(a, *id, tagName);
      const std::string dir = a.attribute("drivingDir").value();
      if (dir != "same" && dir != "opposite") {
        fail(a, "lanelet", *id, std::string(tagName) + " drivingDir '" + dir + "' is not same/opposite");
        continue;
      }
      if (ref) adjacent.push_back({side, *ref, dir == "same"});
    }
    Lanelet l;
    l.id = *id;
    for (const pugi::xml_node t : n.children("laneletType")) {
      const std::string type = t.text().get();
      if (l.subtype.empty()) l.subtype = type;
      // Every type, comma-separated (a lanelet may be urban and a crosswalk).
      std::string& types = l.attributes["laneletType"];
      types += (types.empty() ? "" : ",") + type;
      if (!commonRoadVehicleAccess(type)) l.vehicleAccess = false;
      if (type == "urban") l.location = "urban";
    }
    if (l.subtype.empty()) l.subtype = "unknown";  // 2018b has no lanelet types
    std::optional<double> speed;
    if (const pugi::xml_node s = n.child("speedLimit")) {  // 2018b
      speed = parseNumber<double>(s.text().get());
      if (!speed || *speed <= 0.0) fail(s, "lanelet", *id, std::string("speedLimit '") + s.text().get() + "' is not a positive number");
    }
    for (const pugi::xml_node s : n.children("trafficSignRef")) {
      const auto ref = parseNumber<Id>(s.attribute("ref").value());
      const auto it = ref ? signs_.find(*ref) : signs_.end();
      if (it == signs_.end()) {
        fail(s, "lanelet", *id, std::string("refers to unknown traffic sign ") + s.attribute("ref").value());
        continue;
      }
      l.regulatoryElements.push_back(*ref);
      if (!speed && it->second) speed = it->second;
    }
    for (const pugi::xml_node s : n.children("trafficLightRef")) {
      const auto ref = parseNumber<Id>(s.attribute("ref").value());
      if (!ref || !lights_.count(*ref)) {
        fail(s, "lanelet", *id, std::string("refers to unknown traffic light ") + s.attribute("ref").value());
        continue;
      }
      l.regulatoryElements.push_back(*ref);
    }
    if (const pugi::xml_node stop = n.child("stopLine")) l.stopLine = stopLine(stop, *id);
    if (hasErrors({issues_.begin() + static_cast<long>(before), issues_.end()})) return;

    l.speedLimit = speed.value_or(options_.defaultSpeedLimit);
    // 2020a road users: cars may drive a lanelet if its users (one-way or bidirectional)
    // include a motor vehicle, and both ways if its bidirectional users do. Without user
    // elements (2018b, most files) a lanelet is one-way for everybody.
    l.oneWay = true;
    const auto users = [&](const char* tag) {
      std::vector<std::string> out;
      for (const pugi::xml_node u : n.children(tag)) out.push_back(u.text().get());
      return out;
    };
    const std::vector<std::string> oneWayUsers = users("userOneWay");
    const std::vector<std::string> bothWayUsers = users("userBidirectional");
    auto anyCar = [](const std::vector<std::string>& list) {
      return std::any_of(list.begin(), list.end(), [](const std::string& u) {
        return u == "vehicle" || u == "car" || u == "truck" || u == "bus" || u == "motorcycle" ||
               u == "priorityVehicle" || u == "taxi";
      });
    };
    if (!oneWayUsers.empty() || !bothWayUsers.empty()) {
      l.vehicleAccess = l.vehicleAccess && (anyCar(oneWayUsers) || anyCar(bothWayUsers));
      l.oneWay = !anyCar(bothWayUsers);
    }
    l.left = left->polyline;
    l.right = right->polyline;
    for (std::string& w : detail::cleanLaneletBounds(l)) warn(n, "lanelet", *id, std::move(w));
    l.centre = centreline(l.left, l.right);
    // CommonRoad bounds belong to their lanelet; give them line string ids of their own.
    l.leftBoundId = ++maxId_;
    l.rightBoundId = ++maxId_;
    markings_[*id] = {left->marking, right->marking};
    for (const auto& [b, boundId] : {std::pair{&*left, l.leftBoundId}, std::pair{&*right, l.rightBoundId}}) {
      LineString line;
      line.id = boundId;
      line.polyline = b->polyline;
      const bool dashed = b->marking == "dashed" || b->marking == "broad_dashed";
      const bool solid = b->marking == "solid" || b->marking == "broad_solid";
      line.type = b->marking.rfind("broad", 0) == 0 ? "line_thick" : dashed || solid ? "line_thin" : "unknown";
      line.subtype = dashed ? "dashed" : solid ? "solid" : b->marking;
      line.crossing = solid ? Crossing::None : Crossing::Both;
      line.attributes["lanelet"] = std::to_string(*id);
      builder.addLineString(std::move(line));
    }
    const bool access = l.vehicleAccess;
    builder.addLanelet(std::move(l));
    for (const auto& [from, to] : successors) builder.addSuccessor(from, to);
    for (const Adjacent& a : adjacent) {
      // CommonRoad has no lane-change rule of its own: a solid marking on our side forbids it.
      const std::string& marking = a.side == MapBuilder::Side::Left ? markings_[*id].first : markings_[*id].second;
      const bool solid = marking == "solid" || marking == "broad_solid";
      builder.addNeighbour(*id, a.side, a.to, a.same, a.same && access && !solid);
    }
  }

  std::optional<Shape> shape(const pugi::xml_node& n, const char* element, Id id) {
    Shape s;
    if (const pugi::xml_node r = n.child("rectangle")) {
      s.kind = Shape::Kind::Rectangle;
      const auto len = parseNumber<double>(r.child("length").text().get());
      const auto wid = parseNumber<double>(r.child("width").text().get());
      if (!len || !wid || *len <= 0.0 || *wid <= 0.0) {
        fail(r, element, id, "rectangle needs a positive length and width");
        return std::nullopt;
      }
      s.length = *len;
      s.width = *wid;
      if (const pugi::xml_node c = r.child("center")) {
        auto p = point(c, element, id);
        if (!p) return std::nullopt;
        s.centre = *p;
      }
      s.orientation = parseNumber<double>(r.child("orientation").text().get()).value_or(0.0);
      return s;
    }
    if (const pugi::xml_node c = n.child("circle")) {
      s.kind = Shape::Kind::Circle;
      const auto radius = parseNumber<double>(c.child("radius").text().get());
      if (!radius || *radius <= 0.0) {
        fail(c, element, id, "circle needs a positive radius");
        return std::nullopt;
      }
      s.radius = *radius;
      if (const pugi::xml_node centre = c.child("center")) {
        auto p = point(centre, element, id);
        if (!p) return std::nullopt;
        s.centre = *p;
      }
      return s;
    }
    if (const pugi::xml_node poly = n.child("polygon")) {
      s.kind = Shape::Kind::Polygon;
      for (const pugi::xml_node p : poly.children("point")) {
        auto pt = point(p, element, id);
        if (!pt) return std::nullopt;
        s.vertices.push_back(*pt);
      }
      if (s.vertices.size() < 3) {
        fail(poly, element, id, "polygon needs at least 3 points");
        return std::nullopt;
      }
      return s;
    }
    fail(n, element, id, "shape is not a rectangle, circle or polygon");
    return std::nullopt;
  }

  /// A state: position (a point, or a set of shapes), orientation, time step (exact integer);
  /// velocity and acceleration optional. Sets and intervals give their centre as the value and
  /// are kept as the state's uncertainty.
  std::optional<ObstacleState> state(const pugi::xml_node& n, const char* element, Id id) {
    ObstacleState s;
    const pugi::xml_node position = n.child("position");
    if (!position) {
      fail(n, element, id, "state has no position");
      return std::nullopt;
    }
    bool ok = true;
    if (const pugi::xml_node p = position.child("point")) {
      const auto pos = point(p, element, id);
      ok = pos.has_value();
      if (pos) s.position = *pos;
    } else {
      for (const pugi::xml_node c : position.children()) {
        const std::string_view name = c.name();
        if (name != "rectangle" && name != "circle" && name != "polygon") continue;
        pugi::xml_document one;  // shape() looks for its child by name
        one.append_copy(c);
        auto shapeSet = shape(one, element, id);
        if (!shapeSet) {
          ok = false;
          continue;
        }
        s.positionSet.push_back(*shapeSet);
      }
      if (ok && s.positionSet.empty()) {
        fail(position, element, id, "state position is neither a point nor rectangles, circles or polygons");
        return std::nullopt;
      }
      // The set's centre: the area-weighted centroid of its shapes.
      double total = 0.0;
      Point2 sum;
      for (const Shape& part : s.positionSet) {
        const double w = std::max(area(part), 1e-12);
        sum = sum + centroid(part) * w;
        total += w;
      }
      if (total > 0.0) s.position = sum * (1.0 / total);
    }
    // Plain values instead of optionals: GCC 12 warns falsely about optional<Interval> here.
    Interval time{-1.0, -2.0};
    if (n.child("time")) time = interval(n.child("time"), element, id, "time").value_or(time);
    if (!ok) return std::nullopt;
    if (time.min != time.max || time.min < 0.0 || time.min != std::floor(time.min)) {
      fail(n, element, id, "state has no exact integer time step");
      return std::nullopt;
    }
    s.timeStep = static_cast<int>(time.min);
    struct Value {
      const char* tag;
      double* value;
      std::optional<Interval>* set;
      bool required;
    };
    for (const Value& v : {Value{"orientation", &s.orientation, &s.orientationSet, true},
                           Value{"velocity", &s.velocity, &s.velocitySet, false},
                           Value{"acceleration", &s.acceleration, &s.accelerationSet, false}}) {
      const pugi::xml_node node = n.child(v.tag);
      if (!node) {
        if (v.required) {
          fail(n, element, id, std::string("state has no ") + v.tag);
          return std::nullopt;
        }
        continue;
      }
      const auto i = interval(node, element, id, v.tag);
      if (!i) return std::nullopt;
      *v.value = i->centre();
      if (i->min != i->max) *v.set = *i;
    }
    return s;
  }

  void readObstacle(const pugi::xml_node& n, const char* element, bool dynamic, Scenario& scenario) {
    const auto id = idOf(n, element);
    if (!id) return;
    Obstacle o;
    o.id = *id;
    o.dynamic = dynamic;
    o.type = childText(n, "type");
    const pugi::xml_node shapeNode = n.child("shape");
    if (!shapeNode) {
      fail(n, element, *id, "has no <shape>");
      return;
    }
    auto s = shape(shapeNode, element, *id);
    if (!n.child("initialState")) {
      fail(n, element, *id, "has no <initialState>");
      return;
    }
    auto initial = state(n.child("initialState"), element, *id);
    if (!s || !initial) return;
    o.shape = *s;
    o.initial = *initial;
    int last = o.initial.timeStep;
    for (const pugi::xml_node st : n.child("trajectory").children("state")) {
      auto recorded = state(st, element, *id);
      if (!recorded) return;
      if (recorded->timeStep <= last) {
        fail(st, element, *id, "trajectory time step " + std::to_string(recorded->timeStep) +
                                   " does not increase (previous " + std::to_string(last) + ")");
        return;
      }
      last = recorded->timeStep;
      o.trajectory.push_back(*recorded);
    }
    if (dynamic && o.trajectory.empty() && !n.child("occupancySet")) {
      warn(n, element, *id, "dynamic obstacle has no trajectory; it is predicted to stand still");
    }
    scenario.obstacles.push_back(std::move(o));
  }

  void readPlanningProblem(const pugi::xml_node& n, Scenario& scenario) {
    const auto id = idOf(n, "planningProblem");
    if (!id) return;
    PlanningProblem problem;
    problem.id = *id;
    const pugi::xml_node init = n.child("initialState");
    if (!init) {
      fail(n, "planningProblem", *id, "has no <initialState>");
      return;
    }
    auto initial = state(init, "planningProblem", *id);
    if (!initial) return;
    problem.initial = *initial;
    bool ok = true;
    for (const pugi::xml_node g : n.children("goalState")) {
      GoalState goal;
      if (const pugi::xml_node t = g.child("time")) {
        goal.timeStep = interval(t, "planningProblem", *id, "goal time");
        ok = ok && goal.timeStep.has_value();
      }
      if (const pugi::xml_node v = g.child("velocity")) {
        goal.velocity = interval(v, "planningProblem", *id, "goal velocity");
        ok = ok && goal.velocity.has_value();
      }
      if (const pugi::xml_node o = g.child("orientation")) {
        goal.orientation = interval(o, "planningProblem", *id, "goal orientation");
        ok = ok && goal.orientation.has_value();
      }
      if (const pugi::xml_node pos = g.child("position")) {
        for (const pugi::xml_node l : pos.children("lanelet")) {
          const auto ref = parseNumber<Id>(l.attribute("ref").value());
          if (!ref || !laneletIds_.count(*ref)) {
            fail(l, "planningProblem", *id, std::string("goal refers to unknown lanelet ") + l.attribute("ref").value());
            ok = false;
            continue;
          }
          goal.lanelets.push_back(*ref);
        }
        for (const pugi::xml_node c : pos.children()) {
          const std::string_view name = c.name();
          if (name != "rectangle" && name != "circle" && name != "polygon") continue;
          // shape() looks for its child by name, so give it this one shape alone.
          pugi::xml_document one;
          one.append_copy(c);
          auto s = shape(one, "planningProblem", *id);
          if (!s) {
            ok = false;
            continue;
          }
          goal.areas.push_back(*s);
        }
      }
      problem.goals.push_back(std::move(goal));
    }
    if (problem.goals.empty()) {
      fail(n, "planningProblem", *id, "has no <goalState>");
      return;
    }
    if (ok) scenario.planningProblems.push_back(std::move(problem));
  }

  std::string file_;
  const std::string& text_;
  const LoadOptions& options_;
  std::vector<LoadIssue>& issues_;
  std::unordered_set<Id> laneletIds_;
  std::unordered_map<Id, std::optional<double>> signs_;
  std::unordered_set<Id> lights_;
  std::unordered_map<Id, std::pair<std::string, std::string>> markings_;
  Id maxId_ = 0;
};

}  // namespace

double area(const Shape& shape) {
  switch (shape.kind) {
    case Shape::Kind::Rectangle: return shape.length * shape.width;
    case Shape::Kind::Circle: return std::numbers::pi * shape.radius * shape.radius;
    case Shape::Kind::Polygon: {
      double twice = 0.0;
      const auto& v = shape.vertices;
      for (std::size_t i = 0; i < v.size(); ++i) twice += cross(v[i], v[(i + 1) % v.size()]);
      return 0.5 * std::abs(twice);
    }
  }
  return 0.0;
}

Point2 centroid(const Shape& shape) {
  if (shape.kind != Shape::Kind::Polygon) return shape.centre;
  const auto& v = shape.vertices;
  double twice = 0.0;
  Point2 sum;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Point2 a = v[i];
    const Point2 b = v[(i + 1) % v.size()];
    const double c = cross(a, b);
    twice += c;
    sum = sum + (a + b) * c;
  }
  if (std::abs(twice) < 1e-12) {
    Point2 mean;
    for (const Point2& p : v) mean = mean + p * (1.0 / static_cast<double>(v.size()));
    return mean;
  }
  return sum * (1.0 / (3.0 * twice));
}

Scenario loadCommonRoad(const std::filesystem::path& path, const LoadOptions& options) {
  std::vector<LoadIssue> issues;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    issues.push_back({LoadIssue::Severity::Error, path.string(), "", std::nullopt,
                      "cannot open the file", std::nullopt});
    throw MapLoadError(std::move(issues));
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  Scenario scenario = CommonRoadReader(path.string(), text, options, issues).read();
  if (hasErrors(issues) && (options.strict || scenario.version.empty())) {
    throw MapLoadError(std::move(issues));
  }
  scenario.issues = std::move(issues);
  return scenario;
}

}  // namespace arbiter::geometry
