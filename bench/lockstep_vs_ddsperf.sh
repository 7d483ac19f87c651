#!/usr/bin/env bash
# Lock-step speed of the paper scenario beside Cyclone's own ddsperf round trip on loopback, in
# one run on this machine, and their ratio (how many DDS round trips one lock-step tick costs).
#   bench/lockstep_vs_ddsperf.sh [--runs N] [--build-dir DIR] [--agents-per-process K]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../scripts/lib.sh
source "$root/scripts/lib.sh"
runs=3 build="$root/build" per_process=1
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --build-dir) build=$2; shift 2 ;;
    --agents-per-process) per_process=$2; shift 2 ;;
    *) echo "usage: bench/lockstep_vs_ddsperf.sh [--runs N] [--build-dir DIR] [--agents-per-process K]" >&2; exit 2 ;;
  esac
done
command -v ddsperf >/dev/null || { echo "bench: ddsperf is missing (package cyclonedds-tools)" >&2; exit 2; }
swarmnet_build "$build"
swarmnet_lease_domain domain
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# json_number FILE KEY: a top-level number of the pretty-printed report.
json_number() { sed -n "s/^  \"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -1; }

echo "bench: paper scenario, lock-step, $runs runs, $per_process UAV(s) per agent process (domain $domain)"
total_wall=0 total_sim=0
for ((i = 1; i <= runs; i++)); do
  "$root/scripts/run_swarm.sh" "$root/scenarios/paper2012.yaml" --out "$work/run$i" --build-dir "$build" --no-build \
    --domain "$domain" --log-level warn --agents-per-process "$per_process" >"$work/run$i.log" 2>&1 || true
  [ -f "$work/run$i/report.json" ] || { cat "$work/run$i.log"; exit 1; }
  wall=$(json_number "$work/run$i/report.json" wall_time_s)
  sim=$(json_number "$work/run$i/report.json" mission_time_s)
  printf '  run %d: %.2f s simulated in %.3f s wall\n' "$i" "$sim" "$wall"
  total_wall=$(awk -v a="$total_wall" -v b="$wall" 'BEGIN{print a+b}')
  total_sim=$(awk -v a="$total_sim" -v b="$sim" 'BEGIN{print a+b}')
done
dt=$(sed -n 's/^ *dt: *\([0-9.]*\).*/\1/p' "$root/scenarios/paper2012.yaml" | head -1)

echo "bench: ddsperf ping/pong on loopback, 5 s"
rtt_us=$(swarmnet_ddsperf_rtt "$domain" "$work")
[ -n "$rtt_us" ] || { echo "bench: no ddsperf round trip measured"; cat "$work/ping.log"; exit 1; }

awk -v wall="$total_wall" -v sim="$total_sim" -v dt="$dt" -v rtt="$rtt_us" -v cores="$(nproc)" -v k="$per_process" 'BEGIN {
  ticks = sim / dt; tick_us = wall / ticks * 1e6
  printf "\n%-44s %12s\n", "measure", "value"
  printf "%-44s %12.1f\n", "lock-step speed [simulated s / wall s]", sim / wall
  printf "%-44s %12.1f\n", "lock-step time per tick [us]", tick_us
  printf "%-44s %12.1f\n", "ddsperf round trip, mean [us]", rtt
  printf "%-44s %12.1f\n", "ratio: tick / round trip", tick_us / rtt
  printf "(10 UAVs in %d agent process(es) + world + planner on %d cores; comms radio: one tick = world->agents (radio frames), agents->world (commands))\n", int((10 + k - 1) / k), cores
}'
