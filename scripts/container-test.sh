#!/usr/bin/env bash
# The container check (ctest label `container`; slow, so not in the default test run): builds the image with
# rootful podman, runs it, and proves from outside that it serves — gRPC health from the host and through the
# image's HEALTHCHECK, reflection listing, a non-root server, a volume-backed state dir, a clean SIGTERM stop —
# and plans the demo mission through it once the CLI has a `plan` command.
#   SGPLAN_CONTAINER_REQUIRE_DEMO=1  fail (instead of saying it was skipped) when the demo cannot run yet
#   SGPLAN_SKIP_IMAGE_BUILD=1        test the existing $SGPLAN_IMAGE without rebuilding it
set -euo pipefail
source "$(dirname "$0")/container-env.sh"
container_require_root
cd "$SGPLAN_REPO"

t0=$(date +%s)
if [ "${SGPLAN_SKIP_IMAGE_BUILD:-0}" != "1" ]; then
  bash scripts/container-build.sh
fi
t_built=$(date +%s)

failures=0
pass() { echo "container-test: PASS $*"; }
fail() { echo "container-test: FAIL $*"; failures=$((failures + 1)); }
seconds_between() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", b - a }'; }
check() {  # check DESCRIPTION COMMAND...
  local what="$1"; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}

# The image's configuration, as Docker and Kubernetes will read it.
config="$(podman image inspect --format \
  '{{.Config.User}}|{{range $p, $_ := .Config.ExposedPorts}}{{$p}} {{end}}|{{range $v, $_ := .Config.Volumes}}{{$v}} {{end}}|{{.HealthCheck}}' \
  "$SGPLAN_IMAGE")"
echo "container-test: image config: $config"
IFS='|' read -r image_user image_ports image_volumes image_health <<<"$config"
check "image runs as a non-root user ($image_user)" test "${image_user%%:*}" = sgplan
check "image exposes 50051/tcp" grep -q '50051/tcp' <<<"$image_ports"
check "image declares volumes /data and /var/lib/sgplan" \
  bash -c '[[ "$1" == *"/data "* && "$1" == *"/var/lib/sgplan "* ]]' _ "$image_volumes"
check "image has a HEALTHCHECK through 'sgplan health'" grep -q 'sgplan --server' <<<"$image_health"

port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
name="sgplan-test-$$"
data="$(mktemp -d /tmp/sgplan-container-data.XXXXXX)"
cleanup() {
  podman rm --force --time 2 "$name" >/dev/null 2>&1 || true
  podman volume rm --force "$name-state" >/dev/null 2>&1 || true
  rm -rf "$data"
}
trap cleanup EXIT
chmod 0755 "$data"

bash scripts/container-run.sh --name "$name" --port "$port" --data "$data" >/dev/null
t_started=$(date +%s.%N)
address="127.0.0.1:$port"
in_container() { podman exec "$name" "$@"; }

# Serving: the image's own gRPC health client, inside the container.
healthy=0
for _ in $(seq 1 100); do
  if in_container sgplan --server "$address" health >/dev/null 2>&1; then healthy=1; break; fi
  sleep 0.1
done
t_serving=$(date +%s.%N)
if [ $healthy = 1 ]; then
  pass "server SERVING $(seconds_between "$t_started" "$t_serving") s after podman run"
else
  fail "server not SERVING within 10 s"; podman logs "$name" | tail -n 20
fi

# From the host: reflection lists the services (the host's own client, no sgplan code involved).
listing="$(/usr/bin/python3 tests/tools/grpc_reflect.py list "$address" 2>&1 || true)"
check "reflection from the host lists sgplan.v1.ScenePlanner" grep -q '^sgplan.v1.ScenePlanner$' <<<"$listing"
check "reflection from the host lists grpc.health.v1.Health" grep -q '^grpc.health.v1.Health$' <<<"$listing"
health_json="$(/usr/bin/python3 tests/tools/grpc_reflect.py call "$address" grpc.health.v1.Health/Check '{}' 2>&1 || true)"
check "health from the host is SERVING ($health_json)" grep -q '"SERVING"' <<<"$health_json"

# The HEALTHCHECK the image declares, run the way the engine runs it.
check "podman healthcheck run reports healthy" podman healthcheck run "$name"
check "container state says healthy" \
  bash -c '[ "$(podman inspect --format "{{.State.Health.Status}}" "$1")" = healthy ]' _ "$name"

# Non-root at run time, with its state on the volume and the data root mounted.
server_user="$(podman top "$name" user comm | awk '$2 == "sgplan-server" { print $1 }')"
check "server process runs as sgplan (got '$server_user')" test "$server_user" = sgplan
check "state dir on the volume is writable by the server's user" \
  in_container sh -c 'touch /var/lib/sgplan/.probe && rm /var/lib/sgplan/.probe'
check "server log names its data roots" bash -c 'podman logs "$1" 2>&1 | grep -q "data_roots=/data"' _ "$name"

# The planning demo, once the service has it: the CLI inside the image decides.
if in_container sgplan help 2>/dev/null | grep -q -E '^  plan( |$)'; then
  if [ -f scripts/demo.sh ]; then
    # The demo drives a CLI against SGPLAN_SERVER; here the one inside the image, against the container.
    if SGPLAN_SERVER="$address" SGPLAN_CLI="podman exec $name sgplan" bash scripts/demo.sh; then
      pass "demo mission planned through the container"
    else
      fail "demo mission through the container"
    fi
  else
    fail "the CLI has 'plan' but scripts/demo.sh is missing"
  fi
elif [ "${SGPLAN_CONTAINER_REQUIRE_DEMO:-0}" = "1" ]; then
  fail "planning demo required, but 'sgplan help' in the image lists no 'plan' command"
else
  echo "container-test: SKIPPED planning demo: 'sgplan help' in the image lists no 'plan' command yet" \
    "(set SGPLAN_CONTAINER_REQUIRE_DEMO=1 to make this a failure)"
fi

# SIGTERM (podman stop) ends the server cleanly and promptly.
t_stop=$(date +%s.%N)
podman stop --time 10 "$name" >/dev/null
t_stopped=$(date +%s.%N)
stop_s="$(seconds_between "$t_stop" "$t_stopped")"
exit_code="$(podman inspect --format '{{.State.ExitCode}}' "$name")"
check "podman stop: exit code 0 (got $exit_code) in $stop_s s" test "$exit_code" = 0
check "podman stop took under 5 s" awk -v s="$stop_s" 'BEGIN { exit !(s < 5) }'
check "server logged its clean stop" bash -c 'podman logs "$1" 2>&1 | grep -q "msg=stopped"' _ "$name"

echo "container-test: image $SGPLAN_IMAGE $(podman image inspect --format '{{.Size}}' "$SGPLAN_IMAGE") bytes;" \
  "build $((t_built - t0)) s, whole test $(( $(date +%s) - t0 )) s"
if [ $failures -gt 0 ]; then
  echo "container-test: $failures check(s) failed"
  exit 1
fi
echo "container-test: all checks passed"
