"""Real processes for the client tests: sgplan-server on a loopback port read from its log, and the replay LLM.

Output goes to a log file (a pipe nobody drains would fill); a process that never says it serves fails the test
with the end of its log.
"""

import os
import re
import signal
import subprocess
import time
from pathlib import Path

SERVING_LINE = re.compile(r"msg=serving .*port=(\d+)")
MOCK_LLM_LINE = re.compile(r"mock_llm: serving on [\d.]+:(\d+)")


class LoggedProcess:
    """A child process whose stdout and stderr go to `log_path`; started when a line matches `ready`."""

    def __init__(self, argv, log_path: Path, ready: re.Pattern, env=None):
        self.argv = [str(a) for a in argv]
        self.log_path = log_path
        self.ready = ready
        self.env = env
        self.process = None
        self.port = None

    def start(self, timeout_s: float = 20.0) -> "LoggedProcess":
        with open(self.log_path, "ab") as log:
            self.process = subprocess.Popen(self.argv, stdout=log, stderr=subprocess.STDOUT, env=self.env)
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            match = self.ready.search(self.log())
            if match:
                self.port = int(match.group(1))
                return self
            if self.process.poll() is not None:
                break
            time.sleep(0.02)
        self.kill()
        raise RuntimeError(f"{self.argv[0]} did not start (exit {self.process.returncode}); its log:\n"
                           f"{self.log()[-3000:]}")

    @property
    def address(self) -> str:
        return f"127.0.0.1:{self.port}"

    def log(self) -> str:
        return self.log_path.read_text(errors="replace") if self.log_path.exists() else ""

    def stop(self, timeout_s: float = 5.0) -> int:
        """SIGTERM, then SIGKILL after timeout_s; returns the exit status."""
        if self.process is None or self.process.poll() is not None:
            return self.process.returncode if self.process else 0
        self.process.send_signal(signal.SIGTERM)
        try:
            return self.process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return self.kill()

    def kill(self) -> int:
        if self.process is not None and self.process.poll() is None:
            self.process.kill()
        return self.process.wait() if self.process is not None else 0


def sgplan_server(binary: Path, log_path: Path, *args, port: int = 0, env=None) -> LoggedProcess:
    """An sgplan-server on 127.0.0.1:port (0: any free port) with the given flags, not yet started."""
    return LoggedProcess([binary, "--listen", f"127.0.0.1:{port}", *args], log_path, SERVING_LINE,
                         env={**os.environ, **(env or {})})


def mock_llm(source_dir: Path, replies: Path, log_path: Path) -> LoggedProcess:
    """The repository's replay LLM (docker/mock-llm/mock_llm.py), an OpenAI-compatible endpoint."""
    script = source_dir / "docker" / "mock-llm" / "mock_llm.py"
    return LoggedProcess(["/usr/bin/python3", script, "--listen", "127.0.0.1:0", "--replies", replies], log_path,
                         MOCK_LLM_LINE)
