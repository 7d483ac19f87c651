# Helpers of the shell tests (sourced by tests/docker/lib.sh and tests/hosts/lib.sh): their log
# lines, and reading the world's report.json without jq or python (pretty-printed, two spaces a
# level).

# test_log NAME MESSAGE...: a timestamped line of test NAME; test_fail NAME MESSAGE...: the same as
# a failure on stderr, and exit 1.
test_log() { local n=$1; shift; echo "[$(date +%H:%M:%S)] $n: $*"; }
test_fail() { local n=$1; shift; echo "[$(date +%H:%M:%S)] $n: FAIL: $*" >&2; exit 1; }

# test_end NAME RC WHERE LINES FILE...: a test's closing line (PASS, or failed with the last LINES
# of each FILE), then exit RC (77, skipped: said when it was decided).
test_end() {
  local n=$1 rc=$2 where=$3 lines=$4
  shift 4
  if [ "$rc" -eq 0 ]; then
    test_log "$n" "PASS ($where)"
  elif [ "$rc" -ne 77 ]; then
    echo "$n: failed (rc $rc); $where:" >&2
    tail -n "$lines" "$@" >&2 2>/dev/null || true
  fi
  exit "$rc"
}

# report_json_top FILE KEY: a top-level scalar ("arrived_count" -> 10).
report_json_top() {
  sed -n "s/^  \"$2\": \(.*\)/\1/p" "$1" | head -n 1 | sed 's/,$//; s/^"//; s/"$//'
}

# report_json_uav FILE ID KEY: a scalar of UAV ID's entry in "uavs" ("status" -> arrived).
report_json_uav() {
  awk -v want="$2" -v key="$3" '
    /^  "uavs": \[/ { in_uavs = 1; next }
    in_uavs && /^  \]/ { exit }
    in_uavs && /^    \{/ { id = ""; delete v; next }
    in_uavs && /^      "/ {
      line = $0; sub(/^      "/, "", line)
      k = line; sub(/".*/, "", k)
      val = line; sub(/^[^"]*": /, "", val); sub(/,$/, "", val); gsub(/^"|"$/, "", val)
      v[k] = val
      if (k == "id") id = val
    }
    in_uavs && /^    \}/ { if (id == want) { print v[key]; exit } }
  ' "$1"
}
