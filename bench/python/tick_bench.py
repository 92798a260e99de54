#!/usr/bin/env python3
"""Tick time of the paper's graphs through the Python bindings (docs/performance.md, "Python
bindings"): with C++ behaviors (arbiter.AbstractGraph: the kernel over the abstract behaviors of
bench/arbitration/tick_bench.cpp, called from Python once per tick) and with Python behaviors
(arbiter.Graph over Behavior subclasses reading the same kind of input rows), trace off and on,
and with the trace turned into a dict every tick.

Run from the project root after a build (Debian's python3, the build tree's module):
    PYTHONPATH=build/python /work/tools/heavy /usr/bin/python3 bench/python/tick_bench.py
Prints one Markdown row per case: median CPU time per tick over the repetitions."""

import argparse
import random
import statistics
import sys
import time
from pathlib import Path

import arbiter

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "test" / "python"))
from scripted import python_graph  # noqa: E402  (the behaviors of the conformance test)


def input_rows(size, count=64, seed=7):
    """Random conditions, verdicts and costs, as bench/arbitration's randomInputs (no faults)."""
    rng = random.Random(seed)
    return [arbiter.AbstractInputs([arbiter.LeafInputs(invocation=rng.random() < 0.6, commitment=rng.random() < 0.5,
                                                       accepted=rng.random() < 0.9, cost=rng.uniform(-30, 10))
                                    for _ in range(size)]) for _ in range(count)]


def per_tick(run, ticks, repetitions):
    """Median CPU seconds per tick of `run(ticks)` over the repetitions (after one warm-up)."""
    run(min(ticks, 1000))
    samples = []
    for _ in range(repetitions):
        start = time.process_time()
        run(ticks)
        samples.append((time.process_time() - start) / ticks)
    return statistics.median(samples)


def cases(path, rows):
    structure = arbiter.load_graph(path)
    cpp = arbiter.AbstractGraph(structure)
    py = python_graph(structure)
    n = len(rows)

    def cpp_ticks(trace):
        def run(ticks):
            cpp.tracing = trace
            for k in range(ticks):
                cpp.tick(rows[k % n], 0.1 * k)
        return run

    def py_ticks(trace, as_dict=False):
        def run(ticks):
            py.tracing = trace
            for k in range(ticks):
                d = py.tick(rows[k % n], 0.1 * k)
                if as_dict:
                    d.trace
        return run

    return len(structure), [
        ("C++ behaviors (AbstractGraph)", "off", cpp_ticks(False)),
        ("C++ behaviors (AbstractGraph)", "on", cpp_ticks(True)),
        ("Python behaviors", "off", py_ticks(False)),
        ("Python behaviors", "on", py_ticks(True)),
        ("Python behaviors, trace as dict", "on", py_ticks(True, True)),
    ]


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--ticks", type=int, default=20000, help="ticks per repetition (default 20000)")
    parser.add_argument("--repetitions", type=int, default=5)
    args = parser.parse_args()
    print("| graph | behaviors | trace | median CPU time per tick |")
    print("|---|---|---|---|")
    for name in ("paper-experiment", "paper-automated-driving"):
        path = ROOT / "examples" / "graphs" / f"{name}.json"
        nodes, runs = cases(path, input_rows(len(arbiter.load_graph(path))))
        for label, trace, run in runs:
            ticks = args.ticks if "dict" not in label else max(1, args.ticks // 4)
            t = per_tick(run, ticks, args.repetitions)
            print(f"| {name} ({nodes} nodes) | {label} | {trace} | {t * 1e6:.2f} µs |", flush=True)


if __name__ == "__main__":
    main()
