// Graph files, replay files and trace lines (docs/graph-format.md).

#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>
#include <unistd.h>

#include "arbiter/verification/format.hpp"
#include "arbiter/verification/replay.hpp"
#include "example_graphs.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ver = arbiter::verification;

const std::filesystem::path kGraphs = std::filesystem::path(ARBITER_SOURCE_DIR) / "examples" / "graphs";

void expectSame(const arb::GraphStructure& a, const arb::GraphStructure& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    SCOPED_TRACE("node " + std::to_string(i));
    EXPECT_EQ(a[i].name, b[i].name);
    EXPECT_EQ(a[i].kind, b[i].kind);
    EXPECT_EQ(a[i].parent, b[i].parent);
    EXPECT_EQ(a[i].indexInParent, b[i].indexInParent);
    EXPECT_EQ(a[i].depth, b[i].depth);
    EXPECT_EQ(a[i].children, b[i].children);
    EXPECT_EQ(a[i].flags, b[i].flags);
    EXPECT_EQ(a[i].weight, b[i].weight);
    EXPECT_EQ(a[i].contracts, b[i].contracts);
    EXPECT_EQ(a[i].hysteresis, b[i].hysteresis);
    EXPECT_EQ(a[i].minDwell, b[i].minDwell);
    EXPECT_EQ(a[i].seed, b[i].seed);
  }
}

// examples/graphs/*.json are generated from the code; ARBITER_UPDATE_EXAMPLES=1 rewrites them.
TEST(ExampleGraphs, CommittedFilesAreTheDescribedGraphs) {
  const bool update = std::getenv("ARBITER_UPDATE_EXAMPLES") != nullptr;
  for (const auto& g : arbiter::test::exampleGraphs()) {
    SCOPED_TRACE(g.file);
    const auto text = ver::writeGraph(g.structure);
    const auto path = kGraphs / g.file;
    if (update) std::ofstream(path, std::ios::binary) << text;
    ASSERT_TRUE(std::filesystem::exists(path)) << "run with ARBITER_UPDATE_EXAMPLES=1 to write it";
    EXPECT_EQ(ver::readText(path), text) << "regenerate with ARBITER_UPDATE_EXAMPLES=1";
    expectSame(ver::readGraphFile(path), g.structure);
  }
}

TEST(GraphFormat, RandomAndCostSettingsRoundTrip) {
  arb::GraphStructure s(4);
  s[0] = {"R", arb::NodeKind::Random, -1, -1, 0, {1, 2}, {}, 1.0, {}, 0.0, 0.0, 18446744073709551615ull};
  s[1] = {"a", arb::NodeKind::Behavior, 0, 0, 1, {}, arb::OptionFlag::Interruptable, 2.5, arb::Contracts::lastResort(), 0, 0, 0};
  s[2] = {"C", arb::NodeKind::Cost, 0, 1, 1, {3}, {}, 0.125, {}, 1.5, 0.25, 0};
  s[3] = {"b", arb::NodeKind::Behavior, 2, 0, 2, {}, {}, 1.0, {.alwaysInvocable = false, .neverCommits = true}, 0, 0, 0};
  expectSame(ver::parseGraph(ver::writeGraph(s)), s);
}

struct Malformed {
  const char* json;
  const char* where;
  const char* problem;
};

TEST(GraphFormat, MalformedFilesNameThePathAndTheProblem) {
  const std::string head = R"({"format": "arbiter-graph", "version": 1, "root": )";
  const std::vector<Malformed> cases{
      {R"({"format": "arbiter-graph", "version": 1)", "", "not valid JSON at line 1"},
      {R"({"version": 1, "root": {}})", "", "missing key \"format\""},
      {R"({"format": "arbiter-graph", "version": 2, "root": {}})", "version", "unsupported version 2"},
      {R"({"format": "arbiter-graph", "version": 1})", "", "missing key \"root\""},
      {"K{\"name\": \"A\", \"kind\": \"priorty\", \"options\": []}}", "root.kind", "unknown value \"priorty\""},
      {"K{\"name\": \"A\", \"kind\": \"priority\"}}", "root", "missing key \"options\""},
      {"K{\"name\": \"A\", \"kind\": \"priority\", \"options\": [{\"name\": \"b\", \"kind\": \"behavior\"}, "
       "{\"name\": \"c\", \"kind\": \"behavior\", \"contracts\": [\"trusted\", \"alwaysInvokable\"]}]}}",
       "root.options[1].contracts[1]", "unknown contract \"alwaysInvokable\""},
      {"K{\"name\": \"A\", \"kind\": \"sequence\", \"options\": [{\"name\": \"b\", \"kind\": \"behavior\", "
       "\"flags\": [\"interruptable\"]}]}}",
       "root.options[0].flags[0]", "a sequence step cannot be interruptable"},
      {"K{\"name\": \"A\", \"kind\": \"random\", \"seed\": -3, \"options\": []}}", "root.seed", "non-negative integer"},
      {"K{\"name\": \"A\", \"kind\": \"random\", \"options\": [{\"name\": \"b\", \"kind\": \"behavior\", \"weight\": 0}]}}",
       "root.options[0].weight", "finite and > 0"},
      {"K{\"name\": \"A\", \"kind\": \"priority\", \"hysteresis\": 1, \"options\": []}}", "root.hysteresis",
       "only meaningful for a cost arbitrator"},
      {"K{\"name\": \"A\", \"kind\": \"cost\", \"hysteresis\": -1, \"options\": []}}", "root.hysteresis", "finite and >= 0"},
      {"K{\"name\": \"\", \"kind\": \"behavior\"}}", "root.name", "non-empty name"},
      {"K{\"name\": \"b\", \"kind\": \"behavior\", \"options\": []}}", "root.options", "a behavior has no options"},
      {"K{\"name\": \"b\", \"kind\": \"behavior\", \"colour\": \"red\"}}", "root", "unknown key \"colour\""},
      {"K{\"name\": 7, \"kind\": \"behavior\"}}", "root.name", "expected a string, found a number"},
  };
  for (const auto& c : cases) {
    std::string text = c.json;
    if (!text.empty() && text[0] == 'K') text = head + text.substr(1);
    SCOPED_TRACE(text);
    try {
      (void)ver::parseGraph(text, "g.json");
      ADD_FAILURE() << "no error";
    } catch (const ver::FormatError& e) {
      EXPECT_EQ(e.where(), c.where) << e.what();
      EXPECT_NE(e.problem().find(c.problem), std::string::npos) << e.what();
      EXPECT_EQ(e.file(), "g.json");
    }
  }
}

// Found by fuzzing (test/fuzz/regressions/traceJsonl): a number beyond the range of a double
// made the JSON library throw its own out_of_range error past the readers.
TEST(JsonReaders, NumberTooLargeForADoubleIsAFormatError) {
  const std::string huge = "1e99999";
  const std::vector<std::pair<std::string, std::function<void(const std::string&)>>> readers{
      {R"({"format": "arbiter-graph", "version": 1, "root": {"name": "b", "kind": "behavior", "weight": )" + huge + "}}",
       [](const std::string& t) { (void)ver::parseGraph(t, "g.json"); }},
      {R"({"format": "arbiter-replay", "version": 1, "ticks": )" + huge + "}",
       [](const std::string& t) { (void)ver::parseReplay(t, "r.json"); }},
      {R"({"tick": 2, "time": 0.0, "nodes": )" + huge + "}", [](const std::string& t) { (void)ver::parseTraceLine(t, "t.jsonl", 1); }},
  };
  for (const auto& [text, read] : readers) {
    SCOPED_TRACE(text);
    try {
      read(text);
      ADD_FAILURE() << "no error";
    } catch (const ver::FormatError& e) {
      EXPECT_NE(e.problem().find("too large for a double"), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a FormatError: " << e.what();
    }
  }
}

// A replay file from a stranger names its graph file: "graphFile": "/dev/zero" must not make the
// reader read forever, nor a directory read as an empty file.
TEST(Readers, DevicesAndDirectoriesAreFormatErrors) {
  for (const char* path : {"/dev/zero", "/"}) {
    SCOPED_TRACE(path);
    try {
      (void)ver::readGraphFile(path);
      ADD_FAILURE() << "no error";
    } catch (const ver::FormatError& e) {
      const bool named = e.problem().find("not a regular file") != std::string::npos ||
                         e.problem().find("is a directory, not a file") != std::string::npos;
      EXPECT_TRUE(named) << e.what();
    }
  }
  const std::string replay = R"({"format": "arbiter-replay", "version": 1, "graphFile": "/dev/zero", "ticks": []})";
  EXPECT_THROW((void)ver::parseReplay(replay, "r.json"), ver::FormatError);
}

TEST(GraphFormat, UnreadableFileIsAFormatError) {
  EXPECT_THROW((void)ver::readGraphFile("/nonexistent/graph.json"), ver::FormatError);
}

TEST(ReplayFormat, RoundTripAndRun) {
  ver::ReplayFile r;
  r.structure = arb::describe(*arbiter::examples::experimentGraph());
  r.state = ver::initialState(r.structure);
  r.invariant = "I1";
  r.description = "a test";
  arb::AbstractInputs in;
  in.nodes.resize(r.structure.size());
  in.nodes[1].invocation = true;  // ParkNearGoal
  in.nodes[3].cost = std::numeric_limits<double>::quiet_NaN();
  in.nodes[4].fault = arb::Fault::CommandThrows;
  r.ticks.push_back({0.5, in});
  arb::AbstractInputs second;
  second.nodes.resize(r.structure.size());
  second.nodes[6].invocation = true;  // SafeStop
  r.ticks.push_back({1.0, second});
  const auto text = ver::writeReplay(r);
  const auto back = ver::parseReplay(text);
  EXPECT_EQ(ver::writeReplay(back), text);
  EXPECT_EQ(back.state, r.state);
  EXPECT_TRUE(std::isnan(back.ticks[0].inputs.nodes[3].cost));
  EXPECT_EQ(back.ticks[0].inputs.nodes[4].fault, arb::Fault::CommandThrows);
  const auto run = ver::runReplay(back);
  ASSERT_EQ(run.size(), 2u);
  EXPECT_EQ(run[0].trace.selectedLeaf, 1);
  EXPECT_TRUE(run[0].violations.empty());
  EXPECT_TRUE(run[1].after.rootInControl);
}

TEST(ReplayFormat, InputRowsNameTheirNodes) {
  const auto g = ver::writeGraph(arb::describe(*arbiter::examples::experimentGraph()));
  const std::string text = R"({"format": "arbiter-replay", "version": 1, "graph": )" + g +
                           R"(, "ticks": [{"time": 0, "inputs": [{"node": 1, "name": "FollowEgoLane"}]}]})";
  try {
    (void)ver::parseReplay(text, "r.json");
    ADD_FAILURE() << "no error";
  } catch (const ver::FormatError& e) {
    EXPECT_EQ(e.where(), "ticks[0].inputs[0].name");
    EXPECT_NE(e.problem().find("node 1 is 'ParkNearGoal'"), std::string::npos) << e.what();
  }
}

TEST(TraceFormat, JsonLinesRoundTrip) {
  const auto s = arb::describe(*arbiter::examples::automatedDrivingGraph());
  arb::AbstractGraph graph(ver::buildReplayGraph(s), arb::abstractVerifier());
  arb::AbstractInputs in;
  in.nodes.resize(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    in.nodes[i].invocation = i % 3 == 0;
    in.nodes[i].commitment = i % 2 == 0;
    in.nodes[i].accepted = i % 5 != 0;
    in.nodes[i].cost = static_cast<double>(i % 4);
  }
  for (int t = 0; t < 3; ++t) {
    (void)graph.tick(in, arb::Time{0.1 * t});
    const auto line = ver::writeTraceLine(graph.trace());
    EXPECT_EQ(line.find('\n'), std::string::npos);
    const auto back = ver::parseTraceLine(line);
    EXPECT_EQ(ver::writeTraceLine(back), line);
    EXPECT_EQ(back.nodes.size(), s.size());
    EXPECT_EQ(back.selectedLeaf, graph.trace().selectedLeaf);
    in.nodes[4].accepted = !in.nodes[4].accepted;
  }
  EXPECT_THROW((void)ver::parseTraceLine("{\"tick\": \"x\"}", "t.jsonl", 3), ver::FormatError);
}

}  // namespace

namespace {

// The JSON Schema accepts every example graph and rejects a wrong kind (checked with Python's
// jsonschema when present; one interpreter for all files).
// Found by fuzzing (test/fuzz/regressions/traceJsonl/crash-6cb226c2...): the kernel's bounded
// texts cut a long message after a fixed number of bytes, which can split a UTF-8 character
// (a behavior's exception "Straße gesperrt ..."), and the JSON writer then threw on the invalid
// byte. A trace line must be written whatever bytes a behavior's message holds.
TEST(TraceFormat, TextsCutInsideAUtf8CharacterStillWriteAValidLine) {
  arb::DecisionTrace trace;
  trace.nodes.resize(2);
  // The exception text keeps 127 bytes and marks the cut with "..." over the last three: over
  // the offsets tried, the cut lands inside a two-byte character.
  for (std::size_t pad = 118; pad < 127; ++pad) {
    SCOPED_TRACE(pad);
    trace.nodes[0].exception.assign(std::string(pad, 'a') + "Straße gesperrt, Umleitung über die Südtangente");
    trace.nodes[1].reason.assign(std::string(pad - 30, 'b') + "\xc3");  // a lone lead byte
    trace.summary.assign(std::string(90, 'c') + "\xe2\x82");           // a cut three-byte character
    std::string line;
    ASSERT_NO_THROW(line = ver::writeTraceLine(trace));
    // Invalid bytes become U+FFFD (3 bytes), which the bounded texts may cut again when read:
    // the second rewrite is the fixed point.
    const std::string second = ver::writeTraceLine(ver::parseTraceLine(line));
    EXPECT_EQ(ver::writeTraceLine(ver::parseTraceLine(second)), second);
    EXPECT_NE(line.find("\xef\xbf\xbd"), std::string::npos);  // U+FFFD marks the cut character
  }
}

TEST(GraphFormat, ExampleGraphsValidateAgainstTheSchema) {
  const std::string probe = "python3 -c 'import jsonschema' > /dev/null 2>&1";
  if (std::system(probe.c_str()) != 0) GTEST_SKIP() << "python3 with jsonschema is not installed";
  const auto schema = std::filesystem::path(ARBITER_SOURCE_DIR) / "verification" / "schema" / "arbiter-graph.schema.json";
  const auto bad = std::filesystem::temp_directory_path() / ("arbiter-schema-bad-" + std::to_string(::getpid()) + ".json");
  std::ofstream(bad) << R"({"format": "arbiter-graph", "version": 1, "root": {"name": "A", "kind": "prio", "options": []}})";
  std::string command =
      "python3 -c 'import json, sys, jsonschema\n"
      "v = jsonschema.Draft202012Validator(json.load(open(sys.argv[1])))\n"
      "ok = all(v.is_valid(json.load(open(f))) for f in sys.argv[3:])\n"
      "sys.exit(0 if ok and not v.is_valid(json.load(open(sys.argv[2]))) else 1)' '" +
      schema.string() + "' '" + bad.string() + "'";
  for (const auto& g : arbiter::test::exampleGraphs()) command += " '" + (kGraphs / g.file).string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

}  // namespace

namespace {

std::string problemOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const ver::FormatError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kGraphHead = R"({"format": "arbiter-graph", "version": 1, "root": )";

// Bug: a number that overflows a double (1e999) left nlohmann's exception (exit 3) without the
// file or the element.
TEST(InputEdgeCases, OverflowingNumbersNameTheFileAndTheElement) {
  const auto graph = std::string(kGraphHead) +
                     R"({"name": "R", "kind": "random", "options": [{"name": "a", "kind": "behavior", "weight": 1e999}]}})";
  const auto e = problemOf([&] { (void)ver::parseGraph(graph, "g.json"); });
  EXPECT_NE(e.find("g.json: root.options[0].weight"), std::string::npos) << e;
  EXPECT_NE(e.find("1e999"), std::string::npos) << e;
  const auto replay = R"({"format": "arbiter-replay", "version": 1, "graph": )" +
                      std::string(kGraphHead) + R"({"name": "P", "kind": "priority", "options": [{"name": "a", "kind": "behavior"}]}},
      "ticks": [{"time": -1e999, "inputs": []}]})";
  const auto r = problemOf([&] { (void)ver::parseReplay(replay, "r.json"); });
  EXPECT_NE(r.find("r.json: ticks[0].time"), std::string::npos) << r;
  const auto t = problemOf([&] { (void)ver::parseTraceLine(R"({"tick": 1, "time": 2e400, "nodes": []})", "t.jsonl", 3); });
  EXPECT_NE(t.find("t.jsonl:line 3: time"), std::string::npos) << t;
}

// Bug: a key given twice in one object silently took the last value (a priority root could
// become a cost arbitrator).
TEST(InputEdgeCases, DuplicateKeysAreRejected) {
  const auto graph = std::string(kGraphHead) + R"({"name": "Root", "kind": "priority", "kind": "cost", "options": []}})";
  const auto e = problemOf([&] { (void)ver::parseGraph(graph, "g.json"); });
  EXPECT_NE(e.find("g.json: root.kind"), std::string::npos) << e;
  EXPECT_NE(e.find("twice"), std::string::npos) << e;
}

// Bug: a directory as a graph file exited 3 ("basic_filebuf::underflow").
TEST(InputEdgeCases, ADirectoryIsNoFile) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto e = problemOf([&] { (void)ver::readGraphFile(dir); });
  EXPECT_NE(e.find("is a directory"), std::string::npos) << e;
  EXPECT_NE(problemOf([&] { (void)ver::readTraceFile(dir); }).find("is a directory"), std::string::npos);
  EXPECT_NE(problemOf([&] { (void)ver::readReplayFile(dir); }).find("is a directory"), std::string::npos);
}

// A graph 10,000 levels deep: read, written and linted without a deep recursion, and the
// error paths stay short (they used to be built at every level, quadratic in the depth).
TEST(InputEdgeCases, DeepGraphsReadAndWrite) {
  std::string text = R"({"name": "Leaf", "kind": "behavior"})";
  for (int k = 0; k < 10000; ++k) text = R"({"name": "L)" + std::to_string(k) + R"(", "kind": "priority", "options": [)" + text + "]}";
  const auto s = ver::parseGraph(std::string(kGraphHead) + text + "}", "deep.json");
  ASSERT_EQ(s.size(), 10001u);
  EXPECT_EQ(s.back().depth, 10000);
  const auto again = ver::parseGraph(ver::writeGraph(s));
  expectSame(again, s);
  auto broken = std::string(kGraphHead) + text + "}";
  broken.replace(broken.find("\"behavior\""), 10, "\"behaviour\"");
  const auto e = problemOf([&] { (void)ver::parseGraph(broken, "deep.json"); });
  EXPECT_NE(e.find("unknown value \"behaviour\""), std::string::npos) << e.substr(0, 200);
}

TEST(InputEdgeCases, TraceLinesMustFitTheirGraph) {
  const auto s = arb::describe(*arbiter::examples::experimentGraph());
  arb::DecisionTrace t;
  t.nodes.resize(s.size());
  t.selectedLeaf = 1;
  EXPECT_EQ(ver::checkTraceAgainst(s, t, "t.jsonl", 1), "");
  t.selectedLeaf = 99;
  EXPECT_NE(ver::checkTraceAgainst(s, t, "t.jsonl", 1).find("t.jsonl:line 1: selectedLeaf: 99"), std::string::npos);
  t.selectedLeaf = 0;  // the root is an arbitrator, not a behavior
  EXPECT_NE(ver::checkTraceAgainst(s, t, "t.jsonl", 1).find("selectedLeaf"), std::string::npos);
  t.selectedLeaf = -1;
  t.nodes[0].selectedOption = 3;  // the root has 3 options: 0, 1, 2
  EXPECT_NE(ver::checkTraceAgainst(s, t, "t.jsonl", 1).find("nodes[0].selectedOption: 3"), std::string::npos);
  t.nodes[0].selectedOption = 2;
  t.nodes[1].selectedOption = 0;  // node 1 is a behavior
  EXPECT_NE(ver::checkTraceAgainst(s, t, "t.jsonl", 1).find("nodes[1].selectedOption"), std::string::npos);
}

}  // namespace
