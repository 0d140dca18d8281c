#!/usr/bin/env bash
# Builds the sgplan image ($SGPLAN_IMAGE, default localhost/sgplan:dev) from docker/Dockerfile with rootful
# podman: makes the base image first if needed, builds on the host network (the build stage runs apt), and
# keeps Docker's image format so HEALTHCHECK survives. Extra arguments go to `podman build`.
#   SGPLAN_JOBS  compile jobs inside the build (default 2)
set -euo pipefail
source "$(dirname "$0")/container-env.sh"
container_require_root

bash "$SGPLAN_REPO/scripts/install-deps.sh" --container
bash "$SGPLAN_REPO/scripts/container-base.sh"

start=$(date +%s)
podman build --format docker --network=host --pull=never \
  --ignorefile "$SGPLAN_REPO/docker/Dockerfile.dockerignore" \
  --build-arg SGPLAN_JOBS="${SGPLAN_JOBS:-2}" \
  -f "$SGPLAN_REPO/docker/Dockerfile" -t "$SGPLAN_IMAGE" "$@" "$SGPLAN_REPO"
container_log "built $SGPLAN_IMAGE in $(( $(date +%s) - start )) s" \
  "($(podman image inspect --format '{{.Size}}' "$SGPLAN_IMAGE") bytes)"
