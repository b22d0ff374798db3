#!/usr/bin/env bash
# ./odamot kitti: the process set in lockstep on one KITTI tracking sequence,
# then the evaluation of the recorded log, as the paper's table.
#   scripts/kitti.sh <build-dir> --root <KITTI training dir> [--seq 0017] [--class pedestrian|car]
#                    [--mode odamot|cit|cft|sort] [--config PROFILE] [--max-frames N] [launch options...]
# The profile defaults to the COCO profile of the class: config/pedestrian-coco.yaml, or
# config/car-coco.yaml for --class car.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: scripts/kitti.sh <build-dir> --root <KITTI training dir> [--seq 0017] [--class C] [--mode M]}"
shift
kitti="" seq=0017 cls=pedestrian mode="" config="" max_frames=-1
launch_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --root) kitti="$2"; shift 2 ;;
    --seq) seq="$2"; shift 2 ;;
    --class) cls="$2"; shift 2 ;;
    --mode) mode="$2"; shift 2 ;;
    --config) config="$2"; shift 2 ;;
    --max-frames) max_frames="$2"; shift 2 ;;
    *) launch_args+=("$1"); shift ;;
  esac
done
# The class's generic detector profile unless --config says otherwise.
if [ -z "$config" ]; then
  if [ "$cls" = car ]; then config="$root/config/car-coco.yaml"; else config="$root/config/pedestrian-coco.yaml"; fi
fi
[ -n "$kitti" ] || { echo "kitti: --root <KITTI tracking training dir> is required" >&2; exit 2; }
[ -d "$kitti/image_02/$seq" ] || { echo "kitti: no sequence $kitti/image_02/$seq" >&2; exit 1; }
run_id="kitti-$seq-${mode:-profile}-$(date +%Y%m%d-%H%M%S)"
run_dir="$root/logs/$run_id"
"$build/bin/odamot-launch" lockstep --run-id "$run_id" --set source="$kitti/image_02/$seq" --set config="$config" \
  --set mode="$mode" --set max_frames="$max_frames" ${launch_args[@]+"${launch_args[@]}"}
"$build/bin/odamot-log-results" --log "$run_dir/outputs.lcmlog" --out "$run_dir" --class "$cls"
eval_args=(--gt "$kitti/label_02" --results "$run_dir/$seq.txt" --class "$cls" --sequences "$seq"
           --name "${mode:-$(basename "$config" .yaml)}" --json "$run_dir/eval.json")
if [ "$max_frames" != -1 ]; then
  # Score only the frames that were run.
  awk -v n="$max_frames" '$1 < n' "$kitti/label_02/$seq.txt" > "$run_dir/$seq.gt.txt"
  eval_args=(--gt "$run_dir/$seq.gt.txt" --results "$run_dir/$seq.txt" --class "$cls"
             --name "${mode:-$(basename "$config" .yaml)}" --json "$run_dir/eval.json")
fi
"$build/bin/odamot-eval" "${eval_args[@]}"
echo "kitti: log, result file and evaluation in $run_dir"
