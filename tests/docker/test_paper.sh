#!/usr/bin/env bash
# docker test 1: the paper's scenario flown by containers (world, planner, ten scaled agents with
# --id auto) on the project's own network, as docs/docker.md tells users to; the report is read
# from the mounted output folder.
#   tests/docker/test_paper.sh BUILD_DIR
set -uo pipefail
source "$(dirname "$0")/lib.sh"
dk_init paper "${1:?usage: test_paper.sh BUILD_DIR}"

dk_fly lock-step
[ -f "$dk_out/out/report.json" ] || dk_fail "no report.json in the mounted output folder (world exit code $world_rc)"
[ -r "$dk_out/out/report.json" ] && [ -O "$dk_out/out/report.json" ] ||
  dk_fail "report.json is not owned by the user who ran the test"
dk_log "world exit code $world_rc; UAVs: $(report_statuses)"
dk_expect "world exit code" "$world_rc" 0
dk_expect arrived_count "$(report_top arrived_count)" 10
dk_expect threat_entries_total "$(report_top threat_entries_total)" 0
dk_expect collisions "$(report_top collisions)" 0
dk_expect success "$(report_top success)" true
for f in trajectories.csv trajectories.svg snapshots.svg; do
  [ -s "$dk_out/out/$f" ] || dk_fail "$f missing from the output folder"
done
# Every agent and the planner ended by itself when the run finished.
for c in $(dk_containers); do
  [ "$(docker inspect -f '{{.State.Running}}' "$c")" = false ] ||
    dk_fail "container $(docker inspect -f '{{.Name}}' "$c") still runs after the world ended"
done
dk_log "every container ended by itself"
