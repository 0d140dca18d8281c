"""Retries with exponential backoff for read-only calls, within the call's deadline.

Only transient failures are retried: UNAVAILABLE (no server answered: it is restarting, or a replica died before
answering) and INTERNAL carrying an HTTP/2 stream reset, which is how gRPC reports a proxy (nginx) resetting a
stream whose replica died mid-call (README "Deployment"). Any other INTERNAL is a server fault and is raised.
The client never retries calls that change state (LoadScene, CompileMission, UpdateScene, ...): a retry after a
lost answer could apply them twice.

The first attempt fails fast. The retries wait for the channel to connect (gRPC's wait_for_ready) for what is
left of the deadline: a fail-fast call keeps failing on the channel's last connection error until gRPC happens to
reconnect (with grpcio 1.51, about 9 s after a server that was down for 1 s came back), whereas a waiting call is
sent as soon as the server accepts.
"""

from __future__ import annotations

import random
import time
from dataclasses import dataclass
from typing import Callable, Iterator, Optional, TypeVar

import grpc

from .errors import status_of

T = TypeVar("T")


@dataclass(frozen=True)
class RetryEvent:
    """What `RetryPolicy.on_retry` is told before each retry."""

    method: str
    attempt: int            # the attempt that failed, from 1
    code: grpc.StatusCode
    details: str
    delay_s: float          # the wait before the next attempt


@dataclass(frozen=True)
class RetryPolicy:
    """How often and how patiently read-only calls are retried.

    Up to `max_attempts` calls in all. Delays before each retry grow from `initial_backoff_s` by `multiplier`
    up to `max_backoff_s`, each spread by +-`jitter` (a fraction) so that clients a restart cut off together do
    not come back together; a retry is only made when its delay still leaves time before the call's deadline,
    and then waits for the server up to that deadline. `on_retry` (optional) sees a RetryEvent before each
    delay, e.g. to log it.
    """

    max_attempts: int = 6
    initial_backoff_s: float = 0.2
    max_backoff_s: float = 3.0
    multiplier: float = 2.0
    jitter: float = 0.2
    on_retry: Optional[Callable[[RetryEvent], None]] = None

    def __post_init__(self):
        if self.max_attempts < 1:
            raise ValueError(f"RetryPolicy.max_attempts must be at least 1, not {self.max_attempts}")
        if self.initial_backoff_s < 0 or self.max_backoff_s < 0 or self.multiplier < 1:
            raise ValueError("RetryPolicy: backoffs must be >= 0 and the multiplier >= 1")
        if not 0 <= self.jitter < 1:
            raise ValueError(f"RetryPolicy.jitter is a fraction in [0, 1), not {self.jitter}")

    def delays(self, rng: random.Random) -> Iterator[float]:
        """The waits before attempts 2, 3, ..., max_attempts."""
        base = self.initial_backoff_s
        for _ in range(self.max_attempts - 1):
            yield base * (1 + self.jitter * (2 * rng.random() - 1))
            base = min(base * self.multiplier, self.max_backoff_s)


NO_RETRIES = RetryPolicy(max_attempts=1)


def is_transient(code: grpc.StatusCode, details: str) -> bool:
    """Whether a failure may pass by itself: no server reached, or a proxy reset the stream."""
    if code == grpc.StatusCode.UNAVAILABLE:
        return True
    return code == grpc.StatusCode.INTERNAL and "RST_STREAM" in (details or "")


class Deadline:
    """A call's deadline on the monotonic clock; None means no deadline."""

    def __init__(self, timeout_s: Optional[float], clock: Callable[[], float] = time.monotonic):
        self._clock = clock
        self._end = None if timeout_s is None else clock() + timeout_s

    def remaining_s(self) -> Optional[float]:
        return None if self._end is None else max(0.0, self._end - self._clock())

    def allows_wait(self, delay_s: float) -> bool:
        remaining = self.remaining_s()
        return remaining is None or remaining > delay_s


def call_with_retries(method: str, attempt: Callable[[Optional[float], bool], T], policy: RetryPolicy,
                      deadline: Deadline, *, sleep: Callable[[float], None] = time.sleep,
                      rng: Optional[random.Random] = None) -> T:
    """Runs `attempt(timeout_s, wait_for_ready)` until it returns, retrying transient grpc.RpcErrors as `policy`
    allows. Each attempt gets what is left of the deadline; retries wait for the channel to be ready. The last
    error is raised as grpc raised it.
    """
    delays = policy.delays(rng or random.Random())
    number = 1
    while True:
        try:
            return attempt(deadline.remaining_s(), number > 1)
        except grpc.RpcError as error:
            code, details = status_of(error)
            delay = next(delays, None) if is_transient(code, details) else None
            if delay is None or not deadline.allows_wait(delay):
                raise
            if policy.on_retry is not None:
                policy.on_retry(RetryEvent(method, number, code, details, delay))
            sleep(delay)
            number += 1
