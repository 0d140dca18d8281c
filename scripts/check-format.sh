#!/usr/bin/env bash
# Fails, naming the files, when a tracked C++ source differs from what clang-format (.clang-format) makes of it.
# One clang-format process for every file: starting one per file took 25 times longer than the formatting.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cc' '*.h')
report=$(clang-format --dry-run --Werror "${files[@]}" 2>&1 >/dev/null) && status=0 || status=$?
if [ "$status" -ne 0 ]; then
  mapfile -t unformatted < <(grep -oE '^[^:]+\.(cc|h):[0-9]+:[0-9]+: error' <<<"$report" | cut -d: -f1 | sort -u)
  if [ ${#unformatted[@]} -eq 0 ]; then  # clang-format failed for another reason: show it
    echo "check-format: clang-format failed:" >&2
    echo "$report" >&2
    exit 1
  fi
  echo "check-format: ${#unformatted[@]} of ${#files[@]} files need clang-format -i:" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "check-format: all ${#files[@]} files formatted"
