# Shared helpers of the docker tests (sourced by test_*.sh, not run).
#
#   source lib.sh; dk_init NAME BUILD_DIR
#
# dk_init skips the test (exit 77) when no Docker daemon or no compose answers, builds the image
# from BUILD_DIR under a tag of the test's own, and gives the test its own compose project name,
# DDS domain id and output folder (BUILD_DIR/tests/docker/NAME). An EXIT trap saves every container's
# log into the output folder, then removes every container and network of the project and the tag,
# whether the test passed or not.

dk_here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
dk_root=$(cd "$dk_here/../.." && pwd)

# shellcheck source=../support/shell.sh
source "$dk_root/tests/support/shell.sh"
dk_log() { test_log "$dk_name" "$@"; }
dk_fail() { test_fail "$dk_name" "$@"; }

# dk_compose ARGS...: compose on the test's project (docker compose, or docker-compose); with
# dk_compose_files (more -f FILE) set before dk_init. dk_timeout S ARGS...: the same, killed after S s.
dk_compose() {
  "${dk_compose_cmd[@]}" -p "$dk_project" -f "$dk_root/docker/compose.yaml" "${dk_compose_files[@]}" "$@"
}
dk_timeout() {
  local s=$1
  shift
  timeout "$s" "${dk_compose_cmd[@]}" -p "$dk_project" -f "$dk_root/docker/compose.yaml" "${dk_compose_files[@]}" "$@"
}

dk_init() {
  dk_name=$1
  local build=${2:?dk_init needs the build tree}
  build=$(cd "$build" && pwd)
  if ! command -v docker >/dev/null 2>&1; then
    echo "SKIPPED: $dk_name: docker is not installed (docker tests need a Docker daemon)"
    exit 77
  fi
  if ! docker info >/dev/null 2>&1; then
    echo "SKIPPED: $dk_name: no Docker daemon answers 'docker info' (docker tests need one)"
    exit 77
  fi
  if docker compose version >/dev/null 2>&1; then
    dk_compose_cmd=(docker compose)
  elif command -v docker-compose >/dev/null 2>&1 && docker-compose version >/dev/null 2>&1; then
    dk_compose_cmd=(docker-compose)
  else
    echo "SKIPPED: $dk_name: neither 'docker compose' nor 'docker-compose' is installed"
    exit 77
  fi
  for p in swarm-world swarm-planner swarm-agent; do
    [ -x "$build/bin/$p" ] || dk_fail "$build/bin/$p is missing: build the tree first"
  done
  dk_compose_files=("${dk_compose_files[@]+"${dk_compose_files[@]}"}")
  dk_project="swarmnet-test-$dk_name-$$"
  dk_tag="swarmnet:test-$dk_name-$$"
  dk_out="$build/tests/docker/$dk_name"
  rm -rf "$dk_out"
  mkdir -p "$dk_out/out"
  # shellcheck source=../../scripts/lib.sh
  source "$dk_root/scripts/lib.sh"
  swarmnet_lease_domain dk_domain || dk_fail "no free DDS domain id"
  trap dk_cleanup EXIT
  trap 'exit 130' INT TERM

  export SWARM_IMAGE=$dk_tag SWARM_DOMAIN=$dk_domain SWARM_OUT=$dk_out/out
  export SWARM_SCENARIO=${SWARM_SCENARIO:-$dk_root/scenarios/paper2012.yaml}
  export SWARM_UID SWARM_GID
  SWARM_UID=$(id -u) SWARM_GID=$(id -g)
  export SWARM_LOG_LEVEL=${SWARM_LOG_LEVEL:-info}
  # Compose reads docker/.env when it exists; every setting it holds is given here instead.
  dk_log "project $dk_project, DDS domain $dk_domain, output $dk_out (compose: ${dk_compose_cmd[*]})"
  "$dk_root/docker/build.sh" "$build" --no-build --tag "$dk_tag" --no-env >"$dk_out/build.log" 2>&1 ||
    { cat "$dk_out/build.log" >&2; dk_fail "docker/build.sh failed"; }
}

# dk_containers: ids of every container of the project (running or not).
dk_containers() { docker ps -aq --filter "label=com.docker.compose.project=$dk_project"; }

dk_cleanup() {
  local rc=$? c name
  trap - EXIT INT TERM
  mkdir -p "$dk_out/logs"
  for c in $(dk_containers); do
    name=$(docker inspect -f '{{.Name}}' "$c" 2>/dev/null | sed 's|^/||')
    docker logs "$c" >"$dk_out/logs/${name:-$c}.log" 2>&1 || true
  done
  dk_compose down --volumes --remove-orphans --timeout 3 >"$dk_out/logs/down.log" 2>&1 || true
  # Whatever compose did not remove (containers made with docker run, a network left behind).
  for c in $(dk_containers); do docker rm -f "$c" >/dev/null 2>&1 || true; done
  for n in $(docker network ls -q --filter "label=com.docker.compose.project=$dk_project"); do
    docker network rm "$n" >/dev/null 2>&1 || true
  done
  local net_err=""
  net_err=$(docker network rm "${dk_project}_swarm" 2>&1 >/dev/null) || true
  docker rmi "$dk_tag" >/dev/null 2>&1 || true
  if [ -n "$(dk_containers)" ]; then
    echo "$dk_name: WARNING: could not remove every container of $dk_project" >&2
    [ "$rc" -eq 0 ] && rc=1
  elif docker network inspect "${dk_project}_swarm" >/dev/null 2>&1; then
    # No container is left, yet the daemon may still count an endpoint of one on the network
    # (a stale endpoint after many containers went at once: moby/moby#17217, #42119; only a
    # daemon restart clears it). That is the engine's bookkeeping, not a container of ours: said,
    # not failed. The next run picks another subnet (dk_pick_subnet skips the ones in use).
    if [ "$(docker network inspect -f '{{len .Containers}}' "${dk_project}_swarm" 2>/dev/null)" = 0 ] &&
       [[ "$net_err" == *"has active endpoints"* ]]; then
      echo "$dk_name: WARNING: the engine keeps network ${dk_project}_swarm with a stale endpoint and no container (moby/moby#17217); left as it is" >&2
    else
      echo "$dk_name: WARNING: could not remove network ${dk_project}_swarm: $net_err" >&2
      [ "$rc" -eq 0 ] && rc=1
    fi
  fi
  test_end "$dk_name" "$rc" "container logs in $dk_out/logs" 15 "$dk_out"/logs/*world*.log
}

# dk_container SERVICE INDEX: the id of the INDEX-th container of SERVICE (1-based).
dk_container() {
  docker ps -aq --filter "label=com.docker.compose.project=$dk_project" \
    --filter "label=com.docker.compose.service=$1" \
    --filter "label=com.docker.compose.container-number=$2" | head -n 1
}

# dk_wait_log CONTAINER REGEX TIMEOUT_S: waits until the container's log matches REGEX (grep -E).
dk_wait_log() {
  local c=$1 re=$2 end=$((SECONDS + $3))
  while :; do
    docker logs "$c" 2>&1 | grep -E -- "$re" >/dev/null && return 0  # no -q: docker logs must not die of SIGPIPE (pipefail)
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.2
  done
}

# dk_wait_exit CONTAINER TIMEOUT_S: waits for the container to exit; prints its exit code.
dk_wait_exit() {
  local c=$1 end=$((SECONDS + $2))
  while [ "$(docker inspect -f '{{.State.Running}}' "$c" 2>/dev/null)" = true ]; do
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.2
  done
  docker inspect -f '{{.State.ExitCode}}' "$c"
}

# dk_world_time: the latest simulated time the world reported in a progress line ("t = 5.0 s").
dk_world_time() {
  docker logs --tail 20 "$(dk_container world 1)" 2>&1 | sed -n 's/.*\] t = *\([0-9.]*\) s |.*/\1/p' | tail -n 1
}

# dk_wait_world_time T TIMEOUT_S: waits until the world's simulated time reaches T.
dk_wait_world_time() {
  local t=$1 end=$((SECONDS + $2)) now
  while :; do
    now=$(dk_world_time)
    [ -n "$now" ] && awk -v a="$now" -v b="$t" 'BEGIN { exit !(a >= b) }' && return 0
    [ "$SECONDS" -lt "$end" ] || return 1
    sleep 0.2
  done
}

# dk_pick_subnet VAR: sets VAR to a /24 (10.213.X.0/24) that overlaps no docker network and no
# route of this machine, for a test that needs fixed container addresses.
dk_pick_subnet() {
  local used x i
  used=$(docker network inspect $(docker network ls -q) -f '{{range .IPAM.Config}}{{.Subnet}} {{end}}' 2>/dev/null)
  used+=" $(ip -4 route show 2>/dev/null | awk '$1 ~ /^[0-9.]+\/[0-9]+$/ {print $1}' | tr '\n' ' ')"
  for ((i = 0; i < 250; i++)); do
    x=$(( (dk_domain + i) % 250 + 1 ))
    # overlap: a used a.b.c.d/n with n <= 24 whose first n bits are those of 10.213.x.0
    if echo "$used" | tr ' ' '\n' | awk -F'[./]' -v x="$x" '
        function ip(a, b, c, d) { return ((a * 256 + b) * 256 + c) * 256 + d }
        NF == 5 {
          n = ($5 < 24) ? $5 : 24; m = 2 ^ (32 - n)
          if (int(ip($1, $2, $3, $4) / m) == int(ip(10, 213, x, 0) / m)) found = 1
        }
        END { exit !found }'; then
      continue
    fi
    printf -v "$1" '10.213.%s.0/24' "$x"
    return 0
  done
  return 1
}

# dk_agent_uav CONTAINER: the UAV id the agent flies (from its "mission ...: UAV N of M" line).
dk_agent_uav() {
  docker logs "$1" 2>&1 | sed -n 's/.*: UAV \([0-9]*\) of [0-9]*.*/\1/p' | tail -n 1
}

# report_top KEY, report_uav ID KEY: of the test's report.json (tests/support/shell.sh).
report_top() { report_json_top "$dk_out/out/report.json" "$1"; }
report_uav() { report_json_uav "$dk_out/out/report.json" "$1" "$2"; }

# report_statuses: "id:status" of every UAV, for messages.
report_statuses() {
  local n id out=""
  n=$(report_top uav_count)
  for ((id = 1; id <= n; id++)); do out+="$id:$(report_uav "$id" status) "; done
  echo "$out"
}

# dk_expect WHAT ACTUAL EXPECTED: fails the test unless ACTUAL equals EXPECTED.
dk_expect() {
  [ "$2" = "$3" ] || dk_fail "$1 is '$2', expected '$3'"
  dk_log "ok: $1 = $2"
}

# dk_fly WHAT: compose up with ten agents in the foreground until the world ends (240 s at most);
# sets world (its container) and world_rc (its exit code).
dk_fly() {
  dk_log "compose up --scale agent=10 ($1)"
  dk_timeout 240 up --scale agent=10 --no-color >"$dk_out/compose-up.log" 2>&1
  [ $? -ne 124 ] || dk_fail "compose up did not end within 240 s"
  world=$(dk_container world 1)
  [ -n "$world" ] || dk_fail "no world container"
  world_rc=$(docker inspect -f '{{.State.ExitCode}}' "$world")
}

# dk_expect_paper_flown: the world's exit code 0, and a report of the paper's ten UAVs all arrived,
# no threat entry, no collision, success.
dk_expect_paper_flown() {
  dk_log "world exit code $world_rc; UAVs: $(report_statuses)"
  dk_expect "world exit code" "$world_rc" 0
  dk_expect arrived_count "$(report_top arrived_count)" 10
  dk_expect threat_entries_total "$(report_top threat_entries_total)" 0
  dk_expect collisions "$(report_top collisions)" 0
  dk_expect success "$(report_top success)" true
}

# dk_expect_all_ended: no container of the project still runs (each ended by itself with the run).
dk_expect_all_ended() {
  local c
  for c in $(dk_containers); do
    [ "$(docker inspect -f '{{.State.Running}}' "$c")" = false ] ||
      dk_fail "container $(docker inspect -f '{{.Name}}' "$c") still runs after the world ended"
  done
  dk_log "every container ended by itself"
}
