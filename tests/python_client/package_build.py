"""Builds and installs the client package from the tree the way its README says: offline, with Debian's setuptools.

setuptools writes its build/ and .egg-info beside pyproject.toml; DIST_EXTRA_CONFIG (a distutils config file
setuptools reads) moves them into the test's scratch directory, so that tests leave the source tree as it was.
"""

import subprocess
from pathlib import Path

PIP_OFFLINE = ["--no-build-isolation", "--no-index", "--disable-pip-version-check", "--quiet"]


def pip_install(python: str, package_dir: Path, scratch: Path, *extra, env=None) -> None:
    """`python -m pip install --no-build-isolation --no-index [extra] package_dir`; raises with pip's output.
    `env` adds to the build's environment."""
    scratch.mkdir(parents=True, exist_ok=True)
    config = scratch / "setup.cfg"
    config.write_text(f"[build]\nbuild_base = {scratch / 'build'}\n[egg_info]\negg_base = {scratch}\n")
    command = [python, "-m", "pip", "install", *PIP_OFFLINE, *extra, str(package_dir)]
    result = subprocess.run(command, capture_output=True, text=True, timeout=300,
                            env={"PATH": "/usr/bin:/bin", "DIST_EXTRA_CONFIG": str(config), "HOME": str(scratch),
                                 "PIP_ROOT_USER_ACTION": "ignore", "PYTHONDONTWRITEBYTECODE": "1", **(env or {})})
    if result.returncode != 0:
        raise RuntimeError(f"{' '.join(command)} failed ({result.returncode}):\n{result.stdout}\n{result.stderr}")


def install_into_target(source_dir: Path, target: Path, scratch: Path) -> Path:
    """Installs the package for Debian's /usr/bin/python3 into `target` (a directory for sys.path)."""
    pip_install("/usr/bin/python3", source_dir / "clients" / "python", scratch, "--no-deps", "--target", str(target))
    return target


def make_venv(directory: Path) -> Path:
    """A fresh venv that sees Debian's grpcio, protobuf and setuptools; returns its python."""
    subprocess.run(["/usr/bin/python3", "-m", "venv", "--system-site-packages", str(directory)], check=True,
                   capture_output=True, timeout=120)
    return directory / "bin" / "python"
