"""sgplan: the Python client of the sgplan planning service (LTL missions over 3D scene graphs).

    import sgplan

    with sgplan.Client("127.0.0.1:50051") as client:
        client.load_scene(path="demo_scene.pb", scene_id="demo")
        client.compile_mission("demo", "F(enter(room_20) & F reach(object_32))", mission_id="m1")
        for update in client.plan("demo", "m1", start_node=0):
            print(sgplan.PlanStatus.Name(update.status), update.cost)

Messages and stubs generated from proto/ at build time are in sgplan.v1 (scene_planner_pb2, scene_graph_pb2,
scene_planner_pb2_grpc). README.md has the API.
"""

__version__ = "0.1.0"

from . import scene_changes
from .channel import Keepalive, Tls
from .client import Client, path_nodes
from .convert import NetworkxScene, SceneConversionError, from_networkx
from .errors import SgplanError
from .plan_stream import PlanStream
from .retry import NO_RETRIES, RetryEvent, RetryPolicy
from .v1 import scene_graph_pb2, scene_planner_pb2

# The proto enums, e.g. sgplan.PlanStatus.OPTIMAL, sgplan.PlanStatus.Name(update.status).
PlanStatus = scene_planner_pb2.PlanStatus
PlannerConfig = scene_planner_pb2.PlannerConfig
FormulaSyntax = scene_planner_pb2.FormulaSyntax
SceneFormat = scene_planner_pb2.SceneFormat

__all__ = [
    "Client", "PlanStream", "SgplanError", "RetryPolicy", "RetryEvent", "NO_RETRIES", "Keepalive", "Tls",
    "from_networkx", "NetworkxScene", "SceneConversionError", "path_nodes", "scene_changes",
    "scene_graph_pb2", "scene_planner_pb2", "PlanStatus", "PlannerConfig", "FormulaSyntax", "SceneFormat",
]
