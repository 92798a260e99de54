// Maps and geometry from Python: Lanelet2 and CommonRoad loading, lanelets with their bounds as
// NumPy arrays, routes, corridors and collision checks. Every object that points into a map
// keeps that map alive.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/routing.hpp"
#include "common.hpp"

namespace arbiter::python {

namespace geo = arbiter::geometry;

py::object mapLoadErrorType();

namespace {

using Array = py::array_t<double>;

Array pointsArray(const std::vector<geo::Point2>& points) {
  Array out({static_cast<py::ssize_t>(points.size()), py::ssize_t{2}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) {
    a(static_cast<py::ssize_t>(i), 0) = points[i].x;
    a(static_cast<py::ssize_t>(i), 1) = points[i].y;
  }
  return out;
}
Array polylineArray(const geo::Polyline& p) { return pointsArray(p.points()); }

py::dict issueDict(const geo::LoadIssue& issue) {
  py::dict d;
  d["severity"] = issue.severity == geo::LoadIssue::Severity::Error ? "error" : "warning";
  d["file"] = issue.file;
  d["element"] = issue.element;
  d["id"] = issue.id ? py::object(py::int_(*issue.id)) : py::object(py::none());
  d["message"] = issue.message;
  d["text"] = issue.describe();
  return d;
}

struct PyMap {
  std::shared_ptr<const geo::LoadedMap> loaded;
  std::shared_ptr<const geo::RoutingGraph> routing;  // made on first use
  double laneChangeCost = -1.0;

  const geo::LaneletMap& map() const { return loaded->map(); }
  const geo::RoutingGraph& router(double laneChange) {
    if (!routing || laneChangeCost != laneChange) {
      routing = std::make_shared<const geo::RoutingGraph>(map(), geo::RoutingCosts{laneChange});
      laneChangeCost = laneChange;
    }
    return *routing;
  }
};

struct PyLanelet {
  std::shared_ptr<const geo::LoadedMap> owner;
  const geo::Lanelet* lanelet;
};

struct PyRoute {
  std::shared_ptr<const geo::LoadedMap> owner;
  geo::Route route;
};

struct PyCorridor {
  std::shared_ptr<const geo::LoadedMap> owner;
  geo::Corridor corridor;
};

// A lanelet given from Python: an id (its stored direction) or (id, inverted).
geo::LaneletRef refOf(const py::handle& h) {
  if (py::isinstance<py::tuple>(h)) {
    const auto t = h.cast<py::tuple>();
    return geo::LaneletRef{t[0].cast<geo::Id>(), t[1].cast<bool>()};
  }
  if (py::isinstance<PyLanelet>(h)) return geo::LaneletRef{h.cast<const PyLanelet&>().lanelet->id, false};
  return geo::LaneletRef{h.cast<geo::Id>(), false};
}

py::object refObject(const geo::LaneletRef& r) {
  if (!r.inverted) return py::int_(r.id);
  return py::make_tuple(r.id, true);
}

std::string maneuverName(geo::Maneuver m) {
  switch (m) {
    case geo::Maneuver::Follow: return "follow";
    case geo::Maneuver::LaneChangeLeft: return "lane_change_left";
    case geo::Maneuver::LaneChangeRight: return "lane_change_right";
  }
  return "?";
}

const geo::DirectedLanelet& directedOrRaise(const PyMap& m, const geo::LaneletRef& r) {
  const auto* d = m.map().directed(r);
  if (!d) {
    throw py::key_error("map " + m.map().source() + ": no drivable lanelet " + std::to_string(r.id) +
                        (r.inverted ? " (inverted)" : ""));
  }
  return *d;
}

geo::CorridorOptions corridorOptions(double maxLength, const py::object& from, double behind) {
  geo::CorridorOptions o;
  o.maxLength = maxLength;
  o.behind = behind;
  if (!from.is_none()) {
    const auto xy = from.cast<std::vector<double>>();
    if (xy.size() != 2) throw py::value_error("`start_at` must be a point (x, y)");
    o.from = geo::Point2{xy[0], xy[1]};
  }
  return o;
}

std::vector<geo::TimedPose> trajectoryOf(const Array& a) {
  const auto r = a.unchecked<2>();
  if (r.shape(1) != 4 && r.shape(1) != 5) {
    throw py::value_error("a trajectory is an N x 4 array of (t, x, y, yaw), or N x 5 with the speed");
  }
  std::vector<geo::TimedPose> out;
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    out.push_back(geo::TimedPose{r(i, 0), geo::Pose2{geo::Point2{r(i, 1), r(i, 2)}, r(i, 3)}, r.shape(1) == 5 ? r(i, 4) : 0.0});
  }
  return out;
}

Array trajectoryArray(const std::vector<geo::TimedPose>& poses) {
  Array out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{5}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    a(k, 0) = poses[i].t;
    a(k, 1) = poses[i].pose.position.x;
    a(k, 2) = poses[i].pose.position.y;
    a(k, 3) = poses[i].pose.yaw;
    a(k, 4) = poses[i].speed;
  }
  return out;
}

}  // namespace

void bindMaps(py::module_& m) {
  py::class_<geo::PredictedObject>(m, "PredictedObject", R"(An object with a predicted (or recorded) trajectory, for collision checks.

`trajectory`: an N x 4 array of (t, x, y, yaw), or N x 5 with the speed (m/s).)")
      .def(py::init([](geo::Id id, double length, double width, const Array& trajectory) {
             return geo::PredictedObject{id, length, width, trajectoryOf(trajectory)};
           }),
           py::arg("id"), py::arg("length"), py::arg("width"), py::arg("trajectory"))
      .def_readonly("id", &geo::PredictedObject::id)
      .def_readonly("length", &geo::PredictedObject::length)
      .def_readonly("width", &geo::PredictedObject::width)
      .def_property_readonly("trajectory", [](const geo::PredictedObject& o) { return trajectoryArray(o.prediction); });

  py::class_<PyLanelet>(m, "Lanelet", "One lanelet of a map, bounds oriented along it (NumPy arrays of shape N x 2, metres).")
      .def_property_readonly("id", [](const PyLanelet& l) { return l.lanelet->id; })
      .def_property_readonly("subtype", [](const PyLanelet& l) { return l.lanelet->subtype; })
      .def_property_readonly("one_way", [](const PyLanelet& l) { return l.lanelet->oneWay; })
      .def_property_readonly("vehicle_access", [](const PyLanelet& l) { return l.lanelet->vehicleAccess; })
      .def_property_readonly("speed_limit", [](const PyLanelet& l) { return l.lanelet->speedLimit; }, "m/s")
      .def_property_readonly("left", [](const PyLanelet& l) { return polylineArray(l.lanelet->left); })
      .def_property_readonly("right", [](const PyLanelet& l) { return polylineArray(l.lanelet->right); })
      .def_property_readonly("centre", [](const PyLanelet& l) { return polylineArray(l.lanelet->centre); })
      .def_property_readonly("length", [](const PyLanelet& l) { return l.lanelet->centre.length(); }, "of the centre line, m")
      .def_property_readonly("attributes", [](const PyLanelet& l) { return l.lanelet->attributes; })
      .def("__repr__", [](const PyLanelet& l) {
        return "<arbiter.Lanelet " + std::to_string(l.lanelet->id) + " " + l.lanelet->subtype + ">";
      });

  py::class_<PyRoute>(m, "Route", "A shortest route over the routing graph (lane changes cost extra).")
      .def_property_readonly("path", [](const PyRoute& r) {
        py::list out;
        for (const auto& s : r.route.path()) out.append(py::make_tuple(refObject(s.lanelet), maneuverName(s.via)));
        return out;
      }, "(lanelet, how it was entered) per step: 'follow', 'lane_change_left' or 'lane_change_right'.")
      .def_property_readonly("lanelets", [](const PyRoute& r) {
        py::list out;
        for (const auto& s : r.route.path()) out.append(refObject(s.lanelet));
        return out;
      }, "The lanelets of the path, in driving order.")
      .def_property_readonly("length", [](const PyRoute& r) { return r.route.length(); })
      .def_property_readonly("lane_changes", [](const PyRoute& r) { return r.route.laneChanges(); })
      .def("lane_changes_needed", [](const PyRoute& r, const py::object& lanelet) -> py::object {
        const auto n = r.route.laneChangesNeeded(refOf(lanelet));
        return n ? py::object(py::int_(*n)) : py::object(py::none());
      }, py::arg("lanelet"), "Lane changes still needed from this lanelet to the goal (None: not on the route).")
      .def("__len__", [](const PyRoute& r) { return r.route.path().size(); });

  py::class_<PyCorridor>(m, "Corridor", "A drivable corridor: bounds and reference line as N x 2 NumPy arrays.")
      .def_property_readonly("kind", [](const PyCorridor& c) {
        switch (c.corridor.kind) {
          case geo::Corridor::Kind::FollowLane: return "follow_lane";
          case geo::Corridor::Kind::LaneChangeLeft: return "lane_change_left";
          case geo::Corridor::Kind::LaneChangeRight: return "lane_change_right";
        }
        return "?";
      })
      .def_property_readonly("left", [](const PyCorridor& c) { return polylineArray(c.corridor.left); })
      .def_property_readonly("right", [](const PyCorridor& c) { return polylineArray(c.corridor.right); })
      .def_property_readonly("reference", [](const PyCorridor& c) { return polylineArray(c.corridor.reference); })
      .def_property_readonly("outline", [](const PyCorridor& c) { return pointsArray(c.corridor.outline()); })
      .def_property_readonly("speed_limits", [](const PyCorridor& c) {
        return Array(static_cast<py::ssize_t>(c.corridor.speedLimits.size()), c.corridor.speedLimits.data());
      }, "m/s at each vertex of the reference line")
      .def_property_readonly("length", [](const PyCorridor& c) { return c.corridor.length(); })
      .def_property_readonly("lane_changes_needed", [](const PyCorridor& c) { return c.corridor.laneChangesNeeded; })
      .def_property_readonly("lanelets", [](const PyCorridor& c) {
        py::list out;
        for (const auto& r : c.corridor.lanelets) out.append(refObject(r));
        return out;
      })
      .def_property_readonly("target_lanelets", [](const PyCorridor& c) {
        py::list out;
        for (const auto& r : c.corridor.targetLanelets) out.append(refObject(r));
        return out;
      });

  py::class_<PyMap>(m, "Map", R"(A lanelet map loaded from a Lanelet2 OSM file or a CommonRoad scenario.)")
      .def_property_readonly("format", [](const PyMap& mp) { return mp.map().format(); })
      .def_property_readonly("source", [](const PyMap& mp) { return mp.map().source(); })
      .def_property_readonly("lanelets", [](const PyMap& mp) {
        py::list out;
        for (const auto& l : mp.map().lanelets()) out.append(PyLanelet{mp.loaded, &l});
        return out;
      })
      .def("lanelet", [](const PyMap& mp, geo::Id id) {
        const auto* l = mp.map().lanelet(id);
        if (!l) throw py::key_error("map " + mp.map().source() + " has no lanelet " + std::to_string(id));
        return PyLanelet{mp.loaded, l};
      }, py::arg("id"))
      .def_property_readonly("bounds", [](const PyMap& mp) {
        const auto b = mp.map().bounds();
        return pointsArray({b.min, b.max});
      }, "[[min x, min y], [max x, max y]], metres")
      .def_property_readonly("issues", [](const PyMap& mp) {
        py::list out;
        for (const auto& i : mp.loaded->issues) out.append(issueDict(i));
        return out;
      }, "Warnings of the loader (and the elements left out when not strict).")
      .def_property_readonly("projection", [](const PyMap& mp) -> py::object {
        if (!mp.loaded->projection) return py::none();
        return py::str(mp.loaded->projection->describe());
      })
      .def("summary", [](const PyMap& mp) {
        const auto s = geo::summarize(*mp.loaded);
        py::dict d;
        d["format"] = s.format;
        d["points"] = s.points;
        d["line_strings"] = s.lineStrings;
        d["lanelets"] = s.lanelets;
        d["lanelets_by_subtype"] = s.laneletsBySubtype;
        d["areas"] = s.areas;
        d["regulatory_elements"] = s.regulatoryElements;
        d["dynamic_obstacles"] = s.dynamicObstacles ? py::object(py::int_(*s.dynamicObstacles)) : py::object(py::none());
        d["static_obstacles"] = s.staticObstacles ? py::object(py::int_(*s.staticObstacles)) : py::object(py::none());
        d["planning_problems"] = s.planningProblems ? py::object(py::int_(*s.planningProblems)) : py::object(py::none());
        d["time_step"] = s.timeStep ? py::object(py::float_(*s.timeStep)) : py::object(py::none());
        return d;
      }, "The counts `arbiter map info` prints.")
      .def("successors", [](const PyMap& mp, const py::object& lanelet) {
        py::list out;
        for (const auto& r : directedOrRaise(mp, refOf(lanelet)).successors) out.append(refObject(r));
        return out;
      }, py::arg("lanelet"))
      .def("neighbours", [](const PyMap& mp, const py::object& lanelet) {
        const auto& d = directedOrRaise(mp, refOf(lanelet));
        const auto side = [](const std::optional<geo::Neighbour>& n) -> py::object {
          if (!n) return py::none();
          py::dict out;
          out["lanelet"] = refObject(n->lanelet);
          out["same_direction"] = n->sameDirection;
          out["lane_change_allowed"] = n->laneChangeAllowed;
          return out;
        };
        py::dict out;
        out["left"] = side(d.leftNeighbour);
        out["right"] = side(d.rightNeighbour);
        return out;
      }, py::arg("lanelet"), "The left and right neighbours, and whether a lane change to them is allowed.")
      .def("route", [](PyMap& mp, const py::object& from, const py::object& to, double laneChangeCost) -> py::object {
        const auto& router = mp.router(laneChangeCost);
        const auto route = router.route(refOf(from), refOf(to));
        if (!route) return py::none();
        return py::cast(PyRoute{mp.loaded, *route});
      }, py::arg("start"), py::arg("goal"), py::arg("lane_change_cost") = 30.0,
        "The shortest route from lanelet `start` to `goal` (ids, or (id, inverted)); None if there is none.")
      .def("corridor", [](const PyMap& mp, const PyRoute& route, const py::object& ego, const std::string& kind,
                          double cutAfter, double maxLength, const py::object& startAt, double behind) -> py::object {
        const auto options = corridorOptions(maxLength, startAt, behind);
        std::optional<geo::Corridor> c;
        if (kind == "follow_lane") {
          c = geo::followLaneCorridor(mp.map(), route.route, refOf(ego), options);
        } else if (kind == "lane_change_left" || kind == "lane_change_right") {
          c = geo::laneChangeCorridor(mp.map(), route.route, refOf(ego),
                                      kind == "lane_change_left" ? geo::Side::Left : geo::Side::Right, cutAfter, options);
        } else {
          throw py::value_error("unknown corridor kind '" + kind + "' (expected follow_lane, lane_change_left or lane_change_right)");
        }
        if (!c) return py::none();
        return py::cast(PyCorridor{mp.loaded, std::move(*c)});
      }, py::arg("route"), py::arg("ego"), py::arg("kind") = "follow_lane", py::arg("cut_after") = 30.0,
        py::arg("max_length") = 500.0, py::arg("start_at") = py::none(), py::arg("behind") = 10.0,
        "The corridor of a maneuver from lanelet `ego` along `route`; None where the maneuver is impossible.")
      .def("obstacles", [](const PyMap& mp) {
        std::vector<geo::PredictedObject> out;
        if (mp.loaded->scenario) {
          for (const auto& o : mp.loaded->scenario->obstacles) out.push_back(geo::toPredictedObject(o, mp.loaded->scenario->timeStep));
        }
        return out;
      }, "A CommonRoad scenario's obstacles with their recorded trajectories (empty for Lanelet2 maps).")
      .def("__repr__", [](const PyMap& mp) {
        return "<arbiter.Map " + mp.map().source() + " (" + mp.map().format() + "), " +
               std::to_string(mp.map().lanelets().size()) + " lanelets>";
      });

  m.def("load_map", [](const py::object& path, bool strict, const py::object& origin, const std::string& projection) {
        geo::LoadOptions options;
        options.strict = strict;
        if (!origin.is_none()) {
          const auto latLon = origin.cast<std::vector<double>>();
          if (latLon.size() != 2) throw py::value_error("`origin` is (lat, lon) in degrees");
          options.origin = geo::GeoPoint{latLon[0], latLon[1]};
        }
        if (projection == "auto") options.projection = geo::ProjectionKind::Auto;
        else if (projection == "utm") options.projection = geo::ProjectionKind::Utm;
        else if (projection == "tm") options.projection = geo::ProjectionKind::TransverseMercator;
        else throw py::value_error("unknown projection '" + projection + "' (expected auto, utm or tm)");
        const std::string file = py::str(py::module_::import("os").attr("fspath")(path));
        try {
          return PyMap{std::make_shared<const geo::LoadedMap>(geo::loadMap(file, options)), nullptr, -1.0};
        } catch (const geo::MapLoadError& e) {
          py::list issues;
          for (const auto& i : e.issues()) issues.append(issueDict(i));
          py::object error = mapLoadErrorType()(py::str(e.what()));
          error.attr("issues") = issues;
          PyErr_SetObject(mapLoadErrorType().ptr(), error.ptr());
          throw py::error_already_set();
        }
      }, py::arg("path"), py::kw_only(), py::arg("strict") = true, py::arg("origin") = py::none(),
        py::arg("projection") = "auto",
        "Loads a Lanelet2 OSM file or a CommonRoad scenario (told apart by the root element).\n"
        "`origin`: (lat, lon) of the projection (Lanelet2; default: the file's suggested origin).\n"
        "Raises arbiter.MapLoadError (with .issues) naming the file, the element and what is wrong;\n"
        "with strict=False broken elements are left out and listed in Map.issues.");

  m.def("check_collision", [](const Array& egoTrajectory, const std::vector<geo::PredictedObject>& objects, double length,
                              double width, double distanceLimit) {
        const auto ego = trajectoryOf(egoTrajectory);
        const geo::CollisionChecker checker(geo::CollisionOptions{distanceLimit, true});
        const auto r = checker.check(geo::VehicleShape{length, width}, ego, objects);
        py::dict d;
        d["collision"] = r.collision;
        d["first_collision_time"] = r.firstCollisionTime ? py::object(py::float_(*r.firstCollisionTime)) : py::object(py::none());
        d["first_collision_object"] = r.firstCollisionObject ? py::object(py::int_(*r.firstCollisionObject)) : py::object(py::none());
        d["penetration_depth"] = r.penetrationDepth;
        d["min_distance"] = r.minDistance;
        d["min_distance_time"] = r.minDistanceTime ? py::object(py::float_(*r.minDistanceTime)) : py::object(py::none());
        d["min_distance_object"] = r.minDistanceObject ? py::object(py::int_(*r.minDistanceObject)) : py::object(py::none());
        return d;
      }, py::arg("ego_trajectory"), py::arg("objects"), py::kw_only(), py::arg("length") = 4.8, py::arg("width") = 1.9,
        py::arg("distance_limit") = 50.0,
        "Checks an ego trajectory (N x 4 array of t, x, y, yaw) against predicted objects (FCL):\n"
        "whether and when it first collides, the penetration depth and the closest approach.");
}

}  // namespace arbiter::python
