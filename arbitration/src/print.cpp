#include "arbiter/arbitration/print.hpp"

#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>

namespace arbiter::arbitration {

std::string_view toString(Truth value) noexcept {
  switch (value) {
    case Truth::NotEvaluated: return "-";
    case Truth::False: return "false";
    case Truth::True: return "true";
  }
  return "?";
}

std::string_view toString(Outcome value) noexcept {
  switch (value) {
    case Outcome::NotEvaluated: return "not evaluated";
    case Outcome::Accepted: return "accepted";
    case Outcome::Rejected: return "rejected";
    case Outcome::CommandThrew: return "command threw";
    case Outcome::VerifierThrew: return "verifier threw";
    case Outcome::CostFailed: return "cost failed";
    case Outcome::NoDecision: return "no decision";
  }
  return "?";
}

namespace {

std::string contractsText(const Contracts& c) {
  std::string text;
  const auto add = [&](bool on, const char* name) {
    if (!on) return;
    if (!text.empty()) text += ",";
    text += name;
  };
  add(c.alwaysInvocable, "always-invocable");
  add(c.neverCommits, "never-commits");
  add(c.trusted, "trusted");
  add(c.noThrow, "no-throw");
  return text;
}

std::string violationsText(ContractViolation v) {
  std::string text;
  const auto add = [&](ContractViolation bit, const char* name) {
    if (!has(v, bit)) return;
    if (!text.empty()) text += ", ";
    text += name;
  };
  add(ContractViolation::NotInvocable, "declared always-invocable but was not");
  add(ContractViolation::Committed, "declared never-commits but committed");
  add(ContractViolation::Threw, "declared no-throw but threw");
  add(ContractViolation::CostNotFinite, "declared finite costs but an estimate was NaN or threw");
  return text;
}

void indent(std::ostream& out, const NodeInfo& info) { out << std::string(2 * static_cast<std::size_t>(info.depth), ' '); }

std::string header(const NodeInfo& info) {
  std::ostringstream s;
  s << info.name;
  if (info.kind != NodeKind::Behavior) s << " [" << toString(info.kind) << "]";
  return s.str();
}

}  // namespace

void printStructure(std::ostream& out, const GraphStructure& structure) {
  for (const auto& info : structure) {
    indent(out, info);
    out << header(info);
    if (info.flags.interruptable()) out << "  interruptable";
    if (info.parent >= 0 && structure[static_cast<std::size_t>(info.parent)].kind == NodeKind::Random) {
      out << "  weight=" << info.weight;
    }
    const auto contracts = contractsText(info.contracts);
    if (!contracts.empty()) out << "  {" << contracts << "}";
    if (info.kind == NodeKind::Cost) out << "  hysteresis=" << info.hysteresis << " min-dwell=" << info.minDwell << "s";
    if (info.kind == NodeKind::Random) out << "  seed=" << info.seed;
    out << '\n';
  }
}

void printTrace(std::ostream& out, const GraphStructure& structure, const DecisionTrace& trace,
                const PrintOptions& options) {
  const char* bold = options.colour ? "\033[1m" : "";
  const char* dim = options.colour ? "\033[2m" : "";
  const char* red = options.colour ? "\033[31m" : "";
  const char* reset = options.colour ? "\033[0m" : "";
  out << bold << "tick " << trace.tick << "  t=" << std::fixed << std::setprecision(2) << trace.time.count() << "s  "
      << (trace.decided ? "decision: " : "") << trace.summary << reset << '\n';
  std::streamsize oldPrecision = out.precision(2);
  for (std::size_t i = 0; i < structure.size() && i < trace.nodes.size(); ++i) {
    const auto& info = structure[i];
    const auto& r = trace.nodes[i];
    const bool touched = r.invocation != Truth::NotEvaluated || r.commitment != Truth::NotEvaluated ||
                         r.outcome != Outcome::NotEvaluated || r.activeBefore || r.lostControl;
    if (!touched && !options.showUnevaluated) continue;
    const char mark = r.gainedControl ? '+' : r.activeAfter ? '>' : r.lostControl ? '-' : ' ';
    out << (r.activeAfter ? bold : touched ? "" : dim) << mark << ' ';
    indent(out, info);
    out << header(info) << reset << "  ";
    if (!touched) {
      out << dim << "(not evaluated)" << reset << '\n';
      continue;
    }
    out << "inv=" << toString(r.invocation) << " com=" << toString(r.commitment);
    if (r.outcome != Outcome::NotEvaluated) {
      out << "  " << (r.failed() ? red : "") << toString(r.outcome) << reset;
      if (!r.reason.empty()) out << " (" << r.reason << ")";
    }
    if (r.hasCost) {
      out << "  cost=" << r.cost;
      if (r.effectiveCost != r.cost) out << " effective=" << r.effectiveCost;
    }
    if (!r.exception.empty()) out << "  " << red << "exception: " << r.exception << reset;
    if (r.violations != ContractViolation::None) out << "  " << red << "CONTRACT: " << violationsText(r.violations) << reset;
    if (r.gainedControl) out << "  [gains control]";
    if (r.lostControl) out << "  [loses control]";
    out << '\n';
  }
  out.precision(oldPrecision);
  out.unsetf(std::ios_base::floatfield);
}

}  // namespace arbiter::arbitration
