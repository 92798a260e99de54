// `arbiter commonroad`: a CommonRoad benchmark batch (simulation/commonroad_run.hpp,
// docs/commonroad.md). Each scenario is driven from its planning problem's initial state towards
// its goal with the recorded obstacles replayed (--reactive: the recorded vehicles drive with IDM
// from their recorded states), scored, and written into --out/<scenario>/ (trace.jsonl for
// `arbiter view` and replays, summary.json, result.json, solution.xml); the batch's table goes to
// stdout and results.json into --out. `merge` joins shards' results.json into one table.

#if defined(ARBITER_HAVE_SIMULATION)

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "arbiter/simulation/commonroad_run.hpp"
#include "arbiter/simulation/drive.hpp"
#include "arbiter/tools/args.hpp"
#include "arbiter/tools/subcommand.hpp"

namespace {

namespace fs = std::filesystem;
namespace sim = arbiter::simulation;
using namespace arbiter::tools;

constexpr const char* kUsage =
    "usage: arbiter commonroad FILE|DIR... [--reactive] [--graph full|experiment] [--jobs N]\n"
    "                          [--shard I/N] [--out DIR] [--json] [--seed S] [--cost JB1|WX1|SM1]\n"
    "       arbiter commonroad merge DIR... [--json]\n\n"
    "Runs CommonRoad scenarios (the .xml files given, and those in the folders given, recursively)\n"
    "closed loop: the stack drives from each planning problem's initial state towards its goal\n"
    "region with the recorded obstacles replayed, until the goal is reached (CommonRoad's goal\n"
    "semantics) or the scenario's time ends. --reactive replaces the recorded vehicles by IDM\n"
    "agents starting from their recorded states. Scores: goal reached (or which part failed),\n"
    "collisions and who was at fault, offroad ticks, minimum distance and TTC, maximum |jerk|, the\n"
    "cost functions JB1, WX1 and SM1, the computation time per tick (docs/commonroad.md).\n\n"
    "Writes --out (default commonroad-out)/results.json and, per scenario, --out/<name>/ with\n"
    "trace.jsonl (`arbiter view --out/<name>`), summary.json, result.json and solution.xml (a\n"
    "CommonRoad solution: KS states of vehicle type 2, cost function --cost, default SM1).\n"
    "Prints the table (--json: results.json instead); a progress bar on a terminal.\n\n"
    "--jobs N runs N scenarios at a time (each scenario's result is the same whatever N).\n"
    "--shard I/N takes every N-th scenario of the sorted list, starting at the I-th (0 <= I < N),\n"
    "for Slurm array jobs or GNU parallel; `merge` joins the shards' --out folders into the table\n"
    "of one run.\n\n"
    "exit codes: 0 every scenario with a planning problem reached its goal without an at-fault\n"
    "collision, 1 otherwise, 2 bad input (a file that is not CommonRoad, a planning problem that\n"
    "cannot be driven, a missing or empty folder; named), 3 internal error\n";

template <class T>
T integer(std::string_view text, std::string_view option) {
  return integerOption<T>(text, option);
}

/// The scenario files of the arguments, sorted by path, each once.
std::vector<fs::path> scenarioFiles(const std::vector<std::string>& inputs) {
  std::set<fs::path> files;
  for (const auto& in : inputs) {
    const fs::path p(in);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::size_t found = 0;
      for (const auto& e : fs::recursive_directory_iterator(p, ec)) {
        if (e.is_regular_file() && e.path().extension() == ".xml") {
          files.insert(e.path().lexically_normal());
          ++found;
        }
      }
      if (found == 0) throw UsageError(in + ": no .xml file in this folder");
    } else if (fs::is_regular_file(p, ec)) {
      files.insert(p.lexically_normal());
    } else {
      throw UsageError(in + ": no such file or folder");
    }
  }
  return {files.begin(), files.end()};
}

/// The folder of a scenario's output: its file name without .xml (a second file of the same name
/// from another folder gets its index appended).
std::vector<std::string> outputNames(const std::vector<fs::path>& files) {
  std::vector<std::string> names;
  std::set<std::string> used;
  for (std::size_t i = 0; i < files.size(); ++i) {
    std::string n = files[i].stem().string();
    if (used.count(n)) n += "-" + std::to_string(i);
    used.insert(n);
    names.push_back(n);
  }
  return names;
}

void progressBar(std::size_t done, std::size_t total, const std::string& last) {
  const double share = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const int filled = static_cast<int>(share * 30.0);
  std::fprintf(stderr, "\r[%-30s] %zu/%zu %-40.40s", std::string(static_cast<std::size_t>(filled), '#').c_str(), done, total,
               last.c_str());
}

int report(const std::vector<sim::CommonRoadRun>& runs, bool json, bool badInput) {
  if (json) {
    std::cout << sim::resultsJson(runs);
  } else {
    std::cout << sim::resultsTable(runs);
  }
  if (badInput) return kExitBadInput;
  const bool all = std::all_of(runs.begin(), runs.end(), [](const auto& r) { return r.passed(); });
  return all ? kExitOk : kExitCheckFailed;
}

int runMerge(Args args) {
  std::vector<std::string> dirs;
  bool json = false;
  for (std::size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--json") {
      json = true;
    } else if (args[i] == "--help" || args[i] == "-h") {
      std::cout << kUsage;
      return kExitOk;
    } else if (args[i].starts_with("--")) {
      std::cerr << "arbiter commonroad merge: unexpected option '" << args[i] << "'\n\n" << kUsage;
      return kExitBadInput;
    } else {
      dirs.emplace_back(args[i]);
    }
  }
  if (dirs.empty()) {
    std::cerr << "arbiter commonroad merge: no folder given\n\n" << kUsage;
    return kExitBadInput;
  }
  std::vector<sim::CommonRoadRun> runs;
  try {
    for (const auto& d : dirs) {
      const fs::path file = fs::path(d) / "results.json";
      std::ifstream in(file);
      if (!in) throw sim::CommonRoadInputError(d + ": no results.json in it");
      std::stringstream text;
      text << in.rdbuf();
      for (auto& r : sim::parseResults(text.str(), file.string())) runs.push_back(std::move(r));
    }
  } catch (const sim::CommonRoadInputError& e) {
    std::cerr << "arbiter commonroad merge: " << e.what() << '\n';
    return kExitBadInput;
  }
  // The order of one run: sorted by path; a scenario in two shards is bad input.
  std::stable_sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.file < b.file; });
  for (std::size_t i = 1; i < runs.size(); ++i) {
    if (runs[i].file == runs[i - 1].file) {
      std::cerr << "arbiter commonroad merge: " << runs[i].file << " is in more than one of the folders\n";
      return kExitBadInput;
    }
  }
  return report(runs, json, std::any_of(runs.begin(), runs.end(), [](const auto& r) { return !r.error.empty(); }));
}

/// Drives one scenario in this process and writes its folder: trace.jsonl, summary.json,
/// solution.xml and result.json.
sim::CommonRoadRun runOne(const fs::path& file, const fs::path& dir, const sim::CommonRoadOptions& options,
                          const std::string& cost) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  std::ofstream trace(dir / "trace.jsonl", std::ios::binary);
  sim::CommonRoadOptions o = options;
  o.traceSink = [&trace](const std::string& line) { trace << line << '\n'; };
  sim::CommonRoadRun run;
  try {
    sim::Summary summary;
    run = sim::runCommonRoad(file, o, &summary);
    std::ofstream(dir / "summary.json") << sim::summaryJson(summary);
    if (run.hasPlanningProblem) std::ofstream(dir / "solution.xml") << sim::solutionXml(run, cost);
  } catch (const sim::CommonRoadInputError& e) {
    run = {};
    run.file = file.string();
    run.error = e.what();
  } catch (const std::exception& e) {
    run = {};
    run.file = file.string();
    run.error = std::string("internal error: ") + e.what();
  }
  trace.close();
  if (!run.hasPlanningProblem) fs::remove(dir / "trace.jsonl", ec);  // nothing was driven
  std::ofstream(dir / "result.json") << sim::runJson(run);
  return run;
}

/// Drives one scenario in a child process (`arbiter commonroad --one`): Ipopt's linear solver
/// MUMPS keeps global state and must not run in two threads of one process at once.
sim::CommonRoadRun runChild(const fs::path& file, const fs::path& dir, const sim::CommonRoadOptions& options,
                            const std::string& cost) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  fs::remove(dir / "result.json", ec);
  std::vector<std::string> argv{"arbiter", "commonroad", "--one", file.string(), "--out", dir.string(), "--cost", cost,
                                "--seed", std::to_string(options.seed), "--graph",
                                options.graph == arbiter::behaviors::GraphKind::Full ? "full" : "experiment"};
  if (options.reactive) argv.emplace_back("--reactive");
  std::vector<char*> raw;
  for (auto& a : argv) raw.push_back(a.data());
  raw.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  const std::string log = (dir / "stderr.txt").string();
  posix_spawn_file_actions_addopen(&actions, 2, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, "/proc/self/exe", &actions, nullptr, raw.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  int status = 0;
  if (spawned == 0) waitpid(pid, &status, 0);
  sim::CommonRoadRun run;
  std::ifstream in(dir / "result.json");
  std::stringstream text;
  text << in.rdbuf();
  if (spawned == 0 && in && WIFEXITED(status)) {
    try {
      run = sim::parseRun(text.str(), (dir / "result.json").string());
      fs::remove(dir / "stderr.txt", ec);
      return run;
    } catch (const sim::CommonRoadInputError&) {
    }
  }
  std::ifstream errors(log);
  std::stringstream message;
  message << errors.rdbuf();
  run.file = file.string();
  run.error = "internal error: the run's process " +
              (spawned != 0 ? std::string("could not start") : WIFSIGNALED(status) ? "died of signal " + std::to_string(WTERMSIG(status)) : "wrote no result") +
              (message.str().empty() ? "" : ": " + message.str());
  return run;
}

int runCommonRoad(Args args) {
  if (!args.empty() && args[0] == "merge") return runMerge(args);
  bool one = false;
  std::vector<std::string> inputs;
  sim::CommonRoadOptions options;
  fs::path out = "commonroad-out";
  bool json = false;
  unsigned jobs = 1;
  std::size_t shard = 0, shards = 1;
  std::string cost = "SM1";
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string_view a = args[i];
      auto value = [&]() -> std::string_view {
        if (i + 1 >= args.size()) throw UsageError(std::string(a) + " needs a value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return kExitOk;
      } else if (a == "--one") {
        one = true;  // internal: one scenario into --out itself (the child of --jobs)
      } else if (a == "--reactive") {
        options.reactive = true;
      } else if (a == "--graph") {
        const auto kind = arbiter::behaviors::graphKindFromString(value());
        if (!kind) throw UsageError("--graph needs full or experiment");
        options.graph = *kind;
      } else if (a == "--jobs") {
        jobs = integer<unsigned>(value(), a);
        if (jobs == 0 || jobs > 256) throw UsageError("--jobs needs a count from 1 to 256");
      } else if (a == "--shard") {
        const std::string v(value());
        const auto slash = v.find('/');
        if (slash == std::string::npos) throw UsageError("--shard needs I/N (0 <= I < N), not '" + v + "'");
        shard = integer<std::size_t>(std::string_view(v).substr(0, slash), a);
        shards = integer<std::size_t>(std::string_view(v).substr(slash + 1), a);
        if (shards == 0 || shard >= shards) throw UsageError("--shard needs I/N with 0 <= I < N, not '" + v + "'");
      } else if (a == "--out") {
        out = std::string(value());
      } else if (a == "--json") {
        json = true;
      } else if (a == "--seed") {
        options.seed = integer<std::uint64_t>(value(), a);
      } else if (a == "--cost") {
        cost = std::string(value());
        if (cost != "JB1" && cost != "WX1" && cost != "SM1") throw UsageError("--cost needs JB1, WX1 or SM1, not '" + cost + "'");
      } else if (a.starts_with("--")) {
        throw UsageError("unexpected option '" + std::string(a) + "'");
      } else {
        inputs.emplace_back(a);
      }
    }
    if (inputs.empty()) throw UsageError("no scenario file or folder given");
  } catch (const UsageError& e) {
    std::cerr << "arbiter commonroad: " << e.what() << "\n\n" << kUsage;
    return kExitBadInput;
  }

  if (one) {
    if (inputs.size() != 1) return kExitBadInput;
    const auto run = runOne(inputs.front(), out, options, cost);
    return !run.error.empty() ? kExitBadInput : run.passed() ? kExitOk : kExitCheckFailed;
  }
  std::vector<fs::path> all;
  try {
    all = scenarioFiles(inputs);
  } catch (const UsageError& e) {
    std::cerr << "arbiter commonroad: " << e.what() << '\n';
    return kExitBadInput;
  }
  const auto allNames = outputNames(all);
  std::vector<fs::path> files;
  std::vector<std::string> names;
  for (std::size_t i = shard; i < all.size(); i += shards) {
    files.push_back(all[i]);
    names.push_back(allNames[i]);
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) {
    std::cerr << "arbiter commonroad: cannot write into " << out.string() << '\n';
    return kExitBadInput;
  }

  std::vector<sim::CommonRoadRun> runs(files.size());
  std::vector<std::string> errors(files.size());
  std::atomic<std::size_t> next{0};
  std::size_t done = 0;
  std::mutex mutex;
  const bool terminal = isatty(fileno(stderr)) != 0;
  auto work = [&] {
    for (std::size_t i = next++; i < files.size(); i = next++) {
      const fs::path dir = out / names[i];
      auto run = jobs > 1 ? runChild(files[i], dir, options, cost) : runOne(files[i], dir, options, cost);
      if (!run.error.empty()) errors[i] = run.error;
      const std::lock_guard lock(mutex);
      runs[i] = std::move(run);
      ++done;
      if (terminal) progressBar(done, files.size(), names[i]);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < std::min<std::size_t>(jobs, files.size()); ++k) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (terminal) std::fputc('\n', stderr);

  std::ofstream(out / "results.json") << sim::resultsJson(runs);
  bool badInput = false, internal = false;
  for (const auto& e : errors) {
    if (e.empty()) continue;
    std::cerr << "arbiter commonroad: " << e << '\n';
    if (e.starts_with("internal error: ")) {
      internal = true;
    } else {
      badInput = true;
    }
  }
  const int code = report(runs, json, badInput);
  if (!json) std::cout << "wrote " << (out / "results.json").string() << " and a folder per scenario\n";
  return internal ? kExitInternalError : code;
}

}  // namespace

ARBITER_SUBCOMMAND(commonroad, "run CommonRoad scenarios closed loop and score them (batch, shards, merge)", runCommonRoad);

#endif  // ARBITER_HAVE_SIMULATION
