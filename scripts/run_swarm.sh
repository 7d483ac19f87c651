#!/usr/bin/env bash
# Flies a scenario: starts swarm-world, swarm-planner and one swarm-agent per UAV on a private DDS
# domain bound to loopback, shows progress, injects the faults asked for, stops everything it
# started (also on Ctrl-C), and leaves the report, trajectories and pictures in the output folder.
# Exit 0 only when the mission succeeded (1: it failed; 2: bad input; 130: interrupted).
set -uo pipefail

usage() {
  cat <<USAGE
usage: scripts/run_swarm.sh SCENARIO [options]
  --out DIR              output folder (default: runs/<scenario>)
  --mode MODE            lockstep or realtime (default: the scenario's clock)
  --discovery MODE       how the processes find each other: all (every participant discovers every
                         other, by multicast) or star (agents announce themselves to the world and
                         the planner only, by unicast, and discover no other agent: O(N) discovery
                         instead of O(N^2); monitors then see no agent's own state). Default: star
                         with comms radio and more than 50 agent processes, else all
  --comms MODE           radio (default: the world hands each UAV what its radio heard, the
                         scenario's radio model) or direct (each agent reads the others' states)
  --domain N             DDS domain id (default: a free one, leased for this run)
  --build-dir DIR        build tree (default: build); built if needed
  --no-build             use the binaries in the build tree as they are
  --start-timeout S      seconds the world waits for every agent and the route (default 30)
  --cost MODE            planner cost mode: safe or paper (default: the scenario's)
  --start-order ORDER    normal (world, planner, agents 1..N) or reverse (agents N..1, planner, world)
  --no-planner           start no planner (agents fly on migration alone until one appears)
  --secure [DIR]         DDS Security: every process authenticates with its own identity and may
                         publish and subscribe only what its role does (scripts/make_security.sh;
                         DIR: the material to use, default: made afresh in OUT/security)
  --no-replan            never replan when the threat picture changes (the scenario's events):
                         the swarm keeps the start's route, the agents still see the live threats
  --kill WHO@T           kill -9 WHO at simulated time T; WHO is a UAV id, 'planner' or 'world' (repeatable)
  --restart WHO@T        start WHO again at simulated time T; WHO is a UAV id or 'planner' (repeatable)
  --pause ID@T           SIGSTOP agent ID at T: it falls silent as behind a network partition (repeatable)
  --crash ID@T           kill -SEGV agent ID at T and tell nobody: a crash as the launcher sees one (repeatable)
  --resume ID@T          SIGCONT agent ID at T: the partition heals (repeatable)
  --storm K[:S[:SEED]]   a start-up storm: kill -9 K distinct random agents at random wall instants
                         within the first S seconds (default 5) after the agents are started, each
                         started again at once, while the slots are being claimed (SEED: the draw,
                         default 1); the kills go to OUT/storm.json (needs --agents-per-process 1)
  --grace S              simulated seconds a lost UAV's airframe waits for a restarted agent (default 5)
  --loss PERMILLE        Cyclone transmit-loss injection (Internal/Test/XmitLossiness), packets per 1000
  --log-level LEVEL      log level of every process (default info)
  --agents-per-process K fly K UAVs in each swarm-agent process (swarm-agent --ids; default 1);
                         --kill/--pause/--resume of a UAV then act on its whole process
  --cells                UAV states in per-cell DDS partitions (swarm-agent --cells)
  --view [PORT]          start swarm-view beside the run: the live page on http://127.0.0.1:PORT/
                         (default 8080; 0: any free port), printed once it serves; it stops with the run
  --time-limit S         end the run after S wall seconds: the world stops and writes its report
                         (end reason 'wall time limit'); everything is killed S + 60 s in
One host's share of a swarm across machines (docs/hosts.md):
  --part world           this host runs the world and the planner (and --view): the run's report is here
  --part agents          this host runs agents only (--ids A-B, default every UAV); it ends when they have
  --ids A-B              the UAVs of --part agents (with --agents-per-process K: K to a process)
  --dds-config FILE      the host's Cyclone configuration (scripts/make_dds_config.sh; its domain is used)
  --interface IF --peers HOST,...
                         or make that configuration here (OUT/cyclonedds.xml) for this host's processes
DDS stays on loopback unless CYCLONEDDS_URI, --dds-config or --interface points elsewhere.
USAGE
}

root=$(cd "$(dirname "$0")/.." && pwd)
# shellcheck source=lib.sh
source "$root/scripts/lib.sh"

die() { echo "run_swarm.sh: error: $*" >&2; exit 2; }
scenario="" out="" mode="" comms="" discovery="" domain="" build="$root/build" start_timeout=30 cost="" level=info no_build=0
order=normal planner=1 replan=1 secure=0 secure_dir="" loss="" grace="" faults=() per_process=1 cells=0 time_limit= view=""
storm="" part="" ids="" dds_config="" interface="" peers=""
declare -A world_only=()  # options given that only the world's host takes (parts.sh)
# need OPTION WHAT ARGC NEXT: OPTION must be followed by a value.
need() { [ "$3" -ge 2 ] && [[ "$4" != --* ]] || { echo "run_swarm.sh: error: $1 needs $2" >&2; usage >&2; exit 2; }; }
while [ $# -gt 0 ]; do
  case "$1" in
    --mode|--comms|--cost|--grace|--start-timeout|--no-planner|--no-replan|--view|--time-limit) world_only[$1]=1 ;;&
    --part) need "$1" "world or agents" $# "${2-}"; part=$2; shift 2 ;;
    --ids) need "$1" "A-B" $# "${2-}"; ids=$2; shift 2 ;;
    --dds-config) need "$1" "a file" $# "${2-}"; dds_config=$2; shift 2 ;;
    --interface) need "$1" "an interface name or address" $# "${2-}"; interface=$2; shift 2 ;;
    --peers) need "$1" "HOST,HOST,..." $# "${2-}"; peers=$2; shift 2 ;;
    --out) need "$1" "a folder" $# "${2-}"; out=$2; shift 2 ;;
    --mode) need "$1" "lockstep or realtime" $# "${2-}"; mode=$2; shift 2 ;;
    --comms) need "$1" "radio or direct" $# "${2-}"; comms=$2; shift 2 ;;
    --discovery) need "$1" "all or star" $# "${2-}"; discovery=$2; shift 2 ;;
    --domain) need "$1" "a number" $# "${2-}"; domain=$2; shift 2 ;;
    --build-dir) need "$1" "a folder" $# "${2-}"; build=$2; shift 2 ;;
    --no-build) no_build=1; shift ;;
    --start-timeout) need "$1" "seconds" $# "${2-}"; start_timeout=$2; shift 2 ;;
    --cost) need "$1" "safe or paper" $# "${2-}"; cost=$2; shift 2 ;;
    --start-order) need "$1" "normal or reverse" $# "${2-}"; order=$2; shift 2 ;;
    --no-planner) planner=0; shift ;;
    --no-replan) replan=0; shift ;;
    --view)
      view=8080
      if [ $# -ge 2 ] && [[ "$2" =~ ^[0-9]+$ ]]; then view=$2; shift 2; else shift; fi
      [ "$view" -le 65535 ] || die "--view: PORT must be 0..65535, got '$view'" ;;
    --secure)
      secure=1
      if [ $# -ge 2 ] && [[ "$2" != --* ]] && [ -d "$2" ]; then secure_dir=$2; shift 2; else shift; fi ;;
    --kill|--restart|--pause|--resume|--crash) need "$1" "WHO@T" $# "${2-}"; faults+=("${1#--} $2"); shift 2 ;;
    --storm) need "$1" "K[:S[:SEED]]" $# "${2-}"; storm=$2; shift 2 ;;
    --loss) need "$1" "packets per 1000" $# "${2-}"; loss=$2; shift 2 ;;
    --grace) need "$1" "seconds" $# "${2-}"; grace=$2; shift 2 ;;
    --log-level) need "$1" "a level" $# "${2-}"; level=$2; shift 2 ;;
    --agents-per-process) need "$1" "a number" $# "${2-}"; per_process=$2; shift 2 ;;
    --cells) cells=1; shift ;;
    --time-limit) need "$1" "seconds" $# "${2-}"; time_limit=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    -*) echo "run_swarm.sh: error: unknown option '$1'" >&2; usage >&2; exit 2 ;;
    *) [ -z "$scenario" ] || die "one scenario only ('$scenario', then '$1')"
       scenario=$1; shift ;;
  esac
done
[ -n "$scenario" ] || { echo "run_swarm.sh: error: no scenario given" >&2; usage >&2; exit 2; }
[ -f "$scenario" ] || die "$scenario: no such scenario file"
case "$mode" in ""|lockstep|realtime) ;; *) die "--mode must be lockstep or realtime, got '$mode'" ;; esac
case "$comms" in ""|radio|direct) ;; *) die "--comms must be radio or direct, got '$comms'" ;; esac
case "$discovery" in ""|all|star) ;; *) die "--discovery must be all or star, got '$discovery'" ;; esac
[ "$discovery" = star ] && [ "$comms" = direct ] && die "--discovery star: under --comms direct the agents must discover each other"
case "$order" in normal|reverse) ;; *) die "--start-order must be normal or reverse, got '$order'" ;; esac
case "$level" in trace|debug|info|warn|error|critical|off) ;; *) die "--log-level must be trace, debug, info, warn, error, critical or off, got '$level'" ;; esac
case "$cost" in ""|safe|paper) ;; *) die "--cost must be safe or paper, got '$cost'" ;; esac
if [ -n "$domain" ] && ! [[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]]; then die "--domain must be 0..232, got '$domain'"; fi
if [ -n "$loss" ] && ! [[ "$loss" =~ ^[0-9]+$ && "$loss" -le 1000 ]]; then die "--loss must be 0..1000 packets per 1000, got '$loss'"; fi
[[ "$start_timeout" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--start-timeout must be a number of seconds, got '$start_timeout'"
[[ "$per_process" =~ ^[1-9][0-9]*$ ]] || die "--agents-per-process must be a whole number >= 1, got '$per_process'"
if [ -n "$time_limit" ] && ! [[ "$time_limit" =~ ^[0-9]+$ && "$time_limit" -ge 1 ]]; then
  die "--time-limit must be a whole number of seconds >= 1, got '$time_limit'"
fi
if [ -n "$storm" ]; then
  [[ "$storm" =~ ^([1-9][0-9]*)(:([0-9]+([.][0-9]+)?)(:([0-9]+))?)?$ ]] ||
    die "--storm takes K[:S[:SEED]] (K agents >= 1, S seconds, SEED a whole number), got '$storm'"
  storm_count=${BASH_REMATCH[1]} storm_seconds=${BASH_REMATCH[3]:-5} storm_seed=${BASH_REMATCH[6]:-1}
  [ "$per_process" -eq 1 ] || die "--storm restarts single agents: it needs --agents-per-process 1"
fi
# shellcheck source=parts.sh
source "$root/scripts/parts.sh"
parts_check
for f in "${faults[@]}"; do
  what=${f%% *} spec=${f#* }
  who=${spec%@*} at=${spec#*@}
  [[ "$spec" == *@* && "$at" =~ ^[0-9]+([.][0-9]+)?$ ]] || die "--$what takes WHO@T with T in seconds, got '$spec'"
  case "$what" in
    kill) [[ "$who" =~ ^[1-9][0-9]*$ || "$who" == planner || "$who" == world ]] ||
            die "--kill: WHO must be a UAV id, 'planner' or 'world', got '$who'" ;;
    restart) [[ "$who" =~ ^[1-9][0-9]*$ || "$who" == planner ]] || die "--restart: WHO must be a UAV id or 'planner', got '$who'"
             [[ "$who" == planner || "$per_process" -eq 1 ]] || die "--restart of a UAV needs one agent per process (--agents-per-process 1)" ;;
    *) [[ "$who" =~ ^[1-9][0-9]*$ ]] || die "--$what: ID must be a UAV id, got '$who'" ;;
  esac
done

binaries=(swarm-world swarm-planner swarm-agent swarm-fault ${view:+swarm-view})
if [ "$no_build" -eq 0 ]; then
  SWARMNET_TARGETS="${binaries[*]}" swarmnet_build "$build" || die "the build failed"
fi
bin="$build/bin"
for b in "${binaries[@]}"; do
  [ -x "$bin/$b" ] || die "$bin/$b is missing (build first, or drop --no-build)"
done
[ -n "$domain" ] || swarmnet_lease_domain domain || exit 2

name=$(basename "$scenario" .yaml)
if [ -z "$out" ]; then
  out="$root/runs/$name"
  [ "$part" != agents ] || out+="-agents${ids:+-$ids}"
fi
mkdir -p "$out/logs" "$out/pids"
[ "$part" = agents ] || rm -f "$out/report.json"
rm -f "$out/processes.json" "$out/storm.json" "$out"/pids/*.pid "$out"/logs/*.log "$out"/logs/*.jsonl
# The scenario is checked (and its UAVs counted) before anything starts.
uavs=$("$bin/swarm-world" --check --scenario "$scenario" 2>"$out/logs/validate.log") || {
  cat "$out/logs/validate.log" >&2; exit 2; }
for f in "${faults[@]}"; do
  who=${f#* }; who=${who%@*}
  if [[ "$who" =~ ^[0-9]+$ ]] && [ "$who" -gt "$uavs" ]; then die "fault '$f': the scenario has UAVs 1..$uavs"; fi
done
if [ -n "$storm" ] && [ "$storm_count" -gt "$uavs" ]; then die "--storm $storm: the scenario has $uavs UAVs, fewer than $storm_count"; fi
parts_ids

if [ -n "$loss" ]; then
  cat >"$out/cyclonedds-lossy.xml" <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">
  <General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>
  <Internal><Test><XmitLossiness>$loss</XmitLossiness></Test></Internal>
</Domain></CycloneDDS>
XML
  export CYCLONEDDS_URI="file://$out/cyclonedds-lossy.xml"
else
  export CYCLONEDDS_URI=${CYCLONEDDS_URI:-file://$root/config/cyclonedds-loopback.xml}
fi

# --secure: each process gets the base configuration and its role's security fragment.
base_uri=$CYCLONEDDS_URI
parts_dds_config
if [ "$secure" -eq 1 ] && [ -n "$part" ]; then
  secure_dir=$(cd "$secure_dir" && pwd)
  if [ "$part" = world ]; then
    parts_security world planner
  else
    for ((first = ids_from; first <= ids_to; first += per_process)); do roles+=("agent-$first"); done
    parts_security "${roles[@]}"
  fi
elif [ "$secure" -eq 1 ]; then
  if [ -z "$secure_dir" ]; then
    secure_dir="$out/security"
    rm -rf "$secure_dir"
    bash "$root/scripts/make_security.sh" "$secure_dir" --uavs "$uavs" >"$out/logs/security.log" 2>&1 || {
      cat "$out/logs/security.log" >&2; die "could not make the security material (see above)"; }
  fi
  secure_dir=$(cd "$secure_dir" && pwd)
  [ -f "$secure_dir/world.xml" ] || die "--secure $secure_dir: no world.xml there (make it with scripts/make_security.sh)"
fi
# uri ROLE: the CYCLONEDDS_URI of a process of that role.
# Star discovery: the world and the planner take participant indices 0 and 1 (their unicast
# discovery ports are then known: 7410 + 250 domain + 2 index, Cyclone's default port mapping); an
# agent sends no multicast at all and lists those two as its peers. The world and the planner
# answer each agent's announcement and add it to the addresses they announce themselves to
# (Cyclone's SPDP response), so each agent is discovered by them alone: 2 N discovery
# exchanges instead of N^2 (300 agents: ~90 000 participant pairs, each with its endpoints).
# The hubs ask for 4 MB socket receive buffers (as much as net.core.rmem_max allows; no error if
# less): 300 agents starting at once overflowed the world's and the planner's (UdpRcvbufErrors
# 46 867 and 75 615 in two runs of 300, 8 921 and 1 759 with it; docs/performance.md).
if [ -z "$discovery" ]; then
  discovery=all
  [ -z "$part$dds_config$interface" ] && [ "$comms" != direct ] && [ $(( (uavs + per_process - 1) / per_process )) -gt 50 ] && discovery=star
fi
if [ "$discovery" = star ]; then
  hub_port() { echo $((7410 + 250 * domain + 2 * $1)); }
  for role_index in world:0 planner:1; do
    cat >"$out/discovery-${role_index%%:*}.xml" <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">
  <Discovery><ParticipantIndex>${role_index##*:}</ParticipantIndex></Discovery>
  <Internal><SocketReceiveBufferSize max="4MB"/></Internal>
</Domain></CycloneDDS>
XML
  done
  cat >"$out/discovery-agent.xml" <<XML
<CycloneDDS xmlns="https://cdds.io/config"><Domain id="any">
  <General><AllowMulticast>false</AllowMulticast></General>
  <Discovery>
    <ParticipantIndex>none</ParticipantIndex>
    <Peers><Peer Address="127.0.0.1:$(hub_port 0)"/><Peer Address="127.0.0.1:$(hub_port 1)"/></Peers>
  </Discovery>
</Domain></CycloneDDS>
XML
fi
uri() {
  local u=$base_uri
  if [ "$discovery" = star ]; then
    case "$1" in world|planner) u+=",file://$out/discovery-$1.xml" ;; agent-*) u+=",file://$out/discovery-agent.xml" ;; esac
  fi
  if [ "$secure" -eq 1 ]; then echo "$u,file://$secure_dir/$1.xml"; else echo "$u"; fi
}

jobs_pids=()   # fault injectors and restart jobs of this shell
# How every process ended: one JSON line each in logs/processes.jsonl, gathered into processes.json
# at the end. An agent that died of a signal of its own (a crash, not a kill) is told to the world at
# once (swarm-fault --now --kind crash), so the report names the crash as the reason of the loss.
declare -A proc_name proc_uavs proc_done
crashed=()
track() { proc_name[$1]=$2; proc_uavs[$1]=$3; }
is_crash_signal() { case "$1" in 3|4|5|6|7|8|11|31) return 0 ;; *) return 1 ;; esac; }
note_end() {
  local pid=$1 st=$2 name=${proc_name[$1]:-} uavs=${proc_uavs[$1]:-} how code=$2 signame="" sig=null core=null u
  [ -n "$name" ] && [ -z "${proc_done[$pid]:-}" ] || return 0
  proc_done[$pid]=1
  if [ "$st" -gt 128 ] && [ "$st" -lt 160 ]; then
    signame="SIG$(kill -l $((st - 128)))" code=null
    sig="\"$signame\""
    if is_crash_signal $((st - 128)); then how="crashed ($signame)"; else how="killed ($signame)"; fi
  else
    how="exited $st"
  fi
  for c in "core.$pid" core; do
    if [ -f "$c" ] && [ "$c" -nt "$out/pids/$name.$pid.pid" ]; then core="\"$(cd "$(dirname "$c")" && pwd)/$(basename "$c")\""; break; fi
  done
  printf '{"name": "%s", "pid": %s, "uavs": [%s], "exit_code": %s, "signal": %s, "how": "%s", "core": %s}\n' \
    "$name" "$pid" "${uavs// /, }" "$code" "$sig" "$how" "$core" >>"$out/logs/processes.jsonl"
  if [[ "$how" == crashed* ]]; then
    crashed+=("$name: $how")
    echo "run_swarm.sh: $name${uavs:+ (UAV ${uavs// /, })} $how${core/#null/}" >&2
    if [[ "$name" == agent-* ]] && [ -n "${world:-}" ] && kill -0 "$world" 2>/dev/null; then
      for u in $uavs; do
        CYCLONEDDS_URI=$(uri fault) "$bin/swarm-fault" --now --kind crash --uav "$u" --detail "$signame" "${common[@]}" \
          2>>"$out/logs/faults.log" &
        jobs_pids+=($!)
      done
    fi
  fi
}
# Every process started writes its PID into $out/pids, so that restarted ones are stopped too.
cleanup() {
  local p alive=()
  for p in "${jobs_pids[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for f in "$out"/pids/*.pid; do
    [ -f "$f" ] || continue
    # read, not $(cat): no fork per file (hundreds of agents on a starved host took minutes here)
    read -r p <"$f" || continue
    kill -0 "$p" 2>/dev/null && alive+=("$p")
  done
  if [ ${#alive[@]} -gt 0 ]; then
    kill -TERM "${alive[@]}" 2>/dev/null
    kill -CONT "${alive[@]}" 2>/dev/null  # a paused process takes TERM only once it runs
    for _ in $(seq 50); do
      local any=0
      for p in "${alive[@]}"; do kill -0 "$p" 2>/dev/null && any=1; done
      [ $any -eq 0 ] && break
      sleep 0.1
    done
    kill -KILL "${alive[@]}" 2>/dev/null
  fi
  for p in "${!proc_name[@]}"; do
    [ -n "${proc_done[$p]:-}" ] && continue
    wait "$p" 2>/dev/null
    note_end "$p" $?
  done
  if [ -n "${world_tee:-}" ]; then
    exec {world_log}>&- # the tee ends at its input's end, once every process holding it is gone
    wait "$world_tee" 2>/dev/null
    world_tee=
  fi
  wait 2>/dev/null
}
interrupted() { echo "run_swarm.sh: interrupted, stopping every process" >&2; cleanup; exit 130; }
trap interrupted INT TERM
trap cleanup EXIT

common=(--domain "$domain" --log-level "$level")
world_args=(--scenario "$scenario" --out "$out" --start-timeout "$start_timeout")
[ -n "$mode" ] && world_args+=(--mode "$mode")
[ -n "$comms" ] && world_args+=(--comms "$comms")
[ -n "$grace" ] && world_args+=(--grace "$grace")
[ -n "$time_limit" ] && world_args+=(--wall-limit "$time_limit")
[ "$replan" = 0 ] && world_args+=(--no-replan)
agent_args=()
[ "$cells" -eq 1 ] && agent_args+=(--cells)
# With many more agent processes than cores, the agents run at a lower CPU priority than the world
# and the planner: the world (the one serial step of a tick, and the judge of every agent's lease)
# must not be starved by them, or it takes a starved swarm for a dead one. (With few, a lower
# priority only slows the tick: 10 UAV processes on 2 cores fly about 5% faster without it.)
agent_nice=0
[ $(( (uavs + per_process - 1) / per_process )) -gt $(( 8 * $(nproc) )) ] && agent_nice=10
planner_args=()
[ -n "$cost" ] && planner_args+=(--cost "$cost")
start_world() {
  # The world's log goes to this terminal and to world.log through a tee of this shell (a process
  # substitution of the world's own would outlive the launcher), which cleanup waits for: the
  # launcher leaves no process behind, and the log's last lines are written before it exits.
  exec {world_log}> >(tee "$out/logs/world.log" >&2)
  world_tee=$!
  CYCLONEDDS_URI=$(uri world) "$bin/swarm-world" "${world_args[@]}" "${common[@]}" 2>&"$world_log" {world_log}>&- &
  world=$!
  track "$world" world ""
  echo "$world" >"$out/pids/world.pid"
}
# <name>.pid: the newest process of that name (what a fault acts on); <name>.<pid>.pid: every one.
start_planner() {
  CYCLONEDDS_URI=$(uri planner) "$bin/swarm-planner" "${planner_args[@]}" "${common[@]}" 2>>"$out/logs/planner.log" &
  track $! planner ""
  echo $! >"$out/pids/planner.$!.pid"
  echo $! >"$out/pids/planner.pid"
}
start_agent() {
  CYCLONEDDS_URI=$(uri "agent-$1") nice -n "$agent_nice" "$bin/swarm-agent" --id "$1" "${agent_args[@]}" "${common[@]}" \
    2>>"$out/logs/agent-$1.log" &
  track $! "agent-$1" "$1"
  echo $! >"$out/pids/agent-$1.$!.pid"
  echo $! >"$out/pids/agent-$1.pid"
}
# start_agents FIRST LAST: UAVs FIRST..LAST in one process (logs/agent-FIRST-LAST.log); each UAV's
# pid file names that process, so a fault on one UAV acts on the process that flies it.
start_agents() {
  local a=$1 b=$2 id
  if [ "$a" -eq "$b" ] && [ "$per_process" -eq 1 ]; then start_agent "$a"; return; fi
  CYCLONEDDS_URI=$(uri "agent-$a") nice -n "$agent_nice" "$bin/swarm-agent" --ids "$a-$b" "${agent_args[@]}" "${common[@]}" \
    2>>"$out/logs/agent-$a-$b.log" &
  track $! "agent-$a-$b" "$(seq -s ' ' "$a" "$b")"
  echo $! >"$out/pids/agent-$a-$b.$!.pid"
  for ((id = a; id <= b; id++)); do echo $! >"$out/pids/agent-$id.pid"; done
}
start_all_agents() {
  local first ids=()
  for ((first = ids_from; first <= ids_to; first += per_process)); do ids+=("$first"); done
  [ "$order" = reverse ] && ids=($(printf '%s\n' "${ids[@]}" | sort -rn))
  for first in "${ids[@]}"; do
    # A world that already ended (its time limit, during a slow start of hundreds) needs no more agents.
    if [ -n "${world:-}" ] && ! kill -0 "$world" 2>/dev/null; then
      echo "run_swarm.sh: the world has ended: no more agents started" >&2
      break
    fi
    local last=$((first + per_process - 1))
    [ "$last" -le "$ids_to" ] || last=$ids_to
    start_agents "$first" "$last"
  done
}

echo "swarm: $scenario, $uavs UAVs, domain $domain, output $out${loss:+, transmit loss $loss/1000}${part:+, this host: }$(
  [ "$part" = world ] && echo "world"; [ "$part" = agents ] && echo "UAVs $ids_from-$ids_to")"
# --view: the monitor first, so that it sees the run from its start; the page's URL once it serves.
if [ -n "$view" ]; then
  CYCLONEDDS_URI=$(uri monitor) "$bin/swarm-view" --port "$view" "${common[@]}" >"$out/logs/view.out" 2>>"$out/logs/view.log" &
  view_pid=$!
  echo "$view_pid" >"$out/pids/view.pid"
  for _ in $(seq 100); do
    grep -q "serving http" "$out/logs/view.out" 2>/dev/null && break
    kill -0 "$view_pid" 2>/dev/null || break
    sleep 0.1
  done
  url=$(grep -o "http://[^ ]*" "$out/logs/view.out" 2>/dev/null | head -n 1)
  [ -n "$url" ] || { cat "$out/logs/view.log" >&2; die "--view: swarm-view did not start (see above)"; }
  echo "swarm: live view at $url"
fi
if [ "$order" = normal ]; then
  [ "$part" = agents ] || start_world
  [ "$planner" -eq 1 ] && [ "$part" != agents ] && start_planner
  [ "$part" = world ] || start_all_agents
else
  start_all_agents
  [ "$planner" -eq 1 ] && start_planner
  start_world
fi

# Each fault: an injector that waits for the simulated time, tells the world, and acts.
for f in "${faults[@]}"; do
  what=${f%% *} spec=${f#* }
  who=${spec%@*} at=${spec#*@}
  if [ "$who" = world ]; then pidfile="$out/pids/world.pid" kind=kill-world uav=0
  elif [ "$who" = planner ]; then pidfile="$out/pids/planner.pid" kind=$what-planner uav=0
  else pidfile="$out/pids/agent-$who.pid" kind=$what uav=$who
  fi
  if [ "$what" = kill ] || [ "$what" = pause ] || [ "$what" = resume ] || [ "$what" = crash ]; then
    case "$what" in kill) sig=9 ;; pause) sig=19 ;; resume) sig=18 ;; crash) sig=11 ;; esac
    silent=(); [ "$what" = crash ] && silent=(--no-event)
    CYCLONEDDS_URI=$(uri fault) "$bin/swarm-fault" --at "$at" --kind "$kind" --uav "$uav" --pid-file "$pidfile" --signal "$sig" \
      "${silent[@]}" "${common[@]}" 2>>"$out/logs/faults.log" &
    jobs_pids+=($!)
  else
    (
      CYCLONEDDS_URI=$(uri fault) "$bin/swarm-fault" --at "$at" --kind "$kind" --uav "$uav" "${common[@]}" 2>>"$out/logs/faults.log" || exit 0
      if [ "$who" = planner ]; then start_planner; else start_agent "$who"; fi
      started=$!
      # Stopped with the run (cleanup signals this job): the process is stopped, and its end noted.
      trap 'kill -TERM "$started" 2>/dev/null' TERM
      while :; do
        wait "$started"; st=$?
        kill -0 "$started" 2>/dev/null || break
      done
      note_end "$started" "$st"
    ) &
    jobs_pids+=($!)
  fi
done

# --storm: one job kills K distinct random agents (kill -9) at random instants of the first S wall
# seconds, starts each again at once, then waits for the agents it started (their ends noted as the
# main loop notes its own), forwarding the launcher's TERM to them.
storm_job() {
  local picks=() times=() i j id t p now started=() st ended storm_ms
  storm_ms=$(awk -v s="$storm_seconds" 'BEGIN { printf "%d", s * 1000 }')
  RANDOM=$storm_seed
  local pool=($(seq 1 "$uavs"))
  for ((i = 0; i < storm_count; i++)); do
    j=$((RANDOM % ${#pool[@]}))
    picks+=("${pool[$j]}")
    pool=("${pool[@]:0:$j}" "${pool[@]:$((j + 1))}")
    times+=("$(( (RANDOM * 32768 + RANDOM) % (storm_ms + 1) ))") # [ms] after the agents are started
  done
  trap 'for p in "${started[@]}"; do kill -TERM "$p" 2>/dev/null; done' TERM
  local t0=${EPOCHREALTIME/./}
  for t in $(for ((i = 0; i < storm_count; i++)); do echo "${times[$i]} ${picks[$i]}"; done | sort -n | tr ' ' ':'); do
    id=${t#*:} t=${t%%:*}
    now=$(( (${EPOCHREALTIME/./} - t0) / 1000 ))
    [ "$t" -gt "$now" ] && sleep "$(printf '%d.%03d' $(((t - now) / 1000)) $(((t - now) % 1000)))"
    read -r p <"$out/pids/agent-$id.pid" 2>/dev/null || continue
    kill -KILL "$p" 2>/dev/null || continue
    printf '{"uav": %s, "pid": %s, "at_s": %d.%03d}\n' "$id" "$p" $((t / 1000)) $((t % 1000)) >>"$out/logs/storm.jsonl"
    start_agent "$id"
    started+=($!)
  done
  while :; do
    ended=
    wait -n -p ended "${started[@]}" 2>/dev/null
    st=$?
    if [ -z "$ended" ]; then
      [ "$st" -gt 128 ] && continue # the launcher's TERM (forwarded by the trap): wait on
      break                         # no agent of this job left
    fi
    note_end "$ended" "$st"
  done
}
if [ -n "$storm" ]; then
  storm_job &
  jobs_pids+=($!)
fi

if [ -n "$time_limit" ]; then
  # The world ends the run itself at the limit; this is for a world that cannot.
  ( trap 'kill "$nap" 2>/dev/null; exit 0' TERM
    sleep $((time_limit + 60)) & nap=$!
    wait "$nap"
    echo "run_swarm.sh: the world is still up $((time_limit + 60)) s in: stopping it" >&2
    kill -TERM "$world" 2>/dev/null ) &
  jobs_pids+=($!)
fi
# Reap every child as it ends (how each ended goes to processes.json; a crash is told to the world
# at once), until the world has.
rc=
while [ -z "$rc" ]; do
  ended=
  wait -n -p ended
  st=$?
  if [ -z "${ended:-}" ] && [ "$part" = agents ]; then
    rc=0; break  # every agent of this host has ended (how: below)
  elif [ -z "$ended" ]; then
    wait "$world"; st=$? ended=$world  # no child left to wait for (cannot happen while the world runs)
  fi
  note_end "$ended" "$st"
  [ "$ended" = "${world:-}" ] && rc=$st
done
cleanup
# Processes that a restart job started and that outlived it: stopped by cleanup, their exit status
# went to that job.
for f in "$out"/pids/*.*.pid; do
  [ -f "$f" ] || continue
  p=${f%.pid}; p=${p##*.}; n=$(basename "$f"); n=${n%.*.pid}
  if [ -z "${proc_done[$p]:-}" ] && ! grep -q "\"pid\": $p," "$out/logs/processes.jsonl" 2>/dev/null; then
    printf '{"name": "%s", "pid": %s, "uavs": [], "exit_code": null, "signal": null, "how": "stopped by the launcher", "core": null}\n' \
      "$n" "$p" >>"$out/logs/processes.jsonl"
  fi
done
# jsonl_array IN OUT: the JSON lines of IN as one JSON array in OUT.
jsonl_array() { { echo "["; sed '$!s/$/,/' "$1" 2>/dev/null | sed 's/^/  /'; echo "]"; } >"$2"; }
jsonl_array "$out/logs/processes.jsonl" "$out/processes.json"
if [ -n "$storm" ]; then
  jsonl_array "$out/logs/storm.jsonl" "$out/storm.json"
  echo "swarm: storm: $(grep -c . "$out/logs/storm.jsonl" 2>/dev/null || echo 0) agents killed and started again ($out/storm.json)"
fi
trap - EXIT
if [ -f "$out/report.json" ]; then
  echo "swarm: report $out/report.html ($out/report.json), trajectories $out/trajectories.csv, pictures $out/trajectories.svg $out/snapshots.svg"
fi
echo "swarm: processes: $(sed -n 's/.*"how": "\([a-z]*\).*/\1/p' "$out/logs/processes.jsonl" 2>/dev/null | sort | uniq -c |
  awk '{ printf "%s%d %s", (NR > 1 ? ", " : ""), $1, $2 }') ($out/processes.json)"
for c in "${crashed[@]}"; do echo "swarm: CRASHED: $c"; done
if [ "$part" = agents ]; then
  # An agent ends 0 when the world's run has finished; one killed by a fault asked for is no failure.
  grep -E '"name": "agent-' "$out/logs/processes.jsonl" 2>/dev/null | grep -vE '"how": "(exited 0|killed \(SIGKILL\))"' >/dev/null && rc=1
  [ "$rc" -eq 0 ] && echo "swarm: UAVs $ids_from-$ids_to: every agent ended with the run (the run's report is the world's host's)"
  [ "$rc" -eq 0 ] || echo "swarm: UAVs $ids_from-$ids_to: an agent did not end with the run (see $out/processes.json)"
  exit "$rc"
fi
case $rc in
  0) echo "swarm: mission succeeded" ;;
  1) echo "swarm: mission FAILED (see $out/report.json)" ;;
  *) echo "swarm: swarm-world ended with code $rc (see $out/logs/world.log)" ;;
esac
exit "$rc"
