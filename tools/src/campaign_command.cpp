// `arbiter campaign`: the fault-injection campaign (docs/reliability.md). Random well-formed
// abstract graphs from the property generators (properties/generators.hpp) run through the real
// kernel while faults are drawn per tick: conditions, commands, cost estimators, the verifier,
// gainControl and loseControl that throw, NaN costs, and behaviors overrunning their time budget
// (behaviors/time_budget.hpp). On ticks where every declared contract holds, each tick must
// yield a verified or trusted command (I1) and nothing may escape a tick (S3, D2); deliberate
// contract breaches are injected on other ticks, and the kernel's run-time monitor must report
// every one that took effect.

#include "arbiter/tools/subcommand.hpp"

#include "campaign_closed_loop.hpp"

#if defined(ARBITER_HAVE_PROPERTIES) && defined(ARBITER_HAVE_BEHAVIORS)

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iomanip>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <rapidcheck.h>

#include "arbiter/arbitration/arbitration.hpp"
#include "arbiter/behaviors/time_budget.hpp"
#include "arbiter/properties/generators.hpp"

namespace arbiter::tools {
namespace {

namespace arb = arbiter::arbitration;
namespace props = arbiter::properties;
using namespace std::chrono_literals;

// ----- what is injected ------------------------------------------------------------------------

enum class FaultKind : std::uint8_t {
  InvocationThrows,
  CommitmentThrows,
  CommandThrows,
  EstimatorThrows,
  EstimatorNaN,
  VerifierThrows,
  GainControlThrows,
  LoseControlThrows,
  BudgetOverrun,
};
constexpr std::size_t kFaultKinds = 9;
constexpr std::array<const char*, kFaultKinds> kFaultNames = {
    "invocation throws", "commitment throws", "command throws", "cost estimator throws", "NaN cost",
    "verifier throws",   "gainControl throws", "loseControl throws", "time budget overrun"};
constexpr std::array<const char*, kFaultKinds> kFaultKeys = {
    "invocationThrows", "commitmentThrows", "commandThrows",     "estimatorThrows", "nanCost",
    "verifierThrows",   "gainControlThrows", "loseControlThrows", "budgetOverrun"};

/// A deliberate breach of a declared contract (C1, C2, C4 of docs/semantics.md).
enum class Breach : std::uint8_t { None, NotInvocable, Committed, Threw };

struct NodePlan {
  arb::LeafInputs base;  ///< conditions, verdict and cost from props::genInputs
  std::optional<FaultKind> fault;
  Breach breach = Breach::None;
};

struct Counters {
  std::array<std::uint64_t, kFaultKinds> injected{};
  std::array<std::uint64_t, kFaultKinds> fired{};  ///< the faulty code ran (conditions are lazy, S2)
  std::uint64_t breachesFired = 0;
};

/// The environment of a campaign tick: the plan of every node.
struct TickEnv {
  std::vector<NodePlan> nodes;
};

struct Command {
  std::int32_t leaf = -1;
  bool accepted = true;
  double cost = 0.0;
};

// The budget every behavior gets in the abstract campaign (the closed loop uses the values of
// docs/reliability.md); an overrun makes its command "take" twice as long on the fake clock.
constexpr std::chrono::nanoseconds kAbstractBudget = 20ms;

class FaultyBehavior final : public arb::Behavior<TickEnv, Command> {
 public:
  FaultyBehavior(const arb::NodeInfo& info, std::int32_t index, Counters& counters, std::chrono::nanoseconds& clock)
      : Behavior(info.name, info.contracts), index_(index), counters_(counters), clock_(clock) {}

  bool invocation(const TickEnv& env, arb::Time) override {
    const auto& p = plan(env);
    if (p.breach == Breach::NotInvocable) return breached(false);
    if (p.breach == Breach::Threw) breachedThrow("invocation");
    fireIf(p, FaultKind::InvocationThrows, "invocation");
    return p.base.invocation;
  }
  bool commitment(const TickEnv& env, arb::Time) override {
    const auto& p = plan(env);
    if (p.breach == Breach::Committed) return breached(true);
    fireIf(p, FaultKind::CommitmentThrows, "commitment");
    return p.base.commitment;
  }
  Command command(const TickEnv& env, arb::Time) override {
    const auto& p = plan(env);
    if (p.breach == Breach::Threw) breachedThrow("command");
    fireIf(p, FaultKind::CommandThrows, "command");
    if (p.fault == FaultKind::BudgetOverrun) {
      ++counters_.fired[static_cast<std::size_t>(FaultKind::BudgetOverrun)];
      clock_ += 2 * kAbstractBudget;
    }
    return Command{index_, p.base.accepted, p.base.cost};
  }
  void gainControl(const TickEnv& env, arb::Time) override { fireIf(plan(env), FaultKind::GainControlThrows, "gainControl"); }
  void loseControl(const TickEnv& env, arb::Time) override { fireIf(plan(env), FaultKind::LoseControlThrows, "loseControl"); }

 private:
  const NodePlan& plan(const TickEnv& env) const { return env.nodes[static_cast<std::size_t>(index_)]; }
  void fireIf(const NodePlan& p, FaultKind kind, const char* where) {
    if (p.fault != kind) return;
    ++counters_.fired[static_cast<std::size_t>(kind)];
    throw std::runtime_error(std::string("injected fault in ") + where);
  }
  bool breached(bool value) {
    ++counters_.breachesFired;
    return value;
  }
  [[noreturn]] void breachedThrow(const char* where) {
    ++counters_.breachesFired;
    throw std::runtime_error(std::string("injected contract breach: ") + where + " of a noThrow behavior threw");
  }

  std::int32_t index_;
  Counters& counters_;
  std::chrono::nanoseconds& clock_;
};

// ----- the campaign ----------------------------------------------------------------------------

struct Options {
  std::uint64_t ticks = 1'000'000;
  std::uint64_t seed = 1;
  std::uint64_t ticksPerGraph = 500;
  double faultRate = 0.1;    ///< chance per node and tick of a fault
  double breachRate = 0.02;  ///< chance per tick of one deliberate contract breach
  bool json = false;
};

struct Example {
  std::uint64_t graph = 0;
  std::uint64_t tick = 0;
  std::string what;
  std::string structure;
};

struct Report {
  std::uint64_t graphs = 0, nodes = 0, ticks = 0;
  std::uint64_t keptTicks = 0, breachTicks = 0;
  Counters counters;
  std::uint64_t noDecisionKept = 0;    ///< must be 0 (I1)
  std::uint64_t noDecisionBreach = 0;  ///< informational: a breached contract voids I1
  std::uint64_t unverified = 0;        ///< decisions neither verified nor trusted (must be 0)
  std::uint64_t crashes = 0;           ///< exceptions out of Graph::tick (must be 0)
  std::uint64_t overrunsCaught = 0;    ///< by the TimeBudget decorators
  std::uint64_t breachesDetected = 0;  ///< ticks x nodes the kernel's monitor flagged
  std::map<std::string, std::uint64_t> breachesByBehavior;  ///< "SafeStop C4", "other behaviors C1", ...
  std::uint64_t monitorMissed = 0;     ///< breaches that took effect but were not flagged (must be 0)
  std::uint64_t flaggedEstimator = 0;  ///< C4 flags for an estimator that threw on a noThrow option
  std::uint64_t flaggedUnexplained = 0;  ///< other flags without a breach (must be 0)
  std::vector<Example> examples;       ///< first failures, for the report
  double seconds = 0.0;
  [[nodiscard]] bool passed() const { return noDecisionKept == 0 && unverified == 0 && crashes == 0 && monitorMissed == 0 &&
                                    flaggedUnexplained == 0; }
};

bool isCostOption(const arb::GraphStructure& s, std::size_t i) {
  return s[i].parent >= 0 && s[static_cast<std::size_t>(s[i].parent)].kind == arb::NodeKind::Cost;
}

// Draws the faults of one tick; at most one fault per node, only where no declared contract
// forbids it (an alwaysInvocable behavior's invocation does not throw, a noThrow behavior
// throws nowhere, a trusted one is not verified).
void drawFaults(const arb::GraphStructure& s, std::vector<NodePlan>& plan, std::mt19937_64& rng, double rate,
                Counters& counters) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<FaultKind> kinds;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (unit(rng) >= rate) continue;
    kinds.clear();
    if (isCostOption(s, i)) kinds.insert(kinds.end(), {FaultKind::EstimatorThrows, FaultKind::EstimatorNaN});
    const auto& c = s[i].contracts;
    if (s[i].kind == arb::NodeKind::Behavior && !c.noThrow) {
      if (!c.alwaysInvocable) kinds.push_back(FaultKind::InvocationThrows);
      kinds.insert(kinds.end(), {FaultKind::CommitmentThrows, FaultKind::CommandThrows, FaultKind::GainControlThrows,
                                 FaultKind::LoseControlThrows, FaultKind::BudgetOverrun});
    }
    if (s[i].kind == arb::NodeKind::Behavior && !c.trusted) kinds.push_back(FaultKind::VerifierThrows);
    if (kinds.empty()) continue;
    const auto kind = kinds[std::uniform_int_distribution<std::size_t>(0, kinds.size() - 1)(rng)];
    plan[i].fault = kind;
    ++counters.injected[static_cast<std::size_t>(kind)];
  }
}

// One deliberate breach: a behavior with a declared contract (SafeStop included) breaks it.
bool drawBreach(const arb::GraphStructure& s, std::vector<NodePlan>& plan, std::mt19937_64& rng) {
  std::vector<std::pair<std::size_t, Breach>> candidates;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& c = s[i].contracts;
    if (s[i].kind != arb::NodeKind::Behavior) continue;
    if (c.alwaysInvocable) candidates.emplace_back(i, Breach::NotInvocable);
    if (c.neverCommits) candidates.emplace_back(i, Breach::Committed);
    if (c.noThrow) candidates.emplace_back(i, Breach::Threw);
  }
  if (candidates.empty()) return false;
  const auto [node, breach] = candidates[std::uniform_int_distribution<std::size_t>(0, candidates.size() - 1)(rng)];
  plan[node].breach = breach;
  plan[node].fault.reset();
  return true;
}

const char* contractName(arb::ContractViolation v) {
  if (arb::has(v, arb::ContractViolation::NotInvocable)) return "C1 alwaysInvocable";
  if (arb::has(v, arb::ContractViolation::Committed)) return "C2 neverCommits";
  return "C4 noThrow";
}

class Campaign {
 public:
  explicit Campaign(const Options& options) : options_(options) {}

  Report run() {
    const auto start = std::chrono::steady_clock::now();
    props::ShapeConfig shape;
    shape.wellFormed = true;
    shape.allowFaults = false;  // faults are drawn here, per tick
    props::InputConfig inputs;
    inputs.allowFaults = false;
    inputs.allowSpecialCosts = false;  // NaN costs are an injected fault kind
    std::uint64_t done = 0;
    for (std::uint64_t g = 0; done < options_.ticks; ++g) {
      const rc::Random graphRandom(options_.seed * 0x9E3779B97F4A7C15ull + g);
      const int size = static_cast<int>(g % 101);  // RapidCheck's generation size, 0..100
      const auto structure = props::genGraphStructure(shape)(graphRandom, size).value();
      const auto count = std::min(options_.ticksPerGraph, options_.ticks - done);
      runGraph(g, structure, props::genInputs(structure, inputs), count, size);
      done += count;
      ++report_.graphs;
      report_.nodes += structure.size();
    }
    report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report_;
  }

 private:
  void runGraph(std::uint64_t g, const arb::GraphStructure& s, const rc::Gen<arb::AbstractInputs>& rows,
                std::uint64_t ticks, int size) {
    std::chrono::nanoseconds fakeClock{0};
    std::vector<std::shared_ptr<behaviors::TimeBudget<TickEnv, Command>>> budgets;
    auto makeBehavior = [&](const arb::NodeInfo& info, std::int32_t index) -> std::shared_ptr<arb::Behavior<TickEnv, Command>> {
      auto b = std::make_shared<FaultyBehavior>(info, index, report_.counters, fakeClock);
      if (info.contracts.noThrow) return b;  // a last resort is bounded by construction
      auto budgeted = behaviors::withTimeBudget<TickEnv, Command>(b, kAbstractBudget, [&fakeClock] { return fakeClock; });
      budgets.push_back(budgeted);
      return budgeted;
    };
    auto estimatorFor = [this](const arb::NodeInfo&, std::int32_t c) -> arb::CostEstimator<TickEnv, Command> {
      return [this, c](const TickEnv& env, const Command&, arb::Time) {
        const auto& p = env.nodes[static_cast<std::size_t>(c)];
        if (p.fault == FaultKind::EstimatorThrows) {
          ++report_.counters.fired[static_cast<std::size_t>(FaultKind::EstimatorThrows)];
          throw std::runtime_error("injected fault in a cost estimator");
        }
        if (p.fault == FaultKind::EstimatorNaN) {
          ++report_.counters.fired[static_cast<std::size_t>(FaultKind::EstimatorNaN)];
          return std::numeric_limits<double>::quiet_NaN();
        }
        return p.base.cost;
      };
    };
    arb::Verifier<TickEnv, Command> verifier = [this](const TickEnv& env, const Command& cmd, arb::Time) {
      if (env.nodes[static_cast<std::size_t>(cmd.leaf)].fault == FaultKind::VerifierThrows) {
        ++report_.counters.fired[static_cast<std::size_t>(FaultKind::VerifierThrows)];
        throw std::runtime_error("injected fault in the verifier");
      }
      return cmd.accepted ? arb::Verdict::accept() : arb::Verdict::reject("rejected by the campaign's inputs");
    };
    auto root = arb::buildFromStructure<TickEnv, Command>(s, makeBehavior, estimatorFor);
    arb::Graph<TickEnv, Command> graph(root, verifier);

    std::mt19937_64 rng(options_.seed ^ (g * 0xBF58476D1CE4E5B9ull));
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    rc::Random tickRandom(options_.seed + 0x94D049BB133111EBull * (g + 1));
    TickEnv env;
    for (std::uint64_t k = 0; k < ticks; ++k) {
      const auto row = rows(tickRandom.split(), size).value();
      env.nodes.assign(s.size(), NodePlan{});
      for (std::size_t i = 0; i < s.size(); ++i) env.nodes[i].base = row.nodes[i];
      drawFaults(s, env.nodes, rng, options_.faultRate, report_.counters);
      const bool breach = unit(rng) < options_.breachRate && drawBreach(s, env.nodes, rng);
      const auto firedBefore = report_.counters.breachesFired;
      ++report_.ticks;
      std::optional<arb::Decision<Command>> decision;
      try {
        decision = graph.tick(env, arb::Time{static_cast<double>(k)});
      } catch (const std::exception& e) {
        ++report_.crashes;
        note(g, k, std::string("exception out of the tick: ") + e.what(), s);
        continue;
      } catch (...) {
        ++report_.crashes;
        note(g, k, "unknown exception out of the tick", s);
        continue;
      }
      // A tick counts as breached only if a breach took effect (an injected breach of a condition
      // the kernel did not ask for breaks nothing).
      const bool breached = breach && report_.counters.breachesFired > firedBefore;
      breached ? ++report_.breachTicks : ++report_.keptTicks;
      checkTick(g, k, s, env, *decision, graph.trace(), breached);
    }
    for (const auto& b : budgets) report_.overrunsCaught += b->overruns();
  }

  void checkTick(std::uint64_t g, std::uint64_t k, const arb::GraphStructure& s, const TickEnv& env,
                 const arb::Decision<Command>& d, const arb::DecisionTrace& trace, bool breached) {
    bool flagged = false;
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto v = trace.nodes[i].violations;
      if (v == arb::ContractViolation::None) continue;
      const auto& p = env.nodes[i];
      if (p.breach != Breach::None) {
        flagged = true;
        ++report_.breachesDetected;
        const std::string who = s[i].name == "SafeStop" ? "SafeStop" : "other behaviors";
        ++report_.breachesByBehavior[who + " " + contractName(v)];
      } else if (s[i].contracts.noThrow && p.fault == FaultKind::EstimatorThrows && v == arb::ContractViolation::Threw) {
        // The kernel runs an option's cost estimator guarded as a call of the option, so an
        // estimator that throws on the option of a noThrow behavior is flagged as C4, although
        // C4 (docs/semantics.md) lists only the behavior's own calls. Counted apart.
        ++report_.flaggedEstimator;
      } else {
        ++report_.flaggedUnexplained;
        note(g, k, "the monitor flagged node " + s[i].name + " although it breached no contract", s);
      }
    }
    if (breached && !flagged) {
      ++report_.monitorMissed;
      note(g, k, "an injected contract breach took effect but the monitor did not flag it", s);
    }
    if (!d.decided()) {
      if (breached) {
        ++report_.noDecisionBreach;
      } else {
        ++report_.noDecisionKept;
        note(g, k, std::string("no decision: ") + d.reason.str(), s);
      }
      return;
    }
    const auto leaf = static_cast<std::size_t>(d.leaf);
    const auto& p = env.nodes[leaf];
    const bool trusted = s[leaf].contracts.trusted;
    const bool failedCommand = p.fault == FaultKind::CommandThrows || p.fault == FaultKind::BudgetOverrun;
    const bool verified = trusted || (p.base.accepted && p.fault != FaultKind::VerifierThrows);
    const bool ownCommand = d.command->leaf == d.leaf;  // the command handed out is the leaf's own
    if (!breached && (failedCommand || !verified || !ownCommand)) {
      ++report_.unverified;
      note(g, k, "decision of " + s[leaf].name + " is neither verified nor trusted (or its command failed)", s);
    }
  }

  void note(std::uint64_t g, std::uint64_t k, std::string what, const arb::GraphStructure& s) {
    if (report_.examples.size() < 5) report_.examples.push_back({g, k, std::move(what), props::showStructure(s)});
  }

  Options options_;
  Report report_;
};

// ----- command line ----------------------------------------------------------------------------

constexpr const char* kUsage =
    "usage: arbiter campaign [--graph random|full] [--ticks N] [--seed S] [--json]\n"
    "                        [--ticks-per-graph N] [--fault-rate P] [--breach-rate P]\n\n"
    "The fault-injection campaign (docs/reliability.md). --graph random (the default) draws well-formed\n"
    "random abstract graphs from the property generators and runs them through the real kernel while\n"
    "faults are injected per tick: conditions, commands, cost estimators, the verifier, gainControl and\n"
    "loseControl that throw, NaN costs, time-budget overruns (each behavior has a budget of 20 ms on a\n"
    "fake clock). On ticks where every declared contract holds, every tick must hand out a verified or\n"
    "trusted command (I1) and no exception may leave a tick; on a share of ticks a declared contract is\n"
    "broken on purpose, and the kernel's monitor must flag each breach that took effect.\n"
    "\n"
    "--graph full drives the automated-driving graph in closed loop (the simulator of `arbiter drive`)\n"
    "on each --map in turn (the town: its default route first, then random routes; a file: random\n"
    "routes), each behavior inside its time budget, with faults drawn per tick: the faults above in\n"
    "the real behaviors, cost estimators and verifier, Ipopt failing or timing out, OMPL finding no\n"
    "path, NaN or Inf in a prediction, sensor dropouts and objects that jump. It reports the ticks\n"
    "without a decision, decisions whose command failed, failed run-time checks (I1-I6), crashes\n"
    "(each must be 0), contract breaches, collisions with the ticks before each, and the time each\n"
    "behavior took.\n\n"
    "  --ticks N            ticks in all, 1..1e9 (default 1000000; full: 100000)\n"
    "  --seed S             seed of the graphs, inputs and faults, 0..2^64-1 (default 1)\n"
    "  --ticks-per-graph N  random: ticks on each random graph, 1..1e9 (default 500)\n"
    "  --fault-rate P       chance per node and tick of a fault, 0..1 (default 0.1; full: 0.01, also\n"
    "                       per tick for each fault of the verifier, the planners and perception)\n"
    "  --breach-rate P      chance per tick of one contract breach, 0..1 (default 0.02; full: 0.001)\n"
    "  --map M              full: 'town' or a Lanelet2/CommonRoad file; repeatable (default town)\n"
    "  --drive-ticks N      full: at most N ticks per drive, 1..1e9 (default 3000)\n"
    "  --trace DIR          full: each drive's trace to DIR/drive-<n>.jsonl (arbiter view reads it)\n"
    "  --json               the report as JSON on stdout\n\n"
    "exit codes: 0 every check held, 1 a check failed, 2 bad usage or a map that cannot be driven\n";

// Decimal digits only (no sign, no hex, no exponent), within [lo, hi].
std::optional<std::uint64_t> parseCount(std::string_view text, std::uint64_t lo, std::uint64_t hi) {
  if (text.empty() || text.size() > 20) return std::nullopt;
  std::uint64_t value = 0;
  for (const char ch : text) {
    if (ch < '0' || ch > '9') return std::nullopt;
    const auto digit = static_cast<std::uint64_t>(ch - '0');
    if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) return std::nullopt;
    value = value * 10 + digit;
  }
  if (value < lo || value > hi) return std::nullopt;
  return value;
}

std::optional<double> parseProbability(std::string_view text) {
  std::istringstream in{std::string(text)};
  double value = 0.0;
  in >> std::noskipws >> value;
  if (!in || !in.eof() || !std::isfinite(value) || value < 0.0 || value > 1.0) return std::nullopt;
  if (text.find_first_of("xXpP") != std::string_view::npos) return std::nullopt;  // no hex floats
  return value;
}

void printText(std::ostream& out, const Options& o, const Report& r) {
  out << "campaign: random well-formed abstract graphs, seed " << o.seed << "\n"
      << "  graphs: " << r.graphs << " (" << std::fixed << std::setprecision(1)
      << (r.graphs ? static_cast<double>(r.nodes) / static_cast<double>(r.graphs) : 0.0) << " nodes on average), ticks: "
      << r.ticks << " (" << r.keptTicks << " with every contract kept, " << r.breachTicks << " with a contract breached)\n"
      << "  faults by kind (injected / took effect):\n";
  for (std::size_t k = 0; k < kFaultKinds; ++k) {
    out << "    " << std::left << std::setw(24) << kFaultNames[k] << std::right << std::setw(10) << r.counters.injected[k]
        << " / " << r.counters.fired[k] << "\n";
  }
  out << "  time-budget overruns caught by the decorator: " << r.overrunsCaught << "\n"
      << "  ticks without a decision, contracts kept: " << r.noDecisionKept << " (must be 0)\n"
      << "  ticks without a decision, a contract breached: " << r.noDecisionBreach << " of " << r.breachTicks << "\n"
      << "  decisions neither verified nor trusted: " << r.unverified << " (must be 0)\n"
      << "  crashes (exceptions out of a tick): " << r.crashes << " (must be 0)\n"
      << "  contract breaches that took effect: " << r.counters.breachesFired << ", flagged by the monitor: "
      << r.breachesDetected << ", missed: " << r.monitorMissed << " (must be 0)\n";
  for (const auto& [who, n] : r.breachesByBehavior) out << "    " << who << ": " << n << "\n";
  out << "  flagged without a breach: " << r.flaggedUnexplained << " (must be 0); C4 flags for a cost estimator that\n"
      << "    threw on the option of a noThrow behavior (not a C4 breach as docs/semantics.md words it): "
      << r.flaggedEstimator << "\n";
  out << std::setprecision(1) << "  time: " << r.seconds << " s (" << std::setprecision(0)
      << (r.seconds > 0 ? static_cast<double>(r.ticks) / r.seconds : 0.0) << " ticks/s)\n";
  for (const auto& e : r.examples) {
    out << "  FAILED at graph " << e.graph << ", tick " << e.tick << ": " << e.what << "\n    graph: " << e.structure << "\n";
  }
  out << (r.passed() ? "campaign PASSED\n" : "campaign FAILED\n");
}

void printJson(std::ostream& out, const Options& o, const Report& r) {
  nlohmann::json j;
  j["graph"] = "random";
  j["seed"] = o.seed;
  j["graphs"] = r.graphs;
  j["ticks"] = r.ticks;
  j["ticksContractsKept"] = r.keptTicks;
  j["ticksWithBreach"] = r.breachTicks;
  for (std::size_t k = 0; k < kFaultKinds; ++k) {
    j["faultsInjected"][kFaultKeys[k]] = r.counters.injected[k];
    j["faultsTookEffect"][kFaultKeys[k]] = r.counters.fired[k];
  }
  j["budgetOverrunsCaught"] = r.overrunsCaught;
  j["ticksWithoutDecision"] = r.noDecisionKept;
  j["ticksWithoutDecisionUnderBreach"] = r.noDecisionBreach;
  j["unverifiedDecisions"] = r.unverified;
  j["crashes"] = r.crashes;
  j["breachesTookEffect"] = r.counters.breachesFired;
  j["breachesFlagged"] = r.breachesDetected;
  j["breachesMissed"] = r.monitorMissed;
  j["breachesByBehavior"] = r.breachesByBehavior;
  j["flaggedWithoutBreach"] = r.flaggedUnexplained;
  j["flaggedEstimatorOnNoThrowOption"] = r.flaggedEstimator;
  j["seconds"] = r.seconds;
  j["passed"] = r.passed();
  out << j.dump(2) << "\n";
}

int runCampaign(Args args) {
  Options o;
  ClosedLoopOptions closed;
  bool ticksGiven = false, faultRateGiven = false, breachRateGiven = false;
  std::string graph = "random";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&]() -> std::optional<std::string_view> {
      if (i + 1 >= args.size()) return std::nullopt;
      return args[++i];
    };
    auto bad = [&](std::string_view what) {
      std::cerr << "arbiter campaign: " << a << ": " << what << "\n";
      return kExitBadInput;
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return kExitOk;
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--graph") {
      const auto v = value();
      if (!v || (*v != "random" && *v != "full")) return bad("expected 'random' or 'full'");
      graph = std::string(*v);
    } else if (a == "--ticks" || a == "--ticks-per-graph") {
      const auto v = value();
      const auto n = v ? parseCount(*v, 1, 1'000'000'000) : std::nullopt;
      if (!n) return bad("expected a whole number of ticks from 1 to 1000000000");
      (a == "--ticks" ? o.ticks : o.ticksPerGraph) = *n;
      ticksGiven = ticksGiven || a == "--ticks";
    } else if (a == "--drive-ticks") {
      const auto v = value();
      const auto n = v ? parseCount(*v, 1, 1'000'000'000) : std::nullopt;
      if (!n) return bad("expected a whole number of ticks from 1 to 1000000000");
      closed.driveTicks = *n;
    } else if (a == "--trace") {
      const auto v = value();
      if (!v || v->empty()) return bad("expected a directory");
      closed.traceDir = std::string(*v);
    } else if (a == "--map") {
      const auto v = value();
      if (!v || v->empty()) return bad("expected 'town' or a map file");
      closed.maps.emplace_back(*v);
    } else if (a == "--seed") {
      const auto v = value();
      const auto n = v ? parseCount(*v, 0, std::numeric_limits<std::uint64_t>::max()) : std::nullopt;
      if (!n) return bad("expected a decimal seed from 0 to 18446744073709551615");
      o.seed = *n;
    } else if (a == "--fault-rate" || a == "--breach-rate") {
      const auto v = value();
      const auto p = v ? parseProbability(*v) : std::nullopt;
      if (!p) return bad("expected a probability from 0 to 1");
      (a == "--fault-rate" ? o.faultRate : o.breachRate) = *p;
      (a == "--fault-rate" ? faultRateGiven : breachRateGiven) = true;
    } else {
      std::cerr << "arbiter campaign: unknown option '" << a << "'\n\n" << kUsage;
      return kExitBadInput;
    }
  }
  if (graph == "full") {
    if (ticksGiven) closed.ticks = o.ticks;
    if (faultRateGiven) closed.faultRate = o.faultRate;
    if (breachRateGiven) closed.breachRate = o.breachRate;
    closed.seed = o.seed;
    closed.json = o.json;
    return runClosedLoopCampaign(closed);
  }
  if (!closed.maps.empty() || closed.driveTicks != ClosedLoopOptions{}.driveTicks || !closed.traceDir.empty()) {
    std::cerr << "arbiter campaign: --map, --drive-ticks and --trace go with --graph full\n";
    return kExitBadInput;
  }
  const Report report = Campaign(o).run();
  if (o.json) {
    printJson(std::cout, o, report);
  } else {
    printText(std::cout, o, report);
  }
  return report.passed() ? kExitOk : kExitCheckFailed;
}

}  // namespace
}  // namespace arbiter::tools

ARBITER_SUBCOMMAND(campaign, "inject faults into random graphs and check that every tick still decides",
                   arbiter::tools::runCampaign);

#endif
