#!/usr/bin/env bash
# Replan latency (issue 10): the paper's scenario with a pop-up threat (scenarios/paper2012-popup.yaml)
# and with a moving one (scenarios/paper2012-moving.yaml), flown by the processes
# (scripts/run_swarm.sh) in lock-step and in realtime, R runs each. From each report's `replans`:
# the latency from the threat picture's tick to the tick at which every active agent's command was
# computed on the route planned on it, in ticks and in wall milliseconds (the world's clock, from
# the picture's publication to the command that completed the set).
#   bench/replan.sh [--runs R] [--build-dir DIR] [--out DIR]
# Builds nothing. Prints per scenario and clock: replans measured, ticks min/median/max, wall ms
# min/median/max; writes OUT/replan.tsv and OUT/replan.txt.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { echo "usage: bench/replan.sh [--runs R] [--build-dir DIR] [--out DIR]"; }
die() { echo "replan.sh: error: $*" >&2; exit 2; }
runs=3 build="$root/build" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --runs) [ $# -ge 2 ] || die "--runs needs a number"; runs=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs must be a whole number >= 1, got '$runs'"
[ -x "$build/bin/swarm-world" ] || die "no $build/bin/swarm-world: build first (scripts/build.sh)"
command -v python3 >/dev/null || die "python3 is needed for the medians"
out=${out:-$root/bench/results/replan-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
: > "$out/replan.tsv"
for scenario in paper2012-popup paper2012-moving; do
  for mode in lockstep realtime; do
    for i in $(seq 1 "$runs"); do
      dir="$out/$scenario-$mode-$i"
      bash "$root/scripts/run_swarm.sh" "$root/scenarios/$scenario.yaml" --no-build --build-dir "$build" \
        --mode "$mode" --out "$dir" > "$dir.log" 2>&1 || die "$scenario $mode run $i failed (see $dir.log)"
      python3 - "$dir/report.json" "$scenario" "$mode" >> "$out/replan.tsv" <<'PY'
import json, sys
r = json.load(open(sys.argv[1]))
for p in r["replans"]:
    if p["latency_ticks"] is None:
        sys.exit(f"{sys.argv[1]}: picture {p['picture_version']} never flown")
    print(f"{sys.argv[2]}\t{sys.argv[3]}\t{p['latency_ticks']}\t{p['latency_wall_ms']:.2f}")
PY
    done
  done
done
python3 - "$out/replan.tsv" <<'PY' | tee "$out/replan.txt"
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    s, m, k, ms = line.split("\t")
    rows.setdefault((s, m), []).append((int(k), float(ms)))
print(f"{'scenario':18} {'clock':9} {'replans':>7}  {'ticks min/med/max':>17}  {'wall ms min/med/max':>22}")
for (s, m), v in rows.items():
    k = sorted(x[0] for x in v); ms = sorted(x[1] for x in v)
    print(f"{s:18} {m:9} {len(v):7}  {k[0]:>5}/{statistics.median(k):>4g}/{k[-1]:<5}  "
          f"{ms[0]:>7.1f}/{statistics.median(ms):>6.1f}/{ms[-1]:<7.1f}")
PY
