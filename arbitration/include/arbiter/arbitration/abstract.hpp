#pragma once
// The abstract graph: the real kernel run over a GraphStructure whose behaviors read every
// value from the tick's input row: invocation, commitment, verdict, cost and faults. This is
// the model all checkers share (the SMT encoding's Bools and costs are exactly these inputs),
// so properties, counterexample replay and conformance checks run the real kernel on it.
//
// Also here: building a live graph from a GraphStructure with any behavior factory.

#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arbiter/arbitration/cost_arbitrator.hpp"
#include "arbiter/arbitration/graph.hpp"
#include "arbiter/arbitration/priority_arbitrator.hpp"
#include "arbiter/arbitration/random_arbitrator.hpp"
#include "arbiter/arbitration/sequence_arbitrator.hpp"

namespace arbiter::arbitration {

/// Where a scripted behavior throws in a tick (S3).
enum class Fault : std::uint8_t { None, InvocationThrows, CommitmentThrows, CommandThrows };

/// One tick's valuation of a behavior.
struct LeafInputs {
  bool invocation = false;
  bool commitment = false;
  bool accepted = true;  ///< the verifier's verdict on its command
  double cost = 0.0;     ///< the cost estimate of its command (and of any option it ends)
  Fault fault = Fault::None;
  bool costThrows = false;  ///< a cost estimator applied to its command throws (K2)

  friend bool operator==(const LeafInputs&, const LeafInputs&) = default;
};

/// One tick's inputs of an abstract graph, by node index (entries of arbitrators are unused).
struct AbstractInputs {
  std::vector<LeafInputs> nodes;
};

/// The command of an abstract behavior: who made it, and the inputs it carries to the verifier
/// and the cost estimators.
struct AbstractCommand {
  std::int32_t leaf = -1;
  bool accepted = true;
  double cost = 0.0;
  bool costThrows = false;  ///< cost estimators throw on it
  friend bool operator==(const AbstractCommand&, const AbstractCommand&) = default;
};

/// A lifecycle notification seen by an abstract behavior (for I6 checks).
struct LifecycleEvent {
  std::int32_t node = -1;
  bool gained = false;  ///< true: gainControl, false: loseControl
  double time = 0.0;
  friend bool operator==(const LifecycleEvent&, const LifecycleEvent&) = default;
};

/// Counts of calls into one abstract behavior during the current tick (for S1 checks).
struct CallCounts {
  int invocation = 0;
  int commitment = 0;
  int command = 0;
  int verify = 0;    ///< verifier calls on its command (counted by the caller's verifier)
  int estimate = 0;  ///< cost estimator calls for it as an option (counted by the caller's estimator)
};

namespace detail {
// The throwing paths of the abstract behaviors, kept out of line: where the compiler inlines a
// behavior's call into the kernel (it may, the class is final), its cold path then costs the hot
// path no registers.
[[noreturn]] ARBITER_OUT_OF_LINE inline void throwScriptedFault(const char* what) { throw std::runtime_error(what); }
[[noreturn]] ARBITER_OUT_OF_LINE inline void throwMissingEntry(std::int32_t index) {
  throw std::out_of_range("abstract inputs have no entry for node " + std::to_string(index));
}
}  // namespace detail

class AbstractBehavior final : public Behavior<AbstractInputs, AbstractCommand> {
 public:
  AbstractBehavior(std::string name, std::int32_t index, Contracts contracts,
                   std::shared_ptr<std::vector<LifecycleEvent>> log)
      : Behavior(std::move(name), contracts), index_(index), log_(std::move(log)) {}

  bool invocation(const AbstractInputs& in, Time now) override {
    ++calls(now).invocation;
    const auto& v = at(in);
    if (v.fault == Fault::InvocationThrows) detail::throwScriptedFault("scripted fault in invocation");
    return v.invocation;
  }
  bool commitment(const AbstractInputs& in, Time now) override {
    ++calls(now).commitment;
    const auto& v = at(in);
    if (v.fault == Fault::CommitmentThrows) detail::throwScriptedFault("scripted fault in commitment");
    return v.commitment;
  }
  AbstractCommand command(const AbstractInputs& in, Time now) override {
    ++calls(now).command;
    const auto& v = at(in);
    if (v.fault == Fault::CommandThrows) detail::throwScriptedFault("scripted fault in command");
    return AbstractCommand{index_, v.accepted, v.cost, v.costThrows};
  }
  void gainControl(const AbstractInputs&, Time now) override {
    if (log_) log_->push_back({index_, true, now.count()});
  }
  void loseControl(const AbstractInputs&, Time now) override {
    if (log_) log_->push_back({index_, false, now.count()});
  }

  [[nodiscard]] std::int32_t index() const noexcept { return index_; }
  /// Starts counting a new tick (a tick at the time of the last one counts from zero too).
  void resetCalls() noexcept { counts_ = CallCounts{}; }
  /// Calls in the tick at `now` (counts restart when the time changes).
  [[nodiscard]] const CallCounts& callsAt(Time now) const noexcept {
    static const CallCounts none{};
    return now == countedAt_ ? counts_ : none;
  }

 private:
  const LeafInputs& at(const AbstractInputs& in) const {
    if (static_cast<std::size_t>(index_) >= in.nodes.size()) detail::throwMissingEntry(index_);
    return in.nodes[static_cast<std::size_t>(index_)];
  }
  CallCounts& calls(Time now) noexcept {
    if (now != countedAt_) {
      counts_ = CallCounts{};
      countedAt_ = now;
    }
    return counts_;
  }

  std::int32_t index_;
  std::shared_ptr<std::vector<LifecycleEvent>> log_;
  CallCounts counts_;
  Time countedAt_{-1.0e300};
};

/// An arbitrator of a scheme that also logs its own gain/lose notifications, as a user's
/// subclass would see them (L1, L2 across levels: root first, deepest first).
template <template <typename, typename> class Scheme, typename Env, typename Cmd>
class ObservedArbitrator final : public Scheme<Env, Cmd> {
 public:
  template <typename... Args>
  ObservedArbitrator(std::int32_t index, std::shared_ptr<std::vector<LifecycleEvent>> log, Args&&... args)
      : Scheme<Env, Cmd>(std::forward<Args>(args)...), index_(index), log_(std::move(log)) {}
  void gainControl(const Env&, Time now) override { log_->push_back({index_, true, now.count()}); }
  void loseControl(const Env&, Time now) override { log_->push_back({index_, false, now.count()}); }

 private:
  std::int32_t index_;
  std::shared_ptr<std::vector<LifecycleEvent>> log_;
};

/// A scheme's arbitrator, observed when `log` is given.
template <template <typename, typename> class Scheme, typename Env, typename Cmd, typename... Args>
std::shared_ptr<Scheme<Env, Cmd>> makeArbitrator(const std::shared_ptr<std::vector<LifecycleEvent>>& log, std::int32_t index,
                                                 Args&&... args) {
  if (log) return std::make_shared<ObservedArbitrator<Scheme, Env, Cmd>>(index, log, std::forward<Args>(args)...);
  return std::make_shared<Scheme<Env, Cmd>>(std::forward<Args>(args)...);
}

/// Checks that `structure` describes a tree in pre-order with consistent parent and child
/// links and valid scheme data. Throws std::invalid_argument naming the node and the problem.
void validateStructure(const GraphStructure& structure);

/// Builds a live graph from a structure. `makeBehavior(info, index)` creates each behavior;
/// `estimatorFor(option info, index)` gives the cost estimator of each option of a cost
/// arbitrator. With `arbitratorLog`, every arbitrator logs its notifications there
/// (ObservedArbitrator). Throws std::invalid_argument (validateStructure, or a factory's error).
template <typename Env, typename Cmd>
std::shared_ptr<Node<Env, Cmd>> buildFromStructure(
    const GraphStructure& structure,
    const std::function<std::shared_ptr<Behavior<Env, Cmd>>(const NodeInfo&, std::int32_t)>& makeBehavior,
    const std::function<CostEstimator<Env, Cmd>(const NodeInfo&, std::int32_t)>& estimatorFor,
    const std::shared_ptr<std::vector<LifecycleEvent>>& arbitratorLog = nullptr) {
  validateStructure(structure);
  std::vector<std::shared_ptr<Node<Env, Cmd>>> nodes(structure.size());
  // Children come after their parent in pre-order: build from the back, so each arbitrator's
  // options exist when it is built.
  for (std::size_t r = structure.size(); r-- > 0;) {
    const auto& info = structure[r];
    const auto index = static_cast<std::int32_t>(r);
    switch (info.kind) {
      case NodeKind::Behavior: {
        auto b = makeBehavior(info, index);
        if (!b) throw std::invalid_argument("arbiter: no behavior was made for node '" + info.name + "'");
        nodes[r] = std::move(b);
        break;
      }
      case NodeKind::Priority: {
        auto a = makeArbitrator<PriorityArbitrator, Env, Cmd>(arbitratorLog, index, info.name);
        for (auto c : info.children) a->addOption(nodes[static_cast<std::size_t>(c)], structure[static_cast<std::size_t>(c)].flags);
        nodes[r] = std::move(a);
        break;
      }
      case NodeKind::Sequence: {
        auto a = makeArbitrator<SequenceArbitrator, Env, Cmd>(arbitratorLog, index, info.name);
        for (auto c : info.children) a->addOption(nodes[static_cast<std::size_t>(c)]);
        nodes[r] = std::move(a);
        break;
      }
      case NodeKind::Random: {
        auto a = makeArbitrator<RandomArbitrator, Env, Cmd>(arbitratorLog, index, info.name, info.seed);
        for (auto c : info.children) {
          const auto& option = structure[static_cast<std::size_t>(c)];
          a->addOption(nodes[static_cast<std::size_t>(c)], option.weight, option.flags);
        }
        nodes[r] = std::move(a);
        break;
      }
      case NodeKind::Cost: {
        auto a = makeArbitrator<CostArbitrator, Env, Cmd>(arbitratorLog, index, info.name, CostEstimator<Env, Cmd>{},
                                                          CostSettings{info.hysteresis, Time{info.minDwell}, info.finiteCost});
        for (auto c : info.children) {
          const auto& option = structure[static_cast<std::size_t>(c)];
          auto estimator = estimatorFor(option, c);
          if (!estimator) throw std::invalid_argument("arbiter: no cost estimator for option '" + option.name + "'");
          a->addOption(nodes[static_cast<std::size_t>(c)], option.flags, std::move(estimator));
        }
        nodes[r] = std::move(a);
        break;
      }
    }
  }
  return nodes.empty() ? nullptr : nodes.front();
}

using AbstractGraph = Graph<AbstractInputs, AbstractCommand>;

/// The cost of an abstract command: the cost it carries, or an exception when its inputs say so (K2).
inline double abstractCost(const AbstractCommand& c) {
  if (c.costThrows) throw std::runtime_error("scripted fault in the cost estimator");
  return c.cost;
}

/// The verifier of abstract graphs: accepts a command iff its inputs say so.
inline Verifier<AbstractInputs, AbstractCommand> abstractVerifier() {
  return [](const AbstractInputs&, const AbstractCommand& c, Time) {
    return c.accepted ? Verdict::accept() : Verdict::reject("rejected by the tick's inputs");
  };
}

/// An abstract graph over `structure`: behaviors read their values from the inputs; every cost
/// estimator returns the cost carried by the command (the selected behavior's cost input).
/// `log`, when given, receives every gain/lose notification of the behaviors.
inline std::shared_ptr<Node<AbstractInputs, AbstractCommand>> buildAbstract(
    const GraphStructure& structure, std::shared_ptr<std::vector<LifecycleEvent>> log = nullptr) {
  using Env = AbstractInputs;
  using Cmd = AbstractCommand;
  return buildFromStructure<Env, Cmd>(
      structure,
      [&](const NodeInfo& info, std::int32_t index) {
        return std::make_shared<AbstractBehavior>(info.name, index, info.contracts, log);
      },
      [](const NodeInfo&, std::int32_t) -> CostEstimator<Env, Cmd> {
        return [](const Env&, const Cmd& c, Time) { return abstractCost(c); };
      });
}

}  // namespace arbiter::arbitration
