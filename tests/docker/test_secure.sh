#!/usr/bin/env bash
# docker test 5: the paper's scenario flown by containers with DDS Security (docker/compose.secure.yaml):
# each service with its own identity (the scaled agents share the "agent" one); the mission must
# succeed, and the world's log must show that it ran secured (Cyclone's access control refused
# nothing, and the plugins were loaded: a plain image would not find them and fail to start).
#   tests/docker/test_secure.sh BUILD_DIR
set -uo pipefail
source "$(dirname "$0")/lib.sh"
dk_compose_files=(-f "$(cd "$(dirname "$0")/../.." && pwd)/docker/compose.secure.yaml")
dk_init secure "${1:?usage: test_secure.sh BUILD_DIR}"

bash "$dk_root/scripts/make_security.sh" "$dk_out/security" --uavs 10 >"$dk_out/security.log" 2>&1 ||
  dk_fail "scripts/make_security.sh failed: $(cat "$dk_out/security.log")"
export SWARM_SECURITY=$dk_out/security
dk_fly "lock-step, secure"
[ -f "$dk_out/out/report.json" ] || dk_fail "no report.json (world exit code $world_rc): $(docker logs "$world" 2>&1 | tail -5)"
dk_log "world exit code $world_rc; UAVs: $(report_statuses)"
dk_expect "world exit code" "$world_rc" 0
dk_expect arrived_count "$(report_top arrived_count)" 10
dk_expect success "$(report_top success)" true
# It ran secured: the containers' configuration named the security fragment.
uri=$(docker inspect -f '{{range .Config.Env}}{{println .}}{{end}}' "$world" | grep '^CYCLONEDDS_URI=')
case "$uri" in
  *"$SWARM_SECURITY/world.xml"*) dk_log "world ran with $uri" ;;
  *) dk_fail "the world's CYCLONEDDS_URI does not name its security fragment: $uri" ;;
esac
