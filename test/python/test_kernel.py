"""The kernel from Python: tick semantics (rule ids of docs/semantics.md), exceptions as behavior
failures (S3), contracts (C1-C4), lifecycle (L1-L4) and the lifetime of Python objects."""

import gc
import math
import sys
import weakref

import pytest

import arbiter


class Scripted(arbiter.Behavior):
    """Conditions and command from env[name]; records its lifecycle calls."""

    def __init__(self, name, contracts=arbiter.Contracts(), lane_change=False):
        super().__init__(name, contracts)
        self.lane_change = lane_change
        self.events = []

    def invocation(self, env, t):
        return env.get(self.name, {}).get("inv", False)

    def commitment(self, env, t):
        return env.get(self.name, {}).get("com", False)

    def command(self, env, t):
        v = env.get(self.name, {})
        return {"behavior": self.name, "v_hat": v.get("v_hat", 0.0), "lc_needed": v.get("lc", 0),
                "lane_change": self.lane_change}

    def gain_control(self, env, t):
        self.events.append(("gain", t))

    def lose_control(self, env, t):
        self.events.append(("lose", t))


class SafeStop(arbiter.Behavior):
    def __init__(self):
        super().__init__("SafeStop", arbiter.Contracts.last_resort())

    def invocation(self, env, t):
        return True

    def commitment(self, env, t):
        return False

    def command(self, env, t):
        return "stop"


def urban_cost(env, cmd, t):
    # PAPER.md: J = -v_hat + n_LCNeeded * 10 km/h (+ 5 km/h for a lane change)
    return -cmd["v_hat"] + 10.0 * cmd["lc_needed"] + (5.0 if cmd["lane_change"] else 0.0)


def experiment():
    follow = Scripted("FollowEgoLane")
    left = Scripted("ChangeLaneLeft", lane_change=True)
    right = Scripted("ChangeLaneRight", lane_change=True)
    urban = arbiter.CostArbitrator("UrbanDriving", urban_cost, hysteresis=1.0)
    urban.add_option(follow, interruptable=True).add_option(left).add_option(right)
    root = arbiter.PriorityArbitrator("AutomatedDriving")
    root.add_option(Scripted("ParkNearGoal"), interruptable=True).add_option(urban, interruptable=True)
    root.add_option(SafeStop())
    return root, follow, right


def test_rule_k3_point_e_changes_right_on_lower_cost():
    root, follow, right = experiment()
    graph = arbiter.Graph(root)
    env = {"FollowEgoLane": {"inv": True, "com": True, "v_hat": 25.0, "lc": 1},
           "ChangeLaneRight": {"inv": True, "v_hat": 33.4, "lc": 0}}
    d = graph.tick(env, 0.0)
    assert d.decided and d.behavior == "ChangeLaneRight"
    assert d.command["behavior"] == "ChangeLaneRight"
    trace = d.trace
    by_name = {n["name"]: n for n in trace["nodes"]}
    assert by_name["FollowEgoLane"]["cost"] == pytest.approx(-15.0)
    assert by_name["ChangeLaneRight"]["cost"] == pytest.approx(-28.4)
    assert by_name["UrbanDriving"]["selection"] == "lowestCost"
    assert graph.active_path() == ["AutomatedDriving", "UrbanDriving", "ChangeLaneRight"]
    assert right.events == [("gain", 0.0)]


def test_rule_k3_hysteresis_keeps_the_active_option():
    root, follow, _ = experiment()
    graph = arbiter.Graph(root)
    env = {"FollowEgoLane": {"inv": True, "com": True, "v_hat": 30.0}, "ChangeLaneLeft": {"inv": True, "v_hat": 34.0}}
    assert graph.tick(env, 0.0).behavior == "FollowEgoLane"  # J -30 against -34 + 5 = -29
    env["ChangeLaneLeft"]["v_hat"] = 35.6  # -30.6 against -30 - 1 (hysteresis): not enough
    assert graph.tick(env, 0.1).behavior == "FollowEgoLane"
    env["ChangeLaneLeft"]["v_hat"] = 36.2  # -31.2 < -31: switch
    assert graph.tick(env, 0.2).behavior == "ChangeLaneLeft"
    assert follow.events == [("gain", 0.0), ("lose", pytest.approx(0.2))]


def test_rule_d1_safestop_when_nothing_else_is_applicable():
    root, _, _ = experiment()
    d = arbiter.Graph(root).tick({}, 0.0)
    assert d.behavior == "SafeStop" and d.command == "stop"


def test_rule_d2_no_decision_is_a_value_with_its_reason():
    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Scripted("A"))
    d = arbiter.Graph(root).tick({}, 0.0)
    assert not d.decided and d.command is None and d.leaf == -1
    assert d.reason.startswith("no decision: ")


def test_rule_s3_python_exception_is_a_behavior_failure_recorded_with_its_text():
    class Broken(Scripted):
        def command(self, env, t):
            raise ValueError("the planner found no trajectory")

    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Broken("Broken", arbiter.Contracts(no_throw=True))).add_option(SafeStop())
    graph = arbiter.Graph(root)
    d = graph.tick({"Broken": {"inv": True}}, 0.0)
    assert d.behavior == "SafeStop"
    node = d.trace["nodes"][graph.index_of("Broken")]
    assert node["outcome"] == "commandThrew"
    assert node["exception"] == "the planner found no trajectory"
    assert node["violations"] == ["threw"]  # C4 declared, breached


def test_rule_s3_exception_in_a_condition_counts_as_false():
    class Broken(Scripted):
        def invocation(self, env, t):
            raise KeyError("lane")

    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Broken("Broken")).add_option(SafeStop())
    graph = arbiter.Graph(root)
    d = graph.tick({}, 0.0)
    node = d.trace["nodes"][graph.index_of("Broken")]
    assert node["invocation"] == "false" and node["exception"] == "'lane'"


def test_a_condition_that_returns_no_bool_fails_visibly():
    class Forgetful(Scripted):
        def invocation(self, env, t):
            pass  # forgot to return

    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Forgetful("Forgetful")).add_option(SafeStop())
    graph = arbiter.Graph(root)
    node = graph.tick({}, 0.0).trace["nodes"][1]
    assert node["exception"] == "invocation() of behavior 'Forgetful' returned NoneType, expected bool"


def test_a_behavior_without_command_fails_with_a_message():
    class Incomplete(arbiter.Behavior):
        def invocation(self, env, t):
            return True

        def commitment(self, env, t):
            return False

    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Incomplete("Incomplete")).add_option(SafeStop())
    graph = arbiter.Graph(root)
    d = graph.tick({}, 0.0)
    assert d.behavior == "SafeStop"
    assert d.trace["nodes"][1]["exception"] == "behavior 'Incomplete' does not define command(env, t)"


def test_rule_c1_breach_of_always_invocable_is_recorded():
    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Scripted("Liar", arbiter.Contracts(always_invocable=True))).add_option(SafeStop())
    graph = arbiter.Graph(root)
    node = graph.tick({}, 0.0).trace["nodes"][1]
    assert node["violations"] == ["notInvocable"]


def test_contracts_are_declared_and_compared():
    c = arbiter.Contracts.last_resort()
    assert c == arbiter.Contracts(always_invocable=True, trusted=True, no_throw=True)
    assert c.as_dict() == {"always_invocable": True, "never_commits": False, "trusted": True, "no_throw": True}
    assert SafeStop().contracts == c


def test_rule_v3_verifier_results_and_exceptions():
    def verifier(env, cmd, t):
        if cmd == "stop":
            return True
        if cmd["behavior"] == "A":
            return (False, "too fast")
        if cmd["behavior"] == "B":
            raise RuntimeError("verifier crashed")
        return arbiter.Verdict.accept("fine")

    root = arbiter.PriorityArbitrator("Root")
    root.add_option(Scripted("A")).add_option(Scripted("B")).add_option(Scripted("C")).add_option(SafeStop())
    graph = arbiter.Graph(root, verifier)
    d = graph.tick({"A": {"inv": True}, "B": {"inv": True}, "C": {"inv": True}}, 0.0)
    assert d.behavior == "C"
    nodes = d.trace["nodes"]
    assert nodes[1]["outcome"] == "rejected" and nodes[1]["reason"] == "too fast"
    assert nodes[2]["outcome"] == "verifierThrew" and nodes[2]["exception"] == "verifier crashed"


def test_rule_k2_cost_estimator_exception_and_nan_drop_the_option():
    def cost(env, cmd, t):
        if cmd["behavior"] == "A":
            raise ZeroDivisionError("division by zero")
        if cmd["behavior"] == "B":
            return math.nan
        return 1.0

    urban = arbiter.CostArbitrator("Cost", cost)
    urban.add_option(Scripted("A")).add_option(Scripted("B")).add_option(Scripted("C"))
    graph = arbiter.Graph(urban)
    d = graph.tick({"A": {"inv": True}, "B": {"inv": True}, "C": {"inv": True}}, 0.0)
    assert d.behavior == "C"
    assert d.trace["nodes"][1]["outcome"] == "costFailed"
    assert d.trace["nodes"][1]["exception"] == "division by zero"
    assert d.trace["nodes"][2]["outcome"] == "costFailed"


def test_rule_r1_random_arbitrator_is_reproducible_from_its_seed():
    def run(seed):
        r = arbiter.RandomArbitrator("Random", seed)
        for name in "ABCD":
            r.add_option(Scripted(name), weight=1.0 + "ABCD".index(name))
        g = arbiter.Graph(r)
        env = {n: {"inv": True} for n in "ABCD"}
        return [g.tick(env, float(t)).behavior for t in range(30)]

    assert run(7) == run(7)
    assert len(set(run(7))) > 1


def test_rule_q3_sequence_advances_when_the_step_commitment_ends():
    seq = arbiter.SequenceArbitrator("Merge")
    seq.add_option(Scripted("Approach")).add_option(Scripted("Indicate")).add_option(Scripted("Merge!"))
    g = arbiter.Graph(seq)
    env = {"Approach": {"inv": True, "com": True}, "Indicate": {"inv": True, "com": True}}
    assert g.tick(env, 0.0).behavior == "Approach"
    env["Approach"]["com"] = False
    assert g.tick(env, 0.1).behavior == "Indicate"


def test_a_frozen_arbitrator_refuses_new_options():
    root, _, _ = experiment()
    arbiter.Graph(root)
    assert root.frozen
    with pytest.raises(RuntimeError, match="already part of a Graph"):
        root.add_option(Scripted("Late"))


def test_rule_g3_a_node_in_two_places_is_refused():
    a = Scripted("A")
    root = arbiter.PriorityArbitrator("Root")
    root.add_option(a).add_option(a)
    with pytest.raises(ValueError, match="appears twice"):
        arbiter.Graph(root)
    assert [f["id"] for f in arbiter.lint(root)] == ["L005"]


def test_any_python_object_is_environment_and_command_and_is_not_leaked():
    class Env:
        pass

    marker = object()

    class Returns(SafeStop):
        def command(self, env, t):
            assert isinstance(env, Env)
            return marker

    env = Env()
    graph = arbiter.Graph(Returns())
    before_env, before_marker = sys.getrefcount(env), sys.getrefcount(marker)
    for t in range(200):
        d = graph.tick(env, float(t))
        assert d.command is marker
    del d
    gc.collect()
    assert sys.getrefcount(env) == before_env
    # The graph keeps the last command until the next tick (one reference at most).
    assert sys.getrefcount(marker) <= before_marker + 1


def test_behaviors_stay_alive_while_their_graph_lives_and_are_released_with_it():
    root, follow, _ = experiment()
    ref = weakref.ref(follow)
    graph = arbiter.Graph(root)
    del root, follow
    gc.collect()
    assert ref() is not None
    assert graph.tick({"FollowEgoLane": {"inv": True}}, 0.0).behavior == "FollowEgoLane"
    del graph
    gc.collect()
    assert ref() is None


def test_tracing_off_gives_no_trace_and_the_same_decisions():
    root, _, _ = experiment()
    graph = arbiter.Graph(root, trace=False)
    d = graph.tick({"ParkNearGoal": {"inv": True}}, 0.0)
    assert d.behavior == "ParkNearGoal" and d.trace is None


def test_trace_json_is_the_jsonl_line_and_the_dict_adds_names():
    import json

    root, _, _ = experiment()
    graph = arbiter.Graph(root)
    d = graph.tick({}, 0.5)
    line = json.loads(d.trace_json())
    as_dict = d.trace
    for node in as_dict["nodes"]:
        node.pop("name")
    assert line == as_dict
    assert line["time"] == 0.5 and line["tick"] == 1
    assert "SafeStop" in d.print_trace()


def test_help_shows_docstrings():
    assert "invocation(env, t)" in arbiter.Behavior.__doc__
    assert "Runs one tick" in arbiter.Graph.tick.__doc__
