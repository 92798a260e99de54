#include "support.hpp"

#include <map>
#include <mutex>
#include <sstream>

namespace arbiter::behaviors::test {

std::shared_ptr<const DrivingMap> sharedMap(const std::string& name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const DrivingMap>> cache;
  const std::lock_guard lock(mutex);
  if (const auto it = cache.find(name); it != cache.end()) return it->second;
  const auto path = sharedData(name);
  if (!std::filesystem::exists(path)) return nullptr;
  const geometry::UtmProjector projector;
  auto loaded = geometry::loadMap(path, projector);
  std::shared_ptr<const DrivingMap> map;
  if (loaded.scenario) map = DrivingMap::create(std::move(loaded.scenario->map));
  else map = DrivingMap::create(std::move(*loaded.lanelet2));
  cache.emplace(name, map);
  return map;
}

Pose2 poseOn(const DrivingMap& map, LaneletRef lanelet, double s, double lateral) {
  const auto& centre = map.map().directedAt(lanelet).centre;
  const double yaw = centre.headingAt(s);
  const Point2 p = centre.pointAt(s) + Point2{-std::sin(yaw), std::cos(yaw)} * lateral;
  return {p, yaw};
}

Environment situation(std::shared_ptr<const DrivingMap> map, LaneletRef lanelet, double s, double speed,
                      std::optional<LaneletRef> goal, double t) {
  Environment env;
  env.time = t;
  if (goal) {
    auto route = map->routing().route(lanelet, *goal);
    EXPECT_TRUE(route.has_value()) << "no route from " << lanelet.id << " to " << goal->id;
    if (route) env.route = std::make_shared<const geometry::Route>(std::move(*route));
  }
  env.ego.pose = poseOn(*map, lanelet, s);
  env.ego.speed = speed;
  env.map = std::move(map);
  env.prepare();
  return env;
}

Object vehicleOn(const DrivingMap& map, Id id, LaneletRef lanelet, double s, double speed, double t, ObjectType type) {
  Object o;
  o.id = id;
  o.type = type;
  if (type == ObjectType::Pedestrian) {
    o.length = o.width = 0.6;
  }
  // The lane ahead: the lanelet and its first successors.
  geometry::Polyline lane = map.map().directedAt(lanelet).centre;
  for (LaneletRef cur = lanelet; lane.length() < s + speed * 6.0 + 10.0;) {
    const auto& succ = map.map().directedAt(cur).successors;
    if (succ.empty()) break;
    cur = succ.front();
    lane.append(map.map().directedAt(cur).centre);
  }
  o.pose = {lane.pointAt(s), lane.headingAt(s)};
  o.speed = speed;
  for (int k = 0; k <= 50; ++k) {
    const double dt = 0.1 * k;
    const double at = s + speed * dt;
    o.prediction.push_back({t + dt, {lane.pointAt(at), lane.headingAt(at)}, speed});
    const double sigma = 0.2 + 0.3 * dt;
    o.covariance.push_back({sigma * sigma, 0.0, sigma * sigma});
  }
  return o;
}

void add(Environment& env, Object object) {
  env.objects.push_back(std::move(object));
  env.prepare();
}

std::string traceText(const DrivingGraph& graph) {
  std::ostringstream out;
  arbitration::printTrace(out, graph.structure(), graph.trace());
  return out.str();
}

}  // namespace arbiter::behaviors::test
