#!/usr/bin/env bash
# The main job, from a fresh Debian 12 machine: install, build, and fly the paper's scenario in
# lock-step. Report and pictures land in runs/paper2012/ (or the folder given with --out).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/setup.sh"
exec "$root/scripts/run_swarm.sh" "$root/scenarios/paper2012.yaml" --out "$root/runs/paper2012" "$@"
