"""Python behaviors that read everything from the tick's inputs, exactly as the C++ abstract
behaviors of arbitration/abstract.hpp do: the same graph ticked from C++ (arbiter.AbstractGraph)
and from Python on the same inputs must give the same traces."""

import arbiter


class InputBehavior(arbiter.Behavior):
    """Reads row `index` of the inputs (a list of arbiter.LeafInputs); raises as the C++ one does."""

    def __init__(self, name, index, contracts):
        super().__init__(name, contracts)
        self.index = index

    def invocation(self, rows, t):
        row = rows[self.index]
        if row.fault == "invocation":
            raise RuntimeError("scripted fault in invocation")
        return row.invocation

    def commitment(self, rows, t):
        row = rows[self.index]
        if row.fault == "commitment":
            raise RuntimeError("scripted fault in commitment")
        return row.commitment

    def command(self, rows, t):
        row = rows[self.index]
        if row.fault == "command":
            raise RuntimeError("scripted fault in command")
        return {"leaf": self.index, "accepted": row.accepted, "cost": row.cost}


def verifier(rows, command, t):
    return arbiter.Verdict.accept() if command["accepted"] else arbiter.Verdict.reject("rejected by the tick's inputs")


def python_graph(structure):
    """The graph of `structure` with InputBehavior leaves, node indices as in the structure."""
    names = structure.names
    taken = set()

    def make(name, contracts):
        # Names may repeat across a graph only where lint says so; index by first free match.
        index = next(i for i, n in enumerate(names) if n == name and i not in taken)
        taken.add(index)
        return InputBehavior(name, index, contracts)

    root = arbiter.build_graph(structure, make, lambda name: (lambda rows, cmd, t: cmd["cost"]))
    return arbiter.Graph(root, verifier)
