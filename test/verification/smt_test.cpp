// The SMT proof: the paper's graphs verify; every broken example fails with the right
// invariant and a counterexample that the real kernel replays; the SMT-LIB export gives the
// same verdicts in the z3 and cvc5 command lines.

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <unistd.h>
#include <sstream>

#include "arbiter/verification/format.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/report.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/smt.hpp"
#include "example_graphs.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ver = arbiter::verification;
using Verdict = ver::CheckResult::Verdict;

std::set<std::string> violated(const ver::VerifyReport& r) {
  std::set<std::string> out;
  for (const auto& c : r.results) {
    if (c.verdict == Verdict::Violated) out.insert(c.id);
  }
  return out;
}

TEST(Smt, PaperGraphsHold) {
  for (const auto& g : arbiter::test::exampleGraphs()) {
    if (!g.violated.empty()) continue;
    SCOPED_TRACE(g.file);
    const auto report = ver::verifySmt(g.structure);
    for (const auto& c : report.results) {
      SCOPED_TRACE(c.id + ": " + c.detail);
      if (c.id == "I6") {
        EXPECT_EQ(c.verdict, Verdict::NotChecked);
      } else {
        EXPECT_EQ(c.verdict, Verdict::Holds);
      }
    }
  }
}

TEST(Smt, BrokenGraphsFailWithTheRightInvariantAndReplayInTheKernel) {
  for (const auto& g : arbiter::test::exampleGraphs()) {
    if (g.violated.empty()) continue;
    SCOPED_TRACE(g.file);
    const auto report = ver::verifySmt(g.structure);
    auto expected = std::set<std::string>(g.violated.begin(), g.violated.end());
    auto got = violated(report);
    got.erase("I2-witness");  // the shadowed fallback also has no witness
    EXPECT_EQ(got, expected);
    for (const auto& c : report.results) {
      if (c.verdict != Verdict::Violated || !c.counterexample) continue;
      SCOPED_TRACE(c.id + ": " + c.detail);
      const auto replay = ver::parseReplay(ver::writeReplay(ver::replayOf(g.structure, c)));
      const auto run = ver::runReplay(replay);
      ASSERT_EQ(run.size(), 1u);
      bool shown = false;
      for (const auto& v : run[0].violations) shown = shown || v.invariant == c.id;
      EXPECT_TRUE(shown) << "the kernel does not show the violation";
    }
  }
}

TEST(Smt, CounterexamplesAreShrunk) {
  for (const auto& g : arbiter::test::exampleGraphs()) {
    if (g.file != "broken-no-safestop.json") continue;
    const auto report = ver::verifySmt(g.structure);
    const auto& i1 = report.results[1];
    ASSERT_EQ(i1.id, "I1");
    ASSERT_TRUE(i1.counterexample);
    // Nothing is needed for "no decision" but an empty state and no invocable behavior.
    EXPECT_FALSE(i1.counterexample->state.rootInControl);
    for (const auto& v : i1.counterexample->inputs.nodes) {
      EXPECT_FALSE(v.invocation);
      EXPECT_FALSE(v.commitment);
      EXPECT_EQ(v.fault, arb::Fault::None);
    }
  }
}

TEST(Smt, MutatedEncodingIsNotTheKernel) {
  // Commitment ignored: an active lane change keeps control in the kernel, not in the mutant.
  const auto s = arb::describe(*arbiter::examples::experimentGraph());
  auto state = ver::initialState(s);
  state.rootInControl = true;
  state.activeOption[0] = 1;  // UrbanDriving
  state.activeOption[2] = 1;  // ChangeLaneLeft
  arb::AbstractInputs in;
  in.nodes.resize(s.size());
  in.nodes[3].invocation = true;   // FollowEgoLane
  in.nodes[4].commitment = true;   // ChangeLaneLeft, committed
  in.nodes[4].cost = 5.0;
  const auto real = ver::evaluateEncoding(s, state, in, 1.0, {});
  const auto mutant = ver::evaluateEncoding(s, state, in, 1.0, {}, ver::Mutation::IgnoreCommitment);
  ASSERT_TRUE(real.satisfiable);
  ASSERT_TRUE(mutant.satisfiable);
  EXPECT_EQ(real.leaf, 4);
  EXPECT_EQ(mutant.leaf, 3);
}

// ----- SMT-LIB export, answered by the z3 and cvc5 command lines -----------------------------

std::string run(const std::string& command) {
  std::array<char, 4096> buffer{};
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe)) out += buffer.data();
  pclose(pipe);
  return out;
}

/// id -> "sat"/"unsat" from the echo/check-sat output.
std::map<std::string, std::string> answers(const std::string& output) {
  std::map<std::string, std::string> out;
  std::istringstream in(output);
  std::string line;
  std::string id;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    if (line.front() == '"') line = line.substr(1, line.size() - 2);
    if (line == "sat" || line == "unsat" || line == "unknown") {
      out[id] = line;
    } else {
      id = line;
    }
  }
  return out;
}

bool onPath(const char* tool) { return !run(std::string("command -v ") + tool).empty(); }

TEST(SmtLib, Z3AndCvc5AgreeWithTheInProcessCheck) {
  if (!onPath("z3") || !onPath("cvc5")) GTEST_SKIP() << "z3 or cvc5 command line missing (Debian packages z3, cvc5)";
  const auto dir = std::filesystem::temp_directory_path() / ("arbiter-smtlib-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  for (const auto& g : arbiter::test::exampleGraphs()) {
    SCOPED_TRACE(g.file);
    const auto file = dir / (g.file + ".smt2");
    std::ofstream(file) << ver::exportSmtlib(g.structure);
    const auto z3 = answers(run("z3 " + file.string()));
    const auto cvc5 = answers(run("cvc5 --incremental " + file.string()));
    EXPECT_EQ(z3, cvc5);
    const auto report = ver::verifySmt(g.structure, {.shrink = false});
    for (const auto& c : report.results) {
      if (c.id == "I6") continue;
      SCOPED_TRACE(c.id);
      // The export splits I3-I5 per arbitrator ("I5:<node>") and I2 into its reach part and one
      // shadow part per class of states ("I2-shadow:<class>"): an invariant holds iff every part
      // is unsat, except the witness and the shadow parts, which hold iff sat (some inputs
      // select the fallback from that class).
      bool holds = true;
      std::size_t parts = 0;
      for (const auto& [id, answer] : z3) {
        const bool shadowPart = c.id == "I2" && id.rfind("I2-shadow:", 0) == 0;
        const bool part = id == c.id || id.rfind(c.id + ":", 0) == 0 || shadowPart;
        if (!part) continue;
        ++parts;
        holds = holds && answer == (c.id == "I2-witness" || shadowPart ? "sat" : "unsat");
      }
      EXPECT_GT(parts, 0u);
      EXPECT_EQ(holds, c.verdict == Verdict::Holds);
    }
  }
}

}  // namespace

namespace {

TEST(Smt, HysteresisMutantDiffers) {
  const auto s = arb::describe(*arbiter::examples::experimentGraph());
  auto state = ver::initialState(s);
  state.rootInControl = true;
  state.activeOption[0] = 1;  // UrbanDriving
  state.activeOption[2] = 0;  // FollowEgoLane (interruptable)
  arb::AbstractInputs in;
  in.nodes.resize(s.size());
  in.nodes[3].invocation = true;
  in.nodes[3].cost = 0.0;
  in.nodes[4].invocation = true;
  in.nodes[4].cost = -0.5;  // cheaper, but by less than the hysteresis of 1
  const auto real = ver::evaluateEncoding(s, state, in, 1.0, {});
  const auto mutant = ver::evaluateEncoding(s, state, in, 1.0, {}, ver::Mutation::IgnoreHysteresis);
  EXPECT_EQ(real.leaf, 3);
  EXPECT_EQ(mutant.leaf, 4);
}

}  // namespace

namespace {

// Bug: the shadow check made the fallback commit, which contradicts a declared neverCommits,
// so the check was vacuous and a fallback shadowed by an always-ready option passed I2.
TEST(Smt, ShadowCheckRespectsTheFallbacksOwnContracts) {
  const auto s = ver::parseGraph(R"({"format": "arbiter-graph", "version": 1, "root": {
      "name": "Root", "kind": "priority", "options": [
        {"name": "Cruise", "kind": "behavior", "contracts": ["alwaysInvocable", "trusted", "noThrow"]},
        {"name": "SafeStop", "kind": "behavior",
         "contracts": ["alwaysInvocable", "trusted", "noThrow", "neverCommits"]}]}})");
  const auto report = ver::verifySmt(s);
  const auto i2 = std::find_if(report.results.begin(), report.results.end(), [](const auto& r) { return r.id == "I2"; });
  ASSERT_NE(i2, report.results.end());
  EXPECT_EQ(i2->verdict, Verdict::Violated) << i2->detail;
  EXPECT_NE(i2->detail.find("shadowed"), std::string::npos) << i2->detail;
  // The kernel's run-time check must recognise the same favourable inputs.
  ASSERT_TRUE(i2->counterexample);
  const auto run = ver::runReplay(ver::replayOf(s, *i2));
  ASSERT_EQ(run.size(), 1u);
  bool shown = false;
  for (const auto& v : run[0].violations) shown = shown || v.invariant == "I2";
  EXPECT_TRUE(shown) << run[0].trace.summary.str();
}

}  // namespace

namespace {

// A counterexample through a random arbitrator fixes which option it selects, not its
// generator; the replay must find a generator state under which the kernel draws the same.
// With SafeStop nested under a random arbitrator, I2 fails when the draw ends on the other
// option; for half of the seeds the recorded generator would draw SafeStop instead.
TEST(Smt, CounterexamplesThroughRandomArbitratorsReplay) {
  for (int seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto s = ver::parseGraph(R"({"format": "arbiter-graph", "version": 1, "root": {
        "name": "Root", "kind": "priority", "options": [
          {"name": "Draw", "kind": "random", "seed": )" + std::to_string(seed) + R"(, "options": [
            {"name": "Cruise", "kind": "behavior", "weight": 1.0, "contracts": ["noThrow"]},
            {"name": "SafeStop", "kind": "behavior", "weight": 1.0,
             "contracts": ["alwaysInvocable", "trusted", "noThrow"]}]}]}})");
    const auto report = ver::verifySmt(s);
    const auto i2 = std::find_if(report.results.begin(), report.results.end(), [](const auto& r) { return r.id == "I2"; });
    ASSERT_NE(i2, report.results.end());
    ASSERT_EQ(i2->verdict, Verdict::Violated);
    ASSERT_TRUE(i2->counterexample);
    const auto run = ver::runReplay(ver::replayOf(s, *i2));
    ASSERT_EQ(run.size(), 1u);
    bool shown = false;
    for (const auto& v : run[0].violations) shown = shown || v.invariant == "I2";
    EXPECT_TRUE(shown) << "the kernel drew differently: " << run[0].trace.summary.str();
  }
}

}  // namespace

namespace {

// A violation names the arbitrators it concerns, and the DOT view can mark them.
TEST(Smt, ViolationsNameTheirArbitratorsAndThePictureMarksThem) {
  const auto s = arb::describe(*arbiter::examples::experimentGraph());
  const auto report = ver::verifySmt(s, {.mutation = ver::Mutation::NoHold, .shrink = false});
  const auto i3 = std::find_if(report.results.begin(), report.results.end(), [](const auto& r) { return r.id == "I3"; });
  ASSERT_NE(i3, report.results.end());
  ASSERT_EQ(i3->verdict, Verdict::Violated);
  ASSERT_FALSE(i3->nodes.empty());
  for (const auto node : i3->nodes) {
    EXPECT_NE(s[static_cast<std::size_t>(node)].kind, arb::NodeKind::Behavior) << s[static_cast<std::size_t>(node)].name;
    EXPECT_NE(i3->detail.find("'" + s[static_cast<std::size_t>(node)].name + "'"), std::string::npos) << i3->detail;
  }
  const auto dot = ver::toDot(s, {{i3->nodes.front(), "fails: I3"}});
  const auto line = dot.find("  n" + std::to_string(i3->nodes.front()) + " [");
  ASSERT_NE(line, std::string::npos);
  const auto end = dot.find('\n', line);
  EXPECT_NE(dot.substr(line, end - line).find("fails: I3"), std::string::npos);
  EXPECT_NE(dot.substr(line, end - line).find("#d01010"), std::string::npos);
  EXPECT_EQ(ver::toDot(s).find("#d01010"), std::string::npos);
}

}  // namespace

namespace {

// Bug: the run-time shadow check took any fault of a behavior without noThrow as "as inactive
// as its contracts allow"; the proof's favourable inputs make its command throw. A behavior
// whose commitment throws still hands out an accepted command, so nothing is shadowed here.
TEST(Replay, ShadowCheckUsesTheProofsFavourableInputs) {
  const auto s = ver::parseGraph(R"({"format": "arbiter-graph", "version": 1, "root": {
      "name": "Root", "kind": "priority", "options": [
        {"name": "B", "kind": "behavior", "contracts": ["alwaysInvocable", "trusted"]},
        {"name": "F", "kind": "behavior", "contracts": ["alwaysInvocable", "trusted", "noThrow"]}]}})");
  const auto report = ver::verifySmt(s);
  for (const auto& r : report.results) {
    if (r.id == "I2") {
      EXPECT_EQ(r.verdict, Verdict::Holds) << r.detail;
    }
  }
  ver::ReplayFile replay;
  replay.structure = s;
  replay.state = ver::initialState(s);
  arb::AbstractInputs in;
  in.nodes.resize(s.size());
  in.nodes[1] = {.invocation = true, .commitment = false, .accepted = false, .cost = 0.0, .fault = arb::Fault::CommitmentThrows};
  in.nodes[2] = {.invocation = true, .commitment = true, .accepted = true, .cost = 0.0, .fault = arb::Fault::None};
  replay.ticks.push_back({0.0, in});
  const auto run = ver::runReplay(replay);
  ASSERT_EQ(run.size(), 1u);
  for (const auto& v : run[0].violations) EXPECT_NE(v.invariant, "I2") << v.message;
}

}  // namespace

namespace {

// A violation in a large graph is found as fast as a proof (docs/performance.md has the
// figures): the planted chain of plantedStructure shadows the fallback; the SMT engine says so
// with a counterexample the kernel replays, and lint says L002.
TEST(Smt, APlantedShadowInALargeRandomGraph) {
  const auto s = ver::plantedStructure(400, 1);
  EXPECT_EQ(s[1].name, "Plant.P1");
  const auto report = ver::verifySmt(s);
  EXPECT_EQ(report.shadow.verdict, Verdict::Violated) << report.shadow.detail;
  EXPECT_NE(report.shadow.detail.find("'Plant.P1' is sure to decide"), std::string::npos) << report.shadow.detail;
  for (const auto& c : report.results) {
    if (c.id == "I2") {
      ASSERT_EQ(c.verdict, Verdict::Violated);
      ASSERT_TRUE(c.counterexample);
      const auto run = ver::runReplay(ver::replayOf(s, c));
      bool shown = false;
      for (const auto& v : run.front().violations) shown = shown || v.invariant == "I2";
      EXPECT_TRUE(shown);
    } else if (c.id != "I6") {
      EXPECT_EQ(c.verdict, Verdict::Holds) << c.id << ": " << c.detail;  // nothing else is broken
    }
  }
  const auto unplanted = ver::verifySmt(ver::randomStructure(400, 1));
  EXPECT_TRUE(unplanted.allHold());
}

}  // namespace

namespace {

// Bug: a row "not checked" (the solver answered unknown) counted as holding in allHold(), so
// the command said "all invariants hold" and exited 0 for a claim nobody established.
TEST(Smt, NotCheckedIsNotHolds) {
  ver::VerifyReport report;
  report.results.push_back({"I1", "never no decision", Verdict::Holds, "smt", 0.0, {}, {}, {}});
  report.results.push_back({"I6", "lifecycle", Verdict::NotChecked, "tests", 0.0, {}, {}, {}});
  EXPECT_TRUE(report.allHold());  // I6 is no SMT claim
  report.results.push_back({"I2", "fallback", Verdict::NotChecked, "smt", 0.0, "the solver answered unknown", {}, {}});
  EXPECT_FALSE(report.allHold());
  EXPECT_FALSE(report.anyViolated());
}

}  // namespace
