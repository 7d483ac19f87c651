#!/usr/bin/env bash
# Builds a fuzz target with clang (libFuzzer + ASan + UBSan) in its own build folder and runs it
# for a bounded time. Exit 0 only if the fuzzer ran and found nothing.
#   tests/fuzz/run_fuzz.sh [BUILD_DIR [TARGET]]   (default: build/fuzz-build fuzz_scenario)
# TARGET: fuzz_scenario (the scenario loader), fuzz_wire (the checks on received samples) or
# fuzz_slots (the slot protocol's core, driven as the world drives it).
# Environment: SWARMNET_FUZZ_SECONDS (default 60): how long the fuzzer runs.
# The CTest tests `fuzz_scenario`, `fuzz_wire` and `fuzz_slots` (label fuzz) run this script with <build>/fuzz-build.
set -uo pipefail

root=$(cd "$(dirname "$0")/../.." && pwd)
dir=${1:-$root/build/fuzz-build}
target=${2:-fuzz_scenario}
mkdir -p "$dir" && dir=$(cd "$dir" && pwd)
seconds=${SWARMNET_FUZZ_SECONDS:-60}
fail() { echo "fuzz: FAIL: $*" >&2; exit 1; }

case "$target" in fuzz_scenario|fuzz_wire|fuzz_slots) ;; *) fail "TARGET must be fuzz_scenario, fuzz_wire or fuzz_slots, got '$target'" ;; esac
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]] || fail "SWARMNET_FUZZ_SECONDS must be a whole number of seconds >= 1, got '$seconds'"
command -v clang++ >/dev/null 2>&1 ||
  fail "clang++ is not installed; the fuzzer needs clang and its libFuzzer runtime (scripts/setup.sh installs them: apt-get install clang libclang-rt-14-dev)"
major=$(clang++ -dumpversion | cut -d. -f1)

# libFuzzer's runtime is not part of the clang package on Debian: probe for it with a tiny target.
mkdir -p "$dir/probe"
printf '#include <cstddef>\n#include <cstdint>\nextern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n' >"$dir/probe/probe.cpp"
if ! clang++ -fsanitize=fuzzer,address,undefined "$dir/probe/probe.cpp" -o "$dir/probe/probe" 2>"$dir/probe/probe.log"; then
  cat "$dir/probe/probe.log" >&2
  fail "clang++ $major cannot link -fsanitize=fuzzer,address,undefined: the libFuzzer/sanitizer runtime is missing (apt-get install libclang-rt-$major-dev)"
fi

gen=()
command -v ninja >/dev/null 2>&1 && gen=(-G Ninja)
if [ ! -f "$dir/CMakeCache.txt" ]; then
  CC=clang CXX=clang++ cmake -S "$root/tests/fuzz" -B "$dir" "${gen[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo >"$dir/configure.log" 2>&1 ||
    { cat "$dir/configure.log" >&2; fail "configuring $dir with clang failed"; }
fi
cmake --build "$dir" --target "$target" >"$dir/build-$target.log" 2>&1 ||
  { tail -40 "$dir/build-$target.log" >&2; fail "building $target failed"; }

# Seeds: every shipped scenario, every bad-input fixture, and the hand-written corpus. The fuzzer
# writes what it finds into a fresh working corpus in the build folder, never into the sources.
work="$dir/run-$target"
rm -rf "$work"
mkdir -p "$work/corpus" "$work/seeds" "$work/artifacts"
shopt -s nullglob
dict=()
if [ "$target" = fuzz_scenario ]; then
  for f in "$root"/scenarios/*.yaml "$root"/tests/data/bad/*.yaml "$root"/tests/fuzz/corpus/*; do
    cp "$f" "$work/seeds/$(basename "$(dirname "$f")")-$(basename "$f")"
  done
  dict=(-dict="$root/tests/fuzz/scenario.dict")
else
  # fuzz_wire and fuzz_slots read their input field by field: a few fixed byte patterns start them off.
  for i in 0 1 2 3 4 5; do
    printf 'seed %d: 0123456789 abcdefghijklmnopqrstuvwxyz %d ~\377\001\200' "$i" $((i * 7919 + 13)) >"$work/seeds/seed-$i"
  done
fi
nseeds=$(find "$work/seeds" -type f | wc -l)
[ "$nseeds" -gt 0 ] || fail "no seed files found"

# Symbolized reports need llvm-symbolizer (package llvm-$major); without it they still fail the test.
if ! command -v llvm-symbolizer >/dev/null 2>&1; then
  if [ -x "/usr/lib/llvm-$major/bin/llvm-symbolizer" ]; then
    export ASAN_SYMBOLIZER_PATH="/usr/lib/llvm-$major/bin/llvm-symbolizer"
  else
    echo "fuzz: note: no llvm-symbolizer (apt-get install llvm-$major): a crash report would show addresses only"
  fi
fi

echo "fuzz: running $target for ${seconds}s from $nseeds seeds (log: $work/fuzz.log)"
# A 64 MB ASan quarantine (default 256 MB, which took the run to ~830 MB RSS in 60 s) keeps memory down.
(cd "$work" && ASAN_OPTIONS=abort_on_error=1:detect_leaks=1:quarantine_size_mb=64 UBSAN_OPTIONS=print_stacktrace=1 \
  "$dir/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 \
  "${dict[@]}" -artifact_prefix="$work/artifacts/" -print_final_stats=1 \
  corpus seeds >"$work/fuzz.log" 2>&1)
rc=$?
grep -E '^#[0-9]+[[:space:]]+(INITED|DONE)' "$work/fuzz.log" | sed 's/^/fuzz: /'
grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$work/fuzz.log" | sed 's/^/fuzz: /'
artifacts=("$work"/artifacts/*)
if [ "$rc" -ne 0 ] || [ ${#artifacts[@]} -gt 0 ]; then
  tail -60 "$work/fuzz.log" >&2
  for a in "${artifacts[@]}"; do echo "fuzz: input that fails: $a (reproduce: $dir/$target $a)" >&2; done
  fail "the fuzzer found a problem (exit code $rc)"
fi
grep -qE '^#[0-9]+[[:space:]]+DONE' "$work/fuzz.log" || { tail -30 "$work/fuzz.log" >&2; fail "the fuzzer did not run to its end"; }
echo "fuzz: passed: no crash, no sanitizer report, no broken invariant in ${seconds}s"
