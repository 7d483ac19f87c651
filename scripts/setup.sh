#!/usr/bin/env bash
# Installs what swarmnet needs from Debian 12 (idempotent). Run as root, or with sudo available.
#   scripts/setup.sh           the run set: what building and flying need (scripts/paper.sh)
#   scripts/setup.sh --tests   the run set and what the tests need (scripts/test.sh, so .ci/run)
set -euo pipefail
tests=0
case "${1:-}" in
  "") ;;
  --tests) tests=1 ;;
  -h|--help) sed -n 2,4p "$0"; exit 0 ;;
  *) echo "setup.sh: error: unknown option '$1' (only --tests)" >&2; exit 2 ;;
esac
# Building and flying: the compiler and build tools, Cyclone DDS (C) with its tools (idlc, ddsperf),
# the libraries of every binary, and openssl (run_swarm.sh --secure makes its DDS Security material
# with it: scripts/make_security.sh).
packages=(cmake ninja-build g++ pkg-config
          cyclonedds-dev cyclonedds-tools
          libeigen3-dev libboost-dev libboost-graph-dev libboost-program-options-dev
          libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev
          openssl)
if [ "$tests" -eq 1 ]; then
  packages+=(catch2                 # the unit and integration tests (Catch2 v2)
             clang libclang-rt-14-dev  # the libFuzzer targets (tests/fuzz)
             tcpdump                # the secure run's wire test
             iproute2 iputils-ping nftables  # the hosts tests: network namespaces as hosts (tests/hosts)
             chromium               # swarm-view's page in a real browser (tests/integration/test_view.cpp)
             libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless)  # the interop test (tools/interop: Fast DDS 2.9)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
sudo=()
[ "$(id -u)" -eq 0 ] || sudo=(sudo)
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
