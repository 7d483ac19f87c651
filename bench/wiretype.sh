#!/usr/bin/env bash
# The cost of the wire types (issue 13): the paper's scenario in lock-step (scripts/run_swarm.sh,
# one process per UAV) with the @final topic types (XCDR1 on the wire, what every DDS reads) and
# with the @appendable ones of before (XCDR2 only), R runs each, alternating, in one invocation.
#   bench/wiretype.sh [--runs R] [--build-dir DIR] [--appendable-build-dir DIR] [--out DIR]
# The @appendable variant is its own build tree (cmake -DSWARMNET_WIRE_APPENDABLE=ON, default
# build-wire-appendable/), configured and built here if needed. Per variant: the lock-step
# flight's time per tick (report.json wall_time_s over its 350 ticks), min / median / max, and the
# final-to-appendable ratio of the medians; and whether both flew the same trajectories.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../scripts/lib.sh
source "$root/scripts/lib.sh"
die() { echo "wiretype.sh: error: $*" >&2; exit 2; }
usage="usage: bench/wiretype.sh [--runs R] [--build-dir DIR] [--appendable-build-dir DIR] [--out DIR]"
runs=5 build="$root/build" build_app="$root/build-wire-appendable" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --runs) [ $# -ge 2 ] || die "--runs needs a number"; runs=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --appendable-build-dir) [ $# -ge 2 ] || die "--appendable-build-dir needs a folder"; build_app=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) echo "$usage"; exit 0 ;;
    *) echo "$usage" >&2; die "unknown option '$1'" ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs must be a whole number >= 1, got '$runs'"
out=${out:-$root/bench/results/wiretype-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"

# build_tree DIR APPENDABLE: the processes of a run, in DIR, with the topic types asked for.
build_tree() {
  local dir=$1 appendable=$2 gen=()
  command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
  if [ ! -f "$dir/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
  fi
  cmake -S "$root" -B "$dir" -DSWARMNET_WIRE_APPENDABLE="$appendable" >/dev/null
  cmake --build "$dir" --parallel "$(nproc)" --target swarm-world swarm-planner swarm-agent swarm-fault >/dev/null ||
    die "the build in $dir failed"
}
echo "wiretype: building @final in $build, @appendable in $build_app"
build_tree "$build" OFF
build_tree "$build_app" ON
swarmnet_lease_domain domain

: > "$out/wiretype.tsv"
for i in $(seq 1 "$runs"); do
  for variant in final appendable; do
    dir=$build
    [ "$variant" = appendable ] && dir=$build_app
    bash "$root/scripts/run_swarm.sh" "$root/scenarios/paper2012.yaml" --mode lockstep --no-build --build-dir "$dir" \
      --domain "$domain" --log-level warn --out "$out/$variant-$i" > "$out/$variant-$i.log" 2>&1 ||
      die "$variant run $i failed (see $out/$variant-$i.log)"
    python3 -c "
import json, sys
r = json.load(open(sys.argv[1]))
ticks = round(r['mission_time_s'] / 0.05)
print(f\"{sys.argv[2]}\t{r['wall_time_s'] / ticks * 1e3:.4f}\t{ticks}\")" "$out/$variant-$i/report.json" "$variant" >> "$out/wiretype.tsv"
  done
done
same=yes
for i in $(seq 1 "$runs"); do
  cmp -s "$out/final-$i/trajectories.csv" "$out/appendable-$i/trajectories.csv" || same=no
done
python3 - "$out/wiretype.tsv" "$same" <<'PY' | tee "$out/wiretype.txt"
import statistics, sys
rows = {}
for line in open(sys.argv[1]):
    v, ms, ticks = line.split()
    rows.setdefault(v, []).append(float(ms))
print(f"{'types':11} {'runs':>4}  {'lock-step ms/tick min/med/max':>30}")
med = {}
for v in ("final", "appendable"):
    x = sorted(rows[v])
    med[v] = statistics.median(x)
    print(f"{v:11} {len(x):4}  {x[0]:8.3f}/{med[v]:8.3f}/{x[-1]:<8.3f}")
print(f"@final / @appendable: {med['final'] / med['appendable']:.3f}x the tick")
print(f"trajectories identical in every pair of runs: {sys.argv[2]}")
PY
