// `arbiter campaign --graph full`: the fault-injection campaign in closed loop
// (docs/reliability.md, "Closed loop"). Each drive is a real `arbiter drive` of the full graph
// (simulation/drive.hpp's setup: the town's default route, then random routes, on every map
// given), with the graph rebuilt over fault-injecting decorators of its real behaviors, cost
// estimators and verifier, the planners' failure hooks set and a perception hook. Before each
// tick the faults of that tick are drawn from a seeded generator, so a seed gives the same
// campaign (up to time-budget overruns of the real clock, which are counted apart).

#include "campaign_closed_loop.hpp"

#include <iostream>

#include "arbiter/tools/subcommand.hpp"

#if defined(ARBITER_HAVE_SIMULATION)

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <set>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/behaviors/time_budget.hpp"
#include "arbiter/simulation/drive.hpp"
#include "arbiter/simulation/random.hpp"

namespace arbiter::tools {
namespace {

namespace arb = arbiter::arbitration;
namespace bh = arbiter::behaviors;
namespace sim = arbiter::simulation;
using Env = bh::Environment;
using Cmd = bh::Command;
using Node = arb::Node<Env, Cmd>;
using BehaviorBase = arb::Behavior<Env, Cmd>;
using namespace std::chrono_literals;

// ----- what is injected ------------------------------------------------------------------------

enum class Fault : std::uint8_t {
  InvocationThrows,
  CommitmentThrows,
  CommandThrows,
  GainControlThrows,
  LoseControlThrows,
  BudgetOverrun,
  EstimatorThrows,
  EstimatorNaN,
  VerifierThrows,
  SolverFailed,
  SolverTimeOut,
  ParkingNoPath,
  PredictionNaN,
  PredictionInf,
  Dropout,
  Teleport,
};
constexpr std::size_t kFaults = 16;
constexpr std::array<const char*, kFaults> kFaultNames = {
    "invocation throws",     "commitment throws", "command throws",       "gainControl throws",
    "loseControl throws",    "time budget overrun", "cost estimator throws", "NaN cost",
    "verifier throws",       "Ipopt fails",        "Ipopt times out",       "OMPL finds no path",
    "NaN in a prediction",   "Inf in a prediction", "sensor dropout",       "object teleports"};
constexpr std::array<const char*, kFaults> kFaultKeys = {
    "invocationThrows", "commitmentThrows", "commandThrows",  "gainControlThrows", "loseControlThrows",
    "budgetOverrun",    "estimatorThrows",  "nanCost",        "verifierThrows",    "ipoptFails",
    "ipoptTimesOut",    "omplNoPath",       "predictionNaN",  "predictionInf",     "sensorDropout",
    "objectTeleports"};
constexpr std::size_t idx(Fault f) { return static_cast<std::size_t>(f); }

/// A deliberate breach of a declared contract (C1, C2, C4 of docs/semantics.md).
enum class Breach : std::uint8_t { None, NotInvocable, Committed, Threw };

/// The time budgets of the driving behaviors (docs/reliability.md, "Time budget"). The emergency
/// options compute 10 candidate trajectories against the objects (0.4 ms, docs/performance.md):
/// 50 ms. Every other behavior plans (Ipopt corridors, an OMPL parking path): a corridor solve
/// gives up after its 40 (80 with the cold retry) iterations in 130-270 ms at worst
/// (docs/performance.md), and a behavior may solve more than once in a tick, so 500 ms: under
/// Ipopt's 1 s CPU-time limit, so a solve that runs into it always overruns the budget.
std::chrono::nanoseconds budgetOf(const std::string& name) {
  if (name == "EmergencyStop" || name == "EvadeObject") return 50ms;
  return 500ms;
}

/// Everything the decorators and hooks share: this tick's faults, what fired, the fake part of
/// the budget clock.
struct FaultState {
  arb::GraphStructure structure;
  std::vector<std::optional<Fault>> nodeFault;  ///< by node index
  std::vector<Breach> breach;
  // Faults of shared services: the call (1-based, this tick) that fails; 0: none.
  int verifierFailAt = 0, corridorFailAt = 0, parkingFailAt = 0;
  bool corridorTimeOut = false;
  int verifierCalls = 0, corridorCalls = 0, parkingCalls = 0;
  // Perception: faults of this tick, and the ones that last.
  bool predictionNaN = false, predictionInf = false, teleportFired = false;
  int dropoutTicks = 0;  ///< ticks the sensors still see nothing (this one included)
  bool dropoutFired = false;  ///< the current dropout hid an object
  int teleportTicks = 0;
  std::uint64_t teleportSlot = 0;  ///< which perceived object jumps (modulo their count)
  double teleportDx = 0.0, teleportDy = 0.0;
  std::uint64_t perceptionDraw = 0;  ///< picks the object and state of a broken prediction

  std::chrono::nanoseconds clockOffset{0};  ///< added to the steady clock the budgets read
  std::int32_t callingNode = -1;            ///< the behavior whose call runs now
  std::vector<bool> bumped;                 ///< the clock jumped during this node's call, this tick
  std::vector<std::chrono::nanoseconds> spent;  ///< real time of this node's calls, this tick

  std::array<std::uint64_t, kFaults> injected{};
  std::array<std::uint64_t, kFaults> fired{};
  std::uint64_t breachesFired = 0;
  std::vector<std::pair<Fault, std::int32_t>> firedThisTick;  ///< kind, node (-1: none)
  std::vector<bool> commandFailed;  ///< this tick, by node: its command threw or overran on purpose
  std::vector<bool> budgeted;       ///< by node: inside a TimeBudget

  void fire(Fault f, std::int32_t node) {
    ++fired[idx(f)];
    firedThisTick.emplace_back(f, node);
  }
  void bumpClock(std::chrono::nanoseconds by) {
    clockOffset += by;
    if (callingNode >= 0) bumped[static_cast<std::size_t>(callingNode)] = true;
  }
  std::string nodeName(std::int32_t i) const { return i < 0 ? std::string() : structure[static_cast<std::size_t>(i)].name; }
};

[[noreturn]] void injectedThrow(const std::string& what) { throw std::runtime_error("injected fault: " + what); }

/// Wraps a real behavior: its faults of this tick fire instead of (or, for an overrun, after)
/// the real call.
class FaultyBehavior final : public BehaviorBase {
 public:
  FaultyBehavior(std::shared_ptr<BehaviorBase> inner, std::int32_t index, std::shared_ptr<FaultState> state,
                 std::chrono::nanoseconds budget)
      : BehaviorBase(inner->name(), inner->contracts()), inner_(std::move(inner)), index_(index), state_(std::move(state)),
        budget_(budget) {}

  bool invocation(const Env& env, arb::Time now) override {
    const Breach b = breach();
    if (b == Breach::NotInvocable) return breached(false);
    if (b == Breach::Threw) breachedThrow("invocation");
    fireIf(Fault::InvocationThrows, "invocation");
    return timed([&] { return inner_->invocation(env, now); });
  }
  bool commitment(const Env& env, arb::Time now) override {
    if (breach() == Breach::Committed) return breached(true);
    fireIf(Fault::CommitmentThrows, "commitment");
    return timed([&] { return inner_->commitment(env, now); });
  }
  Cmd command(const Env& env, arb::Time now) override {
    if (fault() == Fault::CommandThrows) state_->commandFailed[slot()] = true;
    fireIf(Fault::CommandThrows, "command");
    Cmd c = timed([&] { return inner_->command(env, now); });
    if (fault() == Fault::BudgetOverrun) {  // the command "took" twice its budget
      state_->fire(Fault::BudgetOverrun, index_);
      state_->commandFailed[slot()] = true;
      state_->callingNode = index_;
      state_->bumpClock(2 * budget_);
      state_->callingNode = -1;
    }
    return c;
  }
  void gainControl(const Env& env, arb::Time now) override {
    fireIf(Fault::GainControlThrows, "gainControl");
    inner_->gainControl(env, now);
  }
  void loseControl(const Env& env, arb::Time now) override {
    fireIf(Fault::LoseControlThrows, "loseControl");
    inner_->loseControl(env, now);
  }

 private:
  std::size_t slot() const { return static_cast<std::size_t>(index_); }
  std::optional<Fault> fault() const { return state_->nodeFault[slot()]; }
  Breach breach() const { return state_->breach[slot()]; }
  void fireIf(Fault kind, const char* where) {
    if (fault() != kind) return;
    state_->fire(kind, index_);
    injectedThrow(std::string(where) + " of " + name());
  }
  bool breached(bool value) {
    ++state_->breachesFired;
    return value;
  }
  [[noreturn]] void breachedThrow(const char* where) {
    ++state_->breachesFired;
    throw std::runtime_error(std::string("injected contract breach: ") + where + " of noThrow " + name() + " threw");
  }
  template <typename F>
  std::invoke_result_t<F> timed(F&& f) {
    struct Scope {  // the calling node, for the planners' hooks; restored also when f throws
      FaultState& s;
      std::int32_t index;
      std::int32_t previous;
      std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
      ~Scope() {
        s.spent[static_cast<std::size_t>(index)] += std::chrono::steady_clock::now() - start;
        s.callingNode = previous;
      }
    };
    Scope scope{*state_, index_, state_->callingNode};
    state_->callingNode = index_;
    return f();
  }

  std::shared_ptr<BehaviorBase> inner_;
  std::int32_t index_;
  std::shared_ptr<FaultState> state_;
  std::chrono::nanoseconds budget_;
};

void preorder(const std::shared_ptr<Node>& node, std::vector<std::shared_ptr<Node>>& out) {
  out.push_back(node);
  if (const auto a = std::dynamic_pointer_cast<arb::Arbitrator<Env, Cmd>>(node)) {
    for (const auto& o : a->options()) preorder(o.node, out);
  }
}

struct BuiltGraph {
  std::vector<std::shared_ptr<bh::TimeBudget<Env, Cmd>>> budgets;  ///< by node index (null: none)
};

/// The stack's graph rebuilt (same structure, flags, contracts, settings) over decorated
/// behaviors, each but the noThrow ones inside its TimeBudget, with decorated estimators and
/// verifier.
std::unique_ptr<bh::DrivingGraph> faultyGraph(const bh::DrivingStack& stack, const std::shared_ptr<FaultState>& state,
                                              BuiltGraph& built) {
  const auto original = stack.graph();
  const arb::GraphStructure& s = original->structure();
  std::vector<std::shared_ptr<Node>> nodes;
  preorder(stack.root, nodes);
  if (nodes.size() != s.size()) throw std::logic_error("campaign: the graph's nodes are not in pre-order");
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (nodes[i]->name() != s[i].name) throw std::logic_error("campaign: node " + std::to_string(i) + " is not " + s[i].name);
  }
  state->structure = s;
  state->nodeFault.assign(s.size(), std::nullopt);
  state->breach.assign(s.size(), Breach::None);
  state->bumped.assign(s.size(), false);
  state->spent.assign(s.size(), std::chrono::nanoseconds::zero());
  state->commandFailed.assign(s.size(), false);
  state->budgeted.assign(s.size(), false);
  built.budgets.assign(s.size(), nullptr);
  const bh::BudgetClock clock = [state] {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()) +
           state->clockOffset;
  };
  auto makeBehavior = [&](const arb::NodeInfo& info, std::int32_t index) -> std::shared_ptr<BehaviorBase> {
    auto real = std::dynamic_pointer_cast<BehaviorBase>(nodes[static_cast<std::size_t>(index)]);
    if (!real) throw std::logic_error("campaign: node " + info.name + " is no behavior");
    const auto budget = budgetOf(info.name);
    auto faulty = std::make_shared<FaultyBehavior>(real, index, state, budget);
    if (info.contracts.noThrow) return faulty;  // a last resort is bounded by construction
    auto budgeted = bh::withTimeBudget<Env, Cmd>(faulty, budget, clock);
    built.budgets[static_cast<std::size_t>(index)] = budgeted;
    state->budgeted[static_cast<std::size_t>(index)] = true;
    return budgeted;
  };
  auto estimatorFor = [&](const arb::NodeInfo& info, std::int32_t index) -> arb::CostEstimator<Env, Cmd> {
    const auto parent = std::dynamic_pointer_cast<arb::CostArbitrator<Env, Cmd>>(nodes[static_cast<std::size_t>(info.parent)]);
    if (!parent) throw std::logic_error("campaign: the parent of " + info.name + " is no cost arbitrator");
    arb::CostEstimator<Env, Cmd> real = parent->options()[static_cast<std::size_t>(info.indexInParent)].costEstimator;
    if (!real) real = parent->defaultEstimator();
    return [state, index, real](const Env& env, const Cmd& cmd, arb::Time now) -> double {
      const auto f = state->nodeFault[static_cast<std::size_t>(index)];
      if (f == Fault::EstimatorThrows) {
        state->fire(Fault::EstimatorThrows, index);
        injectedThrow("the cost estimator of " + state->nodeName(index));
      }
      if (f == Fault::EstimatorNaN) {
        state->fire(Fault::EstimatorNaN, index);
        return std::numeric_limits<double>::quiet_NaN();
      }
      return real(env, cmd, now);
    };
  };
  auto root = arb::buildFromStructure<Env, Cmd>(s, makeBehavior, estimatorFor);
  arb::Verifier<Env, Cmd> real = stack.verifier();
  arb::Verifier<Env, Cmd> verifier = [state, real](const Env& env, const Cmd& cmd, arb::Time now) {
    if (++state->verifierCalls == state->verifierFailAt) {
      state->fire(Fault::VerifierThrows, -1);
      injectedThrow("the verifier");
    }
    return real(env, cmd, now);
  };
  return std::make_unique<bh::DrivingGraph>(root, verifier);
}

planners::InjectedFailure corridorHook(FaultState& s) {
  if (++s.corridorCalls != s.corridorFailAt) return planners::InjectedFailure::None;
  if (s.corridorTimeOut) {
    s.fire(Fault::SolverTimeOut, s.callingNode);
    // Ipopt at its limit overruns the calling behavior's budget: whatever it was computing fails.
    if (s.callingNode >= 0 && s.budgeted[static_cast<std::size_t>(s.callingNode)]) {
      s.commandFailed[static_cast<std::size_t>(s.callingNode)] = true;
    }
    s.bumpClock(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(bh::Parameters{}.planner.maxCpuTime)));  // Ipopt ran to its CPU-time limit
    return planners::InjectedFailure::TimedOut;
  }
  s.fire(Fault::SolverFailed, s.callingNode);
  return planners::InjectedFailure::SolverFailed;
}

planners::InjectedFailure parkingHook(FaultState& s) {
  if (++s.parkingCalls != s.parkingFailAt) return planners::InjectedFailure::None;
  s.fire(Fault::ParkingNoPath, s.callingNode);
  return planners::InjectedFailure::NoPath;
}

void perceptionHook(FaultState& s, std::vector<bh::Object>& objects) {
  if (s.dropoutTicks > 0) {
    --s.dropoutTicks;
    if (!objects.empty()) {
      objects.clear();
      if (!s.dropoutFired) s.fire(Fault::Dropout, -1);  // once per dropout
      s.dropoutFired = true;
    }
    return;
  }
  if (s.teleportTicks > 0 && !objects.empty()) {
    --s.teleportTicks;
    auto& o = objects[s.teleportSlot % objects.size()];
    o.pose.position.x += s.teleportDx;
    o.pose.position.y += s.teleportDy;
    for (auto& p : o.prediction) {
      p.pose.position.x += s.teleportDx;
      p.pose.position.y += s.teleportDy;
    }
    if (!s.teleportFired) s.fire(Fault::Teleport, -1);  // once per jump
    s.teleportFired = true;
  }
  for (const bool nan : {true, false}) {
    if (!(nan ? s.predictionNaN : s.predictionInf)) continue;
    std::vector<bh::Object*> predicted;
    for (auto& o : objects) {
      if (!o.prediction.empty()) predicted.push_back(&o);
    }
    if (predicted.empty()) continue;
    auto& o = *predicted[s.perceptionDraw % predicted.size()];
    auto& p = o.prediction[(s.perceptionDraw / 7) % o.prediction.size()];
    const double bad = nan ? std::numeric_limits<double>::quiet_NaN() : std::numeric_limits<double>::infinity();
    ((s.perceptionDraw / 3) % 2 == 0 ? p.pose.position.x : p.pose.position.y) = bad;
    s.fire(nan ? Fault::PredictionNaN : Fault::PredictionInf, -1);
  }
}

bool isCostOption(const arb::GraphStructure& s, std::size_t i) {
  if (s[i].parent < 0) return false;
  const auto& p = s[static_cast<std::size_t>(s[i].parent)];
  return p.kind == arb::NodeKind::Cost && !p.finiteCost;  // C5 declared: estimators are not made to fail
}

/// Draws the faults of one tick; at most one per node, only where no declared contract forbids it.
void drawFaults(FaultState& st, sim::Random& rng, double rate, double breachRate) {
  const auto& s = st.structure;
  std::fill(st.nodeFault.begin(), st.nodeFault.end(), std::nullopt);
  std::fill(st.breach.begin(), st.breach.end(), Breach::None);
  std::fill(st.bumped.begin(), st.bumped.end(), false);
  std::fill(st.spent.begin(), st.spent.end(), std::chrono::nanoseconds::zero());
  std::fill(st.commandFailed.begin(), st.commandFailed.end(), false);
  st.firedThisTick.clear();
  std::vector<Fault> kinds;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (rng.uniform() >= rate) continue;
    kinds.clear();
    if (isCostOption(s, i)) kinds.insert(kinds.end(), {Fault::EstimatorThrows, Fault::EstimatorNaN});
    const auto& c = s[i].contracts;
    if (s[i].kind == arb::NodeKind::Behavior && !c.noThrow) {
      if (!c.alwaysInvocable) kinds.push_back(Fault::InvocationThrows);
      kinds.insert(kinds.end(), {Fault::CommitmentThrows, Fault::CommandThrows, Fault::GainControlThrows,
                                 Fault::LoseControlThrows, Fault::BudgetOverrun});
    }
    if (kinds.empty()) continue;
    const Fault f = kinds[rng.index(kinds.size())];
    st.nodeFault[i] = f;
    ++st.injected[idx(f)];
  }
  const auto draw = [&](Fault f) {
    if (rng.uniform() >= rate) return false;
    ++st.injected[idx(f)];
    return true;
  };
  st.verifierCalls = st.corridorCalls = st.parkingCalls = 0;
  st.verifierFailAt = draw(Fault::VerifierThrows) ? 1 + static_cast<int>(rng.index(3)) : 0;
  st.corridorFailAt = 0;
  st.corridorTimeOut = false;
  if (draw(Fault::SolverFailed)) st.corridorFailAt = 1 + static_cast<int>(rng.index(3));
  if (draw(Fault::SolverTimeOut)) {
    st.corridorFailAt = 1 + static_cast<int>(rng.index(3));
    st.corridorTimeOut = true;
  }
  st.parkingFailAt = draw(Fault::ParkingNoPath) ? 1 : 0;
  st.predictionNaN = draw(Fault::PredictionNaN);
  st.predictionInf = draw(Fault::PredictionInf);
  st.perceptionDraw = rng.next();
  if (draw(Fault::Dropout)) {
    if (st.dropoutTicks == 0) st.dropoutFired = false;
    st.dropoutTicks = std::max(st.dropoutTicks, 1 + static_cast<int>(rng.index(5)));
  }
  if (st.teleportTicks == 0 && draw(Fault::Teleport)) {
    st.teleportFired = false;
    st.teleportTicks = 1 + static_cast<int>(rng.index(3));
    st.teleportSlot = rng.next();
    const double d = rng.uniform(3.0, 15.0), a = rng.uniform(0.0, 2.0 * 3.14159265358979);
    st.teleportDx = d * std::cos(a);
    st.teleportDy = d * std::sin(a);
  }
  // One deliberate breach: a behavior with a declared contract (SafeStop) breaks it.
  if (rng.uniform() < breachRate) {
    std::vector<std::pair<std::size_t, Breach>> candidates;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto& c = s[i].contracts;
      if (s[i].kind != arb::NodeKind::Behavior) continue;
      if (c.alwaysInvocable) candidates.emplace_back(i, Breach::NotInvocable);
      if (c.neverCommits) candidates.emplace_back(i, Breach::Committed);
      if (c.noThrow) candidates.emplace_back(i, Breach::Threw);
    }
    if (!candidates.empty()) {
      const auto [node, b] = candidates[rng.index(candidates.size())];
      st.breach[node] = b;
      st.nodeFault[node].reset();
    }
  }
}

const char* contractName(arb::ContractViolation v) {
  if (arb::has(v, arb::ContractViolation::NotInvocable)) return "C1";
  if (arb::has(v, arb::ContractViolation::Committed)) return "C2";
  if (arb::has(v, arb::ContractViolation::CostNotFinite)) return "C5";
  return "C4";
}

// ----- the campaign ----------------------------------------------------------------------------

struct ContextTick {
  std::uint64_t tick = 0;
  double time = 0.0;
  double speed = 0.0;
  std::string behavior;
  std::string faults;  ///< the faults that took effect in this tick
};

struct Collision {
  std::string drive;
  std::uint64_t tick = 0;
  std::string detail;
  double egoSpeed = 0.0;
  double along = 0.0;   ///< m: the object's position ahead (>0) or behind (<0) of the ego's centre
  double across = 0.0;  ///< m: left (>0) of the ego
  std::vector<ContextTick> before;  ///< the ticks before it, oldest first
};

struct DriveResult {
  std::string name;
  std::uint64_t ticks = 0;
  double distance = 0.0;
  std::string end;
  int collisions = 0;
  /// A drive that ended without progress: the ticks up to the last hand-over to SafeStop while
  /// moving, and why the behaviors the kernel tried in the last tick failed.
  std::vector<ContextTick> beforeStop;
  std::vector<std::string> lastRejections;
};

struct Timing {
  std::vector<float> ms;  ///< one sample per tick in which the behavior was called
};

struct Report {
  std::uint64_t ticks = 0, keptTicks = 0, breachTicks = 0;
  std::vector<DriveResult> drives;
  std::array<std::uint64_t, kFaults> injected{}, fired{};
  std::uint64_t breachesFired = 0;
  std::uint64_t noDecisionKept = 0, noDecisionBreach = 0;
  std::uint64_t failedCommandDecided = 0;  ///< decisions whose command threw or overran (must be 0)
  std::uint64_t invariantsKept = 0, invariantsBreach = 0;  ///< run-time checks of I1-I6
  std::uint64_t crashes = 0;
  std::vector<std::string> crashDetails;
  std::map<std::string, std::uint64_t> breachesByBehavior;  ///< "SafeStop C1", ...
  std::uint64_t monitorMissed = 0, flaggedEstimator = 0, flaggedUnexplained = 0;
  std::uint64_t overrunsCaught = 0, overrunsReal = 0;
  std::vector<std::string> realOverruns;  ///< the first ones
  std::vector<Collision> collisions;
  std::uint64_t offroadTicks = 0;
  int redLights = 0;
  std::map<std::string, Timing> timing;  ///< real time per behavior and tick
  std::set<std::string> unbudgeted;      ///< the noThrow behaviors (no TimeBudget)
  std::map<std::string, double> behaviorSeconds;
  std::vector<std::string> examples;  ///< the first failed checks
  double seconds = 0.0;
  double simSeconds = 0.0;
  [[nodiscard]] bool passed() const {
    return crashes == 0 && noDecisionKept == 0 && failedCommandDecided == 0 && invariantsKept == 0 && monitorMissed == 0 &&
           flaggedUnexplained == 0;
  }
};

struct DrivePlan {
  std::string map;  ///< "town" or a file
  bool defaultRoute = false;
  std::uint64_t routeSeed = 0;
  std::string name() const {
    return map + (defaultRoute ? std::string(" default route") : " --random-route " + std::to_string(routeSeed));
  }
};

class ClosedLoop {
 public:
  explicit ClosedLoop(ClosedLoopOptions options) : o_(std::move(options)) {
    if (o_.maps.empty()) o_.maps.push_back("town");
  }

  Report run() {
    const auto start = std::chrono::steady_clock::now();
    for (std::uint64_t d = 0; report_.ticks < o_.ticks; ++d) {
      const std::size_t m = static_cast<std::size_t>(d % o_.maps.size());
      const std::uint64_t round = d / o_.maps.size();
      DrivePlan plan{o_.maps[m], o_.maps[m] == "town" && round == 0, o_.seed * 1000 + d};
      drive(plan, d);
    }
    report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report_;
  }

 private:
  void drive(const DrivePlan& plan, std::uint64_t d) {
    sim::DriveRequest request;
    if (plan.map != "town") request.mapFile = plan.map;
    if (!plan.defaultRoute) request.randomRoute = plan.routeSeed;
    request.graph = bh::GraphKind::Full;
    sim::DriveSetup setup = sim::makeDriveSetup(request);  // DriveInputError: bad map (exit 2)

    auto state = std::make_shared<FaultState>();
    auto built = std::make_shared<BuiltGraph>();
    sim::SimulationConfig config;
    config.graph = bh::GraphKind::Full;
    config.seed = o_.seed * 7919 + d;
    config.timeLimit = static_cast<double>(o_.driveTicks) * config.decisionPeriod;
    config.stuckTime = 30.0;  // a drive that stands this long gives its ticks to the next one
    config.behaviors.planner.failureHook = [state] { return corridorHook(*state); };
    config.behaviors.parking.failureHook = [state] { return parkingHook(*state); };
    config.makeGraph = [state, built](const bh::DrivingStack& stack) { return faultyGraph(stack, state, *built); };
    config.perceptionFault = [state](double, std::vector<bh::Object>& objects) { perceptionHook(*state, objects); };
    sim::Simulation simulation(std::move(setup), config);
    std::ofstream trace;
    if (!o_.traceDir.empty()) {
      const auto file = std::filesystem::path(o_.traceDir) / ("drive-" + std::to_string(d) + ".jsonl");
      trace.open(file);
      if (!trace) throw sim::DriveInputError(file.string() + ": cannot be written");
      simulation.setTraceSink([&trace](const std::string& line) { trace << line << "\n"; });
    }
    sim::Random rng(sim::Random(o_.seed).fork(d + 1).next());

    DriveResult result;
    result.name = plan.name();
    std::deque<ContextTick> context;
    std::vector<ContextTick> lastStop;
    std::string lastBehavior;
    std::vector<std::uint64_t> overrunsBefore(state->structure.size(), 0);
    sim::Summary before = simulation.summary();
    while (!simulation.finished() && report_.ticks < o_.ticks) {
      drawFaults(*state, rng, o_.faultRate, o_.breachRate);
      const auto breachesBefore = state->breachesFired;
      for (std::size_t i = 0; i < built->budgets.size(); ++i) {
        if (built->budgets[i]) overrunsBefore[i] = built->budgets[i]->overruns();
      }
      ++report_.ticks;
      ++result.ticks;
      try {
        simulation.tick();
      } catch (const std::exception& e) {
        crash(result.name, e.what());
        break;
      } catch (...) {
        crash(result.name, "unknown exception");
        break;
      }
      const bool breached = state->breachesFired > breachesBefore;
      breached ? ++report_.breachTicks : ++report_.keptTicks;
      const sim::Summary after = simulation.summary();
      checkTick(*state, *built, overrunsBefore, simulation, before, after, breached, result.name);
      // The context of a collision: the ticks before it.
      const auto& rec = simulation.records().back();
      ContextTick c{rec.tick, rec.time, rec.ego.speed, rec.decided ? rec.behavior : "(none)", {}};
      for (const auto& [f, n] : state->firedThisTick) {
        c.faults += (c.faults.empty() ? "" : ", ") + std::string(kFaultNames[idx(f)]) + (n >= 0 ? " @" + state->nodeName(n) : "");
      }
      // The last hand-over to SafeStop while driving: where a drive that ends standing stopped.
      const bool toSafeStop = c.behavior == "SafeStop" && lastBehavior != "SafeStop" && std::abs(c.speed) > 0.5;
      lastBehavior = c.behavior;
      context.push_back(std::move(c));
      if (context.size() > 30) context.pop_front();
      if (toSafeStop) lastStop.assign(context.begin(), context.end());
      for (int k = before.collisions; k < after.collisions; ++k) {
        Collision col;
        col.drive = result.name;
        col.tick = rec.tick;
        col.detail = after.collisionDetails[static_cast<std::size_t>(k)];
        col.egoSpeed = rec.ego.speed;
        double x = 0.0, y = 0.0;
        const auto at = col.detail.find("at (");
        if (at != std::string::npos && std::sscanf(col.detail.c_str() + at, "at (%lf, %lf)", &x, &y) == 2) {
          const double dx = x - rec.ego.pose.position.x, dy = y - rec.ego.pose.position.y;
          const double cy = std::cos(rec.ego.pose.yaw), sy = std::sin(rec.ego.pose.yaw);
          col.along = dx * cy + dy * sy;
          col.across = -dx * sy + dy * cy;
        }
        col.before.assign(context.begin(), context.end());
        report_.collisions.push_back(std::move(col));
        ++result.collisions;
      }
      before = after;
    }
    for (std::size_t k = 0; k < kFaults; ++k) {
      report_.injected[k] += state->injected[k];
      report_.fired[k] += state->fired[k];
    }
    report_.breachesFired += state->breachesFired;
    for (std::size_t i = 0; i < built->budgets.size(); ++i) {
      if (built->budgets[i]) {
        report_.overrunsCaught += built->budgets[i]->overruns();
      } else if (state->structure[i].kind == arb::NodeKind::Behavior) {
        report_.unbudgeted.insert(state->structure[i].name);
      }
    }
    const sim::Summary s = simulation.summary();
    result.distance = s.distance;
    result.end = simulation.finished() ? s.end : "campaign's tick count reached";
    if (result.end.rfind("no progress", 0) == 0) {
      result.beforeStop = std::move(lastStop);
      const auto& last = simulation.graph().trace();
      for (std::size_t i = 0; i < last.nodes.size(); ++i) {
        const auto& n = last.nodes[i];
        if (state->structure[i].kind != arb::NodeKind::Behavior || n.outcome == arb::Outcome::NotEvaluated ||
            n.outcome == arb::Outcome::Accepted) {
          continue;
        }
        result.lastRejections.push_back(state->structure[i].name + ": " + std::string(n.reason.str()) +
                                        (n.exception.empty() ? std::string() : " (" + std::string(n.exception.str()) + ")"));
      }
    }
    report_.offroadTicks += s.offroadTicks;
    report_.redLights += s.redLightViolations;
    report_.simSeconds += s.simTime;
    for (const auto& [name, seconds] : s.behaviors) report_.behaviorSeconds[name] += seconds;
    report_.drives.push_back(result);
  }

  void crash(const std::string& drive, const std::string& what) {
    ++report_.crashes;
    if (report_.crashDetails.size() < 10) report_.crashDetails.push_back(drive + ": " + what);
  }

  void note(const std::string& drive, std::uint64_t tick, const std::string& what) {
    if (report_.examples.size() < 10) report_.examples.push_back(drive + ", tick " + std::to_string(tick) + ": " + what);
  }

  void checkTick(FaultState& st, const BuiltGraph& built, const std::vector<std::uint64_t>& overrunsBefore,
                 const sim::Simulation& simulation, const sim::Summary& before, const sim::Summary& after, bool breached,
                 const std::string& drive) {
    const auto& s = st.structure;
    const auto& trace = simulation.graph().trace();
    const auto tick = simulation.records().back().tick;
    bool flagged = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto v = trace.nodes[i].violations;
      if (v == arb::ContractViolation::None) continue;
      if (st.breach[i] != Breach::None) {
        flagged = true;
        ++report_.breachesByBehavior[s[i].name + " " + contractName(v)];
      } else if (s[i].contracts.noThrow && st.nodeFault[i] == Fault::EstimatorThrows && v == arb::ContractViolation::Threw) {
        ++report_.flaggedEstimator;  // as in the abstract campaign: the estimator is guarded as the option's call
      } else {
        ++report_.flaggedUnexplained;
        note(drive, tick, "the monitor flagged " + s[i].name + " although it breached no contract");
      }
    }
    if (breached && !flagged) {
      ++report_.monitorMissed;
      note(drive, tick, "an injected contract breach took effect but the monitor did not flag it");
    }
    const std::uint64_t invariants = after.invariantViolations - before.invariantViolations;
    (breached ? report_.invariantsBreach : report_.invariantsKept) += invariants;
    if (invariants > 0 && !breached) note(drive, tick, "run-time check failed: " + after.violationDetails.back());
    const bool decided = trace.decided;
    if (!decided) {
      if (breached) {
        ++report_.noDecisionBreach;
      } else {
        ++report_.noDecisionKept;
        note(drive, tick, "no decision: " + trace.summary.str());
      }
    } else if (trace.selectedLeaf >= 0 && st.commandFailed[static_cast<std::size_t>(trace.selectedLeaf)] && !breached) {
      ++report_.failedCommandDecided;
      note(drive, tick, "the decision is the command of " + s[static_cast<std::size_t>(trace.selectedLeaf)].name +
                            ", which threw or overran");
    }
    // Time-budget overruns the campaign did not cause: the real clock.
    for (std::size_t i = 0; i < built.budgets.size(); ++i) {
      if (!built.budgets[i]) continue;
      const auto n = built.budgets[i]->overruns() - overrunsBefore[i];
      if (n > 0 && !st.bumped[i]) {
        report_.overrunsReal += n;
        if (report_.realOverruns.size() < 10) {
          std::ostringstream m;
          m << drive << ", tick " << tick << ": " << s[i].name << " "
            << std::chrono::duration<double, std::milli>(st.spent[i]).count() << " ms";
          report_.realOverruns.push_back(m.str());
        }
      }
    }
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (st.spent[i] > std::chrono::nanoseconds::zero()) {
        report_.timing[s[i].name].ms.push_back(static_cast<float>(std::chrono::duration<double, std::milli>(st.spent[i]).count()));
      }
    }
  }

  ClosedLoopOptions o_;
  Report report_;
};

double quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string fixed(double v, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

void printText(std::ostream& out, const ClosedLoopOptions& o, const Report& r) {
  out << "campaign: closed loop, full graph, seed " << o.seed << ", fault rate " << o.faultRate << ", breach rate "
      << o.breachRate << "\n"
      << "  drives: " << r.drives.size() << ", ticks: " << r.ticks << " (" << r.keptTicks << " with every contract kept, "
      << r.breachTicks << " with a contract breached), simulated " << fixed(r.simSeconds, 0) << " s\n";
  for (const auto& d : r.drives) {
    out << "    " << d.name << ": " << d.ticks << " ticks, " << fixed(d.distance, 0) << " m, " << d.end << ", "
        << d.collisions << " collisions\n";
  }
  out << "  faults by kind (injected / took effect):\n";
  for (std::size_t k = 0; k < kFaults; ++k) {
    out << "    " << std::left << std::setw(24) << kFaultNames[k] << std::right << std::setw(10) << r.injected[k] << " / "
        << r.fired[k] << "\n";
  }
  out << "  time-budget overruns caught by the decorators: " << r.overrunsCaught << " (" << r.overrunsReal
      << " of the real clock, not injected)\n";
  for (const auto& e : r.realOverruns) out << "    " << e << "\n";
  out << "  ticks without a decision, contracts kept: " << r.noDecisionKept << " (must be 0)\n"
      << "  ticks without a decision, a contract breached: " << r.noDecisionBreach << " of " << r.breachTicks << "\n"
      << "  decisions whose command threw or overran: " << r.failedCommandDecided << " (must be 0)\n"
      << "  run-time checks (I1-I6) failed, contracts kept: " << r.invariantsKept << " (must be 0); a contract breached: "
      << r.invariantsBreach << "\n"
      << "  crashes (exceptions out of a tick): " << r.crashes << " (must be 0)\n";
  for (const auto& e : r.crashDetails) out << "    " << e << "\n";
  out << "  contract breaches that took effect: " << r.breachesFired << ", missed by the monitor: " << r.monitorMissed
      << " (must be 0), flagged without a breach: " << r.flaggedUnexplained << " (must be 0)\n";
  for (const auto& [who, n] : r.breachesByBehavior) out << "    " << who << ": " << n << "\n";
  out << "  collisions: " << r.collisions.size() << ", off-road ticks: " << r.offroadTicks << ", red lights crossed: "
      << r.redLights << "\n";
  for (const auto& c : r.collisions) {
    out << "    " << c.drive << ", tick " << c.tick << ": " << c.detail << ", ego " << fixed(c.egoSpeed, 1)
        << " m/s, object " << fixed(c.along, 1) << " m ahead, " << fixed(c.across, 1) << " m left\n";
    const std::size_t from = c.before.size() > 12 ? c.before.size() - 12 : 0;
    for (std::size_t i = from; i < c.before.size(); ++i) {
      const auto& t = c.before[i];
      out << "      " << std::setw(6) << t.tick << " " << fixed(t.time, 1) << " s " << fixed(t.speed, 1) << " m/s "
          << t.behavior << (t.faults.empty() ? "" : "  [" + t.faults + "]") << "\n";
    }
  }
  out << "  seconds active per behavior:";
  for (const auto& [name, seconds] : r.behaviorSeconds) out << " " << name << " " << fixed(seconds, 1);
  out << "\n  real time per behavior and tick (ms; median / p99 / max, ticks called; budget):\n";
  for (const auto& [name, t] : r.timing) {
    out << "    " << std::left << std::setw(26) << name << std::right << fixed(quantile(t.ms, 0.5), 2) << " / "
        << fixed(quantile(t.ms, 0.99), 2) << " / " << fixed(quantile(t.ms, 1.0), 2) << ", " << t.ms.size() << "; "
        << (r.unbudgeted.count(name) ? std::string("none (noThrow)") : fixed(std::chrono::duration<double, std::milli>(budgetOf(name)).count(), 0) + " ms")
        << "\n";
  }
  for (const auto& e : r.examples) out << "  FAILED " << e << "\n";
  out << "  time: " << fixed(r.seconds, 1) << " s (" << fixed(r.seconds > 0 ? static_cast<double>(r.ticks) / r.seconds : 0.0, 0)
      << " ticks/s)\n"
      << (r.passed() ? "campaign PASSED\n" : "campaign FAILED\n");
}

nlohmann::json contextJson(const std::vector<ContextTick>& ticks) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& t : ticks) {
    out.push_back({{"tick", t.tick}, {"time", t.time}, {"speed", t.speed}, {"behavior", t.behavior}, {"faults", t.faults}});
  }
  return out;
}

void printJson(std::ostream& out, const ClosedLoopOptions& o, const Report& r) {
  nlohmann::json j;
  j["graph"] = "full";
  j["seed"] = o.seed;
  j["maps"] = o.maps;
  j["faultRate"] = o.faultRate;
  j["breachRate"] = o.breachRate;
  j["ticks"] = r.ticks;
  j["ticksContractsKept"] = r.keptTicks;
  j["ticksWithBreach"] = r.breachTicks;
  j["simulatedSeconds"] = r.simSeconds;
  for (const auto& d : r.drives) {
    j["drives"].push_back({{"name", d.name}, {"ticks", d.ticks}, {"distance_m", d.distance}, {"end", d.end},
                           {"collisions", d.collisions}, {"beforeStop", contextJson(d.beforeStop)},
                           {"lastRejections", d.lastRejections}});
  }
  for (std::size_t k = 0; k < kFaults; ++k) {
    j["faultsInjected"][kFaultKeys[k]] = r.injected[k];
    j["faultsTookEffect"][kFaultKeys[k]] = r.fired[k];
  }
  j["budgetOverrunsCaught"] = r.overrunsCaught;
  j["budgetOverrunsReal"] = r.overrunsReal;
  j["ticksWithoutDecision"] = r.noDecisionKept;
  j["ticksWithoutDecisionUnderBreach"] = r.noDecisionBreach;
  j["failedCommandDecisions"] = r.failedCommandDecided;
  j["runtimeCheckFailures"] = r.invariantsKept;
  j["runtimeCheckFailuresUnderBreach"] = r.invariantsBreach;
  j["crashes"] = r.crashes;
  j["crashDetails"] = r.crashDetails;
  j["breachesTookEffect"] = r.breachesFired;
  j["breachesByBehavior"] = r.breachesByBehavior;
  j["breachesMissed"] = r.monitorMissed;
  j["flaggedWithoutBreach"] = r.flaggedUnexplained;
  j["flaggedEstimatorOnNoThrowOption"] = r.flaggedEstimator;
  j["collisions"] = nlohmann::json::array();
  for (const auto& c : r.collisions) {
    j["collisions"].push_back({{"drive", c.drive}, {"tick", c.tick}, {"detail", c.detail}, {"egoSpeed", c.egoSpeed},
                               {"objectAhead_m", c.along}, {"objectLeft_m", c.across}, {"before", contextJson(c.before)}});
  }
  j["behaviorSeconds"] = r.behaviorSeconds;
  j["offroadTicks"] = r.offroadTicks;
  j["redLightViolations"] = r.redLights;
  for (const auto& [name, t] : r.timing) {
    j["behaviorTimeMs"][name] = {{"median", quantile(t.ms, 0.5)}, {"p99", quantile(t.ms, 0.99)}, {"max", quantile(t.ms, 1.0)},
                                 {"ticks", t.ms.size()},
                                 {"budget", r.unbudgeted.count(name) ? nlohmann::json(nullptr)
                                                                     : nlohmann::json(std::chrono::duration<double, std::milli>(budgetOf(name)).count())}};
  }
  j["failures"] = r.examples;
  j["seconds"] = r.seconds;
  j["passed"] = r.passed();
  out << j.dump(2) << "\n";
}

}  // namespace

int runClosedLoopCampaign(const ClosedLoopOptions& options) {
  ClosedLoopOptions o = options;
  if (o.maps.empty()) o.maps.push_back("town");
  Report report;
  if (!o.traceDir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.traceDir, ec);
    if (ec) {
      std::cerr << "arbiter campaign: " << o.traceDir << ": " << ec.message() << "\n";
      return kExitBadInput;
    }
  }
  try {
    report = ClosedLoop(o).run();
  } catch (const sim::DriveInputError& e) {
    std::cerr << "arbiter campaign: " << e.what() << "\n";
    return kExitBadInput;
  }
  if (o.json) {
    printJson(std::cout, o, report);
  } else {
    printText(std::cout, o, report);
  }
  return report.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace arbiter::tools

#else

namespace arbiter::tools {
int runClosedLoopCampaign(const ClosedLoopOptions&) {
  std::cerr << "arbiter campaign: --graph full runs the closed loop, which needs the simulator; this build has none\n";
  return kExitBadInput;
}
}  // namespace arbiter::tools

#endif
