#include "traffic_context.hpp"

#include <algorithm>
#include <cmath>

namespace arbiter::behaviors::detail {

std::vector<LaneletAhead> routeAhead(const Environment& env, double lookAhead) {
  std::vector<LaneletAhead> out;
  if (!env.map || !env.egoLanelet) return out;
  const auto& map = env.map->map();
  const auto* here = map.directed(*env.egoLanelet);
  if (here == nullptr) return out;
  double start = -here->centre.project(env.ego.pose.position).s;
  LaneletRef cur = *env.egoLanelet;
  for (std::size_t guard = 0; guard < 1000; ++guard) {
    const auto* d = map.directed(cur);
    if (d == nullptr) break;
    out.push_back({cur, start, d->centre.length()});
    start += d->centre.length();
    if (start >= lookAhead) break;
    std::optional<LaneletRef> next;
    if (env.route && env.route->contains(cur)) {
      next = env.route->next(map, cur);
    } else {
      for (const auto& s : d->successors) {
        const auto* n = map.directed(s);
        if (n != nullptr && n->lanelet->vehicleAccess) {
          next = s;
          break;
        }
      }
    }
    if (!next || std::any_of(out.begin(), out.end(), [&](const LaneletAhead& a) { return a.ref == *next; })) break;
    cur = *next;
  }
  return out;
}

namespace {

bool anyOff(const Environment& env, const std::vector<Id>& lights) {
  return std::any_of(lights.begin(), lights.end(), [&](Id l) {
    const auto c = env.signal(l);
    return c == SignalColor::Off;
  });
}

/// The colour an approach shows: green if any of its lights is green (a signal group), else the
/// first light's colour; Unknown without lights.
SignalColor approachColor(const Environment& env, const std::vector<Id>& lights) {
  SignalColor first = SignalColor::Unknown;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const auto c = env.signal(lights[i]);
    if (c == SignalColor::Green) return c;
    if (i == 0) first = c;
  }
  return first;
}

Priority fromMap(const geometry::Priority& p) {
  switch (p.who) {
    case geometry::RightOfWay::Ours: return Priority::Ego;
    case geometry::RightOfWay::Theirs: return Priority::Other;
    case geometry::RightOfWay::BySignal: return Priority::Signal;
    case geometry::RightOfWay::AllWayStop: return Priority::AllWayStop;
    case geometry::RightOfWay::Unknown: return Priority::Unknown;
  }
  return Priority::Unknown;
}

/// Who goes first at a signalled conflict, given the lights' colours now: green against red is
/// the green side's; both green (permissive turns) and lights out of order follow the map's rule
/// for those cases; a red or amber ego light means the ego yields (its stop line holds it anyway).
Priority signalled(const Environment& env, const geometry::Conflict& c) {
  const auto ours = approachColor(env, c.ourLights);
  const auto theirs = approachColor(env, c.theirLights);
  if (ours == SignalColor::Off || theirs == SignalColor::Off) return fromMap(c.lightsOff);
  if (ours == SignalColor::Green && theirs == SignalColor::Green) return fromMap(c.bothGreen);
  if (ours == SignalColor::Green) return Priority::Ego;
  return Priority::Other;
}

}  // namespace

TrafficContext trafficContext(const Environment& env, double lookAhead) {
  TrafficContext context;
  context.lookAhead = lookAhead;
  const auto lanes = routeAhead(env, lookAhead);
  if (lanes.empty()) return context;
  const auto& map = env.map->map();
  const auto& index = env.map->rules();
  context.speedLimit = map.directedAt(lanes.front().ref).lanelet->speedLimit;
  double previousLimit = context.speedLimit;
  for (const auto& lane : lanes) {
    const auto& lanelet = *map.directedAt(lane.ref).lanelet;
    if (lane.start > 0.0 && std::abs(lanelet.speedLimit - previousLimit) > 1e-6) {
      RuleAhead r;
      r.kind = RuleAhead::Kind::SpeedLimit;
      r.s = r.sEnd = lane.start;
      r.lanelet = lane.ref;
      r.element = lanelet.id;
      r.speedLimit = lanelet.speedLimit;
      context.ahead.push_back(r);
    }
    previousLimit = lanelet.speedLimit;
    const auto* rules = index.find(lane.ref);
    if (rules == nullptr) continue;
    const bool lightsOff = anyOff(env, rules->trafficLights);
    for (const auto& line : rules->stopLines) {
      if (line.fallback && !lightsOff) continue;  // only while the lights are out of order
      RuleAhead r;
      r.s = r.sEnd = lane.start + line.s;
      r.lanelet = lane.ref;
      if (line.reason == geometry::StopReason::TrafficLight && line.trafficLight) {
        r.kind = RuleAhead::Kind::TrafficLight;
        r.element = *line.trafficLight;
        r.color = env.signal(*line.trafficLight);
        if (r.color == SignalColor::Off) continue;  // out of order: the fallback rules apply
      } else {
        r.kind = RuleAhead::Kind::StopLine;
        r.element = line.source;
        r.mustStop = line.reason != geometry::StopReason::Yield;
      }
      context.ahead.push_back(r);
    }
    for (const auto& c : rules->conflicts) {
      RuleAhead r;
      r.kind = RuleAhead::Kind::Conflict;
      r.s = lane.start + c.ours.min;
      r.sEnd = lane.start + c.ours.max;
      r.lanelet = lane.ref;
      r.element = c.other.id;
      r.other = c.other;
      r.otherS = c.theirs.min;
      r.otherSEnd = c.theirs.max;
      r.priority = c.priority.who == geometry::RightOfWay::BySignal ? signalled(env, c) : fromMap(c.priority);
      context.ahead.push_back(r);
    }
    for (const auto& x : rules->crosswalks) {
      RuleAhead r;
      r.kind = RuleAhead::Kind::Crosswalk;
      r.s = lane.start + x.s.min;
      r.sEnd = lane.start + x.s.max;
      r.lanelet = lane.ref;
      r.element = x.crosswalk;
      context.ahead.push_back(r);
    }
  }
  // Keep what lies ahead (and the zones the ego is still in) within the look-ahead.
  std::erase_if(context.ahead, [&](const RuleAhead& r) { return r.sEnd < -20.0 || r.s > lookAhead; });
  std::stable_sort(context.ahead.begin(), context.ahead.end(),
                   [](const RuleAhead& a, const RuleAhead& b) { return a.s < b.s; });
  return context;
}

}  // namespace arbiter::behaviors::detail
