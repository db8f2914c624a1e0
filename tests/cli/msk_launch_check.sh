#!/usr/bin/env bash
# `msk-launch check` on the corpus of bad deployment files (tests/unit/deploy/corpus): each is
# refused with exit 1 and one message "FILE:LINE: ..." naming the line its header expects;
# none crashes. The shipped deployments pass.
# usage: msk_launch_check.sh MSK_LAUNCH REPO
set -euo pipefail
launch="$1" repo="$2"
failed=0 checked=0
for f in "$repo"/tests/unit/deploy/corpus/*.textproto; do
  line="$(sed -n 's/^# expect-line: //p' "$f")"
  expect="$(sed -n 's/^# expect: //p' "$f")"
  rc=0
  err="$("$launch" check "$f" 2>&1 >/dev/null)" || rc=$?
  checked=$((checked + 1))
  if [ "$rc" -ne 1 ] || [[ $err != "msk-launch: $f:$line: "* ]] || [[ $err != *"$expect"* ]]; then
    echo "msk_launch_check: $(basename "$f"): exit $rc, '$err' (expected line $line, '$expect')" >&2
    failed=$((failed + 1))
  fi
done
for f in demo.textproto demo-real-data.textproto; do
  "$launch" check "$repo/deploy/$f" > /dev/null || { echo "msk_launch_check: deploy/$f refused" >&2; failed=$((failed + 1)); }
done
echo "msk_launch_check: $((checked - failed + 2)) passed, $failed failed"
[ "$failed" -eq 0 ]
