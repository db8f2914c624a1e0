#!/usr/bin/env bash
# msk-fibres-sweep end to end on the LHDL hip: the flexion sweep's CSV (one row per muscle, pose
# and fibre), the SVG plot, the seed 001 comparison, the lines of action's moment arms, the .osim with one PathActuator per fibre
# appended to the LHDL model; a missing .mot exits non-zero naming it.
# Usage: msk_fibres_sweep_cli.sh <msk-fibres-sweep> <repo> <data-root>
set -euo pipefail
sweep="$1" repo="$2" data="$3"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

"$sweep" --manifest "$repo/atlas/lhdl_hip.textproto" --data-root "$data" \
  --mot "$data/lhdl-hip/kinematics/hip_flexion.mot" --coordinate hip_flexion_r --fibres 20 --segments 10 \
  --out-dir "$work" --osim "$work/fibres.osim" --osim-base "$data/lhdl-hip/LHDL_hip_r.osim" > "$work/out.txt"
cat "$work/out.txt"
rows=$(($(wc -l < "$work/hip_flexion.csv") - 1))
poses=$(awk '/^endheader/{h=1; getline; next} h && NF' "$data/lhdl-hip/kinematics/hip_flexion.mot" | wc -l)
test "$rows" -eq $((4 * poses * 20)) || { echo "expected $((4 * poses * 20)) CSV rows, got $rows"; exit 1; }
test "$(grep -c "seed 001" "$work/out.txt")" -eq 4
# The 8 lines of action of the 4 muscles, each with its -dl/dq moment arms; the psoas line
# flexes the hip (positive, 1..4 cm on average).
test "$(grep -c "(-dl/dq)" "$work/out.txt")" -eq 8
awk '$1 == "line" && $2 == "psoas_r" { exit !($5 > 0.01 * 100 && $5 < 0.04 * 100) }' "$work/out.txt"
grep -q "<polygon" "$work/hip_flexion.svg"
test "$(grep -c "<PathActuator" "$work/fibres.osim")" -eq 80
grep -q "gluteus_maximus_r_fibre019" "$work/fibres.osim"

if "$sweep" --phantom --mot "$work/missing.mot" --coordinate hip_flexion_r --out-dir "$work" 2> "$work/err.txt"; then
  echo "a missing .mot was accepted"; exit 1
fi
grep -q "missing.mot" "$work/err.txt"
echo "msk-fibres-sweep: ok"
