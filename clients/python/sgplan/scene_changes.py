"""Builders of UpdateScene changes: block or unblock nodes, close or open the passage between two rooms, scale costs.

    client.update_scene("demo", [close_passage(20, 2), block(region=disk(floor_id=1, x=3.0, y=4.5, radius=1.0))],
                        note="door 20-2 closed, spill near the stairs")

A region is every node of one floor inside a disk or an axis-aligned box, in the floor's metres.
"""

from __future__ import annotations

from typing import Iterable, Optional

from .v1 import scene_planner_pb2 as pb


def disk(floor_id: int, x: float, y: float, radius: float) -> pb.Region:
    return pb.Region(floor_id=floor_id, disk=pb.Disk(x=x, y=y, radius=radius))


def box(floor_id: int, min_x: float, min_y: float, max_x: float, max_y: float) -> pb.Region:
    return pb.Region(floor_id=floor_id, box=pb.Box(min_x=min_x, min_y=min_y, max_x=max_x, max_y=max_y))


def block(nodes: Iterable[int] = (), region: Optional[pb.Region] = None) -> pb.SceneChange:
    """The nodes (and those of the region) lose all their edges until unblocked."""
    return pb.SceneChange(block=_node_set(nodes, region))


def unblock(nodes: Iterable[int] = (), region: Optional[pb.Region] = None) -> pb.SceneChange:
    return pb.SceneChange(unblock=_node_set(nodes, region))


def close_passage(room_a: int, room_b: int) -> pb.SceneChange:
    """Every edge between the two rooms is removed, both ways (a door closes)."""
    return pb.SceneChange(close_passage=pb.Passage(room_a=room_a, room_b=room_b))


def open_passage(room_a: int, room_b: int) -> pb.SceneChange:
    return pb.SceneChange(open_passage=pb.Passage(room_a=room_a, room_b=room_b))


def scale_costs(region: pb.Region, factor: float) -> pb.SceneChange:
    """Sets the traversal-cost factor of the region's nodes (>= 1; 1 restores the loaded costs)."""
    return pb.SceneChange(scale_costs=pb.CostScale(region=region, factor=factor))


def _node_set(nodes: Iterable[int], region: Optional[pb.Region]) -> pb.NodeSet:
    node_set = pb.NodeSet(nodes=list(nodes))
    if region is not None:
        node_set.region.CopyFrom(region)
    if not node_set.nodes and region is None:
        raise ValueError("give nodes, a region, or both")
    return node_set
