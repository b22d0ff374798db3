#!/usr/bin/env bash
# The soak test (docs/operations.md, "Soak"): the process set at real rate on
# a looped source (odamot-player --loop 0: frame numbers keep rising) for N
# minutes. Every 30 s it samples each process's resident memory and CPU time
# (/proc) and the drop counts of the launcher's status line, then stops the
# set and prints a verdict:
# - no crash: every process still running at the end;
# - memory: each process's RSS at the end within 5 % of its RSS after the
#   first 2 minutes (the warm-up: caches, pools, the first targets);
# - drops: the tracker's dropped fraction over the second half of the run
#   within 0.10 of the first half's (flat, not growing).
#   scripts/soak.sh [--minutes N] [--source S] [--config C] [--interval S]   (./odamot soak)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${ODAMOT_BUILD_DIR:-$root/build}/bin"
minutes=30
interval=30
warmup=120
source=/usr/share/doc/opencv-doc/examples/data/vtest.avi
config="$root/config/pedestrian-inria.yaml"
while [ $# -gt 0 ]; do
  case "$1" in
    --minutes) minutes="$2"; shift 2 ;;
    --source) source="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --interval) interval="$2"; shift 2 ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "soak: unknown option $1" >&2; exit 2 ;;
  esac
done
[ "$minutes" -ge 3 ] || { echo "soak: --minutes must be >= 3 (2 minutes are warm-up)" >&2; exit 2; }
run_id="soak-$(date +%Y%m%d-%H%M%S)"
run_dir="$root/logs/$run_id"
mkdir -p "$run_dir"
samples="$run_dir/soak.csv"
echo "seconds,process,pid,rss_kb,cpu_s,last_frame,dropped" > "$samples"
echo "soak: $minutes min of $source at real rate, samples every $interval s in $samples" >&2

"$bin/odamot-launch" realtime --run-id "$run_id" --set source="$source" --set config="$config" --set loop=0 \
  2> "$run_dir/launcher.err" &
launcher=$!
trap 'kill -INT $launcher 2>/dev/null || true' EXIT
ticks=$(getconf CLK_TCK)
start=$(date +%s)
end=$((start + minutes * 60))
names=(lcm-logger features flow tracker learner player)
exe_of() { case "$1" in lcm-logger) echo lcm-logger ;; *) echo "odamot-$1" ;; esac; }
crashed=""
sleep 5
while [ "$(date +%s)" -lt "$end" ]; do
  sleep "$interval"
  now=$(( $(date +%s) - start ))
  status=$(grep -a '^\[' "$run_dir/launcher.err" | tail -1 || true)
  for name in "${names[@]}"; do
    pid=$(pgrep -P "$launcher" -f "$(exe_of "$name")" | head -1 || true)
    if [ -z "$pid" ] || [ ! -r "/proc/$pid/status" ]; then
      crashed="$crashed $name(at ${now}s)"
      continue
    fi
    rss=$(awk '/^VmRSS:/ {print $2}' "/proc/$pid/status")
    cpu=$(awk -v t="$ticks" '{print ($14 + $15) / t}' "/proc/$pid/stat")
    # "features f57 4.5/s lag 100ms drop 12 err 0" in the launcher's status line.
    frame=$(echo "$status" | grep -oE " $name f-?[0-9]+" | grep -oE -- '-?[0-9]+$' || echo "")
    dropped=$(echo "$status" | grep -oE " $name f-?[0-9]+ [0-9.]+/s lag [0-9]+ms drop [0-9]+" | grep -oE '[0-9]+$' || echo "")
    echo "$now,$name,$pid,$rss,$cpu,${frame:-},${dropped:-}" >> "$samples"
  done
  [ -n "$crashed" ] && break
done
trap - EXIT
kill -INT "$launcher" 2>/dev/null || true
wait "$launcher" || true

python3 - "$samples" "$warmup" "$crashed" <<'PY' | tee "$run_dir/soak.txt"
import csv, sys
path, warmup, crashed = sys.argv[1], float(sys.argv[2]), sys.argv[3].strip()
rows = list(csv.DictReader(open(path)))
by = {}
for r in rows:
    by.setdefault(r["process"], []).append(r)
ok = not crashed
print(f"soak samples: {path}")
print(f"{'process':<11} {'RSS after warm-up':>17} {'RSS at end':>11} {'growth':>8} {'CPU s':>8} {'CPU %':>6}")
for name, rs in by.items():
    after = [r for r in rs if float(r["seconds"]) >= warmup]
    if not after:
        continue
    first, last = int(after[0]["rss_kb"]), int(after[-1]["rss_kb"])
    growth = (last - first) / first * 100 if first else 0.0
    span = float(rs[-1]["seconds"]) - float(rs[0]["seconds"])
    cpu = float(rs[-1]["cpu_s"])
    cpu_pct = (float(rs[-1]["cpu_s"]) - float(rs[0]["cpu_s"])) / span * 100 if span > 0 else 0.0
    flag = "" if growth <= 5.0 else "  > 5 %"
    ok = ok and growth <= 5.0
    print(f"{name:<11} {first/1024:>14.1f} MB {last/1024:>8.1f} MB {growth:>7.2f}% {cpu:>8.1f} {cpu_pct:>5.0f}%{flag}")
# Drops of the tracker: the fraction of the frames it passed that it dropped, per half.
trk = [r for r in by.get("tracker", []) if r["last_frame"] and r["dropped"]]
if len(trk) >= 4:
    half = len(trk) // 2
    def fraction(a, b):
        frames = int(b["last_frame"]) - int(a["last_frame"])
        dropped = int(b["dropped"]) - int(a["dropped"])
        return dropped / frames if frames > 0 else 0.0
    f1, f2 = fraction(trk[0], trk[half]), fraction(trk[half], trk[-1])
    flat = abs(f2 - f1) <= 0.10
    ok = ok and flat
    print(f"tracker drop fraction: first half {f1:.3f}, second half {f2:.3f} ({'flat' if flat else 'NOT flat'})")
else:
    print("tracker drop fraction: too few samples")
    ok = False
print(f"crashes: {crashed if crashed else 'none'}")
print("soak verdict:", "PASS" if ok else "FAIL")
sys.exit(0 if ok else 1)
PY
