"""The closed loop from Python (arbiter.drive): a few simulated seconds on the embedded town give
the summary with the keys of summary.json and a trace with one line per tick the summary counts;
bad input raises DriveInputError with the message of `arbiter drive`'s exit-2 error."""

import json
import subprocess

import pytest

import arbiter
from arbiter import _paths

SUMMARY_KEYS = {
    "map", "graph", "scenario", "scenario_status", "seed", "traffic_vehicles", "pedestrians", "route_length_m",
    "distance_m", "sim_time_s", "wall_time_s", "realtime_factor", "ticks", "ticks_without_decision", "goal_reached",
    "end", "collisions", "collision_details", "offroad_ticks", "red_light_violations", "contract_breaches",
    "invariant_violations", "violation_details", "min_ttc_s", "max_abs_jerk", "lane_changes", "behaviors",
}
SHORT = {"traffic": 3, "seed": 7, "time_limit": 3.0}


@pytest.fixture(scope="module")
def short_drive():
    return arbiter.drive(**SHORT)


def test_a_short_drive_on_the_town_gives_the_summary(short_drive):
    s = short_drive.summary
    assert set(s) == SUMMARY_KEYS
    assert (s["map"], s["graph"], s["seed"], s["traffic_vehicles"]) == ("town", "full", 7, 3)
    assert s["end"] == "time limit"
    assert 3.0 <= s["sim_time_s"] < 3.5 and s["ticks"] >= 30
    # Every tick decided: the behaviors' seconds add up to the simulated time.
    assert s["ticks_without_decision"] == 0
    assert sum(s["behaviors"].values()) == pytest.approx(s["sim_time_s"])
    assert short_drive.exit_code == 0 and short_drive.ok and short_drive.trace_path is None


def test_the_trace_has_the_header_and_a_line_per_tick(short_drive):
    header = json.loads(short_drive.trace[0])
    assert header["format"] == "arbiter-drive-trace" and header["map"] == "town" and header["seed"] == 7
    ticks = short_drive.ticks()
    assert len(ticks) == short_drive.summary["ticks"]
    assert [t["tick"] for t in ticks] == list(range(ticks[0]["tick"], ticks[0]["tick"] + len(ticks)))
    assert all("decision" in t and "ego" in t for t in ticks)


def test_a_drive_into_a_folder_writes_what_arbiter_drive_writes(short_drive, tmp_path):
    written = arbiter.drive(**SHORT, out_dir=tmp_path / "out")
    assert written.trace_path == tmp_path / "out" / "trace.jsonl"
    for name in ("trace.jsonl", "summary.json", "timeline.svg", "map.svg"):
        assert (tmp_path / "out" / name).stat().st_size > 0, name
    assert json.loads((tmp_path / "out" / "summary.json").read_text()) == written.summary
    # Deterministic for a seed: the same drive, in memory or on disk, has the same trace.
    assert written.trace == short_drive.trace
    assert len(written.trace) == written.summary["ticks"] + 1


def test_the_experiment_graph_on_a_lanelet_route():
    done = arbiter.drive(graph="experiment", random_route=3, traffic=0, time_limit=4.0)
    s = done.summary
    assert (s["graph"], s["traffic_vehicles"], s["pedestrians"]) == ("experiment", 0, 0)
    assert s["end"] == "time limit" and s["distance_m"] > 1.0
    header = json.loads(done.trace[0])
    assert header["graph"] == "experiment" and len(header["via"]) == 2
    assert len(done.ticks()) == s["ticks"]


def cli_error(*args):
    run = subprocess.run([_paths.CLI, "drive", *args, "--out", "/nonexistent/never-written"], capture_output=True,
                         text=True)
    assert run.returncode == 2, run.stderr
    first = run.stderr.splitlines()[0]
    assert first.startswith("arbiter drive: ")
    return first[len("arbiter drive: "):]


@pytest.mark.parametrize("kwargs, cli", [
    ({"from_lanelet": 1}, ["--from", "1"]),
    ({"from_lanelet": 999999, "to_lanelet": 1}, ["--from", "999999", "--to", "1"]),
    ({"from_lanelet": 1, "to_lanelet": 2, "random_route": 4}, ["--from", "1", "--to", "2", "--random-route", "4"]),
    ({"scenario": "no-such-scenario"}, ["--scenario", "no-such-scenario"]),
    ({"scenario": "cut-in", "random_route": 1}, ["--scenario", "cut-in", "--random-route", "1"]),
    ({"map_file": "no/such/map.osm"}, ["--map", "no/such/map.osm"]),
    ({"graph": "fast"}, ["--graph", "fast"]),
])
def test_bad_input_raises_the_message_of_the_command_line(kwargs, cli):
    with pytest.raises(arbiter.DriveInputError) as raised:
        arbiter.drive(**kwargs, time_limit=1.0)
    assert str(raised.value) == cli_error(*cli)
    assert isinstance(raised.value, ValueError)


def test_bad_numbers_are_refused():
    with pytest.raises(arbiter.DriveInputError, match="--traffic"):
        arbiter.drive(traffic=-1)
    with pytest.raises(arbiter.DriveInputError, match="--time-limit"):
        arbiter.drive(time_limit=float("nan"))
    with pytest.raises(arbiter.DriveInputError, match="--origin"):
        arbiter.drive(map_file="x.osm", origin=(91.0, 0.0))
