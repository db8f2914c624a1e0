#!/usr/bin/env bash
# msk-model convert end to end: the LHDL manifest → bundle → manifest gives the manifest
# back (canonically), the phantom exports as a manifest with its meshes and reads back, and
# a bad manifest exits 2 naming the file.  Usage: msk_model_convert.sh <msk-model> <repo> <data-root>
set -euo pipefail
tool="$1" repo="$2" data="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$tool" convert "$repo/atlas/lhdl_hip.textproto" "$work/lhdl.mskb" --data-root "$data"
"$tool" convert "$work/lhdl.mskb" "$work/back.textproto"
# The bundle's manifest, converted again, is byte-identical (both are canonical text).
"$tool" convert "$work/back.textproto" "$work/again.mskb" --data-root "$data"
"$tool" convert "$work/again.mskb" "$work/again.textproto"
cmp "$work/back.textproto" "$work/again.textproto"
grep -q 'osim_joint: "hip_r"' "$work/back.textproto"
"$tool" inspect "$work/lhdl.mskb" --no-self-intersections > "$work/bundle.txt"
"$tool" inspect "$work/back.textproto" --data-root "$data" --no-self-intersections > "$work/manifest.txt"
# Same parts, landmarks, muscles and reports (the source line differs).
diff <(tail -n +2 "$work/bundle.txt") <(tail -n +2 "$work/manifest.txt")
grep -q "muscle psoas_r: origin area 26 points on pelvis" "$work/bundle.txt"

"$tool" convert --phantom "$work/phantom.textproto"
test -f "$work/phantom_meshes/0_pelvis.vtp"
"$tool" validate "$work/phantom.textproto"

printf 'parts { name: "a" kind: NOT_A_KIND }\n' > "$work/bad.textproto"
set +e
"$tool" inspect "$work/bad.textproto" 2> "$work/err.txt"
status=$?
set -e
test "$status" -eq 2
grep -q "bad.textproto:line 1" "$work/err.txt" || { cat "$work/err.txt"; exit 1; }
echo "msk-model convert: ok"
