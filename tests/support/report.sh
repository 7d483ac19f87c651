# Reading the world's report.json from a shell test, without jq or python (sourced by
# tests/docker/lib.sh and tests/hosts/lib.sh). The report is pretty-printed, two spaces a level.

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
