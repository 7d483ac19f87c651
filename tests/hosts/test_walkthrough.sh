#!/usr/bin/env bash
# docs/hosts.md, run: every line `alpha$ CMD` or `beta$ CMD` of its code blocks is run, in the
# order written, on host a (alpha, 198.18.1.2) or host b (beta, 198.18.2.2) of tests/hosts/lib.sh,
# with HOME the host's own folder and the repository as the working directory. A command ending
# in ' &' runs in the background; `wait` waits for that host's background commands and fails on a
# non-zero one; any other command must exit 0. The test's own DDS domain replaces 42 (and the
# ports with it); run_swarm.sh gets --no-build and the test's build tree. Then: the walk-through's
# flights succeeded (the reports), and the configuration the page shows is what make_dds_config.sh
# writes for alpha.
#   tests/hosts/test_walkthrough.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/lib.sh"
build=${1:?usage: test_walkthrough.sh BUILD_DIR}
hn_init walkthrough "$build"
doc=$hn_root/docs/hosts.md
hn_hosts a b
command -v nft >/dev/null || hn_fail "nft is missing (scripts/setup.sh --tests installs nftables)"

# The page's domain 42 and its ports (PB + DG d + 10 .. + 11 + 2 x 10), and this run's.
lo42=$((7400 + 250 * 42 + 10)) hi42=$((7400 + 250 * 42 + 11 + 20))
lo=$((7400 + 250 * hn_domain + 10)) hi=$((7400 + 250 * hn_domain + 11 + 20))
grep -q "UDP $lo42-$hi42" "$doc" || hn_fail "docs/hosts.md does not name the ports $lo42-$hi42 of domain 42"
declare -A bg=()
n=0
while IFS= read -r line; do
  host=${line%%\$*}
  cmd=${line#*\$ }
  case "$host" in alpha) h=a ;; beta) h=b ;; *) continue ;; esac
  cmd=${cmd//--domain 42/--domain $hn_domain}
  cmd=${cmd//-i 42 /-i $hn_domain }
  cmd=${cmd//$lo42-$hi42/$lo-$hi}
  bgnd=0
  [[ "$cmd" != *" &" ]] || { bgnd=1; cmd=${cmd% &}; }
  [[ "$cmd" != scripts/run_swarm.sh* ]] || cmd+=" --build-dir ${hn_bin%/bin} --no-build"
  mkdir -p "$hn_out/$host"
  n=$((n + 1))
  log="$hn_out/$n-$host.out"
  echo "$host\$ $cmd" >"$log"
  if [ "$cmd" = wait ]; then
    for p in ${bg[$h]:-}; do
      hn_wait "$p" 300
      [ "$hn_rc" = 0 ] || { tail -n 5 "$hn_out"/*-"$host".out.bg >&2; hn_fail "a background command on $host ended with $hn_rc"; }
    done
    bg[$h]=""
    hn_log "ok: $host\$ wait"
  elif [ "$bgnd" -eq 1 ]; then
    hn_bg "$h" "$log.bg" env HOME="$hn_out/$host" bash -c "cd '$hn_root' && $cmd"
    bg[$h]+=" $hn_pid"
    hn_log "started: $host\$ $cmd &"
  else
    ip netns exec "$(hn_ns "$h")" env HOME="$hn_out/$host" bash -c "cd '$hn_root' && $cmd" >>"$log" 2>&1 ||
      { tail -n 5 "$log" >&2; hn_fail "$host\$ $cmd: exit code $?"; }
    hn_log "ok: $host\$ $cmd"
  fi
done < <(awk '/^```/ { inside = !inside; next } inside && /^(alpha|beta)\$ / { print }' "$doc")
[ "$n" -ge 10 ] || hn_fail "docs/hosts.md has only $n commands for alpha and beta"
for h in a b; do
  for p in ${bg[$h]:-}; do hn_wait "$p" 120; done
done

# The outcomes: the plain and the secure flight succeeded, on alpha's reports.
for run in run run-secure; do
  r=$hn_out/alpha/$run/report.json
  [ -f "$r" ] || hn_fail "no report in alpha's ~/$run"
  hn_expect "$run: arrived_count" "$(report_json_top "$r" arrived_count)" 10
  hn_expect "$run: success" "$(report_json_top "$r" success)" true
done
grep -q "every agent ended with the run" "$hn_out"/*-beta.out.bg || hn_fail "beta's launcher did not say its agents ended with the run"
grep -q " mean [0-9.]*us" "$hn_out"/*-alpha.out || hn_fail "alpha's ddsperf ping measured no round trip"
# The page shows what the script writes (for domain 42).
hn_in a bash "$hn_root/scripts/make_dds_config.sh" --interface eth0 --peers 198.18.1.2,198.18.2.2 --processes 3 \
  --peer-processes 10 --domain 42 >"$hn_out/alpha-42.xml" || hn_fail "make_dds_config.sh for domain 42 failed"
diff <(awk '/^```xml/ { inside = 1; next } /^```/ { inside = 0 } inside' "$doc") "$hn_out/alpha-42.xml" >"$hn_out/xml.diff" ||
  { head -n 10 "$hn_out/xml.diff" >&2; hn_fail "the configuration in docs/hosts.md is not what make_dds_config.sh writes"; }
hn_log "ok: the configuration in docs/hosts.md is make_dds_config.sh's, byte for byte"
# The control: the firewall is what let the swarm in. Without beta's rule for the range (the same
# chain, policy drop), alpha's ping finds no pong on beta.
ip netns exec "$(hn_ns b)" nft flush chain inet filter input || hn_fail "cannot flush beta's input chain"
ip netns exec "$(hn_ns b)" nft add rule inet filter input iif lo accept
hn_bg b "$hn_out/closed-pong.log" env CYCLONEDDS_URI="file://$hn_out/beta/beta.xml" ddsperf -i "$hn_domain" -D 5 pong
if hn_in a env CYCLONEDDS_URI="file://$hn_out/alpha/alpha.xml" ddsperf -i "$hn_domain" -D 3 -Qminmatch:1 -Qinitwait:3 ping \
    >"$hn_out/closed-ping.log" 2>&1; then
  hn_fail "ddsperf found beta's pong with beta's swarm rule removed: the firewall was not what let DDS in"
fi
hn_log "ok: without beta's rule for UDP $lo-$hi, alpha finds nobody on beta"
