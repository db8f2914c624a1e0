#!/usr/bin/env bash
# msk-fibres-sweep end to end on the LHDL hip: the flexion sweep's CSV (one row per muscle, pose
# and fibre), the SVG plot, the seed 001 comparison, the lines of action's moment arms, the .osim with one PathActuator per fibre
# appended to the LHDL model; the three hip tasks against seed 001 Table 2; a missing .mot exits
# non-zero naming it.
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

# Seed 001 Table 2: on each of the three hip tasks, every muscle's fibre-mean moment arm (the
# fibres embedded in the surface deformed along the wrapped lines) lies within the seed's range
# of fibre moment arms (min..max); the psoas too, about flexion and about rotation.
for task in flexion adduction rotation; do
  "$sweep" --manifest "$repo/atlas/lhdl_hip.textproto" --data-root "$data" \
    --mot "$data/lhdl-hip/kinematics/hip_$task.mot" --coordinate "hip_${task}_r" --fibres 20 --segments 10 \
    --out-dir "$work/$task" > "$work/$task.txt"
  cat "$work/$task.txt"
  test "$(grep -c "seed 001" "$work/$task.txt")" -eq 4 || { echo "hip $task: not every muscle next to the seed"; exit 1; }
  awk -F'|' '/seed 001/ {
      split($1, ours, " "); split($2, seed, " ");
      mean = ours[5]; lo = seed[3]; hi = seed[4];
      if (mean < lo || mean > hi) { print "outside the seed range: " $0; bad = 1 } }
    END { exit bad }' "$work/$task.txt" || { echo "hip $task: a fibre-mean moment arm outside seed 001's range"; exit 1; }
done
# The psoas disagreement of the kinematic fibres (which wrap nothing): about flexion within
# 0.3 cm of the seed's mean, about rotation the seed's (and its wrapped line's) sign.
mean_of() { awk -v m="$1" '$2 == m && /seed 001/ { print $5 }' "$work/$2.txt"; }
seed_of() { awk -v m="$1" -F'|' '$1 ~ " "m" " { split($2, s, " "); print s[5] }' "$work/$2.txt"; }
awk -v a="$(mean_of psoas_r flexion)" -v b="$(seed_of psoas_r flexion)" 'BEGIN { d = a - b; exit !(d < 0.3 && d > -0.3) }' ||
  { echo "psoas flexion $(mean_of psoas_r flexion) cm against the seed's $(seed_of psoas_r flexion)"; exit 1; }
awk -v a="$(mean_of psoas_r rotation)" 'BEGIN { exit !(a < 0) }' ||
  { echo "psoas rotation $(mean_of psoas_r rotation) cm: not the seed's sign"; exit 1; }

if "$sweep" --phantom --mot "$work/missing.mot" --coordinate hip_flexion_r --out-dir "$work" 2> "$work/err.txt"; then
  echo "a missing .mot was accepted"; exit 1
fi
grep -q "missing.mot" "$work/err.txt"
echo "msk-fibres-sweep: ok"
