"""arbiter: hierarchical behavior-based arbitration, formally checked, from Python.

The kernel (behaviors as Python classes, the four arbitrators, ``Graph.tick``), the checkers
(``describe``, ``lint``, ``verify``, ``properties``, ``report``), and maps and geometry
(``load_map``, routes, corridors, ``check_collision``), the real automated-driving graph with
options written in Python (``DrivingStack``, ``DrivingOption``) and the closed loop (``drive``).
See docs/python.md for a tutorial.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Optional

from . import _arbiter
from ._arbiter import (  # noqa: F401  (the public surface)
    AbstractGraph,
    AbstractInputs,
    Arbitrator,
    Behavior,
    Contracts,
    Corridor,
    CostArbitrator,
    Decision,
    DrivingCommand,
    DrivingDecision,
    DrivingEnvironment,
    DrivingGraph,
    DrivingMap,
    DrivingNode,
    DrivingOption,
    DrivingStack,
    DriveInputError,
    FormatError,
    Graph,
    Lanelet,
    LeafInputs,
    Map,
    MapLoadError,
    Node,
    PredictedObject,
    PriorityArbitrator,
    RandomArbitrator,
    Route,
    SequenceArbitrator,
    Structure,
    Verdict,
    check_collision,
    describe,
    lint,
    load_graph,
    load_driving_map,
    load_map,
    parse_graph,
)

__all__ = [
    "AbstractGraph", "AbstractInputs", "Arbitrator", "Behavior", "CheckFailed", "Contracts", "Corridor",
    "CostArbitrator", "Decision", "DrivingCommand", "DrivingDecision", "DrivingEnvironment", "DrivingGraph",
    "DrivingMap", "DrivingNode", "DrivingOption", "DrivingStack", "DriveInputError", "DriveResult", "FormatError",
    "Graph", "Lanelet", "LeafInputs", "Map", "MapLoadError", "Node",
    "PredictedObject", "PriorityArbitrator", "PropertyResult", "PropertiesResult", "RandomArbitrator", "Report",
    "Route", "SequenceArbitrator", "Structure", "Verdict", "VerifyResult", "build_graph", "check_collision", "describe",
    "drive", "lint", "load_driving_map", "load_graph", "load_map", "parse_graph", "properties", "report", "verify",
]


class CheckFailed(RuntimeError):
    """A checker could not run (SPIN or the `arbiter` command line missing, an internal error)."""


# ----- graphs from graph files -------------------------------------------------------------------

_CONTRACT_KEYS = {"alwaysInvocable": "always_invocable", "neverCommits": "never_commits", "trusted": "trusted",
                  "noThrow": "no_throw"}


def build_graph(graph: Any, make_behavior: Any, cost_estimator: Any = None) -> Node:
    """Builds a live graph with Python behaviors from a structure (a Structure, a graph file path or
    anything ``describe`` takes). ``make_behavior(name, contracts)`` returns the Behavior of each
    leaf; ``cost_estimator(name)`` returns the estimator of each option of a cost arbitrator (by
    the option's name). Returns the root node; pass it to ``Graph``."""
    doc = describe(graph).to_dict()

    def build(node: dict, where: str) -> Node:
        kind = node["kind"]
        if kind == "behavior":
            contracts = Contracts(**{_CONTRACT_KEYS[c]: True for c in node.get("contracts", [])})
            made = make_behavior(node["name"], contracts)
            if not isinstance(made, Behavior):
                raise TypeError(f"{where}: make_behavior('{node['name']}') returned {type(made).__name__}, not a Behavior")
            return made
        options = [(o, build(o, f"{where}.options[{k}]")) for k, o in enumerate(node.get("options", []))]
        if kind == "priority":
            a: Arbitrator = PriorityArbitrator(node["name"])
        elif kind == "sequence":
            a = SequenceArbitrator(node["name"])
        elif kind == "random":
            a = RandomArbitrator(node["name"], node.get("seed", 0))
        else:
            a = CostArbitrator(node["name"], hysteresis=node.get("hysteresis", 0.0), min_dwell=node.get("minDwell", 0.0))
        for o, child in options:
            interruptable = "interruptable" in o.get("flags", [])
            if kind == "priority":
                a.add_option(child, interruptable=interruptable)
            elif kind == "sequence":
                a.add_option(child)
            elif kind == "random":
                a.add_option(child, weight=o.get("weight", 1.0), interruptable=interruptable)
            else:
                if cost_estimator is None:
                    raise ValueError(f"{where}: cost arbitrator '{node['name']}' needs cost_estimator")
                a.add_option(child, interruptable=interruptable, cost_estimator=cost_estimator(o["name"]))
        return a

    return build(doc["root"], "root")


# ----- verify --------------------------------------------------------------------------------


@dataclass
class VerifyResult:
    """What ``verify`` established.

    ``holds`` is True only when every check of the engines run says so: lint found no error,
    every SMT row holds (a solver answer of "unknown" is *not checked*, so not holds; the I6 row
    is always "not checked": lifecycle is a run-time property, outside the SMT proof), every
    SPIN property passed, and the engines agree. Otherwise it is False; ``table`` says which.
    """

    graph: str
    engine: str
    holds: bool
    lint: list[dict]
    table: list[dict] = field(default_factory=list)
    """SMT rows: invariant, title, verdict ('holds', 'violated', 'not checked'), seconds, detail,
    where (the arbitrators concerned), counterexample (the replay file as a dict, or None) and
    replayed (what the real kernel made of it)."""
    spin: list[dict] = field(default_factory=list)
    """SPIN rows: model, property, invariant, verdict, states, transitions, seconds, counterexample."""
    agreement: dict[str, dict] = field(default_factory=dict)
    """engine 'all': per invariant I1-I5 {'smt': bool, 'spin': bool, 'agree': bool}."""

    @property
    def counterexamples(self) -> dict[str, dict]:
        """Replay files (as dicts) of every violated check, by check id (SPIN: model.property)."""
        out = {r["invariant"]: r["counterexample"] for r in self.table if r.get("counterexample")}
        out.update({f"spin.{r['model']}.{r['property']}": r["counterexample"] for r in self.spin
                    if r.get("counterexample")})
        return out

    def verdicts(self) -> dict[str, str]:
        """SMT verdict per check id."""
        return {r["invariant"]: r["verdict"] for r in self.table}

    def __bool__(self) -> bool:
        return self.holds


# The invariant that the SMT table lists as "not checked" by design (docs/verification.md).
_RUNTIME_ONLY = "I6"


def verify(graph: Any, engine: str = "smt", *, compositional: Optional[bool] = None, shrink: bool = True,
           work_dir: Optional[os.PathLike | str] = None) -> VerifyResult:
    """Lints the graph and checks the invariants of docs/semantics.md, as ``arbiter verify`` does.

    ``graph``: a Graph, its root node, a Structure or a graph file path. ``engine``: 'smt' (the z3
    proof for every state satisfying Inv), 'spin' (every run of the Promela model) or 'all' (both,
    compared). ``compositional``: SPIN, one model per arbitrator (default above 8 behaviors).
    ``work_dir``: where SPIN writes its models (default: a temporary folder, removed).
    Raises FormatError for a bad graph file, CheckFailed when SPIN cannot run.
    """
    if engine not in ("smt", "spin", "all"):
        raise ValueError(f"unknown engine '{engine}' (expected smt, spin or all)")
    structure = describe(graph)
    findings = lint(structure)
    lint_errors = any(f["severity"] == "error" for f in findings)
    result = VerifyResult(graph=structure.name, engine=engine, holds=not lint_errors, lint=findings)
    smt_holds: dict[str, bool] = {}
    if engine in ("smt", "all"):
        smt = _arbiter._verify_smt(structure, shrink)
        result.table = smt["rows"]
        for row in result.table:
            if row["invariant"] != _RUNTIME_ONLY:
                result.holds = result.holds and row["verdict"] == "holds"
            if row["invariant"] == _RUNTIME_ONLY:
                continue
            key = "I2" if row["invariant"] == "I2-witness" else row["invariant"]
            smt_holds[key] = smt_holds.get(key, True) and row["verdict"] == "holds"
    if engine in ("spin", "all"):
        with tempfile.TemporaryDirectory(prefix="arbiter-spin-") as tmp:
            folder = str(work_dir) if work_dir is not None else tmp
            try:
                spin = _arbiter._verify_spin(structure, compositional, os.path.join(folder, "spin"))
            except RuntimeError as e:
                raise CheckFailed(str(e)) from e
        result.spin = spin["rows"]
        result.holds = result.holds and spin["holds"]
        if engine == "all":
            for inv in ("I1", "I2", "I3", "I4", "I5"):
                if inv in smt_holds and inv in spin["by_invariant"]:
                    a, b = smt_holds[inv], spin["by_invariant"][inv]
                    result.agreement[inv] = {"smt": a, "spin": b, "agree": a == b}
                    result.holds = result.holds and a == b
    return result


# ----- properties and report: run by the `arbiter` command line ---------------------------------
# The property runner links RapidCheck, whose static library is not position-independent and
# cannot go into this shared module (PITFALLS.md); these two run the real command line.


def _cli() -> str:
    from . import _paths

    for candidate in (os.environ.get("ARBITER_CLI"), _paths.CLI, shutil.which("arbiter")):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    raise CheckFailed("the `arbiter` command line was not found (set ARBITER_CLI to build/bin/arbiter)")


class _GraphFile:
    """A graph argument as a file the command line can read (a temporary one for live graphs)."""

    def __init__(self, graph: Any):
        self.graph = graph
        self.tmp: Optional[tempfile.TemporaryDirectory] = None

    def __enter__(self) -> str:
        if isinstance(self.graph, (str, os.PathLike)):
            describe(self.graph)  # raises FormatError with the CLI's message for a bad file
            return os.fspath(self.graph)
        structure = describe(self.graph)
        self.tmp = tempfile.TemporaryDirectory(prefix="arbiter-graph-")
        path = os.path.join(self.tmp.name, _safe_stem(structure.name) + ".json")
        structure.save(path)
        return path

    def __exit__(self, *exc: Any) -> None:
        if self.tmp:
            self.tmp.cleanup()


def _safe_stem(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]", "_", name) or "graph"


def _run(args: list[str]) -> subprocess.CompletedProcess:
    done = subprocess.run([_cli(), *args], capture_output=True, text=True)
    if done.returncode == 2:
        raise ValueError(done.stderr.strip() or done.stdout.strip())
    if done.returncode not in (0, 1):
        raise CheckFailed(f"arbiter {args[0]} failed (exit {done.returncode}): {done.stderr.strip()}")
    return done


@dataclass
class PropertyResult:
    name: str
    verdict: str  # 'holds', 'failed', 'skipped', 'gave up' or 'error'
    cases: int
    details: str = ""
    """For a failure: the description, the shrunk counterexample and the command that reproduces it."""


@dataclass
class PropertiesResult:
    holds: bool
    seed: Optional[int]
    results: list[PropertyResult]
    output: str

    def __bool__(self) -> bool:
        return self.holds

    def failed(self) -> list[PropertyResult]:
        """Properties that failed, gave up or hit an error (skipped ones are in ``skipped()``)."""
        return [r for r in self.results if r.verdict not in ("holds", "skipped")]

    def skipped(self) -> list[PropertyResult]:
        return [r for r in self.results if r.verdict == "skipped"]


_PROPERTY_LINE = re.compile(r"^  (\S+)\s+(?:(\d+) cases\s+(holds|FAILED|gave up)|(skipped))")


def properties(graph: Any = None, *, runs: int = 100, seed: int = 1, only: Optional[list[str]] = None,
               max_ticks: int = 12, shrink: bool = True) -> PropertiesResult:
    """Runs the kernel's RapidCheck properties (docs/properties.md) on `graph` with random condition
    traces, or on random graphs when `graph` is None; on failure a result carries the shrunk
    counterexample. ``holds`` is True only when every selected property held on every case run: a
    property skipped (it needs a well-formed graph) is not shown, so ``holds`` is then False."""
    args = ["properties", "--runs", str(runs), "--seed", str(seed), "--max-ticks", str(max_ticks), "--no-progress"]
    if only:
        args += ["--only", ",".join(only)]
    if not shrink:
        args.append("--no-shrink")
    context = _GraphFile(graph) if graph is not None else None
    path = context.__enter__() if context else None
    try:
        done = _run(args + (["--graph", path] if path else []))
    finally:
        if context:
            context.__exit__(None, None, None)
    results: list[PropertyResult] = []
    for line in done.stdout.splitlines():
        m = _PROPERTY_LINE.match(line)
        if m:
            verdict = "skipped" if m.group(4) else {"holds": "holds", "FAILED": "failed", "gave up": "gave up"}[m.group(3)]
            results.append(PropertyResult(m.group(1), verdict, int(m.group(2) or 0)))
        elif results and line.startswith("      "):
            results[-1].details += line[6:] + "\n"
    seed_match = re.search(r"seed (\d+)", done.stdout)
    holds = done.returncode == 0 and bool(results) and all(r.verdict == "holds" for r in results)
    return PropertiesResult(holds, int(seed_match.group(1)) if seed_match else None, results, done.stdout)


@dataclass
class Report:
    holds: bool
    path: Path
    markdown: str
    output: str

    def __bool__(self) -> bool:
        return self.holds


def report(graph: Any, out_dir: os.PathLike | str, *, spin: bool = True, runs: int = 100, seed: int = 1) -> Report:
    """Writes the safety report of a graph (``arbiter report``): lint, SMT, SPIN and the properties,
    claim by claim, into ``out_dir/<graph>.report.md``; returns its path and text."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    with _GraphFile(graph) as path:
        args = ["report", path, "--out", str(out), "--runs", str(runs), "--seed", str(seed)]
        if not spin:
            args.append("--no-spin")
        done = _run(args)
        md = out / (Path(path).stem + ".report.md")
    return Report(done.returncode == 0, md, md.read_text() if md.exists() else "", done.stdout)


# ----- the closed loop -------------------------------------------------------------------------


@dataclass
class DriveResult:
    """One closed-loop drive (``drive``).

    ``summary`` has the keys of ``summary.json`` (route_length_m, distance_m, sim_time_s, ticks,
    end, collisions, invariant_violations, behaviors, ...). ``exit_code`` is what ``arbiter drive``
    exits with: 0, or 1 for a collision, leaving the road, a tick without a decision, an invariant
    violation or a contract breach. ``trace`` is the lines of ``trace.jsonl``: the header, then one
    line per decision tick (docs/simulation.md); ``trace_path`` is that file when ``out_dir`` was
    given (it also holds summary.json, timeline.svg and map.svg), else None.
    """

    summary: dict[str, Any]
    exit_code: int
    out_dir: Optional[Path] = None
    _lines: Optional[list[str]] = field(default=None, repr=False)

    @property
    def trace_path(self) -> Optional[Path]:
        return self.out_dir / "trace.jsonl" if self.out_dir is not None else None

    @property
    def trace(self) -> list[str]:
        """The lines of trace.jsonl (read from ``trace_path`` when it was written to a file)."""
        if self._lines is None:
            assert self.trace_path is not None
            self._lines = self.trace_path.read_text().splitlines()
        return self._lines

    def ticks(self) -> list[dict[str, Any]]:
        """The tick lines of the trace, parsed (the header left out)."""
        return [json.loads(line) for line in self.trace[1:]]

    @property
    def ok(self) -> bool:
        return self.exit_code == 0

    def __bool__(self) -> bool:
        return self.ok


def drive(*, graph: str = "full", map_file: Optional[os.PathLike | str] = None,
          origin: Optional[tuple[float, float]] = None, lenient: bool = False, from_lanelet: Optional[int] = None,
          to_lanelet: Optional[int] = None, random_route: Optional[int] = None, scenario: str = "", seed: int = 1,
          traffic: Optional[int] = None, time_limit: float = 0.0,
          out_dir: Optional[os.PathLike | str] = None) -> DriveResult:
    """Drives the behaviors in closed loop, as ``arbiter drive`` does (docs/simulation.md).

    Without arguments: the full graph's default route on the embedded town, with traffic. The
    arguments are the command line's options: ``graph`` ('full' or 'experiment', --graph),
    ``map_file`` (a Lanelet2 or CommonRoad file, --map; None: the embedded town), ``origin``
    ((lat, lon) of a Lanelet2 file's projection, --origin), ``lenient`` (--lenient),
    ``from_lanelet``/``to_lanelet`` (--from/--to), ``random_route`` (a seed, --random-route),
    ``scenario`` (a town scenario such as 'cut-in', --scenario; it implies the full graph, its own
    short route and duration, and no random traffic unless ``traffic`` is given),
    ``seed`` (traffic, pedestrians and noise, --seed), ``traffic`` (the number of vehicles, 0 also
    without pedestrians, --traffic; None: the default), ``time_limit`` (simulated seconds, 0: 180 s
    plus the route at 4 m/s, or a scenario's duration, --time-limit) and ``out_dir`` (where trace.jsonl, summary.json,
    timeline.svg and map.svg are written, --out; None: nothing is written, the trace stays in
    memory).

    Raises DriveInputError for bad input, with the message ``arbiter drive`` prints before it
    exits with code 2 (it names the option as the command line does).
    """
    done = _arbiter._drive(graph=graph, map_file=map_file, origin=origin, lenient=lenient, from_lanelet=from_lanelet,
                           to_lanelet=to_lanelet, random_route=random_route, scenario=scenario, seed=seed,
                           traffic=traffic, time_limit=time_limit, out_dir=out_dir)
    return DriveResult(json.loads(done["summary"]), done["exit_code"],
                       Path(out_dir) if out_dir is not None else None, done["trace"])
