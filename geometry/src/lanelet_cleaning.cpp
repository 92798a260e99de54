#include "lanelet_cleaning.hpp"

#include <algorithm>
#include <array>

#include "arbiter/geometry/locator.hpp"

namespace arbiter::geometry::detail {

namespace {

std::vector<Point2> outlineOf(const std::vector<Point2>& left, const std::vector<Point2>& right) {
  std::vector<Point2> ring = left;
  ring.insert(ring.end(), right.rbegin(), right.rend());
  ring = removeConsecutiveDuplicates(ring);
  while (ring.size() > 1 && distance(ring.front(), ring.back()) <= 1e-6) ring.pop_back();
  return ring;
}

std::string describeDrop(int count, bool first, const char* bound) {
  return std::string("the ") + (first ? "first " : "last ") + (count == 1 ? "point" : std::to_string(count) + " points") +
         " of its " + bound + " bound";
}

}  // namespace

std::optional<std::pair<std::size_t, std::size_t>> firstSelfCrossing(const std::vector<Point2>& pts) {
  const auto orient = [](Point2 a, Point2 b, Point2 c) { return cross(b - a, c - a); };
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Point2 a = pts[i], b = pts[i + 1];
    for (std::size_t j = i + 2; j + 1 < pts.size(); ++j) {
      const Point2 c = pts[j], d = pts[j + 1];
      if (std::max(a.x, b.x) < std::min(c.x, d.x) || std::max(c.x, d.x) < std::min(a.x, b.x) ||
          std::max(a.y, b.y) < std::min(c.y, d.y) || std::max(c.y, d.y) < std::min(a.y, b.y)) {
        continue;
      }
      const double o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
      if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0))) {
        return std::pair{i, j};
      }
    }
  }
  return std::nullopt;
}

std::vector<std::string> cleanLaneletBounds(Lanelet& l) {
  std::vector<std::string> warnings;
  std::vector<Point2> left = removeConsecutiveDuplicates(l.left.points());
  std::vector<Point2> right = removeConsecutiveDuplicates(l.right.points());
  const std::size_t repeated = (l.left.size() - left.size()) + (l.right.size() - right.size());
  if (repeated > 0) warnings.push_back("dropped " + std::to_string(repeated) + " repeated point(s) of its bounds");
  l.degenerate = false;
  for (const auto& [points, name] : {std::pair{&left, "left"}, std::pair{&right, "right"}}) {
    if (Polyline(*points).length() < 0.01) {
      warnings.push_back(std::string(name) + " bound is shorter than 1 cm; the lanelet is left out of routing");
      l.degenerate = true;
    }
  }
  // A bound that crosses itself is a loop, not a bent end: cutting its ends would move the
  // lanelet, so it is left out of routing instead.
  for (const auto& [points, name] : {std::pair{&left, "left"}, std::pair{&right, "right"}}) {
    if (l.degenerate) break;
    if (const auto crossing = firstSelfCrossing(*points)) {
      warnings.push_back(std::string(name) + " bound crosses itself (its segments " + std::to_string(crossing->first + 1) +
                         " and " + std::to_string(crossing->second + 1) + "); the lanelet is left out of routing");
      l.degenerate = true;
    }
  }
  if (!l.degenerate && !isSimplePolygon(outlineOf(left, right))) {
    // A bound end bent back behind the start or end edge: drop as few end points as make the
    // outline simple (up to two at each end of each bound, keeping two points per bound).
    std::optional<std::array<int, 4>> best;  // left front, left back, right front, right back
    for (int total = 1; total <= 4 && !best; ++total) {
      for (int lf = 0; lf <= 2 && !best; ++lf) {
        for (int lb = 0; lb <= 2 && !best; ++lb) {
          for (int rf = 0; rf <= 2 && !best; ++rf) {
            const int rb = total - lf - lb - rf;
            if (rb < 0 || rb > 2) continue;
            if (static_cast<int>(left.size()) - lf - lb < 2 || static_cast<int>(right.size()) - rf - rb < 2) continue;
            const std::vector<Point2> l2(left.begin() + lf, left.end() - lb);
            const std::vector<Point2> r2(right.begin() + rf, right.end() - rb);
            if (isSimplePolygon(outlineOf(l2, r2))) best = std::array<int, 4>{lf, lb, rf, rb};
          }
        }
      }
    }
    if (best) {
      const auto [lf, lb, rf, rb] = *best;
      std::vector<std::string> parts;
      if (lf > 0) parts.push_back(describeDrop(lf, true, "left"));
      if (lb > 0) parts.push_back(describeDrop(lb, false, "left"));
      if (rf > 0) parts.push_back(describeDrop(rf, true, "right"));
      if (rb > 0) parts.push_back(describeDrop(rb, false, "right"));
      std::string text = "its outline crossed itself at a bound's end: dropped ";
      for (std::size_t i = 0; i < parts.size(); ++i) text += (i == 0 ? "" : " and ") + parts[i];
      warnings.push_back(text + " (cleaned)");
      left = std::vector<Point2>(left.begin() + lf, left.end() - lb);
      right = std::vector<Point2>(right.begin() + rf, right.end() - rb);
    } else {
      warnings.push_back("its bounds cross each other (self-crossing outline); the lanelet is left out of routing");
      l.degenerate = true;
    }
  }
  l.left = Polyline(std::move(left));
  l.right = Polyline(std::move(right));
  return warnings;
}

}  // namespace arbiter::geometry::detail
