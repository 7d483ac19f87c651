#!/usr/bin/env bash
# docker test 3: a partition. One agent container is disconnected from the project's network
# mid-mission (docker network disconnect) and reconnected a few seconds later, with its address.
# The world reports its UAV lost, then takes it back within the grace period (world --grace,
# default 5 s): the UAV ends "arrived", not "lost", and so does every other.
#   tests/docker/test_partition.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
dk_compose_files=(-f "$here/compose.realtime.yaml" -f "$here/compose.subnet.yaml")
source "$here/lib.sh"
dk_init partition "${1:?usage: test_partition.sh BUILD_DIR}"
dk_pick_subnet SWARM_TEST_SUBNET || dk_fail "no free 10.213.X.0/24 subnet for the test network"
export SWARM_TEST_SUBNET
cut_at=4        # [s] mission time of the disconnect
cut_for=3       # [s] wall time the container stays disconnected (the world's grace period is 5 s)

dk_log "compose up -d --scale agent=10 (real time, network $SWARM_TEST_SUBNET)"
dk_timeout 120 up -d --scale agent=10 >"$dk_out/compose-up.log" 2>&1 || { cat "$dk_out/compose-up.log" >&2; dk_fail "compose up failed"; }
world=$(dk_container world 1)
net="${dk_project}_swarm"
dk_wait_world_time "$cut_at" 90 || dk_fail "the mission did not reach t = $cut_at s"
victim=$(dk_container agent 4)
uav=$(dk_agent_uav "$victim")
[ -n "$uav" ] || dk_fail "agent container 4 does not say which UAV it flies"
ip=$(docker inspect -f "{{(index .NetworkSettings.Networks \"$net\").IPAddress}}" "$victim")
docker network disconnect "$net" "$victim" || dk_fail "docker network disconnect failed"
dk_log "disconnected agent container 4 (UAV $uav, $ip) at world time ~$(dk_world_time) s"
dk_wait_log "$world" "UAV $uav lost at" "$cut_for" && dk_log "the world reported UAV $uav lost"
sleep 0.5
# The same address again: Cyclone in the agent keeps announcing the address it started with.
docker network connect --ip "$ip" "$net" "$victim" || dk_fail "docker network connect --ip $ip failed"
dk_log "reconnected agent container 4 ($ip) at world time ~$(dk_world_time) s"
grep -q "UAV $uav lost at" <(docker logs "$world" 2>&1) || dk_fail "the world never reported UAV $uav lost during the partition"
dk_wait_log "$world" "UAV $uav (taken back|rejoin|re-admitted|back)" 15 ||
  dk_fail "the world did not take UAV $uav back within 15 s of the reconnect"
dk_log "ok: the world took UAV $uav back: $(docker logs "$world" 2>&1 | grep -E "UAV $uav (taken back|rejoin|re-admitted|back)" | head -n 1 | sed 's/^.*\] //')"
# The agent flies on: it logs "flying from tick N" again once the world's states reach it.
end=$((SECONDS + 10))
until [ "$(docker logs "$victim" 2>&1 | grep -c "flying from tick")" -ge 2 ]; do
  if [ "$SECONDS" -ge "$end" ]; then
    said=$(docker logs "$victim" 2>&1 | grep -v ddsi_udp_conn_write | grep -E "\[(warning|error)\]" | tail -n 1 | sed 's/^.*\] //')
    last=$(docker logs "$victim" 2>&1 | grep -v ddsi_udp_conn_write | tail -n 1 | sed 's/^.*\] //')
    dk_fail "the agent of UAV $uav did not fly on within 10 s of the reconnect; it said '$said', then '$last'"
  fi
  sleep 0.2
done
dk_log "ok: agent: $(docker logs "$victim" 2>&1 | grep "flying from tick" | tail -n 1 | sed 's/^.*\] //')"
world_rc=$(dk_wait_exit "$world" 120) || dk_fail "the world did not end within 120 s"
[ -f "$dk_out/out/report.json" ] || dk_fail "no report.json (world exit code $world_rc)"
dk_log "world exit code $world_rc; UAVs: $(report_statuses)"
n=$(report_top uav_count)
for ((id = 1; id <= n; id++)); do
  dk_expect "UAV $id status" "$(report_uav "$id" status)" arrived
done
dk_expect arrived_count "$(report_top arrived_count)" "$n"
dk_expect collisions "$(report_top collisions)" 0
dk_expect threat_entries_total "$(report_top threat_entries_total)" 0
dk_expect "world exit code" "$world_rc" 0
