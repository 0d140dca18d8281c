"""Scenes from the graphs Python users hold, and plans back to their node ids.

from_networkx(G) turns a networkx graph whose nodes carry their position, floor and room as attributes into an
inline sgplan.v1.SceneGraph, and keeps the mapping between the user's node, floor, room and object keys and the
scene's node indices and entity ids:

    scene = sgplan.from_networkx(G, room_names={"k": "kitchen"})
    client.load_scene(scene=scene.scene_graph, scene_id="flat")
    client.compile_mission("flat", f"F {scene.enter_room('k')}", mission_id="m")
    update = client.plan_optimal("flat", "m", start_node=scene.index_of("door"))
    scene.user_path(update)  # ["door", ..., "k1"]

Entity ids are given in order: floors, then rooms, then objects, each in order of first appearance, from 1.
"""

from __future__ import annotations

import math
from typing import Any, Hashable, Mapping, Optional, Sequence

from .client import NodePath, path_nodes
from .v1 import scene_graph_pb2 as graph_pb

# The floor of every node of a graph without floor attributes.
SINGLE_FLOOR = None


class SceneConversionError(ValueError):
    """The graph cannot be a scene; the message names the node, edge, room or object at fault."""


class NetworkxScene:
    """A converted graph: the scene message and the way back to the user's keys."""

    def __init__(self, scene_graph: graph_pb.SceneGraph, node_ids: list, floor_entities: dict,
                 room_entities: dict, object_entities: dict):
        self.scene_graph = scene_graph
        self.node_ids = node_ids              # scene node index -> the user's node
        self.floor_entities = floor_entities  # the user's floor key -> floor entity id
        self.room_entities = room_entities
        self.object_entities = object_entities
        self._index = {node: i for i, node in enumerate(node_ids)}

    def index_of(self, node: Hashable) -> int:
        """The scene node index of one of the user's nodes (e.g. for Plan's start_node)."""
        try:
            return self._index[node]
        except KeyError:
            raise KeyError(f"node {node!r} is not in the converted graph") from None

    def user_path(self, path: NodePath) -> list:
        """A plan's path (a PlanUpdate, Waypoints or node indices) as the user's node keys."""
        return [self.node_ids[i] for i in path_nodes(path)]

    def enter_room(self, room: Hashable) -> str:
        return f"enter(room_{_entity(self.room_entities, room, 'room')})"

    def enter_floor(self, floor: Hashable) -> str:
        return f"enter(floor_{_entity(self.floor_entities, floor, 'floor')})"

    def reach_object(self, obj: Hashable) -> str:
        return f"reach(object_{_entity(self.object_entities, obj, 'object')})"


def from_networkx(graph, *, name: str = "networkx", pos: str = "pos", floor: str = "floor", room: str = "room",
                  weight: str = "weight", room_names: Optional[Mapping[Hashable, str]] = None,
                  objects: Optional[Mapping[Hashable, Mapping[str, Any]]] = None,
                  reach_distance: float = 0.0) -> NetworkxScene:
    """Converts a networkx Graph / DiGraph (or their Multi forms) into a scene.

    Nodes: attribute `pos` is (x, y) or (x, y, z) metres (z 0 when left out); `floor` is any key (a graph
    without it is one floor); `room` any key, None or absent for a node in no room. Edges: attribute `weight`
    is the traversal cost (> 0), absent for the Euclidean length; a Graph's edges go both ways, a DiGraph's one
    way; self loops are left out (they never shorten a path). `room_names` gives rooms their category (e.g.
    "kitchen"; default the key as text), which the LLM reads. `objects` maps an object key to
    {"nodes": [user nodes it can be reached at], "name": category, optional "room", "centre", "size",
    "affordances"}; reach(object) holds at those nodes and at every node of the floor within `reach_distance`
    metres of one (or of the object's box when it has a size).
    """
    node_ids = list(graph.nodes)
    if not node_ids:
        raise SceneConversionError("the graph has no nodes")
    positions = [_position(graph.nodes[n], n, pos) for n in node_ids]
    floor_keys = _floor_keys(graph, node_ids, floor)
    room_keys = [graph.nodes[n].get(room) for n in node_ids]
    floors = _number_keys(floor_keys, first_id=1)
    rooms = _number_keys([r for r in room_keys if r is not None], first_id=1 + len(floors))
    message = graph_pb.SceneGraph(name=name, default_reach_distance=reach_distance)
    for position, floor_key, room_key in zip(positions, floor_keys, room_keys):
        message.nodes.add(position=_vector(position), floor_id=floors[floor_key],
                          room_id=0 if room_key is None else rooms[room_key])
    connected = _add_edges(message, graph, node_ids, room_keys, weight)
    _add_floor_entities(message, floors, floor_keys, positions)
    _add_room_entities(message, rooms, room_keys, floor_keys, floors, positions, connected, room_names or {})
    index = {n: i for i, n in enumerate(node_ids)}
    objects_entities = _add_objects(message, objects or {}, index, room_keys, rooms, floor_keys, floors,
                                    positions, first_id=1 + len(floors) + len(rooms))
    return NetworkxScene(message, node_ids, floors, rooms, objects_entities)


def _position(attributes: Mapping, node: Hashable, key: str) -> tuple:
    value = attributes.get(key)
    if value is None:
        raise SceneConversionError(f"node {node!r} has no '{key}' attribute (its (x, y) or (x, y, z) position)")
    try:
        coordinates = tuple(float(c) for c in value)
    except (TypeError, ValueError):
        raise SceneConversionError(f"node {node!r}: '{key}' = {value!r} is not a sequence of numbers") from None
    if len(coordinates) not in (2, 3) or not all(math.isfinite(c) for c in coordinates):
        raise SceneConversionError(f"node {node!r}: '{key}' = {value!r} is not 2 or 3 finite numbers")
    return coordinates if len(coordinates) == 3 else coordinates + (0.0,)


def _floor_keys(graph, node_ids: list, key: str) -> list:
    keys = [graph.nodes[n].get(key) for n in node_ids]
    missing = [n for n, k in zip(node_ids, keys) if k is None]
    if len(missing) == len(keys):
        return [SINGLE_FLOOR] * len(keys)
    if missing:
        raise SceneConversionError(f"node {missing[0]!r} has no '{key}' attribute, and other nodes have one: "
                                   "give every node its floor, or none")
    return keys


def _number_keys(keys: Sequence[Hashable], first_id: int) -> dict:
    """Entity ids for distinct keys, in order of first appearance."""
    numbered = {}
    for k in keys:
        numbered.setdefault(k, first_id + len(numbered))
    return numbered


def _add_edges(message: graph_pb.SceneGraph, graph, node_ids: list, room_keys: list, weight: str) -> dict:
    """Adds the edges; returns room key -> the room keys an edge crosses to."""
    index = {n: i for i, n in enumerate(node_ids)}
    connected = {}
    for u, v, data in graph.edges(data=True):
        if u == v:
            continue
        cost = data.get(weight)
        if cost is not None:
            cost = float(cost)
            if not (math.isfinite(cost) and cost > 0):
                raise SceneConversionError(f"edge ({u!r}, {v!r}): '{weight}' = {data.get(weight)!r} is not a "
                                           "positive finite cost")
        message.edges.add(source=index[u], target=index[v], cost=cost or 0.0,
                          bidirectional=not graph.is_directed())
        a, b = room_keys[index[u]], room_keys[index[v]]
        if a is not None and b is not None and a != b:
            connected.setdefault(a, set()).add(b)
            connected.setdefault(b, set()).add(a)
    return connected


def _add_floor_entities(message: graph_pb.SceneGraph, floors: dict, floor_keys: list, positions: list) -> None:
    for key, entity_id in floors.items():
        members = [p for p, k in zip(positions, floor_keys) if k == key]
        centre, size = _extent(members)
        message.entities.add(id=entity_id, kind=graph_pb.ENTITY_KIND_FLOOR,
                             name="floor" if key is SINGLE_FLOOR else str(key), centre=centre, size=size)


def _add_room_entities(message: graph_pb.SceneGraph, rooms: dict, room_keys: list, floor_keys: list, floors: dict,
                       positions: list, connected: dict, room_names: Mapping) -> None:
    for key, entity_id in rooms.items():
        members = [i for i, k in enumerate(room_keys) if k == key]
        room_floors = {floor_keys[i] for i in members}
        if len(room_floors) > 1:
            raise SceneConversionError(f"room {key!r} has nodes on several floors ({sorted(map(repr, room_floors))}): "
                                       "a room lies on one floor")
        centre, size = _extent([positions[i] for i in members])
        message.entities.add(id=entity_id, kind=graph_pb.ENTITY_KIND_ROOM, name=str(room_names.get(key, key)),
                             parent_id=floors[floor_keys[members[0]]], centre=centre, size=size,
                             connected_ids=sorted(rooms[r] for r in connected.get(key, ())))


def _add_objects(message: graph_pb.SceneGraph, objects: Mapping, index: dict, room_keys: list, rooms: dict,
                 floor_keys: list, floors: dict, positions: list, first_id: int) -> dict:
    entities = {}
    for key, spec in objects.items():
        members = _object_members(key, spec, index)
        room_key = spec.get("room", next((room_keys[i] for i in members if room_keys[i] is not None), None))
        if room_key is not None and room_key not in rooms:
            raise SceneConversionError(f"object {key!r}: room {room_key!r} has no node")
        parent = rooms[room_key] if room_key is not None else floors[floor_keys[members[0]]]
        centre, _ = _extent([positions[i] for i in members])
        entity = message.entities.add(
            id=first_id + len(entities), kind=graph_pb.ENTITY_KIND_OBJECT, name=str(spec.get("name", key)),
            parent_id=parent, node_indices=members, affordances=list(spec.get("affordances", ())),
            centre=_vector(spec["centre"]) if "centre" in spec else centre)
        if "size" in spec:
            entity.size.CopyFrom(_vector(spec["size"]))
        entities[key] = entity.id
    return entities


def _object_members(key: Hashable, spec: Mapping, index: dict) -> list:
    nodes = list(spec.get("nodes", ()))
    if not nodes:
        raise SceneConversionError(f"object {key!r} has no 'nodes' (the graph nodes it can be reached at)")
    unknown = [n for n in nodes if n not in index]
    if unknown:
        raise SceneConversionError(f"object {key!r}: node {unknown[0]!r} is not in the graph")
    return [index[n] for n in nodes]


def _extent(points: list) -> tuple:
    """(centre, size) as Vector3 messages: the points' mean, and the sides of their bounding box."""
    lows = [min(p[k] for p in points) for k in range(3)]
    highs = [max(p[k] for p in points) for k in range(3)]
    centre = [sum(p[k] for p in points) / len(points) for k in range(3)]
    return _vector(centre), _vector([h - lo for h, lo in zip(highs, lows)])


def _vector(values: Sequence[float]) -> graph_pb.Vector3:
    x, y, z = (float(v) for v in values)
    return graph_pb.Vector3(x=x, y=y, z=z)


def _entity(entities: dict, key: Hashable, kind: str) -> int:
    try:
        return entities[key]
    except KeyError:
        raise KeyError(f"{kind} {key!r} is not in the converted graph (known: {list(entities)[:10]})") from None
