#!/usr/bin/env bash
# Installs, by Debian 12 package name, everything sgplan needs to build, test and run.
# Idempotent: when every package is already present it only checks and returns.
#   install-deps.sh              build, test and runtime packages
#   install-deps.sh --container  also what building and running the container image with rootful podman needs
#                                (runc, its network stack, debootstrap for the base image: there is no registry)
#   install-deps.sh --build-only  only what building the binaries needs, without the test-only packages below
#                                (the image's build stage: it builds no tests)
#   install-deps.sh --list [--container]  prints the package names, one a line, and installs nothing
# scripts/check-packages.py proves that every Python import and CMake package lookup of the tree is covered here.
set -euo pipefail

PACKAGES=(
  # toolchain; llvm-14's llvm-symbolizer names the sanitizers' frames, which scripts/tsan.supp matches by name
  build-essential cmake pkg-config git clang clang-format libclang-rt-14-dev lld llvm-14
  # gRPC + protobuf (find_package(gRPC CONFIG) needs all of these)
  libgrpc++-dev protobuf-compiler-grpc libprotobuf-dev protobuf-compiler grpc-proto
  # core libraries; FreeType and DejaVu Sans draw the PNG renderer's labels
  libabsl-dev libeigen3-dev libpng-dev libyaml-cpp-dev libfreetype-dev fonts-dejavu-core
  # LLM client: HTTP, cache stores, hashing
  libcurl4-openssl-dev libsqlite3-dev libhiredis-dev libssl-dev nlohmann-json3-dev
  # tests: GoogleTest, mock LLM HTTP server (and its gzip bodies), reflection client, cache server, gRPC load
  # balancer (loopback cluster); grpc_tools imports pkg_resources, which python3-grpc-tools does not depend on
  libgtest-dev libgmock-dev libcpp-httplib-dev zlib1g-dev python3-grpcio python3-grpc-tools python3-pkg-resources
  python3-protobuf redis-server nginx-light openssl procps ca-certificates
  # tests: a real Prometheus text-format parser for the HTTP door's /metrics
  python3-prometheus-client
)
# Test-only, and large (a browser): the viewer in headless Chromium; the Python client package (clients/python):
# its tests, its networkx converter, installs into a venv
TEST_ONLY_PACKAGES=(
  chromium chromium-driver python3-selenium python3-pytest python3-networkx python3-venv python3-pip python3-setuptools
)
# podman-compose and iptables (netavark's firewall driver) bring docker/compose.yaml up on a bridge network
CONTAINER_PACKAGES=(podman runc debootstrap netavark aardvark-dns catatonit iptables podman-compose)

list_only=0
build_only=0
for arg in "$@"; do
  case "$arg" in
    --container) PACKAGES+=("${CONTAINER_PACKAGES[@]}") ;;
    --build-only) build_only=1 ;;
    --list) list_only=1 ;;
    *) echo "install-deps: unknown argument $arg (only --container, --build-only, --list)" >&2; exit 2 ;;
  esac
done
if [ "$build_only" = 0 ]; then PACKAGES+=("${TEST_ONLY_PACKAGES[@]}"); fi
if [ "$list_only" = 1 ]; then
  printf '%s\n' "${PACKAGES[@]}"
  exit 0
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"
