#!/usr/bin/env bash
# The compose check: brings docker/compose.yaml up with Debian's podman-compose — with docker/compose.local.yaml,
# whose nginx, Redis and Python images are built here on the local Debian base, since no registry can be reached —
# and runs a client's workflow through its nginx: LoadScene of a scene file on the shared volume, CompileMission,
# TranslateMission with the replay LLM, plans spread over every replica, ValidatePath, ListScenes, then scales the
# replicas up (nginx restarted, as README says), plans on the new ones, checks that Prometheus (the `metrics`
# profile) scrapes every replica's /metrics, DeleteScene, and takes the stack down.
# Needs the sgplan image (SGPLAN_IMAGE, default localhost/sgplan:dev; built by container-build.sh when missing).
set -euo pipefail
source "$(dirname "$0")/container-env.sh"
container_require_root
cd "$SGPLAN_REPO"

bash scripts/install-deps.sh --container
bash scripts/container-base.sh
podman image exists "$SGPLAN_IMAGE" || bash scripts/container-build.sh
t0=$(date +%s)
for name in nginx redis python prometheus; do
  podman build --quiet --network=host --pull=never -f "docker/local/$name.Dockerfile" \
    -t "localhost/sgplan-local-$name:dev" docker/local >/dev/null
done
t_images=$(date +%s)

project="sgplan-compose-$$"
free_port() { /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
port="$(free_port)"
prometheus_port="$(free_port)"
scenes="$(mktemp -d /tmp/sgplan-compose-scenes.XXXXXX)"
chmod 0777 "$scenes"
export SGPLAN_PORT="$port" SGPLAN_PROMETHEUS_PORT="$prometheus_port" SGPLAN_SCENES_DIR="$scenes" SGPLAN_REPLICAS=2
export OPENAI_API_KEY=none
compose() { podman-compose -p "$project" -f docker/compose.yaml -f docker/compose.local.yaml "$@"; }
failures=0
pass() { echo "compose-test: PASS $*"; }
fail() { echo "compose-test: FAIL $*"; failures=$((failures + 1)); }
# Everything the project made, by its label (compose down only knows the replicas SGPLAN_REPLICAS says now).
remove_project() {
  podman ps -aq --filter "label=io.podman.compose.project=$project" | xargs -r podman rm -f -t 2 >/dev/null 2>&1 || true
  podman network rm -f "${project}_default" >/dev/null 2>&1 || true
  podman volume rm -f "${project}_redis-data" >/dev/null 2>&1 || true
}
cleanup() {
  remove_project
  rm -rf "$scenes"
}
trap cleanup EXIT

# The CLI from the sgplan image, on the host network, against nginx's published port.
cli() {
  podman run --rm --network=host --pull=never --entrypoint /opt/sgplan/bin/sgplan -v "$scenes:/out" \
    "$SGPLAN_IMAGE" --server "127.0.0.1:$port" "$@"
}
podman run --rm --network=host --pull=never --entrypoint /opt/sgplan/bin/sgplan -v "$scenes:/out" "$SGPLAN_IMAGE" \
  scene generate --demo /out/demo.pb >/dev/null

compose up -d --no-build >"$scenes/up.log" 2>&1 || { cat "$scenes/up.log"; fail "podman-compose up"; exit 1; }
up=0
for _ in $(seq 1 150); do
  if cli health >/dev/null 2>&1; then up=1; break; fi
  sleep 0.2
done
if [ "$up" = 1 ]; then pass "nginx answers health on 127.0.0.1:$port"; else
  fail "nginx did not answer health"; compose logs >&2 || true; exit 1
fi
t_up=$(date +%s)

expect() {  # expect DESCRIPTION PATTERN COMMAND...: the command succeeds and prints PATTERN
  local what="$1" pattern="$2"; shift 2
  local out
  if out="$("$@" 2>&1)" && grep -qE "$pattern" <<<"$out"; then pass "$what"; else
    fail "$what"; echo "$out" | tail -n 5 >&2
  fi
}
expect "LoadScene of the shared volume's file through nginx" "d3" cli scene load demo.pb --id d3
expect "CompileMission through nginx" "m3" cli mission compile d3 "F(enter(room_20) & F reach(object_32))" --id m3
expect "TranslateMission with the replay LLM through nginx" "t3" \
  cli mission translate d3 "Go to the kitchen on the ground floor, then reach the laptop in the office upstairs." --id t3
for i in 1 2 3 4 5 6; do
  expect "plan $i of m3 through nginx ends OPTIMAL" "OPTIMAL" cli plan d3 m3 --start-node 0
done
expect "plan of t3 through nginx ends OPTIMAL" "OPTIMAL" cli plan d3 t3 --start-node 0
expect "scene list through nginx shows d3 on every call" "d3" cli scene list
expect "scene list again (the other replica)" "d3" cli scene list
rebuilt="$(compose logs sgplan 2>&1 | grep -c 'rebuilt from the registry' || true)"
if [ "$rebuilt" -gt 0 ]; then pass "a replica rebuilt from the registry ($rebuilt log lines)"; else
  fail "no replica rebuilt anything from the registry: did every call land on one replica?"
fi

# Scale out: the new replica knows nothing itself; nginx reads the replica addresses at its start. podman-compose
# 1.0.3 takes the count from deploy.replicas only (its --scale is ignored); `up` again starts the missing ones and
# reports the running ones as already there, so its exit code says nothing here: the count below does.
SGPLAN_REPLICAS=3 compose up -d --no-build >>"$scenes/up.log" 2>&1 || true
compose restart nginx >>"$scenes/up.log" 2>&1 || fail "restart nginx"
for _ in $(seq 1 150); do cli health >/dev/null 2>&1 && break; sleep 0.2; done
replicas="$(podman ps --filter "label=io.podman.compose.project=$project" --filter label=com.docker.compose.service=sgplan -q | wc -l)"
if [ "$replicas" = 3 ]; then pass "3 sgplan replicas running"; else fail "$replicas sgplan replicas running, not 3"; fi
for i in 1 2 3 4 5 6; do
  expect "plan $i after scaling ends OPTIMAL" "OPTIMAL" cli plan d3 m3 --start-node 0
done
third="$(podman logs "${project}_sgplan_3" 2>&1 | grep -c 'method=Plan.*code=OK' || true)"
if [ "$third" -gt 0 ]; then pass "the new replica answered $third plans (after rebuilding from the registry)"; else
  fail "the new replica answered no plan"
fi
# Prometheus finds the replicas by the service's name: every one of the three must be scraped, with plans counted.
if /usr/bin/python3 scripts/prometheus-targets.py "127.0.0.1:$prometheus_port" --job sgplan --up 3 \
  --metric sgplan_plans_finished_total --timeout-s 40; then
  pass "Prometheus scrapes the 3 replicas' /metrics"
else
  fail "Prometheus does not scrape the 3 replicas"
fi
expect "DeleteScene through nginx" "." cli scene delete d3
if cli plan d3 m3 --start-node 0 >/dev/null 2>&1; then fail "a deleted scene still plans"; else
  pass "the deleted scene is gone on every replica"
fi
t_done=$(date +%s)
SGPLAN_REPLICAS=3 compose down -v >/dev/null 2>&1 && pass "podman-compose down" || fail "podman-compose down"
left="$(podman ps -aq --filter "label=io.podman.compose.project=$project" | wc -l)"
if [ "$left" = 0 ]; then pass "nothing of the stack is left running"; else fail "$left containers left after down"; fi
echo "compose-test: images $((t_images - t0)) s, up $((t_up - t_images)) s, workflow $((t_done - t_up)) s"
if [ "$failures" -gt 0 ]; then echo "compose-test: $failures checks failed"; exit 1; fi
echo "compose-test: all checks passed"
