#pragma once
// Test doubles for the kernel's unit tests: a behavior whose answers are set by the test and
// which counts every call, plus small builders. Each test names the rule of docs/semantics.md
// it checks in its test suite name (RuleP1, RuleK3, ...).

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arbiter/arbitration/arbitration.hpp"

namespace arbiter::arbitration::testing {

struct World {
  int tick = 0;
};

/// Trivially copyable on purpose (the allocation-free hot path is for such commands).
struct Cmd {
  const char* who = "";
  bool accept = true;
  double cost = 0.0;
};

/// The log of lifecycle notifications shared by the probes of one test: "+Name" / "-Name".
using Events = std::vector<std::string>;

class Probe final : public Behavior<World, Cmd> {
 public:
  Probe(std::string name, Contracts contracts, std::shared_ptr<Events> events)
      : Behavior(std::move(name), contracts), events_(std::move(events)) {}

  // What the probe answers.
  bool inv = false;
  bool com = false;
  bool accept = true;
  double cost = 0.0;
  bool throwInInvocation = false;
  bool throwInCommitment = false;
  bool throwInCommand = false;
  bool throwInGain = false;
  bool throwInLose = false;

  // What happened to it.
  int invocationCalls = 0;
  int commitmentCalls = 0;
  int commandCalls = 0;
  int gains = 0;
  int losses = 0;

  void resetCounts() { invocationCalls = commitmentCalls = commandCalls = 0; }

  bool invocation(const World&, Time) override {
    ++invocationCalls;
    if (throwInInvocation) throw std::runtime_error(name() + " invocation failed");
    return inv;
  }
  bool commitment(const World&, Time) override {
    ++commitmentCalls;
    if (throwInCommitment) throw std::runtime_error(name() + " commitment failed");
    return com;
  }
  Cmd command(const World&, Time) override {
    ++commandCalls;
    if (throwInCommand) throw std::runtime_error(name() + " command failed");
    return Cmd{name().c_str(), accept, cost};
  }
  void gainControl(const World&, Time) override {
    ++gains;
    if (events_) events_->push_back("+" + name());
    if (throwInGain) throw std::runtime_error(name() + " gain failed");
  }
  void loseControl(const World&, Time) override {
    ++losses;
    if (events_) events_->push_back("-" + name());
    if (throwInLose) throw std::runtime_error(name() + " lose failed");
  }

 private:
  std::shared_ptr<Events> events_;
};

using ProbePtr = std::shared_ptr<Probe>;
using Priority = PriorityArbitrator<World, Cmd>;
using Sequence = SequenceArbitrator<World, Cmd>;
using Random = RandomArbitrator<World, Cmd>;
using Cost = CostArbitrator<World, Cmd>;
using TestGraph = Graph<World, Cmd>;

inline const OptionFlags kInterruptable{OptionFlag::Interruptable};

/// Creates probes that share one event log.
class Probes {
 public:
  ProbePtr make(std::string name, bool inv = false, bool com = false, Contracts contracts = {}) {
    auto p = std::make_shared<Probe>(std::move(name), contracts, events);
    p->inv = inv;
    p->com = com;
    return p;
  }
  /// A last-resort fallback (always invocable, trusted, no-throw).
  ProbePtr fallback(std::string name = "SafeStop") { return make(std::move(name), true, false, Contracts::lastResort()); }

  std::shared_ptr<Events> events = std::make_shared<Events>();
};

/// Verifier that reads the probe's verdict from the command.
inline Verifier<World, Cmd> probeVerifier() {
  return [](const World&, const Cmd& c, Time) { return c.accept ? Verdict::accept("ok") : Verdict::reject("probe says no"); };
}

/// Cost estimator that reads the probe's cost from the command.
inline CostEstimator<World, Cmd> probeCost() {
  return [](const World&, const Cmd& c, Time) { return c.cost; };
}

/// Name of the behavior that produced the decision, or "" for no decision.
inline std::string chosen(const Decision<Cmd>& d) { return d ? d.command->who : ""; }

}  // namespace arbiter::arbitration::testing
