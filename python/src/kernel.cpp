// The kernel from Python: behaviors written as Python classes, the four arbitrators with Python
// cost estimators, a Python verifier, and Graph.tick returning the decision and its trace.

#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/arbitration/print.hpp"
#include "arbiter/verification/format.hpp"
#include "common.hpp"

namespace arbiter::python {

PythonError::PythonError(const py::error_already_set& e) : std::runtime_error(textOf(e)) {}

std::string PythonError::textOf(const py::error_already_set& e) {
  std::string text = py::str(e.value());
  if (text.empty()) text = py::str(e.type().attr("__name__"));
  return text;
}

namespace {

using PyBehaviorBase = arb::Behavior<Env, Cmd>;
using PyArbitrator = arb::Arbitrator<Env, Cmd>;
using PyPriority = arb::PriorityArbitrator<Env, Cmd>;
using PySequence = arb::SequenceArbitrator<Env, Cmd>;
using PyRandom = arb::RandomArbitrator<Env, Cmd>;
using PyCost = arb::CostArbitrator<Env, Cmd>;

// A condition's result must be a bool: a behavior that forgets its `return` (None) must fail
// visibly, not read as false.
bool asCondition(const py::object& value, const PyNode& node, const char* what) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  const std::string type = py::str(py::type::handle_of(value).attr("__name__"));
  if (type == "bool_") return value.cast<bool>();  // numpy.bool_
  throw std::runtime_error(std::string(what) + "() of behavior '" + node.name() + "' returned " + type +
                           ", expected bool");
}

// The trampoline of Python behaviors: every call looks up the Python override.
class PyBehavior final : public PyBehaviorBase {
 public:
  using PyBehaviorBase::PyBehaviorBase;

  bool invocation(const Env& env, arb::Time now) override {
    return asCondition(callOverride("invocation", env, now, true), *this, "invocation");
  }
  bool commitment(const Env& env, arb::Time now) override {
    return asCondition(callOverride("commitment", env, now, true), *this, "commitment");
  }
  Cmd command(const Env& env, arb::Time now) override { return callOverride("command", env, now, true); }
  void gainControl(const Env& env, arb::Time now) override { callOverride("gain_control", env, now, false); }
  void loseControl(const Env& env, arb::Time now) override { callOverride("lose_control", env, now, false); }

 private:
  py::object callOverride(const char* method, const Env& env, arb::Time now, bool required) {
    const py::function fn = py::get_override(static_cast<const PyBehaviorBase*>(this), method);
    if (!fn) {
      if (!required) return py::none();
      throw std::runtime_error("behavior '" + name() + "' does not define " + method + "(env, t)");
    }
    return callPython(fn, env, now.count());
  }
};

// Cost estimators and verifiers written in Python, wrapped so that their exceptions carry the
// Python text into the trace (the kernel turns them into K2 and V3 failures).
arb::CostEstimator<Env, Cmd> costEstimatorOf(const py::object& fn) {
  if (fn.is_none()) return {};
  if (!PyCallable_Check(fn.ptr())) throw py::type_error("a cost estimator must be callable (env, command, t) -> float");
  return [fn](const Env& env, const Cmd& cmd, arb::Time now) {
    const py::object value = callPython(fn, env, cmd, now.count());
    try {
      return value.cast<double>();
    } catch (const py::cast_error&) {
      throw std::runtime_error("cost estimator returned " +
                               std::string(py::str(py::type::handle_of(value).attr("__name__"))) + ", expected float");
    }
  };
}

arb::Verdict verdictOf(const py::object& value) {
  if (py::isinstance<arb::Verdict>(value)) return value.cast<arb::Verdict>();
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? arb::Verdict::accept() : arb::Verdict::reject("rejected");
  if (py::isinstance<py::tuple>(value) && py::len(value) == 2) {
    const auto t = value.cast<py::tuple>();
    const std::string why = py::str(t[1]);
    return t[0].cast<bool>() ? arb::Verdict::accept(why) : arb::Verdict::reject(why);
  }
  throw std::runtime_error("verifier returned " + std::string(py::str(py::type::handle_of(value).attr("__name__"))) +
                           ", expected bool, Verdict or (bool, reason)");
}

arb::Verifier<Env, Cmd> verifierOf(const py::object& fn) {
  if (fn.is_none()) return arb::acceptAll<Env, Cmd>();
  if (py::isinstance<py::bool_>(fn) || !PyCallable_Check(fn.ptr())) {
    throw py::type_error("a verifier must be callable (env, command, t) -> bool | Verdict | (bool, reason)");
  }
  return [fn](const Env& env, const Cmd& cmd, arb::Time now) { return verdictOf(callPython(fn, env, cmd, now.count())); };
}

arb::OptionFlags flagsOf(bool interruptable) {
  return interruptable ? arb::OptionFlags(arb::OptionFlag::Interruptable) : arb::OptionFlags{};
}

// The result of Graph.tick, with the trace of that tick (a copy: the graph's own trace is
// overwritten by the next tick).
struct PyDecision {
  py::object command = py::none();
  bool decided = false;
  std::int32_t leaf = -1;
  std::string behavior;
  std::string reason;
  std::shared_ptr<const arb::DecisionTrace> trace;
  std::shared_ptr<const arb::GraphStructure> structure;
};

py::object jsonLoads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::object traceDict(const arb::DecisionTrace& trace, const arb::GraphStructure& structure) {
  py::object dict = jsonLoads(verification::writeTraceLine(trace));
  // The names make the dict readable on its own; the JSONL line keeps node indices only.
  py::list nodes = dict["nodes"];
  for (std::size_t i = 0; i < nodes.size() && i < structure.size(); ++i) nodes[i]["name"] = structure[i].name;
  return dict;
}

std::string printed(const arb::DecisionTrace& trace, const arb::GraphStructure& structure, bool all) {
  std::ostringstream out;
  arb::printTrace(out, structure, trace, arb::PrintOptions{.showUnevaluated = all, .colour = false});
  return out.str();
}

// A Graph with the structure shared with the decisions it returns.
class PyGraphHandle {
 public:
  PyGraphHandle(std::shared_ptr<PyNode> root, const py::object& verifier, bool trace)
      : graph_(std::make_unique<PyGraph>(std::move(root), verifierOf(verifier), arb::GraphOptions{trace})),
        structure_(std::make_shared<const arb::GraphStructure>(graph_->structure())) {}

  PyDecision tick(const py::object& env, double t) {
    auto decision = graph_->tick(env, arb::Time{t});
    PyDecision out;
    out.decided = decision.decided();
    if (decision.command) out.command = std::move(*decision.command);
    out.leaf = decision.leaf;
    if (out.leaf >= 0) out.behavior = (*structure_)[static_cast<std::size_t>(out.leaf)].name;
    out.reason = decision.reason.str();
    if (graph_->tracing()) out.trace = std::make_shared<const arb::DecisionTrace>(graph_->trace());
    out.structure = structure_;
    return out;
  }

  PyGraph& graph() { return *graph_; }
  const arb::GraphStructure& structure() const { return *structure_; }

  std::int32_t indexOf(const std::string& name) const {
    const auto i = graph_->indexOf(name);
    if (i < 0) throw py::key_error("no node named '" + name + "' in the graph");
    return i;
  }

 private:
  std::unique_ptr<PyGraph> graph_;
  std::shared_ptr<const arb::GraphStructure> structure_;
};

py::dict contractsDict(const arb::Contracts& c) {
  py::dict d;
  d["always_invocable"] = c.alwaysInvocable;
  d["never_commits"] = c.neverCommits;
  d["trusted"] = c.trusted;
  d["no_throw"] = c.noThrow;
  return d;
}

}  // namespace

void bindKernel(py::module_& m) {
  py::class_<arb::Contracts>(m, "Contracts", R"(What a behavior promises about itself (docs/semantics.md, C1-C4).

The static checks (lint, SMT, SPIN) assume these promises; the kernel monitors them at run time
and records every breach in the decision trace.)")
      .def(py::init([](bool alwaysInvocable, bool neverCommits, bool trusted, bool noThrow) {
             return arb::Contracts{alwaysInvocable, neverCommits, trusted, noThrow};
           }),
           py::kw_only(), py::arg("always_invocable") = false, py::arg("never_commits") = false,
           py::arg("trusted") = false, py::arg("no_throw") = false)
      .def_readwrite("always_invocable", &arb::Contracts::alwaysInvocable, "C1: invocation() always returns True")
      .def_readwrite("never_commits", &arb::Contracts::neverCommits, "C2: commitment() always returns False")
      .def_readwrite("trusted", &arb::Contracts::trusted, "C3: its commands are exempt from verification")
      .def_readwrite("no_throw", &arb::Contracts::noThrow, "C4: none of its calls raises")
      .def_static("last_resort", &arb::Contracts::lastResort,
                  "The contracts of a last-resort fallback such as SafeStop: always invocable, trusted, no-throw.")
      .def("__eq__", [](const arb::Contracts& a, const arb::Contracts& b) { return a == b; })
      .def("__repr__", [](const arb::Contracts& c) {
        return "Contracts(always_invocable=" + std::string(c.alwaysInvocable ? "True" : "False") +
               ", never_commits=" + (c.neverCommits ? "True" : "False") + ", trusted=" + (c.trusted ? "True" : "False") +
               ", no_throw=" + (c.noThrow ? "True" : "False") + ")";
      })
      .def("as_dict", &contractsDict, "The contracts as a dict of bools.");

  py::class_<arb::Verdict>(m, "Verdict", "The verifier's verdict on one command (rules V1-V3).")
      .def_static("accept", [](const std::string& why) { return arb::Verdict::accept(why); }, py::arg("reason") = "",
                  "Accept the command.")
      .def_static("reject", [](const std::string& why) { return arb::Verdict::reject(why); }, py::arg("reason"),
                  "Reject the command: its option fails in this tick.")
      .def_property_readonly("accepted", [](const arb::Verdict& v) { return v.accepted; })
      .def_property_readonly("reason", [](const arb::Verdict& v) { return v.reason.str(); })
      .def("__bool__", [](const arb::Verdict& v) { return v.accepted; })
      .def("__repr__", [](const arb::Verdict& v) {
        return std::string(v.accepted ? "Verdict.accept(" : "Verdict.reject(") + "'" + v.reason.str() + "')";
      });

  py::class_<PyNode, std::shared_ptr<PyNode>>(m, "Node", "Anything that can be an option: a behavior or an arbitrator.")
      .def_property_readonly("name", &PyNode::name)
      .def_property_readonly("kind", [](const PyNode& n) { return std::string(arb::toString(n.kind())); },
                             "'behavior', 'priority', 'sequence', 'random' or 'cost'")
      .def_property_readonly("contracts", &PyNode::contracts)
      .def("__repr__", [](const PyNode& n) {
        return "<arbiter " + std::string(arb::toString(n.kind())) + " '" + n.name() + "'>";
      });

  py::class_<PyBehaviorBase, PyBehavior, PyNode, std::shared_ptr<PyBehaviorBase>>(m, "Behavior", R"(A behavior block, written in Python by subclassing.

Override ``invocation(env, t) -> bool`` (may it start now?), ``commitment(env, t) -> bool``
(may it, being active, go on?) and ``command(env, t)`` (any Python object); optionally
``gain_control(env, t)`` and ``lose_control(env, t)``. ``env`` is whatever was passed to
``Graph.tick``; ``t`` is the tick's time in seconds. Each is called at most once per tick
(rule S1). An exception raised by any of them is a behavior failure (S3): the tick goes on,
and the trace records the exception's text.

    class FollowLane(arbiter.Behavior):
        def __init__(self):
            super().__init__("FollowLane")
        def invocation(self, env, t): return env["lane_ok"]
        def commitment(self, env, t): return False
        def command(self, env, t): return {"speed": 13.9})")
      .def(py::init<std::string, arb::Contracts>(), py::arg("name"), py::arg("contracts") = arb::Contracts{},
           "A behavior named `name` declaring `contracts` (arbiter.Contracts).")
      .def("gain_control", [](PyBehaviorBase&, const py::object&, double) {}, py::arg("env"), py::arg("t"),
           "Called once when the behavior comes into control (L1). Default: nothing.")
      .def("lose_control", [](PyBehaviorBase&, const py::object&, double) {}, py::arg("env"), py::arg("t"),
           "Called once when the behavior leaves control (L2). Default: nothing.");

  py::class_<PyArbitrator, PyNode, std::shared_ptr<PyArbitrator>>(m, "Arbitrator",
                                                                  "An arbitrator: a node whose options are behaviors or arbitrators.")
      .def_property_readonly("options", [](const PyArbitrator& a) {
        py::list out;
        for (const auto& o : a.options()) out.append(o.node);
        return out;
      }, "The option nodes, in order.")
      .def_property_readonly("frozen", &PyArbitrator::frozen, "True once a Graph runs it: its options are then fixed.");

  py::class_<PyPriority, PyArbitrator, std::shared_ptr<PyPriority>>(m, "PriorityArbitrator", R"(Highest priority first (P1): the first applicable option whose command is accepted wins,
unless the active option is held by its commitment.)")
      .def(py::init<std::string>(), py::arg("name"))
      .def("add_option", [](PyPriority& a, std::shared_ptr<PyNode> node, bool interruptable) -> PyPriority& {
             return a.addOption(std::move(node), flagsOf(interruptable));
           }, py::arg("node"), py::arg("interruptable") = false, py::return_value_policy::reference_internal,
           py::keep_alive<1, 2>(),
           "Adds an option with lower priority than the ones before. `interruptable`: a better option may\n"
           "pre-empt it although its commitment holds (A4). Returns the arbitrator, for chaining.");

  py::class_<PySequence, PyArbitrator, std::shared_ptr<PySequence>>(m, "SequenceArbitrator", R"(A fixed sequence of steps (Q1-Q4): entered through the first step, advances when the current
step's commitment ends and the next is invocable.)")
      .def(py::init<std::string>(), py::arg("name"))
      .def("add_option", [](PySequence& a, std::shared_ptr<PyNode> node) -> PySequence& { return a.addOption(std::move(node)); },
           py::arg("node"), py::return_value_policy::reference_internal, py::keep_alive<1, 2>(), "Appends a step.");

  py::class_<PyRandom, PyArbitrator, std::shared_ptr<PyRandom>>(m, "RandomArbitrator", R"(Weighted random choice among the applicable options, reproducible from the seed (R1-R3).)")
      .def(py::init<std::string, std::uint64_t>(), py::arg("name"), py::arg("seed"))
      .def("add_option", [](PyRandom& a, std::shared_ptr<PyNode> node, double weight, bool interruptable) -> PyRandom& {
             return a.addOption(std::move(node), weight, flagsOf(interruptable));
           }, py::arg("node"), py::arg("weight") = 1.0, py::arg("interruptable") = false,
           py::return_value_policy::reference_internal, py::keep_alive<1, 2>(),
           "Adds an option drawn with probability proportional to `weight` (finite, > 0).")
      .def_property_readonly("seed", &PyRandom::seed);

  py::class_<PyCost, PyArbitrator, std::shared_ptr<PyCost>>(m, "CostArbitrator", R"(Lowest cost wins (K1-K5), with a hysteresis against oscillation and an optional minimum dwell.

`cost_estimator(env, command, t) -> float` rates an option's verified command (lower is better;
NaN or an exception drops the option, K2). Options may bring their own estimator.)")
      .def(py::init([](std::string name, const py::object& estimator, double hysteresis, double minDwell) {
             return std::make_shared<PyCost>(std::move(name), costEstimatorOf(estimator),
                                             arb::CostSettings{hysteresis, arb::Time{minDwell}});
           }),
           py::arg("name"), py::arg("cost_estimator") = py::none(), py::kw_only(), py::arg("hysteresis") = 0.0,
           py::arg("min_dwell") = 0.0)
      .def("add_option", [](PyCost& a, std::shared_ptr<PyNode> node, bool interruptable, const py::object& estimator) -> PyCost& {
             return a.addOption(std::move(node), flagsOf(interruptable), costEstimatorOf(estimator));
           }, py::arg("node"), py::arg("interruptable") = false, py::arg("cost_estimator") = py::none(),
           py::return_value_policy::reference_internal, py::keep_alive<1, 2>(),
           "Adds an option, rated by its own `cost_estimator` or else the arbitrator's.")
      .def_property_readonly("hysteresis", [](const PyCost& a) { return a.settings().hysteresis; })
      .def_property_readonly("min_dwell", [](const PyCost& a) { return a.settings().minDwell.count(); });

  py::class_<PyDecision>(m, "Decision", "The result of one tick: a command, or no decision with the reason (D1-D2).")
      .def_readonly("command", &PyDecision::command, "The command handed out (None without a decision).")
      .def_readonly("decided", &PyDecision::decided)
      .def_readonly("leaf", &PyDecision::leaf, "Node index of the behavior whose command it is, -1 for none.")
      .def_readonly("behavior", &PyDecision::behavior, "Name of that behavior ('' for none).")
      .def_readonly("reason", &PyDecision::reason, "What was chosen, or why nothing was.")
      .def("__bool__", [](const PyDecision& d) { return d.decided; })
      .def_property_readonly("trace", [](const PyDecision& d) -> py::object {
        if (!d.trace) return py::none();
        return traceDict(*d.trace, *d.structure);
      }, "The decision trace of the tick as a dict: the JSONL trace's keys, plus each node's name (None with tracing off).")
      .def("trace_json", [](const PyDecision& d) -> py::object {
        if (!d.trace) return py::none();
        return py::str(verification::writeTraceLine(*d.trace));
      }, "The trace as one line of the JSONL trace (docs/graph-format.md).")
      .def("print_trace", [](const PyDecision& d, bool all) -> std::string {
        if (!d.trace) return "";
        return printed(*d.trace, *d.structure, all);
      }, py::arg("show_unevaluated") = true, "The trace as the tree `arbiter demo` prints.")
      .def("__repr__", [](const PyDecision& d) {
        return d.decided ? "<Decision " + d.behavior + ">" : "<Decision none: " + d.reason + ">";
      });

  py::class_<PyGraphHandle>(m, "Graph", R"(Runs an arbitration graph tick by tick, exactly as docs/semantics.md specifies.

`verifier(env, command, t)` checks every command of a non-trusted behavior before it may be
selected; it returns a bool, a Verdict or (bool, reason). None accepts everything.)")
      .def(py::init<std::shared_ptr<PyNode>, const py::object&, bool>(), py::arg("root"),
           py::arg("verifier") = py::none(), py::kw_only(), py::arg("trace") = true, py::keep_alive<1, 2>())
      .def("tick", &PyGraphHandle::tick, py::arg("env"), py::arg("t"),
           "Runs one tick on `env` (any object) at time `t` (seconds); returns a Decision. Never raises for a\n"
           "behavior's failure: that is recorded in the trace.")
      .def("reset", [](PyGraphHandle& g, const py::object& env, double t) { g.graph().reset(env, arb::Time{t}); },
           py::arg("env"), py::arg("t"), "Releases control (lose_control along the active path) and restarts.")
      .def_property("tracing", [](PyGraphHandle& g) { return g.graph().tracing(); },
                    [](PyGraphHandle& g, bool on) { g.graph().setTracing(on); }, "Fill the trace every tick.")
      .def("trace", [](PyGraphHandle& g) { return traceDict(g.graph().trace(), g.structure()); },
           "The trace of the last tick as a dict.")
      .def("trace_json", [](PyGraphHandle& g) { return verification::writeTraceLine(g.graph().trace()); },
           "The trace of the last tick as one JSONL line.")
      .def("print_trace", [](PyGraphHandle& g, bool all) { return printed(g.graph().trace(), g.structure(), all); },
           py::arg("show_unevaluated") = true)
      .def("print_structure", [](PyGraphHandle& g) {
        std::ostringstream out;
        arb::printStructure(out, g.structure());
        return out.str();
      })
      .def_property_readonly("names", [](PyGraphHandle& g) {
        std::vector<std::string> names;
        for (const auto& n : g.structure()) names.push_back(n.name);
        return names;
      }, "Node names by node index (pre-order; 0 is the root).")
      .def("index_of", &PyGraphHandle::indexOf, py::arg("name"))
      .def("in_control", [](PyGraphHandle& g, const std::string& name) { return g.graph().inControl(g.indexOf(name)); },
           py::arg("name"))
      .def("active_path", [](PyGraphHandle& g) {
        std::vector<std::string> names;
        for (const auto i : g.graph().activePath()) names.push_back(g.structure()[static_cast<std::size_t>(i)].name);
        return names;
      }, "Names of the nodes in control, root first.")
      .def_property_readonly("ticks", [](PyGraphHandle& g) { return g.graph().state().tick; })
      .def("__len__", [](PyGraphHandle& g) { return g.graph().size(); });
}

std::optional<arb::GraphStructure> structureOfLiveGraph(const py::handle& h) {
  if (py::isinstance<PyGraphHandle>(h)) return h.cast<PyGraphHandle&>().structure();
  if (py::isinstance<PyNode>(h)) return arb::describe(h.cast<PyNode&>());
  return std::nullopt;
}

}  // namespace arbiter::python
