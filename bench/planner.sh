#!/usr/bin/env bash
# Planner benchmark (issue 9): swarm-planner --plan-only on generated threat fields of growing
# size, the fast (cut-off + certified) mode against the exact mode (--exact) in one run.
#   bench/planner.sh [--sizes "1000 10000 100000"] [--exact-max 10000] [--runs R] [--seed S]
#                    [--build-dir DIR] [--out DIR]
# Builds nothing. Per size: one field (a jittered 60 m lattice, radii 8-15 m, start and target at
# opposite corners, written by the small generator below), then R runs of each mode. Reports the
# median whole-process wall time (a monotonic clock around the child), the median times
# swarm-planner itself gives for loading the scenario and for planning (--timing: wall and CPU),
# and whether the routes are the same (waypoints and cost identical). The exact mode is O(edges x threats): above --exact-max threats
# it is not run (100000 threats would take minutes) and the table says so.
# Writes OUT/planner.tsv, OUT/planner.txt (the table) and the fields and routes under OUT/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

usage() {
  cat <<USAGE
usage: bench/planner.sh [options]
  --sizes "N1 N2 ..."  threat counts (default "1000 10000 100000")
  --exact-max N        largest field also planned with --exact (default 10000; 0: never)
  --runs R             runs per mode and size, the median is reported (default 5)
  --seed S             seed of the field generator (default 1)
  --build-dir DIR      build tree with bin/swarm-planner (default build; not built here)
  --out DIR            results folder (default bench/results/planner-DATE)
USAGE
}
die() { echo "planner.sh: error: $*" >&2; exit 2; }
need() { if [ "$3" -lt 2 ] || [[ "$4" == --* ]]; then echo "planner.sh: error: $1 needs $2" >&2; usage >&2; exit 2; fi; }

sizes="1000 10000 100000" exact_max=10000 runs=5 seed=1 build="$root/build" out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) need "$1" "a list of sizes" $# "${2-}"; sizes=$2; shift 2 ;;
    --exact-max) need "$1" "a number" $# "${2-}"; exact_max=$2; shift 2 ;;
    --runs) need "$1" "a number" $# "${2-}"; runs=$2; shift 2 ;;
    --seed) need "$1" "a number" $# "${2-}"; seed=$2; shift 2 ;;
    --build-dir) need "$1" "a folder" $# "${2-}"; build=$2; shift 2 ;;
    --out) need "$1" "a folder" $# "${2-}"; out=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "planner.sh: error: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
read -r -a size_list <<<"$sizes"
for n in "${size_list[@]}"; do [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "--sizes: '$n' is not a positive number"; done
[[ "$exact_max" =~ ^[0-9]+$ ]] || die "--exact-max must be a non-negative number, got '$exact_max'"
[[ "$runs" =~ ^[1-9][0-9]*$ ]] || die "--runs must be a positive number, got '$runs'"
[[ "$seed" =~ ^[0-9]+$ ]] || die "--seed must be a non-negative number, got '$seed'"
planner="$build/bin/swarm-planner"
[ -x "$planner" ] || die "no $planner: build swarm-planner first (cmake --build $build --target swarm-planner)"
command -v python3 >/dev/null || die "python3 is needed for the field generator and the medians"
[ -n "$out" ] || out="$root/bench/results/planner-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$out"

# The field generator: n threats on a jittered lattice (spacing 60 m, jitter +-15 m, radius 8-15 m,
# so discs never overlap), cells drawn at random without repetition, one UAV at (-60, -60), the
# target beyond the opposite corner.
gen_field() { # n seed file
  python3 - "$1" "$2" "$3" <<'PY'
import math, random, sys
n, seed, path = int(sys.argv[1]), int(sys.argv[2]), sys.argv[3]
rng = random.Random(seed)
side = math.ceil(math.sqrt(n)); a = 60.0
cells = [(i, j) for i in range(side) for j in range(side)]
rng.shuffle(cells)
out = ["# bench/planner.sh field: %d threats, seed %d" % (n, seed), "name: field-n%d-s%d" % (n, seed),
       "world: {dt: 0.05, duration: 600, collision_radius: 1, target_radius: 15}", "threats:"]
for i, j in sorted(cells[:n]):
    out.append("  - [%.2f, %.2f, %.1f]" % (i * a + rng.uniform(-15, 15), j * a + rng.uniform(-15, 15), rng.uniform(8, 15)))
out += ["target: [%.1f, %.1f]" % (side * a + 40, side * a + 40), "uavs: [[-60, -60]]"]
open(path, "w").write("\n".join(out) + "\n")
PY
}

# R runs of one mode: the median whole-process wall time (a monotonic clock around the child, from
# fork to reaping) and the medians of what the planner itself reports (--timing); keeps the route.
runs_of() { # field route-file runs mode-args...
  python3 - "$planner" "$@" <<'PY'
import re, statistics, subprocess, sys, time
planner, field, route, runs, extra = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), sys.argv[5:]
cmd = [planner, "--plan-only", "--scenario", field, "--cost", "paper", "--timing"] + extra
cols = [[] for _ in range(5)]
for _ in range(runs):
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    wall = (time.perf_counter() - t0) * 1000.0
    if p.returncode != 0:
        sys.exit("planner.sh: error: swarm-planner failed on %s: %s" % (field, p.stderr.strip()))
    m = re.search(r"load ([0-9.e+-]+) ms \(cpu ([0-9.e+-]+) ms\), plan ([0-9.e+-]+) ms \(cpu ([0-9.e+-]+) ms\)", p.stderr)
    for c, v in zip(cols, [wall] + [float(x) for x in m.groups()]):
        c.append(v)
    open(route, "w").write(p.stdout)
print(*("%.1f" % statistics.median(c) for c in cols))
PY
}

same_route() { # a.json b.json
  python3 - "$1" "$2" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
print("yes" if a["waypoints"] == b["waypoints"] and a["cost"] == b["cost"] else "NO")
PY
}

tsv="$out/planner.tsv"
printf 'threats\tmode\twall_ms\tload_ms\tload_cpu_ms\tplan_ms\tplan_cpu_ms\tedges\texact_edges\tcandidates\tsummed_per_edge\tlength_m\tsame_as_exact\n' >"$tsv"
for n in "${size_list[@]}"; do
  field="$out/field-$n.yaml"
  gen_field "$n" "$seed" "$field"
  for mode in fast exact; do
    args=()
    if [ "$mode" = exact ]; then
      if [ "$n" -gt "$exact_max" ]; then
        printf '%s\texact\tskipped (> --exact-max %s)\n' "$n" "$exact_max" >>"$tsv"
        continue
      fi
      args=(--exact)
    fi
    route="$out/route-$n-$mode.json"
    read -r wall load lcpu plan pcpu < <(runs_of "$field" "$route" "$runs" "${args[@]}")
    stats=$(python3 -c 'import json,sys; j=json.load(open(sys.argv[1])); s=j["search"]; print(s["edges"], s["exact_edges"], s["candidate_edges"], "%.0f" % s["summed_per_edge"], "%.1f" % j["length"])' "$route")
    same="-"
    if [ "$mode" = exact ]; then
      same=$(same_route "$out/route-$n-fast.json" "$route")
    fi
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "$n" "$mode" "$wall" "$load" "$lcpu" "$plan" "$pcpu" \
      "$(tr ' ' '\t' <<<"$stats")" "$same" >>"$tsv"
  done
done
{
  echo "bench/planner.sh $(date -u +%Y-%m-%d), $(nproc) cores, $runs runs per mode (medians), seed $seed"
  column -t -s $'\t' "$tsv"
} | tee "$out/planner.txt"
