#!/usr/bin/env bash
# msk-scaling end to end: the phantom scaled with each method into a bundle and VTP files
# that msk-model reads back; the prepared low-resolution path; a sphere-fit landmark; bad
# input exits 2 naming the file and line.  Usage: msk_scaling_cli.sh <msk-scaling> <msk-model> <repo>
set -euo pipefail
scaling="$1" model="$2" repo="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

for method in laplacian tps marker-pair; do
  "$scaling" --phantom --phantom-patient --method "$method" --quiet --bundle "$work/$method.mskb" \
    --vtp-dir "$work/$method" > "$work/$method.txt"
  grep -q "scaling ($method)" "$work/$method.txt"
  test -f "$work/$method/femur_r.vtp"
  "$model" validate "$work/$method.mskb" > /dev/null
done
grep -q "vertices inside bone 76 -> 76" "$work/laplacian.txt"

"$scaling" --phantom --prepare-low-resolution "$work/low.mskb" --decimation 0.3 > /dev/null
"$scaling" --phantom --phantom-patient --multi-resolution --low-resolution "$work/low.mskb" --quiet > "$work/multi.txt"
grep -q "of which decimation" "$work/multi.txt"

# A femoral head centre from points on a 24 mm sphere about (0.1, 0.2, 0.9) m: the phantom
# patient has HJC already, so asking for it again is a duplicate the scaler must refuse.
python3 - "$work/head.csv" <<'PY'
import math, sys
with open(sys.argv[1], "w") as f:
    f.write("name,x,y,z\n")
    for i in range(40):
        t, p = math.acos(1 - (i + 0.5) / 40), i * 2.39996
        f.write(f"p{i},{0.1 + 0.024 * math.sin(t) * math.cos(p)},{0.2 + 0.024 * math.sin(t) * math.sin(p)},{0.9 + 0.024 * math.cos(t)}\n")
PY
set +e
"$scaling" --phantom --phantom-patient --sphere-fit "HJC=$work/head.csv" --quiet > "$work/sphere.txt" 2> "$work/sphere.err"
status=$?
"$scaling" --phantom --landmarks "$repo/tests/unit/scaling/corpus/landmarks_nan.csv" --quiet 2> "$work/nan.err"
nan_status=$?
set -e
test "$status" -eq 2
grep -q "radius 24.0 mm" "$work/sphere.txt"
grep -q "'HJC' given twice" "$work/sphere.err" || { cat "$work/sphere.err"; exit 1; }
test "$nan_status" -eq 2
grep -q "landmarks_nan.csv:line" "$work/nan.err" || { cat "$work/nan.err"; exit 1; }
echo "msk-scaling cli: ok"
