// Running SPIN on generated models, and replaying what it found in the real kernel.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/replay.hpp"

namespace arbiter::verification {

namespace arb = arbiter::arbitration;
namespace fs = std::filesystem;

namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `command` in `dir` with a time limit; returns (exit code, combined output).
std::pair<int, std::string> run(const std::string& relativeDir, const std::string& command, int timeoutSeconds) {
  // Absolute: the log is redirected to after the `cd`, where a relative path would not resolve.
  const auto dir = fs::absolute(relativeDir).string();
  const auto log = (fs::path(dir) / "command.log").string();
  const std::string full = "cd " + quote(dir) + " && timeout " + std::to_string(timeoutSeconds) + " " + command +
                           " > " + quote(log) + " 2>&1";
  const int status = std::system(full.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return {code, text.str()};
}

std::uint64_t number(const std::string& text, const std::regex& pattern) {
  std::smatch m;
  return std::regex_search(text, m, pattern) ? std::stoull(m[1]) : 0;
}

SpinResult check(const PromelaModel& model, const PromelaProperty& p, const SpinOptions& options) {
  static const std::regex errors(R"(errors: (\d+))");
  static const std::regex stored(R"((\d+) states, stored)");
  static const std::regex transitions(R"((\d+) transitions \(= stored\+matched\))");
  static const std::regex memory(R"(([\d.]+)\s+total actual memory usage)");
  SpinResult r;
  r.property = p.name;
  r.invariant = p.invariant;
  r.expectViolation = p.expectViolation;
  fs::remove(fs::path(options.workDir) / "model.pml.trail");
  const auto start = std::chrono::steady_clock::now();
  if (options.progress) options.progress("pan: " + p.name);
  auto [code, out] = run(options.workDir,
                         "./pan -a -N " + p.name + " -m" + std::to_string(options.maxDepth) + " -w" + std::to_string(options.hashBits),
                         options.timeoutSeconds);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::smatch m;
  if (code != 0 || !std::regex_search(out, m, errors)) {
    r.error = code == 124 ? "pan timed out after " + std::to_string(options.timeoutSeconds) + " s"
                          : "pan gave no verdict (exit " + std::to_string(code) + "):\n" + out;
    return r;
  }
  r.violated = std::stoull(m[1]) > 0;  // pan exits 0 even when it found errors: read the line
  r.states = number(out, stored);
  r.transitions = number(out, transitions);
  std::smatch mm;
  if (std::regex_search(out, mm, memory)) r.memoryMb = std::stod(mm[1]);
  if (r.violated && fs::exists(fs::path(options.workDir) / "model.pml.trail")) {
    // With ltl blocks, plain `spin -t` replays the trail (PITFALLS.md).
    auto [tcode, trail] = run(options.workDir, "spin -t model.pml", 120);
    if (tcode == 0) r.trail = parseModelOutput(trail, model.structure);
    fs::rename(fs::path(options.workDir) / "model.pml.trail", fs::path(options.workDir) / (p.name + ".trail"));
  }
  // The search was cut at the depth limit: what it did not see may violate the property.
  r.bounded = out.find("max search depth too small") != std::string::npos;
  r.passed = r.violated == r.expectViolation && !(r.bounded && !r.violated);
  return r;
}

}  // namespace

std::vector<SpinResult> runSpin(const PromelaModel& model, const SpinOptions& options) {
  fs::create_directories(options.workDir);
  {
    std::ofstream out(fs::path(options.workDir) / "model.pml");
    out << model.text;
  }
  auto [spinCode, spinOut] = run(options.workDir, "spin -a model.pml", 120);
  if (spinCode != 0) throw std::runtime_error("spin -a failed (exit " + std::to_string(spinCode) + "):\n" + spinOut);
  // -O0: pan.c of a big model takes minutes at -O2 (PITFALLS.md).
  auto [ccCode, ccOut] = run(options.workDir, "cc -O0 -w -DVECTORSZ=4096 -o pan pan.c", 300);
  if (ccCode != 0) throw std::runtime_error("compiling pan.c failed:\n" + ccOut);

  std::vector<SpinResult> results;
  // First all invariants in one search; when that claim holds, each of them holds.
  SpinResult together;
  bool allHold = false;
  const auto invariants = std::count_if(model.properties.begin(), model.properties.end(),
                                        [](const PromelaProperty& p) { return !p.expectViolation; });
  if (invariants > 1) {
    together = check(model, {"all_invariants", "", "", false}, options);
    allHold = together.error.empty() && !together.violated && !together.bounded;
  }
  for (const auto& p : model.properties) {
    if (allHold && !p.expectViolation) {
      SpinResult r = together;
      r.property = p.name;
      r.invariant = p.invariant;
      r.passed = true;
      r.checkedTogether = true;
      results.push_back(std::move(r));
      continue;
    }
    results.push_back(check(model, p, options));
  }
  return results;
}

std::vector<ModelTick> simulate(const PromelaModel& model, const std::string& workDir, int seed) {
  fs::create_directories(workDir);
  {
    std::ofstream out(fs::path(workDir) / "model.pml");
    out << model.text;
  }
  // -u: at most this many steps, for free models that would run forever.
  auto [code, out] = run(workDir, "spin -n" + std::to_string(seed) + " -u100000 model.pml", 120);
  if (code != 0) throw std::runtime_error("spin simulation failed (exit " + std::to_string(code) + "):\n" + out);
  return parseModelOutput(out, model.structure);
}

std::vector<std::int32_t> replayInKernel(const arb::GraphStructure& structure, const std::vector<ModelTick>& ticks) {
  arb::AbstractGraph graph(arb::buildAbstract(structure), arb::abstractVerifier());
  const auto rows = kernelInputsFor(ticks, structure);
  if (!rows) throw std::runtime_error("replay: no real costs realize the cost choices of this run");
  std::vector<std::int32_t> winners;
  const auto initial = graph.state();
  for (std::size_t k = 0; k < ticks.size(); ++k) {
    if (k == 0 || ticks[k - 1].contextDropped) {
      auto state = ticks[k].before;
      state.activeSince = initial.activeSince;
      state.rng = initial.rng;
      graph.restore(state);
    }
    const auto decision = graph.tick((*rows)[k], arb::Time{0.001 * static_cast<double>(k)});
    winners.push_back(decision.leaf);
  }
  return winners;
}

}  // namespace arbiter::verification

namespace arbiter::verification {

bool SpinVerification::allPassed() const {
  for (const auto& m : models) {
    for (const auto& r : m.results) {
      if (!r.passed) return false;
    }
  }
  return !models.empty();
}

SpinVerification verifyWithSpin(const arb::GraphStructure& structure, bool compositional, const SpinOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (const auto problem = spinLimitProblem(structure, compositional); !problem.empty()) throw std::invalid_argument(problem);
  SpinVerification out;
  std::map<std::string, std::int32_t> seen;  // the model's text with neutral names -> first model
  std::size_t arbitrators = 0;
  for (const auto& n : structure) arbitrators += n.kind != arb::NodeKind::Behavior ? 1 : 0;
  const auto check = [&](std::int32_t node, const arb::GraphStructure& s, const PromelaOptions& po, std::size_t size) {
    SpinModelReport report;
    report.node = node;
    report.name = structure[static_cast<std::size_t>(node)].name;
    report.options = size;
    report.compositional = po.freeOptions;
    report.structure = s;
    const auto model = toPromela(s, po);
    if (po.freeOptions) {
      // Arbitrators of the same shape (deep chains, repeated sub-graphs) give the same model
      // up to names: SPIN runs once, the others take its results (trails are by node index).
      auto neutral = s;
      for (std::size_t i = 0; i < neutral.size(); ++i) {
        // Appended, not "n" + to_string(i): GCC 12 at -O3 raises a false -Wrestrict on that.
        neutral[i].name = "n";
        neutral[i].name += std::to_string(i);
      }
      auto untitled = po;
      untitled.title.clear();
      const auto key = toPromela(neutral, untitled).text;
      const auto [it, fresh] = seen.emplace(key, static_cast<std::int32_t>(out.models.size()));
      if (!fresh) {
        const auto& first = out.models[static_cast<std::size_t>(it->second)];
        report.results = first.results;
        report.sameAs = it->second;
        out.models.push_back(std::move(report));
        return;
      }
    }
    if (options.progress) {
      options.progress("SPIN model " + std::to_string(out.models.size() + 1) + "/" +
                       std::to_string(po.freeOptions ? arbitrators : 1) + " '" + report.name + "'");
    }
    SpinOptions o = options;
    o.workDir = (fs::path(options.workDir) / ("model-" + std::to_string(node))).string();
    const auto before = std::chrono::steady_clock::now();
    report.results = runSpin(model, o);
    double pan = 0.0;
    for (const auto& r : report.results) pan += r.seconds;
    report.compileSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - before).count() - pan;
    out.models.push_back(std::move(report));
  };
  if (!compositional) {
    check(0, structure, PromelaOptions{}, structure.size());
  } else {
    for (std::size_t i = 0; i < structure.size(); ++i) {
      if (structure[i].kind == arb::NodeKind::Behavior) continue;
      PromelaOptions po;
      po.freeOptions = true;
      po.checkRootInvariants = i == 0;
      po.title = "compositional model of '" + structure[i].name + "'";
      check(static_cast<std::int32_t>(i), isolateArbitrator(structure, static_cast<std::int32_t>(i)), po,
            structure[i].children.size());
    }
    if (out.models.empty()) check(0, structure, PromelaOptions{}, structure.size());  // a lone behavior
  }
  // I2's "not shadowed" quantifies over every state satisfying Inv and asks for some inputs in
  // each: SPIN establishes it for none. Only its failure shows: no run of the whole graph's
  // model selects F, so from the initial state no inputs do.
  out.notShadowed = SpinClaim::NotChecked;
  for (const auto& m : out.models) {
    for (const auto& r : m.results) {
      if (r.expectViolation && r.error.empty() && !r.violated && !r.bounded) out.notShadowed = SpinClaim::Violated;
    }
  }
  if (out.notShadowed == SpinClaim::NotChecked) {
    out.notChecked.push_back({"I2", "not shadowed",
                              "SPIN explores the runs from the initial state; \"not shadowed\" asks, for every state "
                              "satisfying Inv, for some inputs that select the fallback, which no property of runs "
                              "states (the SMT engine decides it: --engine smt or all)"});
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

namespace {

/// Tick times and initial `since` values under which the kernel's dwell clocks (K4) agree with
/// the trail's free dwell choices: for a cost arbitrator with a dwell time d that is in
/// control before tick k, the model held its option by the dwell (dw = 2), so t_k - since < d,
/// or skipped the dwell although the option was applicable (the dwell had expired), so
/// t_k - since >= d (each with a small margin). `since` is the time of the tick that began the current activation, or a
/// free initial value. Difference constraints, solved by Bellman-Ford; std::nullopt if none.
struct Timing {
  std::vector<double> times;
  std::vector<double> since;  ///< per node, for the first tick's state
};

std::optional<Timing> dwellTiming(const std::vector<ModelTick>& ticks, const arb::GraphStructure& s) {
  const auto m = ticks.size();
  const auto n = s.size();
  // Variables: t_0 .. t_{m-1}, then one initial since per node, then a virtual source.
  const auto sinceVar = [&](std::size_t node) { return m + node; };
  const auto source = m + n;
  struct Edge {
    std::size_t from, to;  // x_to - x_from <= weight
    double weight;
  };
  std::vector<Edge> edges;
  double smallest = 1.0;
  for (const auto& info : s) {
    if (info.kind == arb::NodeKind::Cost && info.minDwell > 0.0) smallest = std::min(smallest, info.minDwell);
  }
  // Margins: "<" and ">=" each by `strict`, so that the kernel's double comparisons agree
  // after rounding; consecutive ticks `gap` apart, small enough that any number of ticks fits
  // inside one dwell time.
  const double strict = smallest / 1024.0;
  const double gap = strict / static_cast<double>(m + 1);
  for (std::size_t k = 0; k + 1 < m; ++k) edges.push_back({k + 1, k, -gap});  // t_k - t_{k+1} <= -gap
  for (std::size_t a = 0; a < n; ++a) {
    const auto& info = s[a];
    if (info.kind != arb::NodeKind::Cost || !(info.minDwell > 0.0)) continue;
    const double d = info.minDwell;
    edges.push_back({0, sinceVar(a), 0.0});  // since <= t_0
    std::size_t start = sinceVar(a);         // the variable of the current activation's time
    for (std::size_t k = 0; k < m; ++k) {
      const auto option = ticks[k].before.activeOption[a];
      if (option >= 0) {
        const auto o = static_cast<std::size_t>(info.children[static_cast<std::size_t>(option)]);
        const auto& in = ticks[k].inputs[o];
        const bool heldByCommitment = !s[o].flags.interruptable() && in.commitment;
        if (ticks[k].dwell[a]) {
          edges.push_back({start, k, d - strict});  // t_k - since <= d - strict
        } else if (!heldByCommitment && (in.invocation || in.commitment)) {
          edges.push_back({k, start, -d - strict});  // since - t_k <= -(d + strict)
        }
      }
      const auto after = k + 1 < m ? ticks[k + 1].before.activeOption[a] : option;
      if (after >= 0 && after != option) start = k;  // G2: since moves to this tick's time
    }
  }
  std::vector<double> x(source + 1, 0.0);
  for (std::size_t v = 0; v < source; ++v) edges.push_back({source, v, 0.0});
  bool changed = true;
  for (std::size_t round = 0; round <= source && changed; ++round) {
    changed = false;
    for (const auto& e : edges) {
      if (x[e.from] + e.weight < x[e.to] - 1e-12) {
        x[e.to] = x[e.from] + e.weight;
        changed = true;
      }
    }
  }
  if (changed) return std::nullopt;
  // Shift so that no time or since is negative (replay files and traces read better).
  double origin = 0.0;
  for (std::size_t v = 0; v < source; ++v) origin = std::min(origin, x[v]);
  Timing out;
  for (std::size_t k = 0; k < m; ++k) out.times.push_back(x[k] - origin);
  for (std::size_t a = 0; a < n; ++a) out.since.push_back(x[sinceVar(a)] - origin);
  return out;
}

}  // namespace

ReplayFile replayOfTrail(const arb::GraphStructure& modelStructure, const SpinResult& result) {
  if (result.trail.empty()) throw std::runtime_error("replay: SPIN gave no trail for " + result.property);
  std::size_t first = 0;
  for (std::size_t k = 0; k + 1 < result.trail.size(); ++k) {
    if (result.trail[k].contextDropped) first = k + 1;
  }
  const std::vector<ModelTick> ticks(result.trail.begin() + static_cast<std::ptrdiff_t>(first), result.trail.end());
  const auto rows = kernelInputsFor(ticks, modelStructure);
  if (!rows) throw std::runtime_error("replay: no real costs realize the cost choices of this trail");
  ReplayFile replay;
  replay.structure = modelStructure;
  replay.state = initialState(modelStructure);
  replay.state.rootInControl = ticks.front().before.rootInControl;
  replay.state.activeOption = ticks.front().before.activeOption;
  bool dwell = false;
  for (const auto& info : modelStructure) dwell = dwell || (info.kind == arb::NodeKind::Cost && info.minDwell > 0.0);
  std::vector<double> times;
  for (std::size_t k = 0; k < rows->size(); ++k) times.push_back(static_cast<double>(k));
  if (dwell) {
    const auto timing = dwellTiming(ticks, modelStructure);
    if (!timing) throw std::runtime_error("replay: no tick times realize the dwell choices of this trail");
    times = timing->times;
    for (std::size_t a = 0; a < modelStructure.size(); ++a) {
      if (replay.state.activeOption[a] >= 0) replay.state.activeSince[a] = timing->since[a];
    }
  }
  for (std::size_t k = 0; k < rows->size(); ++k) replay.ticks.push_back({times[k], (*rows)[k]});
  replay.invariant = result.invariant;
  replay.description = "SPIN trail of " + result.property + (first > 0 ? " (from the context's last drop on)" : "");
  // The model draws freely; find generator states under which the kernel draws the same.
  std::vector<std::vector<std::int32_t>> draws;
  for (const auto& tick : ticks) draws.push_back(tick.selected);
  if (!matchRandomDraws(replay, draws)) {
    replay.description += " (no generator state found under which the random arbitrators draw as in the trail)";
  }
  return replay;
}

}  // namespace arbiter::verification
