"""The package's build step: generates the protobuf and gRPC modules of sgplan.v1 from the repository's proto/.

setuptools runs `BuildPyWithProtos` as the `build_py` command (pyproject.toml, [tool.setuptools.cmdclass]). It
copies the hand-written package as usual, then writes `sgplan/v1/*_pb2.py`, `*_pb2.pyi` and `*_pb2_grpc.py` into
the build directory, never into the source tree: the generated code always matches the proto/ it was built from.

The proto directory is `../../proto` from this file (the package lives at clients/python/ in the repository), or
$SGPLAN_PROTO_DIR. The code generator is, in this order of preference:
  1. $SGPLAN_PROTOC (with $SGPLAN_GRPC_PYTHON_PLUGIN, else grpc_python_plugin on PATH);
  2. protoc and grpc_python_plugin on PATH (Debian: protobuf-compiler and protobuf-compiler-grpc);
  3. `python -m grpc_tools.protoc` (pip's grpcio-tools).
Each must be protoc 3.20 or newer: older ones write no .pyi stubs and cannot read proto3 `optional` fields (Debian
12's python3-grpc-tools bundles protoc 3.5.1, so there the second is the one used).
"""

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from setuptools.command.build_py import build_py

PROTO_PACKAGE = Path("sgplan") / "v1"
MIN_PROTOC = (3, 20)

GENERATED_INIT = '''"""sgplan.v1: protobuf messages and gRPC stubs, generated from proto/sgplan/v1 by the package build.

Never edited by hand: rebuild the package to follow a changed proto.
"""
'''


class BuildError(RuntimeError):
    """The generated modules cannot be made: no proto directory, or no usable code generator."""


def find_proto_root(environ=os.environ) -> Path:
    """The directory holding sgplan/v1/*.proto: $SGPLAN_PROTO_DIR, else the repository's proto/ beside clients/."""
    configured = environ.get("SGPLAN_PROTO_DIR")
    root = Path(configured) if configured else Path(__file__).resolve().parent.parent.parent / "proto"
    if not sorted((root / PROTO_PACKAGE).glob("*.proto")):
        where = "$SGPLAN_PROTO_DIR" if configured else "the repository (clients/python/../../proto)"
        raise BuildError(
            f"sgplan build: no {PROTO_PACKAGE}/*.proto under {root} ({where}). The package generates its gRPC "
            "code from the repository's proto/ directory: build it from a checkout of the repository "
            "(pip install --no-build-isolation ./clients/python), or set SGPLAN_PROTO_DIR to that directory.")
    return root


def proto_files(root: Path) -> list:
    """The .proto files to compile, relative to `root` (protoc names the modules after these paths)."""
    return sorted(str(p.relative_to(root)) for p in (root / PROTO_PACKAGE).glob("*.proto"))


def protoc_version(command: list) -> tuple:
    """(major, minor) of `command --version` ("libprotoc 3.21.12"); (0, 0) when it does not run or answer."""
    try:
        out = subprocess.run([*command, "--version"], capture_output=True, text=True, timeout=60).stdout
    except (OSError, subprocess.SubprocessError):
        return (0, 0)
    match = re.search(r"(\d+)\.(\d+)", out)
    return (int(match.group(1)), int(match.group(2))) if match else (0, 0)


def find_generator(environ=os.environ) -> list:
    """The command (without arguments) that compiles the protos to Python with .pyi stubs and gRPC stubs.

    Returns [protoc, --plugin=...] or [python, -m, grpc_tools.protoc]; raises BuildError naming what was tried.
    """
    tried = []
    protoc = environ.get("SGPLAN_PROTOC") or shutil.which("protoc", path=environ.get("PATH"))
    plugin = environ.get("SGPLAN_GRPC_PYTHON_PLUGIN") or shutil.which("grpc_python_plugin", path=environ.get("PATH"))
    if protoc and plugin:
        version = protoc_version([protoc])
        if version >= MIN_PROTOC:
            return [protoc, f"--plugin=protoc-gen-grpc_python={plugin}"]
        tried.append(f"{protoc} is protoc {version[0]}.{version[1]}")
    else:
        tried.append(f"protoc {'at ' + protoc if protoc else 'not found'}, "
                     f"grpc_python_plugin {'at ' + plugin if plugin else 'not found'}")
    grpc_tools = [sys.executable, "-m", "grpc_tools.protoc"]
    version = protoc_version(grpc_tools)
    if version >= MIN_PROTOC:
        return grpc_tools
    tried.append(f"grpc_tools.protoc is protoc {version[0]}.{version[1]}" if version > (0, 0)
                 else "grpc_tools is not installed")
    raise BuildError(
        f"sgplan build: no protoc {MIN_PROTOC[0]}.{MIN_PROTOC[1]} or newer with a gRPC Python plugin ("
        + "; ".join(tried) + "). Install Debian's protobuf-compiler and protobuf-compiler-grpc, or pip's "
        "grpcio-tools, or set SGPLAN_PROTOC and SGPLAN_GRPC_PYTHON_PLUGIN.")


def generate_modules(proto_root: Path, out_dir: Path, generator: list) -> list:
    """Writes sgplan/v1/ under `out_dir` afresh (stale modules of removed protos go); returns the files written."""
    out_dir = out_dir.resolve()  # protoc runs in proto_root
    package_dir = out_dir / PROTO_PACKAGE
    shutil.rmtree(package_dir, ignore_errors=True)
    package_dir.mkdir(parents=True)
    command = [*generator, f"-I{proto_root}", f"--python_out={out_dir}", f"--pyi_out={out_dir}",
               f"--grpc_python_out={out_dir}", *proto_files(proto_root)]
    result = subprocess.run(command, cwd=proto_root, capture_output=True, text=True)
    if result.returncode != 0:
        raise BuildError(f"sgplan build: {' '.join(command)} failed:\n{result.stderr.strip()}")
    (package_dir / "__init__.py").write_text(GENERATED_INIT, encoding="utf-8")
    return sorted(str(p) for p in package_dir.iterdir())


class BuildPyWithProtos(build_py):
    """build_py that also generates sgplan.v1 into the build directory."""

    def run(self):
        if getattr(self, "editable_mode", False):
            # An editable install imports the source tree, where the generated modules never are.
            raise BuildError("sgplan build: editable installs are not supported (the gRPC modules are generated "
                             "into the build, not the source tree): pip install --no-build-isolation ./clients/python")
        super().run()
        self._generated = generate_modules(find_proto_root(), Path(self.build_lib), find_generator())

    def get_outputs(self, include_bytecode=1):
        return super().get_outputs(include_bytecode) + getattr(self, "_generated", [])
