#!/usr/bin/env bash
# The layers' promise, checked on the built binaries: none of the given binaries links a DDS
# library (Cyclone DDS's libddsc, Fast DDS's libfastrtps), while the control binary, which
# links the bus, does (so a change in ldd's output cannot make the check pass unseen).
# usage: no_dds_in_link.sh CONTROL_BINARY BINARY...
set -euo pipefail
dds='lib(ddsc|fastrtps|fastdds)\.so'
control="$1"
shift
grep -Eq "$dds" <<< "$(ldd "$control")" || { echo "no_dds_in_link: the control $control shows no DDS library in ldd" >&2; exit 1; }
failed=0
for b in "$@"; do
  libs="$(ldd "$b")" || { echo "no_dds_in_link: ldd cannot read $b" >&2; failed=1; continue; }
  found="$(grep -Eo "$dds[^ ]*" <<< "$libs" | sort -u | tr '\n' ' ' || true)"
  if [ -n "$found" ]; then
    echo "no_dds_in_link: $(basename "$b") links $found" >&2
    failed=1
  fi
done
[ "$failed" -eq 0 ] || exit 1
echo "no_dds_in_link: $# binaries link no DDS library (the control $(basename "$control") does)"
