// `arbiter verify GRAPH.json`: lint, then the SMT proof of Inv and I1-I5 (docs/verification.md).
// Counterexamples are shrunk, written as replay files and replayed through the real kernel.

#if defined(ARBITER_HAVE_VERIFICATION)

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "arbiter/tools/progress.hpp"
#include "arbiter/tools/subcommand.hpp"
#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/report.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

// The last line of a run whose every claim was established. I6 is no claim of the engines (the
// SMT table lists it as "not checked", SPIN's model has no lifecycle): the line must not say
// "all invariants".
constexpr const char* kEstablished =
    "I1-I5 hold (I6, the lifecycle, is a run-time property: backed by tests, not proven here)";

namespace ver = arbiter::verification;
namespace tools = arbiter::tools;

constexpr const char* kUsage =
    "usage: arbiter verify GRAPH.json [--engine smt|spin|all] [--compositional | --monolithic]\n"
    "                     [--json] [--out DIR] [--no-shrink]\n\n"
    "Lints the graph, then checks the invariants of docs/semantics.md.\n"
    "  smt  (default) proves with z3, for every state satisfying the structural invariant Inv\n"
    "       (G1): Inv is inductive, I1 never no decision, I2 fallback reachable and not shadowed,\n"
    "       I3 commitment respected, I4 only applicable options selected, I5 scheme order, and\n"
    "       that the fallback can be selected (I2-witness).\n"
    "  spin checks every run of the Promela model with SPIN (multi-tick: a committed behavior\n"
    "       stays, a sequence only moves forward, SafeStop is held while all else fails);\n"
    "       compositionally (one model per arbitrator) for graphs of more than 8 behaviors,\n"
    "       more than 250 nodes or more than 6 levels. SPIN does not check I2's 'not shadowed'\n"
    "       (it is a claim about every state, not about runs): alone it never says all hold.\n"
    "  all  both, in one table; an invariant on which they disagree is an error.\n"
    "I6 (lifecycle) is a runtime property (unit tests and RapidCheck properties back it).\n"
    "A violated invariant gets a counterexample, written to DIR (default: the current\n"
    "directory) as GRAPH.<id>.replay.json (SPIN: GRAPH.spin.<property>.replay.json) and\n"
    "replayed through the kernel; run it again with 'arbiter replay FILE'.\n\n"
    "  --engine E       smt, spin or all\n"
    "  --compositional  SPIN: one model per arbitrator (default above 8 behaviors)\n"
    "  --monolithic     SPIN: one model of the whole graph (complete, but slow for big graphs)\n"
    "  --json           print the report as JSON (smt engine)\n"
    "  --out DIR        where counterexample files (and SPIN's work folder) go\n"
    "  --no-shrink      keep SMT counterexamples as the solver found them\n\n"
    "exit: 0 every invariant holds, 1 a violation, a lint error, a disagreement or a claim the\n"
    "engine did not establish, 2 bad input (or a graph SPIN's model cannot take)\n";

std::string seconds(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(s < 0.1 ? 4 : 3) << s << " s";
  return out.str();
}

// SPIN: every model, every property, trails as replay files; with `smt`, the comparison.
int runSpinEngine(const std::string& graphPath, const arbiter::arbitration::GraphStructure& structure,
                  const std::vector<ver::Finding>& findings, const std::string& outDir, int composition,
                  const ver::VerifyReport* smt) {
  std::size_t behaviors = 0;
  for (const auto& n : structure) behaviors += n.kind == arbiter::arbitration::NodeKind::Behavior ? 1 : 0;
  // By default the whole graph in one model when it is small and SPIN can take it.
  const bool compositional = composition < 0 ? behaviors > ver::kMonolithicBehaviorLimit ||
                                                   !ver::spinLimitProblem(structure, false).empty()
                                             : composition == 1;
  if (const auto problem = ver::spinLimitProblem(structure, compositional); !problem.empty()) {
    std::cerr << "arbiter verify: " << graphPath << ": " << problem << '\n';
    return tools::kExitBadInput;
  }
  const std::string stem = std::filesystem::path(graphPath).stem().string();
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  const auto work = (std::filesystem::path(outDir) / (stem + ".spin")).string();
  ver::SpinVerification result;
  try {
    tools::Progress progress("arbiter verify --engine spin:");
    ver::SpinOptions options{work, 300, 20};
    options.progress = progress.callback();
    result = ver::verifyWithSpin(structure, compositional, options);
  } catch (const std::exception& e) {
    std::cerr << "arbiter verify: SPIN could not run: " << e.what() << '\n';
    return tools::kExitInternalError;
  }
  if (!smt) {
    std::cout << "graph " << graphPath << ": '" << structure[0].name << "', " << structure.size() << " nodes\n";
    std::cout << "lint: " << (findings.empty() ? "no findings" : std::to_string(findings.size()) + " finding(s)") << '\n';
    for (const auto& f : findings) std::cout << "  " << f.id << ' ' << ver::toString(f.severity) << ": " << f.message << '\n';
  }
  std::cout << "SPIN, " << (compositional ? "compositional (one model per arbitrator)" : "one model of the whole graph")
            << ", work folder " << work << "\n\n";
  std::cout << std::left << std::setw(28) << "model" << std::setw(34) << "property" << std::setw(11) << "verdict"
            << std::setw(9) << "states" << std::setw(13) << "transitions" << std::setw(12) << "time" << "counterexample\n";
  std::map<std::string, bool> spinHolds;  // invariant -> every property of it passed (run properties only)
  bool allPassed = true;
  for (const auto& m : result.models) {
    for (const auto& r : m.results) {
      std::string verdict = !r.error.empty()                    ? "error"
                            : r.passed                           ? (r.expectViolation ? "found" : "holds")
                            : r.bounded && !r.violated           ? "bounded"
                            : r.expectViolation                  ? "NOT FOUND"
                                                                 : "VIOLATED";
      std::string file = "-";
      if (!r.trail.empty() && !r.passed) {
        try {
          const auto replay = ver::replayOfTrail(m.structure, r);
          file = (std::filesystem::path(outDir) / (stem + ".spin." + m.name + "." + r.property + ".replay.json")).string();
          std::ofstream(file) << ver::writeReplay(replay);
        } catch (const std::exception& e) {
          file = std::string("(no replay: ") + e.what() + ")";
        }
      }
      const std::string time = m.sameAs >= 0 ? "(same as " + result.models[static_cast<std::size_t>(m.sameAs)].name + ")"
                               : r.checkedTogether ? "(with all)"
                                                   : seconds(r.seconds);
      std::cout << std::left << std::setw(28) << m.name << std::setw(34) << r.property << std::setw(11) << verdict
                << std::setw(9) << r.states << std::setw(13) << r.transitions << std::setw(12)
                << (time.size() >= 12 ? time + " " : time) << file << '\n';
      if (!r.error.empty()) std::cout << "  " << r.error << '\n';
      if (r.bounded) std::cout << "  the search reached pan's depth limit: a bounded check, not a proof\n";
      allPassed = allPassed && r.passed;
      // The witness is not part of I2's claim over runs; it only counts when it is not found.
      if (r.expectViolation) continue;
      auto [it, inserted] = spinHolds.try_emplace(r.invariant, true);
      it->second = it->second && r.passed;
    }
  }
  std::cout << "\nSPIN total " << seconds(result.seconds) << '\n';
  std::cout << "I2 not shadowed: "
            << (result.notShadowed == ver::SpinClaim::Violated
                    ? "VIOLATED: no run selects the fallback, so from the initial state no inputs do"
                    : "not checked by SPIN")
            << '\n';
  for (const auto& c : result.notChecked) std::cout << "  not checked: " << c.invariant << " (" << c.claim << "): " << c.reason << '\n';
  bool agree = true;
  bool smtOnly = false;   // the SMT proof finds a violation SPIN does not
  bool spinOnly = false;  // the other way round: never for a monolithic model (Engines.* test)
  if (smt) {
    std::cout << "\n" << std::left << std::setw(11) << "invariant" << std::setw(10) << "smt" << std::setw(10) << "spin"
              << "agreement\n";
    for (const char* id : {"I1", "I2", "I3", "I4", "I5"}) {
      bool smtHolds = true;
      bool known = false;
      if (std::string(id) == "I2") {
        known = true;  // SPIN checks I2's reach (every run); the shadow half is the SMT engine's
        smtHolds = smt->i2Reach == ver::CheckResult::Verdict::Holds;
      }
      for (const auto& r : smt->results) {
        if (r.id == id && std::string(id) != "I2") {
          known = true;
          smtHolds = smtHolds && r.verdict == ver::CheckResult::Verdict::Holds;
        }
      }
      const auto s = spinHolds.find(id);
      if (!known || s == spinHolds.end()) continue;
      const bool same = smtHolds == s->second;
      agree = agree && same;
      if (!same) (smtHolds ? spinOnly : smtOnly) = true;
      std::cout << std::left << std::setw(11) << (std::string(id) == "I2" ? "I2 reach" : id) << std::setw(10)
                << (smtHolds ? "holds" : "violated") << std::setw(10) << (s->second ? "holds" : "violated")
                << (same ? "agree" : smtHolds ? "DISAGREE (spin only)" : "DISAGREE (smt only)") << '\n';
    }
    const bool smtShadow = smt->shadow.verdict == ver::CheckResult::Verdict::Holds;
    const bool spinShadowViolated = result.notShadowed == ver::SpinClaim::Violated;
    std::cout << std::left << std::setw(11) << "I2 shadow" << std::setw(10)
              << (smtShadow ? "holds" : smt->shadow.verdict == ver::CheckResult::Verdict::Violated ? "violated" : "unknown")
              << std::setw(10) << (spinShadowViolated ? "violated" : "-") << (spinShadowViolated && smtShadow ? "DISAGREE (spin only)"
                                                                               : "only the SMT engine decides it")
              << '\n';
    if (spinShadowViolated && smtShadow) {
      agree = false;
      spinOnly = true;
    }
    if (smtOnly) {
      std::cout << "\nsmt only: the SMT proof checks every state satisfying Inv, SPIN the runs from the initial state;\n"
                   "the SMT counterexample may start from a state no run reaches (its replay file shows the state)\n";
    }
    if (spinOnly) {
      std::cout << "\nspin only: a bug in one encoding, or a compositional SPIN check that is incomplete for this\n"
                   "graph (try --monolithic; docs/verification.md, 'Compositional checking')\n";
    }
  }
  // Only what was established counts: alone, SPIN leaves I2's "not shadowed" unchecked.
  const bool established = smt ? smt->allHold() && smt->shadow.verdict == ver::CheckResult::Verdict::Holds
                               : result.notChecked.empty();
  const bool ok = allPassed && agree && !ver::hasErrors(findings) && established && result.notShadowed != ver::SpinClaim::Violated;
  const bool violated = !allPassed || !agree || ver::hasErrors(findings) || (smt && smt->anyViolated()) ||
                        result.notShadowed == ver::SpinClaim::Violated;
  std::cout << '\n'
            << (ok ? kEstablished
                   : violated ? "verification FAILED"
                              : "NOT ESTABLISHED: every property SPIN checked holds, but not every invariant was checked "
                                "(see 'not checked' above; --engine smt or all decides them)")
            << '\n';
  return ok ? tools::kExitOk : tools::kExitCheckFailed;
}

int runVerify(tools::Args args) {
  std::string graphPath;
  std::string outDir = ".";
  std::string engine = "smt";
  int composition = -1;  // -1: by size, 0: monolithic, 1: compositional
  bool json = false;
  ver::EncodingOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return tools::kExitOk;
    }
    if (a == "--json") {
      json = true;
    } else if (a == "--compositional" || a == "--monolithic") {
      composition = a == "--compositional" ? 1 : 0;
    } else if (a == "--no-shrink") {
      options.shrink = false;
    } else if (a == "--engine" || a == "--out") {
      if (i + 1 >= args.size()) {
        std::cerr << "arbiter verify: " << a << " needs a value\n";
        return tools::kExitBadInput;
      }
      const auto v = args[++i];
      if (a == "--engine" && v != "smt" && v != "spin" && v != "all") {
        std::cerr << "arbiter verify: unknown engine '" << v << "' (expected smt, spin or all)\n";
        return tools::kExitBadInput;
      }
      if (a == "--engine") engine = std::string(v);
      if (a == "--out") outDir = std::string(v);
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "arbiter verify: unknown option '" << a << "' (see --help)\n";
      return tools::kExitBadInput;
    } else if (graphPath.empty()) {
      graphPath = std::string(a);
    } else {
      std::cerr << "arbiter verify: one graph file only\n";
      return tools::kExitBadInput;
    }
  }
  if (graphPath.empty()) {
    std::cerr << kUsage;
    return tools::kExitBadInput;
  }
  arbiter::arbitration::GraphStructure structure;
  try {
    structure = ver::readGraphFile(graphPath);
  } catch (const ver::FormatError& e) {
    std::cerr << "arbiter verify: " << e.what() << '\n';
    return tools::kExitBadInput;
  }

  const auto findings = ver::lint(structure);
  if (engine == "spin") return runSpinEngine(graphPath, structure, findings, outDir, composition, nullptr);
  tools::Progress progress("arbiter verify:");
  options.progress = progress.callback();
  const auto report = ver::verifySmt(structure, options);
  progress.done();

  // Counterexample files, each replayed through the kernel at once.
  std::vector<std::string> files(report.results.size());
  std::vector<std::string> replayed(report.results.size());
  const std::string stem = std::filesystem::path(graphPath).stem().string();
  for (std::size_t i = 0; i < report.results.size(); ++i) {
    const auto& r = report.results[i];
    if (!r.counterexample) continue;
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    const auto file = (std::filesystem::path(outDir) / (stem + "." + r.id + ".replay.json")).string();
    auto replay = ver::replayOf(structure, r, ver::graphPathForReplay(graphPath, outDir));
    std::ofstream(file) << ver::writeReplay(replay);
    files[i] = file;
    try {
      const auto run = ver::runReplay(replay);
      bool shown = false;
      for (const auto& v : run.front().violations) shown = shown || v.invariant == r.id;
      replayed[i] = shown ? "the kernel shows it" : "the kernel does not show it (see docs/verification.md)";
    } catch (const std::exception& e) {
      replayed[i] = std::string("replay failed: ") + e.what();
    }
  }

  if (json) {
    std::cout << ver::verifyJson(structure, findings, report, files);
  } else {
    std::cout << "graph " << graphPath << ": '" << structure[0].name << "', " << structure.size() << " nodes\n";
    std::cout << "lint: " << (findings.empty() ? "no findings" : std::to_string(findings.size()) + " finding(s)") << '\n';
    for (const auto& f : findings) {
      std::cout << "  " << f.id << ' ' << ver::toString(f.severity) << ": " << f.message << '\n';
    }
    std::cout << "encoding: " << report.variables << " variables, " << report.assertions << " assertions, "
              << seconds(report.encodeSeconds) << "\n\n";
    std::cout << std::left << std::setw(11) << "invariant" << std::setw(12) << "verdict" << std::setw(7) << "engine"
              << std::setw(10) << "time" << "counterexample\n";
    for (std::size_t i = 0; i < report.results.size(); ++i) {
      const auto& r = report.results[i];
      std::cout << std::left << std::setw(11) << r.id << std::setw(12) << ver::toString(r.verdict) << std::setw(7)
                << r.engine << std::setw(10) << (r.engine == "smt" ? seconds(r.seconds) : "-")
                << (files[i].empty() ? "-" : files[i]) << '\n';
    }
    if (report.shadow.verdict == ver::CheckResult::Verdict::Holds) std::cout << "\nI2 " << report.shadow.detail << '\n';
    for (std::size_t i = 0; i < report.results.size(); ++i) {
      const auto& r = report.results[i];
      if (r.verdict == ver::CheckResult::Verdict::NotChecked && r.engine == "smt") {
        std::cout << '\n' << r.id << " (" << r.title << "): not checked: " << r.detail << '\n';
      }
      if (r.verdict != ver::CheckResult::Verdict::Violated) continue;
      std::cout << '\n' << r.id << " (" << r.title << "): " << r.detail << '\n';
      if (!replayed[i].empty()) std::cout << "  replay: " << replayed[i] << '\n';
    }
    if (engine == "smt") {
      const bool ok = report.allHold() && !ver::hasErrors(findings);
      std::cout << '\n'
                << (ok ? kEstablished
                    : report.anyViolated() || ver::hasErrors(findings) ? "verification FAILED"
                                                                         : "NOT ESTABLISHED: a claim was not checked (see above)")
                << '\n';
    }
  }
  if (engine == "all") {
    std::cout << "\n";
    return runSpinEngine(graphPath, structure, findings, outDir, composition, &report);
  }
  return report.allHold() && !ver::hasErrors(findings) ? tools::kExitOk : tools::kExitCheckFailed;
}

}  // namespace

ARBITER_SUBCOMMAND(verify, "check the invariants of a graph file with z3 and/or SPIN (lint first)", runVerify);

#endif
