# Shared helpers of the hosts tests (sourced by test_hosts.sh, not run): several "hosts" on this
# machine, each a network namespace with an address of its own, joined by a router namespace.
#
#   source lib.sh; hn_init CASE BUILD_DIR; hn_hosts a b c
#
# The network, all inside namespaces this test makes (never bridged or routed to this machine's
# own interfaces; the root namespace gets no interface and no route):
#
#     host a: eth0 198.18.1.2/24 --- ra 198.18.1.1 \
#     host b: eth0 198.18.2.2/24 --- rb 198.18.2.1 -- router namespace (ip_forward 1, no multicast routing)
#     host c: eth0 198.18.3.2/24 --- rc 198.18.3.1 /
#
# 198.18.0.0/15 is the range set aside for benchmarking networks (RFC 2544): it is nobody's
# address. Each host has one route, 198.18.0.0/15 via its router address, and no default route.
# Multicast does not cross: the router forwards unicast only (no multicast routing daemon, and
# the kernel does not forward multicast without one), so every host sees only its own link's.
# An EXIT trap stops every launcher the test started, notes any process still left in a
# namespace (a failure), kills it, and deletes every namespace; hn_init first deletes whatever
# an earlier run of the same case left (namespaces named swarmnet-hosts-CASE-*).

hn_here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
hn_root=$(cd "$hn_here/../.." && pwd)

# shellcheck source=../support/shell.sh
source "$hn_root/tests/support/shell.sh"
hn_log() { test_log "hosts-$hn_case" "$@"; }
hn_fail() { test_fail "hosts-$hn_case" "$@"; }

# hn_ns HOST: the namespace of HOST (a, b, c, or r for the router).
hn_ns() { echo "swarmnet-hosts-$hn_case-$1"; }
# hn_addr HOST: the address of HOST (a: 198.18.1.2, b: 198.18.2.2, ...).
hn_addr() { echo "198.18.$(( $(printf '%d' "'$1") - 96 )).2"; }

hn_init() {
  hn_case=$1
  local build=${2:?hn_init needs the build tree}
  build=$(cd "$build" && pwd)
  hn_bin=$build/bin
  if [ "$(id -u)" -ne 0 ]; then
    echo "SKIPPED: hosts-$hn_case: network namespaces need root (CI runs as root)"
    exit 77
  fi
  command -v ip >/dev/null || hn_fail "the 'ip' command is missing (scripts/setup.sh --tests installs iproute2)"
  for p in swarm-world swarm-planner swarm-agent swarm-fault; do
    [ -x "$hn_bin/$p" ] || hn_fail "$hn_bin/$p is missing: build the tree first"
  done
  hn_out=$build/tests/hosts/$hn_case
  rm -rf "$hn_out"
  mkdir -p "$hn_out"
  hn_launchers=()
  hn_hosts_made=()
  hn_preclean
  # shellcheck source=../../scripts/lib.sh
  source "$hn_root/scripts/lib.sh"
  swarmnet_lease_domain hn_domain || hn_fail "no free DDS domain id"
  trap hn_cleanup EXIT
  trap 'exit 130' INT TERM
  hn_log "DDS domain $hn_domain, output $hn_out"
}

# hn_kill_ns NS: kills (KILL) every process left in the namespace; prints how many there were.
hn_kill_ns() {
  local pids
  pids=$(ip netns pids "$1" 2>/dev/null | tr '\n' ' ')
  [ -z "${pids// /}" ] || kill -KILL $pids 2>/dev/null
  echo "$pids" | wc -w
}

# Namespaces of this case left by an earlier run (killed before its trap ran).
hn_preclean() {
  local ns
  for ns in $(ip netns list 2>/dev/null | awk '{ print $1 }' | grep "^swarmnet-hosts-$hn_case-"); do
    hn_log "pre-clean: namespace $ns left by an earlier run: its processes killed, deleted"
    hn_kill_ns "$ns" >/dev/null
    ip netns delete "$ns" 2>/dev/null
  done
}

# hn_hosts HOST...: the router namespace and one namespace per HOST, linked as drawn above.
hn_hosts() {
  local r h i
  r=$(hn_ns r)
  ip netns add "$r" || hn_fail "ip netns add $r failed"
  hn_hosts_made+=(r)
  ip -n "$r" link set lo up
  ip netns exec "$r" sysctl -qw net.ipv4.ip_forward=1 || hn_fail "cannot enable forwarding in $r"
  for h in "$@"; do
    ip netns add "$(hn_ns "$h")" || hn_fail "ip netns add $(hn_ns "$h") failed"
    hn_hosts_made+=("$h")
    i=$(( $(printf '%d' "'$h") - 96 ))
    # Made in the router's namespace, the host's end moved straight into the host's: neither end
    # ever exists in this machine's own namespace.
    ip -n "$r" link add "r$h" type veth peer name eth0 netns "$(hn_ns "$h")" || hn_fail "veth r$h/eth0 failed"
    ip -n "$r" addr add "198.18.$i.1/24" dev "r$h"
    ip -n "$r" link set "r$h" up
    ip -n "$(hn_ns "$h")" link set lo up
    ip -n "$(hn_ns "$h")" addr add "$(hn_addr "$h")/24" dev eth0
    ip -n "$(hn_ns "$h")" link set eth0 up
    ip -n "$(hn_ns "$h")" route add 198.18.0.0/15 via "198.18.$i.1"
  done
  for h in "$@"; do
    for i in "$@"; do
      ip netns exec "$(hn_ns "$h")" ping -c 1 -W 2 "$(hn_addr "$i")" >/dev/null ||
        hn_fail "host $h cannot reach host $i ($(hn_addr "$i"))"
    done
    [ -z "$(ip -n "$(hn_ns "$h")" route show default)" ] || hn_fail "host $h has a default route"
  done
  hn_log "hosts $* up: $(for h in "$@"; do printf '%s=%s ' "$h" "$(hn_addr "$h")"; done)(router namespace $r)"
}

# hn_in HOST CMD...: CMD in HOST's namespace.
hn_in() {
  local h=$1
  shift
  ip netns exec "$(hn_ns "$h")" "$@"
}

# hn_bg HOST OUT CMD...: CMD in HOST's namespace in the background, its output in OUT; sets hn_pid
# (the command itself: ip netns exec execs it, so a TERM reaches it; a shell function run in the
# background would be a subshell that dies of it, leaving the command running).
hn_bg() {
  local h=$1 o=$2
  shift 2
  ip netns exec "$(hn_ns "$h")" "$@" >"$o" 2>&1 &
  hn_pid=$!
  hn_launchers+=("$hn_pid")
}

# hn_config HOST FILE ARGS...: make_dds_config.sh run in HOST's namespace, for its eth0.
hn_config() {
  local h=$1 f=$2
  shift 2
  hn_in "$h" bash "$hn_root/scripts/make_dds_config.sh" --interface eth0 --domain "$hn_domain" --out "$f" "$@" \
    2>>"$hn_out/dds-config.log" || { cat "$hn_out/dds-config.log" >&2; hn_fail "make_dds_config.sh on host $h failed"; }
}

# hn_launch HOST NAME ARGS...: run_swarm.sh ARGS in HOST's namespace, in the background (output in
# OUT/NAME.out); sets hn_pid.
hn_launch() {
  local h=$1 name=$2
  shift 2
  hn_bg "$h" "$hn_out/$name.out" bash "$hn_root/scripts/run_swarm.sh" "$@" --build-dir "${hn_bin%/bin}" --no-build
}

# hn_wait PID TIMEOUT_S: waits for a launcher (a child of this shell) to end; sets hn_rc to its
# exit code (124: still running after TIMEOUT_S).
hn_wait() {
  local pid=$1 end=$((SECONDS + $2))
  while kill -0 "$pid" 2>/dev/null; do
    if [ "$SECONDS" -ge "$end" ]; then hn_rc=124; return; fi
    sleep 0.1
  done
  wait "$pid"
  hn_rc=$?
}

# hn_seconds HH:MM:SS.mmm: seconds since midnight.
hn_seconds() { echo "$1" | awk -F: '{ printf "%.3f", $1 * 3600 + $2 * 60 + $3 }'; }

# hn_wait_text FILE REGEX TIMEOUT_S: waits until FILE has a line matching REGEX (grep -E).
hn_wait_text() {
  local end=$((SECONDS + $3))
  until grep -Eq -- "$2" "$1" 2>/dev/null; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.05
  done
}

hn_cleanup() {
  local rc=$? p h n left=""
  trap - EXIT INT TERM
  for p in "${hn_launchers[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${hn_launchers[@]}"; do
    hn_wait "$p" 20
    [ "$hn_rc" != 124 ] || kill -KILL "$p" 2>/dev/null
  done
  for h in "${hn_hosts_made[@]}"; do
    n=$(hn_kill_ns "$(hn_ns "$h")")
    [ "$n" -eq 0 ] || left+="host $h: $n process(es) "
    ip netns delete "$(hn_ns "$h")" 2>/dev/null
  done
  if [ -n "$left" ]; then
    echo "hosts-$hn_case: processes were left behind in the namespaces (killed): $left" >&2
    [ "$rc" -eq 0 ] && rc=1
  fi
  if ip netns list | grep -q "^swarmnet-hosts-$hn_case-"; then
    echo "hosts-$hn_case: a namespace could not be deleted" >&2
    [ "$rc" -eq 0 ] && rc=1
  fi
  test_end "hosts-$hn_case" "$rc" "output in $hn_out" 8 "$hn_out"/*.out
}

hn_expect() {
  [ "$2" = "$3" ] || hn_fail "$1 is '$2', expected '$3'"
  hn_log "ok: $1 = $2"
}
