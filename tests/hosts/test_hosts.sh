#!/usr/bin/env bash
# The swarm across three hosts (network namespaces joined by a router, tests/hosts/lib.sh):
# world and planner on host a (run_swarm.sh --part world), the agents of UAVs 1-5 on host b and
# of 6-10 on host c (--part agents --ids), each on the DDS configuration that
# scripts/make_dds_config.sh made on its host (unicast peers: no multicast crosses the router).
# Every case flies the paper's scenario and holds it to the one-host run (all processes on host
# a, its own make_dds_config.sh configuration):
#   paper   lock-step: trajectories.csv and report.json (less its wall-clock figures) byte for
#           byte; a multicast configuration finds nobody across the router; ddsperf's round trip
#           between hosts a and b (printed)
#   cut     lock-step, host c's link cut at t = 5 s: its UAVs are reported lost within the lease
#           (1 s) of the cut, the others arrive; host c's launcher stops on TERM, leaving nothing
#   secure  --secure, the material made once and each host given only its own roles' credentials:
#           byte for byte the plain one-host run
#   direct  --comms direct: the agents read each other's states across the hosts, byte for byte
#           the one-host direct run
#   realtime  --mode realtime: the mission flies in real time across the hosts (no one-host run:
#           a realtime flight is not reproducible); hosts b and c give run_swarm.sh --interface and
#           --peers, and it makes their configuration with make_dds_config.sh
#   tests/hosts/test_hosts.sh BUILD_DIR CASE
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
build=${1:?usage: test_hosts.sh BUILD_DIR CASE}
case=${2:?usage: test_hosts.sh BUILD_DIR paper|cut|secure|direct}
case "$case" in paper|cut|secure|direct|realtime) ;; *) echo "test_hosts.sh: unknown case '$case'" >&2; exit 2 ;; esac
hn_init "$case" "$build"
scenario=$hn_root/scenarios/paper2012.yaml
peers="$(hn_addr a),$(hn_addr b),$(hn_addr c)"
hn_hosts a b c

# The report less what differs between any two runs of one flight: wall-clock figures, the slot
# grants (each agent's random nonce and the wall time it was granted, in the order the requests
# came) and the commands counted late (a tick stalled past the world's 1 s re-offer is answered
# twice, the repeat counted late: it changes nothing flown).
flight_of() {
  awk '/^  "slots": \[/ { skip = 1 } skip { if ($0 ~ /^  \],?$/) skip = 0; next } { print }' "$1" |
    grep -Ev '"(wall_time_s|latency_wall_ms|late)":'
}
same_flight() { # same_flight WHAT DIR_A DIR_B
  cmp -s "$2/trajectories.csv" "$3/trajectories.csv" || {
    diff "$2/trajectories.csv" "$3/trajectories.csv" | head -n 5 >&2
    hn_fail "$1: trajectories.csv differs from the one-host run's"; }
  [ "$(wc -l <"$2/trajectories.csv")" -gt 100 ] || hn_fail "$1: trajectories.csv has too few rows"
  diff <(flight_of "$2/report.json") <(flight_of "$3/report.json") >"$hn_out/report.diff" ||
    { head -n 20 "$hn_out/report.diff" >&2; hn_fail "$1: report.json differs from the one-host run's (beyond wall-clock figures)"; }
  hn_log "ok: $1: trajectories.csv ($(wc -l <"$2/trajectories.csv") lines) and report.json byte for byte the one-host run's"
}
mission_ok() { # mission_ok DIR
  hn_expect "arrived_count" "$(report_json_top "$1/report.json" arrived_count)" 10
  hn_expect "threat_entries_total" "$(report_json_top "$1/report.json" threat_entries_total)" 0
  hn_expect "collisions" "$(report_json_top "$1/report.json" collisions)" 0
}

# The one-host run: every process on host a, on a configuration made there for 14 processes.
world_opts=()
[ "$case" = direct ] && world_opts+=(--comms direct)
[ "$case" = realtime ] && world_opts+=(--mode realtime)
if [ "$case" != realtime ]; then
  hn_config a "$hn_out/one-host.xml" --peers "$(hn_addr a)" --processes 14
  hn_launch a one-host "$scenario" --dds-config "$hn_out/one-host.xml" --out "$hn_out/one-host" "${world_opts[@]}"
  hn_wait "$hn_pid" 300; rc=$hn_rc
  [ "$rc" = 0 ] || { tail -n 20 "$hn_out/one-host.out" >&2; hn_fail "the one-host run ended with $rc"; }
  mission_ok "$hn_out/one-host"
fi

# The three hosts' configurations, each made on its own host: a runs the world, the planner (and a
# swarm-fault), b and c five agent processes each; every host lists all three as peers.
hn_config a "$hn_out/a.xml" --peers "$peers" --processes 3 --peer-processes 5
hn_config b "$hn_out/b.xml" --peers "$peers" --processes 5
hn_config c "$hn_out/c.xml" --peers "$peers" --processes 5
grep -q '<AllowMulticast>false</AllowMulticast>' "$hn_out/a.xml" || hn_fail "a.xml does not turn multicast off"

sec_a=() sec_b=() sec_c=()
if [ "$case" = secure ]; then
  # Made once (as an operator would, on one machine), then each host gets the CAs' certificates,
  # the governance and only the credentials of the roles it runs; the CA keys go nowhere.
  bash "$hn_root/scripts/make_security.sh" "$hn_out/material" --uavs 10 >"$hn_out/security.log" 2>&1 ||
    { cat "$hn_out/security.log" >&2; hn_fail "make_security.sh failed"; }
  copy_roles() { # copy_roles HOST ROLE...
    local h=$1 d="$hn_out/host-$1/security" r
    shift
    mkdir -p "$d"
    cp "$hn_out/material"/{identity_ca.pem,permissions_ca.pem,governance.p7s} "$d/"
    for r in "$@"; do cp "$hn_out/material/$r".{xml,pem,key,permissions.p7s} "$d/"; done
  }
  copy_roles a world planner fault monitor
  copy_roles b agent-1 agent-2 agent-3 agent-4 agent-5
  copy_roles c agent-6 agent-7 agent-8 agent-9 agent-10
  [ ! -e "$hn_out/host-b/security/world.key" ] && [ ! -e "$hn_out/host-b/security/identity_ca.key" ] ||
    hn_fail "host b was given keys that are not its own"
  sec_a=(--secure "$hn_out/host-a/security") sec_b=(--secure "$hn_out/host-b/security") sec_c=(--secure "$hn_out/host-c/security")
fi

hn_launch a world "$scenario" --part world --dds-config "$hn_out/a.xml" --out "$hn_out/world" "${world_opts[@]}" "${sec_a[@]}"
world=$hn_pid
# The agents' hosts take their configuration file, or (realtime) have run_swarm.sh make it there
# with make_dds_config.sh from --interface and --peers.
dds_b=(--dds-config "$hn_out/b.xml") dds_c=(--dds-config "$hn_out/c.xml")
if [ "$case" = realtime ]; then
  dds_b=(--interface eth0 --peers "$peers" --domain "$hn_domain") dds_c=("${dds_b[@]}")
fi
hn_launch b agents-b "$scenario" --part agents --ids 1-5 "${dds_b[@]}" --out "$hn_out/agents-b" "${sec_b[@]}"
agents_b=$hn_pid
hn_launch c agents-c "$scenario" --part agents --ids 6-10 "${dds_c[@]}" --out "$hn_out/agents-c" "${sec_c[@]}"
agents_c=$hn_pid

if [ "$case" = cut ]; then
  # The cut: a helper in the router's namespace takes host c's link down (c's end loses its
  # carrier, as a pulled cable) when it gets SIGUSR1, and notes the wall time; swarm-fault on host a
  # sends that signal as soon as the swarm's status (over DDS) says the run has reached 5 s.
  hn_bg r "$hn_out/cutter.out" bash -c 'trap "ip link set rc down && date +%H:%M:%S.%3N >\"$0\"; exit 0" USR1
    echo $$ >"$1"; while :; do sleep 0.05 & wait $!; done' "$hn_out/cut.at" "$hn_out/cutter.pid"
  hn_wait_text "$hn_out/cutter.pid" . 10 || hn_fail "the cutter did not start"
  hn_in a env CYCLONEDDS_URI="file://$hn_out/a.xml" "$hn_bin/swarm-fault" --at 5 --no-event --pid-file "$hn_out/cutter.pid" \
    --signal 10 --domain "$hn_domain" --timeout 120 >"$hn_out/cut.out" 2>&1 ||
    { cat "$hn_out/cut.out" >&2; hn_fail "swarm-fault did not signal the cut at t = 5 s"; }
  hn_wait_text "$hn_out/cut.at" . 10 || hn_fail "host c's link was not cut"
  cut_at=$(cat "$hn_out/cut.at")
  hn_log "host c's link cut at t >= 5 s (wall $cut_at)"
fi

hn_wait "$world" 300; rc=$hn_rc
[ -f "$hn_out/world/report.json" ] || hn_fail "no report from host a (its launcher ended with $rc)"
flown=$hn_out/world

if [ "$case" = cut ]; then
  hn_expect "host a's exit code" "$rc" 0
  hn_expect "arrived_count" "$(report_json_top "$flown/report.json" arrived_count)" 5
  hn_expect "collisions" "$(report_json_top "$flown/report.json" collisions)" 0
  for id in 1 2 3 4 5; do hn_expect "UAV $id status" "$(report_json_uav "$flown/report.json" $id status)" arrived; done
  for id in 6 7 8 9 10; do
    hn_expect "UAV $id status" "$(report_json_uav "$flown/report.json" $id status)" lost
    t=$(report_json_uav "$flown/report.json" $id lost_time_s)
    # Not before the run reached 5 s; mid-mission (the cut lands some ticks later: lock-step flies
    # ~30x real time, and the world stalls on the missing commands until the lease runs out).
    awk -v t="$t" 'BEGIN { exit !(t >= 5.0 && t < 12.0) }' || hn_fail "UAV $id lost at t = $t s, not within 5..12 s"
    # Seen lost within the lease: the world's log line, in wall time after the cut.
    at=$(grep -m 1 "UAV $id lost at" "$hn_out/world/logs/world.log" | sed -n 's/^\[\([0-9:.]*\)\].*/\1/p')
    [ -n "$at" ] || hn_fail "the world's log does not say UAV $id was lost"
    delay=$(awk -v a="$(hn_seconds "$at")" -v c="$(hn_seconds "$cut_at")" 'BEGIN { d = a - c; if (d < -43200) d += 86400; printf "%.3f", d }')
    awk -v d="$delay" 'BEGIN { exit !(d > 0 && d <= 1.5) }' ||
      hn_fail "UAV $id was reported lost $delay s after the cut, not within the 1 s lease (+ 0.5 s: the world's poll and Cyclone's lease check)"
    hn_log "ok: UAV $id lost at t = $t s, $delay s after the cut"
  done
  hn_wait "$agents_b" 60; rc=$hn_rc
  hn_expect "host b's exit code (its agents ended with the run)" "$rc" 0
  # Host c never hears that the run ended: its agents hold still; its launcher stops them on TERM.
  kill -0 "$agents_c" 2>/dev/null || hn_fail "host c's launcher ended by itself although its link is down"
  kill -TERM "$agents_c"
  hn_wait "$agents_c" 30; rc=$hn_rc
  hn_expect "host c's exit code on TERM" "$rc" 130
  n=$(ip netns pids "$(hn_ns c)" | wc -l)
  hn_expect "processes left on host c" "$n" 0
  exit 0
fi

hn_expect "host a's exit code" "$rc" 0
for p in "$agents_b" "$agents_c"; do
  hn_wait "$p" 60; rc=$hn_rc
  hn_expect "an agents host's exit code (its agents ended with the run)" "$rc" 0
done
mission_ok "$flown"
if [ "$case" = realtime ]; then
  hn_expect "mode" "$(report_json_top "$flown/report.json" mode)" realtime
  grep -q "<Peer Address=\"$(hn_addr a)\"/>" "$hn_out/agents-b/cyclonedds.xml" ||
    hn_fail "host b's launcher made no configuration with the peers (agents-b/cyclonedds.xml)"
  exit 0
fi
same_flight "three hosts${world_opts[*]:+ ${world_opts[*]}}${sec_a[*]:+ --secure}" "$hn_out/one-host" "$flown"
for h in a b c; do
  hn_expect "processes left on host $h" "$(ip netns pids "$(hn_ns "$h")" | wc -l)" 0
done
if [ "$case" = direct ]; then
  grep -q '"comms": "direct"' "$flown/report.json" || hn_fail "the report does not say comms direct"
fi
if [ "$case" = secure ]; then
  [ -d "$hn_out/agents-b/security-here" ] || hn_fail "host b did not take its copied material (no security-here)"
fi

if [ "$case" = paper ]; then
  # Multicast does not cross the router: two hosts on make_dds_config.sh --multicast configurations
  # find nobody (ddsperf gives up matching), while the unicast ones above did.
  command -v ddsperf >/dev/null || hn_fail "ddsperf is missing (cyclonedds-tools)"
  hn_config a "$hn_out/a-mc.xml" --multicast --processes 2
  hn_config b "$hn_out/b-mc.xml" --multicast --processes 2
  # The control: on one link (host a alone) the same configuration does find its pong.
  hn_bg a "$hn_out/mc-pong-a.log" env CYCLONEDDS_URI="file://$hn_out/a-mc.xml" ddsperf -i "$hn_domain" -D 4 pong
  pong=$hn_pid
  hn_in a env CYCLONEDDS_URI="file://$hn_out/a-mc.xml" ddsperf -i "$hn_domain" -D 2 -Qminmatch:1 -Qinitwait:3 ping \
    >"$hn_out/mc-ping-a.log" 2>&1 || hn_fail "ddsperf on a multicast configuration found no pong on its own host (the control)"
  wait "$pong" 2>/dev/null
  hn_bg b "$hn_out/mc-pong.log" env CYCLONEDDS_URI="file://$hn_out/b-mc.xml" ddsperf -i "$hn_domain" -D 5 pong
  pong=$hn_pid
  if hn_in a env CYCLONEDDS_URI="file://$hn_out/a-mc.xml" ddsperf -i "$hn_domain" -D 3 -Qminmatch:1 -Qinitwait:3 ping \
      >"$hn_out/mc-ping.log" 2>&1; then
    hn_fail "ddsperf on multicast configurations matched across the router: multicast crosses it"
  fi
  wait "$pong" 2>/dev/null
  hn_log "ok: multicast discovery finds its own host's pong, and nobody across the router"
  # The round trip between hosts a and b on their unicast configurations (the figure beside the tick).
  hn_config a "$hn_out/a-perf.xml" --peers "$peers" --processes 1
  hn_config b "$hn_out/b-perf.xml" --peers "$peers" --processes 1
  hn_bg b "$hn_out/pong.log" env CYCLONEDDS_URI="file://$hn_out/b-perf.xml" ddsperf -i "$hn_domain" -D 8 pong waitset
  pong=$hn_pid
  hn_in a env CYCLONEDDS_URI="file://$hn_out/a-perf.xml" ddsperf -i "$hn_domain" -D 5 -Qminmatch:1 -Qinitwait:5 ping waitset \
    >"$hn_out/ping.log" 2>&1 || hn_fail "ddsperf ping from host a found no pong on host b ($(tail -n 1 "$hn_out/ping.log"))"
  wait "$pong" 2>/dev/null
  rtt=$(swarmnet_ddsperf_mean "$hn_out/ping.log")
  [ -n "$rtt" ] || hn_fail "ddsperf measured no round trip between hosts a and b"
  hn_log "ok: ddsperf round trip host a <-> host b: $rtt us (mean of the per-second means after the first)"
  tick=$(report_json_top "$flown/report.json" wall_time_s)
  hn_log "three hosts: $(report_json_top "$flown/report.json" mission_time_s) s of mission in $tick s wall; one host: $(report_json_top "$hn_out/one-host/report.json" wall_time_s) s"
fi
