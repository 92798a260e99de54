#pragma once
// An injectable failure of a planning call, for the closed-loop fault campaign
// (`arbiter campaign --graph full`, docs/reliability.md). A planner with a hook asks it once
// per call, before it plans, and answers as it would when the solver itself failed: the
// corridor planner with kSolverFailed (Ipopt's failure or its CPU-time limit), the parking
// planner with no path. The hook is empty by default, and an empty hook is never called: the
// planners behave exactly as without it.

#include <functional>

namespace arbiter::planners {

enum class InjectedFailure {
  None,          ///< plan as usual
  SolverFailed,  ///< the corridor planner: Ipopt did not converge
  TimedOut,      ///< the corridor planner: Ipopt stopped at its CPU-time limit
  NoPath,        ///< the parking planner: the search found no path
};

using FailureHook = std::function<InjectedFailure()>;

}  // namespace arbiter::planners
