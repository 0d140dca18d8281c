#!/usr/bin/env bash
# Makes the base image localhost/debian:bookworm-slim without a registry: debootstrap (minbase) from the
# Debian mirror the host's apt uses, the host's Debian apt sources copied in, trimmed like the official
# slim image, then `podman import`. Does nothing when the image exists (SGPLAN_REBUILD_BASE=1 forces it).
set -euo pipefail
source "$(dirname "$0")/container-env.sh"
container_require_root

if [ "${SGPLAN_REBUILD_BASE:-0}" != "1" ] && podman image exists "$SGPLAN_BASE_IMAGE"; then
  container_log "$SGPLAN_BASE_IMAGE present"
  podman tag "$SGPLAN_BASE_IMAGE" "$SGPLAN_BASE_ALIAS"
  exit 0
fi

# The Debian mirror apt uses: the first URIs/deb line for a bookworm main suite in the host's sources.
debian_mirror() {
  local f
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -e "$f" ] || continue
    awk 'BEGIN{RS=""} /Suites:[^\n]*bookworm( |\n|$)/ && /Components:[^\n]*main/ {
           if (match($0, /URIs:[ \t]*[^ \t\n]+/)) { u = substr($0, RSTART, RLENGTH); sub(/URIs:[ \t]*/, "", u); print u; exit }
         }' "$f"
  done
  for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
    [ -e "$f" ] || continue
    awk '$1 == "deb" { i = 2; if ($2 ~ /^\[/) { while ($i !~ /\]$/) i++; i++ }
                       if ($(i+1) == "bookworm") { print $i; exit } }' "$f"
  done
}
mirror="$(debian_mirror | head -n1)"
if [ -z "$mirror" ]; then
  container_log "no Debian bookworm mirror found in /etc/apt/sources.list{,.d/}"
  exit 1
fi

rootfs="$(mktemp -d /var/tmp/sgplan-rootfs.XXXXXX)"
trap 'rm -rf "$rootfs"' EXIT
container_log "debootstrap bookworm from $mirror"
debootstrap --variant=minbase bookworm "$rootfs" "$mirror" >/dev/null

# apt inside the image uses the same Debian sources as the host (suites, security, keyrings).
rm -f "$rootfs/etc/apt/sources.list"
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.sources /etc/apt/sources.list.d/*.list; do
  [ -e "$f" ] || continue
  if grep -q -E 'debian\.org|debian-security|'"$(printf '%s' "$mirror" | sed 's/[.[\*^$/]/\\&/g')" "$f"; then
    mkdir -p "$rootfs$(dirname "$f")"
    cp "$f" "$rootfs$f"
  fi
done

# Trimmed like debian:bookworm-slim: no docs, man pages or translations now or in later installs, no caches.
cat >"$rootfs/etc/dpkg/dpkg.cfg.d/slim-image" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
path-exclude /usr/share/lintian/*
CFG
cat >"$rootfs/etc/apt/apt.conf.d/slim-image" <<'CFG'
APT::Install-Recommends "false";
Acquire::Languages "none";
CFG
find "$rootfs/usr/share/doc" -mindepth 2 ! -name copyright -delete 2>/dev/null || true
rm -rf "$rootfs"/usr/share/{man,info,locale}/* "$rootfs"/var/cache/apt/archives/*.deb \
  "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/log/* "$rootfs"/tmp/*

tar -C "$rootfs" --numeric-owner -c . | podman import -q \
  --change 'CMD ["bash"]' --change 'ENV LANG=C.UTF-8' - "$SGPLAN_BASE_IMAGE" >/dev/null
podman tag "$SGPLAN_BASE_IMAGE" "$SGPLAN_BASE_ALIAS"
container_log "made $SGPLAN_BASE_IMAGE ($(podman image inspect --format '{{.Size}}' "$SGPLAN_BASE_IMAGE") bytes)"
