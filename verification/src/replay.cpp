#include "arbiter/verification/replay.hpp"

#include <cmath>

#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/shadow.hpp"

namespace arbiter::verification {

namespace {

using Env = arb::AbstractInputs;
using Cmd = arb::AbstractCommand;

bool applicableIn(const arb::NodeRecord& r) {
  return r.invocation == arb::Truth::True || (r.activeBefore && r.commitment == arb::Truth::True);
}

bool committedIn(const arb::NodeRecord& r) { return r.activeBefore && r.commitment == arb::Truth::True; }

}  // namespace

std::shared_ptr<arb::Node<Env, Cmd>> buildReplayGraph(const arb::GraphStructure& s) {
  return arb::buildFromStructure<Env, Cmd>(
      s,
      [](const arb::NodeInfo& info, std::int32_t index) {
        return std::make_shared<arb::AbstractBehavior>(info.name, index, info.contracts, nullptr);
      },
      [](const arb::NodeInfo&, std::int32_t option) -> arb::CostEstimator<Env, Cmd> {
        return [option](const Env& in, const Cmd&, arb::Time) {
          return in.nodes.at(static_cast<std::size_t>(option)).cost;
        };
      });
}

std::vector<RuntimeViolation> checkTick(const arb::GraphStructure& s, const arb::GraphState& before,
                                        const arb::DecisionTrace& t) {
  std::vector<RuntimeViolation> out;
  const auto rec = [&](std::int32_t i) -> const arb::NodeRecord& { return t.nodes[static_cast<std::size_t>(i)]; };
  const auto name = [&](std::int32_t i) { return "'" + s[static_cast<std::size_t>(i)].name + "'"; };

  if (!t.decided) out.push_back({"I1", "no decision: " + t.summary.str()});

  const auto fallback = fallbackOf(s);
  if (fallback >= 0 && !s[0].children.empty()) {
    bool othersFail = true;
    for (std::size_t k = 0; k + 1 < s[0].children.size(); ++k) {
      othersFail = othersFail && rec(s[0].children[k]).outcome != arb::Outcome::Accepted;
    }
    if (othersFail && t.selectedLeaf != fallback) {
      out.push_back({"I2", "every option of the root before the last fails, yet the fallback " + name(fallback) +
                               " is not selected (" + t.summary.str() + ")"});
    } else if (t.selectedLeaf != fallback) {
      // Not shadowed: a kernel run shows one input; whether *no* input selects F from the state
      // before the tick is the exact analysis' answer (shadow.hpp), shared with the SMT engine.
      const ShadowAnalysis analysis(s, fallback);
      const auto cls = analysis.classOf(before);
      if (!analysis.canSelectFallback(cls)) {
        const std::string why = analysis.verdict().shadowed && analysis.verdict().at == cls
                              ? analysis.verdict().why
                              : "no input selects " + name(fallback) + " from " + analysis.describe(cls);
        out.push_back({"I2", (t.selectedLeaf >= 0 ? name(t.selectedLeaf) : std::string("nothing")) + " is selected instead of " +
                                 name(fallback) + ", and from this state no inputs select it: " + why});
      }
    }
  }

  for (std::size_t a = 0; a < s.size(); ++a) {
    const auto& info = s[a];
    if (info.kind == arb::NodeKind::Behavior) continue;
    const auto& ra = t.nodes[a];
    const auto sel = ra.selectedOption;
    const auto active = before.activeOption[a];
    const auto ai = static_cast<std::int32_t>(a);
    // I3
    if (active >= 0 && ra.outcome != arb::Outcome::NotEvaluated) {
      const auto c = info.children[static_cast<std::size_t>(active)];
      const auto& rc = rec(c);
      const bool seqCommitted = info.kind != arb::NodeKind::Sequence || ra.commitment == arb::Truth::True;
      if (!s[static_cast<std::size_t>(c)].flags.interruptable() && committedIn(rc) && rc.outcome == arb::Outcome::Accepted &&
          seqCommitted && sel != active) {
        out.push_back({"I3", name(ai) + " drops its committed, accepted option " + name(c)});
      }
    }
    if (sel < 0) continue;
    const auto c = info.children[static_cast<std::size_t>(sel)];
    // I4
    if (!applicableIn(rec(c))) out.push_back({"I4", name(ai) + " selects " + name(c) + ", which is not applicable"});
    if (rec(c).outcome != arb::Outcome::Accepted) out.push_back({"I4", name(ai) + " selects " + name(c) + ", which is not accepted"});
    // I5
    const bool held = ra.selection == arb::Selection::Held || ra.selection == arb::Selection::Dwell;
    if (info.kind == arb::NodeKind::Priority && !held) {
      for (std::int32_t j = 0; j < sel; ++j) {
        const auto& rj = rec(info.children[static_cast<std::size_t>(j)]);
        if (applicableIn(rj) && rj.outcome == arb::Outcome::Accepted) {
          out.push_back({"I5", name(ai) + " selects " + name(c) + " although the earlier " +
                                   name(info.children[static_cast<std::size_t>(j)]) + " is applicable and accepted"});
        }
      }
    }
    if (info.kind == arb::NodeKind::Cost && !held) {
      const auto& rs = rec(c);
      for (std::size_t j = 0; j < info.children.size(); ++j) {
        const auto& rj = rec(info.children[j]);
        if (static_cast<std::int32_t>(j) == sel || !rj.hasCost || rj.outcome != arb::Outcome::Accepted) continue;
        const bool beats = rj.effectiveCost < rs.effectiveCost ||
                           (rj.effectiveCost == rs.effectiveCost &&
                            (static_cast<std::int32_t>(j) == active || (sel != active && static_cast<std::int32_t>(j) < sel)));
        if (beats) out.push_back({"I5", name(ai) + " selects " + name(c) + " although " + name(info.children[j]) + " is cheaper (K3)"});
      }
    }
    if (info.kind == arb::NodeKind::Sequence && active >= 0 && ra.commitment == arb::Truth::True && sel != active &&
        sel != active + 1) {
      out.push_back({"I5", name(ai) + " moves from step " + std::to_string(active) + " to " + std::to_string(sel)});
    }
  }
  return out;
}

std::vector<ReplayTickResult> runReplay(const ReplayFile& replay) {
  arb::AbstractGraph graph(buildReplayGraph(replay.structure), arb::abstractVerifier());
  graph.restore(replay.state);
  std::vector<ReplayTickResult> out;
  for (const auto& tick : replay.ticks) {
    ReplayTickResult r;
    r.before = graph.state();
    auto inputs = tick.inputs;
    inputs.nodes.resize(replay.structure.size());
    (void)graph.tick(inputs, arb::Time{tick.time});
    r.trace = graph.trace();
    r.after = graph.state();
    r.violations = checkTick(replay.structure, r.before, r.trace);
    out.push_back(std::move(r));
  }
  return out;
}

bool matchRandomDraws(ReplayFile& replay, const std::vector<std::vector<std::int32_t>>& targets, int attempts) {
  const auto& s = replay.structure;
  const auto target = [&](std::size_t tick, std::size_t node) {
    return tick < targets.size() && node < targets[tick].size() ? targets[tick][node] : -1;
  };
  std::vector<std::size_t> nodes;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].kind != arb::NodeKind::Random) continue;
    for (std::size_t t = 0; t < replay.ticks.size(); ++t) {
      if (target(t, i) >= 0) {
        nodes.push_back(i);
        break;
      }
    }
  }
  if (nodes.empty()) return true;
  arb::AbstractGraph graph(buildReplayGraph(s), arb::abstractVerifier());
  const auto matches = [&](const arb::GraphState& state, std::size_t node) {
    graph.restore(state);
    for (std::size_t t = 0; t < replay.ticks.size(); ++t) {
      auto inputs = replay.ticks[t].inputs;
      inputs.nodes.resize(s.size());
      (void)graph.tick(inputs, arb::Time{replay.ticks[t].time});
      const auto& record = graph.trace().nodes[node];
      const auto want = target(t, node);
      if (want >= 0 && record.outcome != arb::Outcome::NotEvaluated && record.selectedOption != want) return false;
    }
    return true;
  };
  // Coordinate-wise: one arbitrator's generator at a time, until all match together (an
  // arbitrator's draws depend on its own generator only, but whether it is evaluated, and among
  // which candidates, can depend on the others).
  auto state = replay.state;
  const auto allMatch = [&] {
    for (const auto node : nodes) {
      if (!matches(state, node)) return false;
    }
    return true;
  };
  for (int pass = 0; pass < 4 && !allMatch(); ++pass) {
    for (const auto node : nodes) {
      bool found = matches(state, node);
      for (int j = 0; j < attempts && !found; ++j) {
        std::uint64_t candidate = static_cast<std::uint64_t>(j) * 0x9e3779b97f4a7c15ULL + node;
        state.rng[node] = arb::splitmix64(candidate);
        found = matches(state, node);
      }
      if (!found) return false;
    }
  }
  if (!allMatch()) return false;
  replay.state = state;
  return true;
}

}  // namespace arbiter::verification
