#!/usr/bin/env bash
# docker test 4: scale-up while flying. The world starts with nine agents (the tenth slot stays
# free, --start-timeout 8); mid-mission `compose up --scale agent=10` adds an agent container with
# --id auto, which gets the free slot and flies; `--scale agent=11` adds one more, which the world
# refuses ("no free slot") and which says so and ends.
#   tests/docker/test_scale.sh BUILD_DIR
set -uo pipefail
dk_compose_files=(-f "$(cd "$(dirname "$0")" && pwd)/compose.realtime.yaml")
source "$(dirname "$0")/lib.sh"
export SWARM_START_TIMEOUT=8
dk_init scale "${1:?usage: test_scale.sh BUILD_DIR}"
join_at=2       # [s] mission time of the scale-up

dk_log "compose up -d --scale agent=9 (real time, the world starts 8 s after the agents without the tenth)"
dk_timeout 120 up -d --scale agent=9 >"$dk_out/compose-up.log" 2>&1 || { cat "$dk_out/compose-up.log" >&2; dk_fail "compose up failed"; }
world=$(dk_container world 1)
dk_wait_world_time "$join_at" 90 || dk_fail "the mission did not reach t = $join_at s"
taken=" "
for i in $(seq 9); do taken+="$(dk_agent_uav "$(dk_container agent "$i")") "; done
dk_log "flying with nine agents (UAVs$taken) at world time ~$(dk_world_time) s; scaling to 10"

dk_timeout 60 up -d --no-recreate --no-deps --scale agent=10 agent >>"$dk_out/compose-up.log" 2>&1 ||
  dk_fail "compose up --scale agent=10 failed"
tenth=$(dk_container agent 10)
[ -n "$tenth" ] || dk_fail "no tenth agent container after the scale-up"
dk_wait_log "$tenth" "UAV [0-9]+ granted by the world" 20 || dk_fail "the tenth agent got no slot within 20 s"
uav=$(docker logs "$tenth" 2>&1 | sed -n 's/.*UAV \([0-9]*\) granted by the world.*/\1/p' | head -n 1)
case "$taken" in *" $uav "*) dk_fail "the tenth agent was granted UAV $uav, which another agent flies" ;; esac
dk_log "ok: the tenth agent was granted the free UAV $uav"
dk_wait_log "$world" "UAV $uav joins late" 10 || dk_fail "the world did not let UAV $uav join"
dk_log "ok: world: $(docker logs "$world" 2>&1 | grep "UAV $uav joins late" | head -n 1 | sed 's/^.*\] //')"

dk_log "scaling to 11: no slot is free"
dk_timeout 60 up -d --no-recreate --no-deps --scale agent=11 agent >>"$dk_out/compose-up.log" 2>&1 ||
  dk_fail "compose up --scale agent=11 failed"
extra=$(dk_container agent 11)
[ -n "$extra" ] || dk_fail "no eleventh agent container after the scale-up"
dk_wait_log "$extra" "no free slot" 20 || dk_fail "the eleventh agent did not report 'no free slot' within 20 s"
dk_log "ok: eleventh agent: $(docker logs "$extra" 2>&1 | grep "no free slot" | head -n 1 | sed 's/^.*\] //')"
extra_rc=$(dk_wait_exit "$extra" 20) || dk_fail "the refused agent did not end within 20 s"
[ "$extra_rc" -ne 0 ] || dk_fail "the refused agent ended with exit code 0"
dk_log "ok: the refused agent ended with exit code $extra_rc"
docker logs "$extra" 2>&1 | grep "granted by the world" >/dev/null && dk_fail "the refused agent was granted a slot too"

world_rc=$(dk_wait_exit "$world" 120) || dk_fail "the world did not end within 120 s"
[ -f "$dk_out/out/report.json" ] || dk_fail "no report.json (world exit code $world_rc)"
dk_log "world exit code $world_rc; UAVs: $(report_statuses)"
n=$(report_top uav_count)
for ((id = 1; id <= n; id++)); do
  dk_expect "UAV $id status" "$(report_uav "$id" status)" arrived
done
dk_expect collisions "$(report_top collisions)" 0
dk_expect threat_entries_total "$(report_top threat_entries_total)" 0
