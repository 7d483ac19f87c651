#!/usr/bin/env bash
# The live view at swarm sizes (issue 12): a realtime run of N UAVs with swarm-view beside it
# (scripts/run_swarm.sh --view), read over a window of the flight by two clients at once:
#   - a stream client (the view's server-sent events, as the page reads them): messages, frames
#     (distinct ticks) and bytes a second, against the world's ticks in the same window;
#   - headless Chromium on the page: frames the page drew a second (its body[data-frames]), and
#     how many UAVs it drew;
# and the view process's CPU over the window. Ratios in one run: frames streamed / world ticks
# (1 = every tick; the stream sends at most 30 a second), frames drawn / frames streamed.
#   bench/view.sh [--sizes "10 200"] [--window S] [--build-dir DIR] [--out DIR]
# N >= 50 fly 50 UAVs per agent process. Builds nothing; needs python3 and chromium.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
usage() { echo "usage: bench/view.sh [--sizes \"10 200\"] [--window S] [--build-dir DIR] [--out DIR]"; }
die() { echo "view.sh: error: $*" >&2; exit 2; }
sizes="10 200" window=8 build="$root/build" out=""
while [ $# -gt 0 ]; do
  case $1 in
    --sizes) [ $# -ge 2 ] || die "--sizes needs a list"; sizes=$2; shift 2 ;;
    --window) [ $# -ge 2 ] || die "--window needs seconds"; window=$2; shift 2 ;;
    --build-dir) [ $# -ge 2 ] || die "--build-dir needs a folder"; build=$2; shift 2 ;;
    --out) [ $# -ge 2 ] || die "--out needs a folder"; out=$2; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    *) usage >&2; die "unknown option '$1'" ;;
  esac
done
[[ "$window" =~ ^[1-9][0-9]*$ ]] || die "--window must be a whole number of seconds >= 1"
[ -x "$build/bin/swarm-view" ] || die "no $build/bin/swarm-view: build first"
command -v python3 >/dev/null || die "python3 is needed"
chromium=$(command -v chromium || command -v chromium-browser || true)
[ -n "$chromium" ] || die "chromium is needed (scripts/setup.sh installs it)"
out=${out:-$root/bench/results/view-$(date +%Y%m%d-%H%M%S)}
mkdir -p "$out"
printf "uavs\tworld_ticks_per_s\tstream_msgs_per_s\tstream_frames_per_s\tstream_kib_per_s\tframes_streamed_per_tick\tpage_frames_per_s\tpage_drawn_per_streamed\tpage_uavs\tview_cpu_pct\n" > "$out/view.tsv"
for n in $sizes; do
  [[ "$n" =~ ^[1-9][0-9]*$ ]] || die "--sizes: '$n' is not a number of UAVs"
  scenario="$out/n$n.yaml"
  if [ "$n" -eq 10 ]; then cp "$root/scenarios/paper2012.yaml" "$scenario"
  else "$build/bin/swarm-scenario" --seed 1 --uavs "$n" --threats 10 --out "$scenario" >/dev/null; fi
  per=1
  [ "$n" -ge 50 ] && per=50
  dir="$out/run-$n"
  bash "$root/scripts/run_swarm.sh" "$scenario" --no-build --build-dir "$build" --mode realtime --view 0 \
    --agents-per-process "$per" --start-timeout 120 --out "$dir" > "$dir.log" 2>&1 &
  run=$!
  url=""
  for _ in $(seq 600); do
    url=$(grep -o "http://127.0.0.1:[0-9]*/" "$dir.log" 2>/dev/null | head -n 1 || true)
    [ -n "$url" ] && break
    kill -0 "$run" 2>/dev/null || die "the run of $n UAVs ended before its view served (see $dir.log)"
    sleep 0.1
  done
  [ -n "$url" ] || die "no view URL for $n UAVs (see $dir.log)"
  view_pid=$(cat "$dir/pids/view.pid")
  python3 - "$url" "$window" "$chromium" "$out/profile-$n" "$view_pid" "$n" >> "$out/view.tsv" <<'PY'
import json, os, subprocess, sys, threading, time, urllib.request
url, window, chromium, profile, view_pid, n = sys.argv[1], float(sys.argv[2]), sys.argv[3], sys.argv[4], int(sys.argv[5]), int(sys.argv[6])
hz = os.sysconf("SC_CLK_TCK")
def cpu():  # view's utime + stime [s]
    f = open(f"/proc/{view_pid}/stat").read().rsplit(")", 1)[1].split()
    return (int(f[11]) + int(f[12])) / hz
# Wait until the swarm flies: a frame of n UAVs.
deadline = time.time() + 180
while True:
    try:
        d = json.load(urllib.request.urlopen(url + "api/run", timeout=5))
        if d and d.get("frame") and len(d["frame"]["uavs"]) >= n * 0.9 and d["frame"]["t"] > 0.5:
            break
    except Exception:
        pass
    if time.time() > deadline:
        sys.exit("the swarm did not fly within 180 s")
    time.sleep(0.2)
# The stream client.
stats = {"msgs": 0, "bytes": 0, "ticks": set(), "first": None, "last": None, "on": False}
def stream():
    r = urllib.request.urlopen(url + "api/events", timeout=30)
    for line in r:
        if not line.startswith(b"data: "):
            continue
        if not stats["on"]:
            continue
        m = json.loads(line[6:])
        stats["msgs"] += 1
        stats["bytes"] += len(line)
        if m.get("frame"):
            t = m["frame"]["tick"]
            stats["ticks"].add(t)
            stats["first"] = t if stats["first"] is None else min(stats["first"], t)
            stats["last"] = t if stats["last"] is None else max(stats["last"], t)
threading.Thread(target=stream, daemon=True).start()
# Chromium on the page (DevTools over a pipe).
r3, w3 = os.pipe(); r4, w4 = os.pipe()
def pre():
    os.dup2(r3, 3); os.dup2(w4, 4)
b = subprocess.Popen([chromium, "--headless", "--no-sandbox", "--disable-gpu", "--user-data-dir=" + profile,
                      "--window-size=1400,900", "--remote-debugging-pipe", "about:blank"],
                     pass_fds=(3, 4), preexec_fn=pre, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
os.close(r3); os.close(w4)
out = os.fdopen(w3, "wb"); buf = [b""]; mid = [0]
def call(method, params=None, session=None):
    mid[0] += 1
    m = {"id": mid[0], "method": method, "params": params or {}}
    if session: m["sessionId"] = session
    out.write(json.dumps(m).encode() + b"\0"); out.flush()
    while True:
        while b"\0" not in buf[0]:
            buf[0] += os.read(r4, 1 << 20)
        msg, buf[0] = buf[0].split(b"\0", 1)
        j = json.loads(msg)
        if j.get("id") == mid[0]:
            return j.get("result", {})
tid = call("Target.createTarget", {"url": url})["targetId"]
s = call("Target.attachToTarget", {"targetId": tid, "flatten": True})["sessionId"]
def ev(expr):
    return call("Runtime.evaluate", {"expression": expr, "returnByValue": True}, s).get("result", {}).get("value")
while not ev("+document.body.dataset.frames > 2"):
    time.sleep(0.1)
# The window.
f0, c0, t0 = ev("+document.body.dataset.frames"), cpu(), time.time()
stats["on"] = True
time.sleep(window)
stats["on"] = False
f1, c1, t1 = ev("+document.body.dataset.frames"), cpu(), time.time()
drawn = ev("document.querySelectorAll('#uavs [data-uav]').length")
call("Browser.close")
b.wait(timeout=10)
span = t1 - t0
world_ticks = (stats["last"] - stats["first"] + 1) if stats["first"] is not None else 0
frames = len(stats["ticks"])
page = (f1 - f0) / span
print(f"{n}\t{world_ticks / span:.1f}\t{stats['msgs'] / span:.1f}\t{frames / span:.1f}\t{stats['bytes'] / span / 1024:.0f}\t"
      f"{frames / max(world_ticks, 1):.2f}\t{page:.1f}\t{page / max(frames / span, 1e-9):.2f}\t{drawn}\t{100 * (c1 - c0) / span:.1f}")
PY
  kill -INT "$run" 2>/dev/null || true
  wait "$run" 2>/dev/null || true
done
column -t -s $'\t' "$out/view.tsv" | tee "$out/view.txt"
