"""Maps and geometry from Python: Lanelet2 and CommonRoad loading (the shared maps; skipped where
absent), lanelet bounds as NumPy arrays, routes, corridors and collision checks, and load errors
with the command line's messages."""

import subprocess

import numpy as np
import pytest

import arbiter
from conftest import shared


def cli():
    from arbiter import _paths

    return _paths.CLI


@pytest.fixture(scope="module")
def karlsruhe():
    return arbiter.load_map(shared("lanelet2/mapping_example.osm"), origin=(49.0, 8.4))


def test_lanelet2_example_map_loads_with_its_counts(karlsruhe):
    s = karlsruhe.summary()
    assert s["lanelets"] == 371
    assert s["lanelets_by_subtype"]["road"] == 337
    assert "UTM zone 32N" in karlsruhe.projection
    bounds = karlsruhe.bounds
    assert bounds.shape == (2, 2)
    # data/README.md: projected with origin lat 49, lon 8.4 the map spans about x 944-4305 m,
    # y 185-1226 m (its lanelets; the areas reach a little further)
    assert 850 < bounds[0, 0] < 950 and 4250 < bounds[1, 0] < 4400
    assert 100 < bounds[0, 1] < 200 and 1200 < bounds[1, 1] < 1300


def test_lanelet_bounds_are_numpy_arrays_along_the_lanelet(karlsruhe):
    lanelet = next(l for l in karlsruhe.lanelets if l.subtype == "road")
    left, right, centre = lanelet.left, lanelet.right, lanelet.centre
    assert left.ndim == 2 and left.shape[1] == 2 and right.shape[1] == 2
    assert left.dtype == np.float64
    # Re-oriented on load: both bounds start at the same end of the lanelet.
    assert np.linalg.norm(left[0] - right[0]) < np.linalg.norm(left[0] - right[-1])
    assert lanelet.length == pytest.approx(np.sum(np.linalg.norm(np.diff(centre, axis=0), axis=1)), rel=1e-6)
    assert karlsruhe.lanelet(lanelet.id).id == lanelet.id
    with pytest.raises(KeyError):
        karlsruhe.lanelet(-1)


def test_route_and_corridor_on_the_lanelet2_map(karlsruhe):
    road = [l for l in karlsruhe.lanelets if l.subtype == "road" and l.one_way]
    route = None
    for start in road:
        nexts = karlsruhe.successors(start.id)
        if not nexts:
            continue
        goal = nexts[0]
        further = karlsruhe.successors(goal)
        if further:
            goal = further[0]
        route = karlsruhe.route(start.id, goal)
        if route is not None and len(route) >= 3:
            break
    assert route is not None
    assert route.lanelets[0] == start.id
    assert route.length > 0 and route.lane_changes_needed(start.id) == 0
    corridor = karlsruhe.corridor(route, start.id)
    assert corridor.kind == "follow_lane"
    assert corridor.reference.shape[1] == 2 and corridor.length > 0
    assert corridor.speed_limits.shape == (corridor.reference.shape[0],)


def test_commonroad_scenario_loads_with_obstacles_and_collision_checks():
    scenario = arbiter.load_map(shared("commonroad/USA_US101-3_3_T-1.xml"))
    s = scenario.summary()
    assert s["lanelets"] == 12 and s["dynamic_obstacles"] == 12 and s["time_step"] == pytest.approx(0.1)
    objects = scenario.obstacles()
    assert len(objects) >= 12
    first = objects[0]
    track = first.trajectory
    assert track.shape[1] == 5
    # Driving the first obstacle's own track collides with it at once; far away it does not.
    ego = track[:, :4].copy()
    hit = arbiter.check_collision(ego, [first])
    assert hit["collision"] and hit["first_collision_time"] == pytest.approx(track[0, 0])
    ego[:, 2] += 1000.0
    miss = arbiter.check_collision(ego, [first], distance_limit=5000.0)
    assert not miss["collision"] and miss["min_distance"] > 900.0


def test_a_broken_map_raises_the_command_line_message(tmp_path):
    bad = tmp_path / "broken.osm"
    bad.write_text('<?xml version="1.0"?>\n<osm version="0.6">\n<way id="1"><nd ref="5"/></way>\n')
    done = subprocess.run([cli(), "map", "info", str(bad)], capture_output=True, text=True)
    assert done.returncode == 2
    with pytest.raises(arbiter.MapLoadError) as error:
        arbiter.load_map(bad)
    assert done.stderr.splitlines()[0] == f"arbiter map: {error.value}"
    assert error.value.issues and error.value.issues[0]["file"].endswith("broken.osm")


def test_a_map_of_neither_format_is_refused(tmp_path):
    bad = tmp_path / "other.xml"
    bad.write_text("<svg/>")
    with pytest.raises(arbiter.MapLoadError, match="other.xml"):
        arbiter.load_map(bad)
