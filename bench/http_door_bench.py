#!/usr/bin/env python3
"""HTTP door benchmark: the same unary calls over gRPC and over JSON, side by side, and /metrics scrapes.

Against a running sgplan-server with --http-listen (and the demo scene loaded as `demo`, e.g. by scripts/run.sh):
    bench/http_door_bench.py --grpc 127.0.0.1:50051 --http 127.0.0.1:8080 [--calls 1000] [--scene demo]
        [--formula F] [--starts 10]
Per method: median / p99 / worst milliseconds of each transport and the ratio of the medians. The gRPC calls send the
request's bytes without generated code (a GetSceneRequest is field 1, the scene id); the HTTP calls keep one
connection alive, as a gRPC channel does. Then `--calls` more calls over every unary method, a share of them
refused (unknown scene, bad formula, bad path) so that calls, codes and latency buckets all have series, and
/metrics: scrape time after those calls, and its size in series. Last, the formula is planned from `--starts`
nodes over both doors, alternating (the gRPC stream read as raw bytes: only each message's arrival is timed), and
each update's delivery lag (client arrival since the request minus the update's own elapsed_s) of the event
stream is set beside the gRPC stream's for the same start and update."""
import argparse
import http.client
import json
import statistics
import struct
import time

import grpc

# The mission of scripts/demo.sh's first plan, over the demo building.
DEMO_FORMULA = "F(enter(room_20) & F reach(object_32))"


def percentiles(ms):
    ms = sorted(ms)
    return statistics.median(ms), ms[min(len(ms) - 1, int(0.99 * len(ms)))], ms[-1]


def get_scene_bytes(scene):
    data = scene.encode()
    return b"\x0a" + bytes([len(data)]) + data  # field 1, length-delimited (ids under 128 bytes)


def time_grpc(channel, method, payload, calls):
    call = channel.unary_unary(f"/sgplan.v1.ScenePlanner/{method}")
    out = []
    for _ in range(calls):
        t0 = time.perf_counter()
        call(payload, timeout=30)
        out.append(1e3 * (time.perf_counter() - t0))
    return out


def time_http(conn, path, body, calls, method="POST"):
    out = []
    for _ in range(calls):
        t0 = time.perf_counter()
        conn.request(method, path, body=body, headers={"Content-Type": "application/json"})
        response = conn.getresponse()
        response.read()
        if response.status != 200:
            raise SystemExit(f"{path}: HTTP {response.status}")
        out.append(1e3 * (time.perf_counter() - t0))
    return out


def post_json(conn, path, body):
    conn.request("POST", path, body=json.dumps(body), headers={"Content-Type": "application/json"})
    response = conn.getresponse()
    return response.status, response.read()


def mixed_calls(conn, scene, calls):
    """`calls` JSON calls over the unary methods, about a third of them refused with different codes."""
    cases = [
        ("ListScenes", {}), ("GetScene", {"sceneId": scene}), ("GetScene", {"sceneId": "no-such-scene"}),
        ("CompileMission", {"sceneId": scene, "formula": DEMO_FORMULA, "missionId": "bench"}),
        ("CompileMission", {"sceneId": scene, "formula": "F (", "missionId": "bad"}),
        ("ValidatePath", {"sceneId": scene, "missionId": "bench", "nodes": ["0", "1"]}),
        ("ValidatePath", {"sceneId": scene, "missionId": "no-such-mission", "nodes": ["0"]}),
        ("GetStats", {}), ("LoadScene", {"sceneId": "x", "path": "/nowhere/outside/the/roots.pb"}),
        ("DeleteScene", {"sceneId": "no-such-scene"}),
    ]
    codes = {}
    for i in range(calls):
        method, body = cases[i % len(cases)]
        status, _ = post_json(conn, f"/v1/{method}", body)
        codes[status] = codes.get(status, 0) + 1
    return codes


def read_varint(data, i):
    value, shift = 0, 0
    while True:
        value |= (data[i] & 0x7F) << shift
        shift += 7
        i += 1
        if data[i - 1] < 0x80:
            return value, i


def elapsed_of(update_bytes):
    """PlanUpdate.elapsed_s (field 4, a double) from the message's bytes."""
    i = 0
    while i < len(update_bytes):
        key, i = read_varint(update_bytes, i)
        number, wire = key >> 3, key & 7
        if wire == 1 and number == 4:
            return struct.unpack_from("<d", update_bytes, i)[0]
        if wire == 0:
            _, i = read_varint(update_bytes, i)
        elif wire == 1:
            i += 8
        elif wire == 5:
            i += 4
        else:
            length, i = read_varint(update_bytes, i)
            i += length
    return 0.0


def grpc_plan_lags(channel, request_bytes):
    """Per update of one gRPC Plan stream: its arrival since the request minus its elapsed_s, in seconds."""
    call = channel.unary_stream("/sgplan.v1.ScenePlanner/Plan", request_serializer=None, response_deserializer=None)
    t0 = time.perf_counter()
    return [time.perf_counter() - t0 - elapsed_of(update) for update in call(request_bytes, timeout=60)]


def sse_plan_lags(conn, body):
    """The same for one event stream: each `event: update` block, timed when its last byte is read (read1: what
    has arrived, without waiting for a line or a buffer to fill). The JSON is parsed after the stream ends, so
    that parsing one update does not delay reading the next (the gRPC side reads elapsed_s without parsing)."""
    t0 = time.perf_counter()
    conn.request("POST", "/v1/Plan", body=json.dumps(body), headers={"Content-Type": "application/json"})
    response = conn.getresponse()
    arrived, pending = [], b""
    while True:
        data = response.read1(1 << 20)
        if not data:
            break
        arrival = time.perf_counter() - t0
        pending += data
        *blocks, pending = pending.split(b"\n\n")
        arrived.extend((arrival, block) for block in blocks if block.startswith(b"event: update\ndata: "))
    return [arrival - json.loads(block[len(b"event: update\ndata: "):]).get("elapsedS", 0.0)
            for arrival, block in arrived]


def plan_request_bytes(scene, mission, start):
    def field(number, data):
        return bytes([number << 3 | 2, len(data)]) + data
    # PlanRequest: scene_id = 1, mission_id = 2, start_node = 3 (varint).
    varint, n = b"", start
    while True:
        varint += bytes([(n & 0x7F) | (0x80 if n > 0x7F else 0)])
        n >>= 7
        if n == 0:
            break
    return field(1, scene.encode()) + field(2, mission.encode()) + bytes([3 << 3]) + varint


def stream_delays(channel, conn, args):
    """Per update: how much later the event stream delivered it than the gRPC stream did, in ms; and the same for
    the first update of each plan and for the later ones (which may wait for the one before them)."""
    post_json(conn, "/v1/CompileMission", {"sceneId": args.scene, "formula": args.formula, "missionId": "stream"})
    _, info = post_json(conn, "/v1/GetScene", {"sceneId": args.scene})
    nodes = int(json.loads(info)["numNodes"])
    extra, first, later = [], [], []
    for k in range(args.starts):
        start = (k * 7919) % nodes
        grpc_lags = grpc_plan_lags(channel, plan_request_bytes(args.scene, "stream", start))
        sse_lags = sse_plan_lags(conn, {"sceneId": args.scene, "missionId": "stream", "startNode": str(start)})
        delays = [1e3 * (h - g) for g, h in zip(grpc_lags, sse_lags)]
        extra.extend(delays)
        first.extend(delays[:1])
        later.extend(delays[1:])
    return extra, first, later


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grpc", default="127.0.0.1:50051")
    parser.add_argument("--http", default="127.0.0.1:8080")
    parser.add_argument("--calls", type=int, default=1000)
    parser.add_argument("--scene", default="demo")
    parser.add_argument("--formula", default=DEMO_FORMULA)
    parser.add_argument("--starts", type=int, default=10)
    args = parser.parse_args()
    channel = grpc.insecure_channel(args.grpc)
    host, port = args.http.rsplit(":", 1)
    conn = http.client.HTTPConnection(host, int(port), timeout=30)
    cases = [("ListScenes", b"", "{}"), ("GetScene", get_scene_bytes(args.scene), json.dumps({"sceneId": args.scene}))]
    print(f"{'method':<12} {'gRPC ms median/p99/worst':>26} {'JSON ms median/p99/worst':>26} {'JSON/gRPC':>10}")
    for method, payload, body in cases:
        time_grpc(channel, method, payload, 20)  # warm both
        time_http(conn, f"/v1/{method}", body, 20)
        g = percentiles(time_grpc(channel, method, payload, args.calls))
        h = percentiles(time_http(conn, f"/v1/{method}", body, args.calls))
        print(f"{method:<12} {g[0]:8.3f} {g[1]:8.3f} {g[2]:8.3f} {h[0]:8.3f} {h[1]:8.3f} {h[2]:8.3f} {h[0] / g[0]:9.2f}x")
    codes = mixed_calls(conn, args.scene, args.calls)
    print(f"{args.calls} more calls over every unary method, HTTP codes {dict(sorted(codes.items()))}")
    scrapes = time_http(conn, "/metrics", None, 200, method="GET")
    conn.request("GET", "/metrics")
    text = conn.getresponse().read().decode()
    series = sum(1 for line in text.splitlines() if line and not line.startswith("#"))
    s = percentiles(scrapes)
    print(f"/metrics after {3 * args.calls + 40} calls: {series} series, {len(text)} bytes; "
          f"scrape ms median {s[0]:.3f} p99 {s[1]:.3f} worst {s[2]:.3f}")
    extra, first, later = stream_delays(channel, conn, args)
    if extra:
        d = percentiles(extra)
        print(f"Plan, {args.starts} starts, {len(extra)} updates: event stream minus gRPC stream delivery, ms "
              f"median {d[0]:.3f} p99 {d[1]:.3f} worst {d[2]:.3f}")
        for name, delays in (("first update of a plan", first), ("later updates", later)):
            if delays:
                d = percentiles(delays)
                print(f"  {name} ({len(delays)}): median {d[0]:.3f} worst {d[2]:.3f}")


if __name__ == "__main__":
    main()
