#!/usr/bin/env bash
# ctest fuzz_seeds: makes the generated seeds (odamot-fuzz-seeds) and runs
# every fuzz target's replay build over them, so that a seed the targets
# cannot take, or a target that crashes on real data, fails in the regular build.
#   replay_seeds.sh BIN_DIR WORK_DIR PROFILE TARGET...
set -euo pipefail
bin="$1" work="$2" profile="$3"
shift 3
video=/usr/share/doc/opencv-doc/examples/data/vtest.avi
rm -rf "$work"
"$bin/odamot-fuzz-seeds" "$work" "$profile" "$video"
for target in "$@"; do
  if [ -d "$work/$target" ]; then
    "$bin/fuzz-replay-$target" "$work/$target"
  fi
done
