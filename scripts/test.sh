#!/usr/bin/env bash
# The whole test suite, from a fresh Debian 12 machine: install, build, run every test
# (labels unit, integration, fault, fuzz, security, interop, view, docker; docker tests skip themselves
# without a daemon, interop ones without Fast DDS, view ones without Chromium), then build a second
# tree with AddressSanitizer and UndefinedBehaviorSanitizer (-DSWARMNET_SANITIZE=address,undefined)
# and run the unit tests and the integration tests labelled "sanitize" (mission, faults, rogue,
# bad input, campaign, the DDS layer) in it: a finding stops the process that has it, and the test
# fails. SWARMNET_SANITIZE_TESTS=0 skips that second stage; arguments go to the first ctest.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${SWARMNET_BUILD_DIR:-$root/build}
"$root/scripts/setup.sh" --tests
# shellcheck source=lib.sh
source "$root/scripts/lib.sh"
echo "test: building in $build"
# A tree configured by the run set (scripts/paper.sh: no Catch2, no Fast DDS) is configured again
# now that the test set is installed: the tests and the interop reader come in.
if [ -f "$build/CMakeCache.txt" ] && [ ! -d "$build/tests" ]; then
  cmake "$build" >/dev/null
fi
swarmnet_build "$build"
cd "$build"
ctest --output-on-failure --timeout 600 -j "$(nproc)" "$@"

[ "${SWARMNET_SANITIZE_TESTS:-1}" = 0 ] && exit 0
asan=${SWARMNET_ASAN_BUILD_DIR:-$root/build-asan}
echo "test: building the ASan+UBSan tree in $asan"
swarmnet_build "$asan" -DSWARMNET_SANITIZE=address,undefined
cd "$asan"
# halt_on_error: the first finding ends the process (UBSan: also -fno-sanitize-recover=all), and
# abort_on_error makes that end a SIGABRT after the report: a crash, as the launcher tells crashes
# (processes.json, the report). handle_segv=0: a segfault stays a SIGSEGV, as in the plain tree.
# detect_leaks: a leak at exit is a finding too. The 100-process test is left to the plain tree
# (100 sanitized processes on 2 cores starve their own 1 s leases).
export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:handle_segv=0:detect_leaks=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
ctest --output-on-failure --timeout 1200 -j "$(nproc)" -L "unit|sanitize" -E "^100 UAV processes"
