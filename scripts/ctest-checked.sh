#!/usr/bin/env bash
# ctest with its arguments, then one more rule: with the shared data present (../shared, or SGPLAN_SHARED_DIR) no
# test may be skipped. Only tests that need that data may skip (tests/CMakeLists.txt: ctest counts a test as
# skipped only when it printed the missing-data message); anything else that skips is an error made invisible.
set -uo pipefail
cd "$(dirname "$0")/.."
shared_dir=${SGPLAN_SHARED_DIR:-../shared}
log=$(mktemp)
trap 'rm -f "$log"' EXIT
ctest "$@" 2>&1 | tee "$log"
status=${PIPESTATUS[0]}
if [ -d "$shared_dir/data/paper-scenes" ] && grep -q '(Skipped)$' "$log"; then
  echo "ctest-checked: tests skipped although $shared_dir/data/paper-scenes is present:" >&2
  grep '(Skipped)$' "$log" >&2
  status=1
fi
exit "$status"
