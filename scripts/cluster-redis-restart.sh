#!/usr/bin/env bash
# Restarts the Redis of a cluster started by scripts/cluster-up.sh, as a deployment's Redis restarts: SIGTERM (it
# writes its append-only file as it stops), then the same arguments again on the same port and directory. The
# new pid goes into DIR/cluster.env, so cluster-down.sh (and the owner watchdog) stop it too.
#   cluster-redis-restart.sh DIR
set -euo pipefail
dir="${1:?usage: cluster-redis-restart.sh DIR}"
env_file="$dir/cluster.env"
[ -f "$env_file" ] && [ -f "$dir/redis.args" ] || { echo "cluster-redis-restart: $dir is not a cluster-up.sh directory" >&2; exit 1; }
pids=()
while IFS='=' read -r key value; do
  case "$key" in SGPLAN_CLUSTER_REDIS*_PID) pids+=("$value") ;; esac
done <"$env_file"
for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
for pid in "${pids[@]}"; do
  for _ in $(seq 1 100); do kill -0 "$pid" 2>/dev/null || break; sleep 0.05; done
done
readarray -t args <"$dir/redis.args"
port=""
for ((i = 0; i < ${#args[@]}; i++)); do [ "${args[$i]}" = --port ] && port="${args[$((i + 1))]}"; done
setsid redis-server "${args[@]}" >>"$dir/redis.log" 2>&1 </dev/null &
echo "SGPLAN_CLUSTER_REDIS_RESTARTED_${#pids[@]}_PID=$!" >>"$env_file"
for _ in $(seq 1 100); do
  if [ "$(redis-cli -p "$port" ping 2>/dev/null)" = PONG ]; then exit 0; fi
  sleep 0.05
done
echo "cluster-redis-restart: redis did not come back on port $port: $(tail -n3 "$dir/redis.log")" >&2
exit 1
