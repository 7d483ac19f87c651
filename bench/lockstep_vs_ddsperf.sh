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

echo "bench: paper scenario, lock-step, $runs runs, $per_process UAV(s) per agent process (domain $domain);"
echo "       each run between two 3 s ddsperf ping/pongs on loopback, its reference their mean (this VM's speed drifts by the minute)"
dt=$(sed -n 's/^ *dt: *\([0-9.]*\).*/\1/p' "$root/scenarios/paper2012.yaml" | head -1)
: >"$work/pairs"
for ((i = 1; i <= runs; i++)); do
  rtt_before=$(swarmnet_ddsperf_rtt "$domain" "$work" 3)
  "$root/scripts/run_swarm.sh" "$root/scenarios/paper2012.yaml" --out "$work/run$i" --build-dir "$build" --no-build \
    --domain "$domain" --log-level warn --agents-per-process "$per_process" >"$work/run$i.log" 2>&1 || true
  [ -f "$work/run$i/report.json" ] || { cat "$work/run$i.log"; exit 1; }
  wall=$(json_number "$work/run$i/report.json" wall_time_s)
  sim=$(json_number "$work/run$i/report.json" mission_time_s)
  rtt_after=$(swarmnet_ddsperf_rtt "$domain" "$work" 3)
  [ -n "$rtt_before" ] && [ -n "$rtt_after" ] || { echo "bench: no ddsperf round trip measured"; cat "$work/ping.log"; exit 1; }
  rtt_us=$(awk -v a="$rtt_before" -v b="$rtt_after" 'BEGIN { printf "%.3f", (a + b) / 2 }')
  echo "$wall $sim $rtt_us" >>"$work/pairs"
  awk -v wall="$wall" -v sim="$sim" -v dt="$dt" -v rtt="$rtt_us" -v i="$i" -v before="$rtt_before" -v after="$rtt_after" 'BEGIN {
    tick = wall / (sim / dt) * 1e6
    printf "  run %d: %.2f s simulated in %.3f s wall: %.1f us a tick, round trip %.1f us (%s before, %s after), ratio %.1f\n", i, sim, wall, tick, rtt, before, after, tick / rtt }'
done

awk -v dt="$dt" -v cores="$(nproc)" -v k="$per_process" '
  { wall += $1; sim += $2; rtt += $3; n++; r[n] = ($1 / ($2 / dt) * 1e6) / $3 }
  END {
    # the median of the per-run ratios (each run beside its own round trip)
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (r[j] < r[i]) { t = r[i]; r[i] = r[j]; r[j] = t }
    med = n % 2 ? r[(n + 1) / 2] : (r[n / 2] + r[n / 2 + 1]) / 2
    tick_us = wall / (sim / dt) * 1e6
    printf "\n%-44s %12s\n", "measure", "value"
    printf "%-44s %12.1f\n", "lock-step speed [simulated s / wall s]", sim / wall
    printf "%-44s %12.1f\n", "lock-step time per tick [us]", tick_us
    printf "%-44s %12.1f\n", "ddsperf round trip, mean [us]", rtt / n
    printf "%-44s %12.1f\n", "ratio: tick / round trip (pooled)", tick_us / (rtt / n)
    printf "%-44s %12.1f\n", "ratio: median of the runs", med
    printf "%-44s %5.1f-%.1f\n", "ratio: range of the runs", r[1], r[n]
    printf "(10 UAVs in %d agent process(es) + world + planner on %d cores; comms radio: one tick = world->agents (radio frames), agents->world (commands))\n", int((10 + k - 1) / k), cores
  }' "$work/pairs"
