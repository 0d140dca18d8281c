#!/usr/bin/env bash
# Stops a cluster started by scripts/cluster-up.sh: SIGTERM to each process it recorded in DIR/cluster.env,
# SIGKILL to any still there after 3 s. Only those pids are touched. Keeps DIR (logs) unless --remove.
#   cluster-down.sh DIR [--remove]
set -euo pipefail
dir="${1:?usage: cluster-down.sh DIR [--remove]}"
env_file="$dir/cluster.env"
[ -f "$env_file" ] || { echo "cluster-down: no $env_file" >&2; exit 1; }

pids=()
while IFS='=' read -r key value; do
  case "$key" in
    # The watchdog may be the caller; it ends by itself once it has run this script.
    SGPLAN_CLUSTER_WATCHDOG_PID) [ "$value" = "$PPID" ] || [ "$value" = "$$" ] || pids+=("$value") ;;
    SGPLAN_CLUSTER_*_PID) pids+=("$value") ;;
  esac
done <"$env_file"

# A process that has exited but not yet been reaped (a zombie) counts as stopped.
alive() { kill -0 "$1" 2>/dev/null && ! grep -q '^[0-9]* ([^)]*) Z' "/proc/$1/stat" 2>/dev/null; }
for pid in ${pids[@]+"${pids[@]}"}; do alive "$pid" && kill -TERM "$pid" 2>/dev/null || true; done
deadline=$((SECONDS + 3))
for pid in ${pids[@]+"${pids[@]}"}; do
  while alive "$pid" && [ $SECONDS -lt $deadline ]; do sleep 0.05; done
  if alive "$pid"; then kill -KILL "$pid" 2>/dev/null || true; fi
  kill_deadline=$((SECONDS + 2))
  while alive "$pid" && [ $SECONDS -lt $kill_deadline ]; do sleep 0.05; done
  if alive "$pid"; then echo "cluster-down: pid $pid survived SIGKILL" >&2; fi
done
if [ "${2:-}" = "--remove" ]; then rm -rf "$dir"; fi
echo "cluster-down: stopped ${#pids[@]} processes of $dir"
