#!/usr/bin/python3
"""An OpenAI-compatible chat server that replays recorded answers, for running sgplan without an API key.

  mock_llm.py [--listen HOST:PORT] [--replies FILE]

POST /v1/chat/completions answers with the first recorded reply whose `when_contains` text occurs in the
request's messages; a request nothing matches gets HTTP 404 with an OpenAI-style error naming the last user
message, so a missing recording is obvious rather than silently wrong. The replies file is JSON:

  [{"when_contains": "go to the kitchen", "reply": "EVENTUALLY enter(room_3)"}, ...]

GET /stats reports how many chat requests arrived (in total and per rule) — how a test proves that a shared
response cache spared the LLM a second request. GET /healthz answers "ok". Standard library only.
"""
import argparse
import json
import sys
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


class Replies:
    def __init__(self, rules):
        self.rules = rules
        self.lock = threading.Lock()
        self.total = 0
        self.unmatched = 0
        self.per_rule = [0] * len(rules)

    @staticmethod
    def load(path):
        if not path:
            return Replies([])
        with open(path, encoding="utf-8") as f:
            rules = json.load(f)
        if not isinstance(rules, list):
            sys.exit(f"mock_llm: {path}: expected a JSON list of {{when_contains, reply}}")
        for i, rule in enumerate(rules):
            if not isinstance(rule, dict) or not isinstance(rule.get("when_contains"), str) \
                    or not isinstance(rule.get("reply"), str):
                sys.exit(f"mock_llm: {path}: entry {i} needs string fields when_contains and reply")
        return Replies(rules)

    def answer(self, messages_text):
        with self.lock:
            self.total += 1
            for i, rule in enumerate(self.rules):
                if rule["when_contains"] in messages_text:
                    self.per_rule[i] += 1
                    return rule["reply"]
            self.unmatched += 1
            return None

    def stats(self):
        with self.lock:
            return {"requests": self.total, "unmatched": self.unmatched,
                    "per_rule": [{"when_contains": r["when_contains"], "requests": n}
                                 for r, n in zip(self.rules, self.per_rule)]}


def make_handler(replies):
    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def _send(self, status, body):
            data = json.dumps(body).encode()
            self.send_response(status)
            self.send_header("Content-Type", "application/json")
            self.send_header("Content-Length", str(len(data)))
            self.end_headers()
            self.wfile.write(data)

        def do_GET(self):
            if self.path == "/healthz":
                self._send(200, "ok")
            elif self.path == "/stats":
                self._send(200, replies.stats())
            else:
                self._send(404, {"error": {"message": f"no such path {self.path}", "type": "not_found"}})

        def do_POST(self):
            if not self.path.rstrip("/").endswith("/chat/completions"):
                self._send(404, {"error": {"message": f"no such path {self.path}", "type": "not_found"}})
                return
            try:
                request = json.loads(self.rfile.read(int(self.headers.get("Content-Length", "0"))))
                messages = request["messages"]
                text = "\n".join(str(m.get("content", "")) for m in messages)
            except (ValueError, KeyError, TypeError, AttributeError) as error:
                self._send(400, {"error": {"message": f"bad chat request: {error}", "type": "invalid_request"}})
                return
            reply = replies.answer(text)
            if reply is None:
                last_user = next((str(m.get("content", "")) for m in reversed(messages) if m.get("role") == "user"), "")
                self._send(404, {"error": {"message": f"no recorded reply for: {last_user[:200]}",
                                           "type": "no_recording"}})
                return
            self._send(200, {
                "id": f"mock-{replies.total}", "object": "chat.completion", "created": int(time.time()),
                "model": request.get("model", "mock"),
                "choices": [{"index": 0, "finish_reason": "stop",
                             "message": {"role": "assistant", "content": reply}}],
                "usage": {"prompt_tokens": len(text.split()), "completion_tokens": len(reply.split()),
                          "total_tokens": len(text.split()) + len(reply.split())},
            })

        def log_message(self, fmt, *args):
            sys.stderr.write("mock_llm: %s %s\n" % (self.address_string(), fmt % args))

    return Handler


def main():
    parser = argparse.ArgumentParser(description="OpenAI-compatible replay server for sgplan")
    parser.add_argument("--listen", default="127.0.0.1:8000", help="HOST:PORT (port 0 = any free port)")
    parser.add_argument("--replies", default="", help="JSON list of {when_contains, reply}")
    args = parser.parse_args()
    host, _, port = args.listen.rpartition(":")
    server = ThreadingHTTPServer((host, int(port)), make_handler(Replies.load(args.replies)))
    # The first line says where it listens (port 0 picks one): scripts read it.
    print(f"mock_llm: serving on {server.server_address[0]}:{server.server_address[1]}", flush=True)
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    main()
