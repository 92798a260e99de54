#include "arbiter/planners/corridor_planner.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "corridor_nlp.hpp"
#include "reference_grid.hpp"

namespace arbiter::planners {

std::string toString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kInvalidInput: return "invalid input";
    case PlanStatus::kSolverFailed: return "solver failed";
    case PlanStatus::kConstraintViolated: return "constraint violated";
  }
  return "unknown";
}

namespace {

using detail::CorridorNlp;
using detail::FrenetState;
using detail::kStateSize;
using detail::NlpPoint;
using detail::ReferenceGrid;

std::string statusName(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "Unknown_Status";
}

// Position along the reference of an object's rear at time t (constant-velocity
// extrapolation beyond the prediction).
double leaderRearAt(const ReferenceGrid& grid, const ObjectPrediction& object, double t) {
  const auto& poses = object.poses;
  Eigen::Vector2d p;
  if (t <= poses.front().time || poses.size() == 1) {
    const auto& q = poses.front();
    const double dtq = std::max(0.0, t - q.time);
    p = q.position + dtq * q.speed * Eigen::Vector2d(std::cos(q.heading), std::sin(q.heading));
  } else if (t >= poses.back().time) {
    const auto& q = poses.back();
    p = q.position +
        (t - q.time) * q.speed * Eigen::Vector2d(std::cos(q.heading), std::sin(q.heading));
  } else {
    const auto it = std::upper_bound(poses.begin(), poses.end(), t,
                                     [](double value, const PredictedPose& q) { return value < q.time; });
    const auto& b = *it;
    const auto& a = *(it - 1);
    const double u = (t - a.time) / std::max(1e-9, b.time - a.time);
    p = a.position + u * (b.position - a.position);
  }
  return grid.arcLength(p) - 0.5 * object.length;
}

struct PreviousSolution {
  NlpPoint point;
  double time = 0.0;
  int steps = 0;
};

/// Positions along the reference under the hardest braking the planner allows (jerk -maxJerk
/// down to minAcceleration, then constant until standstill), at every step 0..steps.
std::vector<double> hardestBraking(const FrenetState& start, const VehicleParameters& vehicle,
                                   const PlannerOptions& options) {
  std::vector<double> s{start.s};
  double pos = start.s, v = start.v, a = std::min(start.a, 0.0);
  constexpr int kSub = 20;  // sub-steps per planner step
  const double dt = options.stepTime / kSub;
  for (int k = 0; k < options.steps; ++k) {
    for (int j = 0; j < kSub && v > 0.0; ++j) {
      a = std::max(vehicle.minAcceleration, a - vehicle.maxJerk * dt);
      const double dv = std::max(-v, a * dt);
      pos += (v + 0.5 * dv) * dt;
      v += dv;
    }
    s.push_back(pos);
  }
  return s;
}

/// Distance to standstill under the hardest braking (beyond the horizon too).
double stoppingDistance(const FrenetState& start, const VehicleParameters& vehicle, const PlannerOptions& options) {
  PlannerOptions longer = options;
  longer.steps = 1000;  // 100 s: every start speed the planner accepts stops within it
  return hardestBraking(start, vehicle, longer).back() - start.s;
}

std::string fixed1(double x) {
  const double r = std::round(x * 10.0) / 10.0;
  std::string t = std::to_string(r);
  return t.substr(0, t.find('.') + 2);
}

/// When Ipopt finds no trajectory, names a hard constraint that no trajectory can meet, if the
/// hardest braking shows one: a stop object too close, or a leader that even the hardest braking
/// comes closer to than the standstill distance. Empty when braking explains nothing.
std::string explainInfeasibleBraking(const detail::NlpSetup& setup, const CorridorProblem& problem) {
  const auto& vehicle = setup.vehicle;
  const auto& options = setup.options;
  const auto& start = setup.start;
  const std::string limits = "braking at the planner's limits (" + fixed1(vehicle.minAcceleration) + " m/s^2, jerk " +
                             fixed1(vehicle.maxJerk) + " m/s^3) from " + fixed1(start.v * 3.6) + " km/h";
  const double halfLength = 0.5 * vehicle.length;
  for (const auto& stop : problem.stops) {
    const double sStop = setup.grid->arcLength(stop.position);
    if (sStop < start.s + halfLength) continue;
    const double room = sStop - options.stopMargin - halfLength - start.s;
    const double needed = stoppingDistance(start, vehicle, options);
    if (needed > room + 1e-3) {
      return "cannot stop before the stop object '" + stop.id + "': " + limits + " needs " + fixed1(needed) +
             " m, and the ego's front may go only " + fixed1(std::max(0.0, room)) + " m (to " +
             fixed1(options.stopMargin) + " m before it)";
    }
  }
  const auto braking = hardestBraking(start, vehicle, options);
  for (std::size_t l = 0; l < setup.leaderRear.size(); ++l) {
    const auto& rear = setup.leaderRear[l];
    for (std::size_t k = 0; k < rear.size() && k < braking.size(); ++k) {
      const double gap = rear[k] - braking[k] - halfLength;
      if (gap < options.standstillDistance - 1e-3) {
        const std::string id = l < problem.leaders.size() ? problem.leaders[l].id : std::to_string(l);
        if (k == 0) {
          return "cannot keep the standstill distance of " + fixed1(options.standstillDistance) + " m to the leader '" +
                 id + "': it is " + fixed1(std::max(0.0, gap)) + " m ahead of the ego's front already";
        }
        return "cannot keep the standstill distance of " + fixed1(options.standstillDistance) + " m to the leader '" +
               id + "': " + limits + " comes within " + fixed1(std::max(0.0, gap)) + " m of it at " +
               fixed1(options.stepTime * static_cast<double>(k)) + " s";
      }
    }
  }
  return {};
}

}  // namespace

namespace {

/// Moves the start laterally so that its covering circles clear both bounds by 1 cm, now and
/// after one step of coasting (see PlannerOptions::maxStartProjection); leaves it where it is
/// when that needs more than `limit` or the corridor is too narrow for both sides.
void projectStartInside(const detail::ReferenceGrid& grid, detail::NlpSetup& setup, double limit) {
  if (!(limit > 0.0)) return;
  auto& st = setup.start;
  const double dt = setup.options.stepTime;
  const double r = setup.circleRadius + 0.01;
  double right = -1e300, left = 1e300;  // the shift must lie in [right, left]
  for (int step = 0; step < 2; ++step) {
    const double t = step * dt;
    const double s = st.s + st.v * t + 0.5 * st.a * t * t;
    const double d = st.d + st.dd * t + 0.5 * st.ddd * t * t;
    const double dd = st.dd + st.ddd * t;
    const double th = step == 0 ? st.theta : (st.v > 1e-3 ? dd / st.v : st.theta);
    const double kappa = grid.curvature().value(s);
    for (const double l : setup.circleOffsets) {
      const double lateral = d + l * th - 0.5 * kappa * l * l;
      left = std::min(left, grid.left().value(s + l) - r - lateral);
      right = std::max(right, grid.right().value(s + l) + r - lateral);
    }
  }
  if (right > left) return;  // too narrow either way: the solver reports it
  const double shift = std::clamp(0.0, right, left);
  if (shift != 0.0 && std::abs(shift) <= limit) st.d += shift;
}

}  // namespace

struct CorridorPlanner::Impl {
  VehicleParameters vehicle;
  PlannerOptions options;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  std::optional<PreviousSolution> previous;

  Impl(VehicleParameters v, PlannerOptions o) : vehicle(v), options(std::move(o)) {
    app = IpoptApplicationFactory();
    // Empty file name: never read a stray ./ipopt.opt (PITFALLS.md).
    const Ipopt::ApplicationReturnStatus init = app->Initialize("");
    if (init != Ipopt::Solve_Succeeded) {
      throw std::runtime_error("Ipopt failed to initialize: " + statusName(init));
    }
    auto opts = app->Options();
    opts->SetStringValue("linear_solver", "mumps");  // the only one in Debian's build
    opts->SetIntegerValue("mumps_pivot_order", 6);   // QAMD: ~12 % faster here than auto
    // MUMPS allocates its workspace anew for every factorization; the default 1000 % extra
    // space costs page faults (25-30 % of a solve here). Ipopt enlarges it when MUMPS asks.
    opts->SetIntegerValue("mumps_mem_percent", 20);
    opts->SetStringValue("hessian_approximation", "exact");
    opts->SetStringValue("sb", "yes");
    opts->SetIntegerValue("print_level", options.printLevel);
    // Optimality (overall error and complementarity) to 3e-3, feasibility to 1e-4: an interior
    // point stops strictly inside active inequalities, so the looser optimality only costs a
    // little optimality, never safety; warm starts need 2.5 iterations instead of 4.7.
    opts->SetNumericValue("tol", options.tolerance);
    opts->SetNumericValue("compl_inf_tol", options.tolerance);
    opts->SetNumericValue("constr_viol_tol", options.constraintTolerance);
    opts->SetNumericValue("acceptable_tol", 1e-3);
    opts->SetIntegerValue("max_iter", options.maxIterations);
    opts->SetNumericValue("max_cpu_time", options.maxCpuTime);
    // Monotone Fiacco-McCormick: 11 iterations on the benchmark problem against 18 adaptive.
    opts->SetStringValue("mu_strategy", "monotone");
    if (!options.ipoptOutputFile.empty()) {
      // output_file is only read by Initialize(), so open the file explicitly.
      app->OpenOutputFile(options.ipoptOutputFile,
                          static_cast<Ipopt::EJournalLevel>(options.ipoptOutputFileLevel));
    }
    for (const auto& [name, value] : options.ipoptStringOptions) {
      opts->SetStringValue(name, value);
    }
    for (const auto& [name, value] : options.ipoptNumericOptions) {
      opts->SetNumericValue(name, value);
    }
    for (const auto& [name, value] : options.ipoptIntegerOptions) {
      opts->SetIntegerValue(name, value);
    }
  }

  // The previous solution shifted by the elapsed steps into the new problem: values and
  // multipliers are matched by (type, step) tags, s is re-based on the new start.
  std::optional<std::pair<std::vector<double>, NlpPoint>> shiftedGuess(
      const CorridorNlp& nlp, const FrenetState& start, double now) const {
    if (!previous || previous->steps != nlp.steps()) {
      return std::nullopt;
    }
    const double dt = options.stepTime;
    const auto shift = static_cast<int>(std::lround((now - previous->time) / dt));
    const int N = nlp.steps();
    if (shift < 0 || shift > N / 2) {
      return std::nullopt;
    }
    const auto& prev = previous->point;
    std::unordered_map<int, std::size_t> varIndex, rowIndex;
    for (std::size_t i = 0; i < prev.varTag.size(); ++i) varIndex.emplace(prev.varTag[i], i);
    for (std::size_t i = 0; i < prev.rowTag.size(); ++i) rowIndex.emplace(prev.rowTag[i], i);
    const double sPrevAtShift =
        prev.x[static_cast<std::size_t>(CorridorNlp::stateIndex(shift, detail::kS))];
    const double offset = start.s - sPrevAtShift;

    std::vector<double> x = nlp.heuristicGuess();
    NlpPoint duals;
    const auto n = static_cast<std::size_t>(nlp.variableCount());
    duals.zL.assign(n, 0.0);
    duals.zU.assign(n, 0.0);
    duals.lambda.assign(static_cast<std::size_t>(nlp.rowCount()), 0.0);
    const auto& tags = nlp.variableTags();
    for (std::size_t i = 0; i < n; ++i) {
      const int type = tags[i] / 1000;
      const int step = tags[i] % 1000;
      const int from = step + shift;
      const int clamped = std::min(from, type >= 10 && type < 20 ? N - 1 : N);
      const auto it = varIndex.find(type * 1000 + clamped);
      if (it == varIndex.end()) {
        continue;
      }
      double value = prev.x[it->second];
      if (type == detail::kS) {
        // Beyond the previous horizon: extrapolate s with the last speed.
        const double vLast = prev.x[static_cast<std::size_t>(CorridorNlp::stateIndex(N, detail::kV))];
        value += offset + dt * vLast * static_cast<double>(from - clamped);
      }
      x[i] = value;
      duals.zL[i] = prev.zL[it->second];
      duals.zU[i] = prev.zU[it->second];
    }
    const auto& rtags = nlp.rowTags();
    for (std::size_t r = 0; r < rtags.size(); ++r) {
      const int type = rtags[r] / 1000;
      const int step = rtags[r] % 1000;
      const int maxStep = type < 6 ? N - 1 : N;  // dynamics rows exist for steps 0..N-1
      const auto it = rowIndex.find(type * 1000 + std::min(step + shift, maxStep));
      if (it != rowIndex.end()) {
        duals.lambda[r] = prev.lambda[it->second];
      }
    }
    // The start differs a little from the previous plan's state at the shift; re-integrating
    // the shifted jerks from it keeps the dynamics rows satisfied (otherwise the first
    // iterations only repair primal infeasibility).
    (void)start;
    nlp.rollout(x, N - shift);
    return std::make_pair(std::move(x), std::move(duals));
  }

  Trajectory toTrajectory(const ReferenceGrid& grid, const std::vector<double>& x,
                          double t0) const {
    Trajectory out;
    const int N = options.steps;
    out.points.reserve(static_cast<std::size_t>(N + 1));
    for (int k = 0; k <= N; ++k) {
      const auto at = [&](int j) { return x[static_cast<std::size_t>(CorridorNlp::stateIndex(k, j))]; };
      const double s = at(detail::kS), v = at(detail::kV), a = at(detail::kA), d = at(detail::kD);
      const double dd = at(detail::kDD), ddd = at(detail::kDDD), th = at(detail::kTheta);
      const double kappa = grid.curvature().value(s);
      const double scale = 1.0 - kappa * d;
      TrajectoryPoint p;
      p.time = t0 + options.stepTime * static_cast<double>(k);
      p.position = grid.toCartesian(s, d);
      p.heading = grid.heading(s) + std::atan2(th, scale);
      p.heading = std::remainder(p.heading, 2.0 * std::numbers::pi);
      p.speed = std::hypot(v * scale, dd);
      p.acceleration = a;
      const double lateral = v * v * kappa + ddd - th * a;
      p.curvature = p.speed > 0.5 ? lateral / (p.speed * p.speed) : kappa / std::max(0.1, scale);
      out.points.push_back(p);
    }
    return out;
  }

  PlanResult plan(const CorridorProblem& problem) {
    PlanResult result;
    if (options.failureHook) {
      const InjectedFailure failure = options.failureHook();
      if (failure == InjectedFailure::SolverFailed || failure == InjectedFailure::TimedOut) {
        const bool timedOut = failure == InjectedFailure::TimedOut;
        result.status = PlanStatus::kSolverFailed;
        result.ipoptStatus = static_cast<int>(timedOut ? Ipopt::Maximum_CpuTime_Exceeded : Ipopt::Maximum_Iterations_Exceeded);
        result.ipoptStatusName = timedOut ? "Maximum_CpuTime_Exceeded" : "Maximum_Iterations_Exceeded";
        result.message = std::string("injected fault: ") + result.ipoptStatusName;
        return result;
      }
    }
    std::optional<ReferenceGrid> grid;
    try {
      grid.emplace(problem, options);
    } catch (const std::invalid_argument& e) {
      result.status = PlanStatus::kInvalidInput;
      result.message = e.what();
      return result;
    }
    for (const auto& leader : problem.leaders) {
      if (leader.poses.empty()) {
        result.status = PlanStatus::kInvalidInput;
        result.message = "leader '" + leader.id + "' has no predicted pose";
        return result;
      }
    }

    detail::NlpSetup setup;
    setup.grid = &*grid;
    setup.vehicle = vehicle;
    setup.options = options;
    setup.start = grid->toFrenet(problem.ego);
    auto& start = setup.start;
    start.v = std::max(0.0, start.v);
    if (start.v < 0.05) {
      // At standstill the model cannot move sideways (theta v = dd); drop sensor noise.
      start.dd = 0.0;
      start.ddd = 0.0;
    }
    // The heading against the reference, dd / v, is bounded from step 1 on and dd changes only
    // by the lateral jerk: a slow start turned further than the bound (a car creeping off at an
    // angle in a junction) had no trajectory at all ("dynamics of dd, step 0"). Start within it.
    {
      const double maxLateralSpeed = 0.9 * vehicle.maxRelativeHeading * start.v;
      start.dd = std::clamp(start.dd, -maxLateralSpeed, maxLateralSpeed);
    }
    // A vehicle that brakes harder than it can before standing (a held brake at a few cm/s) comes
    // to rest; the model, with no stop in it, would reverse: v - a^2 / (2 jerk) < 0 has no
    // trajectory with v >= 0. Start from the hardest braking that still ends at rest instead.
    if (start.a < 0.0 && start.v - start.a * start.a / (2.0 * vehicle.maxJerk) < 0.0) {
      start.a = -std::sqrt(2.0 * vehicle.maxJerk * start.v);
    }
    const double halfLength = 0.5 * vehicle.length;
    const int n = std::max(1, vehicle.coveringCircles);
    const double segment = vehicle.length / n;
    for (int c = 0; c < n; ++c) {
      setup.circleOffsets.push_back(-halfLength + segment * (c + 0.5));
    }
    setup.circleRadius = std::hypot(0.5 * segment, 0.5 * vehicle.width) + options.footprintMargin;
    projectStartInside(*grid, setup, options.maxStartProjection);

    // Stop objects and the corridor's end bound s from above (for steps >= 1). A stop line
    // already behind the ego's front has been passed and is ignored.
    setup.maxS = grid->length() - halfLength;
    for (const auto& stop : problem.stops) {
      const double sStop = grid->arcLength(stop.position);
      if (sStop < start.s + halfLength) {
        continue;
      }
      setup.maxS = std::min(setup.maxS, std::max(start.s, sStop - options.stopMargin - halfLength));
    }
    grid->capSpeedBefore(setup.maxS, 0.5 * options.stopDeceleration);
    for (const auto& leader : problem.leaders) {
      std::vector<double> rear;
      for (int k = 0; k <= options.steps; ++k) {
        rear.push_back(leaderRearAt(*grid, leader, options.stepTime * k));
      }
      if (rear.front() < start.s) {
        continue;  // not ahead of the ego: not a leader to follow
      }
      setup.leaderRear.push_back(std::move(rear));
    }

    Ipopt::SmartPtr<CorridorNlp> nlp = new CorridorNlp(std::move(setup));
    auto opts = app->Options();
    std::optional<std::pair<std::vector<double>, NlpPoint>> warm;
    if (options.warmStart) {
      warm = shiftedGuess(*nlp, nlp->setup().start, problem.ego.time);
    }

    const auto solve = [&](bool useWarm) {
      if (useWarm) {
        nlp->setInitialPoint(warm->first, warm->second);
        opts->SetStringValue("warm_start_init_point", "yes");
        // Keep the previous point and multipliers close to where they were (the defaults push
        // them 1e-2 inside), start at a small barrier parameter: on the benchmark problem this
        // needs 3-6 iterations against 11 cold.
        opts->SetNumericValue("warm_start_bound_push", options.warmStartPush);
        opts->SetNumericValue("warm_start_mult_bound_push", options.warmStartPush);
        opts->SetNumericValue("mu_init", options.warmStartMu);
      } else {
        nlp->setInitialPoint({}, std::nullopt);
        opts->SetStringValue("warm_start_init_point", "no");
        opts->SetNumericValue("mu_init", 0.1);
      }
      nlp->finalized = false;
      const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
      result.ipoptStatus = static_cast<int>(status);
      result.ipoptStatusName = statusName(status);
      result.warmStarted = useWarm;
      // Statistics() is null when Ipopt aborts before iterating (PITFALLS.md).
      const Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
      result.iterations += IsValid(stats) ? stats->IterationCount() : 0;
      return status;
    };

    result.iterations = 0;
    Ipopt::ApplicationReturnStatus status = solve(warm.has_value());
    const auto succeeded = [](Ipopt::ApplicationReturnStatus s) {
      return s == Ipopt::Solve_Succeeded || s == Ipopt::Solved_To_Acceptable_Level;
    };
    if (!succeeded(status) && warm) {
      status = solve(false);  // a bad warm start must not cost the trajectory
    }
    if (!succeeded(status) || !nlp->finalized) {
      result.status = PlanStatus::kSolverFailed;
      result.message = "Ipopt: " + result.ipoptStatusName;
      if (const auto why = explainInfeasibleBraking(nlp->setup(), problem); !why.empty()) {
        result.message += "; " + why;
      } else if (nlp->finalized) {
        result.maxConstraintViolation = nlp->maxViolation(nlp->solution.x);
        const auto worst = nlp->worstRows(nlp->solution.x, 1);
        if (!worst.empty()) {
          result.message += "; most violated: " + CorridorNlp::rowName(worst.front().first) +
                            " by " + std::to_string(worst.front().second);
        }
      }
      previous.reset();  // never warm-start from a failed solve
      return result;
    }
    const auto& x = nlp->solution.x;
    result.cost = nlp->solutionCost;
    result.maxConstraintViolation = nlp->maxViolation(x);
    // Ipopt's tolerances are relative to its scaling; insist on an absolute bound too.
    constexpr double kMaxViolation = 1e-3;
    if (result.maxConstraintViolation > kMaxViolation) {
      result.status = PlanStatus::kConstraintViolated;
      result.message = "solution violates a constraint by " +
                       std::to_string(result.maxConstraintViolation);
      previous.reset();
      return result;
    }
    result.status = PlanStatus::kSuccess;
    result.trajectory = toTrajectory(*grid, x, problem.ego.time);
    previous = PreviousSolution{nlp->solution, problem.ego.time, options.steps};
    return result;
  }
};

CorridorPlanner::CorridorPlanner(VehicleParameters vehicle, PlannerOptions options)
    : impl_(std::make_unique<Impl>(vehicle, std::move(options))) {}
CorridorPlanner::~CorridorPlanner() = default;
CorridorPlanner::CorridorPlanner(CorridorPlanner&&) noexcept = default;
CorridorPlanner& CorridorPlanner::operator=(CorridorPlanner&&) noexcept = default;

PlanResult CorridorPlanner::plan(const CorridorProblem& problem) { return impl_->plan(problem); }
void CorridorPlanner::resetWarmStart() { impl_->previous.reset(); }
const VehicleParameters& CorridorPlanner::vehicle() const { return impl_->vehicle; }
const PlannerOptions& CorridorPlanner::options() const { return impl_->options; }

}  // namespace arbiter::planners
