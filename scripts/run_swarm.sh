#!/usr/bin/env bash
# Flies a scenario: starts swarm-world, swarm-planner and one swarm-agent per UAV on a private DDS
# domain bound to loopback, shows progress, stops everything it started, and leaves the report,
# trajectories and pictures in the output folder. Exit 0 only when the mission succeeded.
set -uo pipefail

usage() {
  cat <<USAGE
usage: scripts/run_swarm.sh SCENARIO [options]
  --out DIR              output folder (default: runs/<scenario>-<mode>)
  --mode MODE            lockstep (default: the scenario's) or realtime
  --domain N             DDS domain id (default: a free one, leased for this run)
  --build-dir DIR        build tree (default: build); built if needed
  --start-timeout S      seconds the world waits for every agent (default 30)
  --cost MODE            planner cost mode: safe or paper (default: the scenario's)
  --log-level LEVEL      log level of every process (default info)
  --no-build             do not build; use the binaries in the build tree as they are
  --start-order ORDER    normal (world, planner, agents 1..N) or reverse (agents N..1, planner, world)
DDS stays on loopback unless CYCLONEDDS_URI points elsewhere.
USAGE
}

root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=lib.sh
source "$root/scripts/lib.sh"

scenario="" out="" mode="" domain="" build="$root/build" start_timeout=30 cost="" level=info no_build=0 order=normal
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=${2:?--out needs a folder}; shift 2 ;;
    --mode) mode=${2:?--mode needs lockstep or realtime}; shift 2 ;;
    --domain) domain=${2:?--domain needs a number}; shift 2 ;;
    --build-dir) build=${2:?--build-dir needs a folder}; shift 2 ;;
    --start-timeout) start_timeout=${2:?--start-timeout needs seconds}; shift 2 ;;
    --cost) cost=${2:?--cost needs safe or paper}; shift 2 ;;
    --log-level) level=${2:?--log-level needs a level}; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --start-order) order=${2:?--start-order needs normal or reverse}; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "run_swarm.sh: error: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *) if [ -n "$scenario" ]; then echo "run_swarm.sh: error: one scenario only ('$scenario', then '$1')" >&2; exit 2; fi
       scenario=$1; shift ;;
  esac
done
[ -n "$scenario" ] || { echo "run_swarm.sh: error: no scenario given" >&2; usage >&2; exit 2; }
[ -f "$scenario" ] || { echo "run_swarm.sh: error: $scenario: no such scenario file" >&2; exit 2; }
case "$mode" in ""|lockstep|realtime) ;; *) echo "run_swarm.sh: error: --mode must be lockstep or realtime, got '$mode'" >&2; exit 2 ;; esac
case "$order" in normal|reverse) ;; *) echo "run_swarm.sh: error: --start-order must be normal or reverse, got '$order'" >&2; exit 2 ;; esac
case "$cost" in ""|safe|paper) ;; *) echo "run_swarm.sh: error: --cost must be safe or paper, got '$cost'" >&2; exit 2 ;; esac
if [ -n "$domain" ] && ! [[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]]; then
  echo "run_swarm.sh: error: --domain must be 0..232, got '$domain'" >&2; exit 2
fi

if [ "$no_build" -eq 0 ]; then
  swarmnet_build "$build" || { echo "run_swarm.sh: error: the build failed" >&2; exit 2; }
fi
bin="$build/bin"
for b in swarm-world swarm-planner swarm-agent; do
  [ -x "$bin/$b" ] || { echo "run_swarm.sh: error: $bin/$b is missing (build first, or drop --no-build)" >&2; exit 2; }
done
[ -n "$domain" ] || swarmnet_lease_domain domain || exit 2
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}

# The scenario is checked (and its UAVs counted) before anything starts.
name=$(basename "$scenario" .yaml)
[ -n "$out" ] || out="$root/runs/$name-${mode:-default}"
mkdir -p "$out/logs"
rm -f "$out/report.json"
uavs=$("$bin/swarm-world" --check --scenario "$scenario" 2>"$out/logs/validate.log") || {
  cat "$out/logs/validate.log" >&2; exit 2; }

pids=()
cleanup() {
  local p alive=()
  for p in "${pids[@]}"; do kill -0 "$p" 2>/dev/null && alive+=("$p"); done
  [ ${#alive[@]} -eq 0 ] && return
  kill -TERM "${alive[@]}" 2>/dev/null
  for _ in $(seq 50); do
    local any=0
    for p in "${alive[@]}"; do kill -0 "$p" 2>/dev/null && any=1; done
    [ $any -eq 0 ] && break
    sleep 0.1
  done
  kill -KILL "${alive[@]}" 2>/dev/null
  wait 2>/dev/null
}
interrupted() { echo "run_swarm.sh: interrupted, stopping every process" >&2; cleanup; exit 130; }
trap interrupted INT TERM
trap cleanup EXIT

common=(--domain "$domain" --log-level "$level")
echo "swarm: $scenario, $uavs UAVs, domain $domain, output $out"
world_args=(--scenario "$scenario" --out "$out" --start-timeout "$start_timeout")
[ -n "$mode" ] && world_args+=(--mode "$mode")
planner_args=()
[ -n "$cost" ] && planner_args+=(--cost "$cost")
start_world() {
  "$bin/swarm-world" "${world_args[@]}" "${common[@]}" 2> >(tee "$out/logs/world.log" >&2) &
  world=$!
  pids+=("$world")
}
start_planner() {
  "$bin/swarm-planner" "${planner_args[@]}" "${common[@]}" 2>"$out/logs/planner.log" &
  pids+=($!)
}
start_agent() {
  "$bin/swarm-agent" --id "$1" "${common[@]}" 2>"$out/logs/agent-$1.log" &
  pids+=($!)
}
if [ "$order" = normal ]; then
  start_world
  start_planner
  for ((id = 1; id <= uavs; id++)); do start_agent "$id"; done
else
  for ((id = uavs; id >= 1; id--)); do start_agent "$id"; done
  start_planner
  start_world
fi

wait "$world"
rc=$?
cleanup
trap - EXIT
if [ -f "$out/report.json" ]; then
  echo "swarm: report $out/report.json, trajectories $out/trajectories.csv, pictures $out/trajectories.svg $out/snapshots.svg"
fi
case $rc in
  0) echo "swarm: mission succeeded" ;;
  1) echo "swarm: mission FAILED (see $out/report.json)" ;;
  *) echo "swarm: swarm-world ended with code $rc (see $out/logs/world.log)" ;;
esac
exit "$rc"
