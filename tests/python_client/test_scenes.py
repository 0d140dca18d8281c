"""Scene calls: load_scene from a server path, an inline message and a local file; list, get, delete, update,
and the scene map."""

import grpc
import pytest


def test_the_three_sources_load_the_same_scene(sgplan, client, data_root):
    local_file = data_root / "demo_scene.pb"
    by_path = client.load_scene(path="demo_scene.pb", scene_id="by-path")
    message = sgplan.scene_graph_pb2.SceneGraph.FromString(local_file.read_bytes())
    inline = client.load_scene(scene=message, scene_id="inline")
    sent = client.load_scene(local_file=local_file, scene_id="sent")
    assert [by_path.scene_id, inline.scene_id, sent.scene_id] == ["by-path", "inline", "sent"]
    assert by_path.digest and by_path.digest == inline.digest == sent.digest
    assert by_path.num_nodes == inline.num_nodes == sent.num_nodes == len(message.nodes)
    floors = sum(1 for e in message.entities if e.kind == sgplan.scene_graph_pb2.ENTITY_KIND_FLOOR)
    assert by_path.num_floors == floors
    for scene_id in ("by-path", "inline", "sent"):
        assert client.delete_scene(scene_id)


def test_load_scene_wants_exactly_one_source(sgplan, client):
    with pytest.raises(ValueError, match="exactly one of"):
        client.load_scene(scene_id="none")
    with pytest.raises(ValueError, match="exactly one of"):
        client.load_scene(path="a.pb", local_file="b.pb")
    with pytest.raises(TypeError, match="SceneGraph"):
        client.load_scene(scene={"nodes": []})
    with pytest.raises(ValueError, match="REFERENCE_GRID"):
        client.load_scene(path="demo_scene.pb", format="NO_SUCH_FORMAT")


def test_a_path_outside_the_data_roots_is_refused_with_its_code(sgplan, client):
    with pytest.raises(sgplan.SgplanError) as raised:
        client.load_scene(path="/etc/passwd", scene_id="outside")
    assert raised.value.method == "LoadScene"
    assert raised.value.code in (grpc.StatusCode.INVALID_ARGUMENT, grpc.StatusCode.PERMISSION_DENIED,
                                 grpc.StatusCode.NOT_FOUND)
    assert raised.value.code_name == raised.value.code.name
    assert raised.value.details in str(raised.value)


def test_list_get_and_delete(sgplan, client, demo_scene):
    info, _ = demo_scene
    listed = {s.scene_id: s for s in client.scenes()}
    assert listed["demo"].digest == info.digest
    shown = client.get_scene("demo")
    assert shown.num_rooms == info.num_rooms and "rooms" in shown.attribute_hierarchy_yaml
    client.load_scene(path="demo_scene.pb", scene_id="short-lived")
    assert client.delete_scene("short-lived") is True
    assert "short-lived" not in {s.scene_id for s in client.scenes()}
    for gone in (client.get_scene, client.delete_scene):
        with pytest.raises(sgplan.SgplanError) as raised:
            gone("short-lived")
        assert raised.value.code == grpc.StatusCode.NOT_FOUND


def test_update_scene_makes_versions(sgplan, client, demo_scene):
    changes = sgplan.scene_changes
    client.load_scene(path="demo_scene.pb", scene_id="updated")
    plan = client.plan_optimal("demo", "demo-1", start_node=0)
    rooms = [w.room_id for w in plan.path]
    door = next((a, b) for a, b in zip(rooms, rooms[1:]) if a and b and a != b)
    first = client.update_scene("updated", [changes.close_passage(*door)], note="door closed")
    assert first.version == 1 and first.updates[-1].note == "door closed"
    assert first.updates[-1].edges_removed > 0 and first.digest != first.loaded_digest
    region = changes.disk(floor_id=plan.path[0].floor_id, x=plan.path[0].position.x, y=plan.path[0].position.y,
                          radius=0.5)
    second = client.update_scene("updated", [changes.open_passage(*door), changes.scale_costs(region, 2.0)],
                                 expected_version=1)
    assert second.version == 2 and second.updates[-1].edges_scaled > 0
    with pytest.raises(sgplan.SgplanError) as stale:
        client.update_scene("updated", [changes.block(nodes=[plan.path[0].node])], expected_version=1)
    assert stale.value.code == grpc.StatusCode.ABORTED
    assert client.get_scene("updated").version == 2
    client.delete_scene("updated")


def test_scene_changes_need_a_target(sgplan):
    with pytest.raises(ValueError, match="nodes, a region"):
        sgplan.scene_changes.block()


def test_scene_map_draws_every_floor(sgplan, client, demo_scene):
    info, _ = demo_scene
    scene_map = client.scene_map("demo", max_outline_points=8)
    assert scene_map.scene_id == "demo" and len(scene_map.floors) == info.num_floors
    rooms = [room for floor in scene_map.floors for room in floor.rooms]
    assert len(rooms) == info.num_rooms and all(4 <= len(room.outline) <= 8 for room in rooms)
    assert sum(floor.num_nodes for floor in scene_map.floors) == info.num_nodes


def test_a_spark_dsg_file_is_sent_inline_and_plans_by_its_node_symbols(sgplan, client, paths):
    dsg = paths.shared_dir / "data" / "spark-dsg"
    if not dsg.is_dir():
        pytest.skip(f"{dsg} is absent: the shared Spark-DSG data is not mounted")
    info = client.load_scene(local_file=dsg / "apartment_igx_dsg.json", scene_id="apartment",
                             label_space_yaml=(dsg / "uhumans2_apartment_label_space.yaml").read_text())
    assert info.num_rooms > 0 and info.num_components > 1
    shown = client.get_scene("apartment")
    assert len(shown.node_symbols) == info.num_nodes and shown.node_symbols[0].startswith("p(")
    rooms = sorted(room.room_id for floor in client.scene_map("apartment").floors for room in floor.rooms)
    planned = []
    for room in rooms:  # the place graph falls apart: some rooms are out of reach of place 0
        client.compile_mission("apartment", f"F enter(room_{room})", mission_id=f"to-{room}")
        update = client.plan_optimal("apartment", f"to-{room}", start_node=0)
        assert update.status in (sgplan.PlanStatus.OPTIMAL, sgplan.PlanStatus.INFEASIBLE), update.message
        if update.status == sgplan.PlanStatus.OPTIMAL:
            assert update.path[-1].room_id == room
            assert [w.node_symbol for w in update.path] == [shown.node_symbols[w.node] for w in update.path]
            planned.append(len(update.path))
    assert max(planned) > 1
    client.delete_scene("apartment")
