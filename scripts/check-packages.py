#!/usr/bin/python3
"""Proves that scripts/install-deps.sh names every Debian package the tree needs.

Every Python `import` of a third-party module and every CMake `find_package`, `pkg_check_modules` and
`find_program` must resolve, on this machine, to a file owned by a Debian package that install-deps.sh names or
that one of those pulls in through `Depends` / `Pre-Depends` (apt always installs those; `Recommends` it does not
with --no-install-recommends). Each third-party import statement is also executed by Debian's python3 in isolated
mode, and every third-party module it loads on the way must come from those packages too: grpc_tools imports
pkg_resources, which python3-grpc-tools does not depend on, so it must be named itself.

    scripts/check-packages.py [--root DIR] [--install-deps FILE]

Exit 0 when everything resolves; 1 with one line per problem naming the file and line of the lookup.
"""

import argparse
import ast
import glob
import os
import re
import subprocess
import sys

SKIPPED_DIRS = {".git", "__pycache__", ".cache", "node_modules", "out"}

# CMake's own Find<Name> modules search for headers and programs, not for a package's CMake files: the file each
# module needs, whose owner is the package that satisfies it.
MODULE_EVIDENCE = {
    "Threads": "pthread.h",
    "PkgConfig": "bin:pkg-config",
    "Protobuf": "google/protobuf/message.h",
    "PNG": "png.h",
    "CURL": "curl/curl.h",
    "SQLite3": "sqlite3.h",
    "OpenSSL": "openssl/ssl.h",
    "GTest": "gtest/gtest.h",
    "ZLIB": "zlib.h",
    "Freetype": "freetype2/ft2build.h",
}
INCLUDE_DIRS = ["/usr/include", "/usr/include/x86_64-linux-gnu", "/usr/local/include"]
CONFIG_DIRS = ["/usr/lib/x86_64-linux-gnu/cmake", "/usr/lib/cmake", "/usr/share/cmake", "/usr/share"]
CMAKE_MODULES = glob.glob("/usr/share/cmake-*/Modules")


def tree_files(root, predicate):
    for directory, subdirs, files in os.walk(root):
        subdirs[:] = [d for d in subdirs if d not in SKIPPED_DIRS and not d.startswith("build")]
        for name in files:
            path = os.path.join(directory, name)
            if predicate(path):
                yield path


def is_python(path):
    if path.endswith(".py"):
        return True
    try:
        with open(path, "rb") as f:
            return re.match(rb"#!.*python3?\b", f.readline()) is not None
    except OSError:
        return False


def named_packages(install_deps):
    out = subprocess.run(["bash", install_deps, "--list"], check=True, capture_output=True, text=True).stdout
    return set(out.split())


def installed_closure(named):
    """The named packages and everything their Depends / Pre-Depends pull in, from the dpkg database."""
    fields = "${Package}\t${Provides}\t${Depends}, ${Pre-Depends}\t${db:Status-Abbrev}\n"
    out = subprocess.run(["dpkg-query", "-W", "-f", fields], check=True, capture_output=True, text=True).stdout
    depends, providers = {}, {}
    for line in out.splitlines():
        name, provides, deps, status = line.split("\t")
        if not status.startswith("ii"):
            continue
        depends[name] = [[bare(alt) for alt in group.split("|")] for group in deps.split(",") if group.strip()]
        for virtual in provides.split(","):
            if virtual.strip():
                providers.setdefault(bare(virtual), []).append(name)
    closure, todo = set(), [p for p in named if p in depends]
    while todo:
        package = todo.pop()
        if package in closure:
            continue
        closure.add(package)
        for group in depends.get(package, []):
            for alt in group:
                todo.extend([alt] if alt in depends else providers.get(alt, []))
    return closure, set(depends)


def bare(dependency):  # "python3:any (>= 3.11~)" -> "python3"
    return dependency.strip().split(" ")[0].split(":")[0]


def owners(path):
    """Debian packages that own `path` (or the file its symlinks lead to); empty when none does."""
    for candidate in dict.fromkeys([path, os.path.realpath(path)]):
        result = subprocess.run(["dpkg", "-S", candidate], capture_output=True, text=True)
        found = set()
        for line in result.stdout.splitlines():
            if line.startswith("diversion "):
                continue
            packages, _, owned = line.rpartition(": ")
            if owned == candidate:
                found.update(bare(p) for p in packages.split(","))
        if found:
            return found
    return set()


# --- Python -------------------------------------------------------------------------------------------------


def python_imports(path):
    """(line, module, statement) for each absolute import of a module that is not in the standard library."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    local = {os.path.splitext(n)[0] for n in os.listdir(os.path.dirname(path) or ".")}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            modules = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            modules = [node.module]
        else:
            continue
        for module in modules:
            top = module.split(".")[0]
            if top not in sys.stdlib_module_names and top not in local:
                yield node.lineno, module, ast.unparse(node)


def module_file(module):
    """The file a module's distribution is installed as: the top package, or its first level for namespaces."""
    import importlib.util

    parts = module.split(".")
    for depth in range(1, len(parts) + 1):
        try:
            spec = importlib.util.find_spec(".".join(parts[:depth]))
        except (ImportError, ValueError):
            return None
        if spec is None:
            return None
        if spec.origin not in (None, "namespace"):
            return spec.origin
    return None


def check_python(root, closure):
    problems, tried = [], set()
    for path in tree_files(root, is_python):
        where = os.path.relpath(path, root)
        for line, module, statement in python_imports(path):
            origin = module_file(module)
            if origin is None:
                problems.append(f"{where}:{line}: '{module}' is not installed for /usr/bin/python3: "
                                "name its Debian package in install-deps.sh")
                continue
            packages = owners(origin)
            if not packages:
                problems.append(f"{where}:{line}: '{module}' ({origin}) comes from no Debian package")
            elif not packages & closure:
                problems.append(f"{where}:{line}: '{module}' comes from {', '.join(sorted(packages))}, "
                                "which install-deps.sh does not name")
            elif statement not in tried:
                tried.add(statement)
                problems.extend(f"{where}:{line}: {p}" for p in import_problems(statement, closure))
    return problems


# Runs the statement, then prints the file of every top-level module it loaded (not those the interpreter loaded
# at start, such as .pth hooks) from outside the standard library.
LOADED_MODULES = """
import sys, sysconfig
stdlib = sysconfig.get_paths()["stdlib"] + "/"
before = set(sys.modules)
{statement}
for name in set(sys.modules) - before:
    path = getattr(sys.modules[name], "__file__", None)
    if "." not in name and path and not path.startswith(stdlib):
        print(name + "\\t" + path)
"""


def import_problems(statement, closure):
    """Why the statement fails under Debian's python3, or which module it loads from an unnamed package."""
    result = subprocess.run(["/usr/bin/python3", "-I", "-c", LOADED_MODULES.format(statement=statement)],
                            capture_output=True, text=True)
    if result.returncode != 0:
        last = (result.stderr.strip().splitlines() or ["(no output)"])[-1]
        return [f"'{statement}' fails under /usr/bin/python3: {last}"]
    problems = []
    for line in sorted(set(result.stdout.splitlines())):
        name, path = line.split("\t")
        packages = owners(path)
        if not packages & closure:
            owner = ", ".join(sorted(packages)) or "no Debian package"
            problems.append(f"'{statement}' loads '{name}' from {owner}, which install-deps.sh does not name")
    return problems


# --- CMake --------------------------------------------------------------------------------------------------

CMAKE_CALL = re.compile(r"\b(find_package|pkg_check_modules|find_program)\s*\(([^)]*)\)", re.IGNORECASE)
PKG_KEYWORDS = {"REQUIRED", "QUIET", "IMPORTED_TARGET", "GLOBAL", "NO_CMAKE_PATH", "NO_CMAKE_ENVIRONMENT_PATH"}


def cmake_lookups(path):
    """(line, kind, name, arguments) for each lookup call."""
    with open(path, encoding="utf-8") as f:
        text = re.sub(r"#[^\n]*", "", f.read())
    for match in CMAKE_CALL.finditer(text):
        line = text.count("\n", 0, match.start()) + 1
        kind, args = match.group(1).lower(), match.group(2).split()
        if kind == "pkg_check_modules":
            for module in [a for a in args[1:] if a not in PKG_KEYWORDS]:
                yield line, kind, re.split(r"[<>=]", module)[0], args
        elif kind == "find_program":
            yield line, kind, args[1], args
        else:
            yield line, kind, args[0], args


def cmake_file(kind, name, args):
    """The file that satisfies the lookup on this machine, or None."""
    if kind == "pkg_check_modules":
        result = subprocess.run(["pkg-config", "--path", name], capture_output=True, text=True)
        return result.stdout.strip() or None
    if kind == "find_program":
        return program(name)
    config_only = "CONFIG" in args or "NO_MODULE" in args
    module = [m for m in CMAKE_MODULES if os.path.exists(f"{m}/Find{name}.cmake")]
    if module and not config_only:
        return evidence(name)
    return config_file(name)


def evidence(name):
    if name not in MODULE_EVIDENCE:
        raise LookupError(f"find_package({name}) uses CMake's Find{name} module: add the file it looks for to "
                          "MODULE_EVIDENCE in scripts/check-packages.py")
    wanted = MODULE_EVIDENCE[name]
    if wanted.startswith("bin:"):
        return program(wanted[4:])
    for directory in INCLUDE_DIRS:
        if os.path.exists(os.path.join(directory, wanted)):
            return os.path.join(directory, wanted)
    return None


def config_file(name):
    patterns = [f"{name}Config.cmake", f"{name.lower()}-config.cmake"]
    for base in CONFIG_DIRS:
        for pattern in patterns:
            for depth in ("*", "*/cmake", "*/*"):
                hits = glob.glob(os.path.join(base, depth, pattern))
                if hits:
                    return hits[0]
    return None


def program(name):
    for directory in ["/usr/bin", "/bin", "/usr/sbin"]:
        if os.path.exists(os.path.join(directory, name)):
            return os.path.join(directory, name)
    return None


def check_cmake(root, closure):
    problems = []
    is_cmake = lambda p: os.path.basename(p) == "CMakeLists.txt" or p.endswith(".cmake")
    for path in tree_files(root, is_cmake):
        where = os.path.relpath(path, root)
        for line, kind, name, args in cmake_lookups(path):
            try:
                found = cmake_file(kind, name, args)
            except LookupError as e:
                problems.append(f"{where}:{line}: {e}")
                continue
            if found is None:
                problems.append(f"{where}:{line}: {kind}({name}) finds nothing here: name its package in "
                                "install-deps.sh")
                continue
            packages = owners(found)
            if not packages & closure:
                owner = ", ".join(sorted(packages)) or "no Debian package"
                problems.append(f"{where}:{line}: {kind}({name}) is satisfied by {found} from {owner}, which "
                                "install-deps.sh does not name")
    return problems


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--root", default=os.path.dirname(here), help="tree to check (default: this repository)")
    parser.add_argument("--install-deps", default=os.path.join(here, "install-deps.sh"))
    options = parser.parse_args()

    named = named_packages(options.install_deps)
    closure, installed = installed_closure(named)
    problems = [f"install-deps.sh names {p}, which is not installed: run scripts/install-deps.sh"
                for p in sorted(named - installed)]
    problems += check_python(options.root, closure) + check_cmake(options.root, closure)
    for problem in problems:
        print(f"check-packages: {problem}", file=sys.stderr)
    if problems:
        return 1
    print(f"check-packages: every import and CMake lookup resolves to the {len(named)} packages install-deps.sh "
          "names (or what they depend on)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
