#!/usr/bin/env bash
# docker test 6: the live view as a compose service (profile `view`): the page and the run as JSON on
# the host's loopback port while the containers fly the paper's scenario in real time; the UAVs move
# between two reads; the view outlives the run and is stopped by `down`.
#   tests/docker/test_view.sh BUILD_DIR
set -uo pipefail
dk_compose_files=(-f "$(dirname "$0")/compose.realtime.yaml")
source "$(dirname "$0")/lib.sh"
dk_init view "${1:?usage: test_view.sh BUILD_DIR}"
command -v curl >/dev/null || dk_fail "curl is needed"

# A free port on the host's loopback for the view.
port=""
for p in $(seq $((20000 + $$ % 20000)) $((20100 + $$ % 20000))); do
  if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then port=$p; break; fi
done
[ -n "$port" ] || dk_fail "no free port"
export SWARM_VIEW_PORT=$port

dk_log "compose --profile view up -d --scale agent=10 (view on 127.0.0.1:$port)"
dk_timeout 120 --profile view up -d --scale agent=10 --no-color >"$dk_out/compose-up.log" 2>&1 ||
  { cat "$dk_out/compose-up.log" >&2; dk_fail "compose up failed"; }
world=$(dk_container world 1)
[ -n "$world" ] || dk_fail "no world container"

# run_json FILE: GET /api/run into FILE; true when it holds a frame of 10 UAVs.
run_json() {
  curl -s --max-time 5 "http://127.0.0.1:$port/api/run" -o "$1" || return 1
  python3 - "$1" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
sys.exit(0 if d and d.get("frame") and len(d["frame"]["uavs"]) == 10 else 1)
PY
}
end=$((SECONDS + 90))
until run_json "$dk_out/run1.json"; do
  [ "$SECONDS" -lt "$end" ] || dk_fail "the view showed no frame of 10 UAVs within 90 s"
  sleep 0.5
done
dk_log "ok: the view serves the run: $(python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); print(d["scenario"], "t =", d["frame"]["t"])' "$dk_out/run1.json")"
page=$(curl -s --max-time 5 "http://127.0.0.1:$port/")
grep -q '<script src="view.js"></script>' <<<"$page" || dk_fail "GET / is not the page"
dk_expect "GET /nope" "$(curl -s -o /dev/null -w '%{http_code}' --max-time 5 "http://127.0.0.1:$port/nope")" 404
# One simulated second later, every UAV has moved.
t1=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["frame"]["t"])' "$dk_out/run1.json")
end=$((SECONDS + 30))
while :; do
  run_json "$dk_out/run2.json" && python3 - "$dk_out/run2.json" "$t1" <<'PY' && break
import json, sys
sys.exit(0 if json.load(open(sys.argv[1]))["frame"]["t"] >= float(sys.argv[2]) + 1.0 else 1)
PY
  [ "$SECONDS" -lt "$end" ] || dk_fail "the view's clock did not advance by 1 s within 30 s"
  sleep 0.5
done
moved=$(python3 - "$dk_out/run1.json" "$dk_out/run2.json" <<'PY'
import json, math, sys
a = {u[0]: u for u in json.load(open(sys.argv[1]))["frame"]["uavs"]}
b = {u[0]: u for u in json.load(open(sys.argv[2]))["frame"]["uavs"]}
print(sum(1 for i in a if i in b and math.hypot(b[i][1] - a[i][1], b[i][2] - a[i][2]) > 1.0))
PY
)
dk_expect "UAVs that moved in a simulated second" "$moved" 10

rc=$(dk_wait_exit "$world" 180) || dk_fail "the world did not end within 180 s"
dk_expect "world exit code" "$rc" 0
# After the run: the view is still up and shows the end.
run_json "$dk_out/run3.json" || dk_fail "the view no longer serves after the run"
dk_expect "phase after the run" "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["phase"])' "$dk_out/run3.json")" finished
