#!/usr/bin/env python3
"""Parses Prometheus text exposition (the file named, else stdin) with the Prometheus Python client's own parser and prints one line per
sample: `<family type> <sample name>{<labels>} <value>`. Exits 1, with the parser's error, on text it rejects, and
on a family without a TYPE (the parser would call it `unknown`)."""
import sys

from prometheus_client.parser import text_string_to_metric_families


def main():
    text = open(sys.argv[1], encoding="utf-8").read() if len(sys.argv) > 1 else sys.stdin.read()
    try:
        families = list(text_string_to_metric_families(text))
    except Exception as error:  # the parser raises ValueError and friends on malformed text
        print(f"rejected: {error}", file=sys.stderr)
        return 1
    for family in families:
        if family.type == "unknown":
            print(f"rejected: family {family.name} has no TYPE", file=sys.stderr)
            return 1
        for sample in family.samples:
            labels = ",".join(f'{k}="{v}"' for k, v in sorted(sample.labels.items()))
            print(f"{family.type} {sample.name}{{{labels}}} {sample.value!r}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
