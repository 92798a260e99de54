// The checkers from Python: graph structures and graph files, lint, the SMT proof and SPIN
// with their verdict tables and counterexamples, and the abstract graph (the real kernel over
// C++ behaviors that read every value from the tick's inputs, as the checkers' replays do).

#include <pybind11/stl.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/report.hpp"
#include "arbiter/verification/smt.hpp"
#include "common.hpp"

namespace arbiter::python {

namespace ver = arbiter::verification;

namespace {

/// A graph's structure as a Python object (wrapped, so that it is not converted to a list).
struct PyStructure {
  arb::GraphStructure nodes;
};

py::object jsonLoads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

[[noreturn]] void raiseFormatError(const ver::FormatError& e) {
  PyErr_SetString(formatErrorType().ptr(), e.what());
  throw py::error_already_set();
}

py::dict findingDict(const arb::GraphStructure& s, const ver::Finding& f) {
  py::dict d;
  d["id"] = f.id;
  d["severity"] = std::string(ver::toString(f.severity));
  d["node"] = f.node >= 0 && static_cast<std::size_t>(f.node) < s.size() ? py::object(py::str(s[static_cast<std::size_t>(f.node)].name))
                                                                         : py::object(py::none());
  d["message"] = f.message;
  return d;
}

py::list findingsList(const arb::GraphStructure& s, const std::vector<ver::Finding>& findings) {
  py::list out;
  for (const auto& f : findings) out.append(findingDict(s, f));
  return out;
}

std::string verdictName(ver::CheckResult::Verdict v) {
  switch (v) {
    case ver::CheckResult::Verdict::Holds: return "holds";
    case ver::CheckResult::Verdict::Violated: return "violated";
    case ver::CheckResult::Verdict::NotChecked: return "not checked";
  }
  return "?";
}

// The SMT table, each counterexample as the replay file's JSON and what the kernel makes of it.
py::dict smtPart(const arb::GraphStructure& structure, bool shrink) {
  ver::EncodingOptions options;
  options.shrink = shrink;
  const auto report = ver::verifySmt(structure, options);
  py::list rows;
  bool allHold = true;
  for (const auto& r : report.results) {
    py::dict row;
    row["invariant"] = r.id;
    row["title"] = r.title;
    row["verdict"] = verdictName(r.verdict);
    row["engine"] = r.engine;
    row["seconds"] = r.seconds;
    row["detail"] = r.detail;
    py::list where;
    for (const auto n : r.nodes) where.append(structure[static_cast<std::size_t>(n)].name);
    row["where"] = where;
    row["counterexample"] = py::none();
    row["replayed"] = py::none();
    allHold = allHold && r.verdict == ver::CheckResult::Verdict::Holds;
    if (r.counterexample) {
      const auto replay = ver::replayOf(structure, r);
      row["counterexample"] = jsonLoads(ver::writeReplay(replay));
      try {
        const auto run = ver::runReplay(replay);
        bool shown = false;
        for (const auto& v : run.front().violations) shown = shown || v.invariant == r.id;
        row["replayed"] = shown ? "the kernel shows it" : "the kernel does not show it (see docs/verification.md)";
      } catch (const std::exception& e) {
        row["replayed"] = std::string("replay failed: ") + e.what();
      }
    }
    rows.append(row);
  }
  py::dict out;
  out["rows"] = rows;
  out["holds"] = allHold;
  out["variables"] = report.variables;
  out["assertions"] = report.assertions;
  out["encode_seconds"] = report.encodeSeconds;
  return out;
}

py::dict spinPart(const arb::GraphStructure& structure, std::optional<bool> compositional, const std::string& workDir) {
  std::size_t behaviors = 0;
  for (const auto& n : structure) behaviors += n.kind == arb::NodeKind::Behavior ? 1 : 0;
  const bool comp = compositional.value_or(behaviors > ver::kMonolithicBehaviorLimit);
  const auto result = ver::verifyWithSpin(structure, comp, ver::SpinOptions{workDir, 300, 20});
  py::list rows;
  py::dict byInvariant;  // invariant -> every property of it passed
  bool allPassed = true;
  for (const auto& model : result.models) {
    for (const auto& r : model.results) {
      py::dict row;
      row["model"] = model.name;
      row["property"] = r.property;
      row["invariant"] = r.invariant;
      row["verdict"] = !r.error.empty() ? "error"
                       : r.passed       ? (r.expectViolation ? "found" : "holds")
                                        : (r.expectViolation ? "not found" : "violated");
      row["states"] = r.states;
      row["transitions"] = r.transitions;
      row["seconds"] = r.seconds;
      row["checked_together"] = r.checkedTogether;
      row["error"] = r.error;
      row["counterexample"] = py::none();
      if (!r.trail.empty() && !r.passed) {
        try {
          row["counterexample"] = jsonLoads(ver::writeReplay(ver::replayOfTrail(model.structure, r)));
        } catch (const std::exception& e) {
          row["counterexample_error"] = std::string(e.what());
        }
      }
      rows.append(row);
      allPassed = allPassed && r.passed;
      const bool before = byInvariant.contains(r.invariant) ? byInvariant[py::str(r.invariant)].cast<bool>() : true;
      byInvariant[py::str(r.invariant)] = before && r.passed;
    }
  }
  py::dict out;
  out["rows"] = rows;
  out["holds"] = allPassed;
  out["compositional"] = comp;
  out["seconds"] = result.seconds;
  out["by_invariant"] = byInvariant;
  out["work_dir"] = workDir;
  return out;
}

// The abstract graph: C++ behaviors reading the tick's inputs (arbitration/abstract.hpp).
class PyAbstractGraph {
 public:
  explicit PyAbstractGraph(const arb::GraphStructure& structure)
      : structure_(structure), graph_(arb::buildAbstract(structure), arb::abstractVerifier()) {}

  std::int32_t tick(const arb::AbstractInputs& inputs, double t) {
    if (inputs.nodes.size() != structure_.size()) {
      throw py::value_error("the inputs have " + std::to_string(inputs.nodes.size()) + " rows, the graph " +
                            std::to_string(structure_.size()) + " nodes");
    }
    return graph_.tick(inputs, arb::Time{t}).leaf;
  }
  arb::AbstractGraph& graph() { return graph_; }
  const arb::GraphStructure& structure() const { return structure_; }

 private:
  arb::GraphStructure structure_;
  arb::AbstractGraph graph_;
};

arb::Fault faultOf(const std::string& name) {
  if (name.empty() || name == "none") return arb::Fault::None;
  if (name == "invocation") return arb::Fault::InvocationThrows;
  if (name == "commitment") return arb::Fault::CommitmentThrows;
  if (name == "command") return arb::Fault::CommandThrows;
  throw py::value_error("unknown fault '" + name + "' (expected none, invocation, commitment or command)");
}

std::string faultName(arb::Fault f) {
  switch (f) {
    case arb::Fault::None: return "none";
    case arb::Fault::InvocationThrows: return "invocation";
    case arb::Fault::CommitmentThrows: return "commitment";
    case arb::Fault::CommandThrows: return "command";
  }
  return "?";
}

}  // namespace

arb::GraphStructure structureOf(const py::handle& graph) {
  if (py::isinstance<PyStructure>(graph)) return graph.cast<const PyStructure&>().nodes;
  if (auto live = structureOfLiveGraph(graph)) return *live;
  if (auto driving = structureOfDrivingGraph(graph)) return *driving;
  if (py::isinstance<PyAbstractGraph>(graph)) return graph.cast<const PyAbstractGraph&>().structure();
  const py::object os = py::module_::import("os");
  if (py::isinstance<py::str>(graph) || py::isinstance(graph, os.attr("PathLike"))) {
    const std::string path = py::str(os.attr("fspath")(graph));
    try {
      return ver::readGraphFile(path);
    } catch (const ver::FormatError& e) {
      raiseFormatError(e);
    }
  }
  throw py::type_error("expected a Graph, a node, a Structure or the path of a graph file, got " +
                       std::string(py::str(py::type::handle_of(graph).attr("__name__"))));
}

void bindCheckers(py::module_& m) {
  py::class_<PyStructure>(m, "Structure", R"(The structure of a graph as plain data (pre-order; index 0 is the root): the input of the
checkers and the content of a graph file (docs/graph-format.md).)")
      .def_property_readonly("name", [](const PyStructure& s) { return s.nodes.empty() ? std::string() : s.nodes[0].name; })
      .def_property_readonly("names", [](const PyStructure& s) {
        std::vector<std::string> names;
        for (const auto& n : s.nodes) names.push_back(n.name);
        return names;
      })
      .def_property_readonly("behaviors", [](const PyStructure& s) {
        std::vector<std::string> names;
        for (const auto& n : s.nodes) {
          if (n.kind == arb::NodeKind::Behavior) names.push_back(n.name);
        }
        return names;
      }, "Names of the behaviors (leaves), in pre-order.")
      .def("to_json", [](const PyStructure& s) { return ver::writeGraph(s.nodes); }, "The graph file's text.")
      .def("to_dict", [](const PyStructure& s) { return jsonLoads(ver::writeGraph(s.nodes)); }, "The graph file as a dict.")
      .def("save", [](const PyStructure& s, const py::object& path) {
        const std::string p = py::str(py::module_::import("os").attr("fspath")(path));
        py::module_::import("pathlib").attr("Path")(p).attr("write_text")(ver::writeGraph(s.nodes));
      }, py::arg("path"), "Writes the graph file.")
      .def("to_dot", [](const PyStructure& s) { return ver::toDot(s.nodes); }, "Graphviz DOT of the graph.")
      .def("to_promela", [](const PyStructure& s) { return ver::toPromela(s.nodes).text; }, "The SPIN model (.pml text).")
      .def("to_smtlib", [](const PyStructure& s) { return ver::exportSmtlib(s.nodes); }, "The SMT-LIB 2 queries.")
      .def("__len__", [](const PyStructure& s) { return s.nodes.size(); })
      .def("__eq__", [](const PyStructure& a, const PyStructure& b) { return ver::writeGraph(a.nodes) == ver::writeGraph(b.nodes); })
      .def("__repr__", [](const PyStructure& s) {
        return "<arbiter.Structure '" + (s.nodes.empty() ? std::string() : s.nodes[0].name) + "', " +
               std::to_string(s.nodes.size()) + " nodes>";
      });

  m.def("describe", [](const py::object& graph) { return PyStructure{structureOf(graph)}; }, py::arg("graph"),
        "The structure of a graph: a Graph, its root node, a Structure or a graph file path.\n"
        "Raises ValueError when a node appears twice (G3), arbiter.FormatError for a bad file.");
  m.def("load_graph", [](const py::object& path) { return PyStructure{structureOf(path)}; }, py::arg("path"),
        "Reads a graph file (docs/graph-format.md); raises arbiter.FormatError naming the file, the place and the problem.");
  m.def("parse_graph", [](const std::string& text, const std::string& file) {
        try {
          return PyStructure{ver::parseGraph(text, file)};
        } catch (const ver::FormatError& e) {
          raiseFormatError(e);
        }
      }, py::arg("text"), py::arg("file") = "", "Parses a graph file's text.");

  m.def("lint", [](const py::object& graph) {
        std::vector<ver::Finding> findings;
        arb::GraphStructure s;
        try {
          s = structureOf(graph);
        } catch (const std::invalid_argument& e) {  // a live graph with one node in two places
          findings.push_back(ver::Finding{"L005", ver::Severity::Error, -1, e.what()});
          return findingsList(s, findings);
        }
        return findingsList(s, ver::lint(s));
      }, py::arg("graph"),
        "Structural findings (docs/verification.md): a list of dicts with id (L001...), severity,\n"
        "node (name or None) and message.");

  m.def("_verify_smt", [](const py::object& graph, bool shrink) {
    const auto s = structureOf(graph);
    py::dict out = smtPart(s, shrink);
    out["lint"] = findingsList(s, ver::lint(s));
    out["lint_errors"] = ver::hasErrors(ver::lint(s));
    out["graph"] = s.empty() ? std::string() : s[0].name;
    return out;
  }, py::arg("graph"), py::arg("shrink") = true);
  m.def("_verify_spin", [](const py::object& graph, std::optional<bool> compositional, const std::string& workDir) {
    const auto s = structureOf(graph);
    try {
      return spinPart(s, compositional, workDir);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(std::string("SPIN could not run: ") + e.what());
    }
  }, py::arg("graph"), py::arg("compositional") = std::nullopt, py::arg("work_dir"));

  py::class_<arb::LeafInputs>(m, "LeafInputs", "One tick's valuation of one behavior of an abstract graph.")
      .def(py::init([](bool invocation, bool commitment, bool accepted, double cost, const std::string& fault) {
             return arb::LeafInputs{invocation, commitment, accepted, cost, faultOf(fault)};
           }),
           py::kw_only(), py::arg("invocation") = false, py::arg("commitment") = false, py::arg("accepted") = true,
           py::arg("cost") = 0.0, py::arg("fault") = "none",
           "`fault`: 'none', or the call that raises: 'invocation', 'commitment' or 'command'.")
      .def_readwrite("invocation", &arb::LeafInputs::invocation)
      .def_readwrite("commitment", &arb::LeafInputs::commitment)
      .def_readwrite("accepted", &arb::LeafInputs::accepted)
      .def_readwrite("cost", &arb::LeafInputs::cost)
      .def_property("fault", [](const arb::LeafInputs& l) { return faultName(l.fault); },
                    [](arb::LeafInputs& l, const std::string& f) { l.fault = faultOf(f); });

  py::class_<arb::AbstractInputs>(m, "AbstractInputs", "One tick's inputs of an abstract graph, by node index.")
      .def(py::init([](const std::vector<arb::LeafInputs>& rows) { return arb::AbstractInputs{rows}; }), py::arg("rows"))
      .def("__len__", [](const arb::AbstractInputs& in) { return in.nodes.size(); })
      .def("__getitem__", [](arb::AbstractInputs& in, std::size_t i) -> arb::LeafInputs& {
        if (i >= in.nodes.size()) throw py::index_error();
        return in.nodes[i];
      }, py::return_value_policy::reference_internal);

  py::class_<PyAbstractGraph>(m, "AbstractGraph", R"(The real kernel over a structure whose behaviors are C++ objects reading their conditions,
verdict, cost and faults from the tick's AbstractInputs: the model every checker shares.
Abstract behaviors raise 'scripted fault in <call>' for a fault.)")
      .def(py::init([](const py::object& graph) { return std::make_unique<PyAbstractGraph>(structureOf(graph)); }),
           py::arg("graph"))
      .def("tick", &PyAbstractGraph::tick, py::arg("inputs"), py::arg("t"),
           "Runs one tick; returns the node index of the behavior whose command was handed out, or -1.")
      .def("trace_json", [](PyAbstractGraph& g) { return ver::writeTraceLine(g.graph().trace()); },
           "The trace of the last tick as one JSONL line.")
      .def_property("tracing", [](PyAbstractGraph& g) { return g.graph().tracing(); },
                    [](PyAbstractGraph& g, bool on) { g.graph().setTracing(on); })
      .def("__len__", [](PyAbstractGraph& g) { return g.structure().size(); });
}

}  // namespace arbiter::python
