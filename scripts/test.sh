#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: install, build, run every test
# (labels unit, integration, fault, fuzz, security, interop, view, docker; docker tests skip themselves
# without a daemon, interop ones without Fast DDS, view ones without Chromium).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SWARMNET_BUILD_DIR:-$root/build}
"$root/scripts/setup.sh"
# shellcheck source=lib.sh
source "$root/scripts/lib.sh"
echo "test: building in $build"
swarmnet_build "$build"
cd "$build"
ctest --output-on-failure --timeout 600 -j "$(nproc)" "$@"
