"""Mission calls: compile, translate through the replay LLM, guidance generated and imported."""

import ast

import grpc
import pytest

import processes

GROUNDED_TEXT = "Go to the kitchen on the ground floor, then reach the laptop in the office upstairs."


def test_compile_mission_in_each_syntax(sgplan, client, demo_scene):
    infix = client.compile_mission("demo", "F(enter(room_20) & F reach(object_32))", mission_id="infix")
    prefix = client.compile_mission("demo", infix.formula_prefix, syntax="SPOT_PREFIX", mission_id="prefix")
    aliased = client.compile_mission("demo", "F(p1 & F p2)", syntax=sgplan.FormulaSyntax.INFIX,
                                     propositions={"p1": "enter(room_20)", "p2": "reach(object_32)"},
                                     mission_id="aliased")
    assert infix.co_safe and infix.automaton_states >= 2
    assert sorted(infix.propositions) == ["enter(room_20)", "reach(object_32)"]
    assert prefix.formula_infix == aliased.formula_infix == infix.formula_infix
    assert hoa_body(prefix) == hoa_body(infix) and infix.automaton_hoa.startswith("HOA: v1")
    assert len(infix.remaining_mission) == infix.automaton_states


def test_a_bad_formula_is_invalid_argument(sgplan, client, demo_scene):
    with pytest.raises(sgplan.SgplanError) as raised:
        client.compile_mission("demo", "F (", mission_id="bad")
    assert raised.value.code == grpc.StatusCode.INVALID_ARGUMENT and raised.value.method == "CompileMission"
    with pytest.raises(ValueError, match="WORD_PREFIX"):
        client.compile_mission("demo", "F a", syntax="LISP")


def test_translate_mission_through_the_llm(sgplan, client, demo_scene, recorded_llm_replies):
    mission = client.translate_mission("demo", GROUNDED_TEXT, mission_id="translated")
    grounded = next(r["reply"] for r in recorded_llm_replies if r["when_contains"] == GROUNDED_TEXT)
    words = next(r["reply"] for r in recorded_llm_replies if r["when_contains"] == f"Mission: {grounded}")
    expected = client.compile_mission("demo", " ".join(ast.literal_eval(words)), syntax="WORD_PREFIX",
                                      mission_id="expected")
    assert mission.grounded_text == grounded
    assert mission.formula_infix == expected.formula_infix
    assert hoa_body(mission) == hoa_body(expected)
    assert [a.stage for a in mission.attempts if a.accepted] == ["grounding", "translation"]
    assert mission.llm_usage.requests == 2 and mission.llm_usage.total_tokens > 0
    assert client.plan_optimal("demo", "translated", start_node=0).status == sgplan.PlanStatus.OPTIMAL


def test_translate_without_an_llm_is_failed_precondition(sgplan, paths, data_root, tmp_path):
    process = processes.sgplan_server(paths.server_bin, tmp_path / "server.log", "--data-root", data_root)
    process.start()
    try:
        with sgplan.Client(process.address) as client:
            client.load_scene(path="demo_scene.pb", scene_id="demo")
            with pytest.raises(sgplan.SgplanError) as raised:
                client.translate_mission("demo", GROUNDED_TEXT)
    finally:
        process.stop()
    assert raised.value.code == grpc.StatusCode.FAILED_PRECONDITION and raised.value.method == "TranslateMission"


def test_guidance_generated_then_imported(sgplan, client, demo_scene, data_root):
    info, mission = demo_scene
    generated = client.guidance("demo", mission.mission_id, include_yaml=True)
    assert not generated.imported and generated.prompts_sent > 0
    assert generated.prompts_answered == generated.prompts_sent and generated.prompts_failed == 0
    assert len(generated.entries) == generated.prompts_sent
    assert {e.room_id for e in generated.entries} <= _room_ids(sgplan, data_root / "demo_scene.pb")
    imported = client.guidance("demo", mission.mission_id, reference_guide_yaml=generated.guide_yaml)
    assert imported.imported and imported.prompts_sent == 0
    assert [(e.room_id, e.automaton_state) for e in imported.entries] == \
        [(e.room_id, e.automaton_state) for e in generated.entries]


def hoa_body(mission) -> str:
    """The automaton without its `name:` line, which is the mission id."""
    return "\n".join(line for line in mission.automaton_hoa.splitlines() if not line.startswith("name:"))


def _room_ids(sgplan, scene_file) -> set:
    graph = sgplan.scene_graph_pb2.SceneGraph.FromString(scene_file.read_bytes())
    return {e.id for e in graph.entities if e.kind == sgplan.scene_graph_pb2.ENTITY_KIND_ROOM}
