// The embedded town: layout, routes and the data the experiment needs (town.hpp).

#include "arbiter/simulation/town.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>

#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/osm.hpp"
#include "town_builder.hpp"

namespace arbiter::simulation {

namespace {

using namespace detail;
constexpr double kPi = std::numbers::pi;

// The grid: north-south streets (columns) and east-west streets (rows).
enum Col { V = 0, W, K1, B, K3, E, kCols };
enum Row { A = 0, C, D, kRows };
constexpr std::array<double, kCols> kX{-370.0, 0.0, 370.0, 740.0, 1110.0, 1480.0};
constexpr std::array<double, kRows> kY{0.0, 360.0, 680.0};
constexpr std::array<const char*, kCols> kColName{"V", "W", "K1", "B", "K3", "E"};
constexpr std::array<const char*, kRows> kRowName{"A", "C", "D"};
constexpr double kMargin = 8.0;            // junction box beyond the crossing road's kerb
constexpr double kRoundaboutArm = 36.0;    // arm ends from the roundabout's centre
constexpr double kHighwayY = 1000.0;       // centre of the highway's median
constexpr double kHighwayLane = 3.75;

struct StreetClass {
  int lanes;
  double width;
  int speedKmh;
};
// Arterials: A, D (2 lanes, 50), B (2 lanes, 60), W (3 lanes, 50), V, E (2 lanes, 50);
// side streets C, K1, K3 (one lane, 30).
StreetClass colClass(int c) {
  switch (c) {
    case V: return {2, 3.5, 50};
    case W: return {3, 3.5, 50};
    case B: return {2, 3.5, 60};
    case E: return {2, 3.5, 50};
    default: return {1, 3.25, 30};
  }
}
StreetClass rowClass(int r) { return r == C ? StreetClass{1, 3.25, 30} : StreetClass{2, 3.5, 50}; }
double halfWidth(const StreetClass& s) { return s.lanes * s.width; }

class TownBuilder {
 public:
  Town build() {
    buildGridRoads();
    buildHighway();
    buildJunctions();
    layRoundabout();
    buildLots();
    buildRoutes();
    info_.speedLimitsKmh = {30, 50, 60, 100};
    Town town;
    town.osm = doc_.xml(*townProjector(), "arbiter town generator");
    town.info = std::move(info_);
    return town;
  }

 private:
  // Box edge of junction (c, r) towards an arm: the crossing street's kerb plus the margin.
  static double edgeEast(int c) { return halfWidth(colClass(c)) + kMargin; }
  static double edgeWest(int c) { return halfWidth(colClass(c)) + kMargin; }
  static double edgeNorth(int r) { return halfWidth(rowClass(r)) + kMargin; }
  static double edgeSouth(int r) { return halfWidth(rowClass(r)) + kMargin; }

  Road& addRoad(const std::string& key, const RoadSpec& spec) {
    auto [it, inserted] = roads_.emplace(key, buildRoad(doc_, spec));
    if (!inserted) throw std::logic_error("town: road " + key + " built twice");
    return it->second;
  }
  const Road& road(const std::string& key) const { return roads_.at(key); }

  static std::string rowKey(int r, int c) { return std::string(kRowName[r]) + ":" + kColName[c] + "-" + kColName[c + 1]; }
  static std::string colKey(int c, int r) { return std::string(kColName[c]) + ":" + kRowName[r] + "-" + kRowName[r + 1]; }

  void buildGridRoads() {
    // Rows west to east: forward lanes drive east (south side), backward west (north side).
    for (int r = 0; r < kRows; ++r) {
      const StreetClass s = rowClass(r);
      for (int c = 0; c + 1 < kCols; ++c) {
        RoadSpec spec;
        spec.name = rowKey(r, c);
        const double x0 = kX[c] + edgeEast(c);
        double x1 = kX[c + 1] - edgeWest(c + 1);
        if (r == C && c + 1 == E) x1 = kX[E] - kRoundaboutArm;
        spec.reference = {{x0, kY[r]}, {x1, kY[r]}};
        spec.forward = spec.backward = s.lanes;
        spec.width = s.width;
        spec.speedKmh = s.speedKmh;
        spec.centreSubtype = s.lanes == 1 ? "dashed" : "solid";
        if (r == A && c == K1) {
          // P1, the experiment's lot, north of A: its edge is the westbound lane's kerb.
          spec.frontages.push_back({false, kP1West - x0, kP1East - x0});
        }
        if (r == D && c == K1) spec.frontages.push_back({true, 470.0 - x0, 550.0 - x0});  // P2, south of D
        addRoad(spec.name, spec);
      }
    }
    // Columns south to north: forward lanes drive north (east side), backward south (west side).
    for (int c = 0; c < kCols; ++c) {
      const StreetClass s = colClass(c);
      for (int r = 0; r + 1 < kRows; ++r) {
        RoadSpec spec;
        spec.name = colKey(c, r);
        double y0 = kY[r] + edgeNorth(r);
        double y1 = kY[r + 1] - edgeSouth(r + 1);
        if (c == E && r == A) y1 = kY[C] - kRoundaboutArm;
        if (c == E && r == C) y0 = kY[C] + kRoundaboutArm;
        spec.reference = {{kX[c], y0}, {kX[c], y1}};
        spec.forward = spec.backward = s.lanes;
        spec.width = s.width;
        spec.speedKmh = s.speedKmh;
        spec.centreSubtype = s.lanes == 1 ? "dashed" : "solid";
        if (c == V && r == A) spec.frontages.push_back({false, 120.0 - y0, 200.0 - y0});  // P3, west of V
        if (c == B && r == A) pointESpec(spec, y1 - y0);
        addRoad(spec.name, spec);
      }
    }
  }

  // P1, the experiment's lot, north of A between K1 and B: x in [520, 600]. Its edge is the
  // westbound lane's kerb; the route's goal lanelet ends at its east edge.
  static constexpr double kP1West = 520.0;
  static constexpr double kP1East = 600.0;

  // Point E (PAPER.md): B southbound between C and A, two lanes. The ego, which turned left from
  // C onto lane 1 (the left one), may change lanes only on one dashed stretch; the route turns
  // right onto A from lane 0 and ends beside P1. E lies kEAt into that stretch, which ends
  // kFollowLaneAhead after E: FollowEgoLane's corridor (it ends at the last lanelet from which
  // the needed change is possible) reaches 74 m ahead. Lane 0 from the stretch's start, through
  // the right turn and along A to the route's goal, is kEAt + kChangeLaneRightAhead long:
  // ChangeLaneRight's corridor (on lane 0, no change needed) ends at the goal, 243 m ahead.
  // Before the stretch the lanes are separated by a solid line, so E is where ChangeLaneRight
  // first becomes applicable.
  static constexpr double kEAt = 1.0;
  static constexpr double kFollowLaneAhead = PointE{}.followLaneLength;         // 74 m
  static constexpr double kChangeLaneRightAhead = PointE{}.changeLaneRightLength;  // 243 m

  struct PointELayout {
    double dashStart = 0.0;  ///< southbound driving distance on B where the dashed stretch starts
    double dashEnd = 0.0;
    double turn = 0.0;       ///< length of the right turn's centre line
    double afterTurn = 0.0;  ///< A westbound from the junction to the goal's end
  };
  /// The stretch from the geometry: B's road of `length` m between A and C, the right turn as
  /// buildJunction lays it (connectPath between the lane ends), A up to P1's east edge.
  static PointELayout pointELayout(double length) {
    const StreetClass b = colClass(B), a = rowClass(A);
    const Pose from{{kX[B] - (b.lanes - 0.5) * b.width, kY[A] + edgeNorth(A)}, -kPi / 2};
    const Pose to{{kX[B] - edgeWest(B), kY[A] + (a.lanes - 0.5) * a.width}, kPi};
    PointELayout e;
    e.turn = connectPath(from, to).length();
    e.afterTurn = to.p.x - kP1East;
    e.dashStart = length - (kEAt + kChangeLaneRightAhead - e.afterTurn - e.turn);
    e.dashEnd = e.dashStart + kEAt + kFollowLaneAhead;
    // Room for the solid line after the left turn and before the right turn's stop line.
    if (e.dashStart < 10.0 || length - e.dashEnd < 20.0) {
      throw std::logic_error("town: point E does not fit on B (dashed stretch " + std::to_string(e.dashStart) +
                             " to " + std::to_string(e.dashEnd) + " m of " + std::to_string(length) + " m)");
    }
    return e;
  }
  static void pointESpec(RoadSpec& spec, double length) {
    const PointELayout e = pointELayout(length);
    spec.marking = [e](bool forward, int, double u0, double u1, double L) {
      if (forward) return (u0 >= 10.0 - 1e-6 && u1 <= L - 30.0 + 1e-6) ? Marking::Dashed : Marking::Solid;
      return (u0 >= e.dashStart - 1e-6 && u1 <= e.dashEnd + 1e-6) ? Marking::Dashed : Marking::Solid;
    };
    spec.stations = {10.0, length - 30.0, length - e.dashStart, length - e.dashEnd};
  }

  /// A one-way road of lanes kHighwayLane wide: a highway carriageway (100 km/h, edge lines,
  /// dashed between lanes) or an urban ramp road (50 km/h, kerbs).
  static RoadSpec oneWay(const std::string& name, Point2 a, Point2 b, int lanes, bool highway) {
    RoadSpec spec;
    spec.name = name;
    spec.reference = {a, b};
    spec.forward = lanes;
    spec.backward = 0;
    spec.width = kHighwayLane;
    if (highway) {
      spec.speedKmh = 100;
      spec.subtype = "highway";
      spec.location = "nonurban";
      spec.centreType = spec.outerType = "line_thick";
      spec.centreSubtype = spec.outerSubtype = "solid";
      spec.marking = [](bool, int, double, double, double) { return Marking::Dashed; };
    } else {
      spec.speedKmh = 50;
      spec.centreType = "curbstone";
      spec.centreSubtype = "high";
    }
    return spec;
  }

  void buildHighway() {
    // V's extension north of D leads to the on-ramp; E's extension comes from the exit ramp.
    const double rampRadius = 100.0;
    const double accelY = kHighwayY - 2.0 - 2.5 * kHighwayLane;  // centre of the acceleration lane
    const double rampLaneX = kX[V] + 2.0;                        // centre of V's extension lane
    const double exitLaneX = kX[E] - 1.75;
    const double half = kHighwayLane / 2;
    addRoad("V-ext", oneWay("V-ext", {rampLaneX - half, kY[D] + edgeNorth(D)}, {rampLaneX - half, accelY - rampRadius}, 1, false));
    addRoad("E-ext", oneWay("E-ext", {exitLaneX + half, accelY - rampRadius}, {exitLaneX + half, kY[D] + edgeNorth(D)}, 1, false));
    const double accelStart = rampLaneX + rampRadius;
    const double accelEnd = accelStart + 200.0;
    const double exitArcStart = exitLaneX - rampRadius;
    const double decelStart = exitArcStart - 150.0;
    const double west = -600.0, east = 1800.0;
    // The eastbound carriageway in pieces: two lanes, three along the acceleration lane (its
    // rightmost, ramp=on, ending where it must have merged), two, three along the deceleration
    // lane (ramp=off), two. Each piece starts at the previous one's end nodes.
    auto carriageway = [&](const std::string& name, double x0, double x1, int lanes, std::vector<Id> startNodes,
                           const char* ramp) -> Road& {
      RoadSpec spec = oneWay(name, {x0, kHighwayY - 2.0}, {x1, kHighwayY - 2.0}, lanes, true);
      spec.startNodes = std::move(startNodes);
      if (ramp != nullptr) {
        spec.laneTags = [ramp](bool, int lane) { return lane == 0 ? Tags{{"ramp", ramp}} : Tags{}; };
      }
      return addRoad(name, spec);
    };
    auto endNodes = [&](const Road& r, bool extraLane, double x) {
      std::vector<Id> n;
      for (int j = 0; j < 3; ++j) n.push_back(r.nodes[0][static_cast<std::size_t>(j)].back());
      if (extraLane) n.push_back(doc_.node({x, kHighwayY - 2.0 - 3 * kHighwayLane}));
      return n;
    };
    const Road& e1 = carriageway("HW-east:1", west, accelStart, 2, {}, nullptr);
    const Road& e2 = carriageway("HW-east:merge", accelStart, accelEnd, 3, endNodes(e1, true, accelStart), "on");
    const Road& e3 = carriageway("HW-east:2", accelEnd, decelStart, 2, endNodes(e2, false, 0.0), nullptr);
    const Road& e4 = carriageway("HW-east:exit", decelStart, exitArcStart, 3, endNodes(e3, true, decelStart), "off");
    carriageway("HW-east:3", exitArcStart, east, 2, endNodes(e4, false, 0.0), nullptr);
    addRoad("HW-west", oneWay("HW-west", {east, kHighwayY + 2.0}, {west, kHighwayY + 2.0}, 2, true));
    // The ramps' curves: subtype highway, tagged as ramps.
    Tags on = laneletTags("highway", "nonurban", 60);
    on.emplace_back("ramp", "on");
    const Id onArc = buildConnector(doc_, road("V-ext").endIn[0], e2.startOut[0], kPi / 2, 0.0, on, "guard_rail", "guard_rail");
    Tags off = laneletTags("highway", "nonurban", 60);
    off.emplace_back("ramp", "off");
    const Id offArc = buildConnector(doc_, e4.endIn[0], road("E-ext").startOut[0], 0.0, -kPi / 2, off, "guard_rail", "guard_rail");
    info_.onRamp = {onArc};
    for (const Id l : e2.lanelets[0][0]) info_.onRamp.push_back(l);
    for (const Id l : e4.lanelets[0][0]) info_.exitRamp.push_back(l);
    info_.exitRamp.push_back(offArc);
    info_.places["on-ramp curve"] = onArc;
    info_.places["exit-ramp curve"] = offArc;
    info_.places["highway east lane 0 at the merge"] = e2.lanelets[0][1].front();
  }

  Arm rowArm(int r, int c, bool east, int rank) const {
    // The row road east of the junction starts there; the one west of it ends there.
    if (east) return Arm{&road(rowKey(r, c)), true, rank};
    return Arm{&road(rowKey(r, c - 1)), false, rank};
  }
  Arm colArm(int c, int r, bool north, int rank) const {
    if (north) return Arm{&road(colKey(c, r)), true, rank};
    return Arm{&road(colKey(c, r - 1)), false, rank};
  }

  void addJunction(const std::string& key, JunctionSpec spec) {
    const Junction j = buildJunction(doc_, spec);
    if (j.arms >= 3) {
      TownIntersection t;
      t.name = j.name;
      t.centre = j.centre;
      t.arms = j.arms;
      t.signalized = j.signalized;
      t.rightOfWay = j.rightOfWay;
      t.trafficLights = j.trafficLights;
      t.crosswalks = j.crosswalks;
      for (const auto& m : j.movements) t.lanelets.push_back(m.lanelet);
      info_.intersections.push_back(std::move(t));
    }
    for (const Id cw : j.crosswalks) info_.crosswalks.push_back(cw);
    junctions_.emplace(key, j);
  }

  void buildJunctions() {
    for (int r = 0; r < kRows; ++r) {
      for (int c = 0; c < kCols; ++c) {
        if (r == C && c == E) continue;  // the roundabout
        JunctionSpec spec;
        spec.name = std::string(kColName[c]) + "/" + kRowName[r];
        spec.centre = {kX[c], kY[r]};
        // Ranks: the through street has right of way; at the side-street crossings on C, C does.
        const bool sideCrossing = r == C && (c == K1 || c == K3);
        const bool colThrough = (c == V || c == E) && r == D;  // V continues north, E comes from the exit
        int rowRank = 2, colRank = 1;
        if (r == C && !sideCrossing) {
          rowRank = 1;
          colRank = 2;
        }
        if (colThrough) {
          rowRank = 1;
          colRank = 2;
        }
        if (c > V) spec.arms.push_back(rowArm(r, c, false, rowRank));
        if (c < E) spec.arms.push_back(rowArm(r, c, true, rowRank));
        if (r > A) spec.arms.push_back(colArm(c, r, false, colRank));
        if (r < D) spec.arms.push_back(colArm(c, r, true, colRank));
        if (r == D && c == V) spec.arms.push_back(Arm{&road("V-ext"), true, colRank});
        if (r == D && c == E) spec.arms.push_back(Arm{&road("E-ext"), false, colRank});
        spec.signalized = (c == B && (r == A || r == C || r == D)) || (c == W && r == A);
        // Crosswalks: across the side street at signals and at K1/C, across the arterial at B/A.
        auto armIndex = [&](const Road* rd, bool atStart) {
          for (std::size_t i = 0; i < spec.arms.size(); ++i) {
            if (spec.arms[i].road == rd && spec.arms[i].atStart == atStart) return static_cast<int>(i);
          }
          return -1;
        };
        if (c == B && r == C) {
          spec.crosswalkArms = {armIndex(&road(rowKey(C, B - 1)), false), armIndex(&road(colKey(B, C)), true)};
        } else if (c == B && r == A) {
          spec.crosswalkArms = {armIndex(&road(colKey(B, A)), true), armIndex(&road(rowKey(A, B)), true)};
        } else if (c == W && r == A) {
          spec.crosswalkArms = {armIndex(&road(colKey(W, A)), true)};
        } else if (c == B && r == D) {
          spec.crosswalkArms = {armIndex(&road(colKey(B, C)), false)};
        } else if (c == K1 && r == C) {
          spec.crosswalkArms = {armIndex(&road(colKey(K1, C)), true)};
        }
        const std::string key = spec.name;
        addJunction(key, std::move(spec));
      }
    }
  }

  void layRoundabout() {
    RoundaboutSpec spec;
    spec.name = "E/C roundabout";
    spec.centre = {kX[E], kY[C]};
    spec.radius = 20.0;
    spec.laneWidth = 6.0;
    spec.arms = {Arm{&road(colKey(E, C)), true, 1}, Arm{&road(rowKey(C, K3)), false, 1}, Arm{&road(colKey(E, A)), false, 1}};
    roundabout_ = buildRoundabout(doc_, spec);
    info_.roundabout = roundabout_.ring;
    info_.roundaboutRightOfWay = roundabout_.rightOfWay;
  }

  void buildLots() {
    auto lot = [&](const std::string& name, const Road::FrontageWay& f, Point2 depth, Pose2 spot) {
      const Point2 a = doc_.position(f.first), b = doc_.position(f.last);
      const Id c = doc_.node(b + depth);
      const Id d = doc_.node(a + depth);
      const Id rest = doc_.way({f.last, c, d, f.first}, {{"type", "curbstone"}, {"subtype", "low"}});
      const Id area = doc_.relation({{OsmMember::Type::Way, f.way, "outer"}, {OsmMember::Type::Way, rest, "outer"}},
                                    {{"type", "multipolygon"}, {"subtype", "parking"}, {"name", name}});
      info_.parkingAreas.push_back(area);
      info_.parkingSpots.push_back({name, area, spot});
    };
    lot("P1", road(rowKey(A, K1)).frontageWays.at(0), {0.0, 40.0}, Pose2{{kP1East - 25.0, 27.0}, kPi / 2});
    lot("P2", road(rowKey(D, K1)).frontageWays.at(0), {0.0, -40.0}, Pose2{{510.0, 650.0}, -kPi / 2});
    lot("P3", road(colKey(V, A)).frontageWays.at(0), {-40.0, 0.0}, Pose2{{-397.0, 160.0}, kPi});
  }

  const Junction& junction(int c, int r) const {
    return junctions_.at(std::string(kColName[c]) + "/" + kRowName[r]);
  }
  /// The connector at junction (c, r) from lane `lane` of road `from` (which meets the junction)
  /// into road `to`.
  Id turn(int c, int r, const std::string& from, const std::string& to, int lane) const {
    const Junction& j = junction(c, r);
    int a = -1, b = -1;
    for (std::size_t i = 0; i < j.armList.size(); ++i) {
      if (j.armList[i].road == &road(from)) a = static_cast<int>(i);
      if (j.armList[i].road == &road(to)) b = static_cast<int>(i);
    }
    const Id id = a >= 0 && b >= 0 ? j.movement(a, b, lane) : 0;
    if (id == 0) throw std::logic_error("town: no movement at " + j.name + " from " + from + " lane " + std::to_string(lane) + " to " + to);
    return id;
  }

  void buildRoutes() {
    const Road& aLot = road(rowKey(A, K1));  // A between K1 and B: the lot P1 lies north of it
    const double L = aLot.length;
    const double x0 = kX[K1] + edgeEast(K1);
    // Westbound driving distance u = L - s; the lot's edge is the westbound kerb at x in
    // [kP1West, kP1East].
    const double frontageU0 = L - (kP1East - x0);
    const Id start = aLot.laneletAt(false, 0, frontageU0 + 1.0);
    const Id goal = aLot.laneletAt(false, 0, frontageU0 - 1.0);
    info_.places["A west lane 0 at P1"] = start;
    info_.places["A west lane 0 before P1"] = goal;
    info_.places["A west lane 1 at P1"] = aLot.laneletAt(false, 1, frontageU0 + 1.0);

    const Id rightToW = turn(W, A, rowKey(A, W), colKey(W, A), 0);
    const Id leftToC2 = turn(W, C, colKey(W, A), rowKey(C, V), 2);
    const Id rightToV = turn(V, C, rowKey(C, V), colKey(V, C), 0);
    const Id rightToD = turn(V, D, colKey(V, C), rowKey(D, V), 0);
    const Id rightToE = turn(E, D, rowKey(D, K3), colKey(E, C), 0);
    const Id roundaboutExit = roundabout_.exits.at(2).at(0);
    const Id cornerToA = turn(E, A, colKey(E, A), rowKey(A, K3), 0);
    const Id rightToK3 = turn(K3, A, rowKey(A, K3), colKey(K3, A), 0);
    const Id leftToC = turn(K3, C, colKey(K3, A), rowKey(C, B), 0);
    const Id leftToB = turn(B, C, rowKey(C, B), colKey(B, A), 0);
    const Id rightToA = turn(B, A, colKey(B, A), rowKey(A, K1), 0);
    const Id straightToRamp = turn(V, D, colKey(V, C), "V-ext", 1);
    const Id fromExit = turn(E, D, "E-ext", colKey(E, C), 0);
    const Id exitCurve = info_.places.at("exit-ramp curve");

    const ParkingSpot p1 = info_.parkingSpots.at(0);
    TownRoute& x = info_.experiment;
    x.name = "experiment";
    x.via = {start, rightToW, leftToC2, rightToV, rightToD, rightToE, roundaboutExit, cornerToA, rightToK3, leftToC,
             leftToB, rightToA, goal};
    x.start = Pose2{{x0 + (L - frontageU0 - 5.0), 5.25}, kPi};
    x.parking = p1;
    x.description =
        "from the lot P1 on A westbound: right onto W (two lane changes to the left), left onto C, right onto V, "
        "right onto D, right onto E, through the roundabout, right onto A, right onto K3, left onto C, left onto B "
        "(point E: one lane change to the right), right onto A and into P1";
    TownRoute& f = info_.full;
    f.name = "full";
    f.via = {start, rightToW, leftToC2, rightToV, straightToRamp, exitCurve, fromExit, roundaboutExit, cornerToA,
             rightToK3, leftToC, leftToB, rightToA, goal};
    f.start = p1.pose;
    f.startsInLot = true;
    f.parking = p1;
    f.description =
        "the experiment's route, but from V straight on to the on-ramp, east on the highway and off at the exit onto "
        "E; it starts parked in P1 (LeaveGarage)";

    // Point E: B southbound, lane 1 (the left one), kEAt into the dashed stretch.
    const Road& b = road(colKey(B, A));
    const PointELayout layout = pointELayout(b.length);
    const double eAt = layout.dashStart + kEAt;
    for (const double u : {layout.dashStart, layout.dashEnd}) {
      // The stretch is whole lanelets (stations closer than 0.5 m would have been merged).
      const auto atStation = [&](double s) { return std::abs(b.length - u - s) < 1e-9; };
      if (std::none_of(b.stations.begin(), b.stations.end(), atStation)) {
        throw std::logic_error("town: point E's stretch does not start and end at stations of B");
      }
    }
    const StreetClass bClass = colClass(B);
    info_.pointE.lanelet = b.laneletAt(false, 1, eAt);
    info_.pointE.pose = Pose2{{kX[B] - 0.5 * bClass.width, b.reference.points.back().y - eAt}, -kPi / 2};
    info_.places["W north lane 0 after the right turn"] = road(colKey(W, A)).laneletAt(true, 0, 20.0);
    info_.places["D east lane 0 at P2"] = road(rowKey(D, K1)).laneletAt(true, 0, 510.0 - (kX[K1] + edgeEast(K1)));
    info_.places["B north lane 0"] = b.laneletAt(true, 0, 150.0);
    info_.places["B south lane 1 at E"] = info_.pointE.lanelet;
    info_.places["B south lane 0 at E"] = b.laneletAt(false, 0, eAt);
    // Where the scenarios happen (scenario.hpp): the first lanelets of those stretches.
    const Road& aWest = road(rowKey(A, W));
    info_.places["A west lane 0 W-K1"] = aWest.laneletAt(false, 0, 0.0);
    info_.places["A west lane 1 W-K1"] = aWest.laneletAt(false, 1, 0.0);
    const Road& hw = road("HW-east:2");
    info_.places["highway east right lane"] = hw.laneletAt(true, 0, 0.0);
    info_.places["highway east left lane"] = hw.laneletAt(true, 1, 0.0);
    const Road& eSouth = road(colKey(E, A));
    info_.places["E south lane 0 A-C"] = eSouth.laneletAt(false, 0, 0.0);
    info_.places["E south lane 1 A-C"] = eSouth.laneletAt(false, 1, 0.0);
  }

  OsmDocument doc_;
  std::map<std::string, Road> roads_;
  std::map<std::string, Junction> junctions_;
  Roundabout roundabout_;
  TownInfo info_;
};

}  // namespace

Id TownInfo::place(const std::string& name) const {
  const auto it = places.find(name);
  if (it == places.end()) throw std::out_of_range("town: no place named '" + name + "'");
  return it->second;
}

std::unique_ptr<geometry::Projector> townProjector() { return std::make_unique<geometry::UtmProjector>(kTownOrigin); }

Town generateTown() { return TownBuilder().build(); }

geometry::LaneletMap loadTown(const Town& town, const std::string& source) {
  std::vector<geometry::LoadIssue> issues;
  const auto file = geometry::osm::parseString(town.osm, source, issues);
  const auto projector = townProjector();
  return geometry::buildLanelet2Map(file, *projector, {}, std::move(issues)).map;
}

std::optional<geometry::Route> townRoute(const geometry::RoutingGraph& graph, const TownRoute& route) {
  std::vector<geometry::LaneletRef> waypoints;
  for (const Id id : route.via) waypoints.push_back({id, false});
  return graph.routeThrough(waypoints);
}

}  // namespace arbiter::simulation
