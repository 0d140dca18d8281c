"""PlanStream: the improving solutions of one Plan call, as an iterator that can be cancelled.

Iterating yields sgplan.v1 PlanUpdate messages as the server streams them: IMPROVED ones, then a last one whose
status ends the plan (OPTIMAL, TIME_LIMIT, INFEASIBLE, CANCELLED). `cancel()` (from any thread) stops the call:
the server frees the plan at its next update, and the iteration ends quietly. A stream that fails before its
first update is started again, as read-only calls are retried; once updates arrived, a failure is raised, never
hidden by a restart that would stream them again.
"""

from __future__ import annotations

import random
import threading
import time
from typing import Callable, Iterator, Optional

import grpc

from .errors import SgplanError, status_of
from .retry import Deadline, RetryEvent, RetryPolicy, is_transient


class PlanStream:
    """Iterator of PlanUpdate messages; also a context manager that cancels the call on leaving early."""

    def __init__(self, start: Callable[[Optional[float], bool], grpc.Call], policy: RetryPolicy, deadline: Deadline,
                 sleep: Callable[[float], None] = time.sleep):
        self._start = start
        self._policy = policy
        self._deadline = deadline
        self._sleep = sleep
        self._delays = policy.delays(random.Random())
        self._attempt = 1
        self._lock = threading.Lock()
        self._cancel_requested = False
        self._done = False
        self.updates = 0
        self.last = None  # the latest PlanUpdate received
        self._call = start(deadline.remaining_s(), False)

    def __iter__(self) -> Iterator:
        return self

    def __next__(self):
        while not self._done:
            try:
                update = next(self._call)
            except StopIteration:
                self._done = True
                raise
            except grpc.RpcError as error:
                if not self._restart_after(error):
                    self._done = True
                    if self._cancel_requested:
                        raise StopIteration from None
                    raise SgplanError.from_rpc_error("Plan", error) from error
                continue
            self.updates += 1
            self.last = update
            return update
        raise StopIteration

    def cancel(self) -> None:
        """Stops the plan; safe from any thread and after the end."""
        with self._lock:
            self._cancel_requested = True
            self._call.cancel()

    @property
    def cancelled(self) -> bool:
        """Whether cancel() was called."""
        return self._cancel_requested

    @property
    def done(self) -> bool:
        """Whether the stream has ended: its last update read, cancelled, or failed."""
        return self._done

    def final(self):
        """Reads the stream to its end and returns the last update (None when cancelled before the first)."""
        for _ in self:
            pass
        return self.last

    def __enter__(self) -> "PlanStream":
        return self

    def __exit__(self, *exc) -> None:
        if not self._done:
            self.cancel()

    def _restart_after(self, error: grpc.RpcError) -> bool:
        """Starts the call again when nothing was streamed yet and the failure is transient."""
        code, details = status_of(error)
        if self._cancel_requested or self.updates > 0 or not is_transient(code, details):
            return False
        delay = next(self._delays, None)
        if delay is None or not self._deadline.allows_wait(delay):
            return False
        if self._policy.on_retry is not None:
            self._policy.on_retry(RetryEvent("Plan", self._attempt, code, details, delay))
        self._sleep(delay)
        self._attempt += 1
        with self._lock:
            if self._cancel_requested:
                return False
            self._call = self._start(self._deadline.remaining_s(), True)  # waits for the server to be back
        return True
