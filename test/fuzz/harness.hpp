#pragma once
// Fuzz harnesses of arbiter's readers of files from strangers (docs/reliability.md). Each one
// feeds one input to a reader and checks what a reader owes its caller whatever the input:
//  - it returns, or throws the reader's documented error type (FormatError, MapLoadError), never
//    anything else, never crashes or hangs (the sanitizers of the fuzz build watch memory and
//    undefined behaviour);
//  - what it accepts is consistent: a graph, replay or trace line that parses writes back to a
//    text that parses to the same thing; a map it loads has finite coordinates and bounds of at
//    least two points.
// A broken promise throws HarnessFailure. The same functions run under libFuzzer
// (libfuzzer_main.cpp, clang, scripts/fuzz) and in the ctest replay of the seed corpus and the
// stored regressions (replay_test.cpp, the normal build).

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace arbiter::fuzz {

/// A reader broke one of the promises above; what() says which.
class HarnessFailure : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

using HarnessFn = void (*)(std::string_view input);

void graphJson(std::string_view input);
void replayFile(std::string_view input);
void traceJsonl(std::string_view input);
void osmReader(std::string_view input);
void lanelet2Loader(std::string_view input);
void commonroadLoader(std::string_view input);
/// `arbiter drive`'s trace.jsonl (simulation/recording.hpp); built where the simulator is.
void driveTrace(std::string_view input);

struct Harness {
  const char* name;  ///< also the folder of its regressions: test/fuzz/regressions/<name>/
  HarnessFn run;
};

}  // namespace arbiter::fuzz
