#!/usr/bin/env bash
# The safety filter's wide campaign (issue 24): generated fields that no tuning used, flown with
# the filter on and, on the same fields, off (behavior.safety: false), and the table of
# docs/campaign.md "The safety filter on and off". Each row is one scripts/campaign.sh run
# (--engine sim: the cores in one process, byte for byte the processes' lock-step flight), once
# with --safety on and once with --safety off:
#   threats 10 and 15, pop-ups 0..3, 10 and 30 UAVs on seeds FIRST.. (--per-cell of them), 100
#   UAVs on the first --wide-cell of them;
#   moving threats (--moving 2 with 0 and 2 pop-ups, --moving 3 with 1), 10 threats, the same sizes;
#   a denser field (--density 1.5, 2 pop-ups) at 30 and 100 UAVs;
#   300 UAVs with 10 threats and 2 pop-ups, and with 15 threats and 3 pop-ups (--big-cell seeds).
#   The defaults make 1000 scenarios a side (a 100-UAV field costs about 20 of 10 UAVs).
#   bench/safety_campaign.sh [--first 20001] [--per-cell 40] [--wide-cell 6] [--big-cell 4] [--jobs 2]
#                            [--build-dir DIR] [--out DIR] [--only GROUP]
# Success is what campaign.sh counts: every UAV arrived, no threat entry, no collision by the
# continuous check. Per row also: lowest clearance and separation, the filter's ticks and
# relaxations (report.json safety_filter). Keeps each run's report.json and scenario.yaml; the
# trajectories and pictures are deleted once a row is counted (a 300-UAV run writes 90 MB).
# Writes OUT/safety-campaign.tsv and OUT/safety-campaign.md; exit 0 whatever the outcomes, 2 on
# bad options.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() {
  sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'
}
die() { echo "safety_campaign.sh: error: $*" >&2; exit 2; }
first=20001 per_cell=40 wide_cell=6 big_cell=4 jobs=2 build="$root/build" out="" only=""
while [ $# -gt 0 ]; do
  case $1 in
    --first) [ $# -ge 2 ] || die "--first needs a seed"; first=$2; shift 2 ;;
    --per-cell) [ $# -ge 2 ] || die "--per-cell needs a count"; per_cell=$2; shift 2 ;;
    --big-cell) [ $# -ge 2 ] || die "--big-cell needs a count"; big_cell=$2; shift 2 ;;
    --wide-cell) [ $# -ge 2 ] || die "--wide-cell needs a count"; wide_cell=$2; shift 2 ;;
    --jobs) [ $# -ge 2 ] || die "--jobs needs a count"; jobs=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    --only) [ $# -ge 2 ] || die "--only needs a group name"; only=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) die "unknown argument '$1'" ;;
  esac
done
for v in first per_cell wide_cell big_cell jobs; do
  [[ "${!v}" =~ ^[0-9]+$ ]] || die "--${v//_/-} must be a whole number, got '${!v}'"
done
[ "$per_cell" -ge 1 ] && [ "$jobs" -ge 1 ] || die "--per-cell and --jobs must be at least 1"
[ -x "$build/bin/swarm-sim" ] || die "$build/bin/swarm-sim is missing (build the tree first: this script does not build)"
[ -n "$out" ] || out="$root/bench/results/safety-campaign-$(date +%F)"
mkdir -p "$out"
out=$(cd "$out" && pwd)
tsv="$out/safety-campaign.tsv"
echo -e "group\tthreats\tpopups\tmoving\tdensity\tuavs\tseeds\tfilter\truns\tsucceeded\tentries\tcollisions\tlowest_clearance_m\tlowest_separation_m\tfilter_ticks\trelaxed_ticks\trelaxed_threat_ticks\tfailed" >"$tsv"

# row GROUP UAVS SEEDS THREATS POPUPS MOVING DENSITY: one campaign each way, one TSV line each.
row() {
  local group=$1 uavs=$2 seeds=$3 threats=$4 popups=$5 moving=$6 density=$7
  [ -z "$only" ] || [ "$only" = "$group" ] || return 0
  local field=(--popups "$popups" --moving "$moving")
  if [ "$density" != - ]; then field+=(--density "$density"); else field+=(--threats "$threats"); fi
  local safety
  for safety in on off; do
    local dir="$out/$group/n${uavs//,/-}-m${density/-/$threats}-p$popups-k$moving-$safety"
    mkdir -p "$out/$group"
    echo "safety_campaign: $group: UAVs $uavs, seeds $seeds, $([ "$density" = - ] && echo "$threats threats" || echo "density $density/ha"), pop-ups $popups, moving $moving, filter $safety"
    "$root/scripts/campaign.sh" --seeds "$seeds" --uavs "$uavs" "${field[@]}" --engine sim --jobs "$jobs" \
      --safety "$safety" --no-build --build-dir "$build" --out "$dir" >"$dir.log" 2>&1 || true
    python3 - "$dir" "$group" "$threats" "$popups" "$moving" "$density" "$uavs" "$seeds" "$safety" >>"$tsv" <<'EOF'
import json, os, sys
d, group, threats, popups, moving, density, uavs, seeds, safety = sys.argv[1:]
runs = json.load(open(os.path.join(d, "campaign.json")))["runs"] if os.path.exists(os.path.join(d, "campaign.json")) else []
ok = ent = col = ft = rt = rtt = 0
clear = sep = float("inf")
failed = []
for r in runs:
    ok += 1 if r.get("success") else 0
    ent += r.get("entries") or 0
    col += r.get("collisions") or 0
    if r.get("min_threat_clearance") is not None: clear = min(clear, r["min_threat_clearance"])
    if r.get("min_separation") is not None: sep = min(sep, r["min_separation"])
    if not r.get("success"):
        failed.append(os.path.basename(r["run"]) + ":" + (r.get("reason") or "e%d c%d" % (r.get("entries") or 0, r.get("collisions") or 0)).replace("\t", " "))
    rep = os.path.join(r["run"], "report.json")
    if os.path.exists(rep):
        sf = json.load(open(rep)).get("safety_filter") or {}
        ft += sf.get("ticks_changed", 0); rt += sf.get("ticks_relaxed", 0); rtt += sf.get("ticks_relaxed_threats", 0)
f = lambda v: "%.2f" % v if v != float("inf") else "n/a"
print("\t".join([group, threats, popups, moving, density, uavs, seeds, safety, str(len(runs)), str(ok), str(ent), str(col),
                 f(clear), f(sep), str(ft), str(rt), str(rtt), " ".join(failed) or "-"]))
EOF
    tail -1 "$tsv" | awk -F '\t' '{ printf "safety_campaign:   %s/%s succeeded, %s entries, %s collisions, lowest clearance %s m, separation %s m\n", $10, $9, $11, $12, $13, $14 }'
    find "$dir" -name trajectories.csv -o -name '*.svg' -o -name report.html | xargs -r rm -f
  done
}

last=$((first + per_cell - 1))
wide_last=$((first + wide_cell - 1))
big_last=$((first + big_cell - 1))
# cell GROUP THREATS POPUPS MOVING DENSITY: the small swarms on --per-cell seeds, 100 UAVs on
# --wide-cell of the same seeds.
cell() {
  row "$1" 10,30 "$first..$last" "$2" "$3" "$4" "$5"
  [ "$wide_cell" -eq 0 ] || row "$1" 100 "$first..$wide_last" "$2" "$3" "$4" "$5"
}
for threats in 10 15; do
  for popups in 0 1 2 3; do
    cell "threats$threats" "$threats" "$popups" 0 -
  done
done
cell moving 10 0 2 -
cell moving 10 2 2 -
cell moving 10 1 3 -
row dense 30 "$first..$last" - 2 0 1.5
[ "$wide_cell" -eq 0 ] || row dense 100 "$first..$wide_last" - 2 0 1.5
if [ "$big_cell" -gt 0 ]; then
  row big 300 "$first..$big_last" 10 2 0 -
  row big 300 "$first..$big_last" 15 3 0 -
fi

python3 - "$tsv" >"$out/safety-campaign.md" <<'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1]), delimiter="\t"))
print("| field | pop-ups | moving | UAVs | seeds | filter | succeeded | entries | collisions | lowest clearance [m] | lowest separation [m] | filter ticks (relaxed) |")
print("|---|---:|---:|---|---|---|---:|---:|---:|---:|---:|---:|")
tot = {"on": [0, 0], "off": [0, 0]}
for r in rows:
    field = ("density %s/ha" % r["density"]) if r["density"] != "-" else "%s threats" % r["threats"]
    ticks = "%s (%s)" % (r["filter_ticks"], r["relaxed_ticks"]) if r["filter"] == "on" else "–"
    print("| %s | %s | %s | %s | %s | %s | %s/%s | %s | %s | %s | %s | %s |" % (field, r["popups"], r["moving"], r["uavs"].replace(",", ", "),
          r["seeds"], r["filter"], r["succeeded"], r["runs"], r["entries"], r["collisions"],
          r["lowest_clearance_m"].replace("-", "−"), r["lowest_separation_m"], ticks))
    tot[r["filter"]][0] += int(r["succeeded"]); tot[r["filter"]][1] += int(r["runs"])
print()
for k in ("on", "off"):
    print("filter %s: %d of %d scenarios succeeded" % (k, tot[k][0], tot[k][1]))
for r in rows:
    if r["failed"] != "-":
        print("- %s, filter %s: %s" % (r["group"], r["filter"], r["failed"]))
EOF
cat "$out/safety-campaign.md"
