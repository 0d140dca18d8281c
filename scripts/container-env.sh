#!/usr/bin/env bash
# Sourced by scripts/container-*.sh: the podman settings, image names and helpers they share.
# Rootful podman only (the Docker engine does not run on these hosts); every build and run uses the host network.

SGPLAN_REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CONTAINERS_CONF="${CONTAINERS_CONF:-$SGPLAN_REPO/docker/podman/containers.conf}"

# The base image is made locally by scripts/container-base.sh; it is tagged under both names so the
# Dockerfile's `FROM debian:bookworm-slim` resolves to it with podman and means the same with Docker.
SGPLAN_BASE_IMAGE="localhost/debian:bookworm-slim"
SGPLAN_BASE_ALIAS="docker.io/library/debian:bookworm-slim"
SGPLAN_IMAGE="${SGPLAN_IMAGE:-localhost/sgplan:dev}"

container_log() { echo "$(basename "$0" .sh): $*" >&2; }

container_require_root() {
  if [ "$(id -u)" -ne 0 ]; then
    container_log "needs root (rootful podman); run with sudo"
    exit 2
  fi
}
