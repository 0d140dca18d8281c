#!/usr/bin/env bash
# The demo client: against a running sgplan-server whose data root holds demo_scene.pb (the bundled
# generated building), loads the scene, compiles three missions (or translates their text when an LLM
# endpoint is configured through SGPLAN_LLM_BASE_URL), plans each, renders the last plan to SVG, and then replans
# for a moving robot: it drives half of mission 3's plan, a door ahead of it closes (UpdateScene), and it plans the
# rest from where it is; both parts and the validated whole are printed.
#   scripts/demo.sh [--server HOST:PORT] [--bin DIR] [--out DIR]
#   SGPLAN_SERVER  default for --server; SGPLAN_CLI  the client command to use instead of DIR/sgplan
#                  (e.g. "podman exec NAME sgplan": the CLI inside a container)
set -euo pipefail
cd "$(dirname "$0")/.."

server=${SGPLAN_SERVER:-127.0.0.1:50051}
bin=build/bin
out=build/demo/render
while [ $# -gt 0 ]; do
  case "$1" in
    --server) server=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    *) echo "demo.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
sgplan() {
  if [ -n "${SGPLAN_CLI:-}" ]; then
    # shellcheck disable=SC2086  # a command line with arguments, split on purpose
    ${SGPLAN_CLI} --server "$server" "$@"
  else
    "$bin/sgplan" --server "$server" "$@"
  fi
}

for _ in $(seq 1 100); do
  if sgplan health > /dev/null 2>&1; then break; fi
  sleep 0.1
done
sgplan health

echo "== loading the demo scene"
sgplan scene load demo_scene.pb --id demo

# Three missions over the demo building (its ids are fixed by the generator's seed): text and formula.
texts=(
  "Go to the kitchen on the ground floor, then reach the laptop in the office upstairs."
  "Use a toilet in the ground-floor bathroom, but never enter the bedroom."
  "Reach a bathtub in an upstairs bathroom and the box in the storage room; never enter the living room."
)
formulas=(
  "F(enter(room_20) & F reach(object_32))"
  "F reach(object_14) & G !enter(room_6)"
  "F reach(object_36) & F reach(object_26) & G !enter(room_33)"
)
starts=(0 9000 100)
for i in 0 1 2; do
  id="demo-$((i + 1))"
  echo
  echo "== mission $id: ${texts[$i]}"
  if [ -n "${SGPLAN_LLM_BASE_URL:-}" ]; then
    sgplan mission translate demo "${texts[$i]}" --id "$id"
  else
    sgplan mission compile demo "${formulas[$i]}" --id "$id"
  fi
  render_args=()
  if [ "$i" = 2 ]; then render_args=(--render "$out"); fi
  sgplan plan demo "$id" --start-node "${starts[$i]}" --config ALL "${render_args[@]}"
done

echo
echo "== a moving robot: drive half of demo-3's plan, a door ahead closes, replan from where the robot is"
mapfile -t planned < <(sgplan plan demo demo-3 --start-node "${starts[2]}" --quiet --waypoints | grep '^waypoint ')
half=$(( ${#planned[@]} / 2 ))
travelled=() rooms=()
for line in "${planned[@]}"; do
  read -r _ node room _ <<< "$line"
  travelled+=("$node") rooms+=("$room")
done
doors=()
for ((i = half; i < ${#planned[@]}; i++)); do
  if [ "${rooms[i-1]}" != 0 ] && [ "${rooms[i]}" != 0 ] && [ "${rooms[i-1]}" != "${rooms[i]}" ]; then
    doors+=("${rooms[i-1]},${rooms[i]}")
  fi
done
driven=$(IFS=,; echo "${travelled[*]:0:half}")
echo "driven: ${half} of ${#planned[@]} waypoints, now at node ${travelled[half-1]}"
rest_out=$(mktemp)
trap 'rm -f "$rest_out"' EXIT
replanned=""
for door in "${doors[@]}"; do
  echo "the door between rooms ${door} on the way ahead closes:"
  sgplan scene update demo --close "$door" --note "door ahead of the robot closed"
  echo "the rest, from where the robot is:"
  if sgplan plan demo demo-3 --travelled "$driven" --waypoints > "$rest_out"; then
    replanned=1
    break
  fi
  grep -v '^waypoint ' "$rest_out" || true
  echo "no way on without that door (proven above); it opens again"
  sgplan scene update demo --open "$door" --note "door reopened"
done
if [ -z "$replanned" ]; then
  echo "no door ahead can close without cutting the mission off; the rest on the scene as it is:"
  sgplan plan demo demo-3 --travelled "$driven" --waypoints > "$rest_out"
fi
grep -v '^waypoint ' "$rest_out"
mapfile -t rest < <(grep '^waypoint ' "$rest_out")
whole=("${travelled[@]:0:half}")
for line in "${rest[@]:1}"; do
  read -r _ node _ <<< "$line"
  whole+=("$node")
done
echo "the whole path driven and planned (${half} + $(( ${#rest[@]} - 1 )) waypoints), validated on the updated scene:"
sgplan validate demo demo-3 --nodes "$(IFS=,; echo "${whole[*]}")"
echo
echo "demo done: the last plan is drawn in $out/"
