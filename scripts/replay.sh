#!/usr/bin/env bash
# ./odamot replay: re-runs the process set in lockstep on a recorded image log
# (an LCM log holding image_t on IMAGE, e.g. from a camera), each frame once,
# deterministically.
#   scripts/replay.sh <build-dir> <log> [--config PROFILE] [odamot-launch options...]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:?usage: scripts/replay.sh <build-dir> <log> [--config PROFILE] [launch options]}"
log="${2:?usage: scripts/replay.sh <build-dir> <log> [--config PROFILE] [launch options]}"
shift 2
config="$root/config/fast.yaml"
launch_args=()
while [ $# -gt 0 ]; do
  case "$1" in
    --config) config="$2"; shift 2 ;;
    *) launch_args+=("$1"); shift ;;
  esac
done
[ -f "$log" ] || { echo "replay: no log $log" >&2; exit 1; }
run_id="replay-$(date +%Y%m%d-%H%M%S)"
"$build/bin/odamot-launch" lockstep --run-id "$run_id" --set source="$(cd "$(dirname "$log")" && pwd)/$(basename "$log")" \
  --set config="$config" ${launch_args[@]+"${launch_args[@]}"}
echo "replay: outputs in $root/logs/$run_id/outputs.lcmlog"
