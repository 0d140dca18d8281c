#!/usr/bin/env bash
# Sourced by the long-running scripts (test.sh, fresh-container-test.sh, .ci/run): `timed NAME COMMAND...` runs
# the command, records its wall time under NAME and returns its status; `print_phase_times PREFIX` prints them,
# one line a phase ("PREFIX: phase NAME   N s").
phase_times=()
timed() {
  local phase=$1 start=$SECONDS status=0
  shift
  "$@" || status=$?
  phase_times+=("$(printf '%-32s %5d s' "$phase" $((SECONDS - start)))")
  return "$status"
}
print_phase_times() {
  local t
  for t in "${phase_times[@]}"; do printf '%s: phase %s\n' "$1" "$t"; done
}
