#!/usr/bin/env bash
# Run in the image's build stage: stages what the runtime stage copies into PREFIX —
#   bin/       sgplan-server and sgplan, stripped
#   share/     bundled demo scenes and scripts, when the repository has them (a data root in the image)
#   runtime-packages.txt  the Debian packages owning every shared library the binaries load
# usage: stage-runtime.sh BIN_DIR PREFIX
set -euo pipefail
bin_dir="$1"
prefix="$2"
src="$(cd "$(dirname "$0")/.." && pwd)"

mkdir -p "$prefix/bin" "$prefix/share"
for exe in sgplan-server sgplan; do
  install -m 0755 -s "$bin_dir/$exe" "$prefix/bin/$exe"
done

# Demo assets land with the planning RPCs; pick up whichever of these the tree has.
for demo in data/demo demo; do
  if [ -d "$src/$demo" ]; then cp -r "$src/$demo" "$prefix/share/"; fi
done
if [ -f "$src/scripts/demo.sh" ]; then install -m 0755 "$src/scripts/demo.sh" "$prefix/share/demo.sh"; fi

# Library → owning package. Debian 12 is usr-merged, so dpkg may know a library under /lib or /usr/lib.
owner_of() {
  local path="$1" real
  real="$(readlink -f "$path")"
  for candidate in "$path" "$real" "/usr${real#/usr}" "${real#/usr}"; do
    if owner="$(dpkg -S "$candidate" 2>/dev/null)"; then
      echo "${owner%%:*}"
      return 0
    fi
  done
  echo "stage-runtime: no Debian package owns $path" >&2
  return 1
}

packages=(ca-certificates fonts-dejavu-core)  # TLS to the LLM endpoint; the PNG labels' face (a file, not a library)
while read -r lib; do
  packages+=("$(owner_of "$lib")")
done < <(ldd "$prefix/bin/sgplan-server" "$prefix/bin/sgplan" | awk '$2 == "=>" && $3 ~ /^\// { print $3 }' | sort -u)
printf '%s\n' "${packages[@]}" | sort -u >"$prefix/runtime-packages.txt"
echo "stage-runtime: $(wc -l <"$prefix/runtime-packages.txt") runtime packages:" $(cat "$prefix/runtime-packages.txt")
