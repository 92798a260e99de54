// Brute-force search for inputs that select the fallback (fallback_search.hpp).

#include "arbiter/properties/fallback_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

namespace arbiter::properties {

namespace {

/// The choices of one tick: values are taken from `prefix` while it lasts, then the first
/// value of each new read is taken and its number of values recorded (depth-first order).
struct Chooser {
  std::vector<int> choices;
  std::vector<int> arity;
  std::size_t cursor = 0;
  arb::AbstractInputs seen;  // what was chosen, for the report

  int pick(int values) {
    if (cursor == choices.size()) {
      choices.push_back(0);
      arity.push_back(values);
    }
    return choices[cursor++];
  }
  /// Next valuation in depth-first order; false when all were tried.
  bool advance() {
    choices.resize(cursor);
    arity.resize(cursor);
    while (!choices.empty() && choices.back() + 1 >= arity.back()) {
      choices.pop_back();
      arity.pop_back();
    }
    if (choices.empty()) return false;
    ++choices.back();
    return true;
  }
};

struct Env {
  Chooser* chooser = nullptr;
};

struct Cmd {
  std::int32_t leaf = -1;
  bool accepted = true;
};

class ChoiceBehavior final : public arb::Behavior<Env, Cmd> {
 public:
  ChoiceBehavior(const arb::NodeInfo& info, std::int32_t index) : Behavior(info.name, info.contracts), index_(index) {}

  bool invocation(const Env& env, arb::Time) override {
    // C1: an always-invocable behavior only answers true; otherwise false first.
    const bool v = contracts().alwaysInvocable || env.chooser->pick(2) == 1;
    env.chooser->seen.nodes[static_cast<std::size_t>(index_)].invocation = v;
    return v;
  }
  bool commitment(const Env& env, arb::Time) override {
    const bool v = !contracts().neverCommits && env.chooser->pick(2) == 1;  // C2
    env.chooser->seen.nodes[static_cast<std::size_t>(index_)].commitment = v;
    return v;
  }
  Cmd command(const Env& env, arb::Time) override {
    // Fails (first) or succeeds; a trusted behavior can only fail by throwing (V2), which
    // noThrow forbids (C4): then it always succeeds.
    const auto& c = contracts();
    const bool ok = (c.trusted && c.noThrow) || env.chooser->pick(2) == 1;
    auto& v = env.chooser->seen.nodes[static_cast<std::size_t>(index_)];
    if (!ok && c.trusted) {
      v.fault = arb::Fault::CommandThrows;
      throw std::runtime_error("chosen fault");
    }
    v.accepted = ok;
    return Cmd{index_, ok};
  }

 private:
  std::int32_t index_;
};

/// Smallest time at which `t - since < d` is false, robust to rounding.
double dwellEnd(double since, double d) {
  double t = since + d;
  while (t - since < d) t = std::nextafter(t, std::numeric_limits<double>::infinity());
  return t;
}

}  // namespace

FallbackSearch searchFallbackInputs(const arb::GraphStructure& s, const arb::GraphState& state, std::int32_t fallback,
                                    std::size_t budget) {
  FallbackSearch out;
  if (fallback < 0) return out;
  auto root = arb::buildFromStructure<Env, Cmd>(
      s, [](const arb::NodeInfo& info, std::int32_t index) { return std::make_shared<ChoiceBehavior>(info, index); },
      [&s](const arb::NodeInfo& option, std::int32_t index) -> arb::CostEstimator<Env, Cmd> {
        const auto& parent = s[static_cast<std::size_t>(option.parent)];
        const int ranks = static_cast<int>(parent.children.size());
        const double step = 2.0 * parent.hysteresis + 1.0;
        const bool finite = parent.finiteCost;
        return [ranks, step, finite, index](const Env& env, const Cmd&, arb::Time) {
          // NaN (K2) unless C5, then the ranks 0, S, 2S, ...
          const int v = env.chooser->pick(ranks + (finite ? 0 : 1));
          const double cost = !finite && v == ranks ? std::numeric_limits<double>::quiet_NaN() : step * v;
          env.chooser->seen.nodes[static_cast<std::size_t>(index)].cost = cost;
          return cost;
        };
      });
  arb::Graph<Env, Cmd> graph(root, [](const Env&, const Cmd& c, arb::Time) {
    return c.accepted ? arb::Verdict::accept() : arb::Verdict::reject("chosen");
  });
  // Times: before every running dwell time ends, and at each end (every set of running dwell
  // times that one time can give).
  std::vector<double> times;
  double earliest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].kind != arb::NodeKind::Cost || !(s[i].minDwell > 0.0) || state.activeOption.at(i) < 0) continue;
    times.push_back(dwellEnd(state.activeSince.at(i), s[i].minDwell));
    earliest = std::min(earliest, state.activeSince.at(i));
  }
  times.push_back(times.empty() ? 0.0 : earliest - 1.0);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());

  for (const double t : times) {
    Chooser chooser;
    do {
      if (out.ticks >= budget) {
        out.result = FallbackSearch::Result::TooLarge;
        return out;
      }
      chooser.cursor = 0;
      chooser.seen = arb::AbstractInputs{std::vector<arb::LeafInputs>(s.size())};
      graph.restore(state);
      const Env env{&chooser};
      const auto decision = graph.tick(env, arb::Time{t});
      ++out.ticks;
      if (decision.leaf == fallback) {
        out.result = FallbackSearch::Result::Found;
        out.inputs = chooser.seen;
        out.time = t;
        return out;
      }
    } while (chooser.advance());
  }
  out.result = FallbackSearch::Result::NoInputs;
  return out;
}

}  // namespace arbiter::properties
