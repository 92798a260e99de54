#include "arbiter/properties/harness.hpp"

#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace arbiter::properties {

namespace {

using Counters = std::shared_ptr<std::vector<arb::CallCounts>>;

// The abstract verifier, counting its calls per behavior (V1, V2).
arb::Verifier<arb::AbstractInputs, arb::AbstractCommand> verifierFor(bool throws, Counters counts) {
  return [throws, counts](const arb::AbstractInputs&, const arb::AbstractCommand& c, arb::Time) {
    if (c.leaf >= 0 && static_cast<std::size_t>(c.leaf) < counts->size()) ++(*counts)[static_cast<std::size_t>(c.leaf)].verify;
    if (c.accepted) return arb::Verdict::accept();
    if (throws) throw std::runtime_error("scripted verifier fault");
    return arb::Verdict::reject("rejected by the tick's inputs");
  };
}

bool sameDouble(double a, double b) noexcept { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

bool sameCommand(const std::optional<arb::AbstractCommand>& a, const std::optional<arb::AbstractCommand>& b) noexcept {
  if (a.has_value() != b.has_value()) return false;
  return !a || (a->leaf == b->leaf && a->accepted == b->accepted && sameDouble(a->cost, b->cost));
}

Harness::Harness(arb::GraphStructure structure, HarnessOptions options)
    : structure_(std::move(structure)), log_(std::make_shared<std::vector<arb::LifecycleEvent>>()) {
  auto built = structure_;
  if (options.stripContracts) {
    for (auto& n : built) n.contracts = arb::Contracts{.alwaysInvocable = false, .neverCommits = false,
                                                      .trusted = n.contracts.trusted, .noThrow = false};
  }
  counts_->resize(structure_.size());
  using Env = arb::AbstractInputs;
  using Cmd = arb::AbstractCommand;
  auto log = log_;
  auto counts = counts_;
  auto root = arb::buildFromStructure<Env, Cmd>(
      built,
      [&](const arb::NodeInfo& info, std::int32_t index) {
        auto b = std::make_shared<arb::AbstractBehavior>(info.name, index, info.contracts, log);
        behaviors_.push_back(b.get());
        return b;
      },
      // The abstract estimator, counting its calls per option (K1, S1).
      [&](const arb::NodeInfo&, std::int32_t option) -> arb::CostEstimator<Env, Cmd> {
        return [counts, option](const Env&, const Cmd& c, arb::Time) {
          ++(*counts)[static_cast<std::size_t>(option)].estimate;
          return arb::abstractCost(c);
        };
      },
      log);  // arbitrators log their notifications too (L1, L2 across levels)
  graph_ = std::make_unique<arb::AbstractGraph>(std::move(root), verifierFor(options.verifierThrows, counts_));
}

TickRecord Harness::tick(const arb::AbstractInputs& inputs, double time) {
  TickRecord r;
  r.time = time;
  r.inputs = inputs;
  r.before = graph_->state();
  log_->clear();
  for (auto& c : *counts_) c = arb::CallCounts{};
  for (auto* b : behaviors_) b->resetCalls();
  try {
    const auto decision = graph_->tick(inputs, arb::Time{time});
    r.command = decision.command;
    r.leaf = decision.leaf;
    r.reason = std::string(decision.reason.view());
  } catch (const std::exception& e) {
    r.escaped = true;
    r.escapedWhat = e.what();
  } catch (...) {
    r.escaped = true;
    r.escapedWhat = "unknown exception";
  }
  r.trace = graph_->trace();
  r.after = graph_->state();
  r.events = *log_;
  r.pathAfter = graph_->activePath();
  r.calls.resize(structure_.size());
  for (std::size_t i = 0; i < structure_.size(); ++i) {
    if (const auto* b = dynamic_cast<const arb::AbstractBehavior*>(&graph_->node(static_cast<std::int32_t>(i)))) {
      r.calls[i] = b->callsAt(arb::Time{time});
    }
    r.calls[i].verify = (*counts_)[i].verify;
    r.calls[i].estimate = (*counts_)[i].estimate;
  }
  return r;
}

std::vector<arb::LifecycleEvent> Harness::reset(double time) {
  log_->clear();
  graph_->reset(arb::AbstractInputs{std::vector<arb::LeafInputs>(structure_.size())}, arb::Time{time});
  return *log_;
}

Run runTable(const arb::GraphStructure& structure, const std::vector<arb::AbstractInputs>& table,
             const RunOptions& options) {
  Run run;
  run.structure = structure;
  Harness h(structure, options.harness);
  if (options.start) h.restore(*options.start);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double time = k < options.times.size() ? options.times[k] : options.startTime + static_cast<double>(k);
    run.ticks.push_back(h.tick(table[k], time));
    if (run.ticks.back().escaped) break;
  }
  return run;
}

bool sameDefinedState(const arb::GraphState& a, const arb::GraphState& b) noexcept {
  if (a.rootInControl != b.rootInControl || a.activeOption != b.activeOption || a.rng != b.rng || a.tick != b.tick) {
    return false;
  }
  if (a.activeSince.size() != b.activeSince.size()) return false;
  for (std::size_t i = 0; i < a.activeSince.size(); ++i) {
    if (a.activeOption[i] >= 0 && a.activeSince[i] != b.activeSince[i]) return false;
  }
  return true;
}

std::string differences(const TickRecord& a, const TickRecord& b) {
  std::ostringstream os;
  if (a.escaped != b.escaped) os << "escaped exception differs; ";
  if (!sameCommand(a.command, b.command)) os << "command differs; ";
  if (a.leaf != b.leaf) os << "leaf " << a.leaf << " vs " << b.leaf << "; ";
  if (a.reason != b.reason) os << "reason '" << a.reason << "' vs '" << b.reason << "'; ";
  if (!sameDefinedState(a.after, b.after)) os << "state after the tick differs; ";
  if (a.events != b.events) os << "lifecycle notifications differ; ";
  if (a.pathAfter != b.pathAfter) os << "active path differs; ";
  if (a.trace.decided != b.trace.decided || a.trace.selectedLeaf != b.trace.selectedLeaf ||
      a.trace.summary != b.trace.summary || a.trace.nodes.size() != b.trace.nodes.size()) {
    os << "trace header differs; ";
  }
  for (std::size_t i = 0; i < a.trace.nodes.size() && i < b.trace.nodes.size(); ++i) {
    const auto& x = a.trace.nodes[i];
    const auto& y = b.trace.nodes[i];
    const bool same = x.invocation == y.invocation && x.commitment == y.commitment && x.outcome == y.outcome &&
                      x.reason == y.reason && x.exception == y.exception && x.hasCost == y.hasCost &&
                      sameDouble(x.cost, y.cost) && sameDouble(x.effectiveCost, y.effectiveCost) &&
                      x.activeBefore == y.activeBefore && x.activeAfter == y.activeAfter &&
                      x.gainedControl == y.gainedControl && x.lostControl == y.lostControl &&
                      x.selection == y.selection && x.selectedOption == y.selectedOption &&
                      x.violations == y.violations;
    if (!same) os << "trace of node " << i << " differs; ";
  }
  return os.str();
}

}  // namespace arbiter::properties
