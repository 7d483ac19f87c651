#!/usr/bin/env bash
# docker test 9: the paper's scenario under Docker's swarm mode (docker/stack.yaml, `docker stack
# deploy`): an overlay network (no multicast), every task on the DDS configuration that
# scripts/make_dds_config.sh wrote (peers tasks.world, tasks.planner). The stack is deployed with
# the world alone, then the planner and then ten agents are scaled in (docs/docker.md says why).
# The report: all ten arrived, no collision, no threat entry, success; every task ended by itself.
# A daemon not in swarm mode is put into it on loopback only (advertise, listen and data-path
# address 127.0.0.1: nothing is sent to this machine's own interfaces) and taken out again at the
# end; a daemon in swarm mode on another address is left alone (skipped).
#   tests/docker/test_stack.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
dk_init stack "${1:?usage: test_stack.sh BUILD_DIR}"
docker stack --help >/dev/null 2>&1 || { echo "SKIPPED: stack: this docker CLI has no 'docker stack'"; exit 77; }
stack="swarmnet-test-stack-$$"
inited=0 gwbridge=0
docker network inspect docker_gwbridge >/dev/null 2>&1 && gwbridge=1
state=$(docker info -f '{{.Swarm.LocalNodeState}}' 2>/dev/null)
if [ "$state" = inactive ]; then
  docker swarm init --advertise-addr 127.0.0.1 --listen-addr 127.0.0.1:2377 --data-path-addr 127.0.0.1 \
    >"$dk_out/swarm-init.log" 2>&1 || { echo "SKIPPED: stack: docker swarm init on loopback refused: $(tail -n 1 "$dk_out/swarm-init.log")"; exit 77; }
  inited=1
  dk_log "swarm mode initialised on 127.0.0.1 (left again at the end)"
elif [ "$state" = active ] && [ "$(docker info -f '{{.Swarm.NodeAddr}}')" = 127.0.0.1 ]; then
  dk_log "the daemon is in swarm mode on 127.0.0.1 already: used as it is"
else
  echo "SKIPPED: stack: the daemon is in swarm mode '$state' on $(docker info -f '{{.Swarm.NodeAddr}}' 2>/dev/null): not touched"
  exit 77
fi
st_tasks() { docker ps -aq --filter "label=com.docker.stack.namespace=$stack"; }
st_cleanup() {
  local rc=$? end c
  trap - EXIT
  mkdir -p "$dk_out/logs"
  for s in world planner agent; do docker service logs "${stack}_$s" >"$dk_out/logs/$s.log" 2>&1; done
  docker stack rm "$stack" >/dev/null 2>&1
  end=$((SECONDS + 60))
  while [ -n "$(st_tasks)" ] || docker network inspect "${stack}_swarm" >/dev/null 2>&1; do
    [ "$SECONDS" -lt "$end" ] || { echo "stack: WARNING: the stack's tasks or network are still there after 60 s" >&2; [ "$rc" -eq 0 ] && rc=1; break; }
    sleep 0.5
  done
  if [ "$inited" -eq 1 ]; then
    docker swarm leave --force >/dev/null 2>&1 || { echo "stack: WARNING: docker swarm leave failed" >&2; [ "$rc" -eq 0 ] && rc=1; }
    # the bridge that swarm init made for the tasks' way out (none was there before)
    [ "$gwbridge" -eq 1 ] || docker network rm docker_gwbridge >/dev/null 2>&1
  fi
  (exit "$rc")
  dk_cleanup
}
trap st_cleanup EXIT

export SWARM_DDS_CONFIG=$dk_out/dds.xml
bash "$dk_root/scripts/make_dds_config.sh" --interface eth0 --no-check --peers tasks.world,tasks.planner --processes 1 \
  --domain "$dk_domain" --out "$SWARM_DDS_CONFIG" 2>"$dk_out/dds-config.log" || { cat "$dk_out/dds-config.log" >&2; dk_fail "make_dds_config.sh failed"; }
# logs LINE-REGEX SERVICE TIMEOUT_S: waits until the service's log matches.
st_wait_log() {
  local end=$((SECONDS + $3))
  until docker service logs "${stack}_$2" 2>&1 | grep -E -- "$1" >/dev/null; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.5
  done
}
SWARM_AGENTS=0 SWARM_PLANNERS=0 timeout 120 docker stack deploy -c "$dk_root/docker/stack.yaml" "$stack" >"$dk_out/deploy.log" 2>&1 ||
  { cat "$dk_out/deploy.log" >&2; dk_fail "docker stack deploy failed"; }
dk_expect "network driver" "$(docker network inspect -f '{{.Driver}}' "${stack}_swarm")" overlay
st_wait_log "mission '.*' published" world 60 || dk_fail "the world did not publish its mission within 60 s"
docker service scale --detach "${stack}_planner=1" >/dev/null 2>&1 || dk_fail "cannot scale the planner"
st_wait_log "planner up" planner 60 || dk_fail "the planner did not start within 60 s"
docker service scale --detach "${stack}_agent=10" >/dev/null 2>&1 || dk_fail "cannot scale the agents"
dk_log "stack $stack: world, then the planner, then 10 agents"
end=$((SECONDS + 180))
until docker service logs "${stack}_world" 2>&1 | grep -q "report, trajectories and pictures written"; do
  [ "$SECONDS" -lt "$end" ] || dk_fail "the world wrote no report within 180 s"
  sleep 0.5
done
[ -f "$dk_out/out/report.json" ] || dk_fail "no report.json in the output folder"
dk_log "UAVs: $(report_statuses)"
dk_expect arrived_count "$(report_top arrived_count)" 10
dk_expect threat_entries_total "$(report_top threat_entries_total)" 0
dk_expect collisions "$(report_top collisions)" 0
dk_expect success "$(report_top success)" true
# Every task ends by itself (restart policy none): Complete, none Running or Failed.
end=$((SECONDS + 60))
while docker stack ps "$stack" --format '{{.CurrentState}}' | grep -qv '^Complete'; do
  [ "$SECONDS" -lt "$end" ] || dk_fail "tasks did not complete: $(docker stack ps "$stack" --format '{{.Name}} {{.CurrentState}}' | grep -v Complete | head -n 3 | tr '\n' ';')"
  sleep 0.5
done
dk_expect "tasks complete" "$(docker stack ps "$stack" --format '{{.CurrentState}}' | grep -c '^Complete')" 12
