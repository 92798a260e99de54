#include "arbiter/geometry/errors.hpp"

#include <algorithm>
#include <cctype>
#include <map>

namespace arbiter::geometry {

std::string LoadIssue::describe() const {
  // Appended piece by piece: `":" + std::to_string(...)` trips a false -Wrestrict of GCC 12 at -O3.
  std::string out = file;
  if (line) {
    out += ':';
    out += std::to_string(*line);
  }
  out += severity == Severity::Error ? ": error: " : ": warning: ";
  if (!element.empty()) {
    out += element;
    if (id) {
      out += ' ';
      out += std::to_string(*id);
    }
    out += ": ";
  }
  out += message;
  return out;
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

std::vector<LoadIssue> asLeftOutWarnings(std::vector<LoadIssue> issues) {
  for (LoadIssue& issue : issues) {
    if (issue.severity != LoadIssue::Severity::Error) continue;
    issue.severity = LoadIssue::Severity::Warning;
    issue.message += " (left out)";
  }
  return issues;
}

std::string issueKind(const LoadIssue& issue) {
  std::string text = issue.severity == LoadIssue::Severity::Error ? "error: " : "warning: ";
  if (!issue.element.empty()) text += issue.element + (issue.id ? " #" : "") + ": ";
  // Numbers (ids, coordinates, counts) become '#'; a minus sign and decimals go with them.
  const std::string& m = issue.message;
  for (std::size_t i = 0; i < m.size();) {
    const bool sign = m[i] == '-' && i + 1 < m.size() && std::isdigit(static_cast<unsigned char>(m[i + 1])) &&
                      (i == 0 || !std::isalnum(static_cast<unsigned char>(m[i - 1])));
    if (std::isdigit(static_cast<unsigned char>(m[i])) || sign) {
      i += sign ? 1 : 0;
      while (i < m.size() && (std::isdigit(static_cast<unsigned char>(m[i])) ||
                              (m[i] == '.' && i + 1 < m.size() && std::isdigit(static_cast<unsigned char>(m[i + 1]))) ||
                              ((m[i] == 'e' || m[i] == 'E') && i + 1 < m.size() &&
                               (std::isdigit(static_cast<unsigned char>(m[i + 1])) || m[i + 1] == '-')))) {
        ++i;
      }
      text += '#';
      continue;
    }
    text += m[i++];
  }
  return text;
}

IssueSummary summarizeIssues(const std::vector<LoadIssue>& issues, std::size_t perKind) {
  IssueSummary summary;
  std::map<std::string, std::size_t> index;
  for (const LoadIssue& issue : issues) {
    const std::string kind = issueKind(issue);
    auto [it, inserted] = index.try_emplace(kind, summary.kinds.size());
    if (inserted) summary.kinds.push_back({kind, issue.severity, issue.element, 0, {}});
    IssueSummary::Kind& k = summary.kinds[it->second];
    ++k.count;
    if (k.shown.size() < perKind) k.shown.push_back(issue);
  }
  return summary;
}

void writeIssues(std::ostream& out, const std::vector<LoadIssue>& issues, std::size_t perKind) {
  std::map<std::string, std::size_t> printed;
  for (const LoadIssue& issue : issues) {
    if (printed[issueKind(issue)]++ < perKind) out << "  " << issue.describe() << '\n';
  }
  for (const IssueSummary::Kind& k : summarizeIssues(issues, perKind).kinds) {
    if (k.count <= k.shown.size()) continue;
    const std::size_t more = k.count - k.shown.size();
    const bool error = k.severity == LoadIssue::Severity::Error;
    out << "  ... and " << more << " more " << (error ? "error" : "warning") << (more == 1 ? "" : "s")
        << " like: " << k.kind.substr(k.kind.find(": ") + 2) << '\n';
  }
}

std::size_t reportLoadIssues(std::ostream& out, const std::string& program, const std::string& file,
                             std::vector<LoadIssue>& issues) {
  const auto leftOut = static_cast<std::size_t>(std::count_if(
      issues.begin(), issues.end(), [](const LoadIssue& i) { return i.severity == LoadIssue::Severity::Error; }));
  if (leftOut > 0) issues = asLeftOutWarnings(std::move(issues));
  if (issues.empty()) return 0;
  out << program << ": " << file << ": " << issues.size() << " warning(s)"
      << (leftOut > 0 ? ", " + std::to_string(leftOut) + " element(s) left out" : "") << '\n';
  writeIssues(out, issues, 20);
  return leftOut;
}

bool hasErrors(const std::vector<LoadIssue>& issues) {
  return std::any_of(issues.begin(), issues.end(), [](const LoadIssue& i) {
    return i.severity == LoadIssue::Severity::Error;
  });
}

}  // namespace arbiter::geometry
