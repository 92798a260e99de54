#include "arbiter/properties/reference.hpp"

#include <cmath>
#include <functional>

namespace arbiter::properties {

using arb::NodeKind;

bool leafInvocation(const arb::LeafInputs& v) noexcept { return v.fault != arb::Fault::InvocationThrows && v.invocation; }
bool leafCommitment(const arb::LeafInputs& v) noexcept { return v.fault != arb::Fault::CommitmentThrows && v.commitment; }
bool leafAccepted(const arb::NodeInfo& node, const arb::LeafInputs& v) noexcept {
  return v.fault != arb::Fault::CommandThrows && (node.contracts.trusted || v.accepted);
}

std::vector<std::int32_t> controlPath(const arb::GraphStructure& s, const arb::GraphState& state) {
  std::vector<std::int32_t> path;
  if (!state.rootInControl || s.empty()) return path;
  for (std::int32_t i = 0;;) {
    path.push_back(i);
    const auto& n = s[static_cast<std::size_t>(i)];
    if (n.kind == NodeKind::Behavior) break;
    const auto k = state.activeOption[static_cast<std::size_t>(i)];
    if (k < 0 || static_cast<std::size_t>(k) >= n.children.size()) break;
    i = n.children[static_cast<std::size_t>(k)];
  }
  return path;
}

std::vector<bool> inControl(const arb::GraphStructure& s, const arb::GraphState& state) {
  std::vector<bool> on(s.size(), false);
  for (auto i : controlPath(s, state)) on[static_cast<std::size_t>(i)] = true;
  return on;
}

bool interruptable(const arb::GraphStructure& s, std::int32_t c) noexcept {
  const auto& n = s[static_cast<std::size_t>(c)];
  if (n.parent < 0 || s[static_cast<std::size_t>(n.parent)].kind == NodeKind::Sequence) return false;
  return n.flags.interruptable();
}

Conditions conditions(const arb::GraphStructure& s, const arb::GraphState& before, const arb::AbstractInputs& in) {
  const auto n = s.size();
  Conditions c;
  c.wasActive = inControl(s, before);
  c.inv.assign(n, false);
  c.com.assign(n, false);
  c.committed.assign(n, false);
  c.applicable.assign(n, false);
  // Children have larger indices than their parent (pre-order): compute from the back.
  for (std::size_t r = n; r-- > 0;) {
    const auto& node = s[r];
    if (node.kind == NodeKind::Behavior) {
      c.inv[r] = leafInvocation(in.nodes[r]);
      c.com[r] = c.wasActive[r] && leafCommitment(in.nodes[r]);
    } else {
      const auto child = [&](std::size_t k) { return static_cast<std::size_t>(node.children[k]); };
      const auto m = node.children.size();
      if (node.kind == NodeKind::Sequence) {
        c.inv[r] = m >= 1 && c.inv[child(0)];  // A1
      } else {
        for (std::size_t k = 0; k < m; ++k) c.inv[r] = c.inv[r] || c.inv[child(k)];  // A1
      }
      const auto k = before.activeOption[r];
      if (c.wasActive[r] && k >= 0 && static_cast<std::size_t>(k) < m) {  // A2
        const auto kk = static_cast<std::size_t>(k);
        if (node.kind == NodeKind::Sequence) {
          c.com[r] = c.committed[child(kk)] || (kk + 1 < m && c.inv[child(kk + 1)]);
        } else {
          for (std::size_t j = 0; j < m; ++j) c.com[r] = c.com[r] || c.applicable[child(j)];
        }
      }
    }
    c.committed[r] = c.wasActive[r] && c.com[r];  // A3
    c.applicable[r] = c.committed[r] || c.inv[r];
  }
  return c;
}

double referenceDraw(std::uint64_t& state) noexcept {
  state += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z = z ^ (z >> 31);
  return std::ldexp(static_cast<double>(z >> 11), -53);
}

arb::GraphState initialState(const arb::GraphStructure& s) {
  arb::GraphState g;
  g.activeOption.assign(s.size(), -1);
  g.activeSince.assign(s.size(), 0.0);
  for (const auto& n : s) g.rng.push_back(n.seed);
  return g;
}

ReferenceTick referenceTick(const arb::GraphStructure& s, const arb::GraphState& before, const arb::AbstractInputs& in,
                            double now) {
  const auto n = s.size();
  const auto cond = conditions(s, before, in);
  ReferenceTick out;
  out.invocationComputed.assign(n, false);
  out.commitmentComputed.assign(n, false);
  out.verified.assign(n, false);
  out.costed.assign(n, false);
  // S2: the conditions as the rules read them, left to right with short-circuit; the values
  // are those of `cond` (they do not depend on the order), the reads mark what is computed.
  std::function<bool(std::int32_t)> inv, com, committed, applicable;
  inv = [&](std::int32_t node) -> bool {
    const auto i = static_cast<std::size_t>(node);
    if (!out.invocationComputed[i]) {
      out.invocationComputed[i] = true;
      const auto& info = s[i];
      if (info.kind == NodeKind::Sequence) {
        if (!info.children.empty()) inv(info.children[0]);  // A1
      } else if (info.kind != NodeKind::Behavior) {
        for (auto c : info.children) {
          if (inv(c)) break;  // A1: the first witness ends the scan
        }
      }
    }
    return cond.inv[i];
  };
  com = [&](std::int32_t node) -> bool {  // A2: read only for nodes in control
    const auto i = static_cast<std::size_t>(node);
    if (!out.commitmentComputed[i]) {
      out.commitmentComputed[i] = true;
      const auto& info = s[i];
      const auto k = before.activeOption[i];
      const auto m = static_cast<std::int32_t>(info.children.size());
      if (info.kind != NodeKind::Behavior && k >= 0 && k < m) {
        if (info.kind == NodeKind::Sequence) {
          if (!committed(info.children[static_cast<std::size_t>(k)]) && k + 1 < m) inv(info.children[static_cast<std::size_t>(k + 1)]);
        } else {
          for (auto c : info.children) {
            if (applicable(c)) break;
          }
        }
      }
    }
    return cond.com[i];
  };
  committed = [&](std::int32_t node) { return cond.wasActive[static_cast<std::size_t>(node)] && com(node); };  // A3
  applicable = [&](std::int32_t node) { return committed(node) || inv(node); };               // A3
  out.evaluated.assign(n, false);
  out.accepted.assign(n, false);
  out.selected.assign(n, -1);
  std::vector<std::int32_t> leafOf(n, -1);
  auto rng = before.rng;

  std::function<bool(std::int32_t)> eval = [&](std::int32_t node) -> bool {
    const auto i = static_cast<std::size_t>(node);
    if (out.evaluated[i]) return out.accepted[i];  // S1
    out.evaluated[i] = true;
    const auto& info = s[i];
    const auto child = [&](std::int32_t k) { return info.children[static_cast<std::size_t>(k)]; };
    const auto m = static_cast<std::int32_t>(info.children.size());
    const auto pick = [&](std::int32_t k) {
      out.selected[i] = k;
      leafOf[i] = leafOf[static_cast<std::size_t>(child(k))];
      out.accepted[i] = true;
      return true;
    };
    if (info.kind == NodeKind::Behavior) {
      out.verified[i] = in.nodes[i].fault != arb::Fault::CommandThrows && !info.contracts.trusted;  // V1, V2
      out.accepted[i] = leafAccepted(info, in.nodes[i]);
      if (out.accepted[i]) leafOf[i] = node;
      return out.accepted[i];
    }
    const auto active = cond.wasActive[i] ? before.activeOption[i] : -1;
    if (info.kind == NodeKind::Sequence) {
      if (m == 0) return false;
      if (active >= 0 && com(node)) {  // Q3
        const auto current = child(active);
        if (committed(current)) return eval(current) ? pick(active) : false;
        return eval(child(active + 1)) ? pick(active + 1) : false;  // Q4 on failure
      }
      if (!inv(child(0))) return false;  // Q2
      return eval(child(0)) ? pick(0) : false;
    }
    if (m == 0) return false;
    std::int32_t heldFailed = -1;
    if (active >= 0) {  // A4, K4
      bool held = committed(child(active)) && !interruptable(s, child(active));
      // K4: only a positive dwell time holds, whatever the times (they may go backwards).
      if (!held && info.kind == NodeKind::Cost && info.minDwell > 0.0 && now - before.activeSince[i] < info.minDwell &&
          applicable(child(active))) {
        held = true;
      }
      if (held) {
        if (eval(child(active))) return pick(active);
        heldFailed = active;  // A5
      }
    }
    if (info.kind == NodeKind::Priority) {  // P1
      for (std::int32_t k = 0; k < m; ++k) {
        if (k != heldFailed && applicable(child(k)) && eval(child(k))) return pick(k);
      }
      return false;
    }
    if (info.kind == NodeKind::Cost) {  // K1-K3
      std::int32_t best = -1;
      double bestCost = 0.0;
      for (std::int32_t k = 0; k < m; ++k) {
        if (k == heldFailed || !applicable(child(k)) || !eval(child(k))) continue;
        out.costed[static_cast<std::size_t>(child(k))] = true;  // K1: each accepted candidate once
        const auto& leafInputs = in.nodes[static_cast<std::size_t>(leafOf[static_cast<std::size_t>(child(k))])];
        const double cost = leafInputs.cost;
        if (leafInputs.costThrows || std::isnan(cost)) continue;  // K2: the option fails
        const double effective = k == active ? cost - info.hysteresis : cost;
        const bool better = best < 0 || effective < bestCost || (effective == bestCost && k == active);
        if (better) {
          best = k;
          bestCost = effective;
        }
      }
      return best >= 0 ? pick(best) : false;
    }
    // Random: R2-R3.
    std::vector<std::int32_t> candidates;
    for (std::int32_t k = 0; k < m; ++k) {
      if (k != heldFailed && applicable(child(k))) candidates.push_back(k);
    }
    while (!candidates.empty()) {
      double total = 0.0;
      for (auto k : candidates) total += s[static_cast<std::size_t>(child(k))].weight;
      const double target = referenceDraw(rng[i]) * total;
      std::size_t chosen = candidates.size() - 1;
      double sum = 0.0;
      for (std::size_t j = 0; j < candidates.size(); ++j) {
        sum += s[static_cast<std::size_t>(child(candidates[j]))].weight;
        if (target < sum) {
          chosen = j;
          break;
        }
      }
      const auto k = candidates[chosen];
      if (eval(child(k))) return pick(k);
      candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(chosen));
    }
    return false;
  };

  out.decided = !s.empty() && applicable(0) && eval(0);  // D1
  out.leaf = out.decided ? leafOf[0] : -1;

  // C1-C5: the breaches this tick's computations meet, from the declared contracts, the inputs
  // and what S2 computes (never from the kernel's call counts).
  out.breaches.assign(n, arb::ContractViolation::None);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& info = s[i];
    auto& b = out.breaches[i];
    if (info.kind == NodeKind::Behavior) {
      const auto& v = in.nodes[i];
      const bool invAsked = out.invocationComputed[i];
      const bool comAsked = out.commitmentComputed[i];
      if (info.contracts.alwaysInvocable && invAsked && !leafInvocation(v)) b = b | arb::ContractViolation::NotInvocable;  // C1
      if (info.contracts.neverCommits && comAsked && leafCommitment(v)) b = b | arb::ContractViolation::Committed;  // C2
      const bool threw = (v.fault == arb::Fault::InvocationThrows && invAsked) ||
                         (v.fault == arb::Fault::CommitmentThrows && comAsked) ||
                         (v.fault == arb::Fault::CommandThrows && out.evaluated[i]);
      if (info.contracts.noThrow && threw) b = b | arb::ContractViolation::Threw;  // C4
    } else if (info.kind == NodeKind::Cost && info.finiteCost) {
      for (auto c : info.children) {  // C5: an estimate of this tick was NaN or its estimator threw
        const auto u = static_cast<std::size_t>(c);
        if (!out.costed[u]) continue;
        const auto& leafInputs = in.nodes[static_cast<std::size_t>(leafOf[u])];
        if (leafInputs.costThrows || std::isnan(leafInputs.cost)) b = b | arb::ContractViolation::CostNotFinite;
      }
    }
  }

  // G2: the new path and state.
  std::vector<std::int32_t> newPath;
  for (std::int32_t i = out.decided ? 0 : -1; i >= 0;) {
    newPath.push_back(i);
    const auto k = out.selected[static_cast<std::size_t>(i)];
    i = (s[static_cast<std::size_t>(i)].kind == NodeKind::Behavior || k < 0)
            ? -1
            : s[static_cast<std::size_t>(i)].children[static_cast<std::size_t>(k)];
  }
  std::vector<bool> onNew(n, false);
  for (auto i : newPath) onNew[static_cast<std::size_t>(i)] = true;
  out.after = before;
  out.after.rng = rng;
  out.after.tick = before.tick + 1;
  out.after.rootInControl = out.decided;
  for (std::size_t i = 0; i < n; ++i) {
    if (!onNew[i] || s[i].kind == NodeKind::Behavior) {
      out.after.activeOption[i] = -1;
      continue;
    }
    const auto k = out.selected[i];
    const bool stays = cond.wasActive[i] && before.activeOption[i] == k;
    out.after.activeOption[i] = k;
    if (!stays) out.after.activeSince[i] = now;
  }
  // L2 (deepest first) before L1 (root first).
  const auto oldPath = controlPath(s, before);
  for (auto it = oldPath.rbegin(); it != oldPath.rend(); ++it) {
    if (!onNew[static_cast<std::size_t>(*it)]) out.events.push_back({*it, false, now});
  }
  for (auto i : newPath) {
    if (!cond.wasActive[static_cast<std::size_t>(i)]) out.events.push_back({i, true, now});
  }
  return out;
}

}  // namespace arbiter::properties
