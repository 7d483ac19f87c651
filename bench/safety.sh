#!/usr/bin/env bash
# What the safety filter (issue 24) costs a tick: the same field flown with it on (the default)
# and off (behavior.safety: false), in lock-step over DDS with the world as the radio, runs of the
# two alternating so that both see the same machine, and in one process (swarm-sim, the cores
# alone). The paper's scenario (10 UAV processes) and a generated 1000-UAV field (seed 1, 10
# threats) in 10 agent processes of 100.
#   bench/safety.sh [--runs 3] [--big-runs 1] [--big 1000x10] [--build-dir DIR] [--out DIR]
# Per run: us a tick (the world's wall time over its ticks, report.json), the filter's ticks
# changed. Per case: the median of each side and their ratio on / off.
# Writes OUT/safety.tsv and OUT/safety.txt; builds nothing; exit 2 on bad options.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../scripts/lib.sh
source "$root/scripts/lib.sh"
die() { echo "safety.sh: error: $*" >&2; exit 2; }
runs=3 big_runs=1 big=1000x10 build="$root/build" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --runs) [ $# -ge 2 ] || die "--runs needs a count"; runs=$2; shift 2 ;;
    --big-runs) [ $# -ge 2 ] || die "--big-runs needs a count"; big_runs=$2; shift 2 ;;
    --big) [ $# -ge 2 ] || die "--big needs NxP"; big=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) die "unknown argument '$1'" ;;
  esac
done
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs must be a whole number >= 1, got '$runs'"
[[ "$big_runs" =~ ^[0-9]+$ ]] || die "--big-runs must be a whole number, got '$big_runs'"
[[ "$big" =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || die "--big must be NxP (e.g. 1000x10), got '$big'"
big_n=${BASH_REMATCH[1]} big_p=${BASH_REMATCH[2]}
for b in swarm-scenario swarm-sim swarm-world swarm-planner swarm-agent; do
  [ -x "$build/bin/$b" ] || die "$build/bin/$b is missing (build the tree first: this script does not build)"
done
[ -n "$out" ] || out="$root/bench/results/safety-$(date +%F)"
mkdir -p "$out"
out=$(cd "$out" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/swarmnet-safety.XXXXXX")
trap 'rm -rf "$work"' EXIT
trap 'echo "safety.sh: interrupted" >&2; exit 130' INT TERM
domain=""
swarmnet_lease_domain domain
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}

# off SRC DST: SRC with behavior.safety false (the line replaced, or added under behavior:).
off() {
  if grep -q '^  safety: ' "$1"; then sed 's/^  safety: .*$/  safety: false/' "$1" >"$2"
  else sed '/^behavior:/a\  safety: false' "$1" >"$2"; fi
  grep -q '^  safety: false$' "$2" || die "could not switch the filter off in $2"
}
cp "$root/scenarios/paper2012.yaml" "$work/paper-on.yaml"
"$build/bin/swarm-scenario" --seed 1 --uavs "$big_n" --threats 10 --out "$work/big-on.yaml" >/dev/null 2>&1 ||
  die "swarm-scenario failed for $big_n UAVs"
off "$work/paper-on.yaml" "$work/paper-off.yaml"
off "$work/big-on.yaml" "$work/big-off.yaml"

# json_number FILE KEY / the safety_filter block's ticks_changed.
json_number() { sed -n "s/^  \"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -1; }
ticks_changed() { sed -n '/^  "safety_filter"/,/^  }/s/^ *"ticks_changed": \([0-9]*\).*/\1/p' "$1" | head -1; }
tsv="$out/safety.tsv"
echo -e "case\tengine\tfilter\trun\tuavs\tprocesses\tticks\twall_s\tus_per_tick\tfilter_ticks\tsuccess" >"$tsv"

# fly CASE ENGINE FILTER RUN SCENARIO N P: one flight, one TSV line.
fly() {
  local name=$1 engine=$2 filter=$3 run=$4 scen=$5 n=$6 p=$7 rd="$work/$1-$2-$3-$4" rc=0
  if [ "$engine" = sim ]; then
    "$build/bin/swarm-sim" --scenario "$scen" --out "$rd" --log-level warn >"$work/run.log" 2>&1 || rc=$?
  else
    local args=("$scen" --out "$rd" --build-dir "$build" --no-build --mode lockstep --comms radio --domain "$domain"
                --start-timeout $((60 + p)) --time-limit 900)
    [ "$p" -lt "$n" ] && args+=(--agents-per-process $(( (n + p - 1) / p )))
    "$root/scripts/run_swarm.sh" "${args[@]}" >"$work/run.log" 2>&1 || rc=$?
  fi
  if [ ! -f "$rd/report.json" ]; then
    echo "safety.sh: $name $engine filter $filter run $run: no report (exit $rc)" >&2; tail -5 "$work/run.log" >&2; return 0
  fi
  local wall sim dt ticks
  wall=$(json_number "$rd/report.json" wall_time_s); sim=$(json_number "$rd/report.json" mission_time_s)
  dt=$(sed -n 's/^ *dt: *\([0-9.eE+-]*\).*/\1/p' "$scen" | head -1)
  ticks=$(awk -v s="$sim" -v d="$dt" 'BEGIN { printf "%d", s / d + 0.5 }')
  awk -v c="$name" -v e="$engine" -v f="$filter" -v r="$run" -v n="$n" -v p="$p" -v t="$ticks" -v w="$wall" \
      -v ft="$(ticks_changed "$rd/report.json")" -v ok="$(sed -n 's/^  "success": \(true\|false\).*/\1/p' "$rd/report.json")" \
      'BEGIN { OFS = "\t"; print c, e, f, r, n, p, t, w, sprintf("%.1f", w / t * 1e6), ft, ok }' >>"$tsv"
  tail -1 "$tsv" | awk -F '\t' '{ printf "safety.sh: %s %s filter %s run %s: %s us a tick over %s ticks (%s filtered commands)\n", $1, $2, $3, $4, $9, $7, $10 }'
  rm -rf "$rd"
}

for r in $(seq 1 "$runs"); do
  for f in on off; do fly paper sim "$f" "$r" "$work/paper-$f.yaml" 10 10; fly paper dds "$f" "$r" "$work/paper-$f.yaml" 10 10; done
done
for r in $(seq 1 "$big_runs"); do
  for f in on off; do
    fly "n$big" sim "$f" "$r" "$work/big-$f.yaml" "$big_n" "$big_p"
    fly "n$big" dds "$f" "$r" "$work/big-$f.yaml" "$big_n" "$big_p"
  done
done

awk -F '\t' 'NR > 1 { k = $1 "\t" $2; v[k, $3, ++c[k, $3]] = $9; keys[k] = 1; n[k] = $5 }
  function median(k, f,   m, i, j, t, a) {
    m = c[k, f]; if (m == 0) return -1
    for (i = 1; i <= m; i++) a[i] = v[k, f, i]
    for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    return m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2 }
  END {
    printf "%-14s %-6s %6s %14s %14s %8s\n", "case", "engine", "runs", "on us/tick", "off us/tick", "on/off"
    for (k in keys) {
      split(k, p, "\t"); on = median(k, "on"); of = median(k, "off")
      printf "%-14s %-6s %6d %14.1f %14.1f %8s\n", p[1], p[2], c[k, "on"], on, of, (on > 0 && of > 0) ? sprintf("%.3f", on / of) : "n/a"
    }
  }' "$tsv" | sort | tee "$out/safety.txt"
echo "(us/tick: median over the runs; dds: lock-step, comms radio, $(nproc) cores, $(date +%F))" | tee -a "$out/safety.txt"
