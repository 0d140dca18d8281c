"""Fixtures of the client package's tests: the package built from the tree, and real sgplan-server processes.

ctest (tests/python_client/CMakeLists.txt) passes the binaries and the tree through the environment:
SGPLAN_SERVER_BIN, SGPLAN_CLI_BIN, SGPLAN_SOURCE_DIR (and SGPLAN_SHARED_DIR for the shared data, optional).
A missing one is an error, never a skip. The package under test is the `sgplan` fixture: the module imported from
the package built into a scratch directory, not from the source tree (which holds no generated code).
"""

import importlib
import json
import os
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

import package_build
import processes

DEMO_SCENE_ID = "demo"
# The first mission of scripts/demo.sh over the demo building (ids fixed by its generator's seed).
DEMO_FORMULA = "F(enter(room_20) & F reach(object_32))"
DEMO_MISSION_ID = "demo-1"


@dataclass(frozen=True)
class Paths:
    server_bin: Path
    cli_bin: Path
    source_dir: Path
    shared_dir: Path


def _required_path(variable: str) -> Path:
    value = os.environ.get(variable)
    if not value:
        raise RuntimeError(f"{variable} is not set: run these tests through ctest (tests/python_client), or set it")
    path = Path(value)
    if not path.exists():
        raise RuntimeError(f"{variable}={value} does not exist (build sgplan-server and sgplan first)")
    return path


@pytest.fixture(scope="session")
def paths() -> Paths:
    source = _required_path("SGPLAN_SOURCE_DIR")
    return Paths(_required_path("SGPLAN_SERVER_BIN"), _required_path("SGPLAN_CLI_BIN"), source,
                 Path(os.environ.get("SGPLAN_SHARED_DIR", source.parent / "shared")))


@pytest.fixture(scope="session")
def package_site(paths, tmp_path_factory) -> Path:
    """The package installed from the tree into a directory for Debian's python3's sys.path."""
    scratch = tmp_path_factory.mktemp("package")
    return package_build.install_into_target(paths.source_dir, scratch / "site", scratch / "pip")


@pytest.fixture(scope="session")
def sgplan(package_site):
    sys.path.insert(0, str(package_site))
    module = importlib.import_module("sgplan")
    assert Path(module.__file__).is_relative_to(package_site), f"sgplan imported from {module.__file__}"
    return module


@pytest.fixture(scope="session")
def data_root(paths, tmp_path_factory) -> Path:
    """A data root holding the bundled demo building, as scripts/run.sh serves it."""
    root = tmp_path_factory.mktemp("data")
    subprocess.run([str(paths.cli_bin), "scene", "generate", "--demo", str(root / "demo_scene.pb")], check=True,
                   capture_output=True, timeout=120)
    return root


@pytest.fixture(scope="session")
def llm_replies(paths) -> Path:
    return paths.source_dir / "docker" / "mock-llm" / "demo-replies.json"


@pytest.fixture(scope="session")
def mock_llm(paths, llm_replies, tmp_path_factory):
    process = processes.mock_llm(paths.source_dir, llm_replies, tmp_path_factory.mktemp("llm") / "mock_llm.log")
    yield process.start()
    process.stop()


@pytest.fixture(scope="session")
def server(paths, data_root, mock_llm, tmp_path_factory):
    """The shared server: the demo data root, the replay LLM, no response cache (every call reaches the LLM)."""
    process = processes.sgplan_server(
        paths.server_bin, tmp_path_factory.mktemp("server") / "server.log", "--data-root", data_root,
        "--llm-base-url", f"http://{mock_llm.address}/v1", "--llm-cache", "none")
    yield process.start()
    process.stop()


@pytest.fixture
def client(sgplan, server):
    with sgplan.Client(server.address) as c:
        yield c


@pytest.fixture(scope="session")
def demo_scene(sgplan, server, data_root):
    """The demo scene loaded as `demo` with the demo mission compiled: (SceneInfo, Mission)."""
    with sgplan.Client(server.address) as c:
        info = c.load_scene(path="demo_scene.pb", scene_id=DEMO_SCENE_ID)
        mission = c.compile_mission(DEMO_SCENE_ID, DEMO_FORMULA, mission_id=DEMO_MISSION_ID)
    return info, mission


@pytest.fixture(scope="session")
def recorded_llm_replies(llm_replies) -> list:
    return json.loads(llm_replies.read_text())
