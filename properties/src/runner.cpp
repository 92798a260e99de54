#include "arbiter/properties/runner.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <ostream>
#include <random>
#include <sstream>
#include <stdexcept>

#include <rapidcheck.h>

#include "arbiter/arbitration/describe.hpp"
#include "arbiter/examples/paper_graphs.hpp"
#include "arbiter/properties/properties.hpp"

namespace arbiter::properties {

namespace {

namespace ex = arbiter::examples;

// Progress of long runs on stderr, about every 10 %.
class ProgressListener final : public rc::detail::TestListener {
 public:
  ProgressListener(std::ostream& err, std::string name, int runs, bool on)
      : err_(err), name_(std::move(name)), runs_(runs), on_(on), step_(std::max(1, runs / 10)) {}
  void onTestCaseFinished(const rc::detail::CaseDescription& description) override {
    if (description.result.type != rc::detail::CaseResult::Type::Success) return;
    ++done_;
    if (on_ && done_ % step_ == 0 && done_ < runs_) {
      err_ << "  ... " << name_ << ": " << done_ << "/" << runs_ << " cases\n" << std::flush;
    }
  }
  void onShrinkTried(const rc::detail::CaseDescription&, bool accepted) override {
    if (accepted) ++shrinks_;
  }
  void onTestFinished(const rc::detail::TestMetadata&, const rc::detail::TestResult&) override {}
  [[nodiscard]] int shrinks() const noexcept { return shrinks_; }

 private:
  std::ostream& err_;
  std::string name_;
  int runs_;
  bool on_;
  int step_;
  int done_ = 0;
  int shrinks_ = 0;
};

std::string friendlyType(const std::string& type) {
  if (type.find("NodeInfo") != std::string::npos) return "graph";
  if (type.find("AbstractInputs") != std::string::npos) return "tick table";
  if (type.find("GraphState") != std::string::npos) return "state restored before the first tick";
  if (type.find("Start") != std::string::npos) return "start";
  if (type.find("VerifierMode") != std::string::npos) return "verifier";
  if (type.find("rc::state") != std::string::npos || type.find("Command") != std::string::npos) return "commands";
  return type;
}

std::string indent(const std::string& text, const std::string& prefix) {
  std::string out;
  std::istringstream in(text);
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    if (line.empty() && first) continue;
    out += prefix + line + "\n";
    first = false;
  }
  return out;
}

bool parseInt(std::string_view text, long long& value) {
  const auto* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && p == end;
}

void usage(std::ostream& out) {
  out << "usage: arbiter properties [options]\n\n"
         "Checks the kernel's properties (docs/properties.md) with RapidCheck on random graphs, or on one\n"
         "graph with random condition traces. One line per property: cases run and the verdict; on failure\n"
         "the shrunk counterexample (graph and tick table) and the command that reproduces it.\n\n"
         "options:\n"
         "  --runs N        cases per property (default 100)\n"
         "  --seed S        RapidCheck seed (default: random, printed)\n"
         "  --only NAMES    comma-separated property names (see --list); may be repeated\n"
         "  --graph G       check one graph: a built-in example (experiment, automated-driving) or a\n"
         "                  graph file (.json, the format of the verification module)\n"
         "  --max-ticks T   longest tick table (default 12)\n"
         "  --max-depth D   deepest random graph (default 5), --max-width W: options per arbitrator (8)\n"
         "  --no-shrink     report the first counterexample as found\n"
         "  --progress      show progress on stderr (default: on from 10000 runs), --no-progress\n"
         "  --list          list the properties and exit\n\n"
         "exit codes: 0 every property holds, 1 a property failed, 2 bad input or usage\n";
}

}  // namespace

std::vector<std::string> builtInGraphNames() { return {"experiment", "automated-driving"}; }

std::optional<arbitration::GraphStructure> builtInGraph(std::string_view name) {
  if (name == "experiment") return arbitration::describe(*ex::experimentGraph());
  if (name == "automated-driving") return arbitration::describe(*ex::automatedDrivingGraph());
  return std::nullopt;
}

int runProperties(const RunnerOptions& options, const GraphLoader& loader, std::ostream& out, std::ostream& err) {
  // Select.
  std::vector<const Property*> selected;
  for (const auto& name : options.only) {
    const auto* p = findProperty(name);
    if (!p) {
      err << "arbiter properties: unknown property '" << name << "' (see --list)\n";
      return 2;
    }
    if (std::find(selected.begin(), selected.end(), p) == selected.end()) selected.push_back(p);
  }
  if (options.only.empty()) {
    for (const auto& p : allProperties()) selected.push_back(&p);
  }
  if (options.runs < 1 || options.maxTicks < 1 || options.maxDepth < 1 || options.maxWidth < 1) {
    err << "arbiter properties: --runs, --max-ticks, --max-depth and --max-width must be >= 1\n";
    return 2;
  }

  // Scope.
  Scope scope;
  scope.maxTicks = options.maxTicks;
  scope.shape.maxDepth = options.maxDepth;
  scope.shape.maxWidth = options.maxWidth;
  std::string graphText = "random graphs (depth <= " + std::to_string(options.maxDepth) + ", width <= " +
                          std::to_string(options.maxWidth) + ")";
  if (!options.graph.empty()) {
    if (auto builtIn = builtInGraph(options.graph)) {
      scope.graph = std::move(*builtIn);
      graphText = "built-in graph '" + options.graph + "'";
    } else {
      if (!loader) {
        err << "arbiter properties: '" << options.graph
            << "' is no built-in graph (experiment, automated-driving), and this build has no graph file reader"
               " (the verification module)\n";
        return 2;
      }
      try {
        scope.graph = loader(options.graph);
      } catch (const std::exception& e) {
        err << "arbiter properties: " << e.what() << '\n';
        return 2;
      }
      graphText = "graph file '" + options.graph + "'";
    }
    try {
      validateStructure(*scope.graph);
    } catch (const std::exception& e) {
      err << "arbiter properties: " << options.graph << ": " << e.what() << '\n';
      return 2;
    }
    graphText += " (" + std::to_string(scope.graph->size()) + " nodes, " +
                 (isWellFormed(*scope.graph) ? "well-formed" : "not well-formed") + ")";
  }

  std::uint64_t seed = 0;
  if (options.seed) {
    seed = *options.seed;
  } else {
    std::random_device device;
    seed = (static_cast<std::uint64_t>(device()) << 32) ^ device();
  }
  const bool progress = options.progress.value_or(options.runs >= 10000);
  // RapidCheck announces its configuration (read from RC_PARAMS) on first use: make it name
  // the seed actually used. The runner passes its parameters to every check itself.
  ::setenv("RC_PARAMS", ("seed=" + std::to_string(seed) + " max_success=" + std::to_string(options.runs)).c_str(), 1);
  {
    // ... and keep that announcement off the report (it goes to std::cerr).
    std::ostringstream quiet;
    auto* saved = std::cerr.rdbuf(quiet.rdbuf());
    (void)rc::detail::configuration();
    std::cerr.rdbuf(saved);
  }

  out << "arbiter properties: " << selected.size() << " properties, " << options.runs << " cases each, seed " << seed
      << ", " << graphText << "\n";
  std::size_t width = 0;
  for (const auto* p : selected) width = std::max(width, p->name.size());

  int held = 0, failed = 0, skipped = 0;
  const auto start = std::chrono::steady_clock::now();
  for (const auto* p : selected) {
    out << "  " << std::left << std::setw(static_cast<int>(width)) << p->name << "  " << std::flush;
    PropertyOutcome outcome{p->name, p->rules, PropertyOutcome::Verdict::Skipped, 0, 0.0};
    const auto record = [&] {
      if (options.outcomes) options.outcomes->push_back(outcome);
    };
    if (p->wellFormedOnly && scope.graph && !isWellFormed(*scope.graph)) {
      out << "skipped: needs a well-formed graph (priority root, last option a last resort)\n";
      ++skipped;
      record();
      continue;
    }
    rc::detail::TestParams params;
    params.seed = seed;
    params.maxSuccess = options.runs;
    params.disableShrinking = !options.shrink;
    rc::detail::TestMetadata metadata;
    metadata.id = p->name;
    metadata.description = p->name;
    ProgressListener listener(err, p->name, options.runs, progress);
    const auto caseStart = std::chrono::steady_clock::now();
    const auto check = p->check;
    const auto result = rc::detail::checkProperty(rc::detail::toProperty([check, scope] { check(scope); }), metadata,
                                                  params, listener);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - caseStart).count();
    std::ostringstream time;
    time << std::fixed << std::setprecision(2) << seconds << " s";
    outcome.seconds = seconds;
    if (result.is<rc::detail::SuccessResult>()) {
      const auto& success = result.get<rc::detail::SuccessResult>();
      out << std::right << std::setw(6) << success.numSuccess << " cases  holds  (" << time.str() << ")\n";
      ++held;
      outcome.verdict = PropertyOutcome::Verdict::Holds;
      outcome.cases = success.numSuccess;
    } else if (result.is<rc::detail::FailureResult>()) {
      const auto& failure = result.get<rc::detail::FailureResult>();
      out << std::right << std::setw(6) << failure.numSuccess + 1 << " cases  FAILED (" << time.str() << ", "
          << listener.shrinks() << " shrinks)  [" << p->rules << "]\n";
      // RapidCheck's description is "file:line:\nRC_FAIL(...)\n\nmessage": keep the message.
      const auto blank = failure.description.rfind("\n\n");
      out << indent(blank == std::string::npos ? failure.description : failure.description.substr(blank + 2), "      ");
      out << "      counterexample:\n";
      if (scope.graph) out << "        graph (given):\n" << indent(showStructure(*scope.graph), "          ");
      for (const auto& [type, value] : failure.counterExample) {
        out << "        " << friendlyType(type) << ":\n" << indent(value, "          ");
      }
      out << "      reproduce: arbiter properties --only " << p->name << " --seed " << seed << " --runs " << options.runs;
      if (!options.graph.empty()) out << " --graph " << options.graph;
      if (options.maxTicks != 12) out << " --max-ticks " << options.maxTicks;
      if (options.maxDepth != 5) out << " --max-depth " << options.maxDepth;
      if (options.maxWidth != 8) out << " --max-width " << options.maxWidth;
      out << "\n";
      ++failed;
      outcome.verdict = PropertyOutcome::Verdict::Failed;
      outcome.cases = failure.numSuccess + 1;
    } else if (result.is<rc::detail::GaveUpResult>()) {
      const auto& gaveUp = result.get<rc::detail::GaveUpResult>();
      out << std::right << std::setw(6) << gaveUp.numSuccess << " cases  gave up: " << gaveUp.description << "\n";
      ++skipped;
      outcome.cases = gaveUp.numSuccess;
    } else {
      out << "error: " << result.get<rc::detail::Error>().description << "\n";
      ++failed;
      outcome.verdict = PropertyOutcome::Verdict::Failed;
    }
    record();
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out << "summary: " << held << " hold, " << failed << " failed, " << skipped << " skipped (" << std::fixed
      << std::setprecision(1) << total << " s)\n";
  return failed > 0 ? 1 : 0;
}

int runPropertiesCommand(std::span<const std::string_view> args, const GraphLoader& loader, std::ostream& out,
                         std::ostream& err) {
  RunnerOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto arg = args[i];
    const auto value = [&](std::string_view& v) {
      if (i + 1 >= args.size()) {
        err << "arbiter properties: " << arg << " needs a value (see --help)\n";
        return false;
      }
      v = args[++i];
      return true;
    };
    const auto number = [&](long long& n, long long min, long long max) {
      std::string_view v;
      if (!value(v)) return false;
      if (!parseInt(v, n) || n < min || n > max) {
        err << "arbiter properties: " << arg << " needs a whole number in [" << min << ", " << max << "], not '" << v << "'\n";
        return false;
      }
      return true;
    };
    long long n = 0;
    std::string_view v;
    if (arg == "--help" || arg == "-h") {
      usage(out);
      return 0;
    } else if (arg == "--list") {
      for (const auto& p : allProperties()) {
        out << std::left << std::setw(26) << p.name << std::setw(16) << p.rules << p.summary
            << (p.wellFormedOnly ? " (well-formed graphs)" : "") << "\n";
      }
      return 0;
    } else if (arg == "--runs") {
      if (!number(n, 1, 100000000)) return 2;
      options.runs = static_cast<int>(n);
    } else if (arg == "--seed") {
      if (!value(v)) return 2;
      std::uint64_t s = 0;
      const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), s);
      if (ec != std::errc() || p != v.data() + v.size()) {
        err << "arbiter properties: --seed needs an unsigned 64-bit number, not '" << v << "'\n";
        return 2;
      }
      options.seed = s;
    } else if (arg == "--only") {
      if (!value(v)) return 2;
      std::string list(v);
      std::size_t from = 0;
      while (from <= list.size()) {
        const auto comma = list.find(',', from);
        const auto name = list.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
        if (!name.empty()) options.only.push_back(name);
        if (comma == std::string::npos) break;
        from = comma + 1;
      }
    } else if (arg == "--graph") {
      if (!value(v)) return 2;
      options.graph = std::string(v);
    } else if (arg == "--max-ticks") {
      if (!number(n, 1, 10000)) return 2;
      options.maxTicks = static_cast<int>(n);
    } else if (arg == "--max-depth") {
      if (!number(n, 1, 12)) return 2;
      options.maxDepth = static_cast<int>(n);
    } else if (arg == "--max-width") {
      if (!number(n, 1, 64)) return 2;
      options.maxWidth = static_cast<int>(n);
    } else if (arg == "--no-shrink") {
      options.shrink = false;
    } else if (arg == "--progress") {
      options.progress = true;
    } else if (arg == "--no-progress") {
      options.progress = false;
    } else {
      err << "arbiter properties: unknown option '" << arg << "' (see --help)\n";
      return 2;
    }
  }
  return runProperties(options, loader, out, err);
}

}  // namespace arbiter::properties
