"""The checkers from Python: describe, lint, verify (SMT and SPIN, verdict tables and
counterexamples), properties and report, on Python graphs and on graph files; errors carry the
messages of the command line's exit-2 errors."""

import json
import shutil
import subprocess

import pytest

import arbiter
from conftest import GRAPHS
from test_kernel import experiment


def cli():
    from arbiter import _paths

    return _paths.CLI


def test_describe_a_python_graph_equals_the_paper_graph_file():
    root, _, _ = experiment()
    mine = arbiter.describe(root)
    assert mine == arbiter.load_graph(GRAPHS / "paper-experiment.json")
    assert mine.behaviors == ["ParkNearGoal", "FollowEgoLane", "ChangeLaneLeft", "ChangeLaneRight", "SafeStop"]
    assert arbiter.parse_graph(mine.to_json()) == mine


def test_verify_smt_on_the_python_paper_graph_holds():
    root, _, _ = experiment()
    result = arbiter.verify(arbiter.Graph(root))
    assert result.holds, result.table
    assert {r["invariant"] for r in result.table} >= {"Inv", "I1", "I2", "I3", "I4", "I5", "I2-witness"}
    verdicts = result.verdicts()
    assert verdicts.pop("I6") == "not checked"  # lifecycle: a run-time property, outside the proof
    assert set(verdicts.values()) == {"holds"}
    assert result.counterexamples == {}


@pytest.mark.parametrize("name", ["paper-experiment", "paper-automated-driving"])
def test_verify_smt_on_the_example_graph_files_holds(name):
    assert arbiter.verify(GRAPHS / f"{name}.json").holds


def test_verify_finds_the_missing_safestop_with_a_counterexample_the_kernel_shows():
    result = arbiter.verify(GRAPHS / "broken-no-safestop.json")
    assert not result.holds
    assert "L001" in [f["id"] for f in result.lint]
    violated = [r for r in result.table if r["verdict"] == "violated"]
    assert violated
    for row in violated:
        assert row["counterexample"]["format"] == "arbiter-replay"
        assert row["replayed"] == "the kernel shows it"
    assert set(result.counterexamples) == {r["invariant"] for r in violated}


def test_verify_agrees_with_the_command_line_on_every_example(tmp_path):
    for path in sorted(GRAPHS.glob("*.json")):
        done = subprocess.run([cli(), "verify", "--json", str(path), "--out", str(tmp_path)], capture_output=True,
                              text=True)
        expected = json.loads(done.stdout)
        mine = arbiter.verify(path)
        assert {c["id"]: c["verdict"].replace("notChecked", "not checked") for c in expected["checks"]} == mine.verdicts()
        # Stricter than the exit code only where the solver answered "unknown" (none here).
        assert mine.holds == (done.returncode == 0), path.name


@pytest.mark.skipif(shutil.which("spin") is None, reason="SPIN is not installed")
def test_verify_all_runs_spin_and_compares_the_engines():
    result = arbiter.verify(GRAPHS / "paper-experiment.json", engine="all")
    assert result.holds
    assert result.spin and all(r["verdict"] in ("holds", "found") for r in result.spin)
    assert set(result.agreement) == {"I1", "I2", "I3", "I4", "I5"}
    assert all(a["agree"] for a in result.agreement.values())


@pytest.mark.skipif(shutil.which("spin") is None, reason="SPIN is not installed")
def test_verify_spin_finds_a_trail_on_the_broken_graph():
    result = arbiter.verify(GRAPHS / "broken-no-safestop.json", engine="spin")
    assert not result.holds
    assert any(r["verdict"] == "violated" and r["counterexample"] for r in result.spin)


def test_a_bad_graph_file_raises_the_command_line_message(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "arbiter-graph", "version": 1, "root": {"name": "R", "kind": "priorty"}}')
    done = subprocess.run([cli(), "verify", str(bad)], capture_output=True, text=True)
    assert done.returncode == 2
    with pytest.raises(arbiter.FormatError) as error:
        arbiter.verify(bad)
    assert done.stderr.strip() == f"arbiter verify: {error.value}"
    with pytest.raises(arbiter.FormatError, match="cannot"):
        arbiter.load_graph(tmp_path / "missing.json")


def test_lint_findings_of_a_broken_file():
    ids = [f["id"] for f in arbiter.lint(GRAPHS / "broken-shadowed-fallback.json")]
    assert "L002" in ids


def test_properties_on_the_python_paper_graph_hold():
    root, _, _ = experiment()
    result = arbiter.properties(root, runs=20, seed=3)
    assert result.holds, result.output
    assert result.seed == 3
    assert {r.name for r in result.results} >= {"I1_NeverNoDecision", "I3_CommitmentRespected"}


def test_properties_give_the_shrunk_counterexample_on_a_broken_graph():
    result = arbiter.properties(GRAPHS / "broken-shadowed-fallback.json", runs=50, seed=1,
                                only=["I2_FallbackNotShadowed", "I1_NeverNoDecision"])
    assert not result.holds
    failed = result.failed()
    assert [r.name for r in failed] == ["I2_FallbackNotShadowed"]
    assert "counterexample" in failed[0].details and "reproduce: arbiter properties" in failed[0].details


def test_properties_skipped_on_an_ill_formed_graph_do_not_hold():
    result = arbiter.properties(GRAPHS / "broken-no-safestop.json", runs=10, seed=1, only=["I1_NeverNoDecision"])
    assert [r.name for r in result.skipped()] == ["I1_NeverNoDecision"]
    assert not result.holds


def test_report_writes_the_safety_report(tmp_path):
    root, _, _ = experiment()
    rep = arbiter.report(root, tmp_path, spin=False, runs=10)
    assert rep.holds, rep.output
    assert rep.path.exists() and "I1" in rep.markdown


def test_abstract_inputs_validate_their_size():
    structure = arbiter.load_graph(GRAPHS / "paper-experiment.json")
    graph = arbiter.AbstractGraph(structure)
    with pytest.raises(ValueError, match="rows"):
        graph.tick(arbiter.AbstractInputs([arbiter.LeafInputs()]), 0.0)
    with pytest.raises(ValueError, match="unknown fault"):
        arbiter.LeafInputs(fault="sometimes")
