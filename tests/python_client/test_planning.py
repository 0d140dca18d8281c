"""Planning calls: the plan stream and plan_optimal, starts and progress, cancellation, validate, render, stats."""

import subprocess
import time

import grpc
import pytest

# Goals of the long mission: enough unordered ones (10: a 1024-state automaton) that a plan on a mid-size
# building searches for about a second after its first path, leaving time to cancel it mid-stream.
LONG_MISSION_GOALS = 10


def test_plan_streams_improving_solutions_to_the_optimum(sgplan, client, demo_scene):
    updates = list(client.plan("demo", "demo-1", start_node=0, config="ALL"))
    statuses = [sgplan.PlanStatus.Name(u.status) for u in updates]
    assert statuses[-1] == "OPTIMAL" and set(statuses[:-1]) <= {"IMPROVED"}
    costs = [u.cost for u in updates]
    assert costs == sorted(costs, reverse=True)
    final = updates[-1]
    assert final.suboptimality_bound == 1.0 and final.path[0].node == 0
    assert all(u.suboptimality_bound >= 1.0 for u in updates)
    check = client.validate("demo", "demo-1", final, claimed_cost=final.cost)
    assert check.valid and check.accepted and check.cost == pytest.approx(final.cost, rel=1e-9)
    assert client.plan_optimal("demo", "demo-1", start_node=0, config="NO_LLM").cost == pytest.approx(final.cost)


def test_every_kind_of_start_and_progress(sgplan, client, demo_scene):
    final = client.plan_optimal("demo", "demo-1", start_node=0)
    first = final.path[0]
    from_cell = client.plan_optimal("demo", "demo-1", start_cell=(first.cell.row, first.cell.col, first.cell.floor))
    from_position = client.plan_optimal("demo", "demo-1",
                                        start_position=(first.position.x, first.position.y, first.position.z))
    assert from_cell.cost == pytest.approx(final.cost) and from_position.cost == pytest.approx(final.cost)
    half = len(final.path) // 2
    driven = [w.node for w in final.path[:half]]
    rest = client.plan_optimal("demo", "demo-1", travelled=driven)
    assert rest.path[0].node == driven[-1]
    whole = driven + [w.node for w in rest.path[1:]]
    assert client.validate("demo", "demo-1", whole).accepted
    midway = final.path[half - 1]
    resumed = client.plan_optimal("demo", "demo-1", start_node=midway.node, from_state=midway.automaton_state)
    assert resumed.status == sgplan.PlanStatus.OPTIMAL and resumed.path[0].node == midway.node
    assert rest.cost == pytest.approx(resumed.cost)


def test_plan_arguments_are_checked_before_sending(sgplan, client):
    with pytest.raises(ValueError, match="give a start"):
        client.plan("demo", "demo-1")
    with pytest.raises(ValueError, match="at most one"):
        client.plan("demo", "demo-1", start_node=0, start_position=(0, 0, 0))
    with pytest.raises(ValueError, match="NO_LLM"):
        client.plan("demo", "demo-1", start_node=0, config="FASTEST")


def test_a_plan_error_is_raised_from_the_stream(sgplan, client, demo_scene):
    stream = client.plan("demo", "no-such-mission", start_node=0)
    with pytest.raises(sgplan.SgplanError) as raised:
        next(stream)
    assert raised.value.code == grpc.StatusCode.NOT_FOUND and raised.value.method == "Plan"
    assert stream.done


def test_validate_says_why_a_path_is_wrong(client, demo_scene):
    final = client.plan_optimal("demo", "demo-1", start_node=0)
    not_a_path = client.validate("demo", "demo-1", [final.path[0].node, final.path[-1].node])
    assert not not_a_path.valid and not_a_path.reason
    unfinished = client.validate("demo", "demo-1", final.path[:2])
    assert not unfinished.valid and not unfinished.accepted and "not accepting" in unfinished.reason
    assert unfinished.reason != not_a_path.reason


@pytest.mark.parametrize("image_format, magic", [("svg", b"<"), ("png", b"\x89PNG")])
def test_render_writes_one_image_per_floor(client, demo_scene, tmp_path, image_format, magic):
    info, _ = demo_scene
    final = client.plan_optimal("demo", "demo-1", start_node=0)
    written = client.render("demo", "demo-1", final, tmp_path / "render", image_format=image_format)
    assert len(written) == info.num_floors
    for path in written:
        assert path.parent == tmp_path / "render" and path.suffix == f".{image_format}"
        assert path.name.startswith("demo_floor_") and path.read_bytes().startswith(magic)


def test_stats_count_the_calls_made(sgplan, client, demo_scene):
    before = _calls(client.stats(), "ListScenes")
    client.scenes()
    client.scenes()
    stats = client.stats()
    assert _calls(stats, "ListScenes") == before + 2
    assert stats.scenes_loaded >= 1 and stats.uptime_s > 0 and stats.plans_started >= stats.plans_finished


@pytest.fixture(scope="module")
def long_mission(sgplan, paths, client_for_module, data_root):
    """A mid-size generated building with a mission whose plan runs long enough to be cancelled mid-stream."""
    scene_file = data_root / "mid.pb"
    subprocess.run([str(paths.cli_bin), "scene", "generate", "--nodes", "150000", "--floors", "3", "--seed", "5",
                    str(scene_file)], check=True, capture_output=True, timeout=120)
    graph = sgplan.scene_graph_pb2.SceneGraph.FromString(scene_file.read_bytes())
    objects = sorted(e.id for e in graph.entities if e.kind == sgplan.scene_graph_pb2.ENTITY_KIND_OBJECT)
    goals = objects[::max(1, len(objects) // LONG_MISSION_GOALS)][:LONG_MISSION_GOALS]
    client_for_module.load_scene(path="mid.pb", scene_id="mid")
    formula = " & ".join(f"F reach(object_{g})" for g in goals)
    client_for_module.compile_mission("mid", formula, mission_id="long", timeout_s=120)
    return len(graph.nodes)


@pytest.fixture(scope="module")
def client_for_module(sgplan, server):
    with sgplan.Client(server.address) as c:
        yield c


def test_cancel_mid_stream_frees_the_plan(sgplan, client, long_mission):
    cancelled_before = _calls(client.stats(), "Plan", "CANCELLED")
    stream = client.plan("mid", "long", start_node=0, config="NO_LLM")
    first = next(stream)
    assert first.status == sgplan.PlanStatus.IMPROVED
    stream.cancel()
    assert all(u.status == sgplan.PlanStatus.IMPROVED for u in stream)
    assert stream.cancelled and stream.done
    stats = _wait_until_no_plans(client)
    assert stats.plans_started == stats.plans_finished
    assert _calls(stats, "Plan", "CANCELLED") == cancelled_before + 1


def test_leaving_a_plan_block_early_cancels_it(sgplan, client, long_mission):
    cancelled_before = _calls(client.stats(), "Plan", "CANCELLED")
    with client.plan("mid", "long", start_node=long_mission // 2, config="NO_LLM") as stream:
        for update in stream:
            break
    assert update.status == sgplan.PlanStatus.IMPROVED and stream.cancelled
    _wait_until_no_plans(client)
    assert _calls(client.stats(), "Plan", "CANCELLED") == cancelled_before + 1


def _calls(stats, method: str, code: str = "") -> int:
    for entry in stats.methods:
        if entry.method.rsplit("/", 1)[-1] == method:
            return entry.calls_by_code.get(code, 0) if code else entry.calls
    return 0


def _wait_until_no_plans(client, timeout_s: float = 10.0):
    """Stats once no plan runs or waits (the server frees a cancelled plan at its next update)."""
    deadline = time.monotonic() + timeout_s
    while True:
        stats = client.stats()
        if stats.plans_running == 0 and stats.plans_queued == 0:
            return stats
        assert time.monotonic() < deadline, f"plans still running after {timeout_s} s: {stats}"
        time.sleep(0.02)
