#!/usr/bin/env bash
# Builds the libFuzzer targets in their own tree (clang, ASan + UBSan, only
# what the targets need) and runs each for N seconds on a seed corpus made
# from real files. Prints executions/s, coverage and findings per target, and
# exits non-zero if any target found a crash (its input is kept in
# <build>/findings/<target>/). docs/operations.md, "Fuzzing".
#   scripts/fuzz.sh [--seconds N] [--no-fail] [target...]      (./odamot fuzz)
# --no-fail (CI): a new finding is reported and kept, but the exit code stays
# 0; crashes found and fixed before are the regression tests of `ctest -L fuzz`,
# which do fail.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${ODAMOT_FUZZ_BUILD_DIR:-$root/build-fuzz}"
shared="${ODAMOT_SHARED_DIR:-$root/../shared}"
seconds=10
no_fail=false
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds="$2"; shift 2 ;;
    --no-fail) no_fail=true; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    -*) echo "fuzz: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
all=(lcm_messages image_payload kitti_files mot_files yaml_profiles model_file dpm_xml darknet_model checkpoint)
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")
for t in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz: no target '$t' (targets: ${all[*]})" >&2; exit 2; }
done
say() { printf '[odamot fuzz] %s\n' "$*" >&2; }

if [ ! -f "$build/build.ninja" ]; then
  say "configuring $build (clang, ODAMOT_FUZZ)"
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DODAMOT_FUZZ=ON \
    -DODAMOT_BUILD_TESTS=OFF -DODAMOT_BUILD_BENCHMARKS=OFF >/dev/null
fi
cmake --build "$build" --target odamot-fuzzers -- -j"${ODAMOT_JOBS:-$(nproc)}"
bin="$build/bin"

# Seeds: generated messages and models (odamot-fuzz-seeds), the repository's
# profiles, ../shared's label, MOT and model files when present, and every
# input kept under fuzz/corpus/<target>/ (crashes found before).
seeds="$build/seeds"
rm -rf "$seeds"
ASAN_OPTIONS=detect_leaks=0 "$bin/odamot-fuzz-seeds" "$seeds" "$root/config/fast.yaml" \
  /usr/share/doc/opencv-doc/examples/data/vtest.avi >/dev/null
prefixed() {  # prefixed BYTE SRC DST: DST = the byte, then SRC
  mkdir -p "$(dirname "$3")"
  { printf "\\x$1"; head -c 200000 "$2"; } > "$3"
}
mkdir -p "$seeds/yaml_profiles" "$seeds/kitti_files" "$seeds/mot_files" "$seeds/dpm_xml"
for f in "$root"/config/*.yaml; do prefixed 00 "$f" "$seeds/yaml_profiles/profile-$(basename "$f")"; done
for f in "$root"/config/launch/*.yaml; do prefixed 01 "$f" "$seeds/yaml_profiles/launch-$(basename "$f")"; done
cp /usr/share/doc/opencv-doc/examples/dpm/data/inriaperson.xml "$seeds/dpm_xml/"
if [ -d "$shared/data" ]; then
  for f in "$shared"/data/kitti_tracking/training/label_02/001[67].txt \
           "$shared"/data/kitti_tracker_outputs/*/0017.txt; do
    [ -f "$f" ] && head -n 60 "$f" > "$seeds/kitti_files/$(echo "${f#"$shared"/data/}" | tr / _)"
  done
  mot="$shared/data/mot15/TUD-Campus"
  if [ -d "$mot" ]; then
    head -n 60 "$mot/gt/gt.txt" > "$seeds/mot_files/gt.tmp" && prefixed 00 "$seeds/mot_files/gt.tmp" "$seeds/mot_files/gt.txt"
    head -n 60 "$mot/det/det.txt" > "$seeds/mot_files/det.tmp" && prefixed 00 "$seeds/mot_files/det.tmp" "$seeds/mot_files/det.txt"
    prefixed 01 "$mot/seqinfo.ini" "$seeds/mot_files/seqinfo.ini"
    rm -f "$seeds"/mot_files/*.tmp
  fi
else
  say "no $shared/data: the KITTI and MOT seeds are only those kept under fuzz/corpus/"
fi

max_len() {
  case "$1" in
    lcm_messages) echo 400000 ;;
    dpm_xml) echo 300000 ;;
    image_payload) echo 100000 ;;
    *) echo 64000 ;;
  esac
}

results=()
passed=0 failed=0
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t" findings="$build/findings/$t" log="$build/logs/$t.log"
  mkdir -p "$corpus" "$findings" "$(dirname "$log")" "$seeds/$t"
  kept=()
  [ -d "$root/fuzz/corpus/$t" ] && kept=("$root/fuzz/corpus/$t")
  say "$t: ${seconds} s"
  set +e
  # Leaks are not findings here: OpenCV and yaml-cpp keep static caches.
  ASAN_OPTIONS=detect_leaks=0:allocator_may_return_null=1 \
    "$bin/odamot-fuzz-$t" -max_total_time="$seconds" -print_final_stats=1 -timeout=20 -rss_limit_mb=2048 \
    -max_len="$(max_len "$t")" -artifact_prefix="$findings/" "$corpus" "$seeds/$t" "${kept[@]}" > "$log" 2>&1
  code=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+' "$log" | tail -1)
  corp=$(grep -oE 'corp: [0-9]+/[0-9]+[a-zA-Z]*' "$log" | tail -1)
  if [ "$code" -eq 0 ]; then
    verdict="clean"
    passed=$((passed + 1))
  else
    artifact=$(grep -oE "$findings/[^ ]+" "$log" | tail -1)
    verdict="FINDING (exit $code): ${artifact:-see $log}"
    failed=$((failed + 1))
  fi
  results+=("$(printf '%-14s %10s execs %7s/s  %-18s %-16s %s' "$t" "${execs:-?}" "${rate:-?}" "${cov:-cov: ?}" \
    "${corp:-corp: ?}" "$verdict")")
done
echo
echo "fuzz targets, ${seconds} s each (logs in $build/logs/):"
printf '  %s\n' "${results[@]}"
if $no_fail && [ "$failed" -gt 0 ]; then
  # Not the "N passed, N failed" line: the run's verdict is the test suite's.
  echo "fuzz (report only): $failed of $((passed + failed)) targets have new findings in $build/findings/"
  exit 0
fi
echo "fuzz: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
