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
dk_expect_paper_flown
for f in trajectories.csv trajectories.svg snapshots.svg; do
  [ -s "$dk_out/out/$f" ] || dk_fail "$f missing from the output folder"
done
# Every agent and the planner ended by itself when the run finished.
dk_expect_all_ended
