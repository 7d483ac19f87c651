#!/usr/bin/env bash
# Installs what swarmnet needs from Debian 12 (idempotent). Run as root, or with sudo available.
set -euo pipefail
packages=(cmake ninja-build g++ pkg-config
          cyclonedds-dev cyclonedds-tools
          libeigen3-dev libboost-dev libboost-graph-dev libboost-program-options-dev
          libspdlog-dev libyaml-cpp-dev nlohmann-json3-dev catch2
          clang libclang-rt-14-dev
          openssl tcpdump    # DDS Security material (scripts/make_security.sh) and the wire test
          chromium           # swarm-view's page in a real browser (tests/integration/test_view.cpp)
          libfastrtps-dev libfastcdr-dev fastddsgen default-jre-headless)  # the interop test (tools/interop: Fast DDS 2.9)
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
