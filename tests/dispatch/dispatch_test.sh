#!/usr/bin/env bash
# ./odamot's dispatch: stdout is the tool's alone, in a file and in a pipe,
# whether the setup is skipped (nothing changed) or runs (ODAMOT_SETUP=always,
# its output going to stderr); hyphenated commands are found from apps/ even
# before they are built; an unknown command exits 2.
#   dispatch_test.sh ROOT BUILD
set -euo pipefail
root="$1"
build="$2"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# A small MOTChallenge pair for odamot-eval.
mkdir -p "$work/seq/gt"
for f in 1 2 3 4; do
  echo "$f,1,10,10,50,100,1,1,1"
  echo "$f,2,200,10,50,100,1,1,1"
done > "$work/seq/gt/gt.txt"
for f in 1 2 3; do
  echo "$f,7,12,10,50,100,0.9,-1,-1,-1"
done > "$work/res.txt"
args=(eval --gt "$work/seq/gt/gt.txt" --results "$work/res.txt" --name dispatch)

"$build/bin/odamot-eval" "${args[@]:1}" > "$work/direct.txt" 2> /dev/null
[ -s "$work/direct.txt" ] || fail "odamot-eval printed nothing"

for mode in auto always; do
  ODAMOT_BUILD_DIR="$build" ODAMOT_SETUP="$mode" ODAMOT_JOBS=1 "$root/odamot" "${args[@]}" \
    > "$work/out-$mode.txt" 2> "$work/err-$mode.txt"
  cmp -s "$work/direct.txt" "$work/out-$mode.txt" ||
    fail "ODAMOT_SETUP=$mode: ./odamot eval > file differs from odamot-eval's stdout:
$(diff "$work/direct.txt" "$work/out-$mode.txt")"
  ODAMOT_BUILD_DIR="$build" ODAMOT_SETUP="$mode" ODAMOT_JOBS=1 "$root/odamot" "${args[@]}" 2> /dev/null |
    cat > "$work/pipe-$mode.txt"
  cmp -s "$work/direct.txt" "$work/pipe-$mode.txt" || fail "ODAMOT_SETUP=$mode: ./odamot eval | cat differs"
  echo "ODAMOT_SETUP=$mode: stdout is odamot-eval's ($(wc -l < "$work/direct.txt") lines);" \
    "stderr had $(wc -l < "$work/err-$mode.txt") lines"
done
# The forced setup ran (ninja's check prints on stderr), the skipped one printed nothing of its own.
grep -qv '^odamot-eval:' "$work/err-always.txt" || fail "ODAMOT_SETUP=always: the setup printed nothing on stderr"
if grep -v '^odamot-eval:' "$work/err-auto.txt" | grep -q .; then
  # The checkout changed since the last setup (a file newer than the stamp): allowed, but say so.
  echo "note: the setup ran in auto mode too (a file is newer than $build/.odamot-up-to-date)"
fi

# A fresh clone has no build/bin yet: commands are found from apps/*/CMakeLists.txt.
# A build folder whose stamp is newer than every file and whose bin/ is empty
# makes ./odamot skip the setup and try to run the missing binary (exit 127).
fresh="$work/fresh-build"
mkdir -p "$fresh/bin"
touch "$fresh/.odamot-up-to-date"
for cmd in log-results proposal-recall eval; do
  set +e
  ODAMOT_BUILD_DIR="$fresh" "$root/odamot" "$cmd" --help > /dev/null 2> "$work/fresh.txt"
  rc=$?
  set -e
  [ "$rc" -ne 2 ] && ! grep -q "unknown command" "$work/fresh.txt" ||
    fail "./odamot $cmd is not recognised without a build (exit $rc): $(cat "$work/fresh.txt")"
  grep -q "bin/odamot-$cmd" "$work/fresh.txt" || fail "./odamot $cmd did not try to run bin/odamot-$cmd"
done
set +e
ODAMOT_BUILD_DIR="$fresh" "$root/odamot" no-such-tool > /dev/null 2> "$work/unknown.txt"
rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "unknown command 'no-such-tool'" "$work/unknown.txt" ||
  fail "./odamot no-such-tool: exit $rc, $(cat "$work/unknown.txt")"
echo "hyphenated commands resolve without a build; an unknown command exits 2"
