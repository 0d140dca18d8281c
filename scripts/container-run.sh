#!/usr/bin/env bash
# Runs the sgplan image ($SGPLAN_IMAGE) detached with rootful podman on the host network, serving on
# 127.0.0.1:PORT only (the host network is the machine's; the image's 0.0.0.0 default is for bridged networks).
#   container-run.sh [--name NAME] [--port PORT] [--data DIR] [--state VOLUME] [-- SERVER_ARGS]
#     --data   host directory mounted read-only at /data (the image's data root for LoadScene paths)
#     --state  named volume for /var/lib/sgplan (persistent state, e.g. the LLM cache); default NAME-state
# The caller's SGPLAN_LOG_LEVEL, SGPLAN_MAX_*, SGPLAN_LLM_* and OPENAI_* settings are passed through (not
# those naming host paths: data roots, state dir, key file, CA bundle). Prints the container id.
set -euo pipefail
source "$(dirname "$0")/container-env.sh"
container_require_root

name=sgplan
port=50051
data=""
state=""
server_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --name) name="$2"; shift 2 ;;
    --port) port="$2"; shift 2 ;;
    --data) data="$2"; shift 2 ;;
    --state) state="$2"; shift 2 ;;
    --) shift; server_args=("$@"); break ;;
    *) container_log "unknown argument '$1' (see the header of $0)"; exit 2 ;;
  esac
done
state="${state:-$name-state}"

run_args=(--detach --name "$name" --network=host --pull=never
  --env "SGPLAN_LISTEN=127.0.0.1:$port"
  --volume "$state:/var/lib/sgplan")
# Podman schedules HEALTHCHECK runs with systemd timers; without systemd they cannot be scheduled (and podman
# complains), so the image's own check is kept but unscheduled: `podman healthcheck run NAME` runs it.
# (Podman 4.3 only honours an interval given together with the command.)
if [ ! -d /run/systemd/system ]; then
  image_check="$(podman image inspect --format '{{json .HealthCheck.Test}}' "$SGPLAN_IMAGE")"
  if [ -n "$image_check" ] && [ "$image_check" != "null" ]; then
    run_args+=(--health-cmd "$image_check" --health-interval=disable
      --health-timeout "$(podman image inspect --format '{{.HealthCheck.Timeout}}' "$SGPLAN_IMAGE")")
  fi
fi
if [ -n "$data" ]; then run_args+=(--volume "$(cd "$data" && pwd):/data:ro"); fi
# Configuration by environment: the caller's settings go in, except those that name host paths.
while IFS='=' read -r key _; do
  case "$key" in
    SGPLAN_LLM_API_KEY_FILE|SGPLAN_LLM_CA_BUNDLE) ;;
    SGPLAN_LOG_LEVEL|SGPLAN_MAX_*|SGPLAN_LLM_*|OPENAI_API_KEY|OPENAI_BASE_URL) run_args+=(--env "$key") ;;
  esac
done < <(env)

podman run "${run_args[@]}" "$SGPLAN_IMAGE" ${server_args[@]+"${server_args[@]}"}
