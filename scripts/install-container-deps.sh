#!/usr/bin/env bash
# Installs, by Debian 12 package name, what building and running the sgplan container image needs:
# rootful podman with runc, its network stack, and debootstrap for the base image (there is no registry).
# Idempotent. The build/test/runtime packages are in scripts/install-deps.sh.
set -euo pipefail

PACKAGES=(podman runc debootstrap netavark aardvark-dns catatonit)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-container-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

echo "install-container-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-container-deps: done"
