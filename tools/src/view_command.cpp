// `arbiter view`: one self-contained HTML page that plays back a drive's decisions (docs/viewer.md).
//   arbiter view DIR                   DIR/trace.jsonl (+ summary.json) -> DIR/view.html
//   arbiter view BATCH                 every BATCH/*/trace.jsonl -> */view.html + BATCH/index.html
//   arbiter view TRACE.jsonl [--graph G.json]   a drive trace, or a kernel trace with its graph
// The page embeds its data and the bundled script (tools/view, built by CMake into
// share/arbiter/view/viewer.js beside bin/), so it opens from disk with no server and no network.
// --serve PORT then serves the page on 127.0.0.1:PORT until interrupted.
// Bad input exits 2 with the file, the line and what is wrong.

#if defined(ARBITER_HAVE_VERIFICATION) && defined(ARBITER_HAVE_GEOMETRY)

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/tools/subcommand.hpp"
#include "arbiter/tools/view.hpp"
#include "arbiter/verification/format.hpp"
#if defined(ARBITER_HAVE_BEHAVIORS)
#include "arbiter/arbitration/describe.hpp"
#include "arbiter/behaviors/graphs.hpp"
#endif
#if defined(ARBITER_HAVE_SIMULATION)
#include "arbiter/simulation/town.hpp"
#endif

namespace {

namespace fs = std::filesystem;
namespace arb = arbiter::arbitration;
namespace geo = arbiter::geometry;
namespace ver = arbiter::verification;
using Json = nlohmann::json;
using arbiter::tools::kExitBadInput;
using arbiter::tools::kExitInternalError;
using arbiter::tools::kExitOk;

constexpr const char* kUsage =
    "usage: arbiter view DIR|TRACE.jsonl [--graph GRAPH.json] [--out FILE.html] [--no-map]\n"
    "                    [--serve PORT]\n\n"
    "Writes one self-contained page (no server, no network: data and script embedded) that plays\n"
    "back a drive's decisions: time scrubber over the behavior timeline, the graph at the selected\n"
    "tick, the map, speed/acceleration/expected damage, jumps to the next behavior change,\n"
    "fallback to SafeStop and contract breach (docs/viewer.md).\n"
    "DIR is the output folder of `arbiter drive` (trace.jsonl, optional summary.json and\n"
    "graph.json) and gets DIR/view.html; a folder whose subfolders hold trace.jsonl (a CommonRoad\n"
    "batch) gets a page in each and an index.html. TRACE.jsonl is a drive trace, or a kernel trace\n"
    "(one decision trace per line) with its --graph (default: graph.json beside it).\n"
    "--out names the page (single input only); --no-map leaves the map out; --serve PORT serves\n"
    "the page on 127.0.0.1:PORT until interrupted. Prints the path of each page written.\n";

/// Bad input: the message names the file, the element and what is wrong.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BadInput(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

Json parseJsonText(const std::string& text, const std::string& where) {
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw BadInput(where + ": not JSON (" + e.what() + ")");
  }
}

/// Coordinates rounded to centimetres keep the page small; the viewer draws nothing finer.
double cm(double v) { return std::round(v * 100.0) / 100.0; }

Json flatPolyline(const geo::Polyline& line) {
  Json out = Json::array();
  for (const auto& p : line.points()) {
    out.push_back(cm(p.x));
    out.push_back(cm(p.y));
  }
  return out;
}

/// The graph as its graph file (docs/graph-format.md): the page walks it in pre-order, which is
/// the node order of every decision trace.
Json graphJson(const arb::GraphStructure& structure) { return Json::parse(ver::writeGraph(structure)); }

std::vector<std::string> nodeNames(const arb::GraphStructure& structure) {
  std::vector<std::string> names;
  for (const auto& n : structure) names.push_back(n.name);
  return names;
}

/// The structure of a drive's graph: graph.json beside the trace when there is one, else the
/// kind the header names built from the real behaviors.
arb::GraphStructure driveStructure(const Json& header, const fs::path& traceFile,
                                   const std::optional<fs::path>& graphFile) {
  const fs::path beside = traceFile.parent_path() / "graph.json";
  const auto file = graphFile ? graphFile : (fs::exists(beside) ? std::optional<fs::path>(beside) : std::nullopt);
  if (file) {
    try {
      return ver::readGraphFile(*file);
    } catch (const ver::FormatError& e) {
      throw BadInput(e.what());
    }
  }
  const std::string kind = header.value("graph", "");
#if defined(ARBITER_HAVE_BEHAVIORS)
  const auto parsed = arbiter::behaviors::graphKindFromString(kind);
  if (!parsed) {
    throw BadInput(traceFile.string() + ": line 1: graph: unknown graph kind \"" + kind +
                   "\" (expected \"full\" or \"experiment\", or give --graph)");
  }
  auto stack = arbiter::behaviors::makeStack(*parsed);
  return arb::describe(*stack.root);
#else
  throw BadInput(traceFile.string() + ": line 1: graph \"" + kind +
                 "\": this arbiter was built without the behaviors module; give --graph");
#endif
}

/// The map a drive header names, as polylines for the page, and the route through its via list.
Json mapJson(const Json& header, const fs::path& traceFile) {
  const std::string name = header.value("map", "");
  const std::string where = traceFile.string() + ": line 1: map";
  std::optional<geo::LoadedMap> loaded;
  std::optional<geo::LaneletMap> town;
  if (name == "town") {
#if defined(ARBITER_HAVE_SIMULATION)
    town = arbiter::simulation::loadTown(arbiter::simulation::generateTown());
#else
    throw BadInput(where + ": the embedded town needs the simulation module; use --no-map");
#endif
  } else if (!name.empty()) {
    fs::path path(name);
    if (path.is_relative()) path = traceFile.parent_path() / path;
    if (!fs::exists(path)) throw BadInput(where + ": map file " + path.string() + " does not exist (use --no-map)");
    geo::LoadOptions options;
    options.strict = !header.value("lenient", false);
    if (header.contains("origin")) {
      const auto& o = header["origin"];
      if (!o.is_array() || o.size() != 2 || !o[0].is_number() || !o[1].is_number()) {
        throw BadInput(traceFile.string() + ": line 1: origin: expected [lat, lon]");
      }
      options.origin = geo::GeoPoint{o[0].get<double>(), o[1].get<double>()};
    }
    try {
      loaded = geo::loadMap(path, options);
    } catch (const geo::MapLoadError& e) {
      throw BadInput(path.string() + ": " + e.what());
    }
  } else {
    throw BadInput(where + ": missing (use --no-map)");
  }
  const geo::LaneletMap& map = town ? *town : loaded->map();

  Json out;
  out["name"] = name;
  Json lanelets = Json::array();
  for (const auto& l : map.lanelets()) {
    lanelets.push_back({{"id", l.id}, {"subtype", l.subtype}, {"left", flatPolyline(l.left)},
                        {"right", flatPolyline(l.right)}});
  }
  out["lanelets"] = lanelets;
  Json areas = Json::array();
  for (const auto& a : map.areas()) {
    Json rings = Json::array();
    for (const auto& ring : a.outer) rings.push_back(flatPolyline(ring));
    areas.push_back({{"id", a.id}, {"subtype", a.subtype}, {"outer", rings}});
  }
  out["areas"] = areas;

  Json route = Json::array();
  if (header.contains("via") && header["via"].is_array() && !header["via"].empty()) {
    std::vector<geo::LaneletRef> via;
    for (std::size_t k = 0; k < header["via"].size(); ++k) {
      const auto& v = header["via"][k];
      if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_boolean()) {
        throw BadInput(traceFile.string() + ": line 1: via[" + std::to_string(k) + "]: expected [lanelet id, inverted]");
      }
      via.push_back({v[0].get<geo::Id>(), v[1].get<bool>()});
    }
    const geo::RoutingGraph routing(map);
    const auto r = routing.routeThrough(via);
    if (!r) throw BadInput(traceFile.string() + ": line 1: via: no route through these lanelets on map " + name);
    for (const auto& step : r->path()) route.push_back(step.lanelet.id);
  }
  out["route"] = route;
  return out;
}

/// Checks one decision trace against the graph (through the kernel trace reader, so its errors
/// are the same as everywhere) and returns it as JSON.
Json checkedDecision(const Json& decision, std::size_t nodes, const std::string& file, std::size_t line) {
  try {
    const auto parsed = ver::parseTraceLine(decision.dump(), file, line);
    if (parsed.nodes.size() != nodes) {
      throw BadInput(file + ": line " + std::to_string(line) + ": decision.nodes: " +
                     std::to_string(parsed.nodes.size()) + " records, the graph has " + std::to_string(nodes) + " nodes");
    }
  } catch (const ver::FormatError& e) {
    throw BadInput(e.what());
  }
  return decision;
}

struct ViewInput {
  fs::path trace;
  std::optional<fs::path> graph;
  std::optional<fs::path> summary;
  bool withMap = true;
};

/// The data the page embeds (the "arbiter-view" document, docs/viewer.md), of the trace's text.
Json viewData(const ViewInput& input, const std::string& text) {
  const std::string file = input.trace.string();
  std::vector<std::string> lines;
  {
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
  }
  const auto blank = [](const std::string& l) { return l.find_first_not_of(" \t\r") == std::string::npos; };
  std::size_t first = 0;
  while (first < lines.size() && blank(lines[first])) ++first;
  if (first == lines.size()) throw BadInput(file + ": empty (no header line and no ticks)");

  Json data;
  data["format"] = "arbiter-view";
  data["version"] = 1;
  data["source"] = file;
  const Json firstLine = parseJsonText(lines[first], file + ": line " + std::to_string(first + 1));
  const bool drive = firstLine.is_object() && firstLine.value("format", "") == "arbiter-drive-trace";
  arb::GraphStructure structure;
  Json ticks = Json::array();
  if (drive) {
    const Json& header = firstLine;
    if (header.value("version", 0) != 1) {
      throw BadInput(file + ": line " + std::to_string(first + 1) + ": version: expected 1");
    }
    structure = driveStructure(header, input.trace, input.graph);
    if (header.contains("nodes")) {
      if (!header["nodes"].is_array()) throw BadInput(file + ": line 1: nodes: expected an array of names");
      const auto names = nodeNames(structure);
      const auto& given = header["nodes"];
      for (std::size_t k = 0; k < std::max(given.size(), names.size()); ++k) {
        const std::string a = k < given.size() && given[k].is_string() ? given[k].get<std::string>() : "(none)";
        const std::string b = k < names.size() ? names[k] : "(none)";
        if (a != b) {
          throw BadInput(file + ": line 1: nodes[" + std::to_string(k) + "]: the trace names \"" + a +
                         "\", its graph has \"" + b + "\"");
        }
      }
    }
    data["header"] = header;
    data["map"] = input.withMap ? mapJson(header, input.trace) : Json();
    for (std::size_t k = first + 1; k < lines.size(); ++k) {
      if (blank(lines[k])) continue;
      const std::string where = file + ": line " + std::to_string(k + 1);
      Json tick = parseJsonText(lines[k], where);
      if (!tick.is_object()) throw BadInput(where + ": expected a tick object");
      for (const char* key : {"tick", "time", "decision"}) {
        if (!tick.contains(key)) throw BadInput(where + ": " + key + ": missing");
      }
      if (!tick["time"].is_number()) throw BadInput(where + ": time: expected a number");
      checkedDecision(tick["decision"], structure.size(), file, k + 1);
      ticks.push_back(std::move(tick));
    }
  } else {
    // A kernel trace: every line is a decision trace; the graph comes with it.
    const fs::path beside = input.trace.parent_path() / "graph.json";
    const auto graphFile = input.graph ? input.graph : (fs::exists(beside) ? std::optional<fs::path>(beside) : std::nullopt);
    if (!graphFile) {
      throw BadInput(file + ": a kernel trace needs its graph: give --graph GRAPH.json (no graph.json beside it)");
    }
    try {
      structure = ver::readGraphFile(*graphFile);
    } catch (const ver::FormatError& e) {
      throw BadInput(e.what());
    }
    data["header"] = Json();
    data["map"] = Json();
    for (std::size_t k = first; k < lines.size(); ++k) {
      if (blank(lines[k])) continue;
      const std::string where = file + ": line " + std::to_string(k + 1);
      Json decision = parseJsonText(lines[k], where);
      checkedDecision(decision, structure.size(), file, k + 1);
      ticks.push_back({{"tick", decision.value("tick", 0)}, {"time", decision.value("time", 0.0)}, {"decision", decision}});
    }
  }
  if (ticks.empty()) throw BadInput(file + ": no ticks");
  data["graph"] = graphJson(structure);
  data["ticks"] = std::move(ticks);
  data["summary"] = Json();
  if (input.summary && fs::exists(*input.summary)) {
    data["summary"] = parseJsonText(readText(*input.summary), input.summary->string());
  }
  data["title"] = input.trace.parent_path().filename().string().empty() ? input.trace.filename().string()
                                                                       : input.trace.parent_path().filename().string();
  return data;
}

fs::path bundlePath() { return arbiter::tools::viewBundlePath(); }

/// Text safe inside a <script> element: "</" cannot close it, "<!--" cannot open a comment.
std::string scriptSafe(std::string text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<' && i + 1 < text.size() && (text[i + 1] == '/' || text[i + 1] == '!')) {
      out += "\\u003c";
    } else {
      out += text[i];
    }
  }
  return out;
}

std::string htmlEscape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string pageHtml(const Json& data, const std::string& bundle) {
  // JSON has "<" only inside strings, where \u003c means the same character.
  const std::string json = scriptSafe(data.dump());
  std::string script = bundle;
  if (script.find("</script") != std::string::npos) {
    throw std::logic_error("the viewer bundle contains </script");
  }
  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
       << "<link rel=\"icon\" href=\"data:,\">\n"  // no favicon request: the page fetches nothing
       << "<title>arbiter view: " << htmlEscape(data.value("title", "")) << "</title>\n</head>\n<body>\n"
       << "<div id=\"app\"></div>\n"
       << "<script type=\"application/json\" id=\"arbiter-view-data\">" << json << "</script>\n"
       << "<script>" << script << "</script>\n</body>\n</html>\n";
  return html.str();
}

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out || !(out << text)) throw BadInput(path.string() + ": cannot be written");
}

std::string indexHtml(const fs::path& batch, const std::vector<std::pair<std::string, Json>>& pages) {
  // "BATCH/" has an empty filename: name it after its last folder.
  const std::string title = batch.filename().empty() ? batch.parent_path().filename().string() : batch.filename().string();
  std::ostringstream html;
  html << "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>arbiter view: "
       << htmlEscape(title) << "</title>\n<style>body{font:14px sans-serif;margin:2em}"
       << "td,th{padding:2px 10px;text-align:left}</style>\n</head>\n<body>\n<h1>"
       << htmlEscape(title) << "</h1>\n<table id=\"runs\">\n<tr><th>run</th><th>ticks</th>"
       << "<th>last decision</th><th>summary.json</th></tr>\n";
  for (const auto& [name, data] : pages) {
    const auto& ticks = data["ticks"];
    const std::string last = ticks.back()["decision"].value("summary", "");
    const std::string summary = data["summary"].is_object() ? data["summary"].dump() : "-";
    html << "<tr><td><a href=\"" << htmlEscape(name) << "/view.html\">" << htmlEscape(name) << "</a></td><td>"
         << ticks.size() << "</td><td>" << htmlEscape(last) << "</td><td>" << htmlEscape(summary) << "</td></tr>\n";
  }
  html << "</table>\n</body>\n</html>\n";
  return html.str();
}

/// Serves `page` on 127.0.0.1:port until the process is stopped. Returns an exit code.
int serve(const fs::path& page, int port) {
  const int listener = ::socket(AF_INET, SOCK_STREAM, 0);
  if (listener < 0) {
    std::cerr << "arbiter view: --serve: cannot open a socket\n";
    return kExitInternalError;
  }
  const int yes = 1;
  ::setsockopt(listener, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 || ::listen(listener, 8) != 0) {
    std::cerr << "arbiter view: --serve " << port << ": cannot listen on 127.0.0.1:" << port << " (in use?)\n";
    ::close(listener);
    return kExitBadInput;
  }
  std::cout << "serving " << page.string() << " on http://127.0.0.1:" << port << "/ (Ctrl-C stops)" << std::endl;
  for (;;) {
    const int client = ::accept(listener, nullptr, nullptr);
    if (client < 0) continue;
    char buffer[4096];
    const auto n = ::read(client, buffer, sizeof buffer - 1);
    std::string request(buffer, n > 0 ? static_cast<std::size_t>(n) : 0U);
    const auto pathStart = request.find(' ');
    const auto pathEnd = pathStart == std::string::npos ? pathStart : request.find(' ', pathStart + 1);
    const std::string path = pathEnd == std::string::npos ? "" : request.substr(pathStart + 1, pathEnd - pathStart - 1);
    std::string response;
    if (request.rfind("GET ", 0) == 0 && (path == "/" || path == "/view.html")) {
      const std::string body = readText(page);  // read again: a rewritten page is served fresh
      response = "HTTP/1.1 200 OK\r\nContent-Type: text/html; charset=utf-8\r\nContent-Length: " +
                 std::to_string(body.size()) + "\r\nConnection: close\r\n\r\n" + body;
    } else {
      response = "HTTP/1.1 404 Not Found\r\nContent-Length: 0\r\nConnection: close\r\n\r\n";
    }
    std::size_t sent = 0;
    while (sent < response.size()) {
      const auto w = ::write(client, response.data() + sent, response.size() - sent);
      if (w <= 0) break;
      sent += static_cast<std::size_t>(w);
    }
    ::close(client);
  }
}

int runView(arbiter::tools::Args args) {
  std::optional<fs::path> input;
  std::optional<fs::path> graph;
  std::optional<fs::path> out;
  std::optional<int> port;
  bool withMap = true;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= args.size()) throw BadInput("arbiter view: " + std::string(a) + " needs a value");
      return std::string(args[++i]);
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return kExitOk;
    } else if (a == "--graph") {
      graph = value();
    } else if (a == "--out" || a == "-o") {
      out = value();
    } else if (a == "--no-map") {
      withMap = false;
    } else if (a == "--serve") {
      const std::string v = value();
      int p = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), p);
      if (ec != std::errc() || end != v.data() + v.size() || p < 1 || p > 65535) {
        throw BadInput("arbiter view: --serve: \"" + v + "\" is not a port (1-65535)");
      }
      port = p;
    } else if (!a.empty() && a[0] == '-') {
      throw BadInput("arbiter view: unknown option " + std::string(a) + "\n\n" + kUsage);
    } else if (input) {
      throw BadInput("arbiter view: one input only (got " + input->string() + " and " + std::string(a) + ")");
    } else {
      input = fs::path(a);
    }
  }
  if (!input) throw BadInput(std::string("arbiter view: no input\n\n") + kUsage);
  if (!fs::exists(*input)) throw BadInput(input->string() + ": does not exist");

  const fs::path bundleFile = bundlePath();
  if (!fs::exists(bundleFile)) {
    std::cerr << "arbiter view: the page script " << bundleFile.string()
              << " is missing (arbiter was built without node/npm; see docs/viewer.md)\n";
    return kExitInternalError;
  }
  const std::string bundle = readText(bundleFile);

  std::vector<ViewInput> runs;
  std::vector<fs::path> pages;
  std::optional<fs::path> batchDir;
  if (fs::is_directory(*input)) {
    if (fs::exists(*input / "trace.jsonl")) {
      runs.push_back({*input / "trace.jsonl", graph, *input / "summary.json", withMap});
      pages.push_back(out ? *out : *input / "view.html");
    } else {
      std::vector<fs::path> dirs;
      for (const auto& entry : fs::directory_iterator(*input)) {
        if (entry.is_directory() && fs::exists(entry.path() / "trace.jsonl")) dirs.push_back(entry.path());
      }
      std::sort(dirs.begin(), dirs.end());
      if (dirs.empty()) throw BadInput(input->string() + ": no trace.jsonl in it or in its subfolders");
      if (out) throw BadInput("arbiter view: --out is for a single drive; " + input->string() + " is a batch");
      for (const auto& d : dirs) {
        runs.push_back({d / "trace.jsonl", graph, d / "summary.json", withMap});
        pages.push_back(d / "view.html");
      }
      batchDir = *input;
    }
  } else {
    runs.push_back({*input, graph, input->parent_path() / "summary.json", withMap});
    pages.push_back(out ? *out : input->parent_path() / "view.html");
  }

  std::vector<std::pair<std::string, Json>> written;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    Json data = viewData(runs[k], readText(runs[k].trace));
    writeFile(pages[k], pageHtml(data, bundle));
    std::cout << pages[k].string() << '\n';
    data.erase("map");
    written.emplace_back(runs[k].trace.parent_path().filename().string(), std::move(data));
  }
  fs::path served = pages.front();
  if (batchDir) {
    served = *batchDir / "index.html";
    writeFile(served, indexHtml(*batchDir, written));
    std::cout << served.string() << '\n';
  }
  if (port) {
    if (batchDir) throw BadInput("arbiter view: --serve serves one page; give one drive folder");
    return serve(served, *port);
  }
  return kExitOk;
}

int runViewChecked(arbiter::tools::Args args) {
  try {
    return runView(args);
  } catch (const BadInput& e) {
    std::cerr << "arbiter view: " << e.what() << '\n';
    return kExitBadInput;
  }
}

}  // namespace

namespace arbiter::tools {

// The build tree and the install tree both have the script in share/arbiter/view/ beside bin/.
fs::path viewBundlePath() {
  if (const char* env = std::getenv("ARBITER_VIEW_BUNDLE"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return exe.parent_path().parent_path() / "share" / "arbiter" / "view" / "viewer.js";
}

std::string drivePage(const fs::path& file, const std::string& text, bool live) {
  const fs::path bundle = viewBundlePath();
  if (!fs::exists(bundle)) throw std::runtime_error("the page script " + bundle.string() + " is missing (docs/viewer.md)");
  ViewInput input;
  input.trace = file;
  Json data = viewData(input, text);
  if (live) data["live"] = true;
  return pageHtml(data, readText(bundle));
}

}  // namespace arbiter::tools

ARBITER_SUBCOMMAND(view, "a self-contained HTML page that plays back a drive's decisions", runViewChecked);

#endif
