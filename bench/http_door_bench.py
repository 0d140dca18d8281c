#!/usr/bin/env python3
"""HTTP door benchmark: the same unary calls over gRPC and over JSON, side by side, and /metrics scrapes.

Against a running sgplan-server with --http-listen (and the demo scene loaded as `demo`, e.g. by scripts/run.sh):
    bench/http_door_bench.py --grpc 127.0.0.1:50051 --http 127.0.0.1:8080 [--calls 1000] [--scene demo]
Per method: median / p99 / worst milliseconds of each transport and the ratio of the medians. The gRPC calls send the
request's bytes without generated code (a GetSceneRequest is field 1, the scene id); the HTTP calls keep one
connection alive, as a gRPC channel does. Then /metrics: scrape time after those calls, and its size in series."""
import argparse
import http.client
import json
import statistics
import time

import grpc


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


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--grpc", default="127.0.0.1:50051")
    parser.add_argument("--http", default="127.0.0.1:8080")
    parser.add_argument("--calls", type=int, default=1000)
    parser.add_argument("--scene", default="demo")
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
    scrapes = time_http(conn, "/metrics", None, 200, method="GET")
    conn.request("GET", "/metrics")
    text = conn.getresponse().read().decode()
    series = sum(1 for line in text.splitlines() if line and not line.startswith("#"))
    s = percentiles(scrapes)
    print(f"/metrics after {2 * args.calls + 40} calls: {series} series, {len(text)} bytes; "
          f"scrape ms median {s[0]:.3f} p99 {s[1]:.3f} worst {s[2]:.3f}")


if __name__ == "__main__":
    main()
