// Harnesses of the verification module's readers: graph files, replay files, trace lines.

#include <stdexcept>
#include <string>

#include "arbiter/verification/format.hpp"
#include "arbiter/verification/replay.hpp"
#include "harness.hpp"

namespace arbiter::fuzz {

namespace ver = arbiter::verification;
namespace arb = arbiter::arbitration;

namespace {

// A writer's output must read back: else a file arbiter wrote itself could not be loaded.
template <typename Parse>
auto reparse(const std::string& written, const char* what, Parse parse) {
  try {
    return parse(written);
  } catch (const ver::FormatError& e) {
    throw HarnessFailure(std::string(what) + " written from an accepted input does not parse: " + e.what());
  }
}

}  // namespace

void graphJson(std::string_view input) {
  arb::GraphStructure structure;
  try {
    structure = ver::parseGraph(input, "fuzz.json");
  } catch (const ver::FormatError&) {
    return;  // rejected with the reader's own error: fine
  }
  const std::string written = ver::writeGraph(structure);
  const auto again = reparse(written, "graph", [](const std::string& t) { return ver::parseGraph(t); });
  if (ver::writeGraph(again) != written) throw HarnessFailure("graph: write(parse(write(g))) differs from write(g)");
}

void replayFile(std::string_view input) {
  ver::ReplayFile replay;
  try {
    // A "graphFile" is resolved among the example graphs, so seeds may name one.
    replay = ver::parseReplay(input, "fuzz.replay.json", ARBITER_SOURCE_DIR "/examples/graphs");
  } catch (const ver::FormatError&) {
    return;
  }
  const std::string written = ver::writeReplay(replay);
  const auto again = reparse(written, "replay", [](const std::string& t) {
    return ver::parseReplay(t, "rewritten.replay.json", ARBITER_SOURCE_DIR "/examples/graphs");
  });
  if (ver::writeReplay(again) != written) throw HarnessFailure("replay: write(parse(write(r))) differs from write(r)");
  // An accepted replay runs through the real kernel; a state breaking G1 is the one documented
  // refusal of runReplay.
  try {
    const auto results = ver::runReplay(replay);
    if (results.size() != replay.ticks.size()) throw HarnessFailure("replay: runReplay skipped ticks");
  } catch (const std::invalid_argument&) {
  }
}

void traceJsonl(std::string_view input) {
  arb::DecisionTrace trace;
  try {
    trace = ver::parseTraceLine(input, "fuzz.jsonl", 1);
  } catch (const ver::FormatError&) {
    return;
  }
  const std::string written = ver::writeTraceLine(trace);
  if (written.find('\n') != std::string::npos) throw HarnessFailure("trace: a written line contains a newline");
  // The kernel's texts are bounded (reasons 95 bytes, exception texts 127) and cut when read, and
  // invalid UTF-8 from a cut is written as U+FFFD (3 bytes), so one rewrite may change a cut
  // text; rewriting must settle within three rounds.
  std::string current = written;
  for (int round = 1;; ++round) {
    const auto again = reparse(current, "trace line", [](const std::string& t) { return ver::parseTraceLine(t); });
    const std::string next = ver::writeTraceLine(again);
    if (next == current) break;
    if (round == 3) throw HarnessFailure("trace: rewriting a written line does not settle within 3 rounds");
    current = next;
  }
}

}  // namespace arbiter::fuzz
