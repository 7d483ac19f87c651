#!/usr/bin/env bash
# Across hosts (issue 22): the paper's scenario and a generated 100-UAV one in lock-step, on one
# host and across three (network namespaces joined by a router, tests/hosts/lib.sh: world and
# planner on host a, the agents split between b and c), every host on its make_dds_config.sh
# configuration; beside the ddsperf round trip between hosts a and b on the same kind of
# configuration. Per run: the flight's wall time (report wall_time_s), the tick (wall / ticks),
# tick over round trip, and whether the trajectories equal the one-host run's. As root.
#   bench/hosts.sh [--build-dir DIR] [--runs N] [--seed S] [--agents-per-process K]
# Prints a table; the runs stay in BUILD/tests/hosts/bench/.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$root/build runs=3 seed=3 per=10
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build=${2:?}; shift 2 ;;
    --runs) runs=${2:?}; shift 2 ;;
    --seed) seed=${2:?}; shift 2 ;;
    --agents-per-process) per=${2:?}; shift 2 ;;
    *) echo "hosts.sh: error: unknown option '$1'" >&2; exit 2 ;;
  esac
done
source "$root/tests/hosts/lib.sh"
hn_init bench "$build"
[ -x "$hn_bin/swarm-scenario" ] || hn_fail "$hn_bin/swarm-scenario is missing"
"$hn_bin/swarm-scenario" --seed "$seed" --uavs 100 --threats 10 --out "$hn_out/n100.yaml" >/dev/null ||
  hn_fail "swarm-scenario failed"
hn_hosts a b c
peers="$(hn_addr a),$(hn_addr b),$(hn_addr c)"
agent_procs=$(( (100 + per - 1) / per ))
hn_config a "$hn_out/one-host.xml" --peers "$(hn_addr a)" --processes $((agent_procs + 3))
hn_config a "$hn_out/a.xml" --peers "$peers" --processes 3 --peer-processes $(( (agent_procs + 1) / 2 ))
hn_config b "$hn_out/b.xml" --peers "$peers" --processes $(( (agent_procs + 1) / 2 )) --peer-processes 3
hn_config c "$hn_out/c.xml" --peers "$peers" --processes $(( (agent_procs + 1) / 2 )) --peer-processes 3

# fly NAME SCENARIO UAVS LAYOUT: one lock-step flight; prints "wall ticks".
fly() {
  local name=$1 scen=$2 n=$3 layout=$4 half=$(( $3 / 2 )) world b c
  local opts=(--agents-per-process "$per" --start-timeout 120)
  if [ "$layout" = one ]; then
    hn_launch a "$name" "$scen" --dds-config "$hn_out/one-host.xml" --out "$hn_out/$name" "${opts[@]}"
    hn_wait "$hn_pid" 600
  else
    hn_launch a "$name" "$scen" --part world --dds-config "$hn_out/a.xml" --out "$hn_out/$name" --start-timeout 120
    world=$hn_pid
    hn_launch b "$name-b" "$scen" --part agents --ids "1-$half" --dds-config "$hn_out/b.xml" --out "$hn_out/$name-b" --agents-per-process "$per"
    b=$hn_pid
    hn_launch c "$name-c" "$scen" --part agents --ids "$((half + 1))-$n" --dds-config "$hn_out/c.xml" --out "$hn_out/$name-c" --agents-per-process "$per"
    c=$hn_pid
    hn_wait "$world" 600; hn_wait "$b" 60; hn_wait "$c" 60
  fi
  [ -f "$hn_out/$name/report.json" ] || hn_fail "$name: no report"
  [ "$(report_json_top "$hn_out/$name/report.json" success)" = true ] || hn_fail "$name: the mission failed"
  echo "$(report_json_top "$hn_out/$name/report.json" wall_time_s) $(awk -v t="$(report_json_top "$hn_out/$name/report.json" mission_time_s)" 'BEGIN { printf "%d", t / 0.05 + 0.5 }')"
}

# The round trip between hosts a and b (one process each, the three hosts' peers).
hn_config a "$hn_out/a-perf.xml" --peers "$peers" --processes 1
hn_config b "$hn_out/b-perf.xml" --peers "$peers" --processes 1
hn_bg b "$hn_out/pong.log" env CYCLONEDDS_URI="file://$hn_out/b-perf.xml" ddsperf -i "$hn_domain" -D 13 pong waitset
hn_in a env CYCLONEDDS_URI="file://$hn_out/a-perf.xml" ddsperf -i "$hn_domain" -D 10 -Qminmatch:1 -Qinitwait:5 ping waitset \
  >"$hn_out/ping.log" 2>&1 || hn_fail "ddsperf found no pong"
rtt=$(swarmnet_ddsperf_mean "$hn_out/ping.log")
hn_log "ddsperf round trip a <-> b: $rtt us"

printf '%-10s %-6s %4s %10s %8s %10s %10s %s\n' scenario hosts run "wall [s]" ticks "tick [us]" "tick/rtt" "same as one host"
for scen in paper n100; do
  if [ "$scen" = paper ]; then file=$root/scenarios/paper2012.yaml n=10; else file=$hn_out/n100.yaml n=100; fi
  for ((r = 1; r <= runs; r++)); do
    for layout in one three; do
      read -r wall ticks < <(fly "$scen-$layout-$r" "$file" "$n" "$layout") || exit 1
      same=-
      [ "$layout" = one ] || { cmp -s "$hn_out/$scen-one-$r/trajectories.csv" "$hn_out/$scen-three-$r/trajectories.csv" && same=yes || same=NO; }
      printf '%-10s %-6s %4d %10.3f %8d %10.0f %10.1f %s\n' "$scen" "$layout" "$r" "$wall" "$ticks" \
        "$(awk -v w="$wall" -v t="$ticks" 'BEGIN { print w / t * 1e6 }')" \
        "$(awk -v w="$wall" -v t="$ticks" -v r="$rtt" 'BEGIN { print w / t * 1e6 / r }')" "$same"
    done
  done
done
