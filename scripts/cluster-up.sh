#!/usr/bin/env bash
# Starts sgplan's scale-out topology on loopback, without containers: N sgplan-server replicas behind nginx
# (gRPC round-robin, docker/nginx/grpc-proxy.conf), Redis as their shared workflow registry and LLM response
# cache, and the replay LLM (docker/mock-llm). Every process gets a free 127.0.0.1 port and lives in DIR; returns once the load
# balancer answers health checks. Stop it with scripts/cluster-down.sh DIR.
#
#   cluster-up.sh [--dir DIR] [--replicas N] [--bin-dir DIR] [--llm-replies FILE] [--owner-pid PID] [-- SERVER_ARGS]
#
# --owner-pid: the cluster stops itself when that process exits (tests use it so nothing outlives them).
# DIR/cluster.env then holds, as KEY=VALUE lines: SGPLAN_CLUSTER_LB, SGPLAN_CLUSTER_REPLICAS (count),
# SGPLAN_CLUSTER_REPLICA_<i>_ADDR / _PID / _LOG, SGPLAN_CLUSTER_REDIS_URL, SGPLAN_CLUSTER_LLM_URL,
# SGPLAN_CLUSTER_NGINX_ACCESS_LOG, and the pids of nginx, redis and the LLM.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"

dir=""
replicas=2
bin_dir="$repo/build/bin"
llm_replies=""
owner_pid=""
server_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dir) dir="$2"; shift 2 ;;
    --replicas) replicas="$2"; shift 2 ;;
    --bin-dir) bin_dir="$2"; shift 2 ;;
    --llm-replies) llm_replies="$2"; shift 2 ;;
    --owner-pid) owner_pid="$2"; shift 2 ;;
    --) shift; server_args=("$@"); break ;;
    *) echo "cluster-up: unknown argument '$1' (see the header of $0)" >&2; exit 2 ;;
  esac
done
case "$replicas" in ''|*[!0-9]*|0) echo "cluster-up: --replicas needs a positive number" >&2; exit 2 ;; esac
for tool in nginx redis-server; do
  command -v "$tool" >/dev/null || { echo "cluster-up: $tool missing (bash scripts/install-deps.sh)" >&2; exit 1; }
done
for exe in sgplan-server sgplan; do
  [ -x "$bin_dir/$exe" ] || { echo "cluster-up: $bin_dir/$exe missing (build first)" >&2; exit 1; }
done

if [ -z "$dir" ]; then dir="$(mktemp -d /tmp/sgplan-cluster.XXXXXX)"; fi
mkdir -p "$dir"
dir="$(cd "$dir" && pwd)"
env_file="$dir/cluster.env"
: >"$env_file"
record() { echo "$1=$2" >>"$env_file"; }
record SGPLAN_CLUSTER_DIR "$dir"

fail() {
  echo "cluster-up: $*" >&2
  bash "$repo/scripts/cluster-down.sh" "$dir" >/dev/null 2>&1 || true
  exit 1
}

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# Waits up to $2 s for the file $1 to match the regex $3; prints the first match's group 1.
wait_for_line() {
  local file="$1" seconds="$2" regex="$3" deadline=$((SECONDS + $2))
  while [ $SECONDS -le $deadline ]; do
    if [ -f "$file" ]; then
      local match
      match="$(sed -n -E "s/.*${regex}.*/\\1/p" "$file" | head -n1)"
      if [ -n "$match" ]; then echo "$match"; return 0; fi
    fi
    sleep 0.1
  done
  return 1
}

# Each process gets its own session, so a Ctrl-C in the caller's terminal does not reach it.
start() {
  local log="$1"; shift
  setsid "$@" >"$log" 2>&1 </dev/null &
  echo $!
}

# Redis: the replicas' shared workflow registry and LLM response cache. The registry's keys have no TTL and the
# cache's all have one, so volatile-lru evicts only cache entries; the append-only file keeps the registry across
# a Redis restart (README, "Deployment").
redis_port="$(free_port)"
redis_args=(--bind 127.0.0.1 --port "$redis_port" --save '' --appendonly yes --appendfsync everysec --maxmemory 256mb
  --maxmemory-policy volatile-lru --dir "$dir" --protected-mode yes)
printf '%s\n' "${redis_args[@]}" >"$dir/redis.args"  # for scripts/cluster-redis-restart.sh
redis_pid="$(start "$dir/redis.log" redis-server "${redis_args[@]}")"
record SGPLAN_CLUSTER_REDIS_PID "$redis_pid"
record SGPLAN_CLUSTER_REDIS_URL "redis://127.0.0.1:$redis_port/0"
wait_for_line "$dir/redis.log" 10 "(Ready to accept connections)" >/dev/null || fail "redis did not start: $(tail -n3 "$dir/redis.log")"

# The replay LLM every replica talks to.
llm_args=(--listen 127.0.0.1:0)
if [ -n "$llm_replies" ]; then llm_args+=(--replies "$llm_replies"); fi
llm_pid="$(start "$dir/llm.log" /usr/bin/python3 "$repo/docker/mock-llm/mock_llm.py" "${llm_args[@]}")"
record SGPLAN_CLUSTER_LLM_PID "$llm_pid"
llm_port="$(wait_for_line "$dir/llm.log" 10 "serving on 127\.0\.0\.1:([0-9]+)")" || fail "mock LLM did not start: $(tail -n3 "$dir/llm.log")"
record SGPLAN_CLUSTER_LLM_URL "http://127.0.0.1:$llm_port/v1"

# The replicas: same configuration, their own state directories, one shared registry and cache. All start at once.
record SGPLAN_CLUSTER_REPLICAS "$replicas"
for i in $(seq 1 "$replicas"); do
  mkdir -p "$dir/replica-$i/state"
  pid="$(SGPLAN_LLM_BASE_URL="http://127.0.0.1:$llm_port/v1" SGPLAN_LLM_MODEL=mock \
    SGPLAN_LLM_CACHE_URL="redis://127.0.0.1:$redis_port/0" SGPLAN_REGISTRY_URL="redis://127.0.0.1:$redis_port/0" \
    start "$dir/replica-$i.log" "$bin_dir/sgplan-server" --listen 127.0.0.1:0 --state-dir "$dir/replica-$i/state" \
    ${server_args[@]+"${server_args[@]}"})"
  record "SGPLAN_CLUSTER_REPLICA_${i}_PID" "$pid"
  record "SGPLAN_CLUSTER_REPLICA_${i}_LOG" "$dir/replica-$i.log"
done
upstreams=""
for i in $(seq 1 "$replicas"); do
  log="$dir/replica-$i.log"
  port="$(wait_for_line "$log" 20 "msg=serving .*port=([0-9]+)")" || fail "replica $i did not start: $(tail -n3 "$log")"
  record "SGPLAN_CLUSTER_REPLICA_${i}_ADDR" "127.0.0.1:$port"
  # max_fails=1: one refused connection takes a dead replica out of the rotation for fail_timeout.
  upstreams+="    server 127.0.0.1:$port max_fails=1 fail_timeout=5s;"$'\n'
done

# nginx: the gRPC load balancer, with its own prefix, pid file, logs and temp files in DIR.
lb_port="$(free_port)"
mkdir -p "$dir/nginx/tmp"
user_line=""
if [ "$(id -u)" -eq 0 ]; then
  # Run as root, nginx's workers drop to nobody; they must reach their temp directory.
  chmod 0755 "$dir"
  chown -R nobody:nogroup "$dir/nginx/tmp"
  user_line="user nobody nogroup;"
fi
cat >"$dir/nginx/nginx.conf" <<CONF
# Generated by scripts/cluster-up.sh: sgplan replicas behind one gRPC load balancer on loopback.
$user_line
worker_processes 1;
daemon off;
pid $dir/nginx/nginx.pid;
error_log $dir/nginx/error.log warn;
events { worker_connections 1024; }
http {
  include $repo/docker/nginx/log-format.conf;
  access_log $dir/nginx/access.log sgplan_grpc;
  client_body_temp_path $dir/nginx/tmp/body;
  proxy_temp_path $dir/nginx/tmp/proxy;
  fastcgi_temp_path $dir/nginx/tmp/fastcgi;
  uwsgi_temp_path $dir/nginx/tmp/uwsgi;
  scgi_temp_path $dir/nginx/tmp/scgi;
  upstream sgplan {
$upstreams    keepalive 16;
  }
  server {
    listen 127.0.0.1:$lb_port http2;
    include $repo/docker/nginx/grpc-proxy.conf;
  }
}
CONF
nginx -t -q -p "$dir/nginx" -c "$dir/nginx/nginx.conf" -e "$dir/nginx/error.log" 2>"$dir/nginx/check.log" \
  || fail "nginx rejected its configuration: $(cat "$dir/nginx/check.log")"
nginx_pid="$(start "$dir/nginx/stderr.log" nginx -p "$dir/nginx" -c "$dir/nginx/nginx.conf" -e "$dir/nginx/error.log")"
record SGPLAN_CLUSTER_NGINX_PID "$nginx_pid"
record SGPLAN_CLUSTER_NGINX_ACCESS_LOG "$dir/nginx/access.log"
record SGPLAN_CLUSTER_LB "127.0.0.1:$lb_port"

if [ -n "$owner_pid" ]; then
  watchdog_pid="$(start "$dir/watchdog.log" bash -c \
    'while kill -0 "$1" 2>/dev/null; do sleep 0.5; done; exec bash "$2" "$3"' \
    watchdog "$owner_pid" "$repo/scripts/cluster-down.sh" "$dir")"
  record SGPLAN_CLUSTER_WATCHDOG_PID "$watchdog_pid"
fi

deadline=$((SECONDS + 20))
until "$bin_dir/sgplan" --server "127.0.0.1:$lb_port" health >/dev/null 2>&1; do
  [ $SECONDS -le $deadline ] || fail "load balancer 127.0.0.1:$lb_port not serving: $(tail -n3 "$dir/nginx/error.log" 2>/dev/null)"
  sleep 0.1
done

echo "cluster-up: $replicas replicas behind 127.0.0.1:$lb_port (redis 127.0.0.1:$redis_port, LLM 127.0.0.1:$llm_port)"
echo "cluster-up: state in $dir/cluster.env; stop with: bash scripts/cluster-down.sh $dir"
