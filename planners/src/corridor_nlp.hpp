#pragma once
// The corridor problem as an Ipopt TNLP (internal; the only place that sees Ipopt's types
// besides corridor_planner.cpp). See docs/planners.md for the formulation.

#include <optional>
#include <string>
#include <vector>

#include <IpTNLP.hpp>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/types.hpp"
#include "reference_grid.hpp"

namespace arbiter::planners::detail {

/// Indices of the per-step state block.
inline constexpr int kS = 0, kV = 1, kA = 2, kD = 3, kDD = 4, kDDD = 5, kTheta = 6, kStateSize = 7;

/// Primal-dual point of a solve, with the block/step tag of every variable and row so that a
/// later problem (possibly with other leaders) can pick up what matches.
struct NlpPoint {
  std::vector<double> x, zL, zU, lambda;
  std::vector<int> varTag, rowTag;  ///< type * 1000 + step
};

struct NlpSetup {
  const ReferenceGrid* grid = nullptr;
  VehicleParameters vehicle;
  PlannerOptions options;
  FrenetState start;
  /// Rear of each leader along the reference at every step 0..N.
  std::vector<std::vector<double>> leaderRear;
  double maxS = 0.0;  ///< upper bound of s for steps >= 1 (stops, end of corridor)
  std::vector<double> circleOffsets;
  double circleRadius = 0.0;  ///< including the footprint margin
};

class CorridorNlp : public Ipopt::TNLP {
 public:
  explicit CorridorNlp(NlpSetup setup);

  int variableCount() const { return n_; }
  int rowCount() const { return static_cast<int>(gLower_.size()); }
  int steps() const { return N_; }
  static int stateIndex(int step, int j) { return kStateSize * step + j; }
  int controlIndex(int step, int c) const { return kStateSize * (N_ + 1) + 2 * step + c; }

  /// Heuristic, dynamically consistent initial guess (jerk-limited speed and offset
  /// controllers simulated on the model).
  std::vector<double> heuristicGuess() const;
  /// Recomputes the states of x from the start state and x's jerks (clamped so the speed
  /// stays >= 0), so a shifted previous solution satisfies the dynamics rows exactly.
  /// From step tailFrom on, the jerks are replaced by a damping controller (for the steps a
  /// shifted solution has no values for).
  void rollout(std::vector<double>& x, int tailFrom) const;
  void setInitialPoint(std::vector<double> x, std::optional<NlpPoint> duals);

  /// Largest violation of rows and variable bounds at x (in the rows' own units).
  double maxViolation(const std::vector<double>& x) const;
  double objective(const std::vector<double>& x) const;
  /// "left bound, circle 1, step 7" for a row tag.
  static std::string rowName(int tag);
  /// Row tag and violation of the worst rows at x (diagnostics).
  std::vector<std::pair<int, double>> worstRows(const std::vector<double>& x, std::size_t count) const;

  const std::vector<int>& variableTags() const { return varTag_; }
  const std::vector<int>& rowTags() const { return rowTag_; }
  const NlpSetup& setup() const { return setup_; }

  // Results of the last solve (filled by finalize_solution).
  Ipopt::SolverReturn solverReturn = Ipopt::INTERNAL_ERROR;
  NlpPoint solution;
  double solutionCost = 0.0;
  bool finalized = false;

  // Ipopt::TNLP
  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                    Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                       Ipopt::Number* g_l, Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z,
                          Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index m,
                          bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
              Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x,
                   Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
              Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m,
                  Ipopt::Index nele_jac, Ipopt::Index* iRow, Ipopt::Index* jCol,
                  Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor,
              Ipopt::Index m, const Ipopt::Number* lambda, bool new_lambda,
              Ipopt::Index nele_hess, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x,
                         const Ipopt::Number* z_L, const Ipopt::Number* z_U, Ipopt::Index m,
                         const Ipopt::Number* g, const Ipopt::Number* lambda,
                         Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;

 private:
  template <class Sink>
  void constraints(const double* x, Sink& sink) const;
  template <class Sink>
  void cost(const double* x, Sink& sink) const;
  int slackIndex(int leader, int step) const {
    return kStateSize * (N_ + 1) + 2 * N_ + leader * N_ + (step - 1);
  }
  int hessianIndex(int a, int b) const;

  NlpSetup setup_;
  int N_ = 0;
  int leaders_ = 0;
  int n_ = 0;
  int hessianSize_ = 0;
  std::vector<double> xLower_, xUpper_;
  std::vector<double> gLower_, gUpper_;
  std::vector<int> jacRows_, jacCols_;
  std::vector<int> varTag_, rowTag_;
  std::vector<double> x0_;
  std::optional<NlpPoint> duals_;
};

}  // namespace arbiter::planners::detail
