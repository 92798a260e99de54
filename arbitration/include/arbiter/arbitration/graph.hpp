#pragma once
// Graph: runs an arbitration graph tick by tick, exactly as docs/semantics.md specifies. The
// rule ids in the comments (S1, A3, K3, ...) refer to that text; read them side by side.
//
// The graph owns the per-tick scratch (memoized conditions, commands, verdicts) and the state
// between ticks (active options, dwell clocks, generators). After construction a tick performs
// no heap allocation as long as commands are trivially copyable and nothing throws.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "arbiter/arbitration/arbitrator.hpp"
#include "arbiter/arbitration/behavior.hpp"
#include "arbiter/arbitration/cost_arbitrator.hpp"
#include "arbiter/arbitration/describe.hpp"
#include "arbiter/arbitration/random_arbitrator.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"
#include "arbiter/arbitration/verifier.hpp"

namespace arbiter::arbitration {

/// The result of one tick: a command, or "no decision" with the reason (D1-D2). Never an
/// exception: behaviors' failures are values.
template <typename Cmd>
struct Decision {
  std::optional<Cmd> command;
  std::int32_t leaf = -1;  ///< node index of the behavior whose command this is; -1 for none
  Reason reason;           ///< what was chosen, or why nothing was

  [[nodiscard]] bool decided() const noexcept { return command.has_value(); }
  explicit operator bool() const noexcept { return decided(); }
};

struct GraphOptions {
  /// Fill the decision trace every tick. Off, the trace keeps only the tick header.
  bool trace = true;
};

/// splitmix64 (Steele, Lea, Flood 2014): the random arbitrators' generator (R1). Specified
/// bit for bit in docs/semantics.md so that every back-end draws the same numbers.
constexpr std::uint64_t splitmix64(std::uint64_t& state) noexcept {
  state += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// The unit-interval number of a draw: the top 53 bits as a double in [0, 1) (R1).
constexpr double unitInterval(std::uint64_t draw) noexcept {
  return static_cast<double>(draw >> 11) * 0x1.0p-53;
}

template <typename Env, typename Cmd>
class Graph {
 public:
  using NodeType = Node<Env, Cmd>;
  using NodePtr = std::shared_ptr<NodeType>;

  /// Builds the executor over the graph below `root`. Throws std::invalid_argument when a node
  /// appears twice (or in a cycle); freezes every arbitrator's options.
  explicit Graph(NodePtr root, Verifier<Env, Cmd> verifier = acceptAll<Env, Cmd>(), GraphOptions options = {})
      : root_(std::move(root)), verifier_(std::move(verifier)), tracing_(options.trace) {
    if (!root_) throw std::invalid_argument("arbiter: Graph needs a root node");
    if (!verifier_) throw std::invalid_argument("arbiter: Graph needs a verifier (use acceptAll())");
    build();
    const auto n = slots_.size();
    scratch_.resize(n);
    persist_.resize(n);
    commands_.resize(n);
    trace_.nodes.resize(n);
    std::size_t deepest = 0;
    for (const auto& slot : slots_) deepest = std::max<std::size_t>(deepest, static_cast<std::size_t>(slot.depth) + 1);
    candidates_.resize(childIndex_.size());
    oldPath_.reserve(deepest);
    newPath_.reserve(deepest);
    initialiseState();
  }

  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  /// Runs one tick (D1): selects, notifies gain/lose control (L1-L4), returns the decision.
  Decision<Cmd> tick(const Env& env, Time now) {
    env_ = &env;
    now_ = now;
    ++tickCount_;
    for (auto& s : scratch_) s = Scratch{};
    trace_.tick = tickCount_;
    trace_.time = now;
    if (tracing_) {
      for (std::size_t i = 0; i < slots_.size(); ++i) trace_.nodes[i].clear(persist_[i].inControl);
    }

    const bool applicableRoot = applicable(0);
    const bool decided = applicableRoot && evaluate(0);
    if (!applicableRoot) fail(0, Outcome::NoDecision, "the root is not applicable");
    commit(decided);

    Decision<Cmd> decision;
    if (decided) {
      decision.leaf = scratch_[0].leaf;
      decision.command = *commands_[static_cast<std::size_t>(decision.leaf)];
      decision.reason.assign(slots_[static_cast<std::size_t>(decision.leaf)].node->name());
    } else {
      decision.reason.assign("no decision: ");
      if (tracing_) decision.reason.append(trace_.nodes[0].reason.view());
      else decision.reason.append("no option of the root is applicable and accepted");
    }
    trace_.decided = decided;
    trace_.selectedLeaf = decision.leaf;
    trace_.summary = decision.reason;
    env_ = nullptr;
    return decision;
  }

  /// Releases control (loseControl along the active path, deepest first) and returns the graph
  /// to its initial state, generators re-seeded.
  void reset(const Env& env, Time now) {
    env_ = &env;
    now_ = now;
    const bool wasTracing = std::exchange(tracing_, false);  // the last tick's trace stays as it was
    for (auto& s : scratch_) s = Scratch{};
    commit(false);
    initialiseState();
    tracing_ = wasTracing;
    env_ = nullptr;
  }

  /// The trace of the last tick (valid until the next tick).
  [[nodiscard]] const DecisionTrace& trace() const noexcept { return trace_; }
  [[nodiscard]] const GraphStructure& structure() const noexcept { return structure_; }
  [[nodiscard]] bool tracing() const noexcept { return tracing_; }
  void setTracing(bool on) noexcept { tracing_ = on; }

  [[nodiscard]] std::size_t size() const noexcept { return slots_.size(); }
  [[nodiscard]] const NodeType& node(std::int32_t index) const { return *slots_.at(static_cast<std::size_t>(index)).node; }
  /// Index of the first node (pre-order) with this name, or -1.
  [[nodiscard]] std::int32_t indexOf(std::string_view name) const noexcept {
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      if (slots_[i].node->name() == name) return static_cast<std::int32_t>(i);
    }
    return -1;
  }
  [[nodiscard]] bool inControl(std::int32_t index) const { return persist_.at(static_cast<std::size_t>(index)).inControl; }
  /// Node indices in control, root first; empty when the last tick had no decision.
  [[nodiscard]] std::vector<std::int32_t> activePath() const {
    std::vector<std::int32_t> path;
    for (std::int32_t i = persist_[0].inControl ? 0 : -1; i >= 0;) {
      path.push_back(i);
      const auto k = persist_[static_cast<std::size_t>(i)].activeChild;
      i = k >= 0 ? child(i, k) : -1;
    }
    return path;
  }

  [[nodiscard]] GraphState state() const {
    GraphState s;
    s.rootInControl = persist_[0].inControl;
    s.tick = tickCount_;
    for (const auto& p : persist_) {
      s.activeOption.push_back(p.activeChild);
      s.activeSince.push_back(p.activeSince.count());
      s.rng.push_back(p.rng);
    }
    return s;
  }

  /// Starts the next tick from `state` without any lifecycle notification (for replay and
  /// conformance checks). Throws std::invalid_argument unless the state fits this graph and
  /// satisfies the structural invariant G1. The activeSince of a node without an active option
  /// is taken as 0 (G1).
  void restore(const GraphState& state) {
    const auto n = slots_.size();
    if (state.activeOption.size() != n || state.activeSince.size() != n || state.rng.size() != n) {
      throw std::invalid_argument("arbiter: graph state has " + std::to_string(state.activeOption.size()) +
                                  " nodes, the graph " + std::to_string(n));
    }
    std::vector<bool> onPath(n, false);
    for (std::int32_t i = state.rootInControl ? 0 : -1; i >= 0;) {
      const auto& slot = slots_[static_cast<std::size_t>(i)];
      onPath[static_cast<std::size_t>(i)] = true;
      const auto k = state.activeOption[static_cast<std::size_t>(i)];
      if (slot.behavior) break;
      if (k < 0 || k >= slot.childCount) {
        throw std::invalid_argument("arbiter: graph state: arbitrator '" + slot.node->name() +
                                    "' is in control but has no valid active option (G1)");
      }
      i = child(i, k);
    }
    for (std::size_t i = 0; i < n; ++i) {
      const bool hasActive = state.activeOption[i] >= 0;
      if (hasActive && (!onPath[i] || slots_[i].behavior)) {
        throw std::invalid_argument("arbiter: graph state: node '" + slots_[i].node->name() +
                                    "' has an active option but is not an arbitrator in control (G1)");
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      persist_[i].inControl = onPath[i];
      persist_[i].activeChild = state.activeOption[i];
      // G1: only an arbitrator with an active option has a time; any other value is dropped.
      persist_[i].activeSince = Time{state.activeOption[i] >= 0 ? state.activeSince[i] : 0.0};
      persist_[i].rng = state.rng[i];
    }
    tickCount_ = state.tick;
  }

 private:
  struct Slot {
    NodeType* node = nullptr;
    Behavior<Env, Cmd>* behavior = nullptr;  // set for leaves
    NodeKind kind = NodeKind::Behavior;
    std::int32_t parent = -1;
    std::int32_t firstChild = 0;  // into childIndex_
    std::int32_t childCount = 0;
    std::int32_t depth = 0;
    OptionFlags flags;  // as an option of the parent
    double weight = 1.0;
    const CostEstimator<Env, Cmd>* estimator = nullptr;  // as an option of a cost parent
    double hysteresis = 0.0;
    Time minDwell{0.0};
    bool finiteCost = false;  // C5, cost arbitrators
  };

  // Memo of one tick (S1). Conditions: -1 not yet evaluated.
  struct Scratch {
    std::int8_t invocation = -1;
    std::int8_t commitment = -1;
    bool evaluated = false;
    bool accepted = false;
    bool onNewPath = false;
    std::int32_t selectedChild = -1;  // arbitrators: option index chosen in this tick
    std::int32_t leaf = -1;           // node index of the behavior whose command this node yields
    ContractViolation violations = ContractViolation::None;
  };

  struct Persistent {
    bool inControl = false;
    std::int32_t activeChild = -1;  // option index
    Time activeSince{0.0};
    std::uint64_t rng = 0;
  };

  // ----- construction ---------------------------------------------------------------------

  void build() {
    auto described = describeWithNodes(*root_);
    structure_ = std::move(described.structure);
    const auto n = structure_.size();
    slots_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto& info = structure_[i];
      auto* node = described.nodes[i];
      Slot& sl = slots_[i];
      sl.node = node;
      sl.kind = info.kind;
      sl.parent = info.parent;
      sl.depth = info.depth;
      sl.flags = info.flags;
      sl.weight = info.weight;
      sl.hysteresis = info.hysteresis;
      sl.minDwell = Time{info.minDwell};
      sl.finiteCost = info.finiteCost;
      sl.firstChild = static_cast<std::int32_t>(childIndex_.size());
      sl.childCount = static_cast<std::int32_t>(info.children.size());
      childIndex_.insert(childIndex_.end(), info.children.begin(), info.children.end());
      if (node->isBehavior()) {
        sl.behavior = dynamic_cast<Behavior<Env, Cmd>*>(node);
        if (!sl.behavior) throw std::invalid_argument("arbiter: node '" + node->name() + "' has kind behavior but is no Behavior");
        continue;
      }
      auto* arbitrator = dynamic_cast<Arbitrator<Env, Cmd>*>(node);
      if (!arbitrator) throw std::invalid_argument("arbiter: node '" + node->name() + "' has an arbitrator kind but is no Arbitrator");
      arbitrator->freeze();
      if (const auto* cost = dynamic_cast<const CostArbitrator<Env, Cmd>*>(node)) {
        const auto& options = cost->options();
        for (std::size_t k = 0; k < options.size(); ++k) {
          const auto& own = options[k].costEstimator;
          slots_[static_cast<std::size_t>(info.children[k])].estimator = own ? &own : &cost->defaultEstimator();
        }
      }
    }
  }

  void initialiseState() {
    tickCount_ = 0;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      persist_[i] = Persistent{};
      persist_[i].rng = structure_[i].seed;
    }
  }

  // ----- helpers --------------------------------------------------------------------------

  [[nodiscard]] std::int32_t child(std::int32_t node, std::int32_t option) const noexcept {
    return childIndex_[static_cast<std::size_t>(slots_[static_cast<std::size_t>(node)].firstChild + option)];
  }
  Scratch& scratch(std::int32_t i) noexcept { return scratch_[static_cast<std::size_t>(i)]; }
  Persistent& persist(std::int32_t i) noexcept { return persist_[static_cast<std::size_t>(i)]; }
  const Slot& slot(std::int32_t i) const noexcept { return slots_[static_cast<std::size_t>(i)]; }
  NodeRecord* record(std::int32_t i) noexcept { return tracing_ ? &trace_.nodes[static_cast<std::size_t>(i)] : nullptr; }

  void violate(std::int32_t i, ContractViolation v) noexcept {
    scratch(i).violations = scratch(i).violations | v;
    if (auto* r = record(i)) r->violations = scratch(i).violations;
  }

  // Records an exception from a call into node i (C4 monitor).
  void caught(std::int32_t i, std::string_view what) noexcept {
    if (auto* r = record(i)) r->exception.assign(what);
    if (slot(i).node->contracts().noThrow) violate(i, ContractViolation::Threw);
  }

  // Runs fn, turning any exception into a recorded failure; returns whether fn completed.
  template <typename Fn>
  bool guarded(std::int32_t i, Fn&& fn) noexcept {
    try {
      fn();
      return true;
    } catch (const std::exception& e) {
      caught(i, e.what());
    } catch (...) {
      caught(i, "unknown exception (not derived from std::exception)");
    }
    return false;
  }

  bool fail(std::int32_t i, Outcome outcome, std::string_view reason) noexcept {
    scratch(i).selectedChild = -1;
    if (auto* r = record(i)) {
      r->outcome = outcome;
      r->reason.assign(reason);
    }
    return false;
  }

  // ----- conditions (S1, A1, A2, Q1) --------------------------------------------------------

  [[nodiscard]] bool wasActive(std::int32_t i) const noexcept { return persist_[static_cast<std::size_t>(i)].inControl; }

  bool invocation(std::int32_t i) {
    auto& s = scratch(i);
    if (s.invocation >= 0) return s.invocation != 0;
    bool value = false;
    const Slot& sl = slot(i);
    if (sl.behavior) {
      const bool completed = guarded(i, [&] { value = sl.behavior->invocation(*env_, now_); });
      if (!completed) value = false;
      if (sl.node->contracts().alwaysInvocable && !value) violate(i, ContractViolation::NotInvocable);
    } else if (sl.kind == NodeKind::Sequence) {
      value = sl.childCount > 0 && invocation(child(i, 0));  // Q1
    } else {
      for (std::int32_t k = 0; k < sl.childCount && !value; ++k) value = invocation(child(i, k));  // A1
    }
    s.invocation = value ? 1 : 0;
    if (auto* r = record(i)) r->invocation = value ? Truth::True : Truth::False;
    return value;
  }

  // Only asked of nodes in control (A2): an inactive node has nothing to commit to.
  bool commitment(std::int32_t i) {
    auto& s = scratch(i);
    if (s.commitment >= 0) return s.commitment != 0;
    bool value = false;
    const Slot& sl = slot(i);
    if (sl.behavior) {
      const bool completed = guarded(i, [&] { value = sl.behavior->commitment(*env_, now_); });
      if (!completed) value = false;
      if (sl.node->contracts().neverCommits && value) violate(i, ContractViolation::Committed);
    } else {
      const auto k = persist(i).activeChild;
      if (k >= 0 && sl.kind == NodeKind::Sequence) {
        value = committed(child(i, k)) || (k + 1 < sl.childCount && invocation(child(i, k + 1)));  // Q1
      } else if (k >= 0) {
        for (std::int32_t j = 0; j < sl.childCount && !value; ++j) value = applicable(child(i, j));  // A2
      }
    }
    s.commitment = value ? 1 : 0;
    if (auto* r = record(i)) r->commitment = value ? Truth::True : Truth::False;
    return value;
  }

  // A3: active and its commitment holds.
  bool committed(std::int32_t i) { return wasActive(i) && commitment(i); }
  // A3: committed, or invocable; evaluated left to right with short-circuit (S2).
  bool applicable(std::int32_t i) { return committed(i) || invocation(i); }

  // ----- evaluation (V1-V3) --------------------------------------------------------------

  bool evaluate(std::int32_t i) {
    auto& s = scratch(i);
    if (s.evaluated) return s.accepted;
    s.evaluated = true;
    const bool accepted = slot(i).behavior ? evaluateBehavior(i) : select(i);
    scratch(i).accepted = accepted;
    return accepted;
  }

  bool evaluateBehavior(std::int32_t i) {
    const Slot& sl = slot(i);
    auto& command = commands_[static_cast<std::size_t>(i)];
    if (!guarded(i, [&] { command = sl.behavior->command(*env_, now_); })) {
      return fail(i, Outcome::CommandThrew, "command() threw");
    }
    Verdict verdict = Verdict::accept("trusted: exempt from verification");  // V2
    if (!sl.node->contracts().trusted) {
      bool threw = true;
      try {
        verdict = verifier_(*env_, *command, now_);
        threw = false;
      } catch (const std::exception& e) {
        if (auto* r = record(i)) r->exception.assign(e.what());
      } catch (...) {
        if (auto* r = record(i)) r->exception.assign("unknown exception (not derived from std::exception)");
      }
      if (threw) return fail(i, Outcome::VerifierThrew, "the verifier threw on this command");  // V3
    }
    if (auto* r = record(i)) {
      r->outcome = verdict.accepted ? Outcome::Accepted : Outcome::Rejected;
      r->reason = verdict.reason;
    }
    if (!verdict.accepted) return false;
    scratch(i).leaf = i;
    return true;
  }

  bool choose(std::int32_t i, std::int32_t option, Selection why) noexcept {
    auto& s = scratch(i);
    s.selectedChild = option;
    s.leaf = scratch(child(i, option)).leaf;
    if (auto* r = record(i)) {
      r->outcome = Outcome::Accepted;
      r->selection = why;
      r->selectedOption = option;
      r->reason.assign(toString(why));
      r->reason.append(": ");
      r->reason.append(slot(child(i, option)).node->name());
    }
    return true;
  }

  // ----- selection (A3-A5, P1, Q2-Q4, R1-R3, K1-K5) ----------------------------------------

  bool select(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.kind == NodeKind::Sequence) return selectSequence(i);
    if (sl.childCount == 0) return fail(i, Outcome::NoDecision, "no options");

    // A4: the active option is held first when it is committed and not interruptable, or (K4)
    // while a cost arbitrator's dwell time runs and it is applicable.
    const std::int32_t active = persist(i).activeChild;
    std::int32_t heldFailed = -1;
    if (active >= 0) {
      const std::int32_t c = child(i, active);
      Selection why = Selection::None;
      if (committed(c) && !slot(c).flags.interruptable()) {
        why = Selection::Held;
      } else if (sl.kind == NodeKind::Cost && sl.minDwell > Time{0.0} && now_ - persist(i).activeSince < sl.minDwell &&
                 applicable(c)) {
        why = Selection::Dwell;
      }
      if (why != Selection::None) {
        if (evaluate(c)) return choose(i, active, why);
        heldFailed = active;  // A5: falls through to the others
      }
    }

    switch (sl.kind) {
      case NodeKind::Priority: return selectPriority(i, heldFailed);
      case NodeKind::Cost: return selectCost(i, active, heldFailed);
      case NodeKind::Random: return selectRandom(i, heldFailed);
      default: return fail(i, Outcome::NoDecision, "unknown scheme");
    }
  }

  bool selectPriority(std::int32_t i, std::int32_t skip) {
    for (std::int32_t k = 0; k < slot(i).childCount; ++k) {
      if (k == skip) continue;
      const std::int32_t c = child(i, k);
      if (applicable(c) && evaluate(c)) return choose(i, k, Selection::FirstApplicable);  // P1
    }
    return fail(i, Outcome::NoDecision, "no option applicable and accepted");
  }

  bool selectCost(std::int32_t i, std::int32_t active, std::int32_t skip) {
    const Slot& sl = slot(i);
    std::int32_t best = -1;
    double bestCost = 0.0;
    for (std::int32_t k = 0; k < sl.childCount; ++k) {
      if (k == skip) continue;
      const std::int32_t c = child(i, k);
      if (!applicable(c) || !evaluate(c)) continue;  // K1
      double cost = 0.0;
      const auto& command = *commands_[static_cast<std::size_t>(scratch(c).leaf)];
      if (!guarded(c, [&] { cost = (*slot(c).estimator)(*env_, command, now_); })) {
        fail(c, Outcome::CostFailed, "the cost estimator threw");  // K2
        if (sl.finiteCost) violate(i, ContractViolation::CostNotFinite);  // C5
        continue;
      }
      if (std::isnan(cost)) {
        fail(c, Outcome::CostFailed, "the cost estimate is NaN");  // K2
        if (sl.finiteCost) violate(i, ContractViolation::CostNotFinite);  // C5
        continue;
      }
      const double effective = k == active ? cost - sl.hysteresis : cost;  // K3
      if (auto* r = record(c)) {
        r->hasCost = true;
        r->cost = cost;
        r->effectiveCost = effective;
      }
      // K3: strictly lower wins; on a tie the active option, else the earlier option, stays.
      if (best < 0 || effective < bestCost || (effective == bestCost && k == active)) {
        best = k;
        bestCost = effective;
      }
    }
    if (best < 0) return fail(i, Outcome::NoDecision, "no option applicable, accepted and costed");
    return choose(i, best, Selection::LowestCost);
  }

  bool selectRandom(std::int32_t i, std::int32_t skip) {
    const Slot& sl = slot(i);
    // Each arbitrator owns the slice of the candidate pool beside its options, so a nested
    // random arbitrator evaluated from within this loop cannot disturb it.
    std::int32_t* candidates = candidates_.data() + sl.firstChild;
    std::int32_t count = 0;
    for (std::int32_t k = 0; k < sl.childCount; ++k) {
      if (k != skip && applicable(child(i, k))) candidates[count++] = k;  // R2
    }
    while (count > 0) {
      double total = 0.0;
      for (std::int32_t n = 0; n < count; ++n) total += slot(child(i, candidates[n])).weight;
      const double target = unitInterval(splitmix64(persist(i).rng)) * total;  // R1
      std::int32_t pick = count - 1;
      double cumulative = 0.0;
      for (std::int32_t n = 0; n < count; ++n) {
        cumulative += slot(child(i, candidates[n])).weight;
        if (target < cumulative) {
          pick = n;
          break;
        }
      }
      const std::int32_t k = candidates[pick];
      if (evaluate(child(i, k))) return choose(i, k, Selection::RandomDraw);
      std::copy(candidates + pick + 1, candidates + count, candidates + pick);  // R3: drop it, draw again
      --count;
    }
    return fail(i, Outcome::NoDecision, "no option applicable and accepted");
  }

  bool selectSequence(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.childCount == 0) return fail(i, Outcome::NoDecision, "no steps");
    const std::int32_t k = persist(i).activeChild;
    if (k >= 0 && commitment(i)) {
      const std::int32_t current = child(i, k);
      if (committed(current)) {  // Q3: stay while the step's commitment holds
        if (evaluate(current)) return choose(i, k, Selection::SequenceContinue);
        return fail(i, Outcome::NoDecision, "the committed step failed: the sequence aborts (Q4)");
      }
      // Commitment of the sequence without the step's: the next step is invocable (Q1).
      if (evaluate(child(i, k + 1))) return choose(i, k + 1, Selection::SequenceAdvance);
      return fail(i, Outcome::NoDecision, "the next step failed: the sequence aborts (Q4)");
    }
    const std::int32_t first = child(i, 0);  // Q2: (re-)enter through the first step
    if (!invocation(first)) return fail(i, Outcome::NoDecision, "the first step is not invocable");
    if (evaluate(first)) return choose(i, 0, Selection::SequenceEnter);
    return fail(i, Outcome::NoDecision, "the first step failed");
  }

  // ----- state update and lifecycle (G1, L1-L4) ------------------------------------------

  void commit(bool decided) {
    oldPath_.clear();
    for (std::int32_t i = persist(0).inControl ? 0 : -1; i >= 0;) {
      oldPath_.push_back(i);
      const auto k = persist(i).activeChild;
      i = (k >= 0 && !slot(i).behavior) ? child(i, k) : -1;
    }
    newPath_.clear();
    for (std::int32_t i = decided ? 0 : -1; i >= 0;) {
      newPath_.push_back(i);
      scratch(i).onNewPath = true;
      const auto k = scratch(i).selectedChild;
      i = (k >= 0 && !slot(i).behavior) ? child(i, k) : -1;
    }
    // L2: nodes leaving control lose it, deepest first, before anyone gains it.
    for (auto it = oldPath_.rbegin(); it != oldPath_.rend(); ++it) {
      const auto i = *it;
      if (scratch(i).onNewPath) continue;
      guarded(i, [&] { slot(i).node->loseControl(*env_, now_); });
      persist(i).inControl = false;
      persist(i).activeChild = -1;
      persist(i).activeSince = Time{0.0};  // G1: no active option, no time
      if (auto* r = record(i)) r->lostControl = true;
    }
    // L1: nodes entering control gain it, root first. G1: the new active path.
    for (const auto i : newPath_) {
      auto& p = persist(i);
      if (!slot(i).behavior) {
        const auto k = scratch(i).selectedChild;
        if (!(p.inControl && p.activeChild == k)) p.activeSince = now_;  // K4's clock
        p.activeChild = k;
      }
      if (auto* r = record(i)) r->activeAfter = true;
      if (p.inControl) continue;
      p.inControl = true;
      guarded(i, [&] { slot(i).node->gainControl(*env_, now_); });
      if (auto* r = record(i)) r->gainedControl = true;
    }
  }

  NodePtr root_;
  Verifier<Env, Cmd> verifier_;
  bool tracing_;
  std::vector<Slot> slots_;
  std::vector<std::int32_t> childIndex_;
  GraphStructure structure_;
  std::vector<Scratch> scratch_;
  std::vector<Persistent> persist_;
  std::vector<std::optional<Cmd>> commands_;
  std::vector<std::int32_t> candidates_;  // random arbitrators: a slice per arbitrator, as childIndex_
  std::vector<std::int32_t> oldPath_;
  std::vector<std::int32_t> newPath_;
  DecisionTrace trace_;
  std::uint64_t tickCount_ = 0;
  const Env* env_ = nullptr;
  Time now_{0.0};
};

}  // namespace arbiter::arbitration
