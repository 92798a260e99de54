// The real automated-driving graph from Python (behaviors/graphs.hpp): the paper's stacks of C++
// driving behaviors, with options written in Python inserted (for example a learned lane-change
// policy as an option of UrbanDriving whose commands come from the real lane-change planner),
// ticked on environments built from a map, verified like any graph.

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "arbiter/arbitration/print.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/verification/format.hpp"
#include "common.hpp"

namespace arbiter::python {

namespace beh = arbiter::behaviors;
namespace geo = arbiter::geometry;

namespace {

using DEnv = beh::Environment;
using DCmd = beh::Command;
using DNode = arb::Node<DEnv, DCmd>;
using DBehavior = arb::Behavior<DEnv, DCmd>;

// The environment of the running tick as the Python object the caller passed: Python behaviors
// receive that object (alive as long as Python holds it), never a reference into C++ memory.
const DEnv* gTickEnv = nullptr;
PyObject* gTickEnvObject = nullptr;

py::object envObject(const DEnv& env) {
  if (&env == gTickEnv && gTickEnvObject) return py::reinterpret_borrow<py::object>(gTickEnvObject);
  return py::cast(std::make_shared<DEnv>(env));  // a copy: safe to keep
}

struct TickScope {
  TickScope(const DEnv& env, const py::object& obj) {
    gTickEnv = &env;
    gTickEnvObject = obj.ptr();
  }
  ~TickScope() {
    gTickEnv = nullptr;
    gTickEnvObject = nullptr;
  }
  TickScope(const TickScope&) = delete;
  TickScope& operator=(const TickScope&) = delete;
};

std::shared_ptr<DBehavior> makePlanner(const std::string& kind, const std::string& name) {
  auto params = std::make_shared<const beh::Parameters>();
  auto memory = std::make_shared<beh::SharedMemory>();
  if (kind == "follow_lane") return std::make_shared<beh::FollowLane>(name, beh::RoadMode::Urban, params, memory);
  if (kind == "change_lane_left" || kind == "change_lane_right") {
    return std::make_shared<beh::ChangeLane>(name, kind == "change_lane_left" ? geo::Side::Left : geo::Side::Right,
                                             beh::RoadMode::Urban, beh::ChangeLane::Kind::Plain, params, memory);
  }
  throw py::value_error("unknown planner '" + kind + "' (expected follow_lane, change_lane_left or change_lane_right)");
}

bool conditionOf(const py::object& value, const std::string& name, const char* what) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  throw std::runtime_error(std::string(what) + "() of behavior '" + name + "' returned " +
                           std::string(py::str(py::type::handle_of(value).attr("__name__"))) + ", expected bool");
}

// A driving option written in Python. Its planner is a real C++ driving behavior of the same
// name: what Python does not override (commitment, command, ...) is the planner's, and the
// planner always hears gain and lose control, so its own bookkeeping stays right.
class PyDrivingOption final : public DBehavior {
 public:
  PyDrivingOption(std::string name, const std::string& planner, arb::Contracts contracts)
      : DBehavior(name, contracts), planner_(makePlanner(planner, name)) {}

  bool invocation(const DEnv& env, arb::Time now) override {
    if (auto fn = override("invocation")) return conditionOf(callPython(fn, envObject(env), now.count()), name(), "invocation");
    return planner_->invocation(env, now);
  }
  bool commitment(const DEnv& env, arb::Time now) override {
    if (auto fn = override("commitment")) return conditionOf(callPython(fn, envObject(env), now.count()), name(), "commitment");
    return planner_->commitment(env, now);
  }
  DCmd command(const DEnv& env, arb::Time now) override {
    if (auto fn = override("command")) {
      const py::object value = callPython(fn, envObject(env), now.count());
      if (!py::isinstance<DCmd>(value)) {
        throw std::runtime_error("command() of behavior '" + name() + "' returned " +
                                 std::string(py::str(py::type::handle_of(value).attr("__name__"))) +
                                 ", expected DrivingCommand (from self.plan(env, t))");
      }
      return value.cast<DCmd>();
    }
    return planner_->command(env, now);
  }
  void gainControl(const DEnv& env, arb::Time now) override {
    planner_->gainControl(env, now);
    if (auto fn = override("gain_control")) callPython(fn, envObject(env), now.count());
  }
  void loseControl(const DEnv& env, arb::Time now) override {
    planner_->loseControl(env, now);
    if (auto fn = override("lose_control")) callPython(fn, envObject(env), now.count());
  }

  DBehavior& planner() { return *planner_; }

 private:
  py::function override(const char* method) const {
    return py::get_override(static_cast<const PyDrivingOption*>(this), method);
  }
  std::shared_ptr<DBehavior> planner_;
};

const DEnv& envArg(const std::shared_ptr<DEnv>& env) {
  if (!env) throw py::value_error("no environment");
  return *env;
}

py::array_t<double> trajectoryArray(const arbiter::planners::Trajectory& t) {
  py::array_t<double> out({static_cast<py::ssize_t>(t.points.size()), py::ssize_t{5}});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    const auto k = static_cast<py::ssize_t>(i);
    const auto& p = t.points[i];
    a(k, 0) = p.time;
    a(k, 1) = p.position.x();
    a(k, 2) = p.position.y();
    a(k, 3) = p.heading;
    a(k, 4) = p.speed;
  }
  return out;
}

geo::LaneletRef refOf(const py::handle& h) {
  if (py::isinstance<py::tuple>(h)) {
    const auto t = h.cast<py::tuple>();
    return geo::LaneletRef{t[0].cast<geo::Id>(), t[1].cast<bool>()};
  }
  return geo::LaneletRef{h.cast<geo::Id>(), false};
}

// behaviors/command.hpp declares toString(TurnSignal) but no library defines it: named here.
const char* turnSignalName(beh::TurnSignal s) {
  switch (s) {
    case beh::TurnSignal::Off: return "off";
    case beh::TurnSignal::Left: return "left";
    case beh::TurnSignal::Right: return "right";
    case beh::TurnSignal::Hazard: return "hazard";
  }
  return "?";
}

struct PyDrivingMap {
  std::shared_ptr<const beh::DrivingMap> map;
};

const geo::DirectedLanelet& directed(const beh::DrivingMap& map, geo::LaneletRef ref) {
  const auto* d = map.map().directed(ref);
  if (!d) throw py::key_error("map " + map.map().source() + ": no drivable lanelet " + std::to_string(ref.id));
  return *d;
}

geo::Pose2 poseOn(const beh::DrivingMap& map, geo::LaneletRef lanelet, double s) {
  const auto& centre = directed(map, lanelet).centre;
  return {centre.pointAt(s), centre.headingAt(s)};
}

// A car driving along `lanelet` (and its first successors) at constant speed, predicted 5 s.
beh::Object vehicleOn(const beh::DrivingMap& map, geo::Id id, geo::LaneletRef lanelet, double s, double speed, double t) {
  beh::Object o;
  o.id = id;
  geo::Polyline lane = directed(map, lanelet).centre;
  for (geo::LaneletRef cur = lanelet; lane.length() < s + speed * 6.0 + 10.0;) {
    const auto& next = directed(map, cur).successors;
    if (next.empty()) break;
    cur = next.front();
    lane.append(directed(map, cur).centre);
  }
  o.pose = {lane.pointAt(s), lane.headingAt(s)};
  o.speed = speed;
  for (int k = 0; k <= 50; ++k) {
    const double dt = 0.1 * k;
    o.prediction.push_back({t + dt, {lane.pointAt(s + speed * dt), lane.headingAt(s + speed * dt)}, speed});
  }
  return o;
}

DNode* findNode(DNode& node, const std::string& name) {
  if (node.name() == name) return &node;
  if (auto* a = dynamic_cast<arb::Arbitrator<DEnv, DCmd>*>(&node)) {
    for (const auto& o : a->options()) {
      if (auto* found = findNode(*o.node, name)) return found;
    }
  }
  return nullptr;
}

struct PyDrivingDecision {
  bool decided = false;
  std::string behavior;
  std::string reason;
  std::optional<DCmd> command;
  std::shared_ptr<const arb::DecisionTrace> trace;
  std::shared_ptr<const arb::GraphStructure> structure;
};

class PyDrivingGraph {
 public:
  PyDrivingGraph(const beh::DrivingStack& stack, bool trace)
      : graph_(stack.graph(arb::GraphOptions{trace})),
        structure_(std::make_shared<const arb::GraphStructure>(graph_->structure())) {}

  PyDrivingDecision tick(const std::shared_ptr<DEnv>& env, const py::object& envObj, double t) {
    const TickScope scope(envArg(env), envObj);
    auto d = graph_->tick(*env, arb::Time{t});
    PyDrivingDecision out;
    out.decided = d.decided();
    if (d.leaf >= 0) out.behavior = (*structure_)[static_cast<std::size_t>(d.leaf)].name;
    out.reason = d.reason.str();
    out.command = std::move(d.command);
    if (graph_->tracing()) out.trace = std::make_shared<const arb::DecisionTrace>(graph_->trace());
    out.structure = structure_;
    return out;
  }
  const arb::GraphStructure& structure() const { return *structure_; }

 private:
  std::unique_ptr<beh::DrivingGraph> graph_;
  std::shared_ptr<const arb::GraphStructure> structure_;
};

struct PyDrivingStack {
  beh::DrivingStack stack;
  bool built = false;
};

std::string printed(const arb::DecisionTrace& trace, const arb::GraphStructure& structure) {
  std::ostringstream out;
  arb::printTrace(out, structure, trace);
  return out.str();
}

}  // namespace

std::optional<arb::GraphStructure> structureOfDrivingGraph(const py::handle& h) {
  if (py::isinstance<PyDrivingGraph>(h)) return h.cast<const PyDrivingGraph&>().structure();
  if (py::isinstance<PyDrivingStack>(h)) return arb::describe(*h.cast<PyDrivingStack&>().stack.root);
  return std::nullopt;
}

void bindDriving(py::module_& m) {
  py::class_<PyDrivingMap>(m, "DrivingMap", "A map with its routing graph, lanelet locator and traffic rules, for driving.")
      .def_property_readonly("source", [](const PyDrivingMap& d) { return d.map->map().source(); });

  m.def("load_driving_map", [](const py::object& path, const py::object& origin) {
        geo::LoadOptions options;
        if (!origin.is_none()) {
          const auto latLon = origin.cast<std::vector<double>>();
          if (latLon.size() != 2) throw py::value_error("`origin` is (lat, lon) in degrees");
          options.origin = geo::GeoPoint{latLon[0], latLon[1]};
        }
        auto loaded = geo::loadMap(std::string(py::str(py::module_::import("os").attr("fspath")(path))), options);
        return PyDrivingMap{loaded.scenario ? beh::DrivingMap::create(std::move(loaded.scenario->map))
                                            : beh::DrivingMap::create(std::move(*loaded.lanelet2))};
      }, py::arg("path"), py::kw_only(), py::arg("origin") = py::none(),
        "Loads a Lanelet2 or CommonRoad map for driving; raises arbiter.MapLoadError as load_map does.");

  py::class_<DEnv, std::shared_ptr<DEnv>>(m, "DrivingEnvironment", R"(One snapshot of the world for the driving behaviors (behaviors/environment.hpp): the map,
the route, the ego and the other road users. Built here with the ego on a lanelet.)")
      .def(py::init([](const PyDrivingMap& map, const py::object& lanelet, double s, double speed, const py::object& goal,
                       double t) {
             auto env = std::make_shared<DEnv>();
             env->time = t;
             const auto start = refOf(lanelet);
             if (!goal.is_none()) {
               auto route = map.map->routing().route(start, refOf(goal));
               if (!route) {
                 throw py::value_error("map " + map.map->map().source() + ": no route from lanelet " +
                                       std::to_string(start.id) + " to " + std::to_string(refOf(goal).id));
               }
               env->route = std::make_shared<const geo::Route>(std::move(*route));
             }
             env->ego.pose = poseOn(*map.map, start, s);
             env->ego.speed = speed;
             env->map = map.map;
             env->prepare();
             return env;
           }),
           py::arg("map"), py::arg("lanelet"), py::arg("s"), py::arg("speed"), py::arg("goal") = py::none(),
           py::arg("t") = 0.0,
           "The ego on `lanelet` at arc length `s` (m) driving at `speed` (m/s), with the route to `goal`.")
      .def("add_vehicle", [](DEnv& env, geo::Id id, const py::object& lanelet, double s, double speed) {
             env.objects.push_back(vehicleOn(*env.map, id, refOf(lanelet), s, speed, env.time));
             env.prepare();
           }, py::arg("id"), py::arg("lanelet"), py::arg("s"), py::arg("speed"),
           "Adds a car on `lanelet` at arc length `s`, driving along the lane at `speed` (predicted 5 s).")
      .def_property_readonly("time", [](const DEnv& e) { return e.time; })
      .def_property_readonly("ego_pose", [](const DEnv& e) {
        return py::make_tuple(e.ego.pose.position.x, e.ego.pose.position.y, e.ego.pose.yaw);
      }, "(x, y, yaw)")
      .def_property_readonly("ego_speed", [](const DEnv& e) { return e.ego.speed; })
      .def_property_readonly("ego_lanelet", [](const DEnv& e) -> py::object {
        if (!e.egoLanelet) return py::none();
        return py::int_(e.egoLanelet->id);
      })
      .def_property_readonly("speed_limit", [](const DEnv& e) { return e.rules.speedLimit; })
      .def_property_readonly("route", [](const DEnv& e) {
        std::vector<geo::Id> ids;
        if (e.route) {
          for (const auto& s : e.route->path()) ids.push_back(s.lanelet.id);
        }
        return ids;
      })
      .def_property_readonly("lane_changes_needed", [](const DEnv& e) -> py::object {
        if (!e.route || !e.egoLanelet) return py::none();
        const auto n = e.route->laneChangesNeeded(*e.egoLanelet);
        return n ? py::object(py::int_(*n)) : py::object(py::none());
      })
      .def_property_readonly("objects", [](const DEnv& e) {
        py::list out;
        for (const auto& o : e.objects) {
          py::dict d;
          d["id"] = o.id;
          d["x"] = o.pose.position.x;
          d["y"] = o.pose.position.y;
          d["yaw"] = o.pose.yaw;
          d["speed"] = o.speed;
          out.append(d);
        }
        return out;
      });

  py::class_<DCmd>(m, "DrivingCommand", "A command of the driving behaviors: the corridor or trajectory command and its plan.")
      .def_property_readonly("kind", [](const DCmd& c) { return c.kind == beh::CommandKind::Corridor ? "corridor" : "trajectory"; })
      .def_property_readonly("turn_signal", [](const DCmd& c) { return turnSignalName(c.turnSignal); },
                             "'off', 'left', 'right' or 'hazard'")
      .def_property_readonly("note", [](const DCmd& c) { return c.note; })
      .def_property_readonly("trajectory", [](const DCmd& c) { return trajectoryArray(c.trajectory); },
                             "N x 5 array of (t, x, y, heading, speed)")
      .def_property_readonly("plan_ok", [](const DCmd& c) { return c.plan.ok; })
      .def_property_readonly("planner", [](const DCmd& c) { return c.plan.planner; })
      .def_property_readonly("travel", [](const DCmd& c) {
        py::dict d;
        d["v_hat"] = c.travel.vHat;
        d["corridor_length"] = c.travel.corridorLength;
        d["lane_changes_needed"] = c.travel.laneChangesNeeded;
        d["lane_change"] = c.travel.laneChange;
        return d;
      }, "What the UrbanDriving cost reads: v_hat (m/s), corridor length, lane changes needed.");

  py::class_<DNode, std::shared_ptr<DNode>>(m, "DrivingNode", "A node of a driving graph (C++ or Python).")
      .def_property_readonly("name", &DNode::name)
      .def_property_readonly("kind", [](const DNode& n) { return std::string(arb::toString(n.kind())); });

  py::class_<PyDrivingOption, DNode, std::shared_ptr<PyDrivingOption>>(m, "DrivingOption", R"(A driving behavior written in Python, for the real automated-driving graph.

Its planner is a real C++ driving behavior ('follow_lane', 'change_lane_left' or
'change_lane_right') of the same name. Override ``invocation(env, t)`` (and, if wanted,
``commitment``, ``command``, ``gain_control``, ``lose_control``); what is not overridden is the
planner's. ``env`` is the DrivingEnvironment passed to tick. ``self.plan(env, t)`` gives the
planner's command (corridor and trajectory), ``self.planner_invocation(env, t)`` its invocation.
A Python exception is a behavior failure (S3), as in any graph.)")
      .def(py::init<std::string, const std::string&, arb::Contracts>(), py::arg("name"), py::arg("planner"),
           py::arg("contracts") = arb::Contracts{})
      .def("plan", [](PyDrivingOption& o, const std::shared_ptr<DEnv>& env, double t) {
        return o.planner().command(envArg(env), arb::Time{t});
      }, py::arg("env"), py::arg("t"), "The planner's command for this snapshot.")
      .def("planner_invocation", [](PyDrivingOption& o, const std::shared_ptr<DEnv>& env, double t) {
        return o.planner().invocation(envArg(env), arb::Time{t});
      }, py::arg("env"), py::arg("t"))
      .def("planner_commitment", [](PyDrivingOption& o, const std::shared_ptr<DEnv>& env, double t) {
        return o.planner().commitment(envArg(env), arb::Time{t});
      }, py::arg("env"), py::arg("t"));

  py::class_<PyDrivingDecision>(m, "DrivingDecision", "The result of one tick of a driving graph.")
      .def_readonly("decided", &PyDrivingDecision::decided)
      .def_readonly("behavior", &PyDrivingDecision::behavior)
      .def_readonly("reason", &PyDrivingDecision::reason)
      .def_property_readonly("command", [](const PyDrivingDecision& d) -> py::object {
        if (!d.command) return py::none();
        return py::cast(*d.command);
      })
      .def_property_readonly("trace", [](const PyDrivingDecision& d) -> py::object {
        if (!d.trace) return py::none();
        py::object dict = py::module_::import("json").attr("loads")(verification::writeTraceLine(*d.trace));
        py::list nodes = dict["nodes"];
        for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i]["name"] = (*d.structure)[i].name;
        return dict;
      })
      .def("trace_json", [](const PyDrivingDecision& d) -> py::object {
        if (!d.trace) return py::none();
        return py::str(verification::writeTraceLine(*d.trace));
      })
      .def("print_trace", [](const PyDrivingDecision& d) { return d.trace ? printed(*d.trace, *d.structure) : std::string(); })
      .def("__bool__", [](const PyDrivingDecision& d) { return d.decided; });

  py::class_<PyDrivingGraph>(m, "DrivingGraph", "A runnable driving graph (made by DrivingStack.graph()).")
      .def("tick", [](PyDrivingGraph& g, const py::object& env, double t) {
        return g.tick(env.cast<std::shared_ptr<DEnv>>(), env, t);
      }, py::arg("env"), py::arg("t"), "Runs one tick on a DrivingEnvironment at time `t` (s).")
      .def_property_readonly("names", [](const PyDrivingGraph& g) {
        std::vector<std::string> names;
        for (const auto& n : g.structure()) names.push_back(n.name);
        return names;
      });

  py::class_<PyDrivingStack>(m, "DrivingStack", R"(One of the paper's graphs built from the real C++ driving behaviors (behaviors/graphs.hpp):
'experiment' (AutomatedDriving = priority(ParkNearGoal, UrbanDriving, SafeStop)) or 'full'.
Options may be added (before graph() is called); describe, lint and verify take the stack.)")
      .def(py::init([](const std::string& kind) {
             const auto k = beh::graphKindFromString(kind);
             if (!k) throw py::value_error("unknown graph '" + kind + "' (expected full or experiment)");
             return PyDrivingStack{beh::makeStack(*k), false};
           }),
           py::arg("kind") = "experiment")
      .def("add_option", [](PyDrivingStack& s, const std::string& arbitrator, std::shared_ptr<DNode> option,
                            bool interruptable) {
             if (s.built) throw std::logic_error("the stack's graph is already made; add options before graph()");
             auto* node = findNode(*s.stack.root, arbitrator);
             if (!node) throw py::key_error("no node named '" + arbitrator + "' in the stack");
             const arb::OptionFlags flags = interruptable ? arb::OptionFlags(arb::OptionFlag::Interruptable) : arb::OptionFlags{};
             if (auto* cost = dynamic_cast<arb::CostArbitrator<DEnv, DCmd>*>(node)) cost->addOption(std::move(option), flags);
             else if (auto* priority = dynamic_cast<arb::PriorityArbitrator<DEnv, DCmd>*>(node)) priority->addOption(std::move(option), flags);
             else throw py::value_error("'" + arbitrator + "' is not a priority or cost arbitrator");
           }, py::arg("arbitrator"), py::arg("option"), py::arg("interruptable") = false, py::keep_alive<1, 3>(),
           "Adds `option` as the last option of the named priority or cost arbitrator (a cost arbitrator rates\n"
           "it with its own estimator: PAPER.md's travel cost for UrbanDriving).")
      .def("graph", [](PyDrivingStack& s, bool trace) {
             s.built = true;
             return std::make_unique<PyDrivingGraph>(s.stack, trace);
           }, py::kw_only(), py::arg("trace") = true, py::keep_alive<0, 1>(),
           "The runnable graph, with the stack's verifier.");
}

}  // namespace arbiter::python
