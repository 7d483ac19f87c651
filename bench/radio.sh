#!/usr/bin/env bash
# Radio experiments (issue 14): generated fields flown with a disc radio of growing packet loss and
# latency, and the table of docs/method.md "The radio": per swarm size, loss and latency, the share
# of missions that succeeded (every UAV arrived, no threat entry, no collision), the smallest
# separation over every run, and the median arrival time of the last UAV.
#   bench/radio.sh [--uavs 30,100] [--seeds 101..110] [--losses "0 0.1 0.3 0.5"] [--latencies "0 1 3"]
#                  [--range R] [--engine sim|dds] [--build-dir DIR] [--out DIR]
# Each cell is one scripts/campaign.sh run (--radio disc:range=R,loss=P,latency=L); the in-process
# engine (swarm-sim) flies what the processes fly in lock-step, byte for byte (the integration
# test "a lossy, late radio" checks it), so the default is sim. Builds nothing.
# Writes OUT/radio.tsv and OUT/radio.md (the table); exit 0 whatever the outcomes.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() {
  cat <<USAGE
usage: bench/radio.sh [--uavs 30,100] [--seeds A..B] [--losses "P ..."] [--latencies "L ..."] [--range R]
                      [--engine sim|dds] [--build-dir DIR] [--out DIR]
USAGE
}
die() { echo "radio.sh: error: $*" >&2; exit 2; }
uavs=30,100 seeds=101..110 losses="0 0.1 0.3 0.5" latencies="0 1 3" range=40 engine=sim build="$root/build" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --uavs) [ $# -ge 2 ] || die "--uavs needs a list"; uavs=$2; shift 2 ;;
    --seeds) [ $# -ge 2 ] || die "--seeds needs A..B"; seeds=$2; shift 2 ;;
    --losses) [ $# -ge 2 ] || die "--losses needs a list"; losses=$2; shift 2 ;;
    --latencies) [ $# -ge 2 ] || die "--latencies needs a list"; latencies=$2; shift 2 ;;
    --range) [ $# -ge 2 ] || die "--range needs metres"; range=$2; shift 2 ;;
    --engine) [ $# -ge 2 ] || die "--engine needs sim or dds"; engine=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done
[ -x "$build/bin/swarm-sim" ] || die "no $build/bin/swarm-sim: build first"
command -v python3 >/dev/null || die "python3 is needed for the table"
out=${out:-$root/bench/results/radio-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
for p in $losses; do
  for l in $latencies; do
    cell="$out/loss$p-lat$l"
    echo "radio: loss $p, latency $l ticks, range $range m: $cell"
    bash "$root/scripts/campaign.sh" --seeds "$seeds" --uavs "$uavs" --engine "$engine" --no-build --build-dir "$build" \
      --radio "disc:range=$range,loss=$p,latency=$l" --out "$cell" >"$cell.log" 2>&1 || true
  done
done
python3 - "$out" "$range" <<'PY'
import glob, json, os, statistics, sys
out, rng = sys.argv[1], sys.argv[2]
rows = {}
for rep in sorted(glob.glob(os.path.join(out, "loss*-lat*", "n*-s*", "report.json"))):
    cell = os.path.basename(os.path.dirname(os.path.dirname(rep)))
    run = os.path.basename(os.path.dirname(rep))
    loss = float(cell.split("-")[0][4:]); lat = int(cell.split("-")[1][3:])
    n = int(run.split("-")[0][1:])
    r = json.load(open(rep))
    rows.setdefault((n, loss, lat), []).append(r)
with open(os.path.join(out, "radio.tsv"), "w") as tsv, open(os.path.join(out, "radio.md"), "w") as md:
    tsv.write("uavs\tloss\tlatency_ticks\truns\tsucceeded\tmin_separation_m\tmedian_arrival_s\tmeasured_loss\tthreat_entries\tcollisions\n")
    md.write("| UAVs | loss | latency [ticks] | succeeded | min separation [m] | median mission time [s] | measured loss | threat entries | collisions |\n")
    md.write("|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n")
    for (n, loss, lat) in sorted(rows):
        rs = rows[(n, loss, lat)]
        ok = sum(1 for r in rs if r["success"])
        seps = [r["min_separation"] for r in rs if r["min_separation"] is not None]
        times = [r["mission_time_s"] for r in rs]
        tried = sum(r["radio"]["offered"] or 0 for r in rs); lost = sum(r["radio"]["lost"] or 0 for r in rs)
        ent = sum(r["threat_entries_total"] for r in rs); col = sum(r["collisions"] for r in rs)
        ml = lost / tried if tried else 0.0
        tsv.write(f"{n}\t{loss}\t{lat}\t{len(rs)}\t{ok}\t{min(seps):.2f}\t{statistics.median(times):.2f}\t{ml:.4f}\t{ent}\t{col}\n")
        md.write(f"| {n} | {loss:.0%} | {lat} | {ok}/{len(rs)} ({100.0 * ok / len(rs):.0f} %) | {min(seps):.2f} | "
                 f"{statistics.median(times):.2f} | {ml:.1%} | {ent} | {col} |\n")
print(open(os.path.join(out, "radio.md")).read())
print(f"radio: disc radio of range {rng} m; {out}/radio.tsv, {out}/radio.md")
PY
