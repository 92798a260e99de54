#pragma once
// Load errors. Loading collects every problem of a file as a LoadIssue (file, element kind and
// id, what is wrong) instead of stopping at the first one; in strict mode (the default) any
// error turns into one MapLoadError that lists them all, so a malformed file is never returned
// half-loaded.

#include <cstddef>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

struct LoadIssue {
  enum class Severity { Error, Warning };
  Severity severity = Severity::Error;
  std::string file;
  std::string element;    ///< element kind as in the file: "node", "way", "lanelet", "obstacle", ...
  std::optional<Id> id;   ///< element id, if the element has one
  std::string message;    ///< what is wrong, e.g. "left bound refers to missing way 42"
  std::optional<long> line;  ///< line of the file, when known (XML syntax errors)

  /// "file:line: error: lanelet 12: message"
  std::string describe() const;
};

/// Thrown by the loaders in strict mode: what() is the first error and a count; issues() has all.
class MapLoadError : public std::runtime_error {
 public:
  explicit MapLoadError(std::vector<LoadIssue> issues);
  const std::vector<LoadIssue>& issues() const { return issues_; }

 private:
  std::vector<LoadIssue> issues_;
};

bool hasErrors(const std::vector<LoadIssue>& issues);

/// For lenient loading (LoadOptions::strict = false): the skipped errors become warnings that
/// say the element was left out ("way 10: refers to missing node 99 (left out)").
std::vector<LoadIssue> asLeftOutWarnings(std::vector<LoadIssue> issues);

/// The kind of an issue: its element and message with every number replaced by '#', after
/// "error: " or "warning: " ("error: way #: refers to missing node #"). Floods of one mistake
/// (a whole map that cannot be projected) are one kind.
std::string issueKind(const LoadIssue& issue);

struct IssueSummary {
  struct Kind {
    std::string kind;
    LoadIssue::Severity severity = LoadIssue::Severity::Error;
    std::string element;
    std::size_t count = 0;          ///< issues of this kind
    std::vector<LoadIssue> shown;   ///< the first perKind of them, in file order
  };
  std::vector<Kind> kinds;  ///< in order of first appearance
};
IssueSummary summarizeIssues(const std::vector<LoadIssue>& issues, std::size_t perKind = 20);

/// Writes the issues one per line ("  file:line: error: element id: message"), at most the first
/// perKind of each kind, in file order, then for every kind with more a line "  ... and N more
/// errors like: KIND".
void writeIssues(std::ostream& out, const std::vector<LoadIssue>& issues, std::size_t perKind = 20);

/// What a command says after a load that returned (strict, or lenient): the errors a lenient load
/// skipped become left-out warnings (asLeftOutWarnings, in place), then one line
/// "PROGRAM: FILE: N warning(s), M element(s) left out" and the issues below it (writeIssues).
/// Writes nothing when there are no issues. Returns M. `arbiter map` and `arbiter drive` share it,
/// so that nothing a lenient load leaves out goes unsaid.
std::size_t reportLoadIssues(std::ostream& out, const std::string& program, const std::string& file,
                             std::vector<LoadIssue>& issues);

}  // namespace arbiter::geometry
