# Shared shell helpers of the scripts (sourced, not run).

# swarmnet_root: the repository root.
swarmnet_root() { cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd; }

# swarmnet_build DIR [CMAKE_ARGS...]: configure (once, with CMAKE_ARGS) and build the tree into DIR.
# With SWARMNET_TARGETS set (names, space-separated), only those targets and what they need are
# built: run_swarm.sh builds the binaries it starts, not the tests and tools (a fresh machine's
# scripts/paper.sh then compiles about half the sources).
swarmnet_build() {
  local root build
  root=$(swarmnet_root)
  build=$1
  shift
  if [ ! -f "$build/CMakeCache.txt" ]; then
    local gen=()
    command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
    cmake -S "$root" -B "$build" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo "$@" >/dev/null || return 1
  fi
  local targets=()
  [ -z "${SWARMNET_TARGETS:-}" ] || read -r -a targets <<<"--target $SWARMNET_TARGETS"
  cmake --build "$build" --parallel "$(nproc)" "${targets[@]}" >/dev/null ||
    { cmake --build "$build" "${targets[@]}" 2>&1 | tail -30; return 1; }
}

# swarmnet_lease_domain VAR: picks a DDS domain id no other run on this machine holds, and keeps
# it (an flock on a file under /tmp) for as long as this shell lives. Sets VAR to the id.
swarmnet_lease_domain() {
  local var=$1 dir=/tmp/swarmnet-domains start i d
  mkdir -p "$dir"
  # 20..99: the domain's ports (7400 + 250 d + 0..11 + 2 x participant index) stay below 32768, out
  # of Linux's ephemeral range, where another process's socket can hold one ("address in use").
  start=$(( ($$ % 80) + 20 ))
  for ((i = 0; i < 80; i++)); do
    d=$(( (start - 20 + i) % 80 + 20 ))
    exec {fd}>"$dir/$d.lock"
    if flock -n "$fd"; then
      printf -v "$var" '%s' "$d"
      return 0
    fi
    exec {fd}>&-
  done
  echo "no free DDS domain id in 20..99" >&2
  return 1
}

# swarmnet_ddsperf_rtt DOMAIN DIR [SECONDS]: Cyclone's own ddsperf ping/pong round trip on loopback
# for SECONDS (default 5) on DOMAIN (logs in DIR/ping.log, DIR/pong.log); prints the mean [us] of
# the per-second means after the first (warm-up), or nothing when none was measured.
swarmnet_ddsperf_rtt() {
  local domain=$1 dir=$2 secs=${3:-5} pong
  ddsperf -i "$domain" -D $((secs + 2)) pong waitset >"$dir/pong.log" 2>&1 &
  pong=$!
  ddsperf -i "$domain" -D "$secs" -Qminmatch:1 -Qinitwait:5 ping waitset >"$dir/ping.log" 2>&1 || true
  wait "$pong" 2>/dev/null || true
  swarmnet_ddsperf_mean "$dir/ping.log"
}

# swarmnet_ddsperf_mean PING_LOG: the mean [us] of a ddsperf ping's per-second mean round trips
# after the first (warm-up), or the only one, or nothing when none was measured.
swarmnet_ddsperf_mean() {
  awk '/ mean [0-9.]+us/ { for (i = 1; i <= NF; i++) if ($i == "mean") { v = $(i+1); sub("us", "", v); n++; if (n > 1) { s += v; m++ } } }
       END { if (m > 0) printf "%.3f", s / m; else if (n > 0) printf "%.3f", v }' "$1"
}
