#!/usr/bin/env bash
# The CNN profile (config/pedestrian-coco.yaml as shipped): odamot-run twice on
# the first frames of opencv-doc's vtest.avi gives byte-identical result files,
# and so do a run with two OpenCV threads (the DNN forward pass included) and
# a run with the stages one after the other (runtime.pipeline_threads 1).
#   run_determinism_cnn.sh <bin-dir> <config> <work-dir>
set -euo pipefail
bin="$1" config="$2" work="$3"
video=/usr/share/doc/opencv-doc/examples/data/vtest.avi
[ -f "$video" ] || { echo "FAIL: $video missing (Debian package opencv-doc)"; exit 1; }
rm -rf "$work" && mkdir -p "$work"
for mode in odamot sort; do
  for run in a b; do
    "$bin/odamot-run" --config "$config" --source "$video" --mode "$mode" --max-frames 8 --out "$work/$mode-$run" \
      >/dev/null 2>&1
  done
  "$bin/odamot-run" --config "$config" --source "$video" --mode "$mode" --max-frames 8 --out "$work/$mode-threads" \
    --set runtime.opencv_threads=2 >/dev/null 2>&1
  "$bin/odamot-run" --config "$config" --source "$video" --mode "$mode" --max-frames 8 --out "$work/$mode-sequential" \
    --set runtime.pipeline_threads=1 >/dev/null 2>&1
  rows=$(wc -l < "$work/$mode-a/vtest.txt")
  [ "$rows" -gt 0 ] || { echo "FAIL: $mode wrote no tracks; the comparison would be empty"; exit 1; }
  cmp "$work/$mode-a/vtest.txt" "$work/$mode-b/vtest.txt" || { echo "FAIL: $mode: two runs differ"; exit 1; }
  cmp "$work/$mode-a/vtest.txt" "$work/$mode-threads/vtest.txt" || { echo "FAIL: $mode: 1 vs 2 OpenCV threads differ"; exit 1; }
  cmp "$work/$mode-a/vtest.txt" "$work/$mode-sequential/vtest.txt" ||
    { echo "FAIL: $mode: overlapped and sequential stages (runtime.pipeline_threads 2 and 1) differ"; exit 1; }
  echo "$mode: $rows result rows, identical across runs, OpenCV thread counts and stage schedules"
done
