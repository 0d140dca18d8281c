"""sgplan.Client: one method per ScenePlanner RPC, with deadlines, retries of read-only calls and typed answers.

Answers are the sgplan.v1 protobuf messages (typed by their .pyi stubs; field meanings in proto/sgplan/v1/).
A failed call raises SgplanError with the gRPC code and the server's message; invalid arguments caught before
sending raise ValueError or TypeError.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any, Iterable, Mapping, Optional, Sequence, Tuple, Union

import grpc

from . import channel as channels
from .errors import SgplanError
from .plan_stream import PlanStream
from .retry import NO_RETRIES, Deadline, RetryPolicy, call_with_retries
from .v1 import scene_graph_pb2 as graph_pb
from .v1 import scene_planner_pb2 as pb
from .v1 import scene_planner_pb2_grpc as pb_grpc

# The RPCs that change nothing on the server: only these are retried (a lost answer to a retried LoadScene or
# UpdateScene could apply it twice). Plan is read-only too; PlanStream retries it until its first update.
READ_ONLY_RPCS = frozenset({"ListScenes", "GetScene", "ValidatePath", "RenderPlan", "GetStats", "GetSceneMap",
                            "Plan"})

# Deadlines, in seconds, of each call unless the call or Client(timeouts=...) says otherwise. Imports, LLM calls
# and renders of big scenes take minutes; a Plan may run for the server's --max-plan-seconds (600 by default).
DEFAULT_TIMEOUT_S = 30.0
DEFAULT_TIMEOUTS_S = {"LoadScene": 300.0, "TranslateMission": 300.0, "GenerateGuidance": 600.0,
                      "RenderPlan": 120.0, "Plan": 660.0}
# A Plan with a time limit gets that limit plus this much instead (the limit covers precomputation and search).
PLAN_DEADLINE_MARGIN_S = 30.0

# Which Client method calls each RPC (tests check that every RPC of the proto has one).
RPC_METHODS = {"LoadScene": "load_scene", "ListScenes": "scenes", "GetScene": "get_scene",
               "DeleteScene": "delete_scene", "TranslateMission": "translate_mission",
               "CompileMission": "compile_mission", "GenerateGuidance": "guidance", "Plan": "plan",
               "ValidatePath": "validate", "RenderPlan": "render", "GetStats": "stats",
               "UpdateScene": "update_scene", "GetSceneMap": "scene_map"}

NodePath = Union[pb.PlanUpdate, Iterable[Union[int, pb.Waypoint]]]


class Client:
    """A client of one sgplan-server (or of a load balancer in front of replicas).

        with sgplan.Client("127.0.0.1:50051") as client:
            client.load_scene(path="demo_scene.pb", scene_id="demo")

    `target` is HOST:PORT or a gRPC target (dns:///sgplan-headless:50051); `token` a bearer token; `tls` None
    (plaintext, loopback only on the server side), True (system roots) or a Tls. `retry` governs read-only calls
    (None: never retry); `keepalive` the HTTP/2 pings (None: off); `timeouts` overrides per RPC name the
    deadlines in DEFAULT_TIMEOUTS_S; `channel_options` are extra grpc channel arguments.
    """

    def __init__(self, target: str, token: Optional[str] = None, tls: Union[channels.Tls, bool, None] = None, *,
                 retry: Optional[RetryPolicy] = RetryPolicy(),
                 keepalive: Optional[channels.Keepalive] = channels.Keepalive(),
                 timeouts: Optional[Mapping[str, float]] = None,
                 max_message_bytes: int = channels.DEFAULT_MAX_MESSAGE_BYTES,
                 channel_options: Sequence[Tuple[str, Any]] = ()):
        self.target = target
        self._metadata = channels.bearer_metadata(token)
        self._retry = retry or NO_RETRIES
        self._timeouts = {**DEFAULT_TIMEOUTS_S, **dict(timeouts or {})}
        options = channels.channel_options(keepalive, max_message_bytes, channel_options)
        self._channel = channels.open_channel(target, tls, options)
        self._stub = pb_grpc.ScenePlannerStub(self._channel)

    # --- lifetime -------------------------------------------------------------------------------------------

    def close(self) -> None:
        self._channel.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def wait_until_ready(self, timeout_s: float = 10.0) -> None:
        """Blocks until the channel has connected, e.g. to a server just started; UNAVAILABLE after timeout_s."""
        try:
            grpc.channel_ready_future(self._channel).result(timeout=timeout_s)
        except grpc.FutureTimeoutError:
            raise SgplanError("connect", grpc.StatusCode.UNAVAILABLE,
                              f"{self.target} did not accept a connection within {timeout_s} s") from None

    # --- scenes ---------------------------------------------------------------------------------------------

    def load_scene(self, *, path: Optional[str] = None, scene: Optional[graph_pb.SceneGraph] = None,
                   local_file: Union[str, Path, None] = None, scene_id: str = "",
                   format: Union[str, int, None] = None, robot_radius: float = 0.0,
                   object_reach_distance: float = 0.0, label_space_yaml: Optional[str] = None,
                   label_space_path: Optional[str] = None, timeout_s: Optional[float] = None) -> pb.SceneInfo:
        """Loads a scene from exactly one source: `path` (a file or directory under one of the server's
        --data-root), `scene` (an inline sgplan.v1.SceneGraph, e.g. from_networkx(...).scene_graph) or
        `local_file` (a native or Spark-DSG file on this machine, sent as its bytes). `format` is a SceneFormat
        name (default: detected); `label_space_*` name Spark-DSG's semantic labels."""
        request = pb.LoadSceneRequest(
            scene_id=scene_id, format=enum_value(pb.SceneFormat, format or 0, "format"),
            robot_radius=robot_radius, object_reach_distance=object_reach_distance)
        _set_scene_source(request, path, scene, local_file)
        if label_space_yaml is not None and label_space_path is not None:
            raise ValueError("load_scene: give label_space_yaml or label_space_path, not both")
        if label_space_yaml is not None:
            request.label_space_yaml = label_space_yaml
        if label_space_path is not None:
            request.label_space_path = label_space_path
        return self._unary("LoadScene", request, timeout_s)

    def scenes(self, *, timeout_s: Optional[float] = None) -> list:
        """The loaded scenes (SceneInfo each)."""
        return list(self._unary("ListScenes", pb.ListScenesRequest(), timeout_s).scenes)

    def get_scene(self, scene_id: str, *, timeout_s: Optional[float] = None) -> pb.SceneInfo:
        """A scene's summary with its attribute hierarchy, version and updates."""
        return self._unary("GetScene", pb.GetSceneRequest(scene_id=scene_id), timeout_s)

    def delete_scene(self, scene_id: str, *, timeout_s: Optional[float] = None) -> bool:
        """Unloads a scene (NOT_FOUND when none has that id); whether it was unloaded."""
        return self._unary("DeleteScene", pb.DeleteSceneRequest(scene_id=scene_id), timeout_s).deleted

    def update_scene(self, scene_id: str, changes: Iterable[pb.SceneChange], *,
                     expected_version: Optional[int] = None, note: str = "",
                     timeout_s: Optional[float] = None) -> pb.SceneInfo:
        """Applies the changes (see sgplan.scene_changes) as one atomic update: the scene's next version.
        With `expected_version` the update is ABORTED unless the scene is at that version."""
        request = pb.UpdateSceneRequest(scene_id=scene_id, changes=list(changes), note=note)
        if expected_version is not None:
            request.expected_version = expected_version
        return self._unary("UpdateScene", request, timeout_s)

    def scene_map(self, scene_id: str, *, max_raster_cells: int = 0, max_outline_points: int = 0,
                  timeout_s: Optional[float] = None):
        """Floors, room outlines, objects and a free-space raster, to draw a scene (GetSceneMap)."""
        request = pb.GetSceneMapRequest(scene_id=scene_id, max_raster_cells=max_raster_cells,
                                        max_outline_points=max_outline_points)
        return self._unary("GetSceneMap", request, timeout_s)

    # --- missions -------------------------------------------------------------------------------------------

    def compile_mission(self, scene_id: str, formula: str, *, syntax: Union[str, int] = "INFIX",
                        propositions: Optional[Mapping[str, str]] = None, mission_id: str = "",
                        timeout_s: Optional[float] = None) -> pb.Mission:
        """Compiles an LTL formula (INFIX, SPOT_PREFIX or WORD_PREFIX) to the mission's automaton; no LLM.
        `propositions` are aliases such as {"p1": "enter(room_2)"}."""
        request = pb.CompileMissionRequest(
            scene_id=scene_id, formula=formula, syntax=enum_value(pb.FormulaSyntax, syntax, "syntax"),
            propositions=dict(propositions or {}), mission_id=mission_id)
        return self._unary("CompileMission", request, timeout_s)

    def translate_mission(self, scene_id: str, text: str, *, mission_id: str = "",
                          timeout_s: Optional[float] = None) -> pb.Mission:
        """Natural language to LTL through the server's LLM (FAILED_PRECONDITION when it has none)."""
        request = pb.TranslateMissionRequest(scene_id=scene_id, text=text, mission_id=mission_id)
        return self._unary("TranslateMission", request, timeout_s)

    def guidance(self, scene_id: str, mission_id: str, *, include_yaml: bool = False,
                 reference_guide_yaml: Optional[str] = None, reference_automaton_hoa: Optional[str] = None,
                 reference_propositions: Optional[Mapping[str, str]] = None,
                 timeout_s: Optional[float] = None) -> pb.Guidance:
        """Generates the LLM heuristic guides of a mission, or imports a table in the reference
        llm_heuristic.yaml format (`reference_guide_yaml`, optionally with the automaton its states refer to)."""
        request = pb.GenerateGuidanceRequest(
            scene_id=scene_id, mission_id=mission_id, include_yaml=include_yaml,
            reference_guide_yaml=reference_guide_yaml or "", reference_automaton_hoa=reference_automaton_hoa or "",
            reference_propositions=dict(reference_propositions or {}))
        return self._unary("GenerateGuidance", request, timeout_s)

    # --- planning -------------------------------------------------------------------------------------------

    def plan(self, scene_id: str, mission_id: str, *, start_node: Optional[int] = None,
             start_cell: Optional[Sequence[int]] = None, start_position: Optional[Sequence[float]] = None,
             config: Union[str, int] = "ALL", time_limit_s: float = 0.0, from_state: Optional[int] = None,
             travelled: Optional[Sequence[int]] = None, timeout_s: Optional[float] = None) -> PlanStream:
        """Starts a plan and returns its stream of improving solutions (see PlanStream).

        The start is one of `start_node`, `start_cell` (row, col, floor) or `start_position` (x, y, z metres);
        `from_state` (an automaton state a waypoint reported) or `travelled` (the nodes driven so far, the start
        then optional) plan the rest of a mission part-way done. `time_limit_s` 0 plans until optimal."""
        request = pb.PlanRequest(scene_id=scene_id, mission_id=mission_id,
                                 config=enum_value(pb.PlannerConfig, config, "config"), time_limit_s=time_limit_s)
        _set_start(request, start_node, start_cell, start_position)
        _set_progress(request, from_state, travelled)
        if timeout_s is None and time_limit_s > 0:
            timeout_s = time_limit_s + PLAN_DEADLINE_MARGIN_S
        deadline = Deadline(self._timeout("Plan", timeout_s))

        def start(remaining: Optional[float], wait_for_ready: bool):
            return self._stub.Plan(request, timeout=remaining, metadata=self._metadata, wait_for_ready=wait_for_ready)

        return PlanStream(start, self._retry, deadline)

    def plan_optimal(self, scene_id: str, mission_id: str, **plan_args) -> pb.PlanUpdate:
        """Plans to the end and returns the last update: status OPTIMAL with the optimal path, or TIME_LIMIT
        (the best path found) or INFEASIBLE (with the reason in `message`). Takes plan()'s arguments."""
        with self.plan(scene_id, mission_id, **plan_args) as stream:
            final = stream.final()
        if final is None:
            raise SgplanError("Plan", grpc.StatusCode.UNKNOWN, "the plan stream ended without an update")
        return final

    def validate(self, scene_id: str, mission_id: str, nodes: NodePath, *, claimed_cost: float = 0.0,
                 timeout_s: Optional[float] = None) -> pb.ValidatePathResponse:
        """Checks a path (node ids, Waypoints or a PlanUpdate) independently: its edges, cost and acceptance."""
        request = pb.ValidatePathRequest(scene_id=scene_id, mission_id=mission_id, nodes=path_nodes(nodes),
                                         claimed_cost=claimed_cost)
        return self._unary("ValidatePath", request, timeout_s)

    def render(self, scene_id: str, mission_id: str, nodes: NodePath, out_dir: Union[str, Path], *,
               image_format: str = "svg", timeout_s: Optional[float] = None) -> list:
        """Draws the path on every floor and writes out_dir/<scene>_floor_<id>.svg (or .png); returns the paths."""
        request = pb.RenderPlanRequest(scene_id=scene_id, mission_id=mission_id, nodes=path_nodes(nodes),
                                       image_format=image_format)
        response = self._unary("RenderPlan", request, timeout_s)
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        written = []
        for floor in response.floors:
            suffix = "png" if floor.mime_type == "image/png" else "svg"
            target = out / f"{_file_name_part(scene_id)}_floor_{floor.floor_id}.{suffix}"
            target.write_bytes(floor.image)
            written.append(target)
        return written

    def stats(self, *, timeout_s: Optional[float] = None) -> pb.ServerStats:
        """The server's counters: calls per method and code, plans running and finished, memory, LLM use."""
        return self._unary("GetStats", pb.GetStatsRequest(), timeout_s)

    # --- calls ----------------------------------------------------------------------------------------------

    def _unary(self, rpc: str, request, timeout_s: Optional[float]):
        method = getattr(self._stub, rpc, None)
        if method is None:
            raise NotImplementedError(f"{rpc}: this sgplan package was built from a proto without it")
        policy = self._retry if rpc in READ_ONLY_RPCS else NO_RETRIES

        def attempt(remaining: Optional[float], wait_for_ready: bool):
            return method(request, timeout=remaining, metadata=self._metadata, wait_for_ready=wait_for_ready)

        try:
            return call_with_retries(rpc, attempt, policy, Deadline(self._timeout(rpc, timeout_s)))
        except grpc.RpcError as error:
            raise SgplanError.from_rpc_error(rpc, error) from error

    def _timeout(self, rpc: str, timeout_s: Optional[float]) -> float:
        timeout = self._timeouts.get(rpc, DEFAULT_TIMEOUT_S) if timeout_s is None else timeout_s
        if not timeout > 0:
            raise ValueError(f"{rpc}: timeout_s must be positive, not {timeout}")
        return timeout


def enum_value(enum, value: Union[str, int], field: str) -> int:
    """A proto enum's number from its name ("ALL", any case) or number; ValueError naming the accepted names."""
    if isinstance(value, str) and value.upper() in enum.keys():
        return enum.Value(value.upper())
    if isinstance(value, int) and not isinstance(value, bool) and value in enum.values():
        return value
    raise ValueError(f"{field}: {value!r} is not one of {', '.join(enum.keys())}")


def path_nodes(nodes: NodePath) -> list:
    """Node ids of a PlanUpdate's path, of Waypoints, or of ids."""
    items = nodes.path if isinstance(nodes, pb.PlanUpdate) else nodes
    return [item.node if isinstance(item, pb.Waypoint) else int(item) for item in items]


def _set_scene_source(request: pb.LoadSceneRequest, path, scene, local_file) -> None:
    given = [name for name, value in (("path", path), ("scene", scene), ("local_file", local_file))
             if value is not None]
    if len(given) != 1:
        raise ValueError(f"load_scene: give exactly one of path=, scene=, local_file= (got {given or 'none'})")
    if path is not None:
        request.path = str(path)
    elif scene is not None:
        if not isinstance(scene, graph_pb.SceneGraph):
            raise TypeError(f"load_scene: scene= takes an sgplan.v1.SceneGraph (e.g. from_networkx(G).scene_graph), "
                            f"not {type(scene).__name__}")
        request.scene.CopyFrom(scene)
    else:
        request.file_content = Path(local_file).read_bytes()


def _set_start(request: pb.PlanRequest, node, cell, position) -> None:
    given = [value for value in (node, cell, position) if value is not None]
    if len(given) > 1:
        raise ValueError("plan: give at most one of start_node, start_cell, start_position")
    if node is not None:
        request.start_node = node
    elif cell is not None:
        row, col, floor = cell
        request.start_cell.CopyFrom(pb.GridCell(row=row, col=col, floor=floor))
    elif position is not None:
        x, y, z = position
        request.start_position.CopyFrom(pb.Point(x=x, y=y, z=z))


def _set_progress(request: pb.PlanRequest, from_state, travelled) -> None:
    if from_state is not None and travelled is not None:
        raise ValueError("plan: give from_state or travelled, not both")
    if from_state is not None:
        request.progress.automaton_state = from_state
    elif travelled is not None:
        request.progress.travelled.nodes.extend(travelled)
    elif not request.HasField("start"):
        raise ValueError("plan: give a start (start_node, start_cell or start_position) or the travelled nodes")


def _file_name_part(text: str) -> str:
    """A scene id made safe as part of a file name (ids are free text)."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", text) or "scene"
