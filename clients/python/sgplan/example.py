"""The demo as a Python program: load the demo building, compile a mission, plan it and print the stream.

Against the server scripts/run.sh starts (its data root holds demo_scene.pb):

    python3 -m sgplan.example

Environment: SGPLAN_SERVER (default 127.0.0.1:50051); SGPLAN_DEMO_SCENE_FILE, a local demo_scene.pb to send
inline instead of loading the server's (`sgplan scene generate --demo demo_scene.pb` writes one); SGPLAN_TOKEN.
"""

from __future__ import annotations

import os
import sys
from typing import Callable, Optional

from . import Client, PlanStatus

# The first mission of scripts/demo.sh: the demo building's ids are fixed by its generator's seed.
MISSION = "F(enter(room_20) & F reach(object_32))"  # the kitchen, then the laptop upstairs
START_NODE = 0
SCENE_ID = "example"  # beside scripts/demo.sh's `demo`, which holds updates of its own


def run_demo(client: Client, scene_file: Optional[str] = None, out: Callable[[str], None] = print):
    """Loads the scene as SCENE_ID, plans MISSION from START_NODE, prints each update and the rooms passed;
    returns the last update."""
    if scene_file:
        info = client.load_scene(local_file=scene_file, scene_id=SCENE_ID)
    else:
        info = client.load_scene(path="demo_scene.pb", scene_id=SCENE_ID)
    out(f"scene {info.scene_id}: {info.num_nodes} nodes, {info.num_floors} floors, {info.num_rooms} rooms, "
        f"{info.num_objects} objects")
    mission = client.compile_mission(SCENE_ID, MISSION, mission_id="example")
    out(f"mission {mission.mission_id}: {mission.formula_infix} ({mission.automaton_states} automaton states)")
    out(f"{'iter':>5} {'cost':>10} {'bound':>7} {'elapsed_s':>10} {'expansions':>11}  status")
    with client.plan(SCENE_ID, "example", start_node=START_NODE) as stream:
        for update in stream:
            out(f"{update.iteration:>5} {update.cost:>10.4f} {update.suboptimality_bound:>7.3f} "
                f"{update.elapsed_s:>10.4f} {update.expansions:>11}  {PlanStatus.Name(update.status)}")
    final = stream.last
    out(f"path: {len(final.path)} waypoints, cost {final.cost:.4f}")
    out("  " + " -> ".join(_rooms_passed(final)))
    return final


def _rooms_passed(update) -> list:
    rooms = []
    for waypoint in update.path:
        name = f"{waypoint.room_name or 'room'} (room_{waypoint.room_id})" if waypoint.room_id else "no room"
        if not rooms or rooms[-1] != name:
            rooms.append(name)
    return rooms


def main() -> int:
    target = os.environ.get("SGPLAN_SERVER", "127.0.0.1:50051")
    with Client(target, token=os.environ.get("SGPLAN_TOKEN") or None) as client:
        client.wait_until_ready()
        final = run_demo(client, scene_file=os.environ.get("SGPLAN_DEMO_SCENE_FILE"))
    return 0 if final.status == PlanStatus.OPTIMAL else 1


if __name__ == "__main__":
    sys.exit(main())
