#!/usr/bin/env bash
# ThreadSanitizer over the threaded parts (issue 23): builds a tree with -DSWARMNET_SANITIZE=thread
# and runs, in it, the unit tests and the integration tests whose processes have more than one
# thread at work: the DDS layer's listeners (Cyclone's receive thread under the app's lock), K UAVs
# in one agent process (every process layout, lock-step), the world killed and back (the shutdown
# watcher and the agents' world-gone path), an agent killed, and the live view's HTTP server and
# event stream (headless Chromium). A finding stops the process that has it (halt_on_error, exit
# code 66), so the test that ran it fails; every report is collected from the tests' logs.
#   bench/tsan.sh [--build-dir DIR] [--out DIR]     (default build dir: build-tsan)
# Not in .ci/run: the TSan tree's build and these tests take about as long as the ASan stage
# (docs/performance.md has the figure). Writes OUT/tsan.txt; exit 0 only if every test passed
# and no report was found.
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
die() { echo "tsan.sh: error: $*" >&2; exit 2; }
build="$root/build-tsan" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) sed -n 2,13p "$0"; exit 0 ;;
    *) die "unknown option '$1'" ;;
  esac
done
out=${out:-$root/bench/results/tsan-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
# shellcheck source=../scripts/lib.sh
source "$root/scripts/lib.sh"
t0=$(date +%s)
swarmnet_build "$build" -DSWARMNET_SANITIZE=thread >"$out/build.log" 2>&1 || { tail -30 "$out/build.log" >&2; die "the TSan build failed"; }
t1=$(date +%s)
# halt_on_error: the first report ends the process; second_deadlock_stack: both stacks of a
# lock-order inversion. Cyclone itself is not instrumented: its own threads' hand-offs through its
# mutexes are seen (pthread is intercepted), those through its atomics are not.
# bench/tsan.supp: the reports inside Cyclone itself (not instrumented), left out.
export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:history_size=4:suppressions=$root/bench/tsan.supp:${TSAN_OPTIONS:-}"
# Reports are gathered from the tests' logs below: the logs of an earlier run must not count.
rm -rf "$build/test-output"
tests='^(a data-available listener|an exception in a data-available listener|paper scenario in lock-step|lock-step trajectories are byte-identical whatever the process layout|kill -9 of one agent|world killed|the replay serves|swarm-view refuses|the live view draws)'
(cd "$build" && ctest --output-on-failure --timeout 1800 -j 1 -L unit) >"$out/unit.log" 2>&1
unit_rc=$?
(cd "$build" && ctest --output-on-failure --timeout 1800 -j 1 -R "$tests") >"$out/integration.log" 2>&1
int_rc=$?
t2=$(date +%s)
reports=$(grep -rl "WARNING: ThreadSanitizer" "$build/test-output" "$out" 2>/dev/null | sort -u)
{
  echo "tsan: $(date -u +%Y-%m-%d), $(nproc) cores; build $((t1 - t0)) s, tests $((t2 - t1)) s"
  grep -E "tests passed|tests failed" "$out/unit.log" | sed 's/^/tsan: unit: /'
  grep -E "tests passed|tests failed" "$out/integration.log" | sed 's/^/tsan: integration: /'
  grep -E "^\s+[0-9]+ - " "$out/unit.log" "$out/integration.log" | sed 's/^/tsan: failed: /'
  if [ -n "$reports" ]; then
    echo "tsan: reports in:"
    for f in $reports; do echo "tsan:   $f"; grep -m 3 -A 12 "WARNING: ThreadSanitizer" "$f" | sed 's/^/tsan:     /'; done
  else
    echo "tsan: no ThreadSanitizer report"
  fi
} | tee "$out/tsan.txt"
[ "$unit_rc" -eq 0 ] && [ "$int_rc" -eq 0 ] && [ -z "$reports" ]
