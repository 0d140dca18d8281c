"""from_networkx: a user's graph -> inline scene -> plan, equal to the tests' own product Dijkstra, with the path
in the user's node ids; and the converter's refusals."""

import math
import random
import re

import networkx as nx
import pytest

import product_oracle

COLS, ROWS = 12, 8
FLOORS = (("ground", 0.0), ("upper", 3.0))


def ground_room(i, j):
    if j == 0 and 4 <= i < 8:
        return None  # a porch in no room
    if i < 4:
        return "kitchen"
    if i < 8:
        return "hall"
    return "bath" if j < 4 else "living"


def upper_room(i, j):
    if i < 6:
        return "office"
    return "bedroom" if j < 4 else "landing"


# Cells whose edges may cross between rooms: the doors.
DOORS = {"ground": {(3, 3), (4, 3), (7, 1), (8, 1), (7, 6), (8, 6), (5, 0), (5, 1)},
         "upper": {(5, 2), (6, 2), (5, 6), (6, 6), (9, 3), (9, 4)}}


def building(seed: int) -> nx.Graph:
    """Two floors of jittered grid cells in rooms, doors between rooms, stairs; some edges weighted."""
    rng = random.Random(seed)
    graph = nx.Graph()
    for floor, z in FLOORS:
        room_of = ground_room if floor == "ground" else upper_room
        for i in range(COLS):
            for j in range(ROWS):
                graph.add_node(f"{floor}/{i},{j}", pos=(i + rng.uniform(-0.2, 0.2), j + rng.uniform(-0.2, 0.2), z),
                               floor=floor, room=room_of(i, j))
        for i in range(COLS):
            for j in range(ROWS):
                for di, dj in ((1, 0), (0, 1), (1, 1)):
                    if i + di < COLS and j + dj < ROWS:
                        _connect(graph, rng, floor, (i, j), (i + di, j + dj))
    graph.add_edge(f"ground/{COLS - 1},{ROWS - 1}", f"upper/{COLS - 1},{ROWS - 1}", weight=4.0)  # stairs
    return graph


def _connect(graph, rng, floor, a, b):
    u, v = f"{floor}/{a[0]},{a[1]}", f"{floor}/{b[0]},{b[1]}"
    if graph.nodes[u]["room"] != graph.nodes[v]["room"] and not {a, b} <= DOORS[floor]:
        return
    if rng.random() < 0.3:
        graph.add_edge(u, v, weight=math.dist(graph.nodes[u]["pos"], graph.nodes[v]["pos"]) * rng.uniform(1, 2.5))
    else:
        graph.add_edge(u, v)


OBJECTS = {"mug": {"nodes": ["ground/1,1", "ground/1,2"], "name": "mug"},
           "towel": {"nodes": ["ground/10,1"], "name": "towel", "affordances": ["dry hands"]},
           "book": {"nodes": ["upper/2,5"], "name": "book"}}


def test_a_networkx_building_plans_to_the_oracle_optimum(sgplan, client):
    graph = building(seed=7)
    scene = sgplan.from_networkx(graph, name="flat", objects=OBJECTS, room_names={"bath": "bathroom"})
    info = client.load_scene(scene=scene.scene_graph, scene_id="networkx")
    assert (info.num_nodes, info.num_floors, info.num_rooms, info.num_objects) == (len(graph), 2, 7, 3)
    missions = {
        "kitchen-then-book": f"F({scene.enter_room('kitchen')} & F {scene.reach_object('book')}) & "
                             f"G !{scene.enter_room('bedroom')}",
        "mug-towel-upstairs": f"F {scene.reach_object('mug')} & F {scene.reach_object('towel')} & "
                              f"F {scene.enter_floor('upper')}",
    }
    rng = random.Random(11)
    starts = rng.sample([n for n in graph if graph.nodes[n]["room"] != "bedroom"], 3)
    for mission_id, formula in missions.items():
        mission = client.compile_mission("networkx", formula, mission_id=mission_id)
        automaton = product_oracle.parse_hoa(mission.automaton_hoa)
        labels = node_labels(graph, scene, automaton)
        adjacency = adjacency_of(graph, scene)
        for start in starts:
            update = client.plan_optimal("networkx", mission_id, start_node=scene.index_of(start))
            expected_cost, _ = product_oracle.optimal_path(adjacency, labels, automaton, scene.index_of(start))
            assert update.status == sgplan.PlanStatus.OPTIMAL, update.message
            assert update.cost == pytest.approx(expected_cost, rel=1e-9, abs=1e-9), (mission_id, start)
            path = scene.user_path(update)
            assert path[0] == start and all(graph.has_edge(u, v) for u, v in zip(path, path[1:]))
            assert sum(edge_cost(graph, u, v) for u, v in zip(path, path[1:])) == pytest.approx(update.cost)
            assert product_oracle.accepts(automaton, labels, [scene.index_of(n) for n in path])
    client.delete_scene("networkx")


def test_one_way_edges_of_a_digraph(sgplan, client):
    graph = nx.DiGraph()
    for name, x, room in (("a", 0.0, "A"), ("b", 1.0, "B"), ("c", 2.0, "C")):
        graph.add_node(name, pos=(x, 0.0), room=room)
    graph.add_edges_from([("a", "b"), ("b", "c"), ("c", "a")])
    scene = sgplan.from_networkx(graph)
    client.load_scene(scene=scene.scene_graph, scene_id="one-way")
    client.compile_mission("one-way", f"F {scene.enter_room('B')}", mission_id="to-b")
    update = client.plan_optimal("one-way", "to-b", start_node=scene.index_of("c"))
    assert scene.user_path(update) == ["c", "a", "b"] and update.cost == pytest.approx(3.0)
    client.delete_scene("one-way")


def test_the_converter_names_what_is_wrong(sgplan):
    error = sgplan.SceneConversionError
    no_position = nx.Graph([(1, 2)])
    with pytest.raises(error, match="node 1 has no 'pos'"):
        sgplan.from_networkx(no_position)
    mixed_floors = _line(floors=["f0", None])
    with pytest.raises(error, match="node 1 has no 'floor'"):
        sgplan.from_networkx(mixed_floors)
    split_room = _line(floors=["f0", "f1"], rooms=["r", "r"])
    with pytest.raises(error, match="room 'r' has nodes on several floors"):
        sgplan.from_networkx(split_room)
    bad_weight = _line()
    bad_weight.edges[0, 1]["weight"] = -1
    with pytest.raises(error, match=r"edge \(0, 1\): 'weight' = -1"):
        sgplan.from_networkx(bad_weight)
    with pytest.raises(error, match="object 'cup': node 9 is not in the graph"):
        sgplan.from_networkx(_line(), objects={"cup": {"nodes": [9]}})
    with pytest.raises(KeyError, match="room 'attic'"):
        sgplan.from_networkx(_line()).enter_room("attic")


def _line(floors=(None, None), rooms=(None, None)) -> nx.Graph:
    graph = nx.Graph()
    for n, (floor, room) in enumerate(zip(floors, rooms)):
        graph.add_node(n, pos=(float(n), 0.0), **({"floor": floor} if floor else {}), room=room)
    graph.add_edge(0, 1)
    return graph


def edge_cost(graph, u, v) -> float:
    weight = graph.edges[u, v].get("weight")
    return weight if weight is not None else math.dist(_xyz(graph.nodes[u]["pos"]), _xyz(graph.nodes[v]["pos"]))


def _xyz(pos) -> tuple:
    return tuple(pos) + (0.0,) * (3 - len(pos))


def adjacency_of(graph, scene) -> list:
    """Scene node index -> [(index, cost)], both ways for an undirected graph."""
    adjacency = [[] for _ in scene.node_ids]
    for u, v in graph.edges:
        adjacency[scene.index_of(u)].append((scene.index_of(v), edge_cost(graph, u, v)))
        if not graph.is_directed():
            adjacency[scene.index_of(v)].append((scene.index_of(u), edge_cost(graph, u, v)))
    return adjacency


def node_labels(graph, scene, automaton) -> list:
    """Per scene node, the automaton's APs true there, from the user's attributes (reach: the object's nodes)."""
    by_id = {("room", i): k for k, i in scene.room_entities.items()}
    by_id.update({("floor", i): k for k, i in scene.floor_entities.items()})
    by_id.update({("object", i): k for k, i in scene.object_entities.items()})
    holds = []
    for proposition in automaton.propositions:
        kind, entity = re.fullmatch(r"(?:enter|reach)\((room|floor|object)_(\d+)\)", proposition).groups()
        key = by_id[(kind, int(entity))]
        if kind == "object":
            holds.append(set(OBJECTS[key]["nodes"]))
        else:
            holds.append({n for n in graph if graph.nodes[n].get(kind) == key})
    return [frozenset(ap for ap, nodes in enumerate(holds) if n in nodes) for n in scene.node_ids]
