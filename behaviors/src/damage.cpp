#include "arbiter/behaviors/damage.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "arbiter/behaviors/situation.hpp"

namespace arbiter::behaviors {

namespace {

constexpr double kTail = 8.0;  // standard deviations beyond which the mass is neglected (< 1e-15)
constexpr double kDegenerate = 1e-9;  // m: a standard deviation below this is no uncertainty

double normalCdf(double z) { return 0.5 * std::erfc(-z / std::numbers::sqrt2); }

/// Inverse of the standard normal CDF: Acklam's rational approximation (relative error 1.2e-9)
/// refined by one Halley step to full double precision.
double normalQuantile(double p) {
  static constexpr std::array<double, 6> a{-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                           1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr std::array<double, 5> b{-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                           6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr std::array<double, 6> c{-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                           -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr std::array<double, 4> d{7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                           3.754408661907416e+00};
  p = std::clamp(p, 1e-300, 1.0 - 1e-16);
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - 0.02425) {
    const double q = p - 0.5;
    const double r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // Halley refinement.
  const double e = normalCdf(x) - p;
  const double u = e * std::sqrt(2.0 * std::numbers::pi) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

/// 8-point Gauss-Legendre on [lo, hi].
template <typename F>
double gauss8(F&& f, double lo, double hi) {
  static constexpr std::array<double, 4> x{0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static constexpr std::array<double, 4> w{0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};
  const double m = 0.5 * (lo + hi), h = 0.5 * (hi - lo);
  double sum = 0.0;
  for (std::size_t i = 0; i < 4; ++i) sum += w[i] * (f(m - h * x[i]) + f(m + h * x[i]));
  return sum * h;
}

/// Adaptive bisection of gauss8 until two levels agree within `tolerance`.
template <typename F>
double adaptive(F&& f, double lo, double hi, double whole, double tolerance, int depth) {
  const double mid = 0.5 * (lo + hi);
  const double left = gauss8(f, lo, mid), right = gauss8(f, mid, hi);
  if (depth <= 0 || std::abs(left + right - whole) <= tolerance) return left + right;
  return adaptive(f, lo, mid, left, 0.5 * tolerance, depth - 1) + adaptive(f, mid, hi, right, 0.5 * tolerance, depth - 1);
}

/// The covariance in a frame rotated by `angle` (the frame's x axis at `angle` in the map).
Covariance2 rotated(const Covariance2& s, double angle) {
  const double c = std::cos(angle), n = std::sin(angle);
  // R^T S R with R = [[c, -n], [n, c]].
  return {c * c * s.xx + 2 * c * n * s.xy + n * n * s.yy, -c * n * s.xx + (c * c - n * n) * s.xy + c * n * s.yy,
          n * n * s.xx - 2 * c * n * s.xy + c * c * s.yy};
}

}  // namespace

double rectangleProbability(double muX, double muY, const Covariance2& s, double a, double b) {
  if (!(a > 0.0) || !(b > 0.0)) return 0.0;
  const double sx = std::sqrt(std::max(0.0, s.xx)), sy = std::sqrt(std::max(0.0, s.yy));
  if (sx < kDegenerate && sy < kDegenerate) return std::abs(muX) <= a && std::abs(muY) <= b ? 1.0 : 0.0;
  if (std::abs(muX) - a > kTail * sx || std::abs(muY) - b > kTail * sy) return 0.0;
  auto span = [](double mu, double sigma, double half) {
    return sigma < kDegenerate ? (std::abs(mu) <= half ? 1.0 : 0.0)
                               : normalCdf((half - mu) / sigma) - normalCdf((-half - mu) / sigma);
  };
  if (sx < kDegenerate || sy < kDegenerate) return span(muX, sx, a) * span(muY, sy, b);
  const double rho = std::clamp(s.xy / (sx * sy), -1.0 + 1e-12, 1.0 - 1e-12);
  if (std::abs(rho) < 1e-12) return span(muX, sx, a) * span(muY, sy, b);  // independent: exact
  // P = int over u in [F(-a), F(a)] of P(-b <= y <= b | x = x(u)) du, x(u) the quantile of u: the
  // Gaussian weight becomes uniform and the integrand a smooth sigmoid in u.
  const double cond = sy * std::sqrt(1.0 - rho * rho);
  const double slope = rho * sy / sx;
  auto inner = [&](double u) {
    const double x = muX + sx * normalQuantile(u);
    const double m = muY + slope * (x - muX);
    return normalCdf((b - m) / cond) - normalCdf((-b - m) / cond);
  };
  const double lo = normalCdf((-a - muX) / sx), hi = normalCdf((a - muX) / sx);
  if (!(hi > lo)) return 0.0;
  const double whole = gauss8(inner, lo, hi);
  return std::clamp(adaptive(inner, lo, hi, whole, 1e-9, 8), 0.0, 1.0);
}

double collisionProbability(const geometry::OrientedBox& ego, const Pose2& objectPose, double objectLength,
                            double objectWidth, const Covariance2& sigma) {
  // The object's mean centre in the ego's frame, its extents projected on the ego's axes.
  const Point2 d = objectPose.position - ego.centre;
  const double c = std::cos(ego.yaw), n = std::sin(ego.yaw);
  const double muX = c * d.x + n * d.y, muY = -n * d.x + c * d.y;
  const double rel = objectPose.yaw - ego.yaw;
  const double cr = std::abs(std::cos(rel)), sr = std::abs(std::sin(rel));
  const double ex = 0.5 * objectLength * cr + 0.5 * objectWidth * sr;
  const double ey = 0.5 * objectLength * sr + 0.5 * objectWidth * cr;
  return rectangleProbability(muX, muY, rotated(sigma, ego.yaw), 0.5 * ego.length + ex, 0.5 * ego.width + ey);
}

Covariance2 covarianceAt(const Object& o, double t) {
  if (o.covariance.empty()) return {};
  if (o.covariance.size() != o.prediction.size() || o.prediction.size() < 2) return o.covariance.front();
  if (t <= o.prediction.front().t) return o.covariance.front();
  for (std::size_t i = 1; i < o.prediction.size(); ++i) {
    if (t <= o.prediction[i].t) {
      const double span = o.prediction[i].t - o.prediction[i - 1].t;
      const double f = span > 0.0 ? (t - o.prediction[i - 1].t) / span : 1.0;
      const auto& p = o.covariance[i - 1];
      const auto& q = o.covariance[i];
      return {p.xx + f * (q.xx - p.xx), p.xy + f * (q.xy - p.xy), p.yy + f * (q.yy - p.yy)};
    }
  }
  return o.covariance.back();
}

namespace {

/// One object's parts for the pair loop: its prediction's bounds grown by what can still collide.
struct Candidate {
  std::size_t index = 0;
  double reach = 0.0;  ///< centre distance beyond which P = 0 exactly
};

/// The largest standard deviation of an object's position over its prediction.
double maxSigma(const Object& o) {
  double s = 0.0;
  for (const auto& c : o.covariance) s = std::max({s, std::sqrt(std::max(0.0, c.xx)), std::sqrt(std::max(0.0, c.yy))});
  return s;
}

}  // namespace

DamageEstimate expectedDamage(const Environment& env, const planners::Trajectory& trajectory, const HarmParameters& h,
                              const DamageOptions& options) {
  DamageEstimate out;
  if (trajectory.points.empty()) return out;
  const double start = trajectory.points.front().time;
  const double egoMass = env.vehicle.mass;
  const double occupants = std::max(1, env.vehicle.occupants);
  const double egoHalfDiagonal = 0.5 * std::hypot(env.vehicle.length(), env.vehicle.width());
  std::size_t last = 0;
  geometry::BoundingBox egoBounds;
  for (; last < trajectory.points.size() && trajectory.points[last].time <= start + options.horizon + 1e-9; ++last) {
    egoBounds.extend(Point2{trajectory.points[last].position.x(), trajectory.points[last].position.y()});
  }
  // Broad phase: objects whose whole prediction stays out of reach of the whole trajectory.
  std::vector<Candidate> near;
  for (std::size_t k = 0; k < env.objects.size() && k < env.predicted.size(); ++k) {
    const Object& o = env.objects[k];
    // Beyond this centre distance rectangleProbability's own 8-sigma rule gives 0: the region's
    // half diagonal is at most the ego's plus sqrt(2) times the object's, and a standard deviation
    // in the ego's frame at most sqrt(2) times the largest one in the map's.
    const double reach = egoHalfDiagonal + std::numbers::sqrt2 * 0.5 * std::hypot(o.length, o.width) +
                         8.0 * std::numbers::sqrt2 * maxSigma(o) + 1e-6;
    geometry::BoundingBox b;
    for (const auto& s : env.predicted[k].prediction) b.extend(s.pose.position);
    if (b.inflated(reach).intersects(egoBounds)) near.push_back({k, reach});
  }
  for (const Candidate& cand : near) {
    const Object& o = env.objects[cand.index];
    const auto& predicted = env.predicted[cand.index];
    DamageTerm best;
    best.object = o.id;
    const double mass = objectMass(o, h);
    for (std::size_t i = 0; i < last; ++i) {
      const auto& q = trajectory.points[i];
      const auto state = geometry::stateAt(predicted, q.time);
      if (!state) continue;
      const Point2 egoCentre{q.position.x(), q.position.y()};
      const Point2 toObject = state->pose.position - egoCentre;
      if (std::abs(toObject.x) > cand.reach || std::abs(toObject.y) > cand.reach) continue;  // P = 0 exactly
      const geometry::OrientedBox ego{egoCentre, q.heading, env.vehicle.length(), env.vehicle.width()};
      const double p = collisionProbability(ego, state->pose, o.length, o.width, covarianceAt(o, q.time));
      if (!(p > 0.0)) continue;
      // Velocities (a reversing ego moves against its heading), the angle pdof between the ego's
      // velocity and the reverse of the object's, and the bearings of the impact on each party.
      const double ve = q.speed, vo = state->speed;
      const double egoDir = q.heading + (ve < 0.0 ? std::numbers::pi : 0.0);
      const double objDir = state->pose.yaw + (vo < 0.0 ? std::numbers::pi : 0.0);
      const double pdof = std::remainder(egoDir - (objDir + std::numbers::pi), 2.0 * std::numbers::pi);
      const double closing = closingSpeed(std::abs(ve), std::abs(vo), pdof);
      const auto [dvEgo, dvOther] = deltaV(closing, egoMass, mass);
      const double egoBearing = std::atan2(toObject.y, toObject.x) - q.heading;
      const double objectBearing = std::atan2(-toObject.y, -toObject.x) - state->pose.yaw;
      const double harmEgo = injuryProbability(dvEgo, impactArea(egoBearing), h);
      const double harmOther = harmless(o, h) ? 0.0
                               : unprotected(o.type) ? vulnerableInjuryProbability(dvOther, h)
                                                     : injuryProbability(dvOther, impactArea(objectBearing), h);
      const double value = p * (h.egoWeight * occupants * harmEgo + h.otherWeight * harmOther);
      if (std::isfinite(value) && value > best.expected) {
        best.probability = p;
        best.time = q.time;
        best.deltaVEgo = dvEgo;
        best.deltaVOther = dvOther;
        best.harmEgo = harmEgo;
        best.harmOther = harmOther;
        best.expected = value;
      }
    }
    if (best.expected > 0.0) {
      out.total += best.expected;
      out.terms.push_back(best);
    }
  }
  if (options.roadDeparture && env.map) {
    // The first sample, every half second, whose footprint leaves the drivable area.
    double next = start;
    for (std::size_t i = 0; i < last; ++i) {
      const auto& q = trajectory.points[i];
      if (q.time + 1e-9 < next) continue;
      next = q.time + 0.5;
      const geometry::OrientedBox box{{q.position.x(), q.position.y()}, q.heading, env.vehicle.length(), env.vehicle.width()};
      if (!footprintDrivable(env, box, 0.1)) {
        out.roadDeparture = h.roadDepartureImpactProbability * h.egoWeight * occupants *
                            injuryProbability(std::abs(q.speed), ImpactArea::Front, h);
        out.total += out.roadDeparture;
        break;
      }
    }
  }
  return out;
}

}  // namespace arbiter::behaviors
