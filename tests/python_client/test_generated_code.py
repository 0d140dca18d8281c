"""The generated modules are proto/'s: regenerated here with protoc and compared byte for byte with what the
package build made; every RPC of the service has a Client method; the build step fails clearly without its inputs."""

import importlib.util
import shutil
import subprocess

import pytest

import package_build

PROTOC = "/usr/bin/protoc"
GRPC_PLUGIN = "/usr/bin/grpc_python_plugin"


def test_generated_modules_match_the_protos(paths, package_site, tmp_path):
    proto_root = paths.source_dir / "proto"
    protos = sorted(str(p.relative_to(proto_root)) for p in (proto_root / "sgplan" / "v1").glob("*.proto"))
    assert protos, f"no protos under {proto_root}"
    subprocess.run([PROTOC, f"--plugin=protoc-gen-grpc_python={GRPC_PLUGIN}", f"-I{proto_root}",
                    f"--python_out={tmp_path}", f"--pyi_out={tmp_path}", f"--grpc_python_out={tmp_path}", *protos],
                   check=True, cwd=proto_root, timeout=120)
    expected = {p.name: p.read_bytes() for p in (tmp_path / "sgplan" / "v1").iterdir()}
    built = {p.name: p.read_bytes() for p in (package_site / "sgplan" / "v1").iterdir()
             if p.is_file() and p.name != "__init__.py"}
    assert sorted(built) == sorted(expected)
    for stem in (p.rsplit("/", 1)[-1][:-len(".proto")] for p in protos):
        assert {f"{stem}_pb2.py", f"{stem}_pb2.pyi", f"{stem}_pb2_grpc.py"} <= set(built)
    for name, content in expected.items():
        assert built[name] == content, f"sgplan/v1/{name} differs from what protoc makes of proto/ now"


def test_every_rpc_has_a_client_method(sgplan):
    service = sgplan.scene_planner_pb2.DESCRIPTOR.services_by_name["ScenePlanner"]
    rpcs = sorted(method.name for method in service.methods)
    missing = [rpc for rpc in rpcs if not callable(getattr(sgplan.Client, sgplan.client.RPC_METHODS.get(rpc, ""),
                                                           None))]
    assert not missing, (f"ScenePlanner RPCs without a sgplan.Client method: {missing} "
                         "(add them to clients/python/sgplan/client.py and RPC_METHODS)")
    mutating = {"LoadScene", "DeleteScene", "CompileMission", "TranslateMission", "GenerateGuidance", "UpdateScene"}
    assert sgplan.client.READ_ONLY_RPCS <= set(rpcs) and not sgplan.client.READ_ONLY_RPCS & mutating


def test_the_package_is_typed(package_site):
    assert (package_site / "sgplan" / "py.typed").is_file()
    stub = (package_site / "sgplan" / "v1" / "scene_planner_pb2.pyi").read_text()
    assert "class PlanUpdate(_message.Message)" in stub


@pytest.fixture
def build_step(paths):
    """clients/python/_build.py as a module (it is build-time code, not part of the installed package)."""
    spec = importlib.util.spec_from_file_location("sgplan_build_step",
                                                  paths.source_dir / "clients" / "python" / "_build.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_build_finds_the_repository_protos(paths, build_step):
    assert build_step.find_proto_root({}) == paths.source_dir / "proto"
    with pytest.raises(build_step.BuildError, match="SGPLAN_PROTO_DIR"):
        build_step.find_proto_root({"SGPLAN_PROTO_DIR": "/nonexistent"})


def test_pip_shows_why_the_build_failed(paths, tmp_path):
    with pytest.raises(RuntimeError) as raised:
        package_build.pip_install("/usr/bin/python3", paths.source_dir / "clients" / "python", tmp_path / "pip",
                                  "--no-deps", "--target", str(tmp_path / "site"),
                                  env={"SGPLAN_PROTO_DIR": str(tmp_path / "no-protos")})
    assert "no sgplan/v1/*.proto under" in str(raised.value) and "SGPLAN_PROTO_DIR" in str(raised.value)
    assert not (tmp_path / "site" / "sgplan").exists()


def test_the_build_names_a_missing_generator(build_step, tmp_path):
    with pytest.raises(build_step.BuildError, match="protobuf-compiler-grpc") as raised:
        build_step.find_generator({"PATH": str(tmp_path)})
    assert "grpc_python_plugin not found" in str(raised.value)
    old_protoc = tmp_path / "protoc"
    old_protoc.write_text("#!/bin/sh\necho libprotoc 3.5.1\n")
    old_protoc.chmod(0o755)
    shutil.copy(GRPC_PLUGIN, tmp_path / "grpc_python_plugin")
    with pytest.raises(build_step.BuildError, match="is protoc 3.5"):
        build_step.find_generator({"PATH": str(tmp_path)})
    assert build_step.find_generator({"PATH": "/usr/bin"})[0] == PROTOC
