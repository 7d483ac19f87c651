#!/usr/bin/env bash
# Flies a campaign of generated scenarios, one at a time (--engine sim: --jobs J at once): for
# every swarm size N in --uavs and every seed in --seeds, swarm-scenario writes
# DIR/n<N>-s<S>/scenario.yaml and scripts/run_swarm.sh (or swarm-sim) flies it into that folder;
# then swarm-campaign collects every report.json, in the order of N then seed whatever J is, into
# DIR/campaign.json, DIR/campaign.md and DIR/campaign.svg and prints the table.
# Exit 0 when every scenario succeeded, 1 when not (a run that crashes or writes no report is a
# failure), 2 on bad options or a failed build, 130 when interrupted.
set -uo pipefail

usage() {
  cat <<USAGE
usage: scripts/campaign.sh --seeds A..B|S --uavs LIST [options]
  --seeds A..B | S       seeds A to B (whole numbers, A <= B), or the single seed S
  --uavs LIST            comma-separated swarm sizes, e.g. 5,10,30 (each 1..10000)
  --threats M            threats per scenario, 0..1000 (default 10)
  --density RHO          instead of --threats: threats per hectare of each field's threat box
                         (swarm-scenario --density RHO; M then grows with the swarm's field)
  --moving K             moving threats per scenario, 0..M (default 0): swarm-scenario --moving K,
                         K of the field's threats drift from t = 0 (docs/running.md)
  --popups P             pop-up threats per scenario, 0..10 (default 0): swarm-scenario --popups P,
                         add_threat events on the route ahead of the swarm (docs/running.md)
  --out DIR              campaign folder (default: runs/campaign)
  --build-dir DIR        build tree (default: build); built once at the start
  --no-build             use the binaries in the build tree as they are
  --mode MODE            lockstep (default) or realtime
  --radio SPEC           the radio every scenario flies (scenario key radio:, docs/method.md):
                         perfect (default), disc:range=R[,loss=P][,latency=L][,hold=H][,seed=S] or
                         log_distance:range=R[,exponent=N][,shadowing=DB][,loss=P][,latency=L][,hold=H][,seed=S]
  --safety on|off        the safety filter (behavior.safety, docs/method.md "The safety filter"):
                         on (default, as generated) or off (each generated scenario's
                         behavior.safety set to false after generation: the same field, the
                         behaviours' commands alone)
  --engine ENGINE        dds (default): the processes over DDS (scripts/run_swarm.sh);
                         sim: the same cores in one process (swarm-sim), lock-step only, whose
                         trajectories are byte-identical to the processes' lock-step run
  --jobs J               with --engine sim: J scenarios generated and flown at once, 1..64
                         (default 1); the folders and campaign.json are the same for every J
Run folders: DIR/n<N>-s<S> (scenario.yaml, report.json, logs, campaign-run.json).
USAGE
}

root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=lib.sh
source "$root/scripts/lib.sh"

die() { echo "campaign.sh: error: $*" >&2; usage >&2; exit 2; }
# need OPTION ARGC WHAT NEXT: OPTION must be followed by a value (not by another option).
need() { [ "$2" -ge 2 ] && [[ "$4" != --* ]] || die "$1 needs $3"; }
seeds="" sizes_text="" threats=10 threats_given=0 density="" moving=0 jobs=1 popups=0 out="" build="$root/build" no_build=0 mode=lockstep engine=dds radio=perfect safety=on
while [ $# -gt 0 ]; do
  case "$1" in
    --seeds) need "$1" $# "A..B or a seed" "${2-}"; seeds=$2; shift 2 ;;
    --uavs) need "$1" $# "a comma-separated list of swarm sizes" "${2-}"; sizes_text=$2; shift 2 ;;
    --threats) need "$1" $# "a number" "${2-}"; threats=$2; threats_given=1; shift 2 ;;
    --density) need "$1" $# "a number of threats per hectare" "${2-}"; density=$2; shift 2 ;;
    --moving) need "$1" $# "a number" "${2-}"; moving=$2; shift 2 ;;
    --jobs) need "$1" $# "a number" "${2-}"; jobs=$2; shift 2 ;;
    --popups) need "$1" $# "a number" "${2-}"; popups=$2; shift 2 ;;
    --out) need "$1" $# "a folder" "${2-}"; out=$2; shift 2 ;;
    --build-dir) need "$1" $# "a folder" "${2-}"; build=$2; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --mode) need "$1" $# "lockstep or realtime" "${2-}"; mode=$2; shift 2 ;;
    --engine) need "$1" $# "dds or sim" "${2-}"; engine=$2; shift 2 ;;
    --safety) need "$1" $# "on or off" "${2-}"; safety=$2; shift 2 ;;
    --radio) need "$1" $# "a radio (perfect, disc:range=R,... or log_distance:range=R,...)" "${2-}"; radio=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) die "unknown option '$1'" ;;
    *) die "unexpected argument '$1'" ;;
  esac
done

[ -n "$seeds" ] || die "--seeds is missing"
[ -n "$sizes_text" ] || die "--uavs is missing"
if [[ "$seeds" =~ ^([0-9]{1,18})$ ]]; then
  first=$((10#${BASH_REMATCH[1]})) last=$first
elif [[ "$seeds" =~ ^([0-9]{1,18})\.\.([0-9]{1,18})$ ]]; then
  first=$((10#${BASH_REMATCH[1]})) last=$((10#${BASH_REMATCH[2]}))
  [ "$first" -le "$last" ] || die "--seeds A..B needs A <= B, got '$seeds'"
else
  die "--seeds must be A..B (whole numbers, e.g. 1..10) or a single seed, got '$seeds'"
fi
[ $((last - first)) -lt 10000 ] || die "--seeds: at most 10000 seeds, got '$seeds'"
[[ "$sizes_text" =~ ^[0-9]{1,5}(,[0-9]{1,5})*$ ]] ||
  die "--uavs must be a comma-separated list of swarm sizes (e.g. 5,10,30), got '$sizes_text'"
sizes=()
IFS=, read -r -a parts <<<"$sizes_text"
for p in "${parts[@]}"; do
  n=$((10#$p))
  [ "$n" -ge 1 ] && [ "$n" -le 10000 ] || die "--uavs: each swarm size must be 1..10000, got '$p'"
  for q in "${sizes[@]}"; do [ "$q" -ne "$n" ] || die "--uavs: swarm size $n given twice"; done
  sizes+=("$n")
done
[[ "$threats" =~ ^[0-9]{1,4}$ ]] && [ $((10#$threats)) -le 1000 ] || die "--threats must be a whole number 0..1000, got '$threats'"
threats=$((10#$threats))
if [ -n "$density" ]; then
  [ "$threats_given" -eq 0 ] || die "--threats and --density exclude each other"
  [[ "$density" =~ ^(0|[1-9][0-9]{0,5})(\.[0-9]{1,12})?$ ]] ||
    die "--density must be a number of threats per hectare >= 0 (e.g. 1.5), got '$density'"
fi
[[ "$moving" =~ ^[0-9]{1,4}$ ]] && [ $((10#$moving)) -le 1000 ] || die "--moving must be a whole number 0..1000, got '$moving'"
moving=$((10#$moving))
[ -n "$density" ] || [ "$moving" -le "$threats" ] || die "--moving $moving: more moving threats than --threats $threats"
[[ "$jobs" =~ ^[0-9]{1,2}$ ]] && [ $((10#$jobs)) -ge 1 ] && [ $((10#$jobs)) -le 64 ] ||
  die "--jobs must be a whole number 1..64, got '$jobs'"
jobs=$((10#$jobs))
[[ "$popups" =~ ^[0-9]{1,2}$ ]] && [ $((10#$popups)) -le 10 ] || die "--popups must be a whole number 0..10, got '$popups'"
popups=$((10#$popups))
case "$mode" in lockstep|realtime) ;; *) die "--mode must be lockstep or realtime, got '$mode'" ;; esac
case "$engine" in dds|sim) ;; *) die "--engine must be dds or sim, got '$engine'" ;; esac
case "$safety" in on|off) ;; *) die "--safety must be on or off, got '$safety'" ;; esac
[ "$engine" = dds ] || [ "$mode" = lockstep ] || die "--engine sim flies lock-step only (got --mode $mode)"
[ "$jobs" -eq 1 ] || [ "$engine" = sim ] ||
  die "--jobs $jobs needs --engine sim (over DDS the scenarios fly one at a time: each is a swarm of processes)"

# --radio SPEC -> the scenario's radio: block (appended to each generated scenario; the scenario
# loader then checks every value and names the key).
radio_yaml=""
radio_model=${radio%%:*}
case "$radio_model" in
  perfect) [ "$radio" = perfect ] || die "--radio perfect takes no parameters, got '$radio'" ;;
  disc|log_distance)
    [[ "$radio" == *:* ]] || die "--radio $radio_model needs parameters, e.g. $radio_model:range=40"
    radio_yaml=$'radio:\n  model: '"$radio_model"
    IFS=, read -r -a kvs <<<"${radio#*:}"
    for kv in "${kvs[@]}"; do
      [[ "$kv" =~ ^([a-z_]+)=([0-9.eE+-]+)$ ]] || die "--radio: '$kv' is not key=number"
      k=${BASH_REMATCH[1]} v=${BASH_REMATCH[2]}
      case "$k" in
        range) key=range ;; loss) key=loss ;; latency) key=latency_ticks ;; hold) key=hold_ticks ;; seed) key=seed ;;
        exponent) [ "$radio_model" = log_distance ] || die "--radio: exponent is for log_distance"; key=path_loss_exponent ;;
        shadowing) [ "$radio_model" = log_distance ] || die "--radio: shadowing is for log_distance"; key=shadowing_db ;;
        *) die "--radio: unknown parameter '$k' (range, loss, latency, hold, seed, exponent, shadowing)" ;;
      esac
      radio_yaml+=$'\n  '"$key: $v"
    done ;;
  *) die "--radio must be perfect, disc:... or log_distance:..., got '$radio'" ;;
esac

if [ "$no_build" -eq 0 ]; then
  echo "campaign: building in $build"
  swarmnet_build "$build" || { echo "campaign.sh: error: the build failed" >&2; exit 2; }
fi
bin="$build/bin"
for b in swarm-scenario swarm-campaign swarm-world swarm-planner swarm-agent swarm-sim; do
  [ -x "$bin/$b" ] || { echo "campaign.sh: error: $bin/$b is missing (build first, or drop --no-build)" >&2; exit 2; }
done
[ -n "$out" ] || out="$root/runs/campaign"
mkdir -p "$out" || { echo "campaign.sh: error: cannot create '$out'" >&2; exit 2; }
out=$(cd "$out" && pwd)

json_string() { local s=${1//\\/\\\\}; s=${s//\"/\\\"}; printf '"%s"' "$s"; }

# run_child CMD...: CMD in the background and waited for, so that a TERM to this (sub)shell can
# be passed on to it (the trap of a parallel job; a foreground command would hold the trap back).
child=""
run_child() {
  "$@" &
  child=$!
  local rc=0
  wait "$child" || rc=$?
  while kill -0 "$child" 2>/dev/null; do # the wait was cut short by the trap: wait for the end
    rc=0
    wait "$child" || rc=$?
  done
  child=""
  return "$rc"
}
runner="" # --jobs 1: each command in the foreground, as ever

# fly_one N S I: generates n<N>-s<S> (the I-th of the campaign), flies it, writes its
# campaign-run.json and prints its verdict line. Returns the flight's exit code (null: 0).
fly_one() {
  local n=$1 s=$2 i=$3 dir scenario gen_rc rc m verdict
  dir="$out/n$n-s$s"
  mkdir -p "$dir"
  rm -f "$dir/report.json" "$dir/campaign-run.json"
  scenario="$dir/scenario.yaml"
  $runner "$bin/swarm-scenario" --seed "$s" --uavs "$n" "${field_args[@]}" --popups "$popups" \
    --moving "$moving" --out "$scenario" 2>"$dir/generate.log"
  gen_rc=$?
  if [ "$gen_rc" -eq 0 ] && [ -n "$radio_yaml" ]; then
    printf '%s\n' "$radio_yaml" >>"$scenario"
  fi
  if [ "$gen_rc" -eq 0 ] && [ "$safety" = off ]; then
    # The generator writes every behaviour key; the filter's switch is the line '  safety: true'.
    sed -i 's/^  safety: true$/  safety: false/' "$scenario" && grep -q '^  safety: false$' "$scenario" || gen_rc=3
  fi
  # M: the option's, or (--density) the generated field's, from its name gen-s<S>-n<N>-m<M>...
  m=$threats
  if [ -n "$density" ]; then
    m=null
    [ "$gen_rc" -ne 0 ] || m=$(sed -n 's/^name: gen-s[0-9]*-n[0-9]*-m\([0-9]*\).*$/\1/p' "$scenario")
    [ -n "$m" ] || m=null
  fi
  rc=null
  if [ "$gen_rc" -eq 0 ] && [ "$interrupted" -eq 0 ]; then
    if [ "$engine" = sim ]; then
      $runner "$bin/swarm-sim" --scenario "$scenario" --out "$dir" >"$dir/run.log" 2>&1
    else
      "$root/scripts/run_swarm.sh" "$scenario" --out "$dir" --no-build --build-dir "$build" --mode "$mode" \
        >"$dir/run.log" 2>&1
    fi
    rc=$?
  fi
  printf '{"seed": %s, "uavs": %s, "threats": %s, "density": %s, "moving": %s, "popups": %s, "scenario": %s, "generator_exit_code": %s, "exit_code": %s}\n' \
    "$s" "$n" "$m" "${density:-null}" "$moving" "$popups" "$(json_string "$scenario")" "$gen_rc" "$rc" \
    >"$dir/campaign-run.json"
  if [ "$gen_rc" -ne 0 ]; then
    verdict="FAILED: scenario generation (exit $gen_rc, see $dir/generate.log)"
  elif [ "$rc" -eq 0 ]; then
    verdict="ok"
  else
    verdict="FAILED (exit $rc, see $dir/run.log)"
  fi
  echo "campaign: [$i/$total] n$n-s$s: $verdict"
  [ "$rc" = null ] && return 0
  return "$rc"
}

if [ -n "$density" ]; then
  field_args=(--density "$density") field_text="density $density threats/ha"
else
  field_args=(--threats "$threats") field_text="$threats threats"
fi
moving_text=""
[ "$moving" -eq 0 ] || moving_text=", $moving moving"

interrupted=0
trap 'interrupted=1' INT TERM
# stop_jobs: TERM to the parallel jobs still running (this shell's own children), then wait for them.
stop_jobs() {
  local p
  for p in $(jobs -pr); do kill -TERM "$p" 2>/dev/null; done
  wait
  echo "campaign.sh: interrupted after $done_count of $total scenarios" >&2
  exit 130
}
total=$(( ${#sizes[@]} * (last - first + 1) ))
echo "campaign: $total scenarios (UAVs ${sizes[*]}, seeds $first..$last, $field_text$moving_text, $popups pop-ups, radio $radio, $mode, engine $engine, safety filter $safety$([ "$jobs" -eq 1 ] || echo ", $jobs at once")), output $out"
runs=() i=0 done_count=0
for n in "${sizes[@]}"; do
  for ((s = first; s <= last; s++)); do
    i=$((i + 1))
    runs+=("$out/n$n-s$s")
    if [ "$jobs" -eq 1 ]; then
      fly_one "$n" "$s" "$i"
      rc=$?
      done_count=$i
      if [ "$interrupted" -eq 1 ] || [ "$rc" = 130 ]; then
        echo "campaign.sh: interrupted after $i of $total scenarios" >&2
        exit 130
      fi
      continue
    fi
    # A free place among the J: wait for one job to end (a trapped signal cuts the wait short).
    while [ "$(jobs -pr | wc -l)" -ge "$jobs" ]; do
      wait -n && done_count=$((done_count + 1)) || { [ "$interrupted" -eq 1 ] || done_count=$((done_count + 1)); }
      [ "$interrupted" -eq 0 ] || stop_jobs
    done
    (
      interrupted=0
      trap 'interrupted=1; [ -z "$child" ] || kill -TERM "$child" 2>/dev/null' INT TERM
      runner=run_child
      fly_one "$n" "$s" "$i"
      rc=$?
      [ "$interrupted" -eq 0 ] || exit 130
      exit "$rc"
    ) &
  done
done
if [ "$jobs" -gt 1 ]; then
  while [ "$(jobs -pr | wc -l)" -gt 0 ]; do
    wait -n && done_count=$((done_count + 1)) || { [ "$interrupted" -eq 1 ] || done_count=$((done_count + 1)); }
    [ "$interrupted" -eq 0 ] || stop_jobs
  done
  wait # every job reaped
  [ "$interrupted" -eq 0 ] || stop_jobs
fi

echo
"$bin/swarm-campaign" --out "$out" "${runs[@]}"
rc=$?
echo
echo "campaign: $out/campaign.json, $out/campaign.md, $out/campaign.svg"
exit "$rc"
