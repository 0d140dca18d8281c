"""The tests' own optimum: plain Dijkstra over graph x automaton, written apart from the server's planner.

The automaton is the mission's `automaton_hoa` (HOA v1, state-based acceptance, labels over AP indices) read as a
finite-word automaton, as core/plan/dijkstra_oracle.cc reads it: the run starts in the start state after
reading the start node's label, each step to a node reads that node's label, and a path is accepted when its run
ends in an accepting state; the optimum is the cheapest such path.
"""

import heapq
import re
from dataclasses import dataclass

QUOTED = re.compile(r'"((?:[^"\\]|\\.)*)"')


@dataclass
class Automaton:
    propositions: list   # AP names, by index
    start: int
    accepting: set
    transitions: dict    # state -> [(cubes, target)]; a cube is [(ap index, wanted truth)]

    def next(self, state: int, true_aps: frozenset) -> int:
        for cubes, target in self.transitions[state]:
            if any(all((ap in true_aps) == wanted for ap, wanted in cube) for cube in cubes):
                return target
        raise ValueError(f"state {state} has no transition for {sorted(true_aps)} (the HOA says 'complete')")


def parse_hoa(text: str) -> Automaton:
    header, _, body = text.partition("--BODY--")
    fields = dict(line.split(":", 1) for line in header.splitlines() if ":" in line)
    propositions = QUOTED.findall(fields["AP"])
    automaton = Automaton(propositions, int(fields["Start"]), set(), {})
    state = None
    for line in body.replace("--END--", "").splitlines():
        line = line.strip()
        if line.startswith("State:"):
            match = re.fullmatch(r"State:\s*(\d+)(.*)", line)
            state = int(match.group(1))
            automaton.transitions[state] = []
            if "{" in match.group(2):
                automaton.accepting.add(state)
        elif line.startswith("["):
            label, target = re.fullmatch(r"\[(.*)\]\s*(\d+)", line).groups()
            automaton.transitions[state].append((_cubes(label), int(target)))
    return automaton


def _cubes(label: str) -> list:
    """'0&!1 | 2' -> [[(0, True), (1, False)], [(2, True)]]; 't' is one empty cube, 'f' none."""
    label = label.strip()
    if label == "t":
        return [[]]
    if label == "f":
        return []
    cubes = []
    for term in label.split("|"):
        cube = []
        for literal in term.split("&"):
            literal = literal.strip()
            cube.append((int(literal.lstrip("!")), not literal.startswith("!")))
        cubes.append(cube)
    return cubes


def optimal_path(adjacency: list, labels: list, automaton: Automaton, start: int):
    """(cost, node indices) of the cheapest accepted path from `start`, or None when none exists.

    adjacency[v] lists (w, cost); labels[v] is the frozenset of AP indices true at v."""
    q0 = automaton.next(automaton.start, labels[start])
    best = {(start, q0): 0.0}
    parent = {(start, q0): None}
    queue = [(0.0, start, q0)]
    while queue:
        cost, v, q = heapq.heappop(queue)
        if cost > best[(v, q)]:
            continue
        if q in automaton.accepting:
            return cost, _walk_back(parent, (v, q))
        for w, edge_cost in adjacency[v]:
            step = (w, automaton.next(q, labels[w]))
            if cost + edge_cost < best.get(step, float("inf")):
                best[step] = cost + edge_cost
                parent[step] = (v, q)
                heapq.heappush(queue, (cost + edge_cost, *step))
    return None


def _walk_back(parent: dict, state) -> list:
    nodes = []
    while state is not None:
        nodes.append(state[0])
        state = parent[state]
    return nodes[::-1]


def accepts(automaton: Automaton, labels: list, path: list) -> bool:
    state = automaton.start
    for v in path:
        state = automaton.next(state, labels[v])
    return state in automaton.accepting
