#!/usr/bin/env bash
# shellcheck disable=SC2034  # the argument arrays are passed to run_case by name
# msk-fusion end to end, every stage its own process on the bus (loopback configs, across
# vendors): `msk-model publish` puts the model on the bus, `msk-motion-source` streams the
# markers, `msk-fusion` fuses them and writes the joint coordinates to a .mot.
#   1. the phantom's walk onto the phantom: 240 frames fused, hip flexion 10 ± 25°;
#   2. the LHDL flexion sweep (lhdl-hip/kinematics/hip_flexion.mot) played through the LHDL
#      hip atlas onto that atlas: the fused hip_flexion_r equals the sweep (−10…60°).
# The real data is required: without it the test fails.
# Usage: msk_fusion_cli.sh <msk-fusion> <msk-motion-source> <msk-model> <repo> <data-root> <domain>
set -euo pipefail
fusion="$1" source="$2" model="$3" repo="$4" data="$5" domain="$6"
test_name="msk-fusion cli"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cfg() { case "$1" in cyclone) echo "$ccfg" ;; *) echo "$fcfg" ;; esac; }

sweep="$data/lhdl-hip/kinematics/hip_flexion.mot"
manifest="$repo/atlas/lhdl_hip.textproto"
for f in "$sweep" "$data/lhdl-hip/LHDL_hip_r.osim" "$data/lhdl-hip/_LHDL_hip_r_dataset.nms"; do
  test -f "$f" || fail "real data missing: $f (set MSK_DATA_ROOT when configuring)"
done

# mot_column FILE NAME: the values of column NAME, one per data row (after 'endheader' and
# the column-name line).
mot_column() {
  awk -v name="$2" '
    !body { if ($1 == "endheader") body = 1; next }
    !col { for (i = 1; i <= NF; ++i) if ($i == name) col = i; if (!col) exit 1; next }
    NF > 0 { print $col }' "$1"
}

# run_case NAME MODEL_VENDOR SOURCE_VENDOR FUSION_VENDOR FRAMES MODEL_ARGS_ARRAY SOURCE_ARGS_ARRAY
run_case() {
  local name="$1" mv="$2" sv="$3" fv="$4" frames="$5"
  local -n margs="$6" sargs="$7"
  "$model" publish "${margs[@]}" --vendor "$mv" --domain "$domain" --config "$(cfg "$mv")" --seconds 300 \
    > "$work/$name-model.out" 2> "$work/$name-model.err" &
  local publisher=$!
  pids+=("$publisher")
  "$fusion" --vendor "$fv" --domain "$domain" --config "$(cfg "$fv")" --frames "$frames" --seconds 150 --quiet --write-mot "$work/$name.mot" \
    > "$work/$name-fusion.out" 2> "$work/$name-fusion.err" &
  local fuser=$!
  pids+=("$fuser")
  local status=0
  "$source" "${sargs[@]}" --vendor "$sv" --domain "$domain" --config "$(cfg "$sv")" --wait-subscribers 1 --wait-timeout 60 \
    > "$work/$name-source.out" 2> "$work/$name-source.err" || status=$?
  [ "$status" -eq 0 ] || fail "$name: msk-motion-source exited $status"
  status=0
  wait "$fuser" || status=$?
  kill "$publisher" 2>/dev/null || true
  wait "$publisher" 2>/dev/null || true
  [ "$status" -eq 0 ] || fail "$name: msk-fusion exited $status"
  grep -q "sent $frames frames" "$work/$name-source.out" || fail "$name: the source did not send $frames frames"
  grep -q "done: $frames frames fused" "$work/$name-fusion.out" || fail "$name: msk-fusion did not fuse $frames frames"
  grep -q "wrote $frames frames" "$work/$name-fusion.out" || fail "$name: msk-fusion did not write $frames frames"
  [ "$(mot_column "$work/$name.mot" hip_flexion_r | wc -l)" -eq "$frames" ] || fail "$name: $name.mot has not $frames rows"
  for c in hip_flexion_r hip_adduction_r hip_rotation_r; do
    mot_column "$work/$name.mot" "$c" > /dev/null || fail "$name: $name.mot has no column $c"
  done
  echo "msk-fusion cli: $name: $(grep 'done:' "$work/$name-fusion.out")"
}

# 1. The phantom's walk (240 frames at 100 Hz): cyclone source and model, Fast DDS fusion.
phantom_model=(--phantom) phantom_source=(--phantom)
run_case phantom cyclone cyclone fastdds 240 phantom_model phantom_source
mot_column "$work/phantom.mot" hip_flexion_r | awk '
  { v = $1 + 0; if (NR == 1 || v < lo) lo = v; if (NR == 1 || v > hi) hi = v }
  END { printf "msk-fusion cli: phantom hip flexion %.3f .. %.3f deg\n", lo, hi
        exit !(lo > -15.5 && lo < -14.5 && hi > 34.5 && hi < 35.5) }' || fail "phantom: flexion range is not -15 .. 35 deg"

# 2. The LHDL flexion sweep through the LHDL hip atlas: Fast DDS source and model, cyclone fusion.
rows="$(mot_column "$sweep" hip_flexion_r | wc -l)"
lhdl_model=("$manifest" --data-root "$data")
lhdl_source=(--mot "$sweep" --manifest "$manifest" --data-root "$data" --fast)
run_case lhdl fastdds fastdds cyclone "$rows" lhdl_model lhdl_source
paste <(mot_column "$sweep" hip_flexion_r) <(mot_column "$work/lhdl.mot" hip_flexion_r) | awk '
  { v = $2 + 0; d = v - $1; if (d < 0) d = -d; if (d > worst) worst = d; if (NR == 1 || v < lo) lo = v; if (NR == 1 || v > hi) hi = v }
  END { printf "msk-fusion cli: lhdl hip flexion %.3f .. %.3f deg, worst difference from the sweep %.4f deg\n", lo, hi, worst
        exit !(NR > 0 && worst <= 0.1) }' || fail "lhdl: fused hip_flexion_r differs from the sweep by more than 0.1 deg"
echo "msk-fusion cli: ok"
