#!/usr/bin/env bash
# The newcomer path, as CI runs it: README's test command and then its main job (run.sh, exiting after the demo)
# in a fresh Debian 12 container — scripts/container-base.sh's debootstrap image, nothing installed — on a clean
# clone of this repository's HEAD, with ../shared mounted read-only beside the clone as on a developer's machine.
# Passes when the test command passes and the demo's four plans (three missions, then the moving robot's replan)
# end OPTIMAL, the driven and replanned path validates, and the renders are written.
#   fresh-container-test.sh [--keep]   --keep leaves the container (sgplan-fresh-PID) and its work dir behind
# SGPLAN_JOBS, SGPLAN_SANITIZERS, SGPLAN_FUZZ, SGPLAN_FUZZ_RUNS and SGPLAN_TEST_LABEL go to the test command.
set -euo pipefail
source "$(dirname "$0")/container-env.sh"
container_require_root

keep=0
case "${1:-}" in
  "") ;;
  --keep) keep=1 ;;
  *) container_log "unknown argument '$1' (only --keep)"; exit 2 ;;
esac

source "$SGPLAN_REPO/scripts/phase-timer.sh"

work="$(mktemp -d /var/tmp/sgplan-fresh.XXXXXX)"
container="sgplan-fresh-$$"
cleanup() {
  print_phase_times fresh-container-test
  if [ "$keep" = 1 ]; then
    container_log "kept container $container and $work"
    return
  fi
  podman rm --force --time 2 "$container" >/dev/null 2>&1 || true
  rm -rf "$work"
}
trap cleanup EXIT

timed "host packages" bash "$SGPLAN_REPO/scripts/install-deps.sh" --container
timed "base image" bash "$SGPLAN_REPO/scripts/container-base.sh"

# A clean clone of HEAD: nothing untracked, nothing built. ../shared is mounted at the same place relative to it.
git clone --quiet --no-hardlinks "$SGPLAN_REPO" "$work/sgplan"
git -C "$work/sgplan" log -1 --format='fresh-container-test: testing %h %s'
mounts=(--volume "$work:/work")
shared="$(dirname "$SGPLAN_REPO")/shared"
if [ -d "$shared" ]; then
  mounts+=(--volume "$shared:/work/shared:ro")
else
  container_log "no $shared: the tests that need it will skip"
fi

# Privileged: ThreadSanitizer re-executes itself with ASLR off (personality), which the default seccomp profile
# refuses. No pid limit and the host's ulimits: the suites run several gRPC servers at once. The host network: the suites' servers use
# free loopback ports, and apt reaches the mirror the host uses.
env_args=()
for var in CI SGPLAN_JOBS SGPLAN_SANITIZERS SGPLAN_FUZZ SGPLAN_FUZZ_RUNS SGPLAN_TEST_LABEL; do
  if [ -n "${!var:-}" ]; then env_args+=(--env "$var=${!var}"); fi
done
podman run --detach --name "$container" --network=host --privileged --pids-limit=-1 --shm-size=1g \
  --ulimit host "${mounts[@]}" --workdir /work/sgplan \
  "${env_args[@]}" --pull=never "$SGPLAN_BASE_IMAGE" sleep infinity >/dev/null
in_fresh() { podman exec "$container" "$@"; }

status=0
timed "test command (container)" in_fresh bash scripts/test.sh || status=1

# The main job, up to the end of its demo; it builds only what the test command has not.
port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
run_log="$work/run.log"
if timed "main job (container)" podman exec --env SGPLAN_EXIT_AFTER_DEMO=1 --env "SGPLAN_LISTEN=127.0.0.1:$port" \
  "$container" bash scripts/run.sh >"$run_log" 2>&1; then
  optimal="$(grep -cE '[[:space:]]OPTIMAL$' "$run_log" || true)"
  renders="$(in_fresh sh -c 'ls build/demo/render/*.svg 2>/dev/null | wc -l')"
  echo "fresh-container-test: main job: $optimal plans ended OPTIMAL, $renders floor renders written"
  grep -E '^== |[[:space:]](OPTIMAL|TIME_LIMIT|INFEASIBLE|CANCELLED)$' "$run_log"
  validated="$(grep -c '^valid: .*mission accomplished' "$run_log" || true)"
  if [ "$optimal" != 4 ] || [ "$validated" != 1 ] || [ "$renders" -lt 1 ]; then
    echo "fresh-container-test: FAIL the main job's demo must end OPTIMAL four times (the missions and the replan)," \
      "validate the replanned path once and write its renders"
    tail -n 40 "$run_log"
    status=1
  fi
else
  echo "fresh-container-test: FAIL the main job (scripts/run.sh) failed:"
  tail -n 60 "$run_log"
  status=1
fi
exit "$status"
