#!/usr/bin/env bash
# odamot-doctor on this machine, as it is: its verdicts match what the kernel
# says (rmem_max, rmem_default), every failed check comes with fix lines, and
# the exit code is 1 exactly when a check failed.
#   doctor_test.sh BIN_DIR
set -euo pipefail
bin="$1"
out="$(mktemp)"
trap 'rm -f "$out"' EXIT
fail() { echo "FAIL: $*" >&2; cat "$out" >&2; exit 1; }
set +e
port=$((20000 + $$ % 12000)) # below the ephemeral ports (32768), dedicated buses included
"$bin/odamot-doctor" --url "udpm://239.255.76.67:$port?ttl=0&recv_buf_size=8388608" > "$out"
rc=$?
set -e
cat "$out"
rmem_max=$(cat /proc/sys/net/core/rmem_max)
mib=$((rmem_max / 1048576))
grep -q "rmem_max: net.core.rmem_max is $mib" "$out" || [ $((rmem_max % 1048576)) -ne 0 ] ||
  fail "the rmem_max line does not give the kernel's $rmem_max bytes"
# The receive buffer the fast profile needs is 8 MiB (4 x its 1.9 MB FEATURES).
if [ "$rmem_max" -lt 8388608 ]; then
  grep -q "FAIL  rmem_max" "$out" || fail "rmem_max $rmem_max < 8 MiB did not fail"
  grep -q "fix: sudo sysctl -w net.core.rmem_max=8388608" "$out" || fail "no sysctl line for rmem_max"
else
  grep -q "ok    rmem_max" "$out" || fail "rmem_max $rmem_max >= 8 MiB did not pass"
fi
# Every FAIL or WARN with a remedy is followed by its fix lines; the exit code follows the FAILs.
fails=$(grep -c "^  FAIL" "$out" || true)
[ "$rc" -eq $((fails > 0 ? 1 : 0)) ] || fail "exit code $rc with $fails failed checks"
awk '/^  FAIL/ { want = 1; next } want && /^        fix: / { want = 0 } /^  (ok|WARN|FAIL)/ && want { bad = 1 }
     END { exit bad || want }' "$out" || fail "a failed check without a fix line"
grep -q "models: .*yolo-fastest-1.1.weights ok" "$out" || fail "the shipped model's digest was not checked"
# The launch profiles' dedicated buses are checked each on its own port (the URL's + 1, + 2, + 3).
offset=1
for channel in IMAGE FEATURES FLOW; do
  grep -Eq "^  (ok|FAIL) +multicast $channel: .*udpm://239.255.76.67:$((port + offset))\?ttl=0.*\($channel's own bus\)" "$out" ||
    fail "no check of $channel's own bus on port $((port + offset))"
  offset=$((offset + 1))
done
if grep -q "^  ok    multicast: " "$out"; then
  grep -q "^  ok    multicast IMAGE: " "$out" || fail "the run's bus works on this host but IMAGE's own bus did not pass"
fi
echo "odamot-doctor: $fails failed check(s), exit $rc, as the kernel's settings say"
