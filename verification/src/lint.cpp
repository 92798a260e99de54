#include "arbiter/verification/lint.hpp"

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/verification/shadow.hpp"

#include <algorithm>
#include <functional>
#include <map>
#include <optional>

namespace arbiter::verification {

namespace {

std::string quoted(const arb::NodeInfo& n) { return "'" + n.name + "'"; }

std::string missingContracts(const arb::Contracts& c) {
  std::string text;
  const auto add = [&](bool on, const char* name) {
    if (on) return;
    text += (text.empty() ? "" : ", ") + std::string(name);
  };
  add(c.alwaysInvocable, "alwaysInvocable");
  add(c.trusted, "trusted");
  add(c.noThrow, "noThrow");
  return text;
}

/// The first last resort in the subtree of `top` (pre-order), -1 if none.
std::int32_t nestedLastResort(const arb::GraphStructure& s, std::int32_t top) {
  auto last = static_cast<std::size_t>(top);
  while (!s[last].children.empty()) last = static_cast<std::size_t>(s[last].children.back());
  for (auto i = static_cast<std::size_t>(top); i <= last; ++i) {
    if (isLastResort(s[i])) return static_cast<std::int32_t>(i);
  }
  return -1;
}

}  // namespace

std::string_view toString(Severity s) noexcept { return s == Severity::Error ? "error" : "warning"; }

bool isLastResort(const arb::NodeInfo& node) noexcept {
  return node.kind == arb::NodeKind::Behavior && node.contracts.alwaysInvocable && node.contracts.trusted &&
         node.contracts.noThrow;
}

bool hasErrors(const std::vector<Finding>& findings) noexcept {
  for (const auto& f : findings) {
    if (f.severity == Severity::Error) return true;
  }
  return false;
}

std::int32_t fallbackOf(const arb::GraphStructure& s) {
  if (s.empty() || s[0].children.empty()) return -1;
  std::int32_t i = s[0].children.back();
  while (!s[static_cast<std::size_t>(i)].children.empty()) i = s[static_cast<std::size_t>(i)].children.back();
  return s[static_cast<std::size_t>(i)].kind == arb::NodeKind::Behavior ? i : -1;
}

arb::LeafInputs favourableInput(const arb::GraphStructure& s, std::size_t leaf, std::int32_t fallback) {
  const auto& c = s[leaf].contracts;
  const bool isFallback = static_cast<std::int32_t>(leaf) == fallback;
  arb::LeafInputs v;
  v.invocation = isFallback || c.alwaysInvocable;
  v.commitment = isFallback && !c.neverCommits;
  v.accepted = isFallback;
  v.fault = isFallback || c.noThrow ? arb::Fault::None : arb::Fault::CommandThrows;
  return v;
}

std::vector<Finding> lint(const arb::GraphStructure& s) {
  std::vector<Finding> out;
  if (s.empty()) {
    out.push_back({"L001", Severity::Error, -1, "the graph has no nodes"});
    return out;
  }
  const auto& root = s[0];

  // L001: a trusted, always-invocable, no-throw behavior ends the root (section 11).
  if (root.kind != arb::NodeKind::Priority) {
    out.push_back({"L001", Severity::Error, 0,
                   "the root " + quoted(root) + " is a " + std::string(arb::toString(root.kind)) +
                       ", not a priority arbitrator ending in a last resort (SafeStop)"});
  } else if (root.children.empty()) {
    out.push_back({"L001", Severity::Error, 0, "the root " + quoted(root) + " has no options, so no last resort"});
  } else {
    const auto last = root.children.back();
    const auto& f = s[static_cast<std::size_t>(last)];
    if (f.kind != arb::NodeKind::Behavior) {
      const auto nested = nestedLastResort(s, last);
      out.push_back({"L001", Severity::Error, last,
                     "the root's last option " + quoted(f) + " is a " + std::string(arb::toString(f.kind)) +
                         " arbitrator, not a last-resort behavior" +
                         (nested >= 0 ? "; the last resort " + quoted(s[static_cast<std::size_t>(nested)]) +
                                            " is nested under it, where its arbitrator may prefer another option"
                                      : "")});
    } else if (!isLastResort(f)) {
      out.push_back({"L001", Severity::Error, last,
                     "the root's last option " + quoted(f) + " is no last resort: it does not declare " +
                         missingContracts(f.contracts)});
    }
  }

  // L002: the fallback is shadowed, by the exact definition of the SMT engine (shadow.hpp):
  // from some state no inputs select it. L008: only a NaN (or throwing) cost estimate keeps it
  // reachable, i.e. it would be shadowed if every cost arbitrator declared finiteCost (C5).
  const auto fallback = fallbackOf(s);
  if (fallback >= 0) {
    const ShadowAnalysis analysis(s, fallback);
    const auto& v = analysis.verdict();
    if (v.shadowed) {
      out.push_back({"L002", Severity::Error, v.decidedBy >= 0 ? v.decidedBy : fallback,
                     "the fallback " + quoted(s[static_cast<std::size_t>(fallback)]) + " is shadowed: " + v.why});
    } else if (std::any_of(s.begin(), s.end(), [](const arb::NodeInfo& n) { return n.kind == arb::NodeKind::Cost && !n.finiteCost; })) {
      auto finite = s;
      for (auto& n : finite) n.finiteCost = n.kind == arb::NodeKind::Cost;
      const ShadowAnalysis strict(finite, fallback);
      if (strict.verdict().shadowed) {
        out.push_back({"L008", Severity::Warning, strict.verdict().decidedBy >= 0 ? strict.verdict().decidedBy : fallback,
                       "the fallback " + quoted(s[static_cast<std::size_t>(fallback)]) +
                           " is reachable only through a cost estimate that is NaN or throws: with finite costs (C5) " +
                           strict.verdict().why});
      }
    }
  }

  // L003 / L004: options that hold off what follows them in a priority arbitrator.
  std::optional<ShadowAnalysis> everyState;  // built on first use: L004 asks "sure in every state"
  for (std::size_t a = 0; a < s.size(); ++a) {
    const auto& n = s[a];
    if (n.kind != arb::NodeKind::Priority) continue;
    std::int32_t shadowing = -1;
    for (std::size_t k = 0; k < n.children.size(); ++k) {
      const auto c = n.children[k];
      const auto& o = s[static_cast<std::size_t>(c)];
      const bool isFallback = a == 0 && k + 1 == n.children.size() && c == fallback;
      if (shadowing >= 0) {
        if (!isFallback) {
          out.push_back({"L004", Severity::Warning, c,
                         "option " + quoted(o) + " of " + quoted(n) + " can never be selected: " +
                             quoted(s[static_cast<std::size_t>(shadowing)]) +
                             " before it is applicable and accepted in every tick, whatever the state and inputs"});
        }
        continue;
      }
      const bool lastOfRoot = a == 0 && k + 1 == n.children.size();
      if (!lastOfRoot && (isLastResort(o) || o.kind != arb::NodeKind::Behavior)) {
        if (!everyState) everyState.emplace(s, fallback);
        if (everyState->sureInEveryState(c)) shadowing = c;
      }
      if (shadowing < 0 && a == 0 && o.kind == arb::NodeKind::Behavior && o.contracts.alwaysInvocable &&
          !o.flags.interruptable() && !isFallback) {
        out.push_back({"L003", Severity::Warning, c,
                       "option " + quoted(o) + " of the root is always invocable and not interruptable: every option "
                       "after it, the fallback included, is reached only when its command fails"});
      }
    }
  }

  // L006: duplicate names (traces and replay files name nodes).
  std::map<std::string, std::int32_t> first;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto [it, inserted] = first.emplace(s[i].name, static_cast<std::int32_t>(i));
    if (!inserted) {
      out.push_back({"L006", Severity::Warning, static_cast<std::int32_t>(i),
                     "the name " + quoted(s[i]) + " is used by nodes " + std::to_string(it->second) + " and " +
                         std::to_string(i) + "; traces and replay files become ambiguous"});
    }
  }

  // L007: empty arbitrators never decide.
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].kind != arb::NodeKind::Behavior && s[i].children.empty()) {
      out.push_back({"L007", Severity::Warning, static_cast<std::int32_t>(i),
                     "the " + std::string(arb::toString(s[i].kind)) + " arbitrator " + quoted(s[i]) +
                         " has no options: it is never invocable and never decides"});
    }
  }
  return out;
}

}  // namespace arbiter::verification

#include <random>

namespace arbiter::verification {

arb::GraphStructure randomStructure(std::size_t behaviors, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  arb::GraphStructure s;
  std::size_t leaves = 0;
  const auto add = [&](arb::NodeKind kind, std::int32_t parent, const std::string& prefix) {
    arb::NodeInfo n;
    n.kind = kind;
    n.parent = parent;
    n.name = prefix + std::to_string(s.size());
    if (parent >= 0) {
      auto& p = s[static_cast<std::size_t>(parent)];
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      n.depth = p.depth + 1;
      p.children.push_back(static_cast<std::int32_t>(s.size()));
      if (p.kind != arb::NodeKind::Sequence && uniform(0, 3) == 0) n.flags = arb::OptionFlag::Interruptable;
      if (p.kind == arb::NodeKind::Random) n.weight = static_cast<double>(uniform(1, 4));
    }
    if (kind == arb::NodeKind::Cost) {
      n.hysteresis = static_cast<double>(uniform(0, 2)) * 0.5;
      n.minDwell = uniform(0, 2) == 0 ? 1.0 : 0.0;
    }
    if (kind == arb::NodeKind::Random) n.seed = rng();
    if (kind == arb::NodeKind::Behavior) {
      ++leaves;
      n.contracts.neverCommits = uniform(0, 5) == 0;
      n.contracts.noThrow = uniform(0, 2) == 0;
    }
    s.push_back(n);
    return static_cast<std::int32_t>(s.size() - 1);
  };
  // Pre-order by construction: a depth-first recursion.
  const std::function<void(std::int32_t, int)> grow = [&](std::int32_t parent, int depth) {
    const int count = uniform(2, 6);
    for (int k = 0; k < count && leaves + 1 < behaviors; ++k) {
      if (depth < 4 && uniform(0, 2) == 0) {
        const arb::NodeKind kinds[] = {arb::NodeKind::Priority, arb::NodeKind::Sequence, arb::NodeKind::Random,
                                       arb::NodeKind::Cost};
        const auto kind = kinds[uniform(0, 3)];
        const char* prefix = kind == arb::NodeKind::Priority ? "P" : kind == arb::NodeKind::Sequence ? "S"
                             : kind == arb::NodeKind::Random ? "R" : "C";
        grow(add(kind, parent, prefix), depth + 1);
      } else {
        add(arb::NodeKind::Behavior, parent, "b");
      }
    }
  };
  add(arb::NodeKind::Priority, -1, "Root");
  while (leaves + 1 < behaviors) {
    const arb::NodeKind kinds[] = {arb::NodeKind::Priority, arb::NodeKind::Cost, arb::NodeKind::Sequence,
                                   arb::NodeKind::Random};
    const auto kind = kinds[uniform(0, 3)];
    grow(add(kind, 0, kind == arb::NodeKind::Priority ? "P" : kind == arb::NodeKind::Cost ? "C"
                        : kind == arb::NodeKind::Sequence ? "S" : "R"), 1);
  }
  const auto f = add(arb::NodeKind::Behavior, 0, "SafeStop");
  s[static_cast<std::size_t>(f)].name = "SafeStop";
  s[static_cast<std::size_t>(f)].contracts = arb::Contracts::lastResort();
  // Empty arbitrators can appear when the budget ran out: give each one behavior.
  arb::validateStructure(s);
  return s;
}

arb::GraphStructure withSubtree(const arb::GraphStructure& s, std::int32_t parent, std::size_t position,
                                const arb::GraphStructure& subtree) {
  // Walk both trees in pre-order with one work list; entries of `subtree` are marked.
  struct Work {
    bool inserted;
    std::int32_t node;
    std::int32_t parent;  // in the result
  };
  arb::GraphStructure out;
  std::vector<Work> work{{false, 0, -1}};
  while (!work.empty()) {
    const auto w = work.back();
    work.pop_back();
    const auto& from = w.inserted ? subtree : s;
    arb::NodeInfo n = from[static_cast<std::size_t>(w.node)];
    const auto index = static_cast<std::int32_t>(out.size());
    n.parent = w.parent;
    n.children.clear();
    if (w.parent >= 0) {
      auto& p = out[static_cast<std::size_t>(w.parent)];
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      n.depth = p.depth + 1;
      p.children.push_back(index);
    } else {
      n.indexInParent = -1;
      n.depth = 0;
    }
    out.push_back(n);
    std::vector<Work> options;
    for (const auto c : from[static_cast<std::size_t>(w.node)].children) options.push_back({w.inserted, c, index});
    if (!w.inserted && w.node == parent) {
      options.insert(options.begin() + static_cast<std::ptrdiff_t>(std::min(position, options.size())), Work{true, 0, index});
    }
    for (auto it = options.rbegin(); it != options.rend(); ++it) work.push_back(*it);
  }
  arb::validateStructure(out);
  return out;
}

arb::GraphStructure plantedStructure(std::size_t behaviors, std::uint64_t seed) {
  // Plant.P1 > Plant.R1 > Plant.S1 > Plant.P2 > Plant.R2 > Plant.LR, and after the chain at every
  // level one behavior (a sequence's second step, an option scanned or drawn after it). Built
  // by children lists; withSubtree emits it in pre-order.
  const arb::NodeKind kinds[] = {arb::NodeKind::Priority, arb::NodeKind::Random, arb::NodeKind::Sequence,
                                 arb::NodeKind::Priority, arb::NodeKind::Random};
  const char* names[] = {"Plant.P1", "Plant.R1", "Plant.S1", "Plant.P2", "Plant.R2"};
  arb::GraphStructure plant;
  const auto add = [&](arb::NodeKind kind, const std::string& name, std::int32_t parent) {
    arb::NodeInfo n;
    n.kind = kind;
    n.name = name;
    n.parent = parent;
    n.seed = 17 + plant.size();
    const auto index = static_cast<std::int32_t>(plant.size());
    if (parent >= 0) {
      auto& p = plant[static_cast<std::size_t>(parent)];
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      p.children.push_back(index);
    }
    plant.push_back(n);
    return index;
  };
  std::vector<std::int32_t> level;
  for (std::size_t k = 0; k < 5; ++k) level.push_back(add(kinds[k], names[k], k == 0 ? -1 : level[k - 1]));
  plant[static_cast<std::size_t>(add(arb::NodeKind::Behavior, "Plant.LR", level[4]))].contracts = arb::Contracts::lastResort();
  for (std::size_t k = 5; k-- > 0;) add(arb::NodeKind::Behavior, "Plant.b" + std::to_string(k + 1), level[k]);
  return withSubtree(randomStructure(behaviors, seed), 0, 0, plant);
}

}  // namespace arbiter::verification
