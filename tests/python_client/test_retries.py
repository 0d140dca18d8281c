"""Retries: a read-only call rides out a server restart on the same port, a mutating call is not retried; and
the policy's pieces on their own (which failures are transient, the backoff, the deadline)."""

import random
import threading
import time

import grpc
import pytest

import processes


class FakeRpcError(grpc.RpcError):
    def __init__(self, code, details):
        self._code, self._details = code, details

    def code(self):
        return self._code

    def details(self):
        return self._details


def test_a_read_only_call_retries_across_a_restart_and_a_mutating_one_does_not(sgplan, paths, data_root, tmp_path):
    log = tmp_path / "server.log"
    first = processes.sgplan_server(paths.server_bin, log, "--data-root", data_root).start()
    port = first.port
    retries = []
    policy = sgplan.RetryPolicy(max_attempts=30, initial_backoff_s=0.05, max_backoff_s=0.3,
                                on_retry=retries.append)
    with sgplan.Client(first.address, retry=policy) as client:
        client.load_scene(path="demo_scene.pb", scene_id="before")
        first.kill()

        with pytest.raises(sgplan.SgplanError) as refused:
            client.load_scene(path="demo_scene.pb", scene_id="while-down")
        assert refused.value.code == grpc.StatusCode.UNAVAILABLE and retries == []

        second = processes.sgplan_server(paths.server_bin, log, "--data-root", data_root, port=port)
        restart = threading.Timer(1.0, second.start)
        restart.start()
        try:
            started = time.monotonic()
            scenes = client.scenes(timeout_s=20)
            waited = time.monotonic() - started
        finally:
            restart.join()
            second.stop()
    assert scenes == []  # a new process: the scene loaded before the kill went with the old one
    assert waited >= 0.9 and len(retries) >= 1
    assert {(r.method, r.code) for r in retries} == {("ListScenes", grpc.StatusCode.UNAVAILABLE)}
    assert [r.attempt for r in retries] == list(range(1, len(retries) + 1))


def test_only_transient_failures_are_retried(sgplan):
    retry = sgplan.retry
    assert retry.is_transient(grpc.StatusCode.UNAVAILABLE, "failed to connect to all addresses")
    assert retry.is_transient(grpc.StatusCode.INTERNAL, "Received RST_STREAM with error code 2")
    assert not retry.is_transient(grpc.StatusCode.INTERNAL, "the planner failed")
    for code in (grpc.StatusCode.NOT_FOUND, grpc.StatusCode.INVALID_ARGUMENT, grpc.StatusCode.DEADLINE_EXCEEDED,
                 grpc.StatusCode.RESOURCE_EXHAUSTED, grpc.StatusCode.CANCELLED):
        assert not retry.is_transient(code, "")


def test_backoff_grows_to_its_cap_within_the_jitter(sgplan):
    policy = sgplan.RetryPolicy(max_attempts=7, initial_backoff_s=0.1, max_backoff_s=1.0, multiplier=2, jitter=0.2)
    delays = list(policy.delays(random.Random(1)))
    assert len(delays) == 6
    for delay, base in zip(delays, [0.1, 0.2, 0.4, 0.8, 1.0, 1.0]):
        assert base * 0.8 <= delay <= base * 1.2
    with pytest.raises(ValueError):
        sgplan.RetryPolicy(max_attempts=0)


def test_retries_stop_at_the_attempt_limit_and_the_deadline(sgplan):
    retry = sgplan.retry
    calls, sleeps, waited = [], [], []

    def failing(timeout_s, wait_for_ready):
        calls.append(timeout_s)
        waited.append(wait_for_ready)
        raise FakeRpcError(grpc.StatusCode.UNAVAILABLE, "down")

    policy = sgplan.RetryPolicy(max_attempts=4, initial_backoff_s=0.5, jitter=0)
    with pytest.raises(FakeRpcError):
        retry.call_with_retries("GetStats", failing, policy, retry.Deadline(None), sleep=sleeps.append)
    assert len(calls) == 4 and sleeps == [0.5, 1.0, 2.0]
    assert waited == [False, True, True, True]  # the first attempt fails fast, retries wait for the server

    now = [0.0]
    calls.clear()
    sleeps.clear()

    def advance(seconds):
        sleeps.append(seconds)
        now[0] += seconds

    deadline = retry.Deadline(1.6, clock=lambda: now[0])
    with pytest.raises(FakeRpcError):
        retry.call_with_retries("GetStats", failing, policy, deadline, sleep=advance)
    assert sleeps == [0.5, 1.0] and calls == pytest.approx([1.6, 1.1, 0.1])


def test_a_server_fault_is_raised_at_once(sgplan):
    retry = sgplan.retry
    calls = []

    def faulty(timeout_s, wait_for_ready):
        calls.append(timeout_s)
        raise FakeRpcError(grpc.StatusCode.INTERNAL, "the planner failed")

    with pytest.raises(FakeRpcError):
        retry.call_with_retries("GetStats", faulty, sgplan.RetryPolicy(), retry.Deadline(5.0), sleep=lambda s: None)
    assert len(calls) == 1


class FakeStream:
    """A Plan call's stand-in: yields `updates`, then raises `error` (if any); cancel() makes it raise CANCELLED."""

    def __init__(self, updates, error=None):
        self._items = iter(updates)
        self._error = error
        self.cancelled = False

    def __next__(self):
        if self.cancelled:
            raise FakeRpcError(grpc.StatusCode.CANCELLED, "Locally cancelled by application!")
        item = next(self._items, None)
        if item is not None:
            return item
        if self._error is not None:
            raise self._error
        raise StopIteration

    def cancel(self):
        self.cancelled = True


def plan_stream(sgplan, calls, retries=None):
    """A PlanStream over the given FakeStreams, one per (re)start; records each start's wait_for_ready."""
    started = []

    def start(timeout_s, wait_for_ready):
        started.append(wait_for_ready)
        return calls[len(started) - 1]

    policy = sgplan.RetryPolicy(initial_backoff_s=0.01, on_retry=None if retries is None else retries.append)
    return sgplan.PlanStream(start, policy, sgplan.retry.Deadline(10.0), sleep=lambda s: None), started


def test_a_plan_that_fails_before_its_first_update_starts_again(sgplan):
    unavailable = FakeRpcError(grpc.StatusCode.UNAVAILABLE, "connection refused")
    retries = []
    stream, started = plan_stream(sgplan, [FakeStream([], unavailable), FakeStream(["first", "last"])], retries)
    assert list(stream) == ["first", "last"] and stream.last == "last" and stream.done
    assert started == [False, True] and [r.method for r in retries] == ["Plan"]


def test_a_plan_that_fails_after_an_update_raises(sgplan):
    reset = FakeRpcError(grpc.StatusCode.INTERNAL, "Received RST_STREAM with error code 2")
    stream, started = plan_stream(sgplan, [FakeStream(["first"], reset), FakeStream(["again"])])
    assert next(stream) == "first"
    with pytest.raises(sgplan.SgplanError) as raised:
        next(stream)
    assert raised.value.code == grpc.StatusCode.INTERNAL and started == [False]


def test_a_cancelled_plan_ends_quietly(sgplan):
    stream, _ = plan_stream(sgplan, [FakeStream(["first", "second"])])
    assert next(stream) == "first"
    stream.cancel()
    assert list(stream) == [] and stream.cancelled and stream.final() == "first"
