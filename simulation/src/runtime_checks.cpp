#include "arbiter/simulation/runtime_checks.hpp"

namespace arbiter::simulation {

namespace arb = arbitration;

RuntimeChecks::RuntimeChecks(arb::GraphStructure structure)
    : structure_(std::move(structure)), inControl_(structure_.size(), false) {}

arb::AbstractInputs RuntimeChecks::inputsFrom(const arb::GraphStructure& structure, const arb::DecisionTrace& trace) {
  arb::AbstractInputs in;
  in.nodes.resize(structure.size());
  for (std::size_t i = 0; i < structure.size() && i < trace.nodes.size(); ++i) {
    if (structure[i].kind != arb::NodeKind::Behavior) continue;
    const auto& r = trace.nodes[i];
    auto& v = in.nodes[i];
    v.invocation = r.invocation == arb::Truth::True;
    v.commitment = r.commitment == arb::Truth::True;
    v.accepted = r.outcome == arb::Outcome::Accepted;
    v.cost = r.hasCost ? r.cost : 0.0;
    if (r.outcome == arb::Outcome::CommandThrew) v.fault = arb::Fault::CommandThrows;
    else if (!r.exception.empty()) v.fault = arb::Fault::InvocationThrows;
  }
  return in;
}

std::vector<verification::RuntimeViolation> RuntimeChecks::check(const arb::GraphState& before,
                                                                 const arb::DecisionTrace& trace) {
  auto out = verification::checkTick(structure_, before, trace);
  // I6: lifecycle.
  for (std::size_t i = 0; i < structure_.size() && i < trace.nodes.size(); ++i) {
    const auto& r = trace.nodes[i];
    const std::string name = "'" + structure_[i].name + "'";
    if (r.activeBefore != inControl_[i]) {
      out.push_back({"I6", name + (r.activeBefore ? " is in control without having gained it"
                                                  : " lost control without a loseControl")});
    }
    if (r.gainedControl && r.activeBefore) out.push_back({"I6", name + " gains control while in control"});
    if (r.lostControl && !r.activeBefore) out.push_back({"I6", name + " loses control without being in control"});
    const bool expected = (r.activeBefore && !r.lostControl) || r.gainedControl;
    if (r.activeAfter != expected) out.push_back({"I6", name + " is in control after the tick without the notification"});
    inControl_[i] = r.activeAfter;
  }
  if (trace.decided) {
    const auto leaf = static_cast<std::size_t>(trace.selectedLeaf);
    if (leaf >= trace.nodes.size() || !trace.nodes[leaf].activeAfter) {
      out.push_back({"I6", "the command handed out is not from a behavior in control"});
    }
  }
  return out;
}

}  // namespace arbiter::simulation
