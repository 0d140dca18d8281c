#!/usr/bin/env bash
# The main job: installs dependencies, builds Release, generates the bundled demo scene, starts
# sgplan-server on 127.0.0.1:50051 (SGPLAN_LISTEN overrides), with its HTTP door (metrics, health, JSON) on
# 127.0.0.1:8080 (SGPLAN_HTTP_LISTEN overrides; empty turns it off), and runs the demo client against it; the
# server then keeps serving until Ctrl-C. Extra arguments go to the server (e.g. --data-root DIR).
#   SGPLAN_EXIT_AFTER_DEMO=1  stop the server and exit once the demo has run (0 when it passed), for checks such
#                             as CI's run of this command on a fresh machine
set -euo pipefail
cd "$(dirname "$0")/.."

bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${SGPLAN_JOBS:-2}" --target sgplan-server sgplan

mkdir -p build/demo
build/bin/sgplan scene generate --demo build/demo/demo_scene.pb
roots=(--data-root build/demo)
if [ -d ../shared/data/paper-scenes ]; then roots+=(--data-root ../shared/data/paper-scenes); fi

listen="${SGPLAN_LISTEN:-127.0.0.1:50051}"
http="${SGPLAN_HTTP_LISTEN-127.0.0.1:8080}"
http_args=()
if [ -n "$http" ]; then http_args=(--http-listen "$http"); fi
build/bin/sgplan-server --listen "$listen" "${http_args[@]}" "${roots[@]}" "$@" &
server_pid=$!
trap 'kill -TERM "$server_pid" 2> /dev/null || true' INT TERM EXIT

if ! bash scripts/demo.sh --server "$listen" --out build/demo/render; then
  echo "run.sh: the demo failed" >&2
  exit 1
fi
if [ "${SGPLAN_EXIT_AFTER_DEMO:-0}" = "1" ]; then
  kill -TERM "$server_pid"
  wait "$server_pid"
  echo "run.sh: demo done, server stopped (SGPLAN_EXIT_AFTER_DEMO=1)"
  exit 0
fi
echo
echo "sgplan-server is serving on $listen (pid $server_pid); Ctrl-C stops it."
if [ -n "$http" ]; then
  echo "HTTP: http://$http/metrics (Prometheus), /healthz, /readyz, POST http://$http/v1/<Method> (JSON)"
  echo "Viewer: http://$http/ (pick the scene 'demo', compile a mission, click a start on the map)"
fi
wait "$server_pid"
