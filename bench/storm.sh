#!/usr/bin/env bash
# The start-up storm in a loop (issue 23): the integration test "start-up storm" (100 agent
# processes, 20 killed with kill -9 and started again during the slot claims; tests/integration/
# test_storm.cpp) run for CYCLES seeds, each a new field and a new draw of kills. Per cycle: pass or
# fail, UAVs flown, tenures (slot grants), kills, crashes, wall seconds; then the tally.
#   bench/storm.sh [--cycles 20] [--first-seed 1] [--build-dir DIR] [--out DIR]
# Builds nothing. Writes OUT/storm.tsv; exit 0 only if every cycle passed.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
die() { echo "storm.sh: error: $*" >&2; exit 2; }
cycles=20 first=1 build="$root/build" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --cycles) [ $# -ge 2 ] && [[ "$2" =~ ^[1-9][0-9]*$ ]] || die "--cycles needs a whole number >= 1"; cycles=$2; shift 2 ;;
    --first-seed) [ $# -ge 2 ] && [[ "$2" =~ ^[0-9]+$ ]] || die "--first-seed needs a whole number"; first=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) sed -n 2,7p "$0"; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
test_bin="$build/bin/integration_storm"
[ -x "$test_bin" ] || die "no $test_bin: build first"
command -v python3 >/dev/null || die "python3 is needed for the tally"
out=${out:-$root/bench/results/storm-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
printf 'seed\tresult\tflown\tarrived\ttenures\tkills\tcrashes\twall_s\tend_reason\n' >"$out/storm.tsv"
passed=0
for ((seed = first; seed < first + cycles; seed++)); do
  t0=$(date +%s.%N)
  SWARMNET_STORM_SEED=$seed "$test_bin" >"$out/cycle-$seed.log" 2>&1
  rc=$?
  t1=$(date +%s.%N)
  result=fail
  [ "$rc" -eq 0 ] && { result=pass; passed=$((passed + 1)); }
  run="$build/test-output/storm-$seed/run"
  python3 - "$run" "$seed" "$result" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" >>"$out/storm.tsv" <<'PY'
import json, os, sys
run, seed, result, wall = sys.argv[1:5]
def load(name, default):
    try:
        with open(os.path.join(run, name)) as f:
            return json.load(f)
    except (OSError, ValueError):
        return default
r = load("report.json", {})
procs = load("processes.json", [])
storm = load("storm.json", [])
flown = sum(1 for u in r.get("uavs", []) if u.get("status") in ("arrived", "active"))
crashes = sum(1 for p in procs if str(p.get("how", "")).startswith("crashed"))
print("\t".join(str(x) for x in (seed, result, flown, r.get("arrived_count", "-"), len(r.get("slots", [])),
                                 len(storm), crashes, f"{float(wall):.1f}", r.get("end_reason", "no report"))))
PY
  tail -n 1 "$out/storm.tsv"
done
echo "storm: $passed of $cycles cycles passed ($out/storm.tsv)"
[ "$passed" -eq "$cycles" ]
