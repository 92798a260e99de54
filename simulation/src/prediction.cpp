#include "arbiter/simulation/prediction.hpp"

#include <algorithm>
#include <cmath>

namespace arbiter::simulation {

namespace {

/// The lane ahead of a lanelet position: its centre line from arc length s0, then through the
/// successor that turns least, until `length` is covered.
geometry::Polyline laneAhead(const geometry::LaneletMap& map, geometry::LaneletRef ref, double s0, double length) {
  std::vector<Point2> points;
  const auto* d = map.directed(ref);
  if (d == nullptr) return {};
  const auto first = d->centre.slice(s0, d->centre.length());
  points = first.points();
  double covered = first.length();
  for (int guard = 0; guard < 12 && covered < length; ++guard) {
    const geometry::DirectedLanelet* best = nullptr;
    double bestTurn = 1e9;
    for (const auto& s : d->successors) {
      const auto* n = map.directed(s);
      if (n == nullptr || !n->lanelet->vehicleAccess || n->centre.size() < 2) continue;
      const double turn = std::abs(geometry::normalizeAngle(n->centre.headingAt(n->centre.length()) - n->centre.headingAt(0.0)));
      if (turn < bestTurn) {
        bestTurn = turn;
        best = n;
      }
    }
    if (best == nullptr) break;
    for (const auto& p : best->centre.points()) {
      if (!points.empty() && geometry::distance(points.back(), p) < 1e-6) continue;
      points.push_back(p);
    }
    covered += best->centre.length();
    d = best;
  }
  return geometry::Polyline(std::move(points));
}

behaviors::Covariance2 rotated(double sigmaAlong, double sigmaAcross, double heading) {
  const double c = std::cos(heading), s = std::sin(heading);
  const double a = sigmaAlong * sigmaAlong, b = sigmaAcross * sigmaAcross;
  return {c * c * a + s * s * b, c * s * (a - b), s * s * a + c * c * b};
}

}  // namespace

behaviors::Object toObject(const ObjectState& state) {
  behaviors::Object o;
  o.id = state.id;
  o.type = state.type;
  o.length = state.length;
  o.width = state.width;
  o.pose = state.pose;
  o.speed = state.speed;
  o.acceleration = state.acceleration;
  return o;
}

void ConstantVelocityAlongLane::predict(const behaviors::DrivingMap& map, double time, behaviors::Object& object) const {
  object.prediction.clear();
  object.covariance.clear();
  const auto& p = params_;
  const auto sigma = [&](double t) {
    return std::pair{p.sigma0 + 0.5 * p.accelerationNoise * t * t, p.sigma0 + p.lateralRate * t};
  };
  if (std::abs(object.speed) < p.standingSpeed || object.type == behaviors::ObjectType::Static) {
    object.prediction.push_back({time, object.pose, 0.0});
    object.covariance.push_back(rotated(p.sigma0, p.sigma0, object.pose.yaw));
    return;
  }
  const int n = static_cast<int>(std::lround(p.horizon / p.step)) + 1;
  std::optional<geometry::LaneletRef> lane;
  if (object.type != behaviors::ObjectType::Pedestrian && object.speed > 0.0) {
    lane = map.locator().locate(object.pose, nullptr, p.maxHeadingError);
  }
  geometry::Polyline path;
  double offset = 0.0;
  if (lane) {
    const auto& d = map.map().directedAt(*lane);
    const auto proj = d.centre.project(object.pose.position);
    offset = proj.lateral;
    path = laneAhead(map.map(), *lane, proj.s, object.speed * p.horizon + 10.0);
  }
  for (int k = 0; k < n; ++k) {
    const double t = k * p.step;
    const double travelled = object.speed * t;
    geometry::TimedPose state{time + t, object.pose, object.speed};
    if (path.size() >= 2 && travelled <= path.length()) {
      const double h = path.headingAt(travelled);
      state.pose.position = path.pointAt(travelled) + Point2{-std::sin(h), std::cos(h)} * offset;
      state.pose.yaw = h;
    } else {
      state.pose.position = object.pose.position + Point2{std::cos(object.pose.yaw), std::sin(object.pose.yaw)} * travelled;
    }
    object.prediction.push_back(state);
    const auto [along, across] = sigma(t);
    if (object.type == behaviors::ObjectType::Pedestrian) {
      object.covariance.push_back(rotated(along, along, state.pose.yaw));
    } else {
      object.covariance.push_back(rotated(along, across, state.pose.yaw));
    }
  }
}

std::vector<behaviors::Object> perceive(const std::vector<ObjectState>& truth, const Pose2& ego,
                                        const behaviors::DrivingMap& map, double time, const PredictionModel& model,
                                        const SensorParameters& sensors) {
  std::vector<behaviors::Object> out;
  out.reserve(truth.size());
  for (const auto& s : truth) {
    if (geometry::distance(s.pose.position, ego.position) > sensors.range) continue;
    behaviors::Object o = toObject(s);
    model.predict(map, time, o);
    if (s.knownFuture.size() >= 2) {
      // A recorded trajectory replaces the prediction over its span; the covariance is kept
      // at the detection's (the future is known).
      o.prediction.clear();
      o.covariance.clear();
      o.prediction.push_back({time, s.pose, s.speed});
      for (const auto& f : s.knownFuture) {
        if (f.t > time + 1e-9) o.prediction.push_back(f);
      }
      o.covariance.assign(o.prediction.size(), behaviors::Covariance2{0.04, 0.0, 0.04});
    }
    out.push_back(std::move(o));
  }
  return out;
}

}  // namespace arbiter::simulation
