#!/usr/bin/env bash
# odamot-run twice on the same sequence and profile gives byte-identical result
# files, and so do a run with two OpenCV threads instead of one and a run with
# the stages one after the other (runtime.pipeline_threads 1, not the profile's 2).
#   run_determinism.sh <bin-dir> <config> <work-dir>
set -euo pipefail
bin="$1" config="$2" work="$3"
rm -rf "$work" && mkdir -p "$work"
"$bin/odamot-synth" --out "$work/source" --style source --seed 7 --sequence 7 --frames 20 --width 480 --height 160 >/dev/null
"$bin/odamot-synth" --out "$work/target" --style target --seed 8 --sequence 8 --frames 25 --width 480 --height 160 >/dev/null
"$bin/odamot-pretrain" train --source "kitti:$work/source/label_02/0007.txt:$work/source/image_02/0007:Car" \
  --rows 4 --cols 10 --rounds 1 --category car --out "$work/car.yaml" >/dev/null
for mode in odamot sort; do
  for run in a b; do
    "$bin/odamot-run" --config "$config" --source "$work/target/image_02/0008" --mode "$mode" --out "$work/$mode-$run" \
      --set "detector.model=$work/car.yaml" --set detector.category=car >/dev/null 2>&1
  done
  "$bin/odamot-run" --config "$config" --source "$work/target/image_02/0008" --mode "$mode" --out "$work/$mode-threads" \
    --set "detector.model=$work/car.yaml" --set detector.category=car --set runtime.opencv_threads=2 >/dev/null 2>&1
  "$bin/odamot-run" --config "$config" --source "$work/target/image_02/0008" --mode "$mode" --out "$work/$mode-sequential" \
    --set "detector.model=$work/car.yaml" --set detector.category=car --set runtime.pipeline_threads=1 >/dev/null 2>&1
  rows=$(wc -l < "$work/$mode-a/0008.txt")
  [ "$rows" -gt 0 ] || { echo "FAIL: $mode wrote no tracks; the comparison would be empty"; exit 1; }
  cmp "$work/$mode-a/0008.txt" "$work/$mode-b/0008.txt" || { echo "FAIL: $mode: two runs differ"; exit 1; }
  cmp "$work/$mode-a/0008.txt" "$work/$mode-threads/0008.txt" || { echo "FAIL: $mode: 1 vs 2 OpenCV threads differ"; exit 1; }
  cmp "$work/$mode-a/0008.txt" "$work/$mode-sequential/0008.txt" ||
    { echo "FAIL: $mode: overlapped and sequential stages (runtime.pipeline_threads 2 and 1) differ"; exit 1; }
  echo "$mode: $rows result rows, identical across runs, OpenCV thread counts and stage schedules"
done
