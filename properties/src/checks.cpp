// The pure checks of properties.hpp: each reads a recorded run and the inputs and says whether
// its rules hold, computing every condition value from the inputs (reference.hpp), never from
// the kernel's own bookkeeping where the rule is about that bookkeeping.

#include <algorithm>
#include <cmath>
#include <sstream>

#include "arbiter/properties/properties.hpp"
#include "arbiter/properties/reference.hpp"

namespace arbiter::properties::check {

namespace {

using arb::NodeKind;
using arb::Outcome;

std::string where(const TickRecord& r, std::size_t k) {
  std::ostringstream os;
  os << "tick " << k << " (t=" << r.time << "): ";
  return os.str();
}

const arb::NodeInfo& node(const Run& run, std::int32_t i) { return run.structure[static_cast<std::size_t>(i)]; }
std::int32_t childOf(const Run& run, std::int32_t i, std::int32_t k) {
  return node(run, i).children[static_cast<std::size_t>(k)];
}
const arb::NodeRecord& rec(const TickRecord& r, std::int32_t i) { return r.trace.nodes[static_cast<std::size_t>(i)]; }
const arb::LeafInputs& input(const TickRecord& r, std::int32_t i) { return r.inputs.nodes[static_cast<std::size_t>(i)]; }
bool isLeaf(const Run& run, std::int32_t i) { return node(run, i).kind == NodeKind::Behavior; }
std::string nameOf(const Run& run, std::int32_t i) { return "'" + node(run, i).name + "'"; }

// Whether option c was accepted in the tick (A6): behaviors from the inputs; arbitrators from the
// trace (their own selection is checked where they are the arbitrator). `known` is false when
// the kernel did not evaluate an arbitrator option, so nothing is known about it.
bool accepted(const Run& run, const TickRecord& r, std::int32_t c, bool& known) {
  known = true;
  if (isLeaf(run, c)) return leafAccepted(node(run, c), input(r, c));
  const auto o = rec(r, c).outcome;
  if (o == Outcome::NotEvaluated) {
    known = false;
    return false;
  }
  return o == Outcome::Accepted || o == Outcome::CostFailed;
}

// The behavior at the end of option c's selected path in this tick (trace), -1 when none.
std::int32_t leafOfOption(const Run& run, const TickRecord& r, std::int32_t c) {
  for (std::size_t guard = 0; guard <= run.structure.size(); ++guard) {
    if (isLeaf(run, c)) return c;
    const auto k = rec(r, c).selectedOption;
    if (k < 0 || static_cast<std::size_t>(k) >= node(run, c).children.size()) return -1;
    c = childOf(run, c, k);
  }
  return -1;
}

std::int32_t selected(const TickRecord& r, std::int32_t i) {
  const auto& n = rec(r, i);
  return (n.outcome == Outcome::Accepted || n.outcome == Outcome::CostFailed) ? n.selectedOption : -1;
}

bool evaluated(const TickRecord& r, std::int32_t i) { return rec(r, i).outcome != Outcome::NotEvaluated; }

bool held(const Run& run, const Conditions& cond, std::int32_t c) {
  return cond.committed[static_cast<std::size_t>(c)] && !interruptable(run.structure, c);
}

template <typename Fn>
std::string forEachTick(const Run& run, Fn&& fn) {
  for (std::size_t k = 0; k < run.ticks.size(); ++k) {
    const auto& r = run.ticks[k];
    if (r.escaped) return where(r, k) + "an exception escaped the tick: " + r.escapedWhat;
    std::string error = fn(r);
    if (!error.empty()) return where(r, k) + error;
  }
  return {};
}

std::string pathText(const Run& run, const std::vector<std::int32_t>& path) {
  std::string out;
  for (auto i : path) out += (out.empty() ? "" : ">") + node(run, i).name;
  return out.empty() ? std::string("(none)") : out;
}

}  // namespace

std::string stateUpdate(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto& s = run.structure;
    const auto& a = r.after;
    if (a.tick != r.before.tick + 1) return "the tick counter did not advance by one (G1)";
    // Inv (G1): the root in control iff there is a path, which runs from the root to a behavior.
    const auto path = controlPath(s, a);
    if (a.rootInControl && (path.empty() || !isLeaf(run, path.back()))) {
      return "the root is in control but the active path " + pathText(run, path) + " does not end at a behavior (G1)";
    }
    std::vector<bool> on(s.size(), false);
    for (auto i : path) on[static_cast<std::size_t>(i)] = true;
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (a.activeOption[i] >= 0 && !on[i]) return "node " + nameOf(run, static_cast<std::int32_t>(i)) + " has an active option but is not in control (G1)";
      if (s[i].kind != NodeKind::Random && a.rng[i] != r.before.rng[i]) return "a generator state of a non-random node changed (G1)";
      if (a.activeOption[i] < 0 && a.activeSince[i] != 0.0) {  // G1: not in control, no time
        return "node " + nameOf(run, static_cast<std::int32_t>(i)) + " has no active option but a dwell clock (G1: since = 0)";
      }
    }
    if (r.pathAfter != path) return "Graph::activePath() " + pathText(run, r.pathAfter) + " disagrees with state() " + pathText(run, path);
    // G2: since' = since if in control before with the same option, else now.
    const auto was = inControl(s, r.before);
    for (auto i : path) {
      const auto u = static_cast<std::size_t>(i);
      if (isLeaf(run, i)) continue;
      const bool stays = was[u] && r.before.activeOption[u] == a.activeOption[u];
      const double expected = stays ? r.before.activeSince[u] : r.time;
      if (a.activeSince[u] != expected) {
        std::ostringstream os;
        os << "activeSince of " << nameOf(run, i) << " is " << a.activeSince[u] << ", G2 says " << expected;
        return os.str();
      }
    }
    return {};
  });
}

std::string snapshot(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto was = inControl(run.structure, r.before);
    for (std::size_t i = 0; i < run.structure.size(); ++i) {
      if (run.structure[i].kind != NodeKind::Behavior) continue;
      const auto& c = r.calls[i];
      const auto name = nameOf(run, static_cast<std::int32_t>(i));
      if (c.invocation > 1) return "invocation of " + name + " was called " + std::to_string(c.invocation) + " times (S1)";
      if (c.commitment > 1) return "commitment of " + name + " was called " + std::to_string(c.commitment) + " times (S1)";
      if (c.command > 1) return "command of " + name + " was called " + std::to_string(c.command) + " times (S1)";
      if (c.commitment > 0 && !was[i]) return "commitment of " + name + ", which is not in control, was asked (A2)";
    }
    return {};
  });
}

std::string exceptions(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    for (std::size_t i = 0; i < run.structure.size(); ++i) {
      if (run.structure[i].kind != NodeKind::Behavior) continue;
      const auto idx = static_cast<std::int32_t>(i);
      const auto& c = r.calls[i];
      const auto& n = rec(r, idx);
      const auto f = input(r, idx).fault;
      const bool threw = (f == arb::Fault::InvocationThrows && c.invocation > 0) ||
                         (f == arb::Fault::CommitmentThrows && c.commitment > 0) ||
                         (f == arb::Fault::CommandThrows && c.command > 0);
      if (threw && n.exception.empty()) return "the exception of " + nameOf(run, idx) + " is not in the trace (S3)";
      if (f == arb::Fault::InvocationThrows && c.invocation > 0 && n.invocation != arb::Truth::False) {
        return "the invocation of " + nameOf(run, idx) + " threw but does not count as false (S3)";
      }
      if (f == arb::Fault::CommitmentThrows && c.commitment > 0 && n.commitment != arb::Truth::False) {
        return "the commitment of " + nameOf(run, idx) + " threw but does not count as false (S3)";
      }
      if (f == arb::Fault::CommandThrows && c.command > 0 && n.outcome != Outcome::CommandThrew) {
        return "the command of " + nameOf(run, idx) + " threw but its outcome is " + std::string(arb::toString(n.outcome)) + " (S3, V1)";
      }
    }
    return {};
  });
}

std::string decisions(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    if (r.command.has_value() != r.trace.decided) return "the decision and the trace disagree on whether there is one (D1)";
    if (!r.command) {
      if (r.leaf != -1) return "no decision, but a leaf is named (D2)";
      if (r.after.rootInControl || !r.pathAfter.empty()) return "no decision, but nodes stay in control (D2, G2)";
      if (r.reason.rfind("no decision", 0) != 0) return "no decision without a reason (D2)";
      if (cond.applicable[0] && rec(r, 0).outcome == Outcome::Accepted) return "the root is applicable and accepted, but there is no decision (D1)";
      return {};
    }
    if (!cond.applicable[0]) return "a decision although the root is not applicable (D1)";
    const auto leaf = r.leaf;
    if (leaf < 0 || static_cast<std::size_t>(leaf) >= run.structure.size() || !isLeaf(run, leaf)) {
      return "the decision names no behavior (D1)";
    }
    const auto& v = input(r, leaf);
    if (!sameCommand(r.command, arb::AbstractCommand{leaf, v.accepted, v.cost})) {
      return "the command handed out is not the command of " + nameOf(run, leaf) + " (D2: no substitute commands)";
    }
    if (!leafAccepted(node(run, leaf), v)) return "the command of " + nameOf(run, leaf) + " was handed out unverified or rejected (V1, V2)";
    if (r.pathAfter.empty() || r.pathAfter.back() != leaf) return "the command's behavior does not end the new active path (D1, G2)";
    return {};
  });
}

std::string neverNoDecision(const Run& run) {
  if (!isWellFormed(run.structure)) return "the graph is not well-formed (I1 does not apply)";
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    if (!r.command) return "no decision in a well-formed graph: " + r.reason + " (I1)";
    if (!leafAccepted(node(run, r.leaf), input(r, r.leaf))) return "the command is neither verified nor trusted (I1)";
    return {};
  });
}

std::string fallbackSelected(const Run& run) {
  if (!isWellFormed(run.structure)) return "the graph is not well-formed (I2 does not apply)";
  const auto& root = run.structure[0];
  const auto fallback = root.children.back();
  const auto fallbackIndex = static_cast<std::int32_t>(root.children.size()) - 1;
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    for (std::size_t k = 0; k + 1 < root.children.size(); ++k) {
      const auto c = root.children[k];
      bool known = false;
      const bool ok = accepted(run, r, c, known);
      if (cond.applicable[static_cast<std::size_t>(c)] && (ok || !known)) return {};  // another option could win
    }
    if (selected(r, 0) != fallbackIndex || r.leaf != fallback) {
      return "every option but the fallback is not applicable or fails, yet the fallback is not selected (I2); decision: " +
             (r.command ? nameOf(run, r.leaf) : r.reason);
    }
    return {};
  });
}

std::string commitment(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      if (isLeaf(run, i) || !cond.wasActive[u] || !evaluated(r, i)) continue;
      const auto k = r.before.activeOption[u];
      if (k < 0) continue;
      const auto c = childOf(run, i, k);
      if (!held(run, cond, c)) continue;
      bool known = false;
      const bool ok = accepted(run, r, c, known);
      if (!known) return "the committed, non-interruptable active option " + nameOf(run, c) + " of " + nameOf(run, i) + " was not evaluated (I3, A4)";
      if (ok && selected(r, i) != k) {
        return nameOf(run, i) + " did not keep its committed, non-interruptable, accepted option " + nameOf(run, c) +
               " (selected option " + std::to_string(selected(r, i)) + ") (I3)";
      }
    }
    return {};
  });
}

std::string applicability(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    if (r.command && !cond.applicable[0]) return "the root is selected although not applicable (I4)";
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      if (isLeaf(run, i)) continue;
      const auto k = selected(r, i);
      if (k < 0) continue;
      if (static_cast<std::size_t>(k) >= node(run, i).children.size()) return nameOf(run, i) + " selected an option it does not have";
      const auto c = childOf(run, i, k);
      if (!cond.applicable[static_cast<std::size_t>(c)]) {
        return nameOf(run, i) + " selected " + nameOf(run, c) + ", which is neither invocable nor committed (I4, A3)";
      }
      if (node(run, i).kind == NodeKind::Sequence && !(cond.wasActive[u] && cond.com[u])) {
        if (k != 0 || !cond.inv[static_cast<std::size_t>(c)]) {
          return "sequence " + nameOf(run, i) + " was entered through step " + std::to_string(k) + ", not an invocable first step (I4, Q2)";
        }
      }
    }
    return {};
  });
}

std::string priorityOrder(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      const auto& n = run.structure[u];
      if (n.kind != NodeKind::Priority || !evaluated(r, i)) continue;
      const auto m = static_cast<std::int32_t>(n.children.size());
      const auto active = cond.wasActive[u] ? r.before.activeOption[u] : -1;
      std::int32_t heldFailed = -1;
      std::int32_t expected = -1;
      bool known = true;
      if (active >= 0 && held(run, cond, childOf(run, i, active))) {
        if (accepted(run, r, childOf(run, i, active), known)) expected = active;
        else heldFailed = active;
        if (!known) return "the held option of " + nameOf(run, i) + " was not evaluated (A4)";
      }
      for (std::int32_t k = 0; expected < 0 && k < m; ++k) {
        const auto c = childOf(run, i, k);
        if (k == heldFailed || !cond.applicable[static_cast<std::size_t>(c)]) continue;
        const bool ok = accepted(run, r, c, known);
        if (!known) return "priority " + nameOf(run, i) + " skipped its applicable option " + nameOf(run, c) + " (P1)";
        if (ok) expected = k;
      }
      if (selected(r, i) != expected) {
        return "priority " + nameOf(run, i) + " selected option " + std::to_string(selected(r, i)) + ", P1 (after A4/A5) says " +
               std::to_string(expected) + " (I5)";
      }
    }
    return {};
  });
}

std::string sequenceProgress(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      const auto& n = run.structure[u];
      if (n.kind != NodeKind::Sequence || !evaluated(r, i)) continue;
      const auto m = static_cast<std::int32_t>(n.children.size());
      std::int32_t expected = -1;
      std::int32_t target = 0;
      const auto k = r.before.activeOption[u];
      const bool committedSeq = cond.wasActive[u] && cond.com[u];
      if (m == 0) {
        target = -1;
      } else if (committedSeq) {
        target = cond.committed[static_cast<std::size_t>(childOf(run, i, k))] ? k : k + 1;  // Q3
      } else if (!cond.inv[static_cast<std::size_t>(childOf(run, i, 0))]) {
        target = -1;  // Q2: cannot enter
      }
      if (target >= 0) {
        bool known = true;
        const bool ok = accepted(run, r, childOf(run, i, target), known);
        if (!known) return "sequence " + nameOf(run, i) + " did not evaluate step " + std::to_string(target) + " (Q2, Q3)";
        expected = ok ? target : -1;  // Q4: no other step is tried
      }
      if (selected(r, i) != expected) {
        std::string context = committedSeq ? "committed at step " + std::to_string(k) : std::string("not committed (entry)");
        return "sequence " + nameOf(run, i) + " (" + context + ") selected step " + std::to_string(selected(r, i)) +
               ", Q2-Q4 say " + std::to_string(expected) + " (I5)";
      }
    }
    return {};
  });
}

std::string costOrder(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      const auto& n = run.structure[u];
      if (n.kind != NodeKind::Cost || !evaluated(r, i)) continue;
      const auto m = static_cast<std::int32_t>(n.children.size());
      const auto active = cond.wasActive[u] ? r.before.activeOption[u] : -1;
      std::int32_t heldFailed = -1;
      std::int32_t expected = -1;
      bool known = true;
      if (active >= 0) {
        const auto c = childOf(run, i, active);
        const bool dwell = n.minDwell > 0.0 && r.time - r.before.activeSince[u] < n.minDwell &&  // K4
                           cond.applicable[static_cast<std::size_t>(c)];
        if (held(run, cond, c) || dwell) {
          if (accepted(run, r, c, known)) expected = active;
          else heldFailed = active;
          if (!known) return "the held (or dwelling) option of " + nameOf(run, i) + " was not evaluated (A4, K4)";
        }
      }
      double best = 0.0;
      if (expected < 0) {
        std::int32_t choice = -1;
        for (std::int32_t k = 0; k < m; ++k) {
          const auto c = childOf(run, i, k);
          if (k == heldFailed || !cond.applicable[static_cast<std::size_t>(c)]) continue;
          const bool ok = accepted(run, r, c, known);
          if (!known) return "cost " + nameOf(run, i) + " did not evaluate its applicable option " + nameOf(run, c) + " (K1)";
          if (!ok) continue;
          const auto leaf = leafOfOption(run, r, c);
          if (leaf < 0) return "cost " + nameOf(run, i) + ": the accepted option " + nameOf(run, c) + " ends at no behavior";
          const double cost = input(r, leaf).cost;
          if (std::isnan(cost) || input(r, leaf).costThrows) continue;  // K2
          const double effective = k == active ? cost - n.hysteresis : cost;  // K3
          if (choice < 0 || effective < best || (effective == best && k == active)) {
            choice = k;
            best = effective;
          }
        }
        expected = choice;
      }
      if (selected(r, i) != expected) {
        return "cost " + nameOf(run, i) + " selected option " + std::to_string(selected(r, i)) + ", K1-K4 say " +
               std::to_string(expected) + " (I5)";
      }
    }
    return {};
  });
}

std::string randomDraws(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto cond = conditions(run.structure, r.before, r.inputs);
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      const auto& n = run.structure[u];
      if (n.kind != NodeKind::Random) continue;
      std::uint64_t rng = r.before.rng[u];
      std::int32_t expected = -1;
      if (evaluated(r, i)) {
        const auto m = static_cast<std::int32_t>(n.children.size());
        const auto active = cond.wasActive[u] ? r.before.activeOption[u] : -1;
        std::int32_t heldFailed = -1;
        bool known = true;
        if (active >= 0 && held(run, cond, childOf(run, i, active))) {
          if (accepted(run, r, childOf(run, i, active), known)) expected = active;
          else heldFailed = active;
          if (!known) return "the held option of " + nameOf(run, i) + " was not evaluated (A4)";
        }
        std::vector<std::int32_t> candidates;
        for (std::int32_t k = 0; expected < 0 && k < m; ++k) {
          if (k != heldFailed && cond.applicable[static_cast<std::size_t>(childOf(run, i, k))]) candidates.push_back(k);
        }
        while (expected < 0 && !candidates.empty()) {  // R2-R3
          double total = 0.0;
          for (auto k : candidates) total += node(run, childOf(run, i, k)).weight;
          const double target = referenceDraw(rng) * total;
          std::size_t pick = candidates.size() - 1;
          double sum = 0.0;
          for (std::size_t j = 0; j < candidates.size(); ++j) {
            sum += node(run, childOf(run, i, candidates[j])).weight;
            if (target < sum) {
              pick = j;
              break;
            }
          }
          const auto c = childOf(run, i, candidates[pick]);
          const bool ok = accepted(run, r, c, known);
          if (!known) return "random " + nameOf(run, i) + " drew " + nameOf(run, c) + " but did not evaluate it (R2, R3)";
          if (ok) expected = candidates[pick];
          else candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
        }
      }
      if (selected(r, i) != expected) {
        return "random " + nameOf(run, i) + " selected option " + std::to_string(selected(r, i)) + ", the draws of R1-R3 say " +
               std::to_string(expected) + " (I5)";
      }
      if (r.after.rng[u] != rng) return "the generator state of " + nameOf(run, i) + " after the tick is not the one of R1's draws (I5)";
    }
    return {};
  });
}

std::string lifecycle(const Run& run) {
  const auto n = run.structure.size();
  std::vector<bool> inCtl(n, false);
  if (!run.ticks.empty()) inCtl = inControl(run.structure, run.ticks.front().before);
  for (std::size_t t = 0; t < run.ticks.size(); ++t) {
    const auto& r = run.ticks[t];
    if (r.escaped) return where(r, t) + "an exception escaped the tick: " + r.escapedWhat;
    const auto before = inControl(run.structure, r.before);
    std::vector<bool> after(n, false);
    for (auto i : r.pathAfter) after[static_cast<std::size_t>(i)] = true;
    bool gainSeen = false;
    std::vector<int> notified(n, 0);
    for (const auto& e : r.events) {
      const auto u = static_cast<std::size_t>(e.node);
      const auto name = nameOf(run, e.node);
      if (e.time != r.time) return where(r, t) + "a notification carries the wrong time (L1, L2)";
      if (++notified[u] > 1) return where(r, t) + name + " was notified twice in one tick (L1-L3)";
      const auto parent = run.structure[u].parent;
      if (e.gained) {
        gainSeen = true;
        if (parent >= 0 && !inCtl[static_cast<std::size_t>(parent)]) {
          return where(r, t) + name + " gained control before its parent (L1: root first)";
        }
        if (inCtl[u]) return where(r, t) + name + " gained control twice without losing it in between (I6)";
        if (!after[u]) return where(r, t) + name + " gained control but is not on the new active path (L1, I6)";
        inCtl[u] = true;
      } else {
        if (gainSeen) return where(r, t) + name + " lost control after another node gained it (L2: losses first)";
        if (!inCtl[u]) return where(r, t) + name + " lost control without having it (I6)";
        if (parent >= 0 && before[static_cast<std::size_t>(parent)] && !inCtl[static_cast<std::size_t>(parent)]) {
          return where(r, t) + name + " lost control after its parent (L2: deepest first)";
        }
        if (after[u]) return where(r, t) + name + " lost control but stays on the active path (L3)";
        inCtl[u] = false;
      }
    }
    for (std::size_t u = 0; u < n; ++u) {
      const auto i = static_cast<std::int32_t>(u);
      const auto& x = rec(r, i);
      if (x.gainedControl != (!before[u] && after[u]) || x.lostControl != (before[u] && !after[u])) {
        return where(r, t) + "the trace's gain/lose marks of " + nameOf(run, i) + " do not match the change of control (L1-L3)";
      }
      if (inCtl[u] != after[u]) {
        return where(r, t) + nameOf(run, i) + (after[u] ? " is in control without having gained it" : " left control without losing it") + " (I6)";
      }
    }
    if (r.command && (r.leaf < 0 || !after[static_cast<std::size_t>(r.leaf)])) {
      return where(r, t) + "the command handed out is not from a behavior in control after the tick (I6)";
    }
  }
  return {};
}

std::string contractMonitors(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      const auto i = static_cast<std::int32_t>(u);
      const auto& n = run.structure[u];
      auto expected = arb::ContractViolation::None;
      if (n.kind == NodeKind::Behavior) {
        const auto& c = r.calls[u];
        const auto& v = input(r, i);
        if (n.contracts.alwaysInvocable && c.invocation > 0 && !leafInvocation(v)) {
          expected = expected | arb::ContractViolation::NotInvocable;  // C1
        }
        if (n.contracts.neverCommits && c.commitment > 0 && leafCommitment(v)) {
          expected = expected | arb::ContractViolation::Committed;  // C2
        }
        const bool threw = (v.fault == arb::Fault::InvocationThrows && c.invocation > 0) ||
                           (v.fault == arb::Fault::CommitmentThrows && c.commitment > 0) ||
                           (v.fault == arb::Fault::CommandThrows && c.command > 0);
        if (n.contracts.noThrow && threw) expected = expected | arb::ContractViolation::Threw;  // C4
      }
      const auto got = rec(r, i).violations;
      if (got != expected) {
        std::ostringstream os;
        os << "the contract monitors of " << nameOf(run, i) << " recorded breaches 0x" << std::hex
           << static_cast<int>(got) << ", the declared contracts and the calls give 0x" << static_cast<int>(expected)
           << " (C1-C4)";
        return os.str();
      }
    }
    return {};
  });
}

namespace {

// S2, V1, V2, K1: what the kernel computed in a tick (the conditions in its trace, the calls into
// behaviors, verifier and estimators) is exactly what the reference's lazy reading computes.
std::string computedAsReference(const Run& run, const TickRecord& r, const ReferenceTick& ref) {
  const auto expect = [](bool computed, bool value) {
    return computed ? (value ? arb::Truth::True : arb::Truth::False) : arb::Truth::NotEvaluated;
  };
  const auto cond = conditions(run.structure, r.before, r.inputs);
  const auto text = [](arb::Truth t) {
    return std::string(t == arb::Truth::NotEvaluated ? "not evaluated" : t == arb::Truth::True ? "true" : "false");
  };
  for (std::size_t u = 0; u < run.structure.size() && u < r.trace.nodes.size(); ++u) {
    const auto node = static_cast<std::int32_t>(u);
    const auto& rec = r.trace.nodes[u];
    const auto inv = expect(ref.invocationComputed[u], cond.inv[u]);
    if (rec.invocation != inv) {
      return "the invocation of " + nameOf(run, node) + " is " + text(rec.invocation) + " in the trace, S2 computes " + text(inv);
    }
    const auto com = expect(ref.commitmentComputed[u], cond.com[u]);
    if (rec.commitment != com) {
      return "the commitment of " + nameOf(run, node) + " is " + text(rec.commitment) + " in the trace, S2 computes " + text(com);
    }
    const auto& calls = r.calls[u];
    if (isLeaf(run, node)) {
      if (calls.invocation != (ref.invocationComputed[u] ? 1 : 0) || calls.commitment != (ref.commitmentComputed[u] ? 1 : 0)) {
        return "behavior " + nameOf(run, node) + " was asked invocation " + std::to_string(calls.invocation) +
               "x and commitment " + std::to_string(calls.commitment) + "x, S1/S2 say " +
               std::to_string(ref.invocationComputed[u] ? 1 : 0) + "x and " + std::to_string(ref.commitmentComputed[u] ? 1 : 0) + "x";
      }
      if (calls.command != (ref.evaluated[u] ? 1 : 0)) {
        return "the command of " + nameOf(run, node) + " was computed " + std::to_string(calls.command) + "x, V1/S1 say " +
               std::to_string(ref.evaluated[u] ? 1 : 0) + "x";
      }
      if (calls.verify != (ref.verified[u] ? 1 : 0)) {
        return "the verifier was called " + std::to_string(calls.verify) + "x on the command of " + nameOf(run, node) +
               ", V1/V2 say " + std::to_string(ref.verified[u] ? 1 : 0) + "x";
      }
    }
    if (calls.estimate != (ref.costed[u] ? 1 : 0)) {
      return "the cost estimator of option " + nameOf(run, node) + " was called " + std::to_string(calls.estimate) +
             "x, K1/S1 say " + std::to_string(ref.costed[u] ? 1 : 0) + "x";
    }
    if (rec.violations != ref.breaches[u]) {  // C1-C5, derived from the reference, not the kernel's counts
      std::ostringstream os;
      os << "the trace records breaches 0x" << std::hex << static_cast<int>(rec.violations) << " for " << nameOf(run, node)
         << ", the declared contracts and what S2 computes give 0x" << static_cast<int>(ref.breaches[u]) << " (C1-C5)";
      return os.str();
    }
  }
  return {};
}

}  // namespace

std::string conformance(const Run& run) {
  return forEachTick(run, [&](const TickRecord& r) -> std::string {
    const auto ref = referenceTick(run.structure, r.before, r.inputs, r.time);
    if (ref.decided != r.command.has_value() || ref.leaf != r.leaf) {
      return "the kernel decided " + (r.command ? nameOf(run, r.leaf) : std::string("nothing")) + ", the reference model " +
             (ref.decided ? nameOf(run, ref.leaf) : std::string("nothing"));
    }
    if (!sameDefinedState(ref.after, r.after)) return "the state after the tick differs from the reference model's (G2)";
    if (ref.events != r.events) return "the lifecycle notifications differ from the reference model's (L1-L3)";
    if (auto why = computedAsReference(run, r, ref); !why.empty()) return why;
    for (std::size_t u = 0; u < run.structure.size(); ++u) {
      if (isLeaf(run, static_cast<std::int32_t>(u)) || !ref.evaluated[u]) continue;
      if (ref.accepted[u] != (selected(r, static_cast<std::int32_t>(u)) >= 0) ||
          (ref.accepted[u] && ref.selected[u] != selected(r, static_cast<std::int32_t>(u)))) {
        return "arbitrator " + nameOf(run, static_cast<std::int32_t>(u)) + " selected option " +
               std::to_string(selected(r, static_cast<std::int32_t>(u))) + ", the reference model " +
               std::to_string(ref.accepted[u] ? ref.selected[u] : -1);
      }
    }
    return {};
  });
}

}  // namespace arbiter::properties::check
