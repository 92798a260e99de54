#include "arbiter/verification/report.hpp"

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace arbiter::verification {

namespace {

using Json = nlohmann::ordered_json;

Json findingsJson(const arb::GraphStructure& s, const std::vector<Finding>& findings) {
  Json out = Json::array();
  for (const auto& f : findings) {
    Json j;
    j["id"] = f.id;
    j["severity"] = std::string(toString(f.severity));
    j["node"] = f.node;
    if (f.node >= 0 && static_cast<std::size_t>(f.node) < s.size()) j["name"] = s[static_cast<std::size_t>(f.node)].name;
    j["message"] = f.message;
    out.push_back(j);
  }
  return out;
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out;
}

}  // namespace

std::string lintJson(const arb::GraphStructure& structure, const std::vector<Finding>& findings) {
  Json doc;
  doc["findings"] = findingsJson(structure, findings);
  return doc.dump(2) + "\n";
}

std::string verifyJson(const arb::GraphStructure& structure, const std::vector<Finding>& findings,
                       const VerifyReport& report, const std::vector<std::string>& files) {
  Json doc;
  doc["graph"] = structure.empty() ? std::string() : structure[0].name;
  doc["nodes"] = structure.size();
  doc["allHold"] = report.allHold() && !hasErrors(findings);
  doc["encodeSeconds"] = report.encodeSeconds;
  doc["variables"] = report.variables;
  doc["assertions"] = report.assertions;
  doc["lint"] = findingsJson(structure, findings);
  Json checks = Json::array();
  for (std::size_t i = 0; i < report.results.size(); ++i) {
    const auto& r = report.results[i];
    Json j;
    j["id"] = r.id;
    j["title"] = r.title;
    j["verdict"] = r.verdict == CheckResult::Verdict::Holds      ? "holds"
                   : r.verdict == CheckResult::Verdict::Violated ? "violated"
                                                                 : "notChecked";
    j["engine"] = r.engine;
    j["seconds"] = r.seconds;
    if (!r.detail.empty()) j["detail"] = r.detail;
    if (i < files.size() && !files[i].empty()) j["counterexample"] = files[i];
    if (!r.nodes.empty()) {
      Json where = Json::array();
      for (const auto n : r.nodes) where.push_back(structure[static_cast<std::size_t>(n)].name);
      j["where"] = where;  // the arbitrators the violation concerns
    }
    checks.push_back(j);
  }
  doc["checks"] = checks;
  Json shadow;
  shadow["verdict"] = report.shadow.verdict == CheckResult::Verdict::Holds      ? "holds"
                      : report.shadow.verdict == CheckResult::Verdict::Violated ? "violated"
                                                                                : "notChecked";
  shadow["classes"] = report.shadow.classes;
  shadow["witnessesCheckedInTheKernel"] = report.shadow.witnessesChecked;
  shadow["detail"] = report.shadow.detail;
  doc["I2NotShadowed"] = shadow;
  return doc.dump(2) + "\n";
}

std::string toDot(const arb::GraphStructure& s, const NodeMarks& marks) {
  std::ostringstream out;
  out << "digraph \"" << escape(s.empty() ? std::string("graph") : s[0].name) << "\" {\n"
      << "  rankdir=TB;\n  node [fontname=\"Helvetica\", fontsize=11];\n  edge [fontname=\"Helvetica\", fontsize=9];\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& n = s[i];
    std::string label = escape(n.name);
    const auto mark = marks.find(static_cast<std::int32_t>(i));
    const std::string marked = mark == marks.end() ? "" : ", color=\"#d01010\", penwidth=2.5, fontcolor=\"#a00000\"";
    const std::string markLine = mark == marks.end() ? "" : "\\n" + escape(mark->second);
    if (n.kind == arb::NodeKind::Behavior) {
      std::string c;
      const auto add = [&](bool on, const char* name) {
        if (on) c += (c.empty() ? "" : ", ") + std::string(name);
      };
      add(n.contracts.alwaysInvocable, "always-invocable");
      add(n.contracts.neverCommits, "never-commits");
      add(n.contracts.trusted, "trusted");
      add(n.contracts.noThrow, "no-throw");
      if (!c.empty()) label += "\\n[" + c + "]";
      const bool lastResort = n.contracts.alwaysInvocable && n.contracts.trusted && n.contracts.noThrow;
      out << "  n" << i << " [shape=ellipse, label=\"" << label << markLine << "\""
          << (lastResort ? ", style=filled, fillcolor=\"#ffe0b0\"" : "") << marked << "];\n";
    } else {
      label += "\\n" + std::string(arb::toString(n.kind));
      if (n.kind == arb::NodeKind::Cost) {
        std::ostringstream extra;
        extra << " h=" << n.hysteresis;
        if (n.minDwell > 0.0) extra << " dwell=" << n.minDwell << "s";
        label += extra.str();
      }
      if (n.kind == arb::NodeKind::Random) label += " seed=" + std::to_string(n.seed);
      const char* shape = n.kind == arb::NodeKind::Sequence ? "cds" : "box";
      out << "  n" << i << " [shape=" << shape << ", style=\"rounded,filled\", fillcolor=\"#dde8ff\", label=\"" << label
          << markLine << "\"" << marked << "];\n";
    }
  }
  for (std::size_t i = 0; i < s.size(); ++i) {
    for (std::size_t k = 0; k < s[i].children.size(); ++k) {
      const auto c = static_cast<std::size_t>(s[i].children[k]);
      std::ostringstream label;
      label << (k + 1);
      if (s[i].kind == arb::NodeKind::Random) label << " w=" << s[c].weight;
      if (s[c].flags.interruptable()) label << " interruptable";
      out << "  n" << i << " -> n" << c << " [label=\"" << label.str() << "\""
          << (s[c].flags.interruptable() ? ", style=dashed" : "") << "];\n";
    }
  }
  out << "}\n";
  return out.str();
}

std::optional<std::string> toSvg(const arb::GraphStructure& structure, const NodeMarks& marks) {
  const auto dir = std::filesystem::temp_directory_path();
  const auto stem = "arbiter-svg-" + std::to_string(::getpid());
  const auto dot = dir / (stem + ".dot");
  const auto svg = dir / (stem + ".svg");
  std::ofstream(dot) << toDot(structure, marks);
  const std::string command = "dot -Tsvg '" + dot.string() + "' -o '" + svg.string() + "' 2>/dev/null";
  const int rc = std::system(command.c_str());
  std::filesystem::remove(dot);
  if (rc != 0 || !std::filesystem::exists(svg)) return std::nullopt;
  std::ifstream in(svg, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::filesystem::remove(svg);
  return text.str();
}

}  // namespace arbiter::verification
