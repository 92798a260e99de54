#include "corridor_nlp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace arbiter::planners::detail {

namespace {

constexpr double kInf = 2e19;  // Ipopt's default nlp_upper_bound_inf is 1e19

// Row and variable type tags (for warm starts across problems). Keep them stable.
constexpr int kRowDynamics = 0;  // + state index 0..5
constexpr int kRowTheta = 10;
constexpr int kRowAlat = 11;
constexpr int kRowCurvaturePlus = 12;
constexpr int kRowCurvatureMinus = 13;
constexpr int kRowLeft = 20;   // + circle
constexpr int kRowRight = 40;  // + circle
constexpr int kRowGap = 60;    // + 2 * leader
constexpr int kRowSlack = 61;  // + 2 * leader
constexpr int kRowTerminalStop = 14;
constexpr int kVarState = 0, kVarControl = 10, kVarSlack = 20;

int tag(int type, int step) { return type * 1000 + step; }

// --- Sinks: one routine per function (constraints, cost) feeds values, first and second
// derivatives to a sink, so structure, values, Jacobian and Hessian can never disagree.

struct StructureSink {
  std::vector<double>* lower;
  std::vector<double>* upper;
  std::vector<int>* rows;
  std::vector<int>* cols;
  std::vector<int>* tags;
  int row = -1;
  void begin(int type, int step, double, double lo, double hi) {
    ++row;
    lower->push_back(lo);
    upper->push_back(hi);
    tags->push_back(tag(type, step));
  }
  void jac(int col, double) {
    rows->push_back(row);
    cols->push_back(col);
  }
  void hess(int, int, double) {}
};

struct ValueSink {
  double* g;
  int row = -1;
  void begin(int, int, double value, double, double) { g[++row] = value; }
  void jac(int, double) {}
  void hess(int, int, double) {}
};

struct ViolationSink {
  const std::vector<double>* lower;
  const std::vector<double>* upper;
  double worst = 0.0;
  int row = -1;
  void begin(int, int, double value, double, double) {
    ++row;
    const auto r = static_cast<std::size_t>(row);
    worst = std::max({worst, (*lower)[r] - value, value - (*upper)[r]});
  }
  void jac(int, double) {}
  void hess(int, int, double) {}
};

struct JacobianSink {
  double* values;
  int next = 0;
  void begin(int, int, double, double, double) {}
  void jac(int, double v) { values[next++] = v; }
  void hess(int, int, double) {}
};

template <class IndexFn>
struct HessianSink {
  double* values;
  const double* lambda;
  IndexFn index;
  int row = -1;
  void begin(int, int, double, double, double) { ++row; }
  void jac(int, double) {}
  void hess(int a, int b, double v) { values[index(a, b)] += lambda[row] * v; }
};

struct CostValueSink {
  double f = 0.0;
  void add(double v) { f += v; }
  void grad(int, double) {}
  void hess(int, int, double) {}
};

struct CostGradientSink {
  double* g;
  void add(double) {}
  void grad(int i, double v) { g[i] += v; }
  void hess(int, int, double) {}
};

template <class IndexFn>
struct CostHessianSink {
  double* values;
  double factor;
  IndexFn index;
  void add(double) {}
  void grad(int, double) {}
  void hess(int a, int b, double v) { values[index(a, b)] += factor * v; }
};

}  // namespace

CorridorNlp::CorridorNlp(NlpSetup setup) : setup_(std::move(setup)) {
  N_ = setup_.options.steps;
  if (N_ < 2) {
    throw std::invalid_argument("the horizon needs at least two steps");
  }
  leaders_ = static_cast<int>(setup_.leaderRear.size());
  n_ = kStateSize * (N_ + 1) + 2 * N_ + leaders_ * N_;
  hessianSize_ = (kStateSize * (kStateSize + 1) / 2) * (N_ + 1) + 2 * N_ + leaders_ * N_;

  const auto& veh = setup_.vehicle;
  const auto& st = setup_.start;
  xLower_.assign(static_cast<std::size_t>(n_), -kInf);
  xUpper_.assign(static_cast<std::size_t>(n_), kInf);
  varTag_.assign(static_cast<std::size_t>(n_), 0);
  const auto set = [&](int i, double lo, double hi, int t) {
    xLower_[static_cast<std::size_t>(i)] = lo;
    xUpper_[static_cast<std::size_t>(i)] = hi;
    varTag_[static_cast<std::size_t>(i)] = t;
  };
  for (int k = 0; k <= N_; ++k) {
    for (int j = 0; j < kStateSize; ++j) {
      set(stateIndex(k, j), -kInf, kInf, tag(kVarState + j, k));
    }
    if (k == 0) {
      // The start state is fixed (Ipopt treats equal bounds as parameters); theta_0 is left
      // free and pinned by its defining row, so a start at standstill stays consistent.
      const double fixed[] = {st.s, st.v, st.a, st.d, st.dd, st.ddd};
      for (int j = 0; j < kTheta; ++j) {
        set(stateIndex(0, j), fixed[j], fixed[j], tag(kVarState + j, 0));
      }
      set(stateIndex(0, kTheta), -veh.maxRelativeHeading - 1.0,
          veh.maxRelativeHeading + 1.0, tag(kVarState + kTheta, 0));
      continue;
    }
    set(stateIndex(k, kS), -kInf, std::max(setup_.maxS, st.s), tag(kVarState + kS, k));
    set(stateIndex(k, kV), 0.0, veh.maxSpeed, tag(kVarState + kV, k));
    set(stateIndex(k, kA), veh.minAcceleration, veh.maxAcceleration, tag(kVarState + kA, k));
    set(stateIndex(k, kTheta), -veh.maxRelativeHeading, veh.maxRelativeHeading,
        tag(kVarState + kTheta, k));
  }
  for (int k = 0; k < N_; ++k) {
    set(controlIndex(k, 0), -veh.maxJerk, veh.maxJerk, tag(kVarControl, k));
    set(controlIndex(k, 1), -veh.maxLateralJerk, veh.maxLateralJerk, tag(kVarControl + 1, k));
  }
  for (int l = 0; l < leaders_; ++l) {
    for (int k = 1; k <= N_; ++k) {
      set(slackIndex(l, k), 0.0, kInf, tag(kVarSlack + l, k));
    }
  }

  StructureSink sink{&gLower_, &gUpper_, &jacRows_, &jacCols_, &rowTag_};
  const std::vector<double> zeros(static_cast<std::size_t>(n_), 0.0);
  constraints(zeros.data(), sink);
}

int CorridorNlp::hessianIndex(int a, int b) const {
  if (a < b) {
    std::swap(a, b);
  }
  const int stateVars = kStateSize * (N_ + 1);
  if (a < stateVars) {
    // Dense lower triangle of each step's state block.
    const int k = a / kStateSize;
    const int i = a % kStateSize;
    const int j = b - kStateSize * k;
    return (kStateSize * (kStateSize + 1) / 2) * k + i * (i + 1) / 2 + j;
  }
  // Controls and slacks only have diagonal entries.
  return (kStateSize * (kStateSize + 1) / 2) * (N_ + 1) + (a - stateVars);
}

template <class Sink>
void CorridorNlp::constraints(const double* x, Sink& out) const {
  const double dt = setup_.options.stepTime;
  const double dt2 = dt * dt / 2.0;
  const double dt3 = dt * dt * dt / 6.0;
  const auto& veh = setup_.vehicle;
  const auto X = [&](int k, int j) { return x[stateIndex(k, j)]; };

  // Exact integration of a triple integrator with piecewise constant jerk, longitudinal
  // (s, v, a | js) and lateral (d, dd, ddd | jd): linear rows.
  for (int k = 0; k < N_; ++k) {
    for (int axis = 0; axis < 2; ++axis) {
      const int p = axis == 0 ? kS : kD;
      const int jerk = controlIndex(k, axis);
      const double pos = X(k, p), vel = X(k, p + 1), acc = X(k, p + 2), j = x[jerk];
      out.begin(kRowDynamics + p, k, X(k + 1, p) - pos - vel * dt - acc * dt2 - j * dt3, 0, 0);
      out.jac(stateIndex(k + 1, p), 1.0);
      out.jac(stateIndex(k, p), -1.0);
      out.jac(stateIndex(k, p + 1), -dt);
      out.jac(stateIndex(k, p + 2), -dt2);
      out.jac(jerk, -dt3);
      out.begin(kRowDynamics + p + 1, k, X(k + 1, p + 1) - vel - acc * dt - j * dt2, 0, 0);
      out.jac(stateIndex(k + 1, p + 1), 1.0);
      out.jac(stateIndex(k, p + 1), -1.0);
      out.jac(stateIndex(k, p + 2), -dt);
      out.jac(jerk, -dt2);
      out.begin(kRowDynamics + p + 2, k, X(k + 1, p + 2) - acc - j * dt, 0, 0);
      out.jac(stateIndex(k + 1, p + 2), 1.0);
      out.jac(stateIndex(k, p + 2), -1.0);
      out.jac(jerk, -dt);
    }
  }

  const auto& grid = *setup_.grid;
  const double r = setup_.circleRadius;
  const double kmax = veh.maxCurvature;
  const double alatMax = veh.maxLateralAcceleration;
  const double tau = setup_.options.timeGap;
  const double front = 0.5 * veh.length + setup_.options.standstillDistance;
  // Terminal stop: the horizon must not end in a state that cannot stop before the stop bound
  // (stop objects, end of corridor) with the stop deceleration b: 2 b (maxS - s_N) - v_N^2 >= 0.
  {
    const double b = setup_.options.stopDeceleration;
    const int is = stateIndex(N_, kS), iv = stateIndex(N_, kV);
    const double maxS = std::max(setup_.maxS, setup_.start.s);
    out.begin(kRowTerminalStop, N_, 2.0 * b * (maxS - x[is]) - x[iv] * x[iv], 0, kInf);
    out.jac(is, -2.0 * b);
    out.jac(iv, -2.0 * x[iv]);
    out.hess(iv, iv, -2.0);
  }

  for (int k = 0; k <= N_; ++k) {
    const int is = stateIndex(k, kS), iv = stateIndex(k, kV), ia = stateIndex(k, kA);
    const int id = stateIndex(k, kD), idd = stateIndex(k, kDD), iddd = stateIndex(k, kDDD);
    const int ith = stateIndex(k, kTheta);
    const double s = x[is], v = x[iv], a = x[ia], d = x[id], ddd = x[iddd], th = x[ith];

    // theta * v = dd: theta is the slope dd/ds of the offset without dividing by v.
    out.begin(kRowTheta, k, th * v - x[idd], 0, 0);
    out.jac(ith, v);
    out.jac(iv, th);
    out.jac(idd, -1.0);
    out.hess(ith, iv, 1.0);
    if (k == 0) {
      continue;  // the start state is given; path constraints apply from step 1
    }

    // Footprint circles inside the bounds. Circle c sits at arc offset l along the vehicle
    // axis; in the frame at s + l its offset is d + l * theta - kappa(s) * l^2 / 2.
    const SplineValue kap = grid.curvature()(s);
    for (std::size_t c = 0; c < setup_.circleOffsets.size(); ++c) {
      const double l = setup_.circleOffsets[c];
      const double q = 0.5 * l * l;
      const double lateral = d + l * th - kap.f * q;
      const SplineValue left = grid.left()(s + l);
      const SplineValue right = grid.right()(s + l);
      const int ci = static_cast<int>(c);
      out.begin(kRowLeft + ci, k, left.f - lateral, r, kInf);
      out.jac(is, left.df + kap.df * q);
      out.jac(id, -1.0);
      out.jac(ith, -l);
      out.hess(is, is, left.ddf + kap.ddf * q);
      out.begin(kRowRight + ci, k, lateral - right.f, r, kInf);
      out.jac(is, -kap.df * q - right.df);
      out.jac(id, 1.0);
      out.jac(ith, l);
      out.hess(is, is, -kap.ddf * q - right.ddf);
    }

    // Lateral acceleration of the model A = v^2 kappa(s) + ddd - theta a.
    const double A = v * v * kap.f + ddd - th * a;
    const double dAs = v * v * kap.df, dAv = 2.0 * v * kap.f;
    out.begin(kRowAlat, k, A, -alatMax, alatMax);
    out.jac(is, dAs);
    out.jac(iv, dAv);
    out.jac(ia, -th);
    out.jac(iddd, 1.0);
    out.jac(ith, -a);
    out.hess(is, is, v * v * kap.ddf);
    out.hess(iv, is, 2.0 * v * kap.df);
    out.hess(iv, iv, 2.0 * kap.f);
    out.hess(ith, ia, -1.0);
    // Curvature |A / v^2| <= kappa_max, written as kappa_max v^2 -+ A >= 0 (no division, so
    // it also holds at standstill, where it forbids lateral motion).
    for (int sign = 1; sign >= -1; sign -= 2) {
      const double sg = sign;
      out.begin(sign > 0 ? kRowCurvaturePlus : kRowCurvatureMinus, k, kmax * v * v - sg * A, 0,
                kInf);
      out.jac(is, -sg * dAs);
      out.jac(iv, 2.0 * kmax * v - sg * dAv);
      out.jac(ia, sg * th);
      out.jac(iddd, -sg);
      out.jac(ith, sg * a);
      out.hess(is, is, -sg * v * v * kap.ddf);
      out.hess(iv, is, -sg * 2.0 * v * kap.df);
      out.hess(iv, iv, 2.0 * kmax - sg * 2.0 * kap.f);
      out.hess(ith, ia, sg);
    }

    // Leaders: rear - s - tau v + slack >= front + standstill distance, slack <= tau v. The
    // standstill distance is hard, the time gap soft (penalized slack), so a cut-in leader
    // does not make the problem infeasible as long as braking keeps the minimum distance.
    for (int lead = 0; lead < leaders_; ++lead) {
      const double rear = setup_.leaderRear[static_cast<std::size_t>(lead)]
                                           [static_cast<std::size_t>(k)];
      const int isl = slackIndex(lead, k);
      out.begin(kRowGap + 2 * lead, k, rear - s - tau * v + x[isl], front, kInf);
      out.jac(is, -1.0);
      out.jac(iv, -tau);
      out.jac(isl, 1.0);
      out.begin(kRowSlack + 2 * lead, k, tau * v - x[isl], 0, kInf);
      out.jac(iv, tau);
      out.jac(isl, -1.0);
    }
  }
}

template <class Sink>
void CorridorNlp::cost(const double* x, Sink& out) const {
  const auto& o = setup_.options;
  const double dt = o.stepTime;
  for (int k = 0; k < N_; ++k) {
    const int ij = controlIndex(k, 0), ijd = controlIndex(k, 1);
    out.add(dt * (o.weightJerk * x[ij] * x[ij] + o.weightLateralJerk * x[ijd] * x[ijd]));
    out.grad(ij, 2.0 * dt * o.weightJerk * x[ij]);
    out.grad(ijd, 2.0 * dt * o.weightLateralJerk * x[ijd]);
    out.hess(ij, ij, 2.0 * dt * o.weightJerk);
    out.hess(ijd, ijd, 2.0 * dt * o.weightLateralJerk);
  }
  // Terminal lateral rest: without it the plan "straightens" its end in curves (the return
  // lies beyond the horizon), drifting outwards against the bound in every replan.
  {
    const int idd = stateIndex(N_, kDD), iddd = stateIndex(N_, kDDD);
    const double w = o.weightTerminalLateral;
    out.add(w * (x[idd] * x[idd] + x[iddd] * x[iddd]));
    out.grad(idd, 2.0 * w * x[idd]);
    out.grad(iddd, 2.0 * w * x[iddd]);
    out.hess(idd, idd, 2.0 * w);
    out.hess(iddd, iddd, 2.0 * w);
  }
  const auto& grid = *setup_.grid;
  for (int k = 1; k <= N_; ++k) {
    const int is = stateIndex(k, kS), iv = stateIndex(k, kV), ia = stateIndex(k, kA);
    const int id = stateIndex(k, kD), iddd = stateIndex(k, kDDD), ith = stateIndex(k, kTheta);
    const double s = x[is], v = x[iv], a = x[ia], d = x[id], ddd = x[iddd], th = x[ith];

    // Speed objective (v - vref(s))^2.
    const SplineValue vr = grid.speedObjective()(s);
    const double e = v - vr.f;
    const double ws = dt * o.weightSpeed;
    out.add(ws * e * e);
    out.grad(iv, 2.0 * ws * e);
    out.grad(is, -2.0 * ws * e * vr.df);
    out.hess(iv, iv, 2.0 * ws);
    out.hess(iv, is, -2.0 * ws * vr.df);
    out.hess(is, is, 2.0 * ws * (vr.df * vr.df - e * vr.ddf));

    // Acceleration (comfort; also damps the overshoot of the speed objective).
    const double wa = dt * o.weightAcceleration;
    out.add(wa * a * a);
    out.grad(ia, 2.0 * wa * a);
    out.hess(ia, ia, 2.0 * wa);

    // Deviation from the reference line.
    const double wd = dt * o.weightOffset;
    out.add(wd * d * d);
    out.grad(id, 2.0 * wd * d);
    out.hess(id, id, 2.0 * wd);

    // Lateral acceleration squared: w A^2, gradient 2wA grad A, Hessian
    // 2w (grad A grad A^T + A hess A).
    const SplineValue kap = grid.curvature()(s);
    const double A = v * v * kap.f + ddd - th * a;
    const int idx[5] = {is, iv, ia, iddd, ith};
    const double gA[5] = {v * v * kap.df, 2.0 * v * kap.f, -th, 1.0, -a};
    const double wl = dt * o.weightLateralAcceleration;
    out.add(wl * A * A);
    for (int i = 0; i < 5; ++i) {
      out.grad(idx[i], 2.0 * wl * A * gA[i]);
      for (int j = 0; j <= i; ++j) {
        out.hess(idx[i], idx[j], 2.0 * wl * gA[i] * gA[j]);
      }
    }
    out.hess(is, is, 2.0 * wl * A * v * v * kap.ddf);
    out.hess(iv, is, 2.0 * wl * A * 2.0 * v * kap.df);
    out.hess(iv, iv, 2.0 * wl * A * 2.0 * kap.f);
    out.hess(ith, ia, -2.0 * wl * A);

    // Time gap shortfall: linear plus quadratic, so it stays zero unless needed.
    for (int lead = 0; lead < leaders_; ++lead) {
      const int isl = slackIndex(lead, k);
      const double w = dt * o.weightGapSlack;
      out.add(w * (x[isl] + x[isl] * x[isl]));
      out.grad(isl, w * (1.0 + 2.0 * x[isl]));
      out.hess(isl, isl, 2.0 * w);
    }
  }
}

std::vector<double> CorridorNlp::heuristicGuess() const {
  const auto& veh = setup_.vehicle;
  const auto& o = setup_.options;
  const auto& grid = *setup_.grid;
  const double dt = o.stepTime;
  std::vector<double> x(static_cast<std::size_t>(n_), 0.0);
  const auto& st = setup_.start;
  double s = st.s, v = st.v, a = st.a, d = st.d, dd = st.dd, ddd = st.ddd;
  const double comfort = 2.0;  // m/s^2 of the heuristic's anticipatory braking
  const double front = 0.5 * veh.length + o.standstillDistance;
  // Stay strictly inside the bounds, so the start is feasible for the bounds of the NLP.
  const double jmax = 0.9 * veh.maxJerk, jdmax = 0.9 * veh.maxLateralJerk;
  const double amax = 0.9 * veh.maxAcceleration, amin = 0.9 * veh.minAcceleration;
  for (int k = 0; k <= N_; ++k) {
    const double th = v > 0.3 ? dd / v : 0.0;
    const double values[] = {s, v, a, d, dd, ddd, th};
    for (int j = 0; j < kStateSize; ++j) {
      x[static_cast<std::size_t>(stateIndex(k, j))] = values[j];
    }
    if (k == N_) {
      break;
    }
    // Target speed: the speed objective ahead, reachable with comfortable braking, and the
    // speed from which the ego still stops before the stop bound.
    double target = grid.speedObjective().value(s);
    for (double ahead = 2.0; ahead <= 4.0 * v + 20.0; ahead += 2.0) {
      const double vr = grid.speedObjective().value(s + ahead);
      target = std::min(target, std::sqrt(vr * vr + 2.0 * comfort * ahead));
    }
    target = std::min(target, std::sqrt(2.0 * comfort * std::max(0.0, setup_.maxS - s)));
    double desired = 0.5 * (target - v);
    for (const auto& rear : setup_.leaderRear) {
      const double r0 = rear[static_cast<std::size_t>(k)];
      const double r1 = rear[static_cast<std::size_t>(k + 1)];
      const double vl = std::max(0.0, (r1 - r0) / dt);
      const double gap = r0 - s - front;
      // Classic ACC law on the time-gap error, plus kinematic braking when closing in.
      double acc = 0.15 * (gap - o.timeGap * v) + 0.6 * (vl - v);
      if (v > vl && gap > 0.1) {
        acc = std::min(acc, -(v * v - vl * vl) / (2.0 * gap));
      }
      desired = std::min(desired, acc);
    }
    desired = std::clamp(desired, amin, amax);
    double js = std::clamp((desired - a) / (3.0 * dt), -jmax, jmax);
    // Do not drive backwards: aim for v_{k+1} = 0 when the step would cross zero.
    if (v + a * dt + js * dt * dt / 2.0 < 0.0) {
      js = std::clamp(-2.0 * (v + a * dt) / (dt * dt), -jmax, jmax);
    }
    if (a + js * dt > amax || a + js * dt < amin) {
      js = (std::clamp(a + js * dt, amin, amax) - a) / dt;
    }
    // Offset back to the reference line, critically damped (omega 0.8 rad/s).
    const double w = 0.8;
    const double dddDesired = -w * w * d - 2.0 * w * dd;
    const double jd = std::clamp((dddDesired - ddd) / (3.0 * dt), -jdmax, jdmax);
    x[static_cast<std::size_t>(controlIndex(k, 0))] = js;
    x[static_cast<std::size_t>(controlIndex(k, 1))] = jd;
    s += v * dt + a * dt * dt / 2.0 + js * dt * dt * dt / 6.0;
    v += a * dt + js * dt * dt / 2.0;
    a += js * dt;
    d += dd * dt + ddd * dt * dt / 2.0 + jd * dt * dt * dt / 6.0;
    dd += ddd * dt + jd * dt * dt / 2.0;
    ddd += jd * dt;
  }
  // Slacks: the time-gap shortfall of the guess, within [0, tau v].
  for (int lead = 0; lead < leaders_; ++lead) {
    for (int k = 1; k <= N_; ++k) {
      const double sk = x[static_cast<std::size_t>(stateIndex(k, kS))];
      const double vk = x[static_cast<std::size_t>(stateIndex(k, kV))];
      const double rear = setup_.leaderRear[static_cast<std::size_t>(lead)]
                                           [static_cast<std::size_t>(k)];
      const double shortfall = front + o.timeGap * vk - (rear - sk);
      x[static_cast<std::size_t>(slackIndex(lead, k))] =
          std::clamp(shortfall, 0.0, o.timeGap * std::max(vk, 0.0));
    }
  }
  return x;
}

void CorridorNlp::rollout(std::vector<double>& x, int tailFrom) const {
  const double dt = setup_.options.stepTime;
  const auto& st = setup_.start;
  const auto& veh = setup_.vehicle;
  double s = st.s, v = st.v, a = st.a, d = st.d, dd = st.dd, ddd = st.ddd;
  const auto at = [&](int i) -> double& { return x[static_cast<std::size_t>(i)]; };
  for (int k = 0; k <= N_; ++k) {
    at(stateIndex(k, kS)) = s;
    at(stateIndex(k, kV)) = v;
    at(stateIndex(k, kA)) = a;
    at(stateIndex(k, kD)) = d;
    at(stateIndex(k, kDD)) = dd;
    at(stateIndex(k, kDDD)) = ddd;
    if (v > 0.3) {
      at(stateIndex(k, kTheta)) = std::clamp(dd / v, -veh.maxRelativeHeading, veh.maxRelativeHeading);
    }
    if (k == N_) {
      break;
    }
    if (k >= tailFrom) {
      // Hold the speed and damp the lateral motion (critically damped, 0.8 rad/s).
      at(controlIndex(k, 0)) = -a / (3.0 * dt);
      at(controlIndex(k, 1)) = (-0.64 * d - 1.6 * dd - ddd) / (3.0 * dt);
    }
    double& js = at(controlIndex(k, 0));
    js = std::clamp(js, -veh.maxJerk, veh.maxJerk);
    if (v + a * dt + js * dt * dt / 2.0 < 0.0) {
      js = std::clamp(-2.0 * (v + a * dt) / (dt * dt), -veh.maxJerk, veh.maxJerk);
    }
    const double jd = std::clamp(at(controlIndex(k, 1)), -veh.maxLateralJerk, veh.maxLateralJerk);
    at(controlIndex(k, 1)) = jd;
    s += v * dt + a * dt * dt / 2.0 + js * dt * dt * dt / 6.0;
    v += a * dt + js * dt * dt / 2.0;
    a += js * dt;
    d += dd * dt + ddd * dt * dt / 2.0 + jd * dt * dt * dt / 6.0;
    dd += ddd * dt + jd * dt * dt / 2.0;
    ddd += jd * dt;
  }
}

void CorridorNlp::setInitialPoint(std::vector<double> x, std::optional<NlpPoint> duals) {
  x0_ = std::move(x);
  duals_ = std::move(duals);
}

double CorridorNlp::maxViolation(const std::vector<double>& x) const {
  ViolationSink sink{&gLower_, &gUpper_};
  constraints(x.data(), sink);
  double worst = sink.worst;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max({worst, xLower_[i] - x[i], x[i] - xUpper_[i]});
  }
  return worst;
}

std::string CorridorNlp::rowName(int rowTag) {
  const int type = rowTag / 1000;
  const std::string step = ", step " + std::to_string(rowTag % 1000);
  static const char* const kDynamics[] = {"s", "v", "a", "d", "dd", "ddd"};
  if (type < 6) return std::string("dynamics of ") + kDynamics[type] + step;
  if (type == kRowTheta) return "heading slope" + step;
  if (type == kRowAlat) return "lateral acceleration" + step;
  if (type == kRowCurvaturePlus || type == kRowCurvatureMinus) return "curvature" + step;
  if (type == kRowTerminalStop) return "stopping distance at the horizon's end";
  if (type >= kRowLeft && type < kRowRight) return "left bound, circle " + std::to_string(type - kRowLeft) + step;
  if (type >= kRowRight && type < kRowGap) return "right bound, circle " + std::to_string(type - kRowRight) + step;
  const int lead = (type - kRowGap) / 2;
  return ((type - kRowGap) % 2 == 0 ? "distance to leader " : "time gap slack of leader ") +
         std::to_string(lead) + step;
}

std::vector<std::pair<int, double>> CorridorNlp::worstRows(const std::vector<double>& x,
                                                          std::size_t count) const {
  std::vector<double> g(gLower_.size());
  ValueSink sink{g.data()};
  constraints(x.data(), sink);
  std::vector<std::pair<int, double>> rows;
  for (std::size_t r = 0; r < g.size(); ++r) {
    const double violation = std::max(gLower_[r] - g[r], g[r] - gUpper_[r]);
    if (violation > 0.0) {
      rows.emplace_back(rowTag_[r], violation);
    }
  }
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  rows.resize(std::min(rows.size(), count));
  return rows;
}

double CorridorNlp::objective(const std::vector<double>& x) const {
  CostValueSink sink;
  cost(x.data(), sink);
  return sink.f;
}

bool CorridorNlp::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g,
                               Ipopt::Index& nnz_h_lag, IndexStyleEnum& index_style) {
  n = n_;
  m = rowCount();
  nnz_jac_g = static_cast<int>(jacRows_.size());
  nnz_h_lag = hessianSize_;
  index_style = C_STYLE;
  return true;
}

bool CorridorNlp::get_bounds_info(Ipopt::Index, Ipopt::Number* x_l, Ipopt::Number* x_u,
                                  Ipopt::Index, Ipopt::Number* g_l, Ipopt::Number* g_u) {
  std::copy(xLower_.begin(), xLower_.end(), x_l);
  std::copy(xUpper_.begin(), xUpper_.end(), x_u);
  std::copy(gLower_.begin(), gLower_.end(), g_l);
  std::copy(gUpper_.begin(), gUpper_.end(), g_u);
  return true;
}

bool CorridorNlp::get_starting_point(Ipopt::Index, bool init_x, Ipopt::Number* x, bool init_z,
                                     Ipopt::Number* z_L, Ipopt::Number* z_U, Ipopt::Index,
                                     bool init_lambda, Ipopt::Number* lambda) {
  if (init_x) {
    const std::vector<double> guess = x0_.empty() ? heuristicGuess() : x0_;
    std::copy(guess.begin(), guess.end(), x);
  }
  if (init_z || init_lambda) {
    if (!duals_) {
      return false;  // multipliers requested without a previous solution
    }
    if (init_z) {
      std::copy(duals_->zL.begin(), duals_->zL.end(), z_L);
      std::copy(duals_->zU.begin(), duals_->zU.end(), z_U);
    }
    if (init_lambda) {
      std::copy(duals_->lambda.begin(), duals_->lambda.end(), lambda);
    }
  }
  return true;
}

bool CorridorNlp::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  CostValueSink sink;
  cost(x, sink);
  obj_value = sink.f;
  return std::isfinite(obj_value);
}

bool CorridorNlp::eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool,
                              Ipopt::Number* grad_f) {
  std::fill(grad_f, grad_f + n, 0.0);
  CostGradientSink sink{grad_f};
  cost(x, sink);
  return true;
}

bool CorridorNlp::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                         Ipopt::Number* g) {
  ValueSink sink{g};
  constraints(x, sink);
  return true;
}

bool CorridorNlp::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index,
                             Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
                             Ipopt::Number* values) {
  if (values == nullptr) {
    std::copy(jacRows_.begin(), jacRows_.end(), iRow);
    std::copy(jacCols_.begin(), jacCols_.end(), jCol);
    return true;
  }
  JacobianSink sink{values};
  constraints(x, sink);
  return true;
}

bool CorridorNlp::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor,
                         Ipopt::Index, const Ipopt::Number* lambda, bool, Ipopt::Index,
                         Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    // Lower triangles of the per-step state blocks, then the diagonal of the rest.
    const int stateVars = kStateSize * (N_ + 1);
    for (int k = 0; k <= N_; ++k) {
      for (int i = 0; i < kStateSize; ++i) {
        for (int j = 0; j <= i; ++j) {
          const int idx = hessianIndex(stateIndex(k, i), stateIndex(k, j));
          iRow[idx] = stateIndex(k, i);
          jCol[idx] = stateIndex(k, j);
        }
      }
    }
    for (int v = stateVars; v < n_; ++v) {
      const int idx = hessianIndex(v, v);
      iRow[idx] = v;
      jCol[idx] = v;
    }
    return true;
  }
  std::fill(values, values + hessianSize_, 0.0);
  const auto index = [this](int a, int b) { return hessianIndex(a, b); };
  CostHessianSink<decltype(index)> costSink{values, obj_factor, index};
  cost(x, costSink);
  HessianSink<decltype(index)> rowSink{values, lambda, index};
  constraints(x, rowSink);
  return true;
}

void CorridorNlp::finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n,
                                    const Ipopt::Number* x, const Ipopt::Number* z_L,
                                    const Ipopt::Number* z_U, Ipopt::Index m,
                                    const Ipopt::Number*, const Ipopt::Number* lambda,
                                    Ipopt::Number obj_value, const Ipopt::IpoptData*,
                                    Ipopt::IpoptCalculatedQuantities*) {
  solverReturn = status;
  finalized = true;
  solution.x.assign(x, x + n);
  solution.zL.assign(z_L, z_L + n);
  solution.zU.assign(z_U, z_U + n);
  solution.lambda.assign(lambda, lambda + m);
  solution.varTag = varTag_;
  solution.rowTag = rowTag_;
  solutionCost = obj_value;
}

}  // namespace arbiter::planners::detail
