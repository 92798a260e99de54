#include "arbiter/simulation/recording.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/simulation/prediction.hpp"
#include "arbiter/simulation/simulator.hpp"
#include "arbiter/simulation/town.hpp"
#include "arbiter/verification/format.hpp"

namespace arbiter::simulation {

namespace {

using Json = nlohmann::ordered_json;
constexpr const char* kFormat = "arbiter-drive-trace";

std::optional<behaviors::SignalColor> colorFromString(const std::string& s) {
  for (const auto c : {behaviors::SignalColor::Unknown, behaviors::SignalColor::Red, behaviors::SignalColor::RedAmber,
                       behaviors::SignalColor::Amber, behaviors::SignalColor::Green, behaviors::SignalColor::Off}) {
    if (behaviors::toString(c) == s) return c;
  }
  return std::nullopt;
}

const Json& need(const Json& j, const char* key, const std::string& where) {
  const auto it = j.find(key);
  if (it == j.end()) throw std::runtime_error(where + ": missing \"" + key + "\"");
  return *it;
}

double number(const Json& j, const char* key, const std::string& where) {
  const Json& v = need(j, key, where);
  if (!v.is_number()) throw std::runtime_error(where + ": \"" + key + "\" is not a number");
  return v.get<double>();
}

// Typed reads that name the element instead of passing nlohmann-json's own message on.
std::string text(const Json& j, const char* key, const std::string& where) {
  const Json& v = need(j, key, where);
  if (!v.is_string()) throw std::runtime_error(where + ": \"" + key + "\" is not a string");
  return v.get<std::string>();
}

const Json& array(const Json& v, const std::string& what, std::size_t size, const std::string& where) {
  if (!v.is_array() || (size > 0 && v.size() != size)) {
    throw std::runtime_error(where + ": " + what + " is not an array" + (size > 0 ? " of " + std::to_string(size) : std::string()));
  }
  return v;
}

Id identifier(const Json& v, const std::string& what, const std::string& where) {
  if (!v.is_number_integer()) throw std::runtime_error(where + ": " + what + " is not an integer id");
  return v.get<Id>();
}

double element(const Json& v, const std::string& what, const std::string& where) {
  if (!v.is_number()) throw std::runtime_error(where + ": " + what + " is not a number");
  return v.get<double>();
}

}  // namespace

std::string writeHeader(const TraceHeader& h) {
  Json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["map"] = h.map;
  j["origin"] = {h.origin.lat, h.origin.lon};
  j["lenient"] = h.lenient;
  j["graph"] = h.graph;
  Json via = Json::array();
  for (const auto& r : h.via) via.push_back({r.id, r.inverted});
  j["via"] = via;
  if (h.parkingGoal) {
    Json g{{"x", h.parkingGoal->pose.position.x}, {"y", h.parkingGoal->pose.position.y}, {"yaw", h.parkingGoal->pose.yaw}};
    if (h.parkingGoal->area) g["area"] = *h.parkingGoal->area;
    j["parkingGoal"] = g;
  }
  j["replanPeriod"] = h.replanPeriod;
  j["seed"] = h.seed;
  j["scenario"] = h.scenario;
  j["prediction"] = h.prediction;
  j["nodes"] = h.nodes;
  return j.dump();
}

TraceHeader parseHeader(std::string_view line) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number beyond a double
    throw std::runtime_error(std::string("line 1: not JSON: ") + e.what());
  }
  const std::string where = "line 1 (header)";
  if (!j.is_object() || j.value("format", "") != kFormat) {
    throw std::runtime_error(where + ": not an arbiter drive trace (\"format\" is not \"" + kFormat + "\")");
  }
  TraceHeader h;
  h.map = text(j, "map", where);
  const Json& origin = need(j, "origin", where);
  if (!origin.is_array() || origin.size() != 2 || !origin[0].is_number() || !origin[1].is_number()) {
    throw std::runtime_error(where + ": \"origin\" is not [lat, lon]");
  }
  h.origin = {origin[0].get<double>(), origin[1].get<double>()};
  if (const auto it = j.find("lenient"); it != j.end()) {
    if (!it->is_boolean()) throw std::runtime_error(where + ": \"lenient\" is not true or false");
    h.lenient = it->get<bool>();
  }
  h.graph = text(j, "graph", where);
  for (const auto& v : array(need(j, "via", where), "\"via\"", 0, where)) {
    const auto& ref = array(v, "an element of \"via\" ([lanelet, inverted])", 2, where);
    if (!ref[1].is_boolean()) throw std::runtime_error(where + ": an element of \"via\" has no true/false direction");
    h.via.push_back({identifier(ref[0], "a lanelet of \"via\"", where), ref[1].get<bool>()});
  }
  if (const auto it = j.find("parkingGoal"); it != j.end()) {
    behaviors::ParkingGoal g;
    g.pose = {{number(*it, "x", where), number(*it, "y", where)}, number(*it, "yaw", where)};
    if (it->contains("area")) g.area = identifier(it->at("area"), "\"parkingGoal\".\"area\"", where);
    h.parkingGoal = g;
  }
  h.replanPeriod = number(j, "replanPeriod", where);
  if (const auto it = j.find("seed"); it != j.end()) {
    if (!it->is_number_unsigned()) throw std::runtime_error(where + ": \"seed\" is not a whole number");
    h.seed = it->get<std::uint64_t>();
  }
  if (j.contains("scenario")) h.scenario = text(j, "scenario", where);
  if (j.contains("prediction")) h.prediction = text(j, "prediction", where);
  if (const auto it = j.find("nodes"); it != j.end()) {
    for (const auto& n : array(*it, "\"nodes\"", 0, where)) {
      if (!n.is_string()) throw std::runtime_error(where + ": a name in \"nodes\" is not a string");
      h.nodes.push_back(n.get<std::string>());
    }
  }
  return h;
}

namespace {

/// The snapshot part of a tick line (everything but the decision), exact.
Json snapshotJson(const behaviors::Environment& env, const std::vector<bool>& known, const arbitration::DecisionTrace& trace) {
  Json j;
  j["tick"] = trace.tick;
  j["time"] = env.time;
  j["ego"] = {{"x", env.ego.pose.position.x}, {"y", env.ego.pose.position.y}, {"yaw", env.ego.pose.yaw},
              {"speed", env.ego.speed}, {"acceleration", env.ego.acceleration}, {"curvature", env.ego.curvature},
              {"steering", env.ego.steeringAngle}};
  Json objects = Json::array();
  for (std::size_t i = 0; i < env.objects.size(); ++i) {
    const auto& o = env.objects[i];
    Json jo{{"id", o.id},       {"type", std::string(behaviors::toString(o.type))},
            {"length", o.length}, {"width", o.width},
            {"x", o.pose.position.x}, {"y", o.pose.position.y},
            {"yaw", o.pose.yaw},  {"speed", o.speed},
            {"acceleration", o.acceleration}};
    if (i < known.size() && known[i]) {
      Json p = Json::array();
      for (const auto& s : o.prediction) p.push_back({s.t, s.pose.position.x, s.pose.position.y, s.pose.yaw, s.speed});
      jo["prediction"] = p;
    }
    objects.push_back(std::move(jo));
  }
  j["objects"] = std::move(objects);
  Json lights = Json::array();
  for (const auto& l : env.trafficLights) lights.push_back({l.id, std::string(behaviors::toString(l.color))});
  j["lights"] = std::move(lights);
  j["parkingGoal"] = env.parkingGoal.has_value();  // handed out at the route's goal lanelet
  return j;
}

/// The line: the snapshot's JSON, then the decision trace as the kernel's writer wrote it.
std::string withDecision(const Json& j, const arbitration::DecisionTrace& trace) {
  std::string text = j.dump();
  text.pop_back();  // the closing brace: the decision trace goes in as it is written
  text += ",\"decision\":";
  text += verification::writeTraceLine(trace);
  text += '}';
  return text;
}

// ----- the viewer's fields: rounded and decimated ------------------------------------------

/// How far a decimated polyline may leave the original, m.
constexpr double kDecimationTolerance = 0.05;

/// v to `per` steps per unit, as the closest double to the decimal (so it prints short).
double rounded(double v, double per) { return std::round(v * per) / per + 0.0; }  // + 0.0: no -0
double cm(double v) { return rounded(v, 100.0); }

double distanceToSegment(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = b - a;
  const double len2 = geometry::dot(ab, ab);
  const double u = len2 > 0.0 ? std::clamp(geometry::dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return geometry::distance(p, a + ab * u);
}

/// Indices of the points to keep (Douglas-Peucker, iterative): the first, the last, and every
/// point farther than the tolerance from the segment between its kept neighbours.
std::vector<std::size_t> decimate(const std::vector<Point2>& points, double tolerance) {
  const std::size_t n = points.size();
  if (n <= 2) {
    std::vector<std::size_t> all(n);
    for (std::size_t i = 0; i < n; ++i) all[i] = i;
    return all;
  }
  std::vector<bool> keep(n, false);
  keep.front() = keep.back() = true;
  std::vector<std::pair<std::size_t, std::size_t>> stack{{0, n - 1}};
  while (!stack.empty()) {
    const auto [a, b] = stack.back();
    stack.pop_back();
    double worst = -1.0;
    std::size_t at = a;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double d = distanceToSegment(points[i], points[a], points[b]);
      if (d > worst) {
        worst = d;
        at = i;
      }
    }
    if (worst > tolerance) {
      keep[at] = true;
      stack.emplace_back(a, at);
      stack.emplace_back(at, b);
    }
  }
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (keep[i]) out.push_back(i);
  }
  return out;
}

Json polylineJson(const geometry::Polyline& line) {
  Json out = Json::array();
  const auto& pts = line.points();
  for (const std::size_t i : decimate(pts, kDecimationTolerance)) out.push_back({cm(pts[i].x), cm(pts[i].y)});
  return out;
}

Json trajectoryJson(const planners::Trajectory& trajectory) {
  std::vector<Point2> xy;
  for (const auto& p : trajectory.points) xy.push_back({p.position.x(), p.position.y()});
  Json out = Json::array();
  for (const std::size_t i : decimate(xy, kDecimationTolerance)) {
    const auto& p = trajectory.points[i];
    out.push_back({rounded(p.time, 1000.0), cm(p.position.x()), cm(p.position.y()), rounded(p.heading, 1000.0),
                   cm(p.speed), cm(p.acceleration)});
  }
  return out;
}

Json predictedJson(const behaviors::Object& o) {
  std::vector<Point2> xy;
  for (const auto& s : o.prediction) xy.push_back(s.pose.position);
  Json out = Json::array();
  for (const std::size_t i : decimate(xy, kDecimationTolerance)) {
    const auto& s = o.prediction[i];
    out.push_back({rounded(s.t, 1000.0), cm(s.pose.position.x), cm(s.pose.position.y)});
  }
  return out;
}

/// A number, or the kernel trace's strings for the values JSON has no number for.
Json finiteOrName(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

}  // namespace

std::string writeTick(const behaviors::Environment& env, const std::vector<bool>& known,
                      const arbitration::DecisionTrace& trace) {
  return withDecision(snapshotJson(env, known, trace), trace);
}

std::string TickWriter::write(const behaviors::Environment& env, const std::vector<bool>& known,
                              const arbitration::DecisionTrace& trace, const behaviors::Command* command,
                              const behaviors::SharedMemory* memory) {
  Json j = snapshotJson(env, known, trace);
  for (std::size_t i = 0; i < env.objects.size(); ++i) {
    const bool isKnown = i < known.size() && known[i];
    if (!isKnown && env.objects[i].prediction.size() >= 2) j["objects"][i]["predicted"] = predictedJson(env.objects[i]);
  }
  if (command != nullptr) {
    // Without a trajectory the simulator keeps driving the last one: it stays in force.
    if (command->hasTrajectory()) {
      Json t = trajectoryJson(command->trajectory);
      std::string text = t.dump();
      if (text != lastTrajectory_) {
        j["trajectory"] = std::move(t);
        lastTrajectory_ = std::move(text);
      }
    }
    Json c;  // null: a command without a corridor (parking, emergency maneuvers)
    if (command->corridor) {
      const auto& corridor = command->corridor->corridor;
      c = Json{{"left", polylineJson(corridor.left)}, {"right", polylineJson(corridor.right)},
               {"reference", polylineJson(corridor.reference)}};
    }
    std::string text = c.dump();
    if (text != lastCorridor_) {
      j["corridor"] = std::move(c);
      lastCorridor_ = std::move(text);
    }
  }
  if (memory != nullptr) {
    Json damage = Json::object();
    for (const auto& [name, record] : memory->damage) {
      // The records of this tick: the options whose command was asked for at this time.
      if (record.time == env.time) damage[name] = finiteOrName(record.estimate.total);
    }
    if (!damage.empty()) j["damage"] = std::move(damage);
  }
  return withDecision(j, trace);
}

RecordedTick parseTick(std::string_view line) {
  Json j;
  try {
    j = Json::parse(line);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for a number beyond a double
    throw std::runtime_error(std::string("not JSON: ") + e.what());
  }
  const std::string where = "tick line";
  if (!j.is_object()) throw std::runtime_error(where + ": not a JSON object");
  RecordedTick r;
  if (!need(j, "tick", where).is_number_unsigned()) throw std::runtime_error(where + ": \"tick\" is not a whole number");
  r.tick = j.at("tick").get<std::uint64_t>();
  r.time = number(j, "time", where);
  const Json& e = need(j, "ego", where);
  r.ego.pose = {{number(e, "x", where), number(e, "y", where)}, number(e, "yaw", where)};
  r.ego.speed = number(e, "speed", where);
  r.ego.acceleration = number(e, "acceleration", where);
  r.ego.curvature = number(e, "curvature", where);
  r.ego.steeringAngle = number(e, "steering", where);
  for (const auto& jo : array(need(j, "objects", where), "\"objects\"", 0, where)) {
    if (!jo.is_object()) throw std::runtime_error(where + ": an element of \"objects\" is not an object");
    behaviors::Object o;
    o.id = identifier(need(jo, "id", where + ": object"), "an object's \"id\"", where);
    const std::string at = where + ": object " + std::to_string(o.id);
    const auto type = behaviors::objectTypeFromString(text(jo, "type", at));
    if (!type) throw std::runtime_error(at + " has an unknown type");
    o.type = *type;
    o.length = number(jo, "length", at);
    o.width = number(jo, "width", at);
    if (!(o.length > 0.0 && o.width > 0.0)) throw std::runtime_error(at + ": \"length\" and \"width\" must be > 0");
    o.pose = {{number(jo, "x", at), number(jo, "y", at)}, number(jo, "yaw", at)};
    o.speed = number(jo, "speed", at);
    o.acceleration = number(jo, "acceleration", at);
    const bool isKnown = jo.contains("prediction");
    if (isKnown) {
      for (const auto& p : array(jo.at("prediction"), "\"prediction\"", 0, at)) {
        const auto& s = array(p, "a predicted state ([t, x, y, yaw, v])", 5, at);
        const std::string state = "a predicted state";
        o.prediction.push_back({element(s[0], state, at), {{element(s[1], state, at), element(s[2], state, at)}, element(s[3], state, at)},
                                element(s[4], state, at)});
      }
    }
    r.objects.push_back(std::move(o));
    r.known.push_back(isKnown);
  }
  for (const auto& l : array(need(j, "lights", where), "\"lights\"", 0, where)) {
    const auto& light = array(l, "an element of \"lights\" ([id, colour])", 2, where);
    if (!light[1].is_string()) throw std::runtime_error(where + ": a light's colour is not a string");
    const auto c = colorFromString(light[1].get<std::string>());
    if (!c) throw std::runtime_error(where + ": unknown light colour");
    r.lights.push_back({identifier(light[0], "a light's id", where), *c});
  }
  if (const auto it = j.find("parkingGoal"); it != j.end()) {
    if (!it->is_boolean()) throw std::runtime_error(where + ": \"parkingGoal\" is not true or false");
    r.parkingGoal = it->get<bool>();
  }
  r.decision = need(j, "decision", where).dump();
  return r;
}

std::string canonicalDecision(std::string_view traceLineJson) { return Json::parse(traceLineJson).dump(); }

MapLoader defaultMapLoader() {
  return [](const TraceHeader& h) -> std::shared_ptr<const behaviors::DrivingMap> {
    if (h.map == "town") return behaviors::DrivingMap::create(loadTown(generateTown()));
    // The drive's projection: the same origin, the same automatic choice of UTM or TM.
    geometry::LoadOptions options;
    options.strict = !h.lenient;
    options.origin = h.origin;
    auto loaded = geometry::loadMap(h.map, options);
    if (loaded.scenario) return behaviors::DrivingMap::create(std::move(loaded.scenario->map));
    return behaviors::DrivingMap::create(std::move(*loaded.lanelet2));
  };
}

ReplayReport replayDriveTrace(const std::filesystem::path& path, const MapLoader& loader) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path.string() + ": cannot open the file");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path.string() + ": empty file");
  TraceHeader header;
  try {
    header = parseHeader(line);
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
  const auto kind = behaviors::graphKindFromString(header.graph);
  if (!kind) throw std::runtime_error(path.string() + ": line 1: unknown graph '" + header.graph + "'");
  const auto map = loader(header);
  std::shared_ptr<const geometry::Route> route;
  if (!header.via.empty()) {
    auto r = map->routing().routeThrough(header.via);
    if (!r) throw std::runtime_error(path.string() + ": line 1: the recorded route does not exist on the map");
    route = std::make_shared<const geometry::Route>(std::move(*r));
  }
  behaviors::Parameters params = driveBehaviorParameters();
  params.replanPeriod = header.replanPeriod;
  const auto stack = behaviors::makeStack(*kind, params);
  auto graph = stack.graph();
  if (!header.nodes.empty()) {
    std::vector<std::string> names;
    for (const auto& n : graph->structure()) names.push_back(n.name);
    if (names != header.nodes) throw std::runtime_error(path.string() + ": line 1: the recorded graph differs from this build's '" + header.graph + "' graph");
  }
  const ConstantVelocityAlongLane model;
  const behaviors::Vehicle vehicle;
  ReplayReport report;
  planners::Trajectory driving;  // as the simulator: the last decided trajectory
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    RecordedTick r;
    try {
      r = parseTick(line);
    } catch (const std::exception& e) {
      throw std::runtime_error(path.string() + ": line " + std::to_string(number) + ": " + e.what());
    }
    behaviors::Environment env;
    env.map = map;
    env.route = route;
    env.time = r.time;
    env.ego = r.ego;
    env.vehicle = vehicle;
    if (r.parkingGoal) env.parkingGoal = header.parkingGoal;
    env.trafficLights = r.lights;
    env.driving = driving;
    env.objects = std::move(r.objects);
    for (std::size_t i = 0; i < env.objects.size(); ++i) {
      auto& o = env.objects[i];
      if (r.known[i]) {
        o.covariance.assign(o.prediction.size(), behaviors::Covariance2{0.04, 0.0, 0.04});
      } else {
        model.predict(*map, r.time, o);
      }
    }
    env.prepare();
    const auto decision = graph->tick(env, arbitration::Time{r.time});
    if (decision.decided() && decision.command->hasTrajectory()) driving = decision.command->trajectory;
    ++report.ticks;
    const std::string again = canonicalDecision(verification::writeTraceLine(graph->trace()));
    if (again != r.decision) {
      ++report.mismatches;
      if (report.firstMismatch.empty()) {
        report.firstMismatch = "tick " + std::to_string(r.tick) + " (line " + std::to_string(number) +
                               "): the replayed decision trace differs; recorded " + r.decision.substr(0, 300) +
                               " replayed " + again.substr(0, 300);
      }
    }
  }
  return report;
}

}  // namespace arbiter::simulation
