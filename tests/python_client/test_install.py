"""The package installs from the tree into a fresh venv (offline, seeing Debian's grpcio and protobuf), imports
from there and talks to a server; its example runs against the demo building."""

import os
import subprocess

import package_build
import processes

CHECK_INSTALLED = """
import os, sys, sgplan
import sgplan.v1.scene_planner_pb2_grpc
assert sgplan.__file__.startswith(sys.prefix), sgplan.__file__
with sgplan.Client(os.environ["SGPLAN_TEST_SERVER"]) as client:
    print("scenes", len(client.scenes()), "uptime", client.stats().uptime_s > 0)
"""


def test_installs_into_a_fresh_venv_and_imports(paths, server, tmp_path):
    python = package_build.make_venv(tmp_path / "venv")
    package_build.pip_install(str(python), paths.source_dir / "clients" / "python", tmp_path / "pip")
    shown = subprocess.run([str(python), "-m", "pip", "show", "--files", "sgplan"], capture_output=True, text=True,
                           check=True).stdout
    assert "sgplan/v1/scene_planner_pb2.pyi" in shown and "sgplan/py.typed" in shown
    result = subprocess.run([str(python), "-c", CHECK_INSTALLED], capture_output=True, text=True, timeout=60,
                            cwd=tmp_path, env={**os.environ, "SGPLAN_TEST_SERVER": server.address})
    assert result.returncode == 0, result.stderr
    assert "uptime True" in result.stdout


def test_the_example_plans_the_demo(paths, package_site, data_root, tmp_path):
    server = processes.sgplan_server(paths.server_bin, tmp_path / "server.log", "--data-root", data_root).start()
    try:
        from_data_root = run_example(package_site, server.address, tmp_path)
    finally:
        server.stop()
    server = processes.sgplan_server(paths.server_bin, tmp_path / "server2.log").start()
    try:
        sent_inline = run_example(package_site, server.address, tmp_path, data_root / "demo_scene.pb")
    finally:
        server.stop()
    for lines in (from_data_root, sent_inline):
        assert lines[0].startswith("scene example:") and any(line.endswith("OPTIMAL") for line in lines)
        assert lines[-2].startswith("path: ") and "(room_20)" in lines[-1]
    assert from_data_root[-2:] == sent_inline[-2:]


def run_example(package_site, address, cwd, scene_file=None) -> list:
    env = {**os.environ, "PYTHONPATH": str(package_site), "SGPLAN_SERVER": address}
    if scene_file:
        env["SGPLAN_DEMO_SCENE_FILE"] = str(scene_file)
    result = subprocess.run(["/usr/bin/python3", "-m", "sgplan.example"], capture_output=True, text=True,
                            timeout=120, cwd=cwd, env=env)
    assert result.returncode == 0, result.stderr
    return result.stdout.splitlines()
