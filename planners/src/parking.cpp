// The one translation unit of arbiter that includes OMPL (its headers are included as SYSTEM:
// they are not warning-clean under the project's flags).

#include "arbiter/planners/parking.hpp"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsSqrtApprox.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace arbiter::planners {

namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
/// OMPL's Reeds-Shepp space with its path interpolation made public (it is protected there).
class RS final : public ob::ReedsSheppStateSpace {
 public:
  using ob::ReedsSheppStateSpace::ReedsSheppStateSpace;
  using ob::ReedsSheppStateSpace::interpolate;
};

/// A uniform SE(2) sampler with its own explicitly seeded generator: OMPL's samplers draw their
/// seeds from one process-wide generator, which would make a plan depend on every plan before it.
class SeededSampler final : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, unsigned seed) : ob::StateSampler(space), generator_(seed) {}

  void sampleUniform(ob::State* state) override {
    const auto& b = space_->as<ob::SE2StateSpace>()->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(uniform(b.low[0], b.high[0]));
    s->setY(uniform(b.low[1], b.high[1]));
    s->setYaw(uniform(-std::numbers::pi, std::numbers::pi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setX(n->getX() + uniform(-distance, distance));
    s->setY(n->getY() + uniform(-distance, distance));
    s->setYaw(n->getYaw() + uniform(-distance, distance));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    const auto* m = mean->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    std::normal_distribution<double> n(0.0, stdDev);
    s->setX(m->getX() + n(generator_));
    s->setY(m->getY() + n(generator_));
    s->setYaw(m->getYaw() + n(generator_));
    space_->enforceBounds(state);
  }

 private:
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(generator_); }
  std::mt19937 generator_;
};

/// RRT-Connect with its own generator seeded explicitly (see SeededSampler).
class SeededRRTConnect final : public og::RRTConnect {
 public:
  SeededRRTConnect(const ob::SpaceInformationPtr& si, unsigned seed) : og::RRTConnect(si) { rng_.setLocalSeed(seed); }
};

struct Pose {
  double x, y, yaw;
};

void set(ob::State* state, const Pose& p) {
  auto* s = state->as<ob::SE2StateSpace::StateType>();
  s->setX(p.x);
  s->setY(p.y);
  s->setYaw(p.yaw);
}

Pose get(const ob::State* state) {
  const auto* s = state->as<ob::SE2StateSpace::StateType>();
  return {s->getX(), s->getY(), s->getYaw()};
}

/// Poses along the Reeds-Shepp path from a to b, every `resolution` metres (end included), with
/// direction and steering curvature per pose; nullopt-like empty result if a pose is invalid.
bool samplePath(const RS& space, const ob::State* a, const ob::State* b, double radius, double resolution,
                const std::function<bool(double, double, double)>& valid, std::vector<PathPose>& out, bool check) {
  const RS::ReedsSheppPath path = space.reedsShepp(a, b);
  const double total = path.length();  // in units of the radius
  if (!(total > 0.0)) return true;
  ob::State* s = space.allocState();
  const double metres = total * radius;
  const auto n = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(metres / resolution)));
  bool ok = true;
  for (std::size_t k = out.empty() ? 0 : 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / static_cast<double>(n);
    space.interpolate(a, path, t, s);
    // Which segment of the path is this (for direction and curvature)?
    double along = t * total;
    int seg = 0;
    for (; seg < 4; ++seg) {
      const double len = std::abs(path.length_[seg]);
      if (along <= len + 1e-12) break;
      along -= len;
    }
    while (seg < 4 && path.type_[seg] == RS::RS_NOP) ++seg;
    const double len = path.length_[seg];
    const auto type = path.type_[seg];
    PathPose p;
    const Pose q = get(s);
    p.x = q.x;
    p.y = q.y;
    p.heading = q.yaw;
    p.direction = len < 0.0 ? -1 : 1;
    p.curvature = type == RS::RS_LEFT ? 1.0 / radius : type == RS::RS_RIGHT ? -1.0 / radius : 0.0;
    if (check && !valid(p.x, p.y, p.heading)) {
      ok = false;
      break;
    }
    out.push_back(p);
  }
  space.freeState(s);
  return ok;
}

/// Arc lengths along the path (travel distance, always increasing).
void fillArcLengths(std::vector<PathPose>& path) {
  double s = 0.0;
  for (std::size_t i = 0; i < path.size(); ++i) {
    if (i > 0) s += std::hypot(path[i].x - path[i - 1].x, path[i].y - path[i - 1].y);
    path[i].s = s;
  }
}

/// Direction segments [begin, end) of the path (a cusp starts a new one).
std::vector<std::pair<std::size_t, std::size_t>> segments(const std::vector<PathPose>& path) {
  std::vector<std::pair<std::size_t, std::size_t>> out;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= path.size(); ++i) {
    if (i == path.size() || path[i].direction != path[begin].direction) {
      out.emplace_back(begin, i);
      begin = i;
    }
  }
  return out;
}

/// Curvature smoothing: within each direction segment the steering curvature is averaged over a
/// window, which turns the Reeds-Shepp path's curvature steps into ramps (continuous curvature);
/// the poses are integrated again from the segment's start and the end error is spread linearly
/// over the segment so that it still ends where it did.
std::vector<PathPose> smooth(const std::vector<PathPose>& raw, double window) {
  if (window <= 0.0 || raw.size() < 3) return raw;
  std::vector<PathPose> out = raw;
  for (const auto& [b, e] : segments(raw)) {
    if (e - b < 3) continue;
    // Moving average of the curvature over +-window/2 (arc length), truncated at the segment ends.
    std::vector<double> kappa(e - b);
    std::size_t lo = b, hi = b;
    double sum = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      while (hi < e && raw[hi].s <= raw[i].s + 0.5 * window) sum += raw[hi++].curvature;
      while (lo < hi && raw[lo].s < raw[i].s - 0.5 * window) sum -= raw[lo++].curvature;
      kappa[i - b] = sum / static_cast<double>(hi - lo);
    }
    // Integrate from the segment's start pose (in the travel direction).
    std::vector<PathPose> seg(raw.begin() + static_cast<std::ptrdiff_t>(b), raw.begin() + static_cast<std::ptrdiff_t>(e));
    if (b > 0) {
      seg.front().x = out[b - 1].x;  // a cusp: the new segment starts where the previous one ended
      seg.front().y = out[b - 1].y;
      seg.front().heading = out[b - 1].heading;
    }
    for (std::size_t i = 1; i < seg.size(); ++i) {
      const double ds = raw[b + i].s - raw[b + i - 1].s;
      const double dir = raw[b + i].direction;
      const double k = 0.5 * (kappa[i - 1] + kappa[i]);
      const double mid = seg[i - 1].heading + 0.5 * dir * k * ds;
      seg[i].heading = seg[i - 1].heading + dir * k * ds;
      seg[i].x = seg[i - 1].x + dir * std::cos(mid) * ds;
      seg[i].y = seg[i - 1].y + dir * std::sin(mid) * ds;
      seg[i].curvature = kappa[i];
    }
    seg.front().curvature = kappa.front();
    const PathPose& target = raw[e - 1];
    const double ex = target.x - seg.back().x, ey = target.y - seg.back().y;
    const double eh = std::remainder(target.heading - seg.back().heading, 2.0 * std::numbers::pi);
    const double length = std::max(1e-9, raw[e - 1].s - raw[b].s);
    for (std::size_t i = 0; i < seg.size(); ++i) {
      const double f = (raw[b + i].s - raw[b].s) / length;
      seg[i].x += f * ex;
      seg[i].y += f * ey;
      seg[i].heading += f * eh;
      seg[i].curvature += raw[b].direction * eh / length;
      out[b + i] = seg[i];
    }
  }
  return out;
}

double maxCurvatureRate(const std::vector<PathPose>& path) {
  double rate = 0.0;
  for (const auto& [b, e] : segments(path)) {
    for (std::size_t i = b + 1; i < e; ++i) {
      const double ds = path[i].s - path[i - 1].s;
      if (ds > 1e-6) rate = std::max(rate, std::abs(path[i].curvature - path[i - 1].curvature) / ds);
    }
  }
  return rate;
}

}  // namespace

Trajectory parkingTrajectory(const std::vector<PathPose>& path, const ParkingProblem& p) {
  Trajectory t;
  double time = p.start.time;
  // Samples are stepTime apart, the first at the start time.
  auto push = [&](const PathPose& q, double speed, double accel) {
    if (!t.points.empty()) time += p.stepTime;
    TrajectoryPoint tp;
    tp.time = time;
    tp.position = {q.x, q.y};
    tp.heading = q.heading;
    tp.speed = speed;
    tp.acceleration = accel;
    tp.curvature = q.curvature;
    t.points.push_back(tp);
  };
  if (path.empty()) return t;
  const auto segs = segments(path);
  for (std::size_t k = 0; k < segs.size(); ++k) {
    const auto [b, e] = segs[k];
    const int dir = path[b].direction;
    const std::size_t n = e - b;
    // Speed limit per pose: the path speed and what the steering rate allows where the curvature
    // changes (dkappa/dt = v dkappa/ds, ddelta/dt ~ wheelbase dkappa/dt).
    std::vector<double> vmax(n, p.maxSpeed);
    for (std::size_t i = 1; i < n; ++i) {
      const double ds = path[b + i].s - path[b + i - 1].s;
      const double rate = ds > 1e-6 ? std::abs(path[b + i].curvature - path[b + i - 1].curvature) / ds : 0.0;
      if (rate > 1e-9) {
        // 0.8: a margin, as the speed smoothing below may lift the speed where the cap dips.
        const double cap = 0.8 * p.maxSteeringRate / (p.wheelbase * rate);
        vmax[i] = std::min(vmax[i], cap);
        vmax[i - 1] = std::min(vmax[i - 1], cap);
      }
    }
    std::vector<double> v(n);
    // The first segment starts at the ego's speed when it already moves that way.
    const bool rolling = k == 0 && p.start.speed * dir > 0.05;
    v[0] = rolling ? std::min(vmax[0], std::abs(p.start.speed)) : 0.0;
    for (std::size_t i = 1; i < n; ++i) {
      const double ds = path[b + i].s - path[b + i - 1].s;
      v[i] = std::min(vmax[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * p.acceleration * ds));
    }
    v[n - 1] = 0.0;
    for (std::size_t i = n - 1; i-- > 0;) {
      const double ds = path[b + i + 1].s - path[b + i].s;
      v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * p.acceleration * ds));
    }
    // Stand while steering to this segment's first curvature (at a cusp or the start), turning
    // the wheels at the steering rate.
    const double fromCurvature = k == 0 ? p.start.curvature : path[b - 1].curvature;
    const double steer = std::abs(std::atan(p.wheelbase * path[b].curvature) - std::atan(p.wheelbase * fromCurvature));
    const auto dwellSteps = rolling ? 0 : static_cast<int>(std::ceil(steer / (p.maxSteeringRate * p.stepTime)));
    for (int i = 1; i <= dwellSteps; ++i) {
      PathPose q = path[b];
      // Evenly in steering angle (curvature is tan(delta) / wheelbase, not linear in it).
      const double d0 = std::atan(p.wheelbase * fromCurvature), d1 = std::atan(p.wheelbase * path[b].curvature);
      q.curvature = std::tan(d0 + (d1 - d0) * i / dwellSteps) / p.wheelbase;
      push(q, 0.0, 0.0);
    }
    // Arc length over time every stepTime along the speed profile...
    std::vector<double> speeds;  // m/s at each sample
    {
      double s = 0.0, tau = 0.0;
      std::size_t j = 0;
      const double length = path[e - 1].s - path[b].s;
      speeds.push_back(v[0]);
      while (s < length - 1e-6 && speeds.size() < 100000) {
        while (j + 1 < n && path[b + j + 1].s - path[b].s <= s) ++j;
        const std::size_t i1 = std::min(j + 1, n - 1);
        const double ds = path[b + i1].s - path[b + j].s;
        const double f = ds > 1e-9 ? std::clamp((s - (path[b + j].s - path[b].s)) / ds, 0.0, 1.0) : 0.0;
        const double speed = std::max(v[j] + f * (v[i1] - v[j]), 0.05);  // creep through a zero
        s += speed * p.stepTime;
        tau += p.stepTime;
        speeds.push_back(v[j] + f * (v[i1] - v[j]));
      }
      speeds.back() = 0.0;
    }
    // ...then smoothed by a moving average over half a second, which bounds the jerk (about
    // 2 * acceleration / 0.5 s) while keeping the distance driven; the padding is standstill
    // (or the ego's speed when it is already rolling).
    constexpr int kWindow = 5;
    std::vector<double> padded(speeds.size() + 2 * kWindow, 0.0);
    for (int i = 0; i < kWindow; ++i) padded[static_cast<std::size_t>(i)] = rolling ? speeds.front() : 0.0;
    std::copy(speeds.begin(), speeds.end(), padded.begin() + kWindow);
    std::vector<double> smooth(padded.size() - kWindow + 1, 0.0);
    for (std::size_t i = 0; i < smooth.size(); ++i) {
      double sum = 0.0;
      for (int w = 0; w < kWindow; ++w) sum += padded[i + static_cast<std::size_t>(w)];
      smooth[i] = sum / kWindow;
    }
    if (rolling) smooth.erase(smooth.begin(), smooth.begin() + kWindow / 2);
    // Poses at the integrated arc lengths.
    const double length = path[e - 1].s - path[b].s;
    double s = 0.0;
    std::size_t j = 0;
    for (std::size_t i = 0; i < smooth.size(); ++i) {
      const double speed = smooth[i];
      const double next = i + 1 < smooth.size() ? smooth[i + 1] : 0.0;
      while (j + 1 < n && path[b + j + 1].s - path[b].s <= s) ++j;
      const std::size_t i1 = std::min(j + 1, n - 1);
      const double ds = path[b + i1].s - path[b + j].s;
      const double f = ds > 1e-9 ? std::clamp((s - (path[b + j].s - path[b].s)) / ds, 0.0, 1.0) : 0.0;
      PathPose q = path[b + j];
      const PathPose& r = path[b + i1];
      q.x += f * (r.x - q.x);
      q.y += f * (r.y - q.y);
      q.heading += f * std::remainder(r.heading - q.heading, 2.0 * std::numbers::pi);
      q.curvature += f * (r.curvature - q.curvature);
      push(q, dir * speed, dir * (next - speed) / p.stepTime);
      s = std::min(length, s + 0.5 * (speed + next) * p.stepTime);
    }
  }
  // Hold the goal for a second.
  for (int i = 0; i < 10; ++i) push(path.back(), 0.0, 0.0);
  return t;
}

ParkingResult planParking(const ParkingProblem& p) {
  if (!p.valid) throw std::invalid_argument("parking: no validity function");
  if (!(p.maxX > p.minX && p.maxY > p.minY)) throw std::invalid_argument("parking: empty sampling bounds");
  const double values[] = {p.start.position.x(), p.start.position.y(), p.start.heading, p.goalX, p.goalY,
                           p.goalHeading, p.turningRadius};
  for (const double v : values) {
    if (!std::isfinite(v)) throw std::invalid_argument("parking: non-finite start, goal or radius");
  }
  if (!(p.turningRadius > 0.0) || !(p.resolution > 0.0)) throw std::invalid_argument("parking: radius and resolution must be > 0");

  ParkingResult result;
  if (p.failureHook && p.failureHook() == InjectedFailure::NoPath) {
    result.message = "injected fault: no path found";
    return result;
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  auto space = std::make_shared<RS>(p.turningRadius);
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, p.minX);
  bounds.setHigh(0, p.maxX);
  bounds.setLow(1, p.minY);
  bounds.setHigh(1, p.maxY);
  space->setBounds(bounds);
  const unsigned seed = p.seed;
  space->setStateSamplerAllocator(
      [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker([&p](const ob::State* s) {
    const Pose q = get(s);
    return p.valid(q.x, q.y, q.yaw);
  });
  si->setStateValidityCheckingResolution(std::min(0.5, p.resolution / std::max(1.0, space->getMaximumExtent())));
  si->setup();

  ob::ScopedState<> start(space), goal(space);
  set(start.get(), {p.start.position.x(), p.start.position.y(), p.start.heading});
  set(goal.get(), {p.goalX, p.goalY, p.goalHeading});
  if (!p.valid(p.start.position.x(), p.start.position.y(), p.start.heading)) {
    result.message = "the start pose is not free";
    return result;
  }
  if (!p.valid(p.goalX, p.goalY, p.goalHeading)) {
    result.message = "the goal pose is not free";
    return result;
  }

  std::vector<const ob::State*> waypoints;
  std::vector<PathPose> raw;
  og::PathGeometric solution(si);
  // The direct Reeds-Shepp path first (Hybrid A*'s analytic expansion): in an open lot it is
  // usually free, and then no sampling is needed.
  if (samplePath(*space, start.get(), goal.get(), p.turningRadius, p.resolution, p.valid, raw, true)) {
    result.method = "direct reeds-shepp";
    waypoints = {start.get(), goal.get()};
  } else {
    raw.clear();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    pdef->setStartAndGoalStates(start, goal);
    auto planner = std::make_shared<SeededRRTConnect>(si, seed);
    planner->setNearestNeighbors<ompl::NearestNeighborsSqrtApprox>();
    planner->setProblemDefinition(pdef);
    planner->setup();
    ob::IterationTerminationCondition iterations(static_cast<unsigned>(std::max(1, p.iterations)));
    const ob::PlannerTerminationCondition ptc = iterations;
    const ob::PlannerStatus status = planner->solve(ptc);
    result.plannerIterations = static_cast<int>(iterations.getTimesCalled());
    if (status != ob::PlannerStatus::EXACT_SOLUTION) {
      result.message = "OMPL found no path within " + std::to_string(p.iterations) + " iterations";
      return result;
    }
    solution = *pdef->getSolutionPath()->as<og::PathGeometric>();
    // Deterministic shortcuts: from each waypoint jump to the farthest one reachable by a free
    // Reeds-Shepp path.
    const auto& states = solution.getStates();
    std::size_t i = 0;
    waypoints.push_back(states.front());
    while (i + 1 < states.size()) {
      std::size_t next = i + 1;
      for (std::size_t j = states.size() - 1; j > i + 1; --j) {
        std::vector<PathPose> probe;
        if (samplePath(*space, states[i], states[j], p.turningRadius, p.resolution, p.valid, probe, true)) {
          next = j;
          break;
        }
      }
      waypoints.push_back(states[next]);
      i = next;
    }
    result.method = "ompl rrt-connect + shortcuts";
    for (std::size_t k = 0; k + 1 < waypoints.size(); ++k) {
      samplePath(*space, waypoints[k], waypoints[k + 1], p.turningRadius, p.resolution, p.valid, raw, false);
    }
  }
  if (raw.empty()) {
    PathPose q;
    q.x = p.start.position.x();
    q.y = p.start.position.y();
    q.heading = p.start.heading;
    raw.push_back(q);
  }
  fillArcLengths(raw);
  // Smooth with the window; halve it while the smoothed path is not free (3 tries, then the raw
  // Reeds-Shepp path with its curvature steps, which the speed profile then takes at a crawl).
  std::vector<PathPose> path = raw;
  for (double window = p.smoothingWindow; window > 0.2; window *= 0.5) {
    auto candidate = smooth(raw, window);
    fillArcLengths(candidate);
    const bool free = std::all_of(candidate.begin(), candidate.end(),
                                  [&](const PathPose& q) { return p.valid(q.x, q.y, q.heading); });
    if (free) {
      path = std::move(candidate);
      break;
    }
  }
  result.ok = true;
  result.path = std::move(path);
  result.length = result.path.back().s;
  result.cusps = static_cast<int>(segments(result.path).size()) - 1;
  result.maxCurvatureRate = maxCurvatureRate(result.path);
  result.trajectory = parkingTrajectory(result.path, p);
  return result;
}

}  // namespace arbiter::planners
