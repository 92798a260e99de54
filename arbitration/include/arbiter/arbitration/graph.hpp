#pragma once
// Graph: runs an arbitration graph tick by tick, exactly as docs/semantics.md specifies. The
// rule ids in the comments (S1, A3, K3, ...) refer to that text; read them side by side.
//
// The graph owns the per-tick scratch (memoized conditions, commands, verdicts) and the state
// between ticks (active options, dwell clocks, generators). After construction a tick performs
// no heap allocation as long as commands are trivially copyable and nothing throws.
//
// What a tick costs follows what it touches, not the graph's size: memo entries carry the
// tick's epoch and are reset on first use, the active path is kept between ticks and only its
// changed tail is walked, and the trace clears only the records the previous traced tick wrote.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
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

// The memo hits of the hot path are inlined into their callers, the computations behind them
// kept out of line (GCC and Clang; other compilers decide themselves).
#if defined(__GNUC__)
#define ARBITER_HOT_INLINE [[gnu::always_inline]] inline
#define ARBITER_OUT_OF_LINE [[gnu::noinline]]
#else
#define ARBITER_HOT_INLINE inline
#define ARBITER_OUT_OF_LINE
#endif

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
    commands_.resize(n);
    trace_.nodes.resize(n);
    std::size_t deepest = 0;
    for (const auto& info : structure_) deepest = std::max<std::size_t>(deepest, static_cast<std::size_t>(info.depth) + 1);
    candidates_.resize(childIndex_.size());
    path_.assign(deepest, -1);
    dirty_.assign(n, -1);
    initialiseState();
  }

  Graph(const Graph&) = delete;
  Graph& operator=(const Graph&) = delete;

  /// Runs one tick (D1): selects, notifies gain/lose control (L1-L4), returns the decision.
  Decision<Cmd> tick(const Env& env, Time now) {
    env_ = &env;
    now_ = now;
    ++tickCount_;
    newEpoch();  // S1: last tick's memo entries are stale from here on
    trace_.tick = tickCount_;
    trace_.time = now;
    if (tracing_) {
      // Only the records the last traced tick wrote need clearing; the others are clear. Then
      // the nodes in control are noted first.
      NodeRecord* records = trace_.nodes.data();
      for (std::size_t k = 0; k < dirtyCount_; ++k) records[static_cast<std::size_t>(dirty_[k])].clear(false);
      for (std::size_t d = 0; d < pathLength_; ++d) {
        const auto i = path_[d];
        auto& r = records[static_cast<std::size_t>(i)];
        r.activeBefore = true;
        r.activeAfter = true;  // until commit() finds that it loses control
        slot(i).tracedAt = epoch_;
        dirty_[d] = i;
      }
      dirtyCount_ = pathLength_;
    }

    const bool decided = tracing_ ? decide<true>() : decide<false>();

    env_ = nullptr;
    trace_.decided = decided;
    if (decided) {
      const auto leaf = slots_[0].leaf;
      const auto at = static_cast<std::size_t>(leaf);
      trace_.selectedLeaf = leaf;
      trace_.summary = names_[at];
      return Decision<Cmd>{commands_[at], leaf, names_[at]};
    }
    Decision<Cmd> decision;
    decision.reason.assign("no decision: ");
    if (tracing_) decision.reason.append(trace_.nodes[0].reason.view());
    else decision.reason.append("no option of the root is applicable and accepted");
    trace_.selectedLeaf = -1;
    trace_.summary = decision.reason;
    return decision;
  }

  /// Releases control (loseControl along the active path, deepest first) and returns the graph
  /// to its initial state, generators re-seeded.
  void reset(const Env& env, Time now) {
    env_ = &env;
    now_ = now;
    const bool wasTracing = std::exchange(tracing_, false);  // the last tick's trace stays as it was
    newEpoch();
    commit<false>(false);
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
  [[nodiscard]] bool inControl(std::int32_t index) const { return slots_.at(static_cast<std::size_t>(index)).inControl; }
  /// Node indices in control, root first; empty when the last tick had no decision.
  [[nodiscard]] std::vector<std::int32_t> activePath() const {
    return std::vector<std::int32_t>(path_.begin(), path_.begin() + static_cast<std::ptrdiff_t>(pathLength_));
  }

  [[nodiscard]] GraphState state() const {
    GraphState s;
    s.rootInControl = slots_[0].inControl;
    s.tick = tickCount_;
    for (const auto& p : slots_) {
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
      slots_[i].inControl = onPath[i];
      slots_[i].activeChild = state.activeOption[i];
      // G1: only an arbitrator with an active option has a time; any other value is dropped.
      slots_[i].activeSince = Time{state.activeOption[i] >= 0 ? state.activeSince[i] : 0.0};
      slots_[i].rng = state.rng[i];
    }
    rebuildPath();
    tickCount_ = state.tick;
  }

 private:
  // Everything the kernel keeps of one node, in one place: a tick that touches a node finds its
  // structure, this tick's memo and its state together. Hot fields first.
  struct alignas(64) Slot {  // 128 bytes: an index becomes an address with one shift
    // Structure, fixed at construction.
    Behavior<Env, Cmd>* behavior = nullptr;  // set for leaves
    const std::int32_t* children = nullptr;   // node indices of the options (into childIndex_)
    NodeType* node = nullptr;
    std::int32_t childCount = 0;
    NodeKind kind = NodeKind::Behavior;
    OptionFlags flags;  // as an option of the parent
    Contracts contracts;

    // Memo of this tick (S1). Each value carries the epoch of the tick that computed it and
    // counts only in that tick, so a new tick needs no clearing.
    std::uint32_t invocationAt = 0;  // epoch in which `invocation` was computed
    std::uint32_t commitmentAt = 0;  // epoch in which `commitment` was computed
    std::uint32_t evaluatedAt = 0;   // epoch in which the evaluation ran; `accepted` belongs to it
    std::uint32_t tracedAt = 0;      // epoch in which the trace record was noted as written (dirty_)
    bool invocation = false;
    bool commitment = false;
    bool accepted = false;

    // State between ticks (G1).
    bool inControl = false;

    std::int32_t selectedChild = -1;  // arbitrators: option index chosen in this tick (-1 for behaviors)
    std::int32_t leaf = -1;           // node index of the behavior whose command this node yields (accepted nodes)

    std::int32_t activeChild = -1;  // option index
    std::int32_t choiceReasons = 0;  // into choiceReasons_: the trace reasons of the parent selecting this node
    Time activeSince{0.0};
    std::uint64_t rng = 0;

    // Structure, read by some schemes only.
    double weight = 1.0;
    const CostEstimator<Env, Cmd>* estimator = nullptr;  // as an option of a cost parent
    double hysteresis = 0.0;
    Time minDwell{0.0};
    bool finiteCost = false;  // C5, cost arbitrators
  };

  // ----- construction ---------------------------------------------------------------------

  void build() {
    auto described = describeWithNodes(*root_);
    structure_ = std::move(described.structure);
    const auto n = structure_.size();
    slots_.resize(n);
    std::vector<std::size_t> firstChild(n, 0);  // into childIndex_
    for (std::size_t i = 0; i < n; ++i) {
      const auto& info = structure_[i];
      auto* node = described.nodes[i];
      Slot& sl = slots_[i];
      sl.node = node;
      sl.contracts = node->contracts();
      sl.kind = info.kind;
      sl.flags = info.flags;
      sl.weight = info.weight;
      sl.hysteresis = info.hysteresis;
      sl.minDwell = Time{info.minDwell};
      sl.finiteCost = info.finiteCost;
      firstChild[i] = childIndex_.size();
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
    // childIndex_ no longer grows: the slots can point into it.
    for (std::size_t i = 0; i < n; ++i) {
      auto& sl = slots_[i];
      sl.children = childIndex_.data() + firstChild[i];
      if (sl.behavior) sl.leaf = static_cast<std::int32_t>(i);  // a behavior's command is its own
    }
    names_.resize(n);
    for (std::size_t i = 0; i < n; ++i) names_[i].assign(slots_[i].node->name());
    // "<why>: <option>" for every selection the parent's scheme can make (traceChoice).
    choiceReasons_.clear();
    for (std::size_t i = 1; i < n; ++i) {
      const auto parentKind = structure_[static_cast<std::size_t>(structure_[i].parent)].kind;
      slots_[i].choiceReasons = static_cast<std::int32_t>(choiceReasons_.size());
      for (const Selection why : choicesOf(parentKind)) {
        if (why == Selection::None) continue;
        Reason& reason = choiceReasons_.emplace_back(toString(why));
        reason.append(": ");
        reason.append(names_[i].view());
      }
    }
  }

  void initialiseState() {
    tickCount_ = 0;
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      auto& sl = slots_[i];
      sl.inControl = false;
      sl.activeChild = -1;
      sl.activeSince = Time{0.0};
      sl.rng = structure_[i].seed;
    }
    pathLength_ = 0;
  }

  // The path in control (G1), root first, from the persistent state.
  void rebuildPath() {
    pathLength_ = 0;
    for (std::int32_t i = slots_[0].inControl ? 0 : -1; i >= 0;) {
      path_[pathLength_++] = i;
      const auto k = slot(i).activeChild;
      i = (k >= 0 && !slot(i).behavior) ? child(i, k) : -1;
    }
  }

  // Starts a new memo generation (S1). On the rare wrap-around every entry is made stale
  // explicitly, so a value of 2^32 ticks ago can never pass for a current one.
  void newEpoch() noexcept {
    if (++epoch_ == 0) {
      for (auto& sl : slots_) sl.invocationAt = sl.commitmentAt = sl.evaluatedAt = sl.tracedAt = 0;
      epoch_ = 1;
    }
  }

  // The selections each scheme makes (its Selection values, in order), and where a selection's
  // reason sits among an option's choiceReasons_.
  static constexpr std::array<Selection, 3> choicesOf(NodeKind scheme) noexcept {
    switch (scheme) {
      case NodeKind::Priority: return {Selection::Held, Selection::FirstApplicable, Selection::None};
      case NodeKind::Cost: return {Selection::Held, Selection::Dwell, Selection::LowestCost};
      case NodeKind::Random: return {Selection::Held, Selection::RandomDraw, Selection::None};
      case NodeKind::Sequence: return {Selection::SequenceEnter, Selection::SequenceContinue, Selection::SequenceAdvance};
      case NodeKind::Behavior: break;
    }
    return {Selection::None, Selection::None, Selection::None};
  }
  static std::int32_t choiceOffset(NodeKind scheme, Selection why) noexcept {
    static constexpr auto table = [] {
      std::array<std::array<std::int8_t, std::size(kSelectionText)>, 5> offsets{};  // 0 where unreachable
      for (std::size_t kind = 0; kind < offsets.size(); ++kind) {
        const auto choices = choicesOf(static_cast<NodeKind>(kind));
        for (std::size_t k = 0; k < choices.size(); ++k) {
          offsets[kind][static_cast<std::size_t>(choices[k])] = static_cast<std::int8_t>(k);
        }
      }
      return offsets;
    }();
    return table[static_cast<std::size_t>(scheme)][static_cast<std::size_t>(why)];
  }

  // D1: the root as an option of a virtual parent, then G2 and L1-L2. Instantiated once with the
  // trace and once without, so that a tick without trace carries none of its bookkeeping.
  template <bool Traced>
  bool decide() {
    const bool applicableRoot = applicable<Traced>(0);
    const bool decided = applicableRoot && evaluate<Traced>(0);
    if (!applicableRoot) fail<Traced>(0, Outcome::NoDecision, "the root is not applicable");
    commit<Traced>(decided);
    return decided;
  }

  // ----- helpers --------------------------------------------------------------------------

  [[nodiscard]] std::int32_t child(std::int32_t node, std::int32_t option) const noexcept {
    return slots_[static_cast<std::size_t>(node)].children[option];
  }
  Slot& slot(std::int32_t i) noexcept { return slots_[static_cast<std::size_t>(i)]; }
  const Slot& slot(std::int32_t i) const noexcept { return slots_[static_cast<std::size_t>(i)]; }
  // The trace record of node i, or null with the trace off. The first write in a tick notes
  // the record, so that the next traced tick clears exactly the records written.
  template <bool Traced>
  NodeRecord* record(std::int32_t i) noexcept {
    if constexpr (!Traced) {
      return nullptr;
    } else {
      auto& sl = slot(i);
      if (sl.tracedAt != epoch_) {
        sl.tracedAt = epoch_;
        dirty_[dirtyCount_++] = i;
      }
      return &trace_.nodes[static_cast<std::size_t>(i)];
    }
  }

  template <bool Traced>
  void violate(std::int32_t i, ContractViolation v) noexcept {
    if (auto* r = record<Traced>(i)) r->violations = r->violations | v;
  }

  // Records an exception from a call into node i (C4 monitor).
  template <bool Traced>
  void caught(std::int32_t i, std::string_view what) noexcept {
    if (auto* r = record<Traced>(i)) r->exception.assign(what);
    if (slot(i).contracts.noThrow) violate<Traced>(i, ContractViolation::Threw);
  }

  // Runs fn, turning any exception into a recorded failure; returns whether fn completed.
  template <bool Traced, typename Fn>
  bool guarded(std::int32_t i, Fn&& fn) noexcept {
    try {
      fn();
      return true;
    } catch (const std::exception& e) {
      caught<Traced>(i, e.what());
    } catch (...) {
      caught<Traced>(i, "unknown exception (not derived from std::exception)");
    }
    return false;
  }

  template <bool Traced>
  bool fail(std::int32_t i, Outcome outcome, std::string_view reason) noexcept {
    slot(i).selectedChild = -1;
    if (auto* r = record<Traced>(i)) {
      r->outcome = outcome;
      r->reason.assign(reason);
    }
    return false;
  }

  // ----- conditions (S1, A1, A2, Q1) --------------------------------------------------------

  [[nodiscard]] bool wasActive(std::int32_t i) const noexcept { return slot(i).inControl; }

  // Each condition is remembered for the rest of the tick (S1). Behaviors and arbitrators take
  // separate paths so that the frequent memo hit stays small enough to inline.
  template <bool Traced>
  ARBITER_HOT_INLINE bool invocation(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.invocationAt == epoch_) return sl.invocation;
    return sl.behavior ? behaviorInvocation<Traced>(i) : arbitratorInvocation<Traced>(i);
  }

  template <bool Traced>
  ARBITER_OUT_OF_LINE bool behaviorInvocation(std::int32_t i) {
    const Slot& sl = slot(i);
    bool value = false;
    const bool completed = guarded<Traced>(i, [&] { value = sl.behavior->invocation(*env_, now_); });
    if (!completed) value = false;
    if (sl.contracts.alwaysInvocable && !value) violate<Traced>(i, ContractViolation::NotInvocable);
    return rememberInvocation<Traced>(i, value);
  }

  template <bool Traced>
  ARBITER_OUT_OF_LINE bool arbitratorInvocation(std::int32_t i) {
    const Slot& sl = slot(i);
    bool value = false;
    if (sl.kind == NodeKind::Sequence) {
      value = sl.childCount > 0 && invocation<Traced>(sl.children[0]);  // Q1
    } else {
      for (std::int32_t k = 0; k < sl.childCount && !value; ++k) value = invocation<Traced>(sl.children[k]);  // A1
    }
    return rememberInvocation<Traced>(i, value);
  }

  template <bool Traced>
  bool rememberInvocation(std::int32_t i, bool value) noexcept {
    auto& sl = slot(i);
    sl.invocationAt = epoch_;
    sl.invocation = value;
    if constexpr (Traced) record<Traced>(i)->invocation = value ? Truth::True : Truth::False;
    return value;
  }

  // Only asked of nodes in control (A2): an inactive node has nothing to commit to.
  template <bool Traced>
  ARBITER_HOT_INLINE bool commitment(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.commitmentAt == epoch_) return sl.commitment;
    return sl.behavior ? behaviorCommitment<Traced>(i) : arbitratorCommitment<Traced>(i);
  }

  template <bool Traced>
  ARBITER_OUT_OF_LINE bool behaviorCommitment(std::int32_t i) {
    const Slot& sl = slot(i);
    bool value = false;
    const bool completed = guarded<Traced>(i, [&] { value = sl.behavior->commitment(*env_, now_); });
    if (!completed) value = false;
    if (sl.contracts.neverCommits && value) violate<Traced>(i, ContractViolation::Committed);
    return rememberCommitment<Traced>(i, value);
  }

  template <bool Traced>
  ARBITER_OUT_OF_LINE bool arbitratorCommitment(std::int32_t i) {
    const Slot& sl = slot(i);
    bool value = false;
    const auto k = sl.activeChild;
    if (k >= 0 && sl.kind == NodeKind::Sequence) {
      value = committed<Traced>(sl.children[k]) || (k + 1 < sl.childCount && invocation<Traced>(sl.children[k + 1]));  // Q1
    } else if (k >= 0) {
      for (std::int32_t j = 0; j < sl.childCount && !value; ++j) value = applicable<Traced>(sl.children[j]);  // A2
    }
    return rememberCommitment<Traced>(i, value);
  }

  template <bool Traced>
  bool rememberCommitment(std::int32_t i, bool value) noexcept {
    auto& sl = slot(i);
    sl.commitmentAt = epoch_;
    sl.commitment = value;
    if constexpr (Traced) record<Traced>(i)->commitment = value ? Truth::True : Truth::False;
    return value;
  }

  // A3: active and its commitment holds.
  template <bool Traced>
  ARBITER_HOT_INLINE bool committed(std::int32_t i) { return wasActive(i) && commitment<Traced>(i); }
  // A3: committed, or invocable; evaluated left to right with short-circuit (S2).
  template <bool Traced>
  ARBITER_HOT_INLINE bool applicable(std::int32_t i) { return committed<Traced>(i) || invocation<Traced>(i); }

  // ----- evaluation (V1-V3) --------------------------------------------------------------

  // A6, S1: each node is evaluated at most once per tick.
  template <bool Traced>
  ARBITER_HOT_INLINE bool evaluate(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.evaluatedAt == epoch_) return sl.accepted;
    return sl.behavior ? evaluateBehavior<Traced>(i) : evaluateArbitrator<Traced>(i);
  }

  template <bool Traced>
  ARBITER_OUT_OF_LINE bool evaluateArbitrator(std::int32_t i) {
    auto& sl = slot(i);
    sl.evaluatedAt = epoch_;  // before select(): nothing below may evaluate it again
    sl.accepted = false;
    const bool accepted = select<Traced>(i);
    sl.accepted = accepted;
    return accepted;
  }

  template <bool Traced>
  ARBITER_OUT_OF_LINE bool evaluateBehavior(std::int32_t i) {
    Slot& sl = slot(i);
    sl.evaluatedAt = epoch_;
    sl.accepted = false;
    auto& command = commands_[static_cast<std::size_t>(i)];
    if (!guarded<Traced>(i, [&] { command = sl.behavior->command(*env_, now_); })) {
      return fail<Traced>(i, Outcome::CommandThrew, "command() threw");
    }
    if (sl.contracts.trusted) {  // V2
      if (auto* r = record<Traced>(i)) {
        r->outcome = Outcome::Accepted;
        r->reason.assign("trusted: exempt from verification");
      }
    } else if (!verify<Traced>(i, *command)) {
      return false;
    }
    sl.accepted = true;
    return true;
  }

  // V1, V3: one verifier call on node i's command; a throwing verifier rejects it.
  template <bool Traced>
  bool verify(std::int32_t i, const Cmd& command) {
    try {
      const Verdict verdict = verifier_(*env_, command, now_);
      if (auto* r = record<Traced>(i)) {
        r->outcome = verdict.accepted ? Outcome::Accepted : Outcome::Rejected;
        r->reason = verdict.reason;
      }
      return verdict.accepted;
    } catch (const std::exception& e) {
      if (auto* r = record<Traced>(i)) r->exception.assign(e.what());
    } catch (...) {
      if (auto* r = record<Traced>(i)) r->exception.assign("unknown exception (not derived from std::exception)");
    }
    return fail<Traced>(i, Outcome::VerifierThrew, "the verifier threw on this command");  // V3
  }

  // K1, K2: the estimate of option c's command. An estimator that throws fails the option; it is
  // no call of the option's behavior, so no breach of its noThrow (C4). The text is kept.
  template <bool Traced>
  bool estimate(std::int32_t c, const Cmd& command, double& cost) noexcept {
    try {
      cost = (*slot(c).estimator)(*env_, command, now_);
      return true;
    } catch (const std::exception& e) {
      if (auto* r = record<Traced>(c)) r->exception.assign(e.what());
    } catch (...) {
      if (auto* r = record<Traced>(c)) r->exception.assign("unknown exception (not derived from std::exception)");
    }
    return false;
  }

  template <bool Traced>
  bool choose(std::int32_t i, std::int32_t option, Selection why) noexcept {
    auto& sl = slot(i);
    sl.selectedChild = option;
    sl.leaf = slot(sl.children[option]).leaf;
    if constexpr (Traced) traceChoice(i, option, why);
    return true;
  }

  ARBITER_OUT_OF_LINE void traceChoice(std::int32_t i, std::int32_t option, Selection why) noexcept {
    auto* r = record<true>(i);
    r->outcome = Outcome::Accepted;
    r->selection = why;
    r->selectedOption = option;
    r->reason = choiceReasons_[static_cast<std::size_t>(slot(child(i, option)).choiceReasons + choiceOffset(slot(i).kind, why))];
  }

  // ----- selection (A3-A5, P1, Q2-Q4, R1-R3, K1-K5) ----------------------------------------

  // select() and its schemes are inlined into evaluateArbitrator(): one stack frame per
  // arbitrator level instead of three (the recursion passes through evaluateArbitrator only).
  template <bool Traced>
  ARBITER_HOT_INLINE bool select(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.kind == NodeKind::Sequence) return selectSequence<Traced>(i);
    if (sl.childCount == 0) return fail<Traced>(i, Outcome::NoDecision, "no options");

    // A4: the active option is held first when it is committed and not interruptable, or (K4)
    // while a cost arbitrator's dwell time runs and it is applicable.
    const std::int32_t active = sl.activeChild;
    std::int32_t heldFailed = -1;
    if (active >= 0) {
      const std::int32_t c = child(i, active);
      Selection why = Selection::None;
      if (committed<Traced>(c) && !slot(c).flags.interruptable()) {
        why = Selection::Held;
      } else if (sl.kind == NodeKind::Cost && sl.minDwell > Time{0.0} && now_ - sl.activeSince < sl.minDwell &&
                 applicable<Traced>(c)) {
        why = Selection::Dwell;
      }
      if (why != Selection::None) {
        if (evaluate<Traced>(c)) return choose<Traced>(i, active, why);
        heldFailed = active;  // A5: falls through to the others
      }
    }

    switch (sl.kind) {
      case NodeKind::Priority: return selectPriority<Traced>(i, heldFailed);
      case NodeKind::Cost: return selectCost<Traced>(i, active, heldFailed);
      case NodeKind::Random: return selectRandom<Traced>(i, heldFailed);
      default: return fail<Traced>(i, Outcome::NoDecision, "unknown scheme");
    }
  }

  template <bool Traced>
  ARBITER_HOT_INLINE bool selectPriority(std::int32_t i, std::int32_t skip) {
    const Slot& sl = slot(i);
    for (std::int32_t k = 0; k < sl.childCount; ++k) {
      if (k == skip) continue;
      const std::int32_t c = sl.children[k];
      if (applicable<Traced>(c) && evaluate<Traced>(c)) return choose<Traced>(i, k, Selection::FirstApplicable);  // P1
    }
    return fail<Traced>(i, Outcome::NoDecision, "no option applicable and accepted");
  }

  template <bool Traced>
  ARBITER_HOT_INLINE bool selectCost(std::int32_t i, std::int32_t active, std::int32_t skip) {
    const Slot& sl = slot(i);
    std::int32_t best = -1;
    double bestCost = 0.0;
    for (std::int32_t k = 0; k < sl.childCount; ++k) {
      if (k == skip) continue;
      const std::int32_t c = sl.children[k];
      if (!applicable<Traced>(c) || !evaluate<Traced>(c)) continue;  // K1
      double cost = 0.0;
      const auto& command = *commands_[static_cast<std::size_t>(slot(c).leaf)];
      if (!estimate<Traced>(c, command, cost)) {
        fail<Traced>(c, Outcome::CostFailed, "the cost estimator threw");  // K2
        if (sl.finiteCost) violate<Traced>(i, ContractViolation::CostNotFinite);  // C5
        continue;
      }
      if (std::isnan(cost)) {
        fail<Traced>(c, Outcome::CostFailed, "the cost estimate is NaN");  // K2
        if (sl.finiteCost) violate<Traced>(i, ContractViolation::CostNotFinite);  // C5
        continue;
      }
      const double effective = k == active ? cost - sl.hysteresis : cost;  // K3
      if (auto* r = record<Traced>(c)) {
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
    if (best < 0) return fail<Traced>(i, Outcome::NoDecision, "no option applicable, accepted and costed");
    return choose<Traced>(i, best, Selection::LowestCost);
  }

  template <bool Traced>
  ARBITER_HOT_INLINE bool selectRandom(std::int32_t i, std::int32_t skip) {
    Slot& sl = slot(i);
    // Each arbitrator owns the slice of the candidate pool beside its options, so a nested
    // random arbitrator evaluated from within this loop cannot disturb it.
    std::int32_t* candidates = candidates_.data() + (sl.children - childIndex_.data());
    std::int32_t count = 0;
    for (std::int32_t k = 0; k < sl.childCount; ++k) {
      if (k != skip && applicable<Traced>(child(i, k))) candidates[count++] = k;  // R2
    }
    while (count > 0) {
      double total = 0.0;
      for (std::int32_t n = 0; n < count; ++n) total += slot(child(i, candidates[n])).weight;
      const double target = unitInterval(splitmix64(sl.rng)) * total;  // R1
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
      if (evaluate<Traced>(child(i, k))) return choose<Traced>(i, k, Selection::RandomDraw);
      std::copy(candidates + pick + 1, candidates + count, candidates + pick);  // R3: drop it, draw again
      --count;
    }
    return fail<Traced>(i, Outcome::NoDecision, "no option applicable and accepted");
  }

  template <bool Traced>
  ARBITER_HOT_INLINE bool selectSequence(std::int32_t i) {
    const Slot& sl = slot(i);
    if (sl.childCount == 0) return fail<Traced>(i, Outcome::NoDecision, "no steps");
    const std::int32_t k = sl.activeChild;
    if (k >= 0 && commitment<Traced>(i)) {
      const std::int32_t current = child(i, k);
      if (committed<Traced>(current)) {  // Q3: stay while the step's commitment holds
        if (evaluate<Traced>(current)) return choose<Traced>(i, k, Selection::SequenceContinue);
        return fail<Traced>(i, Outcome::NoDecision, "the committed step failed: the sequence aborts (Q4)");
      }
      // Commitment of the sequence without the step's: the next step is invocable (Q1).
      if (evaluate<Traced>(child(i, k + 1))) return choose<Traced>(i, k + 1, Selection::SequenceAdvance);
      return fail<Traced>(i, Outcome::NoDecision, "the next step failed: the sequence aborts (Q4)");
    }
    const std::int32_t first = child(i, 0);  // Q2: (re-)enter through the first step
    if (!invocation<Traced>(first)) return fail<Traced>(i, Outcome::NoDecision, "the first step is not invocable");
    if (evaluate<Traced>(first)) return choose<Traced>(i, 0, Selection::SequenceEnter);
    return fail<Traced>(i, Outcome::NoDecision, "the first step failed");
  }

  // ----- state update and lifecycle (G1, L1-L4) ------------------------------------------

  // The new path (G2) is compared with the old one, kept in path_: both start at the root, so
  // they share a prefix and differ below it. The prefix stays in control (L3); only the old
  // tail loses control and only the new tail gains it.
  // Inlined into tick(): it runs once per tick, and its own frame would cost more than its walk.
  template <bool Traced>
  ARBITER_HOT_INLINE void commit(bool decided) {
    // The shared prefix: both paths start at the root, and the next node of the old path is on
    // the new one as long as the node before selected its active option again. (Each node of
    // the shared prefix is on the new path, so it was evaluated and accepted in this tick and its
    // selectedChild is this tick's.) i is the first node of the new path's tail, -1 for none.
    std::size_t shared = 0;
    std::int32_t i = decided ? 0 : -1;
    if (decided && pathLength_ > 0) {
      const std::int32_t* const oldPath = path_.data();
      const Slot* last = &slot(0);
      shared = 1;
      while (shared < pathLength_ && last->selectedChild == last->activeChild) last = &slot(oldPath[shared++]);
      i = last->behavior ? -1 : last->children[last->selectedChild];  // the old leaf ends both paths
    }
    // L2: nodes leaving control lose it, deepest first, before anyone gains it.
    for (std::size_t d = pathLength_; d-- > shared;) {
      const auto j = path_[d];
      auto& sl = slot(j);
      guarded<Traced>(j, [&] { sl.node->loseControl(*env_, now_); });
      sl.inControl = false;
      sl.activeChild = -1;
      sl.activeSince = Time{0.0};  // G1: no active option, no time
      if (auto* r = record<Traced>(j)) {
        r->activeAfter = false;
        r->lostControl = true;
      }
    }
    // G1: the last node of the shared prefix changes its active option if the paths part below it.
    if (shared > 0 && i >= 0) {
      auto& sl = slot(path_[shared - 1]);
      sl.activeChild = sl.selectedChild;
      sl.activeSince = now_;  // K4's clock
    }
    // L1: nodes entering control gain it, root first (the rest of the new path). G1: the new
    // active path.
    std::size_t length = shared;
    while (i >= 0) {
      auto& sl = slot(i);
      const auto k = sl.selectedChild;
      if (k >= 0) {
        sl.activeChild = k;
        sl.activeSince = now_;  // K4's clock
      }
      if (auto* r = record<Traced>(i)) r->activeAfter = true;
      sl.inControl = true;
      guarded<Traced>(i, [&] { sl.node->gainControl(*env_, now_); });
      if (auto* r = record<Traced>(i)) r->gainedControl = true;
      path_[length++] = i;
      i = k >= 0 ? sl.children[k] : -1;
    }
    pathLength_ = length;
  }

  NodePtr root_;
  Verifier<Env, Cmd> verifier_;
  bool tracing_;
  std::vector<Slot> slots_;
  std::vector<std::int32_t> childIndex_;
  GraphStructure structure_;
  std::vector<std::optional<Cmd>> commands_;
  std::vector<Reason> names_;  // each node's name, as a decision's reason (made once)
  std::vector<Reason> choiceReasons_;  // an arbitrator's trace reason for each option and selection (made once)
  std::vector<std::int32_t> candidates_;  // random arbitrators: a slice per arbitrator, as childIndex_
  std::vector<std::int32_t> path_;        // the nodes in control, root first (G1); pathLength_ of them
  std::size_t pathLength_ = 0;
  std::vector<std::int32_t> dirty_;       // the nodes whose records the last traced tick wrote; dirtyCount_ of them
  std::size_t dirtyCount_ = 0;
  DecisionTrace trace_;
  std::uint32_t epoch_ = 0;  // memo generation (S1), one per tick
  std::uint64_t tickCount_ = 0;
  const Env* env_ = nullptr;
  Time now_{0.0};
};

}  // namespace arbiter::arbitration
