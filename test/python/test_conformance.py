"""Tick semantics against the C++ kernel on the same graphs: every example graph of
examples/graphs ticked by C++ behaviors (arbiter.AbstractGraph, the model the checkers replay)
and by Python behaviors built from the same graph file, on the same random inputs, gives the
same trace, tick by tick (the JSONL lines compared as data)."""

import json
import random

import pytest

import arbiter
from conftest import GRAPHS
from scripted import python_graph

EXAMPLES = sorted(GRAPHS.glob("*.json"))


def random_inputs(rng, size):
    rows = []
    for _ in range(size):
        fault = rng.choices(["none", "invocation", "commitment", "command"], [0.85, 0.05, 0.05, 0.05])[0]
        rows.append(arbiter.LeafInputs(invocation=rng.random() < 0.6, commitment=rng.random() < 0.5,
                                       accepted=rng.random() < 0.85, cost=round(rng.uniform(-30, 10), 1),
                                       fault=fault))
    return arbiter.AbstractInputs(rows)


def test_the_examples_are_there():
    assert len(EXAMPLES) >= 8


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.stem for p in EXAMPLES])
def test_python_behaviors_give_the_traces_of_the_cpp_kernel(path):
    structure = arbiter.load_graph(path)
    cpp = arbiter.AbstractGraph(structure)
    py = python_graph(structure)
    rng = random.Random(path.stem)
    decided = set()
    for tick in range(300):
        inputs = random_inputs(rng, len(structure))
        t = tick * 0.1
        leaf = cpp.tick(inputs, t)
        d = py.tick(inputs, t)
        assert d.leaf == leaf
        assert json.loads(d.trace_json()) == json.loads(cpp.trace_json()), f"tick {tick + 1}"
        decided.add(d.behavior)
    assert len(decided) > 2  # the inputs reach more than one branch of every graph
