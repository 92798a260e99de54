#include "arbiter/behaviors/environment.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "arbiter/behaviors/situation.hpp"
#include "traffic_context.hpp"

namespace arbiter::behaviors {

DrivingMap::DrivingMap(geometry::LaneletMap map)
    : map_(std::move(map)), routing_(map_), locator_(map_), rules_(map_) {}

std::shared_ptr<const DrivingMap> DrivingMap::create(geometry::LaneletMap map) {
  return std::shared_ptr<const DrivingMap>(new DrivingMap(std::move(map)));
}

std::string_view toString(ObjectType type) {
  switch (type) {
    case ObjectType::Car: return "car";
    case ObjectType::Truck: return "truck";
    case ObjectType::Bus: return "bus";
    case ObjectType::Motorcycle: return "motorcycle";
    case ObjectType::Bicycle: return "bicycle";
    case ObjectType::Pedestrian: return "pedestrian";
    case ObjectType::Static: return "static";
  }
  return "?";
}

std::optional<ObjectType> objectTypeFromString(std::string_view name) {
  if (name == "car" || name == "taxi" || name == "priorityVehicle") return ObjectType::Car;
  if (name == "truck") return ObjectType::Truck;
  if (name == "bus") return ObjectType::Bus;
  if (name == "motorcycle") return ObjectType::Motorcycle;
  if (name == "bicycle") return ObjectType::Bicycle;
  if (name == "pedestrian") return ObjectType::Pedestrian;
  if (name == "static" || name == "parkedVehicle" || name == "constructionZone" || name == "roadBoundary" ||
      name == "building" || name == "pillar" || name == "median_strip" || name == "obstacle" || name == "unknown") {
    return ObjectType::Static;
  }
  return std::nullopt;
}

bool isVulnerable(ObjectType type) { return type == ObjectType::Pedestrian || type == ObjectType::Bicycle; }

std::string_view toString(SignalColor color) {
  switch (color) {
    case SignalColor::Unknown: return "unknown";
    case SignalColor::Red: return "red";
    case SignalColor::RedAmber: return "red-amber";
    case SignalColor::Amber: return "amber";
    case SignalColor::Green: return "green";
    case SignalColor::Off: return "off";
  }
  return "?";
}

std::string_view toString(Priority priority) {
  switch (priority) {
    case Priority::Unknown: return "unknown";
    case Priority::Ego: return "ego";
    case Priority::Other: return "other";
    case Priority::Signal: return "signal";
    case Priority::AllWayStop: return "all-way stop";
  }
  return "?";
}

planners::EgoState Environment::plannerEgo() const {
  planners::EgoState e;
  e.position = {ego.pose.position.x, ego.pose.position.y};
  e.heading = ego.pose.yaw;
  e.speed = std::max(0.0, ego.speed);
  e.acceleration = ego.acceleration;
  e.curvature = ego.curvature;
  e.time = time;
  return e;
}

SignalColor fromMap(geometry::SignalColor color) {
  switch (color) {
    case geometry::SignalColor::Red: return SignalColor::Red;
    case geometry::SignalColor::RedYellow: return SignalColor::RedAmber;
    case geometry::SignalColor::Yellow: return SignalColor::Amber;
    case geometry::SignalColor::Green: return SignalColor::Green;
    case geometry::SignalColor::Inactive: return SignalColor::Off;
  }
  return SignalColor::Unknown;
}

SignalColor Environment::signal(Id trafficLight) const {
  for (const auto& light : trafficLights) {
    if (light.id == trafficLight) return light.color;
  }
  if (map) {
    if (const auto* light = map->rules().trafficLight(trafficLight)) {
      if (!light->active) return SignalColor::Off;
      if (light->program) return fromMap(light->program->colorAt(time));
    }
  }
  return SignalColor::Unknown;
}

const Object* Environment::object(Id id) const {
  for (const auto& o : objects) {
    if (o.id == id) return &o;
  }
  return nullptr;
}

void Environment::prepare(double ruleLookAhead) {
  predicted.clear();
  predicted.reserve(objects.size());
  for (const Object& o : objects) {
    geometry::PredictedObject p;
    p.id = o.id;
    p.length = o.length;
    p.width = o.width;
    p.prediction = o.prediction;
    if (p.prediction.empty()) p.prediction.push_back({time, o.pose, o.speed});
    predicted.push_back(std::move(p));
  }
  egoLanelet.reset();
  rules = TrafficContext{};
  if (!map) return;
  egoLanelet = locateEgo(*map, route.get(), ego.pose);
  rules = detail::trafficContext(*this, ruleLookAhead);
}

}  // namespace arbiter::behaviors
