#!/usr/bin/env bash
# The cost of DDS Security (issue 11): the paper's scenario in lock-step, plain and --secure
# (scripts/run_swarm.sh, one process per UAV), R runs each, alternating, in one invocation.
#   bench/security.sh [--runs R] [--build-dir DIR] [--out DIR]
# Per mode: the lock-step flight's wall time (report.json wall_time_s: 350 ticks) and the whole
# run's (launch to exit: start-up, discovery and the handshakes included), min / median / max, and
# the secure-to-plain ratio of the medians. The security material is made once, before the runs.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
die() { echo "security.sh: error: $*" >&2; exit 2; }
runs=5 build="$root/build" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --runs) [ $# -ge 2 ] || die "--runs needs a number"; runs=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) echo "usage: bench/security.sh [--runs R] [--build-dir DIR] [--out DIR]"; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs must be a whole number >= 1, got '$runs'"
[ -x "$build/bin/swarm-world" ] || die "no $build/bin/swarm-world: build first"
out=${out:-$root/bench/results/security-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
bash "$root/scripts/make_security.sh" "$out/sec" --uavs 10 >/dev/null
: > "$out/security.tsv"
for i in $(seq 1 "$runs"); do
  for mode in plain secure; do
    extra=()
    [ "$mode" = secure ] && extra=(--secure "$out/sec")
    t0=$(date +%s.%N)
    bash "$root/scripts/run_swarm.sh" "$root/scenarios/paper2012.yaml" --no-build --build-dir "$build" \
      --out "$out/$mode-$i" "${extra[@]}" > "$out/$mode-$i.log" 2>&1 || die "$mode run $i failed (see $out/$mode-$i.log)"
    t1=$(date +%s.%N)
    flight=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['wall_time_s'])" "$out/$mode-$i/report.json")
    python3 -c "import sys; print(f'{sys.argv[1]}\t{sys.argv[2]}\t{float(sys.argv[4]) - float(sys.argv[3]):.3f}')" \
      "$mode" "$flight" "$t0" "$t1" >> "$out/security.tsv"
  done
done
python3 - "$out/security.tsv" <<'PY' | tee "$out/security.txt"
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    m, f, t = line.split()
    rows.setdefault(m, []).append((float(f), float(t)))
med = {}
print(f"{'mode':7} {'runs':>4}  {'flight s min/med/max':>22}  {'whole run s min/med/max':>25}")
for m in ("plain", "secure"):
    f = sorted(x[0] for x in rows[m]); t = sorted(x[1] for x in rows[m])
    med[m] = (statistics.median(f), statistics.median(t))
    print(f"{m:7} {len(f):4}  {f[0]:6.2f}/{med[m][0]:6.2f}/{f[-1]:<7.2f}  {t[0]:7.2f}/{med[m][1]:7.2f}/{t[-1]:<7.2f}")
print(f"secure / plain: flight {med['secure'][0] / med['plain'][0]:.2f}x, whole run {med['secure'][1] / med['plain'][1]:.2f}x")
PY
