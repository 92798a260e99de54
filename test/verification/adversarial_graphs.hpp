#pragma once
// Small random graphs built to probe I2 (docs/semantics.md, section 11): last resorts at any
// depth and in every scheme, sequences (traps behind their first step), cost arbitrators with
// and without finiteCost and dwell times, interruptable options, near-miss contracts (a last
// resort missing one contract), and sometimes a fallback nested under an arbitrator. The
// fallback is never below a random arbitrator, so that one state's generators decide the draws
// (a brute-force search from one state cannot range over generator states).

#include <rapidcheck.h>

#include <cstdint>
#include <functional>
#include <string>

#include "arbiter/arbitration/abstract.hpp"

namespace arbiter::test {

namespace arbg = arbiter::arbitration;

inline rc::Gen<arbg::GraphStructure> genAdversarialGraph(int maxBehaviors = 7) {
  return rc::gen::exec([maxBehaviors] {
    arbg::GraphStructure s;
    int behaviors = 0;
    const auto pick = [](int lo, int hi) { return *rc::gen::inRange(lo, hi + 1); };
    const auto add = [&](arbg::NodeKind kind, std::int32_t parent) {
      arbg::NodeInfo n;
      n.kind = kind;
      n.parent = parent;
      const auto index = static_cast<std::int32_t>(s.size());
      n.name = (kind == arbg::NodeKind::Behavior ? "b" : std::string(1, "BPSRC"[static_cast<int>(kind)])) + std::to_string(index);
      if (parent >= 0) {
        auto& p = s[static_cast<std::size_t>(parent)];
        n.indexInParent = static_cast<std::int32_t>(p.children.size());
        n.depth = p.depth + 1;
        p.children.push_back(index);
        if (p.kind != arbg::NodeKind::Sequence && pick(0, 3) == 0) n.flags = arbg::OptionFlag::Interruptable;
        if (p.kind == arbg::NodeKind::Random) n.weight = pick(1, 3);
      }
      if (kind == arbg::NodeKind::Cost) {
        n.hysteresis = 0.5 * pick(0, 2);
        n.minDwell = pick(0, 2) == 0 ? 1.0 * pick(1, 2) : 0.0;
        n.finiteCost = pick(0, 2) == 0;
      }
      if (kind == arbg::NodeKind::Random) n.seed = *rc::gen::arbitrary<std::uint64_t>();
      if (kind == arbg::NodeKind::Behavior) {
        ++behaviors;
        switch (pick(0, 5)) {
          case 0: n.contracts = arbg::Contracts::lastResort(); break;
          case 1: {  // a near miss: a last resort without one of its contracts
            n.contracts = arbg::Contracts::lastResort();
            const int drop = pick(0, 2);
            (drop == 0 ? n.contracts.alwaysInvocable : drop == 1 ? n.contracts.trusted : n.contracts.noThrow) = false;
            break;
          }
          default:
            n.contracts.alwaysInvocable = pick(0, 3) == 0;
            n.contracts.trusted = pick(0, 3) == 0;
            n.contracts.noThrow = pick(0, 2) == 0;
            break;
        }
        n.contracts.neverCommits = pick(0, 4) == 0;
      }
      s.push_back(n);
      return index;
    };
    const arbg::NodeKind kinds[] = {arbg::NodeKind::Priority, arbg::NodeKind::Sequence, arbg::NodeKind::Random,
                                    arbg::NodeKind::Cost};
    const std::function<void(std::int32_t, int)> grow = [&](std::int32_t parent, int depth) {
      const int count = pick(1, 3);
      for (int k = 0; k < count && behaviors < maxBehaviors - 1; ++k) {
        if (depth < 3 && pick(0, 2) == 0) {
          grow(add(kinds[pick(0, 3)], parent), depth + 1);
        } else {
          add(arbg::NodeKind::Behavior, parent);
        }
      }
      if (s[static_cast<std::size_t>(parent)].children.empty()) add(arbg::NodeKind::Behavior, parent);
    };
    // The root: a priority arbitrator, sometimes a cost arbitrator (then F wins by its cost).
    const auto root = add(pick(0, 7) == 0 ? arbg::NodeKind::Cost : arbg::NodeKind::Priority, -1);
    const int target = pick(2, maxBehaviors - 1);
    do grow(root, 1);
    while (behaviors < target);
    // The fallback: the root's last option, a last resort (mostly), a near miss, or nested under
    // a priority, sequence or cost arbitrator whose last option is the last resort.
    std::int32_t parent = root;
    const int shape = pick(0, 5);
    if (shape == 4) {
      parent = add(kinds[pick(0, 1) == 0 ? 0 : pick(1, 2) == 1 ? 1 : 3], root);
      if (pick(0, 1) == 0) add(arbg::NodeKind::Behavior, parent);
    }
    const auto f = add(arbg::NodeKind::Behavior, parent);
    s[static_cast<std::size_t>(f)].name = "F";
    s[static_cast<std::size_t>(f)].contracts = arbg::Contracts::lastResort();
    s[static_cast<std::size_t>(f)].contracts.neverCommits = pick(0, 4) == 0;
    if (shape == 5) s[static_cast<std::size_t>(f)].contracts.trusted = false;
    arbg::validateStructure(s);
    return s;
  });
}

/// The graph in the notation of graph_text.hpp, for counterexample messages.
inline std::string graphText(const arbg::GraphStructure& s, std::int32_t i = 0) {
  const auto& n = s[static_cast<std::size_t>(i)];
  std::string out = n.flags.interruptable() ? "~" : "";
  if (n.kind == arbg::NodeKind::Behavior) {
    out += n.name;
    const auto& c = n.contracts;
    std::string cs;
    const auto add = [&](bool on, const char* name) {
      if (on) cs += (cs.empty() ? "" : ",") + std::string(name);
    };
    add(c.alwaysInvocable, "inv");
    add(c.neverCommits, "never");
    add(c.trusted, "trusted");
    add(c.noThrow, "nothrow");
    if (!cs.empty()) out += "{" + cs + "}";
  } else {
    out += std::string(1, "BPSRC"[static_cast<int>(n.kind)]) + ":" + n.name;
    if (n.kind == arbg::NodeKind::Cost) {
      out += "[h=" + std::to_string(n.hysteresis) + ",d=" + std::to_string(n.minDwell) + (n.finiteCost ? ",finite" : "") + "]";
    }
    out += "(";
    for (std::size_t k = 0; k < n.children.size(); ++k) out += (k ? ", " : "") + graphText(s, n.children[k]);
    out += ")";
  }
  if (n.parent >= 0 && s[static_cast<std::size_t>(n.parent)].kind == arbg::NodeKind::Random) out += "=" + std::to_string(static_cast<int>(n.weight));
  return out;
}

}  // namespace arbiter::test
