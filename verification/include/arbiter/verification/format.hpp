#pragma once
// File formats of the verification module (docs/graph-format.md):
//  - graph files: a GraphStructure as a JSON tree ("format": "arbiter-graph"),
//  - replay files: a graph, a GraphState and a table of AbstractInputs rows ("arbiter-replay"),
//  - decision traces as JSON Lines (one DecisionTrace per line).
// Readers throw FormatError naming the place inside the JSON (e.g. `root.options[2].kind`)
// and what is wrong. nlohmann-json stays inside the implementation.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::verification {

namespace arb = arbiter::arbitration;

/// A malformed file: `file` (may be empty), `where` is the path inside the JSON document
/// ("" for the document itself), `problem` says what is wrong.
class FormatError : public std::runtime_error {
 public:
  FormatError(std::string file, std::string where, std::string problem);
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& where() const noexcept { return where_; }
  [[nodiscard]] const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  std::string where_;
  std::string problem_;
};

// ----- graph files ------------------------------------------------------------------------

/// The graph file of a structure (pretty-printed, deterministic, ends with a newline).
std::string writeGraph(const arb::GraphStructure& structure);
/// Parses a graph file. Throws FormatError (syntax, schema, or a structure that fails
/// arb::validateStructure). `file` only names the source in messages.
arb::GraphStructure parseGraph(std::string_view text, const std::string& file = {});
/// Reads and parses a graph file. Throws FormatError (also when it cannot be read).
arb::GraphStructure readGraphFile(const std::filesystem::path& path);

// ----- replay files -----------------------------------------------------------------------

/// One tick of a replay: its time and the inputs of every node (by node index).
struct ReplayTick {
  double time = 0.0;
  arb::AbstractInputs inputs;
};

struct ReplayFile {
  arb::GraphStructure structure;
  std::string graphFile;      ///< the graph file it refers to ("" when the graph is inline)
  arb::GraphState state;      ///< the state the first tick starts from
  std::vector<ReplayTick> ticks;
  std::string invariant;      ///< the invariant the replay shows violated ("" if none claimed)
  std::string description;    ///< what the replay shows
};

/// The replay file (the graph inline unless `graphFile` is set: then only the path is written).
std::string writeReplay(const ReplayFile& replay);
/// Parses a replay file; a "graphFile" path is resolved relative to `baseDir`.
ReplayFile parseReplay(std::string_view text, const std::string& file = {},
                       const std::filesystem::path& baseDir = {});
ReplayFile readReplayFile(const std::filesystem::path& path);
/// The path a replay file in `replayDir` stores for `graph`: relative to `replayDir`, so that the
/// two files can be moved together (absolute only when no relative path exists, e.g. another
/// drive).
std::string graphPathForReplay(const std::filesystem::path& graph, const std::filesystem::path& replayDir);

/// A state with no node in control and the generators at their seeds (G1).
arb::GraphState initialState(const arb::GraphStructure& structure);

// ----- decision traces (JSON Lines) ---------------------------------------------------------

/// One line (without the newline) of a trace file.
std::string writeTraceLine(const arb::DecisionTrace& trace);
/// Parses one line. Throws FormatError; `line` numbers the line in messages.
arb::DecisionTrace parseTraceLine(std::string_view text, const std::string& file = {}, std::size_t line = 0);
/// Reads every non-empty line of a trace file (their line numbers into `lines`, if given).
std::vector<arb::DecisionTrace> readTraceFile(const std::filesystem::path& path, std::vector<std::size_t>* lines = nullptr);

/// "" if the trace fits the graph (one record per node, selectedLeaf -1 or a behavior,
/// every selectedOption -1 or an option of its node); else what is wrong, naming the file, the
/// line and the element.
std::string checkTraceAgainst(const arb::GraphStructure& structure, const arb::DecisionTrace& trace, const std::string& file,
                              std::size_t line);

/// Reads a whole text file; throws FormatError when it cannot (also for a directory).
std::string readText(const std::filesystem::path& path);

}  // namespace arbiter::verification
