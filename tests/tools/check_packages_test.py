#!/usr/bin/python3
"""scripts/check-packages.py catches a package that install-deps.sh stops naming, in each kind of lookup."""

import os
import re
import subprocess
import tempfile
import unittest

SOURCE = os.environ.get("SGPLAN_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
CHECK = os.path.join(SOURCE, "scripts", "check-packages.py")
INSTALL_DEPS = os.path.join(SOURCE, "scripts", "install-deps.sh")


def run_check(*args):
    return subprocess.run(["/usr/bin/python3", CHECK, *args], capture_output=True, text=True)


class PackageListCheckTest(unittest.TestCase):
    def setUp(self):
        self.scratch = tempfile.TemporaryDirectory()

    def tearDown(self):
        self.scratch.cleanup()

    def install_deps_without(self, *packages):
        lines, removed = [], {p: 0 for p in packages}
        with open(INSTALL_DEPS) as f:
            for line in f:  # comments may mention a package; only the arrays name them
                if not line.lstrip().startswith("#"):
                    for package in packages:
                        line, n = re.subn(rf"(?<=\s){re.escape(package)}(?=\s)", "", line)
                        removed[package] += n
                lines.append(line)
        for package in packages:
            self.assertEqual(removed[package], 1, f"{package} is named once in install-deps.sh")
        text = "".join(lines)
        path = os.path.join(self.scratch.name, "install-deps.sh")
        with open(path, "w") as f:
            f.write(text)
        return path

    def tree_with(self, filename, text):
        root = os.path.join(self.scratch.name, "tree")
        os.makedirs(root, exist_ok=True)
        with open(os.path.join(root, filename), "w") as f:
            f.write(text)
        return root

    def assert_caught(self, result, *fragments):
        self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)

    def test_the_repository_passes(self):
        result = run_check()
        self.assertEqual(result.returncode, 0, result.stderr)

    def test_a_removed_package_behind_a_cmake_find_module_is_caught(self):
        # (not libpng-dev: libfreetype-dev depends on it, so apt installs it anyway)
        result = run_check("--install-deps", self.install_deps_without("libfreetype-dev"))
        self.assert_caught(result, "CMakeLists.txt:", "find_package(Freetype)", "libfreetype-dev")

    def test_a_removed_package_behind_a_cmake_config_file_is_caught(self):
        result = run_check("--install-deps", self.install_deps_without("nlohmann-json3-dev"))
        self.assert_caught(result, "find_package(nlohmann_json)", "nlohmann-json3-dev")

    def test_a_removed_package_behind_pkg_check_modules_is_caught(self):
        result = run_check("--install-deps", self.install_deps_without("libhiredis-dev"))
        self.assert_caught(result, "pkg_check_modules(hiredis)", "libhiredis-dev")

    def test_a_removed_package_behind_find_program_is_caught(self):
        result = run_check("--install-deps", self.install_deps_without("lld"))
        self.assert_caught(result, "find_program(ld.lld)", "lld")

    def test_a_removed_python_package_is_caught(self):
        result = run_check("--install-deps", self.install_deps_without("python3-grpc-tools"))
        self.assert_caught(result, "tests/tools/grpc_reflect.py:", "'grpc_tools'", "python3-grpc-tools")

    def test_a_module_that_an_import_loads_without_depending_on_it_is_caught(self):
        # Without the packages named for themselves that depend on it (setuptools, and through it pip; pytest;
        # networkx), nothing named brings pkg_resources, which grpc_tools imports.
        result = run_check("--install-deps", self.install_deps_without(
            "python3-pkg-resources", "python3-setuptools", "python3-pip", "python3-pytest", "python3-networkx"))
        self.assert_caught(result, "from grpc_tools import protoc", "'pkg_resources'", "python3-pkg-resources")

    def test_an_import_of_a_module_that_no_package_installs_is_caught(self):
        root = self.tree_with("tool.py", "import json\nimport sgplan_no_such_module\n")
        result = run_check("--root", root)
        self.assert_caught(result, "tool.py:2:", "'sgplan_no_such_module' is not installed")

    def test_a_cmake_find_module_the_check_cannot_resolve_is_reported(self):
        root = self.tree_with("CMakeLists.txt", "find_package(BZip2 REQUIRED)\n")
        result = run_check("--root", root)
        self.assert_caught(result, "CMakeLists.txt:1:", "FindBZip2", "MODULE_EVIDENCE")


if __name__ == "__main__":
    unittest.main()
