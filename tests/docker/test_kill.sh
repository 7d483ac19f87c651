#!/usr/bin/env bash
# docker test 2: `docker kill` of one agent container mid-mission (real-time clock). The world
# reports that UAV lost (status "lost", lost_time_s set) within the bound docs/faults.md gives for
# a killed agent (1.5 s: the 1 s liveliness lease), plus the time docker takes to deliver the kill,
# and every other UAV arrives.
#   tests/docker/test_kill.sh BUILD_DIR
set -uo pipefail
dk_compose_files=(-f "$(cd "$(dirname "$0")" && pwd)/compose.realtime.yaml")
source "$(dirname "$0")/lib.sh"
dk_init kill "${1:?usage: test_kill.sh BUILD_DIR}"
kill_at=4       # [s] simulated (= wall, real time) mission time of the kill
bound=2         # [s] wall time from `docker kill` to the world's "lost" line: 1.5 s + 0.5 s for docker

dk_log "compose up -d --scale agent=10 (real time)"
dk_timeout 120 up -d --scale agent=10 >"$dk_out/compose-up.log" 2>&1 || { cat "$dk_out/compose-up.log" >&2; dk_fail "compose up failed"; }
world=$(dk_container world 1)
dk_wait_world_time "$kill_at" 90 || dk_fail "the mission did not reach t = $kill_at s"
victim=$(dk_container agent 3)
uav=$(dk_agent_uav "$victim")
[ -n "$uav" ] || dk_fail "agent container 3 does not say which UAV it flies"
t_sim=$(dk_world_time)
t_kill=$(date -u +%H:%M:%S.%N)   # the containers log in UTC, on the same clock
docker kill "$victim" >/dev/null || dk_fail "docker kill failed"
dk_log "killed agent container 3 (UAV $uav) at world time ~$t_sim s"
dk_wait_log "$world" "UAV $uav lost at" 10 || dk_fail "the world did not report UAV $uav lost within 10 s"
t_lost=$(docker logs "$world" 2>&1 | grep "UAV $uav lost at" | head -n 1 | sed -n 's/^\[\([0-9:.]*\)\].*/\1/p')
delay=$(awk -v a="$t_kill" -v b="$t_lost" 'BEGIN {
  split(a, x, ":"); split(b, y, ":")
  d = (y[1] * 3600 + y[2] * 60 + y[3]) - (x[1] * 3600 + x[2] * 60 + x[3])
  if (d < -43200) d += 86400
  printf "%.3f", d }')
dk_log "world reported UAV $uav lost $delay s after the docker kill (world log $t_lost, kill ${t_kill:0:12})"
awk -v d="$delay" -v b="$bound" 'BEGIN { exit !(d >= 0 && d <= b) }' || dk_fail "UAV $uav reported lost after $delay s, bound $bound s"
world_rc=$(dk_wait_exit "$world" 120) || dk_fail "the world did not end within 120 s"
[ -f "$dk_out/out/report.json" ] || dk_fail "no report.json (world exit code $world_rc)"
dk_log "world exit code $world_rc; UAVs: $(report_statuses)"
dk_expect "UAV $uav status" "$(report_uav "$uav" status)" lost
lost_time=$(report_uav "$uav" lost_time_s)
[ -n "$lost_time" ] && [ "$lost_time" != null ] || dk_fail "UAV $uav has no lost_time_s"
# t_sim is the last progress line before the kill (one a second): the kill came within 1 s after it
awk -v l="$lost_time" -v k="$t_sim" -v b="$bound" 'BEGIN { exit !(l >= k && l <= k + 1 + b) }' ||
  dk_fail "UAV $uav lost_time_s $lost_time is not within [$t_sim, $t_sim + 1 + $bound] s"
dk_log "ok: UAV $uav lost_time_s = $lost_time (killed at ~$t_sim s)"
n=$(report_top uav_count)
for ((id = 1; id <= n; id++)); do
  [ "$id" = "$uav" ] && continue
  dk_expect "UAV $id status" "$(report_uav "$id" status)" arrived
done
dk_expect arrived_count "$(report_top arrived_count)" $((n - 1))
dk_expect collisions "$(report_top collisions)" 0
dk_expect threat_entries_total "$(report_top threat_entries_total)" 0
