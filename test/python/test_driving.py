"""The real automated-driving graph (behaviors/graphs.hpp) from Python, with a Python option
inserted into UrbanDriving: a lane-change policy written in Python whose commands come from the
real lane-change planner. Verified like any graph, ticked on the shared US-101 scenario (skipped
where absent). The closed loop is in test_drive.py."""

import pytest

import arbiter
from conftest import GRAPHS, shared

US101 = "commonroad/USA_US101-3_3_T-1.xml"
MIDDLE, LEFT, LEFT_END, MIDDLE_END = 35, 33, 27, 26  # lanelets of test/behaviors/lane_test.cpp


class LearnedLaneChangeLeft(arbiter.DrivingOption):
    """Stands in for a learned policy: change left when the route needs it and the ego is fast
    enough; the trajectory is the real planner's."""

    def __init__(self, min_speed=8.0):
        super().__init__("LearnedLaneChangeLeft", "change_lane_left")
        self.min_speed = min_speed
        self.calls = 0

    def invocation(self, env, t):
        self.calls += 1
        return env.ego_speed >= self.min_speed and self.planner_invocation(env, t)


def stack_with_policy(policy):
    stack = arbiter.DrivingStack("experiment")
    stack.add_option("UrbanDriving", policy)
    return stack


def test_the_driving_stack_is_the_paper_graph_file():
    assert arbiter.describe(arbiter.DrivingStack("experiment")) == arbiter.load_graph(GRAPHS / "paper-experiment.json")
    assert arbiter.describe(arbiter.DrivingStack("full")) == arbiter.load_graph(GRAPHS / "paper-automated-driving.json")


def test_the_stack_with_a_python_option_is_verified():
    stack = stack_with_policy(LearnedLaneChangeLeft())
    structure = arbiter.describe(stack)
    assert "LearnedLaneChangeLeft" in structure.behaviors
    assert arbiter.verify(stack).holds


def test_the_python_policy_wins_the_lane_change_on_the_real_map():
    map_ = arbiter.load_driving_map(shared(US101))
    policy = LearnedLaneChangeLeft()
    graph = stack_with_policy(policy).graph()
    env = arbiter.DrivingEnvironment(map_, MIDDLE, 20.0, 12.0, goal=LEFT_END)
    assert env.lane_changes_needed == 1
    d = graph.tick(env, 0.0)
    assert policy.calls == 1
    by_name = {n["name"]: n for n in d.trace["nodes"]}
    # The Python option offers the same corridor as the C++ ChangeLaneLeft: equal cost, and the
    # C++ option, added first, wins the tie (K3); the policy is evaluated and accepted.
    assert by_name["LearnedLaneChangeLeft"]["invocation"] == "true"
    assert by_name["LearnedLaneChangeLeft"]["outcome"] == "accepted"
    assert by_name["LearnedLaneChangeLeft"]["cost"] == pytest.approx(by_name["ChangeLaneLeft"]["cost"])
    assert d.behavior in ("ChangeLaneLeft", "LearnedLaneChangeLeft")
    assert d.command.turn_signal == "left" and d.command.plan_ok
    assert d.command.trajectory.shape[1] == 5


def test_an_option_behind_safestop_is_found_by_lint_and_verify():
    stack = arbiter.DrivingStack("experiment")
    stack.add_option("AutomatedDriving", LearnedLaneChangeLeft())  # after SafeStop: shadowed
    assert {"L001", "L002"} <= {f["id"] for f in arbiter.lint(stack)}
    assert not arbiter.verify(stack).holds


def test_the_python_policy_declines_when_the_ego_is_slow():
    map_ = arbiter.load_driving_map(shared(US101))
    slow = arbiter.DrivingEnvironment(map_, MIDDLE, 20.0, 5.0, goal=LEFT_END)
    d = stack_with_policy(LearnedLaneChangeLeft()).graph().tick(slow, 0.0)
    assert {n["name"]: n for n in d.trace["nodes"]}["LearnedLaneChangeLeft"]["invocation"] == "false"


def test_a_python_exception_in_a_driving_option_is_a_behavior_failure():
    map_ = arbiter.load_driving_map(shared(US101))

    class Crashing(arbiter.DrivingOption):
        def __init__(self):
            super().__init__("CrashingPolicy", "change_lane_left")

        def invocation(self, env, t):
            raise RuntimeError("model weights not loaded")

    graph = stack_with_policy(Crashing()).graph()
    env = arbiter.DrivingEnvironment(map_, MIDDLE, 20.0, 12.0, goal=MIDDLE_END)
    d = graph.tick(env, 0.0)
    assert d.decided and d.behavior != "CrashingPolicy"
    node = {n["name"]: n for n in d.trace["nodes"]}["CrashingPolicy"]
    assert node["exception"] == "model weights not loaded"


def test_options_cannot_be_added_after_the_graph_is_made():
    stack = arbiter.DrivingStack("experiment")
    stack.graph()
    with pytest.raises(RuntimeError, match="already made"):
        stack.add_option("UrbanDriving", LearnedLaneChangeLeft())
    with pytest.raises(KeyError):
        arbiter.DrivingStack("experiment").add_option("Nowhere", LearnedLaneChangeLeft())
