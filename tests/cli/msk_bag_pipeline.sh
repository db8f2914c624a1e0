#!/usr/bin/env bash
# Zero loss: the whole pipeline (scaling, fusion, wrapping, fibres; Cyclone DDS) on the
# phantom with the motion source at 200 Hz for SECONDS, every topic recorded by msk-bag on
# Fast DDS (whose sample infos carry the writers' sequence numbers). Passes when every
# writer's sequence numbers are contiguous (`msk-bag verify`), every marker frame the
# source sent is in the file, and Foxglove's own OMG IDL libraries (@foxglove/omgidl-parser,
# @foxglove/omgidl-serialization: tests/tools/mcap-validate/decode.mjs) parse every schema and
# decode every message, as many per topic as msk-bag counts, over the frames msk-bag finds.
# Usage: msk_bag_pipeline.sh <build-dir> <repo> <domain> <seconds>
set -euo pipefail
build="$1" repo="$2" domain="$3" seconds="$4"
test_name="msk-bag pipeline"
# shellcheck source=lib.sh
source "$(dirname "${BASH_SOURCE[0]}")/lib.sh"
cyc=(--vendor cyclone --domain "$domain" --config "$ccfg")
bag="$build/services/recorder/node/msk-bag"

"$bag" record --vendor fastdds --domain "$domain" --config "$fcfg" -o "$work/pipeline.mcap" --quiet \
  > "$work/record.log" 2>&1 &
recorder=$!
pids+=("$recorder")
"$build/services/scaling/msk-scaling" --phantom --phantom-patient --quiet --publish "${cyc[@]}" > "$work/scaling.log" 2>&1 &
pids+=($!)
"$build/services/wrapping/node/msk-wrapping" "${cyc[@]}" --model-subject phantom --seconds 900 > "$work/wrapping.log" 2>&1 &
wrapping=$!
pids+=("$wrapping")
"$build/services/fibres/node/msk-fibres" "${cyc[@]}" --model-subject phantom --seconds 900 > "$work/fibres.log" 2>&1 &
fibres=$!
pids+=("$fibres")
wait_for grep -q "msk-wrapping: following" "$work/wrapping.log" || fail "msk-wrapping did not get the model"
"$build/services/fusion/node/msk-fusion" "${cyc[@]}" --model-subject phantom --seconds 900 --wait-subscribers 1 \
  > "$work/fusion.log" 2>&1 &
fusion=$!
pids+=("$fusion")
frames=$((seconds * 200))
"$build/services/fusion/source/msk-motion-source" --phantom --loop --rate 2 --frames "$frames" "${cyc[@]}" \
  --wait-subscribers 2 --wait-timeout 120 --depth 4096 --linger 2 > "$work/source.log" 2>&1 || fail "the source failed"
sent="$(sed -n 's/.*sent \([0-9][0-9]*\) frames.*/\1/p' "$work/source.log")"
fused() { local n; n="$(sed -n 's/.* \([0-9][0-9]*\) fused,.*/\1/p' "$work/fusion.log" | tail -1)"; [ "${n:-0}" -ge "$sent" ]; }
wait_for fused || true
for p in "$fusion" "$wrapping" "$fibres"; do kill "$p" 2>/dev/null || true; wait "$p" 2>/dev/null || true; done
"$bag" control stop --vendor fastdds --domain "$domain" --config "$fcfg" --wait 30 > "$work/control.log" 2>&1 ||
  fail "control stop failed"
status=0
wait "$recorder" || status=$?
cat "$work/record.log"
[ "$status" -eq 0 ] || fail "msk-bag record exited $status (3: samples dropped)"
"$bag" info "$work/pipeline.mcap" | tee "$work/info.log"
"$bag" verify "$work/pipeline.mcap" > "$work/verify.log" 2>&1 || { cat "$work/verify.log"; fail "sequence gaps"; }
tail -1 "$work/verify.log"
grep -q "no DDS sequence numbers" "$work/verify.log" && fail "a stream without sequence numbers (not Fast DDS?)"
markers="$(awk '$1 == "motion/markers" { print $3 }' "$work/info.log")"
[ "$markers" = "$sent" ] || fail "recorded $markers of the $sent marker frames sent"
for t in motion/regions muscle/lines muscle/mesh muscle/fibres model/meshes; do
  grep -q "^  $t " "$work/info.log" || fail "topic $t not recorded"
done
decoder="$repo/tests/tools/mcap-validate/decode.mjs"
[ -d "$(dirname "$decoder")/node_modules/@foxglove/omgidl-serialization" ] ||
  npm ci --prefix "$(dirname "$decoder")" --no-audit --no-fund
node "$decoder" "$work/pipeline.mcap" > "$work/decoded.json" || { head -c 3000 "$work/decoded.json"; fail "Foxglove's libraries did not decode every message"; }
"$bag" frames --json "$work/pipeline.mcap" > "$work/frames.json"
while read -r line; do
  topic="$(echo "$line" | sed -n 's/^{"topic":"\([^"]*\)".*/\1/p')"
  [ -n "$topic" ] || continue
  decoded="$(echo "$line" | sed -n 's/.*"decoded":\([0-9]*\).*/\1/p')"
  counted="$(awk -v t="$topic" '$1 == t { print $3 }' "$work/info.log")"
  [ "$decoded" = "$counted" ] || fail "$topic: Foxglove decoded $decoded messages, msk-bag counts $counted"
  range="$(echo "$line" | sed -n 's/.*"frames":\[\([0-9]*\),\([0-9]*\)\].*/\1 \2/p')"
  if [ -n "$range" ]; then
    ours="$(sed -n "s|.*\"topic\":\"$topic\".*\"first\":\([0-9]*\),\"last\":\([0-9]*\),.*|\1 \2|p" "$work/frames.json" |
      awk 'NR == 1 { lo = $1; hi = $2 } { if ($1 < lo) lo = $1; if ($2 > hi) hi = $2 } END { print lo, hi }')"
    [ "$range" = "$ours" ] || fail "$topic: Foxglove decoded frames $range, msk-bag finds $ours"
  fi
done < "$work/decoded.json"
echo "msk-bag pipeline: Foxglove's libraries decoded $(sed -n 's/.*"messages":\([0-9]*\),"failed":0}$/\1/p' "$work/decoded.json" | tail -1) messages, 0 failed"
echo "msk-bag pipeline: $sent frames at 200 Hz, every topic recorded, sequence numbers contiguous per writer"
