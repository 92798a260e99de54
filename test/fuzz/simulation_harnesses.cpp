// Harness of the simulator's reader: the drive trace of `arbiter drive` (trace.jsonl), which
// `arbiter drive --replay` and `arbiter view` read. `arbiter drive --scenario` takes a name only
// (the scenarios are code, simulation/scenario.hpp), so this trace is what a user feeds the
// simulator from a file.

#include <cmath>
#include <stdexcept>
#include <string>

#include "arbiter/simulation/recording.hpp"
#include "harness.hpp"
#include "seeds.hpp"

namespace arbiter::fuzz {

namespace sim = arbiter::simulation;

namespace {

void finite(double v, const char* what) {
  if (!std::isfinite(v)) throw HarnessFailure(std::string("drive trace: an accepted tick line has a non-finite ") + what);
}

void headerLine(std::string_view line) {
  sim::TraceHeader header;
  try {
    header = sim::parseHeader(line);
  } catch (const std::runtime_error&) {
    return;  // rejected with the reader's own error: fine
  }
  finite(header.origin.lat, "origin");
  finite(header.origin.lon, "origin");
  const std::string written = sim::writeHeader(header);
  sim::TraceHeader again;
  try {
    again = sim::parseHeader(written);
  } catch (const std::runtime_error& e) {
    throw HarnessFailure(std::string("drive trace: a header written from an accepted one does not parse: ") + e.what());
  }
  if (sim::writeHeader(again) != written) throw HarnessFailure("drive trace: write(parse(write(h))) differs from write(h)");
}

void tickLine(std::string_view line) {
  sim::RecordedTick tick;
  try {
    tick = sim::parseTick(line);
  } catch (const std::runtime_error&) {
    return;
  }
  // What the replay hands to the behaviors: finite numbers, real boxes, one flag per object.
  finite(tick.time, "time");
  for (const double v : {tick.ego.pose.position.x, tick.ego.pose.position.y, tick.ego.pose.yaw, tick.ego.speed,
                         tick.ego.acceleration, tick.ego.curvature, tick.ego.steeringAngle}) {
    finite(v, "ego state");
  }
  if (tick.known.size() != tick.objects.size()) throw HarnessFailure("drive trace: objects and their known-future flags differ in number");
  for (const auto& o : tick.objects) {
    for (const double v : {o.length, o.width, o.pose.position.x, o.pose.position.y, o.pose.yaw, o.speed, o.acceleration}) {
      finite(v, "object state");
    }
    if (!(o.length > 0.0 && o.width > 0.0)) throw HarnessFailure("drive trace: an accepted object has no positive size");
    for (const auto& p : o.prediction) {
      for (const double v : {p.t, p.pose.position.x, p.pose.position.y, p.pose.yaw, p.speed}) finite(v, "predicted state");
    }
  }
  // The decision is kept as canonical JSON for the replay's comparison: it must read again.
  try {
    (void)sim::canonicalDecision(tick.decision);
  } catch (const std::exception& e) {
    throw HarnessFailure(std::string("drive trace: the kept decision text does not parse: ") + e.what());
  }
}

}  // namespace

void driveTrace(std::string_view input) {
  // As replayDriveTrace reads a file: the first line is the header, every further one a tick.
  std::size_t start = 0;
  for (bool first = true;; first = false) {
    const std::size_t end = std::min(input.find('\n', start), input.size());
    const std::string_view line = input.substr(start, end - start);
    first ? headerLine(line) : tickLine(line);
    if (end >= input.size()) break;
    start = end + 1;
  }
}

std::vector<Seed> driveTraceSeeds() {
  // A trace as the simulator writes it: a header and ticks with a car whose future is known,
  // a pedestrian, a light, and decision traces of the kernel's trace writer.
  sim::TraceHeader h;
  h.via = {{101, false}, {205, true}};
  behaviors::ParkingGoal goal;
  goal.pose = {{575.0, 27.0}, 1.57};
  goal.area = 8996;
  h.parkingGoal = goal;
  h.replanPeriod = 0.5;
  h.seed = 3;
  h.prediction = "constant velocity along the lane";
  h.nodes = {"AutomatedDriving", "FollowEgoLane", "SafeStop"};
  std::string text = sim::writeHeader(h) + "\n";
  for (int k = 1; k <= 3; ++k) {
    behaviors::Environment env;
    env.time = 0.1 * k;
    env.ego.pose = {{10.0 + k, -2.5}, 0.05};
    env.ego.speed = 8.0;
    env.ego.acceleration = -0.5;
    behaviors::Object car;
    car.id = 7;
    car.pose = {{30.0 + k, -2.4}, 0.0};
    car.speed = 6.0;
    for (int i = 0; i < 4; ++i) car.prediction.push_back({env.time + 0.25 * i, {{30.0 + k + 1.5 * i, -2.4}, 0.0}, 6.0});
    behaviors::Object walker;
    walker.id = 9001;
    walker.type = behaviors::ObjectType::Pedestrian;
    walker.length = walker.width = 0.6;
    walker.pose = {{40.0, 1.0}, -1.57};
    walker.speed = 1.4;
    env.objects = {car, walker};
    env.trafficLights = {{5, behaviors::SignalColor::Red}};
    arbitration::DecisionTrace trace;
    trace.tick = static_cast<std::uint64_t>(k);
    trace.time = arbitration::Time{env.time};
    text += sim::writeTick(env, {true, false}, trace) + "\n";
  }
  return {{"drive.trace.jsonl", text}};
}

}  // namespace arbiter::fuzz
