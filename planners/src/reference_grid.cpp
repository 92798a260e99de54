#include "reference_grid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "polyline.hpp"

namespace arbiter::planners::detail {

GridSpline::GridSpline(double spacing, std::vector<double> values)
    : h_(spacing), values_(std::move(values)) {}

SplineValue GridSpline::operator()(double s) const {
  const std::size_t n = values_.size();
  if (n == 0) {
    return {};
  }
  const double maxS = h_ * static_cast<double>(n - 1);
  if (n == 1 || s <= 0.0) {
    return {values_.front(), 0.0, 0.0};
  }
  if (s >= maxS) {
    return {values_.back(), 0.0, 0.0};
  }
  const double u = s / h_;
  std::size_t i = static_cast<std::size_t>(u);
  i = std::min(i, n - 2);
  const double t = u - static_cast<double>(i);
  const auto at = [&](std::ptrdiff_t j) {
    return values_[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(
        j, 0, static_cast<std::ptrdiff_t>(n) - 1))];
  };
  const auto ii = static_cast<std::ptrdiff_t>(i);
  const double p0 = at(ii);
  const double p1 = at(ii + 1);
  // One-sided slopes at the ends, central differences inside (Catmull-Rom).
  const double m0 = i == 0 ? p1 - p0 : 0.5 * (p1 - at(ii - 1));
  const double m1 = i + 2 >= n ? p1 - p0 : 0.5 * (at(ii + 2) - p0);
  const double t2 = t * t;
  const double t3 = t2 * t;
  const double f = (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + t) * m0 + (-2 * t3 + 3 * t2) * p1 +
                   (t3 - t2) * m1;
  const double df = (6 * t2 - 6 * t) * p0 + (3 * t2 - 4 * t + 1) * m0 + (-6 * t2 + 6 * t) * p1 +
                    (3 * t2 - 2 * t) * m1;
  const double ddf = (12 * t - 6) * p0 + (6 * t - 4) * m0 + (-12 * t + 6) * p1 + (6 * t - 2) * m1;
  return {f, df / h_, ddf / (h_ * h_)};
}

namespace {

double wrapAngle(double a) {
  return std::remainder(a, 2.0 * std::numbers::pi);
}

// Speed objective at arc length s of the reference (linear between vertices).
double interpolate(const std::vector<double>& lengths, const std::vector<double>& values,
                   double s) {
  if (s <= lengths.front()) {
    return values.front();
  }
  if (s >= lengths.back()) {
    return values.back();
  }
  const auto it = std::upper_bound(lengths.begin(), lengths.end(), s);
  const std::size_t i = static_cast<std::size_t>(it - lengths.begin()) - 1;
  const double span = lengths[i + 1] - lengths[i];
  const double t = span > 0.0 ? (s - lengths[i]) / span : 0.0;
  return values[i] + t * (values[i + 1] - values[i]);
}

}  // namespace

ReferenceGrid::ReferenceGrid(const CorridorProblem& problem, const PlannerOptions& options)
    : h_(options.gridSpacing) {
  if (problem.reference.size() < 2 || problem.leftBound.size() < 2 ||
      problem.rightBound.size() < 2) {
    throw std::invalid_argument("corridor needs at least two vertices per bound and reference");
  }
  if (problem.speedObjective.size() != problem.reference.size()) {
    throw std::invalid_argument("speedObjective needs one value per reference vertex");
  }
  if (!(h_ > 0.0)) {
    throw std::invalid_argument("gridSpacing must be positive");
  }
  // Drop duplicate vertices but keep the speed objective aligned with what remains.
  std::vector<double> objective;
  for (std::size_t i = 0; i < problem.reference.size(); ++i) {
    if (reference_.empty() || (problem.reference[i] - reference_.back()).norm() > 1e-6) {
      reference_.push_back(problem.reference[i]);
      objective.push_back(problem.speedObjective[i]);
    }
  }
  if (reference_.size() < 2) {
    throw std::invalid_argument("reference line has zero length");
  }
  const Points left = withoutDuplicates(problem.leftBound);
  const Points right = withoutDuplicates(problem.rightBound);
  if (left.size() < 2 || right.size() < 2) {
    throw std::invalid_argument("a corridor bound has zero length");
  }
  referenceLengths_ = cumulativeLengths(reference_);
  length_ = referenceLengths_.back();
  const auto n = static_cast<std::size_t>(std::floor(length_ / h_)) + 1;
  if (n < 4) {
    throw std::invalid_argument("reference line shorter than four grid cells");
  }

  xs_.resize(n);
  ys_.resize(n);
  headings_.resize(n);
  // Polylines from maps have a kink at every vertex; positions interpolated on them would give
  // the trajectory a curvature spike at each vertex, and a box filter leaves a ripple at the
  // vertex spacing whose curvature is still tens of percent. The planner's frame is therefore
  // the polyline smoothed with a Gaussian (sigma = frameSmoothing; it damps a 2 m vertex
  // ripple by 1e-8 at sigma 2 m and moves a curve of radius R inwards by sigma^2 / (2 R)),
  // splined, with headings and curvature taken from that curve. The bounds are measured in
  // this frame, so the shift does not loosen any constraint.
  const double sigma = std::max(options.frameSmoothing, 0.0);
  constexpr double kFine = 0.25;  // m, sampling of the polyline for the convolution
  const int reach = static_cast<int>(std::ceil(3.0 * sigma / kFine));
  std::vector<double> weights;
  double total = 0.0;
  for (int j = -reach; j <= reach; ++j) {
    const double u = j * kFine;
    weights.push_back(sigma > 0.0 ? std::exp(-0.5 * u * u / (sigma * sigma)) : 1.0);
    total += weights.back();
  }
  for (auto& w : weights) {
    w /= total;
  }
  const int perCell = std::max(1, static_cast<int>(std::lround(h_ / kFine)));
  const double fine = h_ / perCell;
  const int fineCount = static_cast<int>(n - 1) * perCell + 1 + 2 * reach;
  std::vector<Eigen::Vector2d> samples(static_cast<std::size_t>(fineCount));
  for (int j = 0; j < fineCount; ++j) {
    samples[static_cast<std::size_t>(j)] =
        pointAt(reference_, referenceLengths_, (j - reach) * fine);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    const std::size_t centre = i * static_cast<std::size_t>(perCell);
    for (std::size_t j = 0; j < weights.size(); ++j) {
      sum += weights[j] * samples[centre + j];
    }
    xs_[i] = sum.x();
    ys_[i] = sum.y();
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i > 0 ? i - 1 : 0;
    const std::size_t hi = std::min(n - 1, i + 1);
    headings_[i] = std::atan2(ys_[hi] - ys_[lo], xs_[hi] - xs_[lo]);
    if (i > 0) {
      headings_[i] = headings_[i - 1] + wrapAngle(headings_[i] - headings_[i - 1]);
    }
  }
  xSpline_ = GridSpline(h_, xs_);
  ySpline_ = GridSpline(h_, ys_);
  std::vector<double> curvature(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i > 0 ? i - 1 : 0;
    const std::size_t hi = std::min(n - 1, i + 1);
    curvature[i] = (headings_[hi] - headings_[lo]) / (h_ * static_cast<double>(hi - lo));
  }

  // Bound offsets along the (smoothed) normal of each grid point.
  std::vector<double> leftOffsets(n), rightOffsets(n);
  std::vector<bool> leftFound(n), rightFound(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d origin(xs_[i], ys_[i]);
    const Eigen::Vector2d normal(-std::sin(headings_[i]), std::cos(headings_[i]));
    if (auto t = rayIntersection(left, origin, normal)) {
      leftOffsets[i] = *t;
      leftFound[i] = true;
    } else if (auto t2 = rayIntersection(left, origin, -normal)) {
      leftOffsets[i] = -*t2;  // reference outside the corridor here
      leftFound[i] = true;
    }
    if (auto t = rayIntersection(right, origin, -normal)) {
      rightOffsets[i] = -*t;
      rightFound[i] = true;
    } else if (auto t2 = rayIntersection(right, origin, normal)) {
      rightOffsets[i] = *t2;
      rightFound[i] = true;
    }
  }
  // Where a bound is shorter than the reference, hold its nearest value (the corridor's end
  // is a stop constraint of the NLP, so nothing is planned far beyond a short bound).
  const auto fill = [n](std::vector<double>& offsets, const std::vector<bool>& found,
                        const char* name) {
    std::ptrdiff_t first = -1;
    for (std::size_t i = 0; i < n; ++i) {
      if (found[i]) {
        first = static_cast<std::ptrdiff_t>(i);
        break;
      }
    }
    if (first < 0) {
      throw std::invalid_argument(std::string("the ") + name +
                                  " bound is nowhere beside the reference line");
    }
    double last = offsets[static_cast<std::size_t>(first)];
    for (std::size_t i = 0; i < n; ++i) {
      if (found[i]) {
        last = offsets[i];
      } else {
        offsets[i] = last;
      }
    }
  };
  fill(leftOffsets, leftFound, "left");
  fill(rightOffsets, rightFound, "right");

  std::vector<double> speed(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double s = h_ * static_cast<double>(i);
    double v = std::max(0.0, interpolate(referenceLengths_, objective, s));
    // Comfortable speed in curves is part of the velocity objective (PAPER.md: "velocity
    // objectives (speed limit, curvature)"); the hard limit is a constraint of the NLP.
    const double k = std::abs(curvature[i]);
    if (k > 1e-6) {
      v = std::min(v, std::sqrt(options.comfortLateralAcceleration / k));
    }
    speed[i] = v;
  }
  curvature_ = GridSpline(h_, std::move(curvature));
  left_ = GridSpline(h_, std::move(leftOffsets));
  right_ = GridSpline(h_, std::move(rightOffsets));
  speed_ = GridSpline(h_, std::move(speed));
}

Eigen::Vector2d ReferenceGrid::position(double s) const {
  const double maxS = h_ * static_cast<double>(xs_.size() - 1);
  // Beyond the grid: straight continuation along the end heading.
  const double clamped = std::clamp(s, 0.0, maxS);
  const double psi = heading(clamped);
  return Eigen::Vector2d(xSpline_.value(clamped), ySpline_.value(clamped)) +
         (s - clamped) * Eigen::Vector2d(std::cos(psi), std::sin(psi));
}

double ReferenceGrid::heading(double s) const {
  // Linear in the unwrapped headings; beyond the ends the end heading is held.
  const double u = std::clamp(s / h_, 0.0, static_cast<double>(headings_.size() - 1));
  const std::size_t i = std::min(static_cast<std::size_t>(u), headings_.size() - 2);
  const double t = u - static_cast<double>(i);
  return headings_[i] + t * (headings_[i + 1] - headings_[i]);
}

void ReferenceGrid::capSpeedBefore(double sStop, double deceleration) {
  std::vector<double> speed = speed_.values();
  for (std::size_t i = 0; i < speed.size(); ++i) {
    const double room = std::max(0.0, sStop - h_ * static_cast<double>(i));
    speed[i] = std::min(speed[i], std::sqrt(2.0 * deceleration * room));
  }
  speed_ = GridSpline(h_, std::move(speed));
}

double ReferenceGrid::arcLength(const Eigen::Vector2d& p) const {
  // Foot point on the raw polyline, then onto the normal of the smoothed frame (a few
  // Newton-like steps), so s agrees with toCartesian.
  double s = project(reference_, referenceLengths_, p).s;
  for (int it = 0; it < 3; ++it) {
    const double psi = heading(s);
    s += (p - position(s)).dot(Eigen::Vector2d(std::cos(psi), std::sin(psi)));
  }
  return s;
}

Eigen::Vector2d ReferenceGrid::toCartesian(double s, double d) const {
  const double psi = heading(s);
  return position(s) + d * Eigen::Vector2d(-std::sin(psi), std::cos(psi));
}

FrenetState ReferenceGrid::toFrenet(const EgoState& ego) const {
  FrenetState f;
  f.s = arcLength(ego.position);
  const double psi = heading(f.s);
  const Eigen::Vector2d normal(-std::sin(psi), std::cos(psi));
  f.d = (ego.position - position(f.s)).dot(normal);
  const double kappa = curvature_.value(f.s);
  const double rel = wrapAngle(ego.heading - psi);
  const double scale = std::max(0.1, 1.0 - kappa * f.d);
  f.v = ego.speed * std::cos(rel) / scale;
  f.dd = ego.speed * std::sin(rel);
  f.theta = std::abs(f.v) > 1e-3 ? f.dd / f.v : std::tan(rel);
  f.a = ego.acceleration;
  // Lateral acceleration of the model: v^2 kappa_ref + ddd - theta a  =  speed^2 curvature.
  f.ddd = ego.speed * ego.speed * ego.curvature - f.v * f.v * kappa + f.theta * f.a;
  return f;
}

}  // namespace arbiter::planners::detail
