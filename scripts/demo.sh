#!/usr/bin/env bash
# ./odamot demo: the full process set at real rate on Debian opencv-doc's
# pedestrian video with the CNN profile (config/pedestrian-coco.yaml: the
# COCO-trained Yolo-Fastest shipped in config/models); records the outputs,
# draws the tracks on the video, and prints where everything is.
#   scripts/demo.sh <build-dir> [--source VIDEO] [--config PROFILE] [odamot-launch options...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: scripts/demo.sh <build-dir> [--source VIDEO] [--config PROFILE] [launch options]}"
shift
source_video=/usr/share/doc/opencv-doc/examples/data/vtest.avi
config="$root/config/pedestrian-coco.yaml"
launch_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --source) source_video="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    *) launch_args+=("$1"); shift ;;
  esac
done
[ -f "$source_video" ] || { echo "demo: $source_video not found (Debian package opencv-doc)" >&2; exit 1; }
run_id="demo-$(date +%Y%m%d-%H%M%S)"
run_dir="$root/logs/$run_id"
"$build/bin/odamot-launch" realtime --run-id "$run_id" --set source="$source_video" --set config="$config" \
  ${launch_args[@]+"${launch_args[@]}"}
"$build/bin/odamot-overlay" --log "$run_dir/outputs.lcmlog" --source "$source_video" \
  --out "$run_dir/overlay.avi" --summary "$run_dir/tracks-summary.txt"
cat <<DONE

demo: done. In $run_dir:
  overlay.avi         the video with the tracks (boxes with ids, one colour per track)
  tracks-summary.txt  the tracks: frames, boxes, every track's first and last frame
  outputs.lcmlog      TRACKS, STATUS and MODEL_SNAPSHOTS (the models every 100 frames)
                      (./odamot eval --log ..., lcm-logplayer, odamot-log-results)
  summary.txt         each process's frames, drops, errors and last status
  <process>.log       each process's output
DONE
# The frames each node dropped to keep up with the video's rate (0 when the set keeps up).
awk '$1 ~ /^(features|flow|tracker|learner)$/ { line = line sep $1 " " $3; sep = ", "; total += $3 }
     END { printf "demo: dropped frames: %s (total %d; docs/operations.md, \"Measuring a run\")\n", line, total }' \
  "$run_dir/summary.txt"
