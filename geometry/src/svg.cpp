#include "arbiter/geometry/svg.hpp"

#include <algorithm>
#include <cstdio>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace arbiter::geometry {

namespace {

std::string number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.2f", v);
  return buffer;
}

/// Points in SVG coordinates: y flipped so that north is up, origin at the viewport's corner.
struct Frame {
  BoundingBox box;
  std::string points(const std::vector<Point2>& pts) const {
    std::string out;
    for (const Point2& p : pts) {
      out += number(p.x - box.min.x) + "," + number(box.max.y - p.y) + " ";
    }
    return out;
  }
};

const char* laneletFill(std::string_view subtype, bool vehicle) {
  if (subtype == "crosswalk") return "#f4e9a6";
  if (subtype == "bicycle_lane" || subtype == "bicycleLane") return "#e9b7a9";
  if (subtype == "walkway" || subtype == "sidewalk") return "#e6e0d4";
  if (subtype == "rail") return "#c9b79c";
  return vehicle ? "#b9bcc0" : "#dcdcdc";
}

constexpr const char* kDegenerateFill = "#ff5a5a";

const char* areaFill(std::string_view subtype) {
  if (subtype == "parking") return "#a9c4e8";
  if (subtype == "vegetation") return "#a8d5a0";
  if (subtype == "walkway") return "#e6e0d4";
  if (subtype == "traffic_island") return "#d7e8c8";
  if (subtype == "building") return "#c8a08c";
  if (subtype == "keepout") return "#f0a0a0";
  if (subtype == "exit") return "#f6d58e";
  return "#e8e8e8";
}

/// One line of the legend: a swatch (fill colour, or a line when `line`) and what it means.
struct LegendEntry {
  std::string colour;
  std::string label;
  bool line = false;
};

void addLegend(std::vector<LegendEntry>& legend, LegendEntry entry) {
  for (const auto& e : legend) {
    if (e.label == entry.label) return;
  }
  legend.push_back(std::move(entry));
}

/// A round length for the scale bar: 1, 2 or 5 times a power of ten, at most `most` metres.
double roundLength(double most) {
  double unit = 1.0;
  while (unit * 10.0 <= most) unit *= 10.0;
  while (unit > most && unit > 1e-3) unit /= 10.0;
  return unit * 5.0 <= most ? unit * 5.0 : unit * 2.0 <= most ? unit * 2.0 : unit;
}

/// Legend (what each colour means) and scale bar, in the lower left corner, sized in pixels.
void writeLegendAndScale(std::ostream& out, const std::vector<LegendEntry>& legend, double w, double h, double scale) {
  const double px = 1.0 / scale, row = 16.0 * px, pad = 6.0 * px, font = 11.0 * px;
  const double bar = roundLength(0.25 * w);
  const double boxWidth = 210.0 * px, boxHeight = pad * 2 + row * static_cast<double>(legend.size() + 1);
  const double x0 = 8.0 * px, y0 = h - 8.0 * px - boxHeight;
  out << "<g id='legend' font-family='sans-serif' font-size='" << number(font) << "'>\n"
      << "<rect x='" << number(x0) << "' y='" << number(y0) << "' width='" << number(std::max(boxWidth, bar * 1.0 + 60.0 * px))
      << "' height='" << number(boxHeight) << "' fill='#ffffff' fill-opacity='0.85' stroke='#909090' stroke-width='"
      << number(px) << "'/>\n";
  double y = y0 + pad;
  for (const auto& e : legend) {
    if (e.line) {
      out << "<line x1='" << number(x0 + pad) << "' x2='" << number(x0 + pad + 18.0 * px) << "' y1='"
          << number(y + 0.5 * row) << "' y2='" << number(y + 0.5 * row) << "' stroke='" << e.colour
          << "' stroke-width='" << number(3.0 * px) << "'/>\n";
    } else {
      out << "<rect x='" << number(x0 + pad) << "' y='" << number(y + 3.0 * px) << "' width='" << number(18.0 * px)
          << "' height='" << number(10.0 * px) << "' fill='" << e.colour << "' stroke='#606060' stroke-width='"
          << number(0.5 * px) << "'/>\n";
    }
    out << "<text x='" << number(x0 + pad + 24.0 * px) << "' y='" << number(y + 12.0 * px) << "'>" << e.label
        << "</text>\n";
    y += row;
  }
  // Scale bar: a round length in metres.
  const double by = y + 0.5 * row;
  out << "<g id='scale_bar'><line x1='" << number(x0 + pad) << "' x2='" << number(x0 + pad + bar) << "' y1='"
      << number(by) << "' y2='" << number(by) << "' stroke='#000' stroke-width='" << number(3.0 * px) << "'/>\n"
      << "<text x='" << number(x0 + pad + bar + 6.0 * px) << "' y='" << number(by + 4.0 * px) << "'>"
      << (bar >= 1.0 ? std::to_string(static_cast<long long>(bar)) : number(bar)) << " m</text></g>\n</g>\n";
}

/// Stroke attributes for a bound, by Lanelet2 line type (widths in metres).
std::string lineStyle(const LineString& line) {
  const std::string& t = line.type;
  const std::string& s = line.subtype;
  if (t == "curbstone" || t == "road_border" || t == "wall" || t == "fence" || t == "guard_rail") {
    return "stroke='#303030' stroke-width='0.35'";
  }
  if (t == "virtual" || t == "unknown" || t.empty()) {
    return "stroke='#7a7a7a' stroke-width='0.12' stroke-dasharray='0.6,0.9'";
  }
  if (t == "stop_line") return "stroke='#ffffff' stroke-width='0.5'";
  const std::string width = t == "line_thick" ? "0.3" : "0.18";
  if (s == "dashed") return "stroke='#ffffff' stroke-width='" + width + "' stroke-dasharray='3,6'";
  if (s == "solid_dashed" || s == "dashed_solid") {
    return "stroke='#ffffff' stroke-width='" + width + "' stroke-dasharray='6,2'";
  }
  return "stroke='#ffffff' stroke-width='" + width + "'";
}

std::vector<Point2> ring(const Polyline& left, const Polyline& right) {
  std::vector<Point2> pts = left.points();
  pts.insert(pts.end(), right.points().rbegin(), right.points().rend());
  return pts;
}

/// The part of a directed lanelet between arc lengths s0 and s1 of its centre line, as a ring
/// (bounds cut at the same fractions).
std::vector<Point2> section(const DirectedLanelet& d, double s0, double s1) {
  const double len = d.centre.length();
  if (len <= 0.0) return {};
  const double f0 = std::clamp(s0 / len, 0.0, 1.0);
  const double f1 = std::clamp(s1 / len, 0.0, 1.0);
  return ring(d.left.slice(f0 * d.left.length(), f1 * d.left.length()),
              d.right.slice(f0 * d.right.length(), f1 * d.right.length()));
}

void writeRules(std::ostream& out, const LaneletMap& map, const TrafficRuleIndex& rules,
                const Frame& frame, double scale) {
  out << "<g id='rules'>\n<g id='conflicts' stroke='none'>\n";
  for (const LaneletRules& r : rules.lanelets()) {
    const DirectedLanelet* d = map.directed(r.lanelet);
    if (d == nullptr) continue;
    for (const Conflict& c : r.conflicts) {
      // Draw each conflict once per pair, on the lanelet that yields (or either, if unknown).
      const RightOfWay who = c.priority.who;
      if (who == RightOfWay::Ours) continue;
      if (who != RightOfWay::Theirs && c.other < r.lanelet) continue;
      const char* fill = who == RightOfWay::Theirs ? "#ff8c00" : who == RightOfWay::BySignal ? "#d02090" : "#ffd400";
      out << "<polygon fill='" << fill << "' fill-opacity='0.35' points='"
          << frame.points(section(*d, c.ours.min, c.ours.max)) << "'><title>lanelet " << r.lanelet.id
          << " conflicts with " << c.other.id << ": " << toString(who) << " (" << toString(c.priority.basis)
          << ")</title></polygon>\n";
    }
    for (const CrosswalkCrossing& c : r.crosswalks) {
      if (r.lanelet.inverted) continue;
      out << "<polygon fill='#ffe94d' fill-opacity='0.6' points='" << frame.points(section(*d, c.s.min, c.s.max))
          << "'><title>crosswalk " << c.crosswalk << " over lanelet " << r.lanelet.id << "</title></polygon>\n";
    }
  }
  out << "</g>\n<g id='stop_lines' fill='none' stroke-width='0.6'>\n";
  for (const LaneletRules& r : rules.lanelets()) {
    const DirectedLanelet* d = map.directed(r.lanelet);
    if (d == nullptr) continue;
    for (const StopLine& s : r.stopLines) {
      const char* colour = s.reason == StopReason::TrafficLight ? "#e01010"
                           : s.reason == StopReason::Yield      ? "#1060e0"
                                                                : "#101010";
      // Drawn across the lanelet where the centre line crosses it.
      const double f = d->centre.length() > 0.0 ? s.s / d->centre.length() : 0.0;
      const Point2 a = d->left.pointAt(f * d->left.length());
      const Point2 b = d->right.pointAt(f * d->right.length());
      out << "<polyline stroke='" << colour << "'" << (s.fallback ? " stroke-dasharray='0.8,0.6'" : "")
          << " points='" << frame.points({a, b}) << "'><title>" << toString(s.reason) << " stop line of "
          << s.source << " on lanelet " << r.lanelet.id << "</title></polyline>\n";
    }
  }
  out << "</g>\n<g id='traffic_lights' stroke='#000' stroke-width='" << number(1.0 / scale) << "'>\n";
  for (const TrafficLight& l : rules.trafficLights()) {
    if (!l.position) continue;
    out << "<circle cx='" << number(l.position->x - frame.box.min.x) << "' cy='"
        << number(frame.box.max.y - l.position->y) << "' r='" << number(5.0 / scale)
        << "' fill='#e01010'><title>traffic light " << l.id << "</title></circle>\n";
  }
  out << "</g>\n</g>\n";
}

}  // namespace

void writeSvg(std::ostream& out, const LaneletMap& map, const SvgOptions& options) {
  Frame frame{(options.viewport ? *options.viewport : map.bounds()).inflated(options.marginMetres)};
  if (frame.box.empty()) frame.box = {{0, 0}, {1, 1}};
  const double w = frame.box.max.x - frame.box.min.x;
  const double h = frame.box.max.y - frame.box.min.y;
  const double scale = options.widthPixels / w;
  const bool titled = !options.title.empty();
  const double titleHeight = titled ? 28.0 / scale : 0.0;
  out << "<?xml version='1.0' encoding='UTF-8'?>\n"
      << "<svg xmlns='http://www.w3.org/2000/svg' width='" << number(options.widthPixels)
      << "' height='" << number((h + titleHeight) * scale) << "' viewBox='0 " << number(-titleHeight)
      << " " << number(w) << " " << number(h + titleHeight) << "'>\n";
  out << "<rect x='0' y='" << number(-titleHeight) << "' width='" << number(w) << "' height='"
      << number(h + titleHeight) << "' fill='#f7f7f2'/>\n";
  if (titled) {
    out << "<text x='" << number(4.0 / scale) << "' y='" << number(-8.0 / scale)
        << "' font-family='sans-serif' font-size='" << number(16.0 / scale) << "'>" << options.title
        << "</text>\n";
  }
  auto visible = [&](const BoundingBox& b) { return b.intersects(frame.box); };
  // Everything outside the viewport (a zoomed drawing) is clipped, so it never covers the title.
  out << "<clipPath id='view'><rect x='0' y='0' width='" << number(w) << "' height='" << number(h)
      << "'/></clipPath>\n<g clip-path='url(#view)'>\n";

  std::vector<LegendEntry> legend;
  out << "<g id='areas' stroke='#909090' stroke-width='0.1'>\n";
  for (const Area& a : map.areas()) {
    for (const Polyline& r : a.outer) {
      if (!visible(r.bounds())) continue;
      addLegend(legend, {areaFill(a.subtype), "area: " + (a.subtype.empty() ? std::string("other") : a.subtype)});
      out << "<polygon fill='" << areaFill(a.subtype) << "' points='" << frame.points(r.points())
          << "'><title>area " << a.id << " " << a.subtype << "</title></polygon>\n";
    }
  }
  out << "</g>\n<g id='lanelets'>\n";
  std::set<Id> bounds;
  for (const Lanelet& l : map.lanelets()) {
    BoundingBox b = l.left.bounds();
    b.extend(l.right.bounds());
    if (!visible(b)) continue;
    bounds.insert(l.leftBoundId);
    bounds.insert(l.rightBoundId);
    if (l.degenerate) {
      // Left out of routing: drawn apart so that a user sees why no route passes there.
      addLegend(legend, {kDegenerateFill, "lanelet left out of routing (degenerate bounds)"});
      out << "<polygon class='degenerate' fill='" << kDegenerateFill << "' points='" << frame.points(ring(l.left, l.right))
          << "'><title>lanelet " << l.id << " " << l.subtype << ": degenerate bounds, left out of routing</title></polygon>\n";
      continue;
    }
    addLegend(legend, {laneletFill(l.subtype, l.vehicleAccess),
                       l.vehicleAccess && laneletFill(l.subtype, true) == laneletFill("", true)
                           ? std::string("lanelet (vehicles)")
                           : "lanelet: " + (l.subtype.empty() ? std::string("no vehicles") : l.subtype)});
    out << "<polygon fill='" << laneletFill(l.subtype, l.vehicleAccess) << "' points='"
        << frame.points(ring(l.left, l.right)) << "'><title>lanelet " << l.id << " " << l.subtype
        << "</title></polygon>\n";
  }
  out << "</g>\n";
  if (options.route != nullptr) {
    addLegend(legend, {"#3f7fd9", "route, on its path"});
    addLegend(legend, {"#9cc0ee", "route, a lane change away"});
    out << "<g id='route' stroke='none'>\n";
    for (const RouteLanelet& r : options.route->lanelets()) {
      const DirectedLanelet& d = map.directedAt(r.lanelet);
      out << "<polygon fill='" << (r.onPath ? "#3f7fd9" : "#9cc0ee") << "' fill-opacity='0.75' points='"
          << frame.points(ring(d.left, d.right)) << "'><title>route lanelet " << r.lanelet.id
          << ", lane changes needed " << r.laneChangesNeeded << "</title></polygon>\n";
    }
    out << "</g>\n";
  }
  out << "<g id='bounds' fill='none' stroke-linecap='butt'>\n";
  for (const LineString& line : map.lineStrings()) {
    if (!bounds.count(line.id)) continue;
    out << "<polyline " << lineStyle(line) << " points='" << frame.points(line.polyline.points())
        << "'/>\n";
  }
  out << "</g>\n";
  if (options.rules != nullptr) writeRules(out, map, *options.rules, frame, scale);
  const char* corridorColours[] = {"#1b9e3e", "#d95f02", "#7570b3", "#e7298a"};
  for (std::size_t i = 0; i < options.corridors.size(); ++i) {
    const Corridor& c = *options.corridors[i];
    const char* colour = corridorColours[i % 4];
    addLegend(legend, {colour, "corridor " + std::to_string(i + 1), true});
    out << "<g id='corridor" << i << "' fill='none' stroke='" << colour << "'>\n"
        << "<polygon fill='" << colour << "' fill-opacity='0.18' stroke='none' points='"
        << frame.points(ring(c.left, c.right)) << "'/>\n"
        << "<polyline stroke-width='0.6' points='" << frame.points(c.left.points()) << "'/>\n"
        << "<polyline stroke-width='0.6' points='" << frame.points(c.right.points()) << "'/>\n"
        << "<polyline stroke-width='0.35' stroke-dasharray='2,1.5' points='"
        << frame.points(c.reference.points()) << "'/>\n</g>\n";
  }
  if (options.rules != nullptr) {
    addLegend(legend, {"#ff8c00", "conflict: yields here"});
    addLegend(legend, {"#d02090", "conflict: by traffic light"});
    addLegend(legend, {"#ffd400", "conflict: priority unknown"});
    addLegend(legend, {"#ffe94d", "crosswalk crossing"});
    addLegend(legend, {"#e01010", "stop line: traffic light", true});
    addLegend(legend, {"#1060e0", "stop line: yield", true});
    addLegend(legend, {"#101010", "stop line: stop", true});
  }
  if (!options.boxes.empty()) addLegend(legend, {"#e03030", "objects"});
  if (!options.egoBoxes.empty()) addLegend(legend, {"#20b040", "ego"});
  if (!options.markers.empty()) addLegend(legend, {"#20a020", "start"});
  if (options.markers.size() > 1) addLegend(legend, {"#d02020", "goal"});
  if (!options.boxes.empty()) {
    out << "<g id='boxes' fill='#e03030' fill-opacity='0.8' stroke='#700000' stroke-width='0.15'>\n";
    for (const OrientedBox& b : options.boxes) {
      const auto c = b.corners();
      out << "<polygon points='" << frame.points({c.begin(), c.end()}) << "'/>\n";
    }
    out << "</g>\n";
  }
  if (!options.egoBoxes.empty()) {
    out << "<g id='ego' fill='#20b040' fill-opacity='0.9' stroke='#004010' stroke-width='0.15'>\n";
    for (const OrientedBox& b : options.egoBoxes) {
      const auto c = b.corners();
      out << "<polygon points='" << frame.points({c.begin(), c.end()}) << "'/>\n";
    }
    out << "</g>\n";
  }
  for (std::size_t i = 0; i < options.markers.size(); ++i) {
    const Point2& p = options.markers[i];
    out << "<circle cx='" << number(p.x - frame.box.min.x) << "' cy='" << number(frame.box.max.y - p.y)
        << "' r='" << number(6.0 / scale) << "' fill='" << (i == 0 ? "#20a020" : "#d02020")
        << "' stroke='#000' stroke-width='" << number(1.0 / scale) << "'/>\n";
  }
  for (const SvgPolyline& line : options.polylines) {
    if (line.points.size() < 2) continue;
    out << "<polyline points='" << frame.points(line.points) << "' fill='none' stroke='" << line.colour
        << "' stroke-width='" << number(line.widthPixels / scale) << "' stroke-linejoin='round'";
    if (line.dashed) out << " stroke-dasharray='" << number(6.0 / scale) << "," << number(4.0 / scale) << "'";
    out << ">";
    if (!line.label.empty()) out << "<title>" << line.label << "</title>";
    out << "</polyline>\n";
  }
  out << "</g>\n";
  writeLegendAndScale(out, legend, w, h, scale);
  out << "</svg>\n";
}

}  // namespace arbiter::geometry
