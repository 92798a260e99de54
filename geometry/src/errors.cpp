#include "arbiter/geometry/errors.hpp"

#include <algorithm>

namespace arbiter::geometry {

std::string LoadIssue::describe() const {
  std::string out = file;
  if (line) out += ":" + std::to_string(*line);
  out += severity == Severity::Error ? ": error: " : ": warning: ";
  if (!element.empty()) {
    out += element;
    if (id) out += " " + std::to_string(*id);
    out += ": ";
  }
  return out + message;
}

namespace {
std::string summarize(const std::vector<LoadIssue>& issues) {
  const auto errors = std::count_if(issues.begin(), issues.end(), [](const LoadIssue& i) {
    return i.severity == LoadIssue::Severity::Error;
  });
  const auto first = std::find_if(issues.begin(), issues.end(), [](const LoadIssue& i) {
    return i.severity == LoadIssue::Severity::Error;
  });
  if (first == issues.end()) return "map load failed";
  std::string out = first->describe();
  if (errors == 2) out += " (and 1 more error)";
  if (errors > 2) out += " (and " + std::to_string(errors - 1) + " more errors)";
  return out;
}
}  // namespace

MapLoadError::MapLoadError(std::vector<LoadIssue> issues)
    : std::runtime_error(summarize(issues)), issues_(std::move(issues)) {}

bool hasErrors(const std::vector<LoadIssue>& issues) {
  return std::any_of(issues.begin(), issues.end(), [](const LoadIssue& i) {
    return i.severity == LoadIssue::Severity::Error;
  });
}

}  // namespace arbiter::geometry
