// Draws a few commands of the real driving behaviors on the shared real maps, for
// docs/behaviors.md and docs/emergency.md:
//   build/bin/behavior_pictures OUT_DIR [SHARED_DATA_DIR]
// writes follow-ego-lane.svg (a corridor with its trajectory behind a slower leader on US-101),
// change-lane-left.svg (the lane-change corridor and trajectory), park-near-goal.svg (an OMPL
// Reeds-Shepp parking path in a lot of the Lanelet2 example map) and evade-object.svg (the
// evasive candidates around a pedestrian and the one EvadeObject chose). Exit 2 when the data
// is absent.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numbers>
#include <string>

#include "arbiter/behaviors/emergency.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/svg.hpp"
#include "arbiter/planners/evasive.hpp"
#include "arbiter/planners/geometry_adapter.hpp"

namespace {

namespace beh = arbiter::behaviors;
namespace geo = arbiter::geometry;

std::shared_ptr<const beh::DrivingMap> load(const std::filesystem::path& file) {
  auto loaded = geo::loadMap(file, geo::UtmProjector{});
  return beh::DrivingMap::create(loaded.scenario ? std::move(loaded.scenario->map) : std::move(*loaded.lanelet2));
}

geo::Pose2 poseOn(const beh::DrivingMap& map, geo::LaneletRef l, double s, double lateral = 0.0) {
  const auto& c = map.map().directedAt(l).centre;
  const double yaw = c.headingAt(s);
  return {c.pointAt(s) + geo::Point2{-std::sin(yaw), std::cos(yaw)} * lateral, yaw};
}

beh::Object car(const beh::DrivingMap& map, geo::Id id, geo::LaneletRef l, double s, double v) {
  beh::Object o;
  o.id = id;
  geo::Polyline lane = map.map().directedAt(l).centre;
  for (auto cur = l; !map.map().directedAt(cur).successors.empty() && lane.length() < s + 6 * v + 10;) {
    cur = map.map().directedAt(cur).successors.front();
    lane.append(map.map().directedAt(cur).centre);
  }
  o.pose = {lane.pointAt(s), lane.headingAt(s)};
  o.speed = v;
  for (int k = 0; k <= 50; ++k) o.prediction.push_back({0.1 * k, {lane.pointAt(s + v * 0.1 * k), lane.headingAt(s + v * 0.1 * k)}, v});
  return o;
}

geo::SvgPolyline line(const arbiter::planners::Trajectory& t, const char* colour, double width, const std::string& label) {
  geo::SvgPolyline p;
  for (const auto& q : t.points) p.points.push_back({q.position.x(), q.position.y()});
  p.colour = colour;
  p.widthPixels = width;
  p.label = label;
  return p;
}

geo::SvgPolyline predictionLine(const beh::Object& o) {
  geo::SvgPolyline p;
  for (const auto& s : o.prediction) p.points.push_back(s.pose.position);
  p.colour = "#c02020";
  p.widthPixels = 2.0;
  p.dashed = true;
  p.label = "prediction of " + std::to_string(o.id);
  return p;
}

void write(const std::filesystem::path& file, const beh::Environment& env, geo::SvgOptions options) {
  for (const auto& o : env.objects) options.boxes.push_back(o.footprint());
  options.egoBoxes.push_back(env.egoFootprint());
  options.widthPixels = 1400.0;
  std::ofstream out(file);
  geo::writeSvg(out, env.map->map(), options);
  std::cout << "wrote " << file.string() << '\n';
}

geo::BoundingBox around(const beh::Environment& env, double ahead, double side) {
  geo::BoundingBox b;
  const auto& p = env.ego.pose;
  const geo::Point2 dir{std::cos(p.yaw), std::sin(p.yaw)}, left{-dir.y, dir.x};
  for (const double a : {-20.0, ahead}) {
    for (const double s : {-side, side}) b.extend(p.position + dir * a + left * s);
  }
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: behavior_pictures OUT_DIR [SHARED_DATA_DIR]\n";
    return 2;
  }
  const std::filesystem::path out = argv[1];
  const std::filesystem::path data = argc > 2 ? argv[2] : std::filesystem::path(ARBITER_SHARED_DATA_DIR);
  const auto us101File = data / "commonroad/USA_US101-3_3_T-1.xml";
  const auto exampleFile = data / "lanelet2/mapping_example.osm";
  if (!std::filesystem::exists(us101File) || !std::filesystem::exists(exampleFile)) {
    std::cerr << "behavior_pictures: the shared data is absent (" << data.string() << ")\n";
    return 2;
  }
  std::filesystem::create_directories(out);
  const auto us101 = load(us101File);
  const geo::LaneletRef middle{35, false}, left{33, false};

  // FollowEgoLane behind a slower leader.
  {
    beh::Environment env;
    env.map = us101;
    env.route = std::make_shared<const geo::Route>(*us101->routing().route(middle, {26, false}));
    env.ego.pose = poseOn(*us101, middle, 20.0);
    env.ego.speed = 13.0;
    env.objects.push_back(car(*us101, 7, middle, 60.0, 6.0));
    env.prepare();
    beh::FollowLane follow("FollowEgoLane", beh::RoadMode::Urban, std::make_shared<const beh::Parameters>(), nullptr);
    const auto c = follow.command(env, arbiter::arbitration::Time{0.0});
    geo::SvgOptions o;
    o.title = "FollowEgoLane: corridor (green band) and its 5 s trajectory (blue) behind a leader at 6 m/s (red, dashed: its prediction)";
    o.corridors = {&c.corridor->corridor};
    o.polylines = {line(c.trajectory, "#1040d0", 5.0, "trajectory"), predictionLine(env.objects[0])};
    o.viewport = around(env, 70.0, 12.0);
    write(out / "follow-ego-lane.svg", env, o);
  }
  // ChangeLaneLeft: the route needs the left lane.
  {
    beh::Environment env;
    env.map = us101;
    env.route = std::make_shared<const geo::Route>(*us101->routing().route(middle, {27, false}));
    env.ego.pose = poseOn(*us101, middle, 20.0);
    env.ego.speed = 12.0;
    env.objects.push_back(car(*us101, 8, left, 80.0, 12.0));
    env.prepare();
    beh::ChangeLane change("ChangeLaneLeft", geo::Side::Left, beh::RoadMode::Urban, beh::ChangeLane::Kind::Plain,
                           std::make_shared<const beh::Parameters>(), nullptr);
    const auto c = change.command(env, arbiter::arbitration::Time{0.0});
    geo::SvgOptions o;
    o.title = "ChangeLaneLeft: the ego lane is cut after 80 m; corridor (green band), trajectory (blue)";
    o.corridors = {&c.corridor->corridor};
    o.polylines = {line(c.trajectory, "#1040d0", 5.0, "trajectory"), predictionLine(env.objects[0])};
    o.viewport = around(env, 110.0, 15.0);
    write(out / "change-lane-left.svg", env, o);
  }
  // ParkNearGoal in a lot of the Lanelet2 example map.
  {
    const auto example = load(exampleFile);
    beh::Environment env;
    env.map = example;
    const geo::LaneletRef road{45468, false};
    env.ego.pose = poseOn(*example, road, 0.5 * example->map().directedAt(road).centre.length());
    env.prepare();
    const auto goal = beh::freeParkingPose(env, 45514);
    if (!goal) return 3;
    env.parkingGoal = beh::ParkingGoal{*goal, 45514};
    env.prepare();
    beh::Parking park("ParkNearGoal", beh::Parking::Kind::ParkNearGoal, std::make_shared<const beh::Parameters>(), nullptr);
    const auto c = park.command(env, arbiter::arbitration::Time{0.0});
    geo::SvgOptions o;
    o.title = "ParkNearGoal: " + c.plan.status + " path (green: forward, orange: reverse) to the goal (red box outline)";
    // Forward and reverse parts in two colours.
    arbiter::planners::Trajectory part;
    bool reverse = false;
    for (const auto& q : c.trajectory.points) {
      const bool r = q.speed < -1e-6;
      if (!part.points.empty() && r != reverse && std::abs(q.speed) > 1e-6) {
        o.polylines.push_back(line(part, reverse ? "#e08010" : "#109030", 4.0, reverse ? "reverse" : "forward"));
        part.points = {part.points.back()};
      }
      if (std::abs(q.speed) > 1e-6) reverse = r;
      part.points.push_back(q);
    }
    o.polylines.push_back(line(part, reverse ? "#e08010" : "#109030", 4.0, reverse ? "reverse" : "forward"));
    geo::OrientedBox g{goal->position, goal->yaw, env.vehicle.length(), env.vehicle.width()};
    const auto gc = g.corners();
    o.polylines.push_back({{gc[0], gc[1], gc[2], gc[3], gc[0]}, "#d02020", 2.0, false, "parking goal"});
    geo::BoundingBox view;
    for (const auto& q : c.trajectory.points) view.extend(geo::Point2{q.position.x(), q.position.y()});
    o.viewport = view.inflated(15.0);
    write(out / "park-near-goal.svg", env, o);
  }
  // EvadeObject: a pedestrian steps out 25 m ahead at 50 km/h.
  {
    beh::Environment env;
    env.map = us101;
    const geo::LaneletRef leftmost{31, false};
    env.route = std::make_shared<const geo::Route>(*us101->routing().route(leftmost, {29, false}));
    env.ego.pose = poseOn(*us101, leftmost, 30.0);
    env.ego.speed = 50.0 / 3.6;
    beh::Object walker;
    walker.id = 7;
    walker.type = beh::ObjectType::Pedestrian;
    walker.length = walker.width = 0.6;
    walker.pose = poseOn(*us101, leftmost, 55.0, 2.5);
    walker.pose.yaw -= std::numbers::pi / 2.0;
    walker.speed = 1.5;
    for (int k = 0; k <= 50; ++k) {
      const double dt = 0.1 * k;
      walker.prediction.push_back({dt, {walker.pose.position + geo::Point2{std::cos(walker.pose.yaw), std::sin(walker.pose.yaw)} * (1.5 * dt), walker.pose.yaw}, 1.5});
      walker.covariance.push_back({std::pow(0.1 + 0.1 * dt, 2), 0.0, std::pow(0.1 + 0.1 * dt, 2)});
    }
    env.objects.push_back(walker);
    env.objects.push_back(car(*us101, 8, leftmost, 12.0, 50.0 / 3.6));
    env.prepare();
    const auto params = std::make_shared<const beh::Parameters>();
    beh::EvadeObject evade("EvadeObject", params, nullptr);
    const auto c = evade.command(env, arbiter::arbitration::Time{0.0});
    std::vector<arbiter::planners::ObjectPrediction> objects;
    for (const auto& o : env.predicted) objects.push_back(arbiter::planners::toObjectPrediction(o, 0.0));
    geo::SvgOptions o;
    char title[200];
    std::snprintf(title, sizeof title, "EvadeObject: candidates (grey) and the chosen one, %s, expected damage %.4f (green)",
                  c.damage ? c.damage->candidate.c_str() : "-", c.damage ? c.damage->total : 0.0);
    o.title = title;
    for (const auto& cand : arbiter::planners::evasiveCandidates(env.plannerEgo(), beh::egoLanePath(env), objects,
                                                                 env.vehicle.limits, params->emergency.evasive)) {
      o.polylines.push_back(line(cand.trajectory, "#909090", 1.5, "candidate"));
    }
    o.polylines.push_back(line(c.trajectory, "#109030", 4.0, "chosen"));
    o.polylines.push_back(predictionLine(env.objects[0]));
    o.viewport = around(env, 70.0, 14.0);
    write(out / "evade-object.svg", env, o);
  }
  return 0;
}
