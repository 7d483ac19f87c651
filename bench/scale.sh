#!/usr/bin/env bash
# Scale benchmark (issue 8): flies generated scenarios of growing size over DDS and measures what a
# tick costs as the swarm grows, beside Cyclone's own ddsperf round trip measured in the same run.
#   bench/scale.sh [--sizes "10 30 100 300"] [--big 1000x10] [--seed S] [--build-dir DIR] [--out DIR]
#                  [--mode lockstep] [--realtime-at 100] [--time-limit S] [--start-timeout S]
#                  [--comms "radio direct"] [--direct-max N]
# Per run: wall time per simulated second, µs per tick, CPU per tick (user+sys of everything
# run_swarm.sh started), peak RSS of the agent and world processes, samples delivered per tick,
# the outcome, and tick / DDS round trip; in realtime mode also the ticks the clock slipped; the
# UDP datagrams delivered per process per tick during the flight (nstat UdpInDatagrams from the
# world's "starting" to its verdict, over the agent processes + world + planner) and the start-up
# time (world up to "starting"). Each size is flown in each comms mode of --comms (radio: the world
# is the radio; direct: the agents read each other's states), direct only up to --direct-max UAVs.
# Writes OUT/scale.tsv, OUT/scale.svg (log-log µs per tick against N), OUT/scale.txt (the table)
# and OUT/runs/<run>/ (scenario, report.json, logs, RSS samples; no trajectories).
# SCALE_LEGACY=1: for trees whose run_swarm.sh has no --time-limit / --agents-per-process yet;
# drops both flags and skips the --big run.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=../scripts/lib.sh
source "$root/scripts/lib.sh"

usage() {
  cat <<USAGE
usage: bench/scale.sh [options]
  --sizes "N1 N2 ..."   swarm sizes, one process per UAV (default "10 30 100 300")
  --big NxP             also fly N UAVs in P agent processes (default 1000x10; 'none' skips it)
  --seed S              scenario seed of swarm-scenario (default 1); 10 threats
  --build-dir DIR       build tree with bin/ (default build; not built here)
  --out DIR             results folder (default bench/results/scale-DATE)
  --mode MODE           clock of the size runs: lockstep or realtime (default lockstep)
  --realtime-at N       also fly N UAVs in realtime mode and count clock slips (default 100; 0 skips)
  --time-limit S        wall seconds after which the world ends a run (default 900)
  --start-timeout S     seconds the world waits for its agents (default 30 + processes / 2)
  --comms "M ..."       comms modes to fly each size in: radio, direct (default "radio direct")
  --direct-max N        fly comms direct only up to N UAVs (default 100: beyond, it does not finish)
Env: SCALE_LEGACY=1 for a run_swarm.sh without --time-limit/--agents-per-process (skips --big).
USAGE
}
die() { echo "scale.sh: error: $*" >&2; exit 2; }
need() { if [ "$3" -lt 2 ] || [[ "$4" == --* ]]; then echo "scale.sh: error: $1 needs $2" >&2; usage >&2; exit 2; fi; }

sizes="10 30 100 300" big=1000x10 seed=1 build="$root/build" out="" mode=lockstep rt_at=100
time_limit=900 start_timeout=auto comms_list="radio direct" direct_max=100
while [ $# -gt 0 ]; do
  case "$1" in
    --sizes) need "$1" "a list of sizes" $# "${2-}"; sizes=$2; shift 2 ;;
    --big) need "$1" "NxP or none" $# "${2-}"; big=$2; shift 2 ;;
    --seed) need "$1" "a number" $# "${2-}"; seed=$2; shift 2 ;;
    --build-dir) need "$1" "a folder" $# "${2-}"; build=$2; shift 2 ;;
    --out) need "$1" "a folder" $# "${2-}"; out=$2; shift 2 ;;
    --mode) need "$1" "lockstep or realtime" $# "${2-}"; mode=$2; shift 2 ;;
    --realtime-at) need "$1" "a size or 0" $# "${2-}"; rt_at=$2; shift 2 ;;
    --time-limit) need "$1" "seconds" $# "${2-}"; time_limit=$2; shift 2 ;;
    --start-timeout) need "$1" "seconds" $# "${2-}"; start_timeout=$2; shift 2 ;;
    --comms) need "$1" "a list of comms modes" $# "${2-}"; comms_list=$2; shift 2 ;;
    --direct-max) need "$1" "a size" $# "${2-}"; direct_max=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) echo "scale.sh: error: unknown argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done
read -r -a size_list <<<"$sizes"
for n in "${size_list[@]}"; do [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "--sizes: '$n' is not a positive number"; done
case "$big" in none|"") big_n=0 big_p=0 ;;
  *) [[ "$big" =~ ^([1-9][0-9]*)x([1-9][0-9]*)$ ]] || die "--big must be NxP (e.g. 1000x10) or none, got '$big'"
     big_n=${BASH_REMATCH[1]} big_p=${BASH_REMATCH[2]}
     [ "$big_p" -le "$big_n" ] || die "--big $big: more processes than UAVs" ;;
esac
[[ "$seed" =~ ^[0-9]+$ ]] || die "--seed must be a non-negative number, got '$seed'"
case "$mode" in lockstep|realtime) ;; *) die "--mode must be lockstep or realtime, got '$mode'" ;; esac
[ "$rt_at" = none ] && rt_at=0
for c in $comms_list; do case "$c" in radio|direct) ;; *) die "--comms: '$c' is not radio or direct" ;; esac; done
[[ "$direct_max" =~ ^[0-9]+$ ]] || die "--direct-max must be a size, got '$direct_max'"
command -v nstat >/dev/null || die "nstat is missing (package iproute2)"
[[ "$rt_at" =~ ^[0-9]+$ ]] || die "--realtime-at must be a size or 0, got '$rt_at'"
[[ "$time_limit" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--time-limit must be seconds, got '$time_limit'"
[[ "$start_timeout" == auto || "$start_timeout" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--start-timeout must be seconds, got '$start_timeout'"
[ ${#size_list[@]} -gt 0 ] || [ "$big_n" -gt 0 ] || [ "$rt_at" -gt 0 ] || die "nothing to run"

bin="$build/bin"
for b in swarm-scenario swarm-world swarm-planner swarm-agent; do
  [ -x "$bin/$b" ] || die "$bin/$b is missing (build the tree first: this script does not build)"
done
command -v ddsperf >/dev/null || die "ddsperf is missing (package cyclonedds-tools)"
command -v pgrep >/dev/null || die "pgrep is missing (package procps)"
legacy=${SCALE_LEGACY:-0}
if [ "$legacy" = 1 ]; then
  if [ "$big_n" -gt 0 ]; then echo "scale.sh: SCALE_LEGACY=1: no --agents-per-process, skipping --big $big" >&2; fi
  big_n=0
else
  run_help=$("$root/scripts/run_swarm.sh" --help 2>&1 || true)
  [[ "$run_help" == *--time-limit* && "$run_help" == *--agents-per-process* ]] ||
    die "scripts/run_swarm.sh has no --time-limit/--agents-per-process (older tree? then set SCALE_LEGACY=1)"
fi
gnu_time=0
if [ -x /usr/bin/time ] && /usr/bin/time -f '%e' -o /dev/null true 2>/dev/null; then gnu_time=1; fi

[ -n "$out" ] || out="$root/bench/results/scale-$(date +%F)"
mkdir -p "$out/runs"
out=$(cd "$out" && pwd)
domain=""
swarmnet_lease_domain domain
export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
work=$(mktemp -d "${TMPDIR:-/tmp}/swarmnet-scale.XXXXXX")
sampler=""
cleanup() {
  if [ -n "$sampler" ]; then kill "$sampler" 2>/dev/null || true; wait "$sampler" 2>/dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
trap 'echo "scale.sh: interrupted" >&2; exit 130' INT TERM

# json_number / json_bool / json_string FILE KEY: a top-level value of the pretty-printed report.
json_number() { sed -n "s/^  \"$2\": \([-0-9.eE+]*\),\{0,1\}$/\1/p" "$1" | head -1; }
json_bool() { sed -n "s/^  \"$2\": \(true\|false\),\{0,1\}$/\1/p" "$1" | head -1; }
json_string() { sed -n "s/^  \"$2\": \"\(.*\)\",\{0,1\}$/\1/p" "$1" | head -1; }

# sample_rss FILE STOPFILE: until STOPFILE exists, appends "sample name pid VmRSS VmHWM" (kB) of
# every swarm-agent and swarm-world of this run's domain, 4 times a second at first, then once.
sample_rss() {
  local i=0 pids
  while [ ! -e "$2" ]; do
    pids=$(pgrep -f -- "swarm-(agent|world)[^ /]* .*--domain $domain( |\$)" || true)
    if [ -n "$pids" ]; then
      # shellcheck disable=SC2046,SC2086 # one word per pid
      { cat $(printf '/proc/%s/status ' $pids) 2>/dev/null || true; } |
        awk -v s="$i" '/^Name:/ { n = $2 } /^Pid:/ { p = $2 } /^VmHWM:/ { h = $2 } /^VmRSS:/ { print s, n, p, $2, h }' >>"$1"
    fi
    i=$((i + 1))
    if [ "$i" -lt 20 ]; then sleep 0.25; else sleep 1; fi
  done
}

# timed TIMEFILE CMD...: runs CMD; TIMEFILE gets "wall user sys" of CMD and all its waited-for
# descendants. Returns CMD's exit code.
timed() {
  local tf=$1; shift
  if [ "$gnu_time" = 1 ]; then
    local rc=0
    /usr/bin/time -f '%e %U %S' -o "$tf.raw" "$@" || rc=$?
    tail -1 "$tf.raw" >"$tf"   # GNU time puts "Command exited with non-zero status" first
    return "$rc"
  fi
  local t0 t1
  t0=$(date +%s.%N)
  ( set +e; "$@"; rc=$?
    times >"$tf.times"   # not in a pipe: there it would be a new subshell's, with no children
    sed -n 2p "$tf.times" | awk '{ for (i = 1; i <= 2; i++) { split($i, a, "m"); sub("s", "", a[2]); v[i] = a[1] * 60 + a[2] } print v[1], v[2] }' >"$tf.cpu"
    exit "$rc" )
  local rc=$?
  t1=$(date +%s.%N)
  echo "$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') $(cat "$tf.cpu")" >"$tf"
  return "$rc"
}

tsv="$out/scale.tsv"
cols="label kind mode comms uavs agents_per_proc agent_procs ticks dt mission_time_s wall_time_s wall_per_sim_s us_per_tick cpu_s cpu_s_per_tick run_wall_s agent_rss_median_mib agent_rss_max_mib world_rss_mib samples_per_tick samples_per_agent_tick rtt_us tick_per_rtt success collisions threat_entries_total end_reason slips slip_fraction slip_s ticks_lost ticks_lost_fraction udp_in_per_proc_tick start_s rc"
echo "$cols" | tr ' ' '\t' >"$tsv"
failed=()

# --- Cyclone's own round trip on the same loopback, same domain (as bench/lockstep_vs_ddsperf.sh).
echo "bench: ddsperf ping/pong on loopback, 5 s (domain $domain)"
rtt_us=$(swarmnet_ddsperf_rtt "$domain" "$work")
cp "$work/ping.log" "$out/ddsperf-ping.log"
if [ -z "$rtt_us" ]; then echo "bench: no ddsperf round trip measured; tick/RTT will be n/a" >&2; cat "$work/ping.log" >&2; rtt_us=n/a
else echo "bench: ddsperf round trip $rtt_us us"; fi

# udp_watch WORLDLOG OUTFILE: nstat's UdpInDatagrams from the world's "starting" to its verdict
# (the flight alone: discovery and shutdown are not ticks), written as one number to OUTFILE.
udp_watch() {
  local log=$1 res=$2
  until grep -q "agents are up\|start timeout" "$log" 2>/dev/null; do [ -e "$res.stop" ] && return 0; sleep 0.1; done
  nstat -n >/dev/null 2>&1
  until grep -q "mission SUCCEEDED\|mission FAILED" "$log" 2>/dev/null; do [ -e "$res.stop" ] && break; sleep 0.1; done
  nstat 2>/dev/null | awk '$1 == "UdpInDatagrams" { print $2 }' >"$res"
}

# run_one LABEL KIND N MODE AGENTS_PER_PROCESS COMMS: flies one scenario and appends its row to the TSV.
run_one() {
  local label=$1 kind=$2 n=$3 rmode=$4 apk=$5 comms=${6:-radio}
  local scen="$work/scenario-n$n.yaml" rd="$work/$label" keep="$out/runs/$label"
  if [ ! -f "$scen" ]; then
    "$bin/swarm-scenario" --seed "$seed" --uavs "$n" --threats 10 --out "$scen" >"$work/gen-n$n.log" 2>&1 ||
      { cat "$work/gen-n$n.log" >&2; die "swarm-scenario failed for $n UAVs"; }
  fi
  local dt procs st
  dt=$(sed -n 's/^ *dt: *\([0-9.eE+-]*\).*/\1/p' "$scen" | head -1)
  procs=$(( (n + apk - 1) / apk ))
  st=$start_timeout
  [ "$st" = auto ] && st=$((30 + procs / 2))
  local args=("$scen" --out "$rd" --build-dir "$build" --no-build --log-level info --mode "$rmode"
              --domain "$domain" --start-timeout "$st" --comms "$comms")
  if [ "$legacy" != 1 ]; then
    args+=(--time-limit "$time_limit")
    [ "$apk" -gt 1 ] && args+=(--agents-per-process "$apk")
  fi
  echo "bench: $label: $n UAVs in $procs agent processes, $rmode, seed $seed"
  rm -rf "$keep"; mkdir -p "$keep"
  local rss="$keep/rss-samples.txt" stop="$work/$label.stop" rc=0
  : >"$rss"
  sample_rss "$rss" "$stop" &
  sampler=$!
  rm -f "$work/$label.udp" "$work/$label.udp.stop"; mkdir -p "$rd/logs"; : >"$rd/logs/world.log"
  udp_watch "$rd/logs/world.log" "$work/$label.udp" &
  local watcher=$!
  timed "$work/$label.time" "$root/scripts/run_swarm.sh" "${args[@]}" >"$keep/run_swarm.log" 2>&1 || rc=$?
  touch "$stop" "$work/$label.udp.stop"; wait "$sampler" 2>/dev/null || true; sampler=""; wait "$watcher" 2>/dev/null || true
  local udp start_s
  udp=$(cat "$work/$label.udp" 2>/dev/null || echo n/a); [ -n "$udp" ] || udp=n/a
  # Start-up: the world's first log line to its "starting" (every agent up with the route).
  start_s=$(awk 'function sec(l) { return substr(l, 2, 2) * 3600 + substr(l, 5, 2) * 60 + substr(l, 8, 6) }
                 NR == 1 { t0 = sec($0) } /agents are up|start timeout/ { t = sec($0) - t0; if (t < 0) t += 86400; printf "%.1f", t; exit }' \
            "$rd/logs/world.log" 2>/dev/null || true)
  [ -n "$start_s" ] || start_s=n/a
  cp "$scen" "$keep/scenario.yaml"
  [ -d "$rd/logs" ] && cp -r "$rd/logs" "$keep/"
  if [ ! -f "$rd/report.json" ]; then
    echo "bench: $label: NO report.json (run_swarm.sh exit $rc); last lines of $keep/run_swarm.log:" >&2
    tail -15 "$keep/run_swarm.log" | sed 's/^/    /' >&2
    failed+=("$label")
    return 0
  fi
  cp "$rd/report.json" "$keep/"
  local rep="$rd/report.json" wall sim succ coll entries reason cpu
  wall=$(json_number "$rep" wall_time_s); sim=$(json_number "$rep" mission_time_s)
  succ=$(json_bool "$rep" success); coll=$(json_number "$rep" collisions)
  entries=$(json_number "$rep" threat_entries_total); reason=$(json_string "$rep" end_reason)
  cpu=$(cat "$work/$label.time")
  # Peak RSS per process (its largest VmHWM seen), then median and max over the agent processes.
  local agents world_kb
  agents=$(awk '$2 ~ /^swarm-agent/ { if ($5 > m[$3]) m[$3] = $5 } END { for (p in m) print m[p] }' "$rss" | sort -n |
           awk '{ v[NR] = $1 } END { if (NR == 0) print "n/a n/a 0"; else printf "%.1f %.1f %d\n", (NR % 2 ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2) / 1024, v[NR] / 1024, NR }')
  world_kb=$(awk '$2 ~ /^swarm-world/ && $5 > m { m = $5 } END { if (m > 0) printf "%.1f", m / 1024; else print "n/a" }' "$rss")
  # Samples taken: one line per agent, "... samples taken: peers P, world W, status S over T ticks".
  local logs=() samples
  shopt -s nullglob; logs=("$rd"/logs/agent*.log); shopt -u nullglob
  samples=n/a
  if [ ${#logs[@]} -gt 0 ]; then
    samples=$(awk 'index($0, "samples taken:") {
        s = substr($0, index($0, "samples taken:")); lines++
        split("peers world frames status", k, " ")
        for (i = 1; i <= 4; i++) if (match(s, k[i] "[^0-9,]*[0-9]+")) { v = substr(s, RSTART, RLENGTH); gsub(/[^0-9]/, "", v); sum += v }
      } END { if (lines > 0) print sum; else print "n/a" }' "${logs[@]}")
  fi
  # Realtime clock slips of the world: "realtime clock slipped 0.123 s behind ...".
  local slips
  slips=$(awk 'index($0, "realtime clock slipped") { n++; if (match($0, /slipped [0-9.]+/)) s += substr($0, RSTART + 8, RLENGTH - 8) }
               END { printf "%d %.3f\n", n, s }' "$rd/logs/world.log" 2>/dev/null || echo "0 0")
  awk -v label="$label" -v kind="$kind" -v mode="$rmode" -v comms="$comms" -v udp="$udp" -v start_s="$start_s" -v n="$n" -v apk="$apk" -v dt="$dt" -v sim="$sim" -v wall="$wall" \
      -v cpu="$cpu" -v agents="$agents" -v world="$world_kb" -v samples="$samples" -v rtt="$rtt_us" -v succ="$succ" \
      -v coll="$coll" -v entries="$entries" -v reason="$reason" -v slips="$slips" -v rc="$rc" 'BEGIN {
    OFS = "\t"; na = "n/a"
    split(cpu, c, " "); split(agents, a, " "); split(slips, sl, " ")
    ticks = (dt > 0) ? int(sim / dt + 0.5) : 0
    wps = (sim > 0) ? sprintf("%.4f", wall / sim) : na
    us = (ticks > 0) ? wall / ticks * 1e6 : -1
    cpus = c[2] + c[3]
    cpt = (ticks > 0) ? sprintf("%.6f", cpus / ticks) : na
    spt = (samples != na && ticks > 0) ? sprintf("%.1f", samples / ticks) : na
    spat = (samples != na && ticks > 0) ? sprintf("%.2f", samples / ticks / n) : na
    ratio = (rtt != na && rtt > 0 && us >= 0) ? sprintf("%.1f", us / rtt) : na
    slipf = (mode == "realtime" && ticks > 0) ? sprintf("%.5f", sl[1] / ticks) : na
    lost = (mode == "realtime" && dt > 0) ? sprintf("%.1f", sl[2] / dt) : na
    lostf = (mode == "realtime" && ticks > 0) ? sprintf("%.5f", sl[2] / dt / ticks) : na
    upt = (udp != na && ticks > 0 && a[3] > 0) ? sprintf("%.2f", udp / ticks / (a[3] + 2)) : na
    print label, kind, mode, comms, n, apk, (a[3] > 0 ? a[3] : na), ticks, dt, sprintf("%.3f", sim), sprintf("%.3f", wall), wps,
          (us >= 0 ? sprintf("%.1f", us) : na), sprintf("%.2f", cpus), cpt, c[1], a[1], a[2], world, spt, spat, rtt, ratio,
          succ, coll, entries, reason, (mode == "realtime" ? sl[1] : na), slipf, (mode == "realtime" ? sl[2] : na), lost, lostf, upt, start_s, rc
  }' >>"$tsv"
  tail -1 "$tsv" | awk -F '\t' 'NR == 1 { }
    { printf "bench: %s: %d ticks, %s us/tick, CPU %s s/tick, %s UDP in per process per tick, start-up %s s, %s (%s)\n",
             $1, $8, $13, $15, $(NF - 2), $(NF - 1), ($24 == "true" ? "success" : "FAILED"), $27 }'
}

for c in $comms_list; do
  for n in "${size_list[@]}"; do
    if [ "$c" = direct ] && [ "$n" -gt "$direct_max" ]; then echo "bench: n$n-$mode-direct skipped (--direct-max $direct_max)"; continue; fi
    run_one "n$n-$mode-$c" sweep "$n" "$mode" 1 "$c"
  done
  if [ "$big_n" -gt 0 ]; then run_one "n${big_n}x${big_p}-$mode-$c" big "$big_n" "$mode" $(( (big_n + big_p - 1) / big_p )) "$c"; fi
done
if [ "$rt_at" -gt 0 ] && [ "$mode" = realtime ] && [[ " ${size_list[*]} " == *" $rt_at "* ]]; then
  echo "bench: n$rt_at-realtime is already one of the size runs"
elif [ "$rt_at" -gt 0 ]; then
  rt_apk=1
  [ "$rt_at" = "$big_n" ] && rt_apk=$(( (big_n + big_p - 1) / big_p ))
  run_one "n$rt_at-realtime-radio" realtime "$rt_at" realtime "$rt_apk" radio
fi

# --- The table, the growth exponent, the picture.
exponent=$(awk -F '\t' 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  $c["kind"] == "sweep" && $c["comms"] == "radio" && $c["us_per_tick"] != "n/a" {
    n = $c["uavs"]; t = $c["us_per_tick"]; if (n == 10) t10 = t; if (n == 100) t100 = t
    x = log(n); y = log(t); k++; sx += x; sy += y; sxx += x * x; sxy += x * y }
  END {
    e = (t10 > 0 && t100 > 0) ? sprintf("%.2f", log(t100 / t10) / log(10)) : "n/a"
    f = (k >= 2 && k * sxx - sx * sx > 0) ? sprintf("%.2f", (k * sxy - sx * sy) / (k * sxx - sx * sx)) : "n/a"
    print e, f, k + 0 }' "$tsv")
read -r exp_10_100 exp_fit exp_points <<<"$exponent"

{
  awk -F '\t' -v cores="$(nproc)" -v rtt="$rtt_us" 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
    { r[NR] = $0 }
    END {
      printf "\nscale benchmark, %d cores, ddsperf round trip %s us\n", cores, rtt
      printf "%-24s %5s %5s %6s %8s %9s %8s %13s %6s %9s %8s %8s %7s %7s %4s %7s  %s\n", "run", "N", "procs", "ticks", "wall/sim",
             "us/tick", "CPU ms/t", "agent MiB m/M", "world", "samp/tick", "tick/RTT", "UDP/p/t", "start s", "success", "coll", "entries", "end"
      for (j = 2; j <= NR; j++) {
        split(r[j], v, "\t")
        cpu = (v[c["cpu_s_per_tick"]] == "n/a") ? "n/a" : sprintf("%.2f", v[c["cpu_s_per_tick"]] * 1000)
        printf "%-24s %5s %5s %6s %8s %9s %8s %13s %6s %9s %8s %8s %7s %7s %4s %7s  %s\n", v[c["label"]], v[c["uavs"]],
               v[c["agent_procs"]], v[c["ticks"]], v[c["wall_per_sim_s"]], v[c["us_per_tick"]], cpu,
               v[c["agent_rss_median_mib"]] "/" v[c["agent_rss_max_mib"]], v[c["world_rss_mib"]], v[c["samples_per_tick"]],
               v[c["tick_per_rtt"]], v[c["udp_in_per_proc_tick"]], v[c["start_s"]], v[c["success"]], v[c["collisions"]], v[c["threat_entries_total"]], v[c["end_reason"]]
      }
      for (j = 2; j <= NR; j++) {
        split(r[j], v, "\t")
        if (v[c["mode"]] == "realtime")
          printf "realtime %s: %s clock slips in %s ticks (%.3f%%), %s s behind in all = %s ticks lost (%.3f%%)\n", v[c["label"]],
                 v[c["slips"]], v[c["ticks"]], v[c["slip_fraction"]] * 100, v[c["slip_s"]], v[c["ticks_lost"]], v[c["ticks_lost_fraction"]] * 100
      }
    }' "$tsv"
  echo "growth exponent of us/tick in N (comms radio, one process per UAV): 10 -> 100: $exp_10_100; least squares over $exp_points size(s): $exp_fit"
  echo "(procs: agent processes seen; agent MiB m/M: median/max of their peak RSS; CPU: user+sys of every process per tick)"
} | tee "$out/scale.txt"

awk -F '\t' -v date="$(date +%F)" -v mode="$mode" -v cores="$(nproc)" -v rtt="$rtt_us" -v e10="$exp_10_100" -v efit="$exp_fit" -v seed="$seed" '
  function lg(v) { return log(v) / log(10) }
  function px(v) { return L + (lg(v) - xlo) / (xhi - xlo) * PW }
  function py(v) { return T + PH - (lg(v) - ylo) / (yhi - ylo) * PH }
  function num(v) { return (v >= 1) ? sprintf("%d", v + 0.5) : sprintf("%g", v) }
  function dur(us) {
    if (us >= 1e6) return sprintf("%.2f s", us / 1e6)
    if (us >= 1e5) return sprintf("%.0f ms", us / 1000)
    if (us >= 1e4) return sprintf("%.1f ms", us / 1000)
    if (us >= 1e3) return sprintf("%.2f ms", us / 1000)
    return sprintf("%.0f &#181;s", us)
  }
  function fl(v) { return (v >= 0 || v == int(v)) ? int(v) : int(v) - 1 }
  NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
  ($c["kind"] == "sweep" || $c["kind"] == "big") && $c["us_per_tick"] != "n/a" {
    k++; N[k] = $c["uavs"] + 0; U[k] = $c["us_per_tick"] + 0; K[k] = $c["kind"]; P[k] = $c["agent_procs"]; A[k] = $c["agents_per_proc"]
    if ($c["comms"] == "direct") K[k] = K[k] "-direct"
  }
  END {
    W = 820; H = 580; L = 90; R = 30; T = 70; B = 70; PW = W - L - R; PH = H - T - B
    printf "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    printf "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%d\" height=\"%d\" viewBox=\"0 0 %d %d\" font-family=\"sans-serif\" font-size=\"12\">\n", W, H, W, H
    printf "<rect width=\"%d\" height=\"%d\" fill=\"white\"/>\n", W, H
    printf "<text x=\"%d\" y=\"26\" font-size=\"16\" text-anchor=\"middle\">swarmnet scale: %s wall time per tick against swarm size</text>\n", W / 2, (mode == "lockstep" ? "lock-step" : mode)
    printf "<text x=\"%d\" y=\"46\" text-anchor=\"middle\" fill=\"#444\">%s, %d cores, seed %s, 10 threats; ddsperf round trip %s &#181;s</text>\n", W / 2, date, cores, seed, rtt
    if (k == 0) { printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">no run to plot</text>\n</svg>\n", W / 2, H / 2; exit }
    nmin = nmax = N[1]; umin = umax = U[1]; i0 = 1
    for (i = 1; i <= k; i++) {
      if (N[i] < nmin) nmin = N[i]; if (N[i] > nmax) nmax = N[i]; if (U[i] < umin) umin = U[i]; if (U[i] > umax) umax = U[i]
      if (K[i] == "sweep" && (K[i0] != "sweep" || N[i] == 10 || (N[i0] != 10 && N[i] < N[i0]))) i0 = i
    }
    # Axis ranges: the data padded by 0.15 decade, widened to hold at least one decade tick.
    xlo = lg(nmin) - 0.15; xhi = lg(nmax) + 0.15; ylo = lg(umin) - 0.15; yhi = lg(umax) + 0.25
    if (xhi - xlo < 1) { m = (xhi + xlo) / 2; xlo = m - 0.5; xhi = m + 0.5 }
    if (yhi - ylo < 1) { m = (yhi + ylo) / 2; ylo = m - 0.5; yhi = m + 0.5 }
    if (fl(xhi) < xlo) xlo = fl(xlo)
    if (fl(yhi) < ylo) ylo = fl(ylo)
    printf "<defs><clipPath id=\"plot\"><rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\"/></clipPath></defs>\n", L, T, PW, PH
    printf "<rect x=\"%d\" y=\"%d\" width=\"%d\" height=\"%d\" fill=\"none\" stroke=\"#000\"/>\n", L, T, PW, PH
    # Decade ticks with labels and grid lines, minor ticks at 2..9 (labelled at 2 and 5 on short axes).
    for (d = fl(xlo) - 1; d <= xhi + 1; d++) for (m = 1; m <= 9; m++) {
      v = m * 10 ^ d; if (lg(v) < xlo || lg(v) > xhi) continue; x = px(v)
      if (m == 1) {
        printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#ddd\"/>\n", x, T, x, T + PH
        printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#000\"/>\n", x, T + PH, x, T + PH - 8
        printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\">%s</text>\n", x, T + PH + 20, num(v)
      } else {
        printf "<line x1=\"%.1f\" y1=\"%d\" x2=\"%.1f\" y2=\"%d\" stroke=\"#000\"/>\n", x, T + PH, x, T + PH - 4
        if (xhi - xlo < 2 && (m == 2 || m == 5)) printf "<text x=\"%.1f\" y=\"%d\" text-anchor=\"middle\" fill=\"#666\" font-size=\"10\">%s</text>\n", x, T + PH + 18, num(v)
      }
    }
    for (d = fl(ylo) - 1; d <= yhi + 1; d++) for (m = 1; m <= 9; m++) {
      v = m * 10 ^ d; if (lg(v) < ylo || lg(v) > yhi) continue; y = py(v)
      if (m == 1) {
        printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#ddd\"/>\n", L, y, L + PW, y
        printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#000\"/>\n", L, y, L + 8, y
        printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\">%s</text>\n", L - 6, y + 4, num(v)
      } else {
        printf "<line x1=\"%d\" y1=\"%.1f\" x2=\"%d\" y2=\"%.1f\" stroke=\"#000\"/>\n", L, y, L + 4, y
        if (yhi - ylo < 2 && (m == 2 || m == 5)) printf "<text x=\"%d\" y=\"%.1f\" text-anchor=\"end\" fill=\"#666\" font-size=\"10\">%s</text>\n", L - 6, y + 4, num(v)
      }
    }
    printf "<text x=\"%d\" y=\"%d\" text-anchor=\"middle\">UAVs N (log)</text>\n", L + PW / 2, H - 22
    printf "<text x=\"22\" y=\"%d\" text-anchor=\"middle\" transform=\"rotate(-90 22 %d)\">wall time per tick [&#181;s] (log)</text>\n", T + PH / 2, T + PH / 2
    # Reference lines of slope 1 and 2 through the N = 10 point (else the smallest sweep point).
    x0 = N[i0]; y0 = U[i0]; xa = 10 ^ xlo; xb = 10 ^ xhi
    printf "<g clip-path=\"url(#plot)\" fill=\"none\" stroke-width=\"1.5\" stroke-dasharray=\"2,4\">\n"
    printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#888\"/>\n", px(xa), py(y0 * xa / x0), px(xb), py(y0 * xb / x0)
    printf "<line x1=\"%.1f\" y1=\"%.1f\" x2=\"%.1f\" y2=\"%.1f\" stroke=\"#c0392b\"/>\n", px(xa), py(y0 * (xa / x0) ^ 2), px(xb), py(y0 * (xb / x0) ^ 2)
    printf "</g>\n"
    # The sweep points joined in N order, the big run as a square; each labelled.
    for (i = 1; i <= k; i++) o[i] = i
    for (i = 2; i <= k; i++) for (j = i; j > 1 && N[o[j]] < N[o[j - 1]]; j--) { t = o[j]; o[j] = o[j - 1]; o[j - 1] = t }
    line = ""
    for (i = 1; i <= k; i++) if (K[o[i]] == "sweep") line = line sprintf("%.1f,%.1f ", px(N[o[i]]), py(U[o[i]]))
    if (line != "") printf "<polyline points=\"%s\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\"/>\n", line
    line = ""
    for (i = 1; i <= k; i++) if (K[o[i]] == "sweep-direct") line = line sprintf("%.1f,%.1f ", px(N[o[i]]), py(U[o[i]]))
    if (line != "") printf "<polyline points=\"%s\" fill=\"none\" stroke=\"#999\" stroke-width=\"1.5\"/>\n", line
    for (i = 1; i <= k; i++) {
      x = px(N[i]); y = py(U[i])
      if (K[i] == "sweep" || K[i] == "sweep-direct") {
        printf "<circle cx=\"%.1f\" cy=\"%.1f\" r=\"5\" fill=\"%s\"/>\n", x, y, (K[i] == "sweep" ? "#1f77b4" : "#999")
        lab = sprintf("N=%d%s: %s", N[i], (K[i] == "sweep" ? "" : " direct"), dur(U[i]))
      } else {
        printf "<rect x=\"%.1f\" y=\"%.1f\" width=\"10\" height=\"10\" fill=\"#ff7f0e\"/>\n", x - 5, y - 5
        lab = sprintf("N=%d in %s procs: %s", N[i], P[i], dur(U[i]))
      }
      anchor = (x > L + PW * 0.7) ? "end" : "start"; dx = (anchor == "end") ? -9 : 9
      printf "<text x=\"%.1f\" y=\"%.1f\" text-anchor=\"%s\">%s</text>\n", x + dx, y - 8, anchor, lab
    }
    # Legend.
    nbig = 0; for (i = 1; i <= k; i++) if (K[i] == "big") { nbig = 1; bigk = A[i] }
    lx = L + 14; ly = T + 14; lh = 18
    printf "<rect x=\"%d\" y=\"%d\" width=\"380\" height=\"%d\" fill=\"white\" fill-opacity=\"0.9\" stroke=\"#999\"/>\n", lx - 6, ly - 4, (4 + nbig) * lh + 4
    printf "<circle cx=\"%d\" cy=\"%d\" r=\"5\" fill=\"#1f77b4\"/><text x=\"%d\" y=\"%d\">one process per UAV, comms radio (grey: direct)</text>\n", lx + 10, ly + 8, lx + 30, ly + 12
    if (nbig) { ly += lh; printf "<rect x=\"%d\" y=\"%d\" width=\"10\" height=\"10\" fill=\"#ff7f0e\"/><text x=\"%d\" y=\"%d\">%s UAVs per process</text>\n", lx + 5, ly + 3, lx + 30, ly + 12, bigk }
    ly -= lh
    printf "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"#888\" stroke-width=\"1.5\" stroke-dasharray=\"2,4\"/><text x=\"%d\" y=\"%d\">slope 1 (time &#8733; N) through N=%d</text>\n", lx, ly + 2 * lh + 8, lx + 22, ly + 2 * lh + 8, lx + 30, ly + 2 * lh + 12, x0
    printf "<line x1=\"%d\" y1=\"%d\" x2=\"%d\" y2=\"%d\" stroke=\"#c0392b\" stroke-width=\"1.5\" stroke-dasharray=\"2,4\"/><text x=\"%d\" y=\"%d\">slope 2 (time &#8733; N&#178;) through N=%d</text>\n", lx, ly + 3 * lh + 8, lx + 22, ly + 3 * lh + 8, lx + 30, ly + 3 * lh + 12, x0
    printf "<text x=\"%d\" y=\"%d\">exponent 10&#8594;100: %s, least squares: %s</text>\n", lx, ly + 4 * lh + 12, e10, efit
    printf "</svg>\n"
  }' "$tsv" >"$out/scale.svg"

echo "bench: $tsv, $out/scale.svg, $out/scale.txt, runs in $out/runs/"
if [ ${#failed[@]} -gt 0 ]; then
  echo "scale.sh: error: no report.json from: ${failed[*]} (see $out/runs/<run>/run_swarm.log)" >&2
  exit 1
fi
