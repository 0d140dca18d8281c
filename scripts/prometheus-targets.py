#!/usr/bin/env python3
"""Waits until a Prometheus server scrapes a job's targets: exactly --up of them healthy, and --metric answered by
each. Exit status 0 when it does within --timeout-s, 1 (with what it saw last) when not.
    prometheus-targets.py 127.0.0.1:9090 --job sgplan --up 3 --metric sgplan_plans_finished_total"""
import argparse
import json
import sys
import time
import urllib.error
import urllib.parse
import urllib.request


def get(address, path, query=None):
    url = f"http://{address}{path}" + (f"?{urllib.parse.urlencode(query)}" if query else "")
    with urllib.request.urlopen(url, timeout=5) as response:
        return json.load(response)["data"]


def healthy_targets(address, job):
    targets = get(address, "/api/v1/targets", {"state": "active"})["activeTargets"]
    return [t for t in targets if t["labels"].get("job") == job and t["health"] == "up"]


def instances_answering(address, job, metric):
    result = get(address, "/api/v1/query", {"query": f'{metric}{{job="{job}"}}'})["result"]
    return {r["metric"].get("instance") for r in result}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("address", help="HOST:PORT of Prometheus's HTTP API")
    parser.add_argument("--job", required=True)
    parser.add_argument("--up", type=int, required=True, help="how many healthy targets the job must have")
    parser.add_argument("--metric", required=True, help="a series every target must have been scraped for")
    parser.add_argument("--timeout-s", type=float, default=30)
    args = parser.parse_args()
    deadline = time.monotonic() + args.timeout_s
    seen = "nothing yet"
    while time.monotonic() < deadline:
        try:
            up = {t["labels"]["instance"] for t in healthy_targets(args.address, args.job)}
            answering = instances_answering(args.address, args.job, args.metric)
            seen = f"healthy {sorted(up)}, answering {args.metric}: {sorted(answering)}"
            if len(up) == args.up and up <= answering:
                print(f"prometheus-targets: {seen}")
                return 0
        except (urllib.error.URLError, OSError, KeyError, ValueError) as e:
            seen = f"{type(e).__name__}: {e}"
        time.sleep(1)
    print(f"prometheus-targets: not {args.up} healthy targets of job {args.job} within {args.timeout_s} s: {seen}",
          file=sys.stderr)
    return 1


if __name__ == "__main__":
    sys.exit(main())
