// `arbiter report GRAPH.json`: the safety report of one graph (docs/safety-argument.md, made
// concrete). Runs every layer of evidence that applies to a graph file (lint, the SMT proof,
// SPIN, the RapidCheck properties on the graph), replays every counterexample through the
// kernel, and writes one Markdown file that says, claim by claim, what holds, by which
// evidence, under which assumptions, with a picture of the graph.

#include "arbiter/tools/progress.hpp"
#include "arbiter/tools/subcommand.hpp"

#if defined(ARBITER_HAVE_VERIFICATION) && defined(ARBITER_HAVE_PROPERTIES)

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "arbiter/properties/generators.hpp"
#include "arbiter/properties/runner.hpp"
#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/report.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace prop = arbiter::properties;
namespace ver = arbiter::verification;
namespace tools = arbiter::tools;
namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: arbiter report GRAPH.json [--out DIR] [--no-spin] [--compositional|--monolithic]\n"
    "                      [--runs N] [--seed S] [--json] [--drive DIR]...\n"
    "  Runs lint, the SMT proof, SPIN and the RapidCheck properties on the graph, replays\n"
    "  every counterexample through the kernel, and writes DIR/GRAPH.report.md (with\n"
    "  DIR/GRAPH.svg when Graphviz is installed, and the counterexamples as replay files).\n"
    "  --out DIR        where to write (default '.')\n"
    "  --no-spin        skip SPIN (graphs with many wide arbitrators take long)\n"
    "  --compositional  SPIN checks one model per arbitrator, whose options are free\n"
    "                   behaviors (sound for I1, I2's reach, I3-I5; may fail where the\n"
    "                   whole graph holds); the default for graphs of more than 8 behaviors\n"
    "                   or beyond SPIN's limits of one model\n"
    "  --monolithic     SPIN checks one model of the whole graph (exact, exponential in the\n"
    "                   behaviors read per tick); the default for smaller graphs\n"
    "  --runs N         cases per property (default 100; at 2,000 behaviors 100 cases of all\n"
    "                   19 properties take about a minute)\n"
    "  --seed S         the properties' random seed (default 1)\n"
    "  --json           print the claims, counterexamples and lint findings as JSON\n"
    "  --drive DIR      add the closed-loop evidence of an `arbiter drive` output folder\n"
    "                   (its summary.json and trace.jsonl; repeatable)\n"
    "exit codes: 0 every claim an engine can prove holds (I6 is tested, not proven), 1 a claim fails\n"
    "or is not established, or lint found an error, 2 bad input\n";

/// The evidence layers of docs/safety-argument.md, per claim: what the report looks up.
struct Claim {
  const char* id;
  const char* title;
  const char* rules;
  const char* unitTests;
  std::vector<std::string> smtRows;        ///< rows of verifySmt
  std::vector<std::string> spinInvariant;  ///< SpinResult::invariant values
  std::vector<std::string> properties;     ///< property names of the runner
};

const std::vector<Claim>& claims() {
  static const std::vector<Claim> list{
      {"I1", "never no decision", "D1, A1, P1, A5, V2, C1, C4", "`RuleD1.*`, `RuleD2.*`, `RuleP1.*`", {"Inv", "I1"}, {"I1"},
       {"I1_NeverNoDecision"}},
      {"I2", "the fallback is selected when all else fails, and not shadowed", "P1, A5, V2",
       "`RuleA5.*`, `RuleA6.*`, `RuleV2.*`", {"I2", "I2-witness"}, {"I2"}, {"I2_FallbackSelected", "I2_FallbackNotShadowed"}},
      {"I3", "commitment respected", "A2, A3, A4, Q3", "`RuleA4.*`, `RuleA2.*`, `RuleQ3.*`", {"I3"}, {"I3"},
       {"I3_CommitmentRespected"}},
      {"I4", "only applicable (and accepted) options are selected", "A3, Q2", "`RuleA3.*`, `RuleQ2.*`, `RuleS2.*`", {"I4"},
       {"I4"}, {"I4_OnlyApplicableSelected"}},
      {"I5", "scheme order", "P1, Q2-Q4, R1-R3, K1-K4", "`RuleP1.*`, `RuleQ*.*`, `RuleR*.*`, `RuleK*.*`", {"I5"}, {"I5"},
       {"I5_PriorityOrder", "I5_SequenceProgress", "I5_CostOrder", "I5_RandomDraws"}},
      {"I6", "lifecycle", "L1-L4", "`RuleL1.*` ... `RuleL4.*`", {}, {}, {"I6_Lifecycle", "I6_LifecycleStateful"}},
  };
  return list;
}

std::string seconds(double s) {
  std::ostringstream out;
  out << std::setprecision(s < 1.0 ? 2 : 3) << s << " s";
  return out.str();
}

std::string contractsText(const arb::Contracts& c) {
  std::vector<std::string> items;
  if (c.alwaysInvocable) items.emplace_back("alwaysInvocable");
  if (c.neverCommits) items.emplace_back("neverCommits");
  if (c.trusted) items.emplace_back("trusted");
  if (c.noThrow) items.emplace_back("noThrow");
  std::string out;
  for (const auto& i : items) out += (out.empty() ? "" : ", ") + i;
  return out.empty() ? "none" : out;
}

struct SpinSummary {
  bool ran = false;
  std::string error;                           ///< SPIN could not run
  std::map<std::string, std::string> byClaim;  ///< I1..I5 -> text
  std::map<std::string, bool> holds;
  std::vector<std::string> counterexamples;    ///< Markdown lines
  std::map<std::int32_t, std::vector<std::string>> failedAt;  ///< model root -> invariants that failed there
  bool compositional = false;
};

SpinSummary runSpinLayer(const arb::GraphStructure& s, const fs::path& out, const std::string& stem, int composition) {
  SpinSummary summary;
  std::size_t behaviors = 0;
  for (const auto& n : s) behaviors += n.kind == arb::NodeKind::Behavior ? 1 : 0;
  const bool compositional = composition < 0 ? behaviors > ver::kMonolithicBehaviorLimit || !ver::spinLimitProblem(s, false).empty()
                                             : composition == 1;
  ver::SpinVerification result;
  try {
    tools::Progress progress("arbiter report: SPIN:");
    ver::SpinOptions options{(out / (stem + ".spin")).string(), 300, 20};
    options.progress = progress.callback();
    result = ver::verifyWithSpin(s, compositional, options);
  } catch (const std::exception& e) {
    summary.error = e.what();
    return summary;
  }
  summary.ran = true;
  summary.compositional = compositional;
  struct Tally {
    bool holds = true;
    std::size_t properties = 0;
    std::uint64_t transitions = 0;
    std::string failure;
  };
  std::map<std::string, Tally> tally;
  for (const auto& m : result.models) {
    for (const auto& r : m.results) {
      // The witness run is no part of a claim; only its absence is (no run selects F).
      if (r.expectViolation && r.passed) continue;
      auto& t = tally[r.invariant];
      ++t.properties;
      t.transitions += r.transitions;
      if (r.passed) continue;
      t.holds = false;
      summary.failedAt[m.node].push_back(r.invariant);
      const std::string what = !r.error.empty() ? "error: " + r.error
                               : r.expectViolation ? "no run selects the fallback"
                                                   : "violated";
      if (t.failure.empty()) t.failure = "`" + r.property + "` " + what + " (model of '" + m.name + "')";
      if (r.trail.empty() || !r.error.empty()) continue;
      std::string line = "- SPIN, `" + r.property + "` in the model of '" + m.name + "': ";
      try {
        const auto replay = ver::replayOfTrail(m.structure, r);
        const auto file = stem + ".spin." + m.name + "." + r.property + ".replay.json";
        std::ofstream(out / file) << ver::writeReplay(replay);
        bool shown = false;
        for (const auto& tick : ver::runReplay(replay)) {  // the range itself is the temporary: it lives
          for (const auto& v : tick.violations) shown = shown || v.invariant == r.invariant;
        }
        line += "trail of " + std::to_string(replay.ticks.size()) + " tick(s) in `" + file + "`; " +
                (shown ? "the kernel shows the violation" : "the kernel does not show it (docs/verification.md)");
      } catch (const std::exception& e) {
        line += std::string("no replay: ") + e.what();
      }
      summary.counterexamples.push_back(line);
    }
  }
  for (const auto& [id, t] : tally) {
    summary.holds[id] = t.holds;
    summary.byClaim[id] = t.holds ? "holds (" + std::to_string(t.properties) + " propert" + (t.properties == 1 ? "y" : "ies") +
                                        ", " + std::to_string(t.transitions) + " transitions" +
                                        (compositional ? ", compositional" : "") + ")"
                                  : "**fails**: " + t.failure;
  }
  // SPIN checks I2 on runs ("when all else fails"); "not shadowed" is a claim about every state.
  if (summary.byClaim.count("I2")) {
    summary.byClaim["I2"] = "when all else fails: " + summary.byClaim["I2"] + "; not shadowed: " +
                            (result.notShadowed == ver::SpinClaim::Violated ? "**fails** (no run selects the fallback)"
                                                                            : "not checked by SPIN (a claim about every state)");
  }
  return summary;
}

/// What a drive's output folder says about the graph it drove (summary.json, the trace's header).
struct DriveEvidence {
  std::string dir, graph, map;
  bool sameStructure = false;
  double distance = 0.0, simTime = 0.0;
  long long ticks = 0, withoutDecision = 0, invariantViolations = 0, contractBreaches = 0, collisions = 0;
  bool goalReached = false;
};

DriveEvidence readDriveEvidence(const std::string& dir, const arb::GraphStructure& s) {
  const fs::path base(dir);
  std::ifstream summaryIn(base / "summary.json");
  if (!summaryIn) throw std::runtime_error("no summary.json in it (is it the --out folder of `arbiter drive`?)");
  nlohmann::json summary;
  try {
    summary = nlohmann::json::parse(summaryIn);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("summary.json: " + std::string(e.what()));
  }
  DriveEvidence d;
  d.dir = dir;
  try {
    d.graph = summary.at("graph").get<std::string>();
    d.map = summary.at("map").get<std::string>();
    d.distance = summary.at("distance_m").get<double>();
    d.simTime = summary.at("sim_time_s").get<double>();
    d.ticks = summary.at("ticks").get<long long>();
    d.withoutDecision = summary.at("ticks_without_decision").get<long long>();
    d.invariantViolations = summary.at("invariant_violations").get<long long>();
    d.contractBreaches = summary.at("contract_breaches").get<long long>();
    d.collisions = summary.at("collisions").get<long long>();
    d.goalReached = summary.at("goal_reached").get<bool>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("summary.json: " + std::string(e.what()));
  }
  std::ifstream traceIn(base / "trace.jsonl");
  std::string header;
  if (!traceIn || !std::getline(traceIn, header)) throw std::runtime_error("no trace.jsonl in it");
  std::vector<std::string> nodes;
  try {
    const auto doc = nlohmann::json::parse(header);  // kept: a range-for over a temporary's member dangles
    for (const auto& n : doc.at("nodes")) nodes.push_back(n.get<std::string>());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("trace.jsonl: line 1: " + std::string(e.what()));
  }
  std::vector<std::string> mine;
  for (const auto& n : s) mine.push_back(n.name);
  d.sameStructure = nodes == mine;

  return d;
}

int runReport(tools::Args args) {
  std::string graphPath;
  std::string outDir = ".";
  bool spin = true;
  bool json = false;
  int composition = -1;
  prop::RunnerOptions propertyOptions;
  propertyOptions.seed = 1;
  std::vector<std::string> driveDirs;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return tools::kExitOk;
    }
    if (a == "--no-spin") {
      spin = false;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--compositional" || a == "--monolithic") {
      composition = a == "--compositional" ? 1 : 0;
    } else if (a == "--out" || a == "--runs" || a == "--seed" || a == "--drive") {
      if (i + 1 >= args.size()) {
        std::cerr << "arbiter report: " << a << " needs a value\n";
        return tools::kExitBadInput;
      }
      const std::string v(args[++i]);
      if (a == "--drive") {
        driveDirs.push_back(v);
        continue;
      }
      if (a == "--out") {
        outDir = v;
        continue;
      }
      char* end = nullptr;
      const auto number = std::strtoull(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || (a == "--runs" && (number == 0 || number > 1000000))) {
        std::cerr << "arbiter report: " << a << " needs " << (a == "--runs" ? "a count from 1 to 1000000" : "an integer")
                  << ", not '" << v << "'\n";
        return tools::kExitBadInput;
      }
      if (a == "--runs") propertyOptions.runs = static_cast<int>(number);
      if (a == "--seed") propertyOptions.seed = number;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "arbiter report: unknown option '" << a << "' (see --help)\n";
      return tools::kExitBadInput;
    } else if (graphPath.empty()) {
      graphPath = std::string(a);
    } else {
      std::cerr << "arbiter report: one graph file only\n";
      return tools::kExitBadInput;
    }
  }
  if (graphPath.empty()) {
    std::cerr << kUsage;
    return tools::kExitBadInput;
  }
  arb::GraphStructure s;
  try {
    s = ver::readGraphFile(graphPath);
  } catch (const ver::FormatError& e) {
    std::cerr << "arbiter report: " << e.what() << '\n';
    return tools::kExitBadInput;
  }
  std::vector<DriveEvidence> drives;
  for (const auto& dir : driveDirs) {
    try {
      drives.push_back(readDriveEvidence(dir, s));
    } catch (const std::exception& e) {
      std::cerr << "arbiter report: --drive " << dir << ": " << e.what() << '\n';
      return tools::kExitBadInput;
    }
  }
  const fs::path out(outDir);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "arbiter report: cannot create '" << outDir << "': " << ec.message() << '\n';
    return tools::kExitBadInput;
  }
  const std::string stem = fs::path(graphPath).stem().string();

  // The layers.
  const auto findings = ver::lint(s);
  // With --json, standard output is the JSON document alone; the text lines go nowhere.
  std::ostringstream discard;
  std::ostream& console = json ? discard : std::cout;
  nlohmann::ordered_json doc = {{"graph", graphPath}, {"nodes", s.size()}};
  nlohmann::ordered_json claimsJson = nlohmann::ordered_json::array();
  console << "arbiter report: '" << s[0].name << "' (" << s.size() << " nodes): lint, SMT" << (spin ? ", SPIN" : "")
            << ", properties (" << propertyOptions.runs << " cases each)\n";
  const auto smt = [&] {
    tools::Progress progress("arbiter report: SMT:");
    ver::EncodingOptions options;
    options.progress = progress.callback();
    return ver::verifySmt(s, options);
  }();
  std::map<std::string, const ver::CheckResult*> smtRow;
  for (const auto& r : smt.results) smtRow[r.id] = &r;
  std::vector<std::string> counterexamples;
  for (const auto& r : smt.results) {
    if (!r.counterexample) continue;
    const auto file = stem + "." + r.id + ".replay.json";
    const auto replay = ver::replayOf(s, r, ver::graphPathForReplay(graphPath, out));
    std::ofstream(out / file) << ver::writeReplay(replay);
    const auto run = ver::runReplay(replay);  // kept: a range-for over run.front() of a temporary would dangle
    bool shown = false;
    for (const auto& v : run.front().violations) shown = shown || v.invariant == r.id;
    counterexamples.push_back("- SMT, " + r.id + ": " + r.detail + ". One tick in `" + file + "`; " +
                              (shown ? "the kernel shows the violation" : "the kernel does not show it (docs/verification.md)"));
  }
  SpinSummary spinSummary;
  if (spin) spinSummary = runSpinLayer(s, out, stem, composition);
  counterexamples.insert(counterexamples.end(), spinSummary.counterexamples.begin(), spinSummary.counterexamples.end());

  std::vector<prop::PropertyOutcome> outcomes;
  propertyOptions.graph = graphPath;
  propertyOptions.outcomes = &outcomes;
  std::ostringstream propertyLog;
  const int propertyCode = prop::runProperties(
      propertyOptions, [](const std::string& path) { return ver::readGraphFile(path); }, propertyLog, propertyLog);
  std::map<std::string, const prop::PropertyOutcome*> propertyByName;
  for (const auto& o : outcomes) propertyByName[o.name] = &o;

  // The picture marks where each failed claim was found: the arbitrators of SMT's
  // counterexamples, the roots of the SPIN models that failed.
  std::map<std::int32_t, std::vector<std::string>> found;
  const auto note = [&](std::int32_t node, const std::string& what) {
    auto& list = found[node];
    if (std::find(list.begin(), list.end(), what) == list.end()) list.push_back(what);
  };
  for (const auto& r : smt.results) {
    if (r.verdict != ver::CheckResult::Verdict::Violated) continue;
    for (const auto node : r.nodes) note(node, r.id + " (SMT)");
    if (r.nodes.empty()) note(0, r.id + " (SMT)");
  }
  for (const auto& [node, ids] : spinSummary.failedAt) {
    for (const auto& id : ids) note(node, id + " (SPIN)");
  }
  ver::NodeMarks marks;
  for (const auto& [node, list] : found) {
    std::string text = "fails: ";
    for (std::size_t k = 0; k < list.size(); ++k) text += (k ? ", " : "") + list[k];
    marks[node] = text;
  }
  const auto picture = ver::toSvg(s, marks);
  if (picture) std::ofstream(out / (stem + ".svg"), std::ios::binary) << *picture;
  const bool svg = picture.has_value();

  // The report.
  bool allHold = !ver::hasErrors(findings) && smt.allHold() && propertyCode == 0;
  std::ostringstream md;
  md << "# Safety report: '" << s[0].name << "'\n\n"
     << "Graph file `" << graphPath << "`, " << s.size() << " nodes. Written by `arbiter report`; every claim is an\n"
     << "invariant of docs/semantics.md (section 11), and docs/safety-argument.md explains the layers of\n"
     << "evidence. Properties: " << propertyOptions.runs << " cases each, seed " << *propertyOptions.seed << ".\n\n";
  if (svg) {
    md << "![the graph](" << stem << ".svg)\n\n";
    if (!marks.empty()) md << "Nodes drawn in red are where a check failed (see the counterexamples below).\n\n";
  }

  md << "## Claims\n\n| claim | SMT proof (every state satisfying Inv, every input) | SPIN (every run) | "
        "properties on this graph (random condition traces) | unit tests of the rules |\n|---|---|---|---|---|\n";
  // A claim "holds" only where the SMT proof established every row of it (every state satisfying
  // Inv, every input); SPIN and the properties can refute a claim but, as run here, not establish
  // it alone (SPIN leaves I2's "not shadowed" unchecked; the properties sample). A claim no engine
  // checks exhaustively (I6) is "tested, not proven" when nothing refuted it.
  std::vector<std::string> established, testedOnly, notEstablished;
  bool anyFailed = false;
  for (const auto& c : claims()) {
    std::string smtText;
    bool claimHolds = true;         // nothing refuted it
    bool smtEstablished = !c.smtRows.empty();
    for (const auto& id : c.smtRows) {
      const auto it = smtRow.find(id);
      if (it == smtRow.end()) {
        smtEstablished = false;
        smtText += (smtText.empty() ? "" : "; ") + id + " **not run**";
        continue;
      }
      const auto& r = *it->second;
      const bool ok = r.verdict == ver::CheckResult::Verdict::Holds;
      smtEstablished = smtEstablished && ok;
      if (r.verdict == ver::CheckResult::Verdict::Violated) claimHolds = false;
      smtText += (smtText.empty() ? "" : "; ") + id + " " + (ok ? "holds" : "**" + std::string(ver::toString(r.verdict)) + "**") +
                 " (" + seconds(r.seconds) + ")";
    }
    if (c.smtRows.empty()) smtText = "not a one-tick property";
    std::string spinText = c.spinInvariant.empty() ? "the model has no notifications" : "not run (--no-spin)";
    if (!c.spinInvariant.empty() && spin && !spinSummary.ran) spinText = "could not run: " + spinSummary.error;
    const bool smtHolds = smtEstablished;
    for (const auto& id : c.spinInvariant) {
      const auto it = spinSummary.byClaim.find(id);
      if (it == spinSummary.byClaim.end()) continue;
      spinText = it->second;
      claimHolds = claimHolds && spinSummary.holds[id];
      if (!spinSummary.holds[id] && smtHolds && spinSummary.compositional) {
        spinText += " (the SMT proof holds: the compositional check is incomplete for some graphs, "
                    "docs/verification.md, 'Compositional checking'; try --monolithic)";
      }
    }
    std::string propertyText;
    for (const auto& name : c.properties) {
      const auto it = propertyByName.find(name);
      if (it == propertyByName.end()) continue;
      const auto& o = *it->second;
      std::string verdict = o.verdict == prop::PropertyOutcome::Verdict::Holds
                                ? "holds (" + std::to_string(o.cases) + " cases)"
                            : o.verdict == prop::PropertyOutcome::Verdict::Failed
                                ? "**FAILED** (case " + std::to_string(o.cases) + ")"
                                : std::string(prop::isWellFormed(s) ? "skipped" : "skipped (needs a well-formed graph)");
      if (o.verdict == prop::PropertyOutcome::Verdict::Failed) claimHolds = false;
      propertyText += (propertyText.empty() ? "" : "; ") + ("`" + name + "` ") + verdict;
    }
    const char* status = !claimHolds            ? "fails"
                         : smtEstablished         ? "holds"
                         : c.smtRows.empty()      ? "tested, not proven"
                                                  : "not established";
    if (!claimHolds) anyFailed = true;
    else if (smtEstablished) established.push_back(c.id);
    else if (c.smtRows.empty()) testedOnly.push_back(c.id);
    else notEstablished.push_back(c.id);
    console << "  " << std::left << std::setw(4) << c.id
            << (!claimHolds ? "FAILS  " : smtEstablished ? "holds  " : c.smtRows.empty() ? "tested (not proven)  " : "NOT ESTABLISHED  ")
            << c.title << '\n';
    claimsJson.push_back({{"id", c.id},
                          {"title", c.title},
                          {"holds", claimHolds && smtEstablished},
                          {"status", status},
                          {"smt", smtText},
                          {"spin", spinText},
                          {"properties", propertyText},
                          {"unit_tests", std::string(c.unitTests) + " (rules " + c.rules + ")"}});
    md << "| **" << c.id << "** " << c.title
       << (!claimHolds ? " — **fails**" : smtEstablished ? "" : c.smtRows.empty() ? " — *tested, not proven*" : " — **not established**")
       << " | " << smtText << " | "
       << spinText << " | " << propertyText << " | " << c.unitTests << " (rules " << c.rules << ") |\n";
  }
  // Exit 0 when nothing failed and every claim an engine can establish was established; a claim
  // only tested (I6) is named as such and does not fail the report, as in `arbiter verify`.
  bool driveFailed = false;  // a drive of this graph with a run-time failure (section below)
  for (const auto& d : drives) {
    driveFailed = driveFailed ||
                  (d.sameStructure && (d.withoutDecision > 0 || d.invariantViolations > 0 || d.contractBreaches > 0));
  }
  allHold = allHold && !anyFailed && notEstablished.empty() && !driveFailed;
  const auto joined = [](const std::vector<std::string>& ids) {
    std::string t;
    for (std::size_t k = 0; k < ids.size(); ++k) t += (k ? ", " : "") + ids[k];
    return t;
  };
  std::string verdictLine;
  if (!allHold) {
    verdictLine = "NOT every claim holds";
    if (!notEstablished.empty()) verdictLine += " (not established: " + joined(notEstablished) + ")";
    if (driveFailed) verdictLine += " (a drive of this graph failed a run-time check)";
  } else {
    verdictLine = (established.size() == 1 ? joined(established) + " holds" : joined(established) + " hold");
    if (!testedOnly.empty()) {
      verdictLine += "; " + joined(testedOnly) + (testedOnly.size() == 1 ? " is" : " are") +
                     " tested, not proven (no engine checks it for every state and input)";
    }
  }
  md << "\n" << (allHold ? "**" + verdictLine + "** for this graph under the assumptions below."
                         : "**" + verdictLine + "**: see the counterexamples below.")
     << "\n\n";

  if (!drives.empty()) {
    md << "## Closed-loop evidence\n\n"
       << "Drives of `arbiter drive` (docs/simulation.md): every tick ran the kernel's run-time checks of I1-I6\n"
       << "and the contract monitor. This is evidence over the ticks driven, not a proof: it says what was\n"
       << "observed on these routes, maps and seeds.\n\n"
       << "| drive | graph | this graph's structure | map | distance (m) | simulated (s) | ticks | without a decision | "
          "invariant violations | contract breaches | collisions | goal reached |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& d : drives) {
      md << "| `" << d.dir << "` | " << d.graph << " | " << (d.sameStructure ? "yes" : "no: other nodes") << " | " << d.map
         << " | " << std::fixed << std::setprecision(0) << d.distance << " | " << d.simTime << " | " << d.ticks << " | "
         << d.withoutDecision << " | " << d.invariantViolations << " | " << d.contractBreaches << " | " << d.collisions
         << " | " << (d.goalReached ? "yes" : "no") << " |\n";
      md.unsetf(std::ios::floatfield);
    }
    md << "\nA drive whose graph has other nodes than this file is evidence about that graph, not this one.\n"
       << "A tick without a decision, an invariant violation or a contract breach in a drive of this graph\n"
       << "fails the report (exit 1).\n\n";
    nlohmann::ordered_json drivesJson = nlohmann::ordered_json::array();
    for (const auto& d : drives) {
      drivesJson.push_back({{"dir", d.dir}, {"graph", d.graph}, {"same_structure", d.sameStructure}, {"ticks", d.ticks},
                            {"ticks_without_decision", d.withoutDecision}, {"invariant_violations", d.invariantViolations},
                            {"contract_breaches", d.contractBreaches}, {"collisions", d.collisions},
                            {"goal_reached", d.goalReached}});
    }
    doc["drives"] = drivesJson;
  }
  md << "## Counterexamples\n\n";
  if (counterexamples.empty()) md << "None.\n";
  for (const auto& line : counterexamples) md << line << '\n';
  if (!counterexamples.empty()) md << "\nRun one through the kernel with `arbiter replay FILE`: it prints the trace of every tick.\n";

  md << "\n## What the claims assume\n\n"
     << "**The declared contracts hold.** The checkers assume them; the kernel monitors them at run time and\n"
     << "records every breach in the decision trace.\n\n| behavior | contracts |\n|---|---|\n";
  for (const auto& n : s) {
    if (n.kind == arb::NodeKind::Behavior) md << "| " << n.name << " | " << contractsText(n.contracts) << " |\n";
  }
  md << "\n**A well-formed graph** for I1 and I2: the root a priority arbitrator whose last option is a last\n"
     << "resort (alwaysInvocable, trusted, noThrow). Lint: "
     << (findings.empty() ? "no findings." : std::to_string(findings.size()) + " finding(s):") << "\n\n";
  for (const auto& f : findings) md << "- " << f.id << " " << ver::toString(f.severity) << ": " << f.message << '\n';
  if (!findings.empty()) md << '\n';
  md << "**Behaviors, estimators and the verifier are arbitrary functions** of the tick's environment: costs are\n"
     << "free reals (SMT) or free choices (SPIN), a random draw is any applicable candidate. The limits are in\n"
     << "docs/verification.md (\"Soundness limits\") and docs/safety-argument.md.\n";

  const auto reportFile = out / (stem + ".report.md");
  std::ofstream(reportFile) << md.str();
  if (json) {
    doc["claims"] = claimsJson;
    doc["every_claim_holds"] = allHold && testedOnly.empty();
    doc["no_claim_fails"] = allHold;
    doc["tested_not_proven"] = testedOnly;
    doc["counterexamples"] = counterexamples;
    nlohmann::ordered_json lintJson = nlohmann::ordered_json::array();
    for (const auto& f : findings) {
      lintJson.push_back({{"id", f.id}, {"severity", ver::toString(f.severity)}, {"message", f.message}});
    }
    doc["lint"] = lintJson;
    doc["report"] = reportFile.string();
    doc["picture"] = svg ? (out / (stem + ".svg")).string() : std::string();
    std::cout << doc.dump(2) << '\n';
  }
  console << verdictLine << "; report: " << reportFile.string()
            << (svg ? " (with " + (out / (stem + ".svg")).string() + ")" : " (no picture: Graphviz 'dot' is missing)")
            << '\n';
  return allHold ? tools::kExitOk : tools::kExitCheckFailed;
}

}  // namespace

ARBITER_SUBCOMMAND(report, "write the safety report of a graph file: every claim, its evidence, its assumptions",
                   runReport);

#endif
