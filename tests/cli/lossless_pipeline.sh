#!/usr/bin/env bash
# Lossless processing as processes: the phantom pipeline (scaling, fusion, wrapping, fibres;
# the vendors alternating) with every participant in the lossless stream mode, the walk's 240
# frames sent as fast as the slowest stage takes them, and msk-bag (Fast DDS, lossless)
# recording the products. Passes when every muscle has a line set, a deformed surface and a
# fibre set for every one of the 240 frames (msk-bag frames: none missing), no stage counted a
# frame dropped, and each service ended by itself after its last frame.
# usage: lossless_pipeline.sh BUILD_DIR REPO DOMAIN
set -euo pipefail
build="$1" repo="$2" domain="$3"
test_name=lossless_pipeline
source "$repo/tests/cli/lib.sh"
bin="$build/bin"
export MSK_STREAM_MODE=lossless
cyclone=(--vendor cyclone --domain "$domain" --config "$ccfg")
fastdds=(--vendor fastdds --domain "$domain" --config "$fcfg")
frames=240
"$bin/msk-bag" record "${fastdds[@]}" --topic motion/regions --topic muscle/lines --topic muscle/mesh \
  --topic muscle/fibres -o "$work/run.mcap" --quiet > "$work/record.out" 2>&1 &
recorder=$!
pids+=("$recorder")
"$bin/msk-scaling" --phantom --phantom-patient --publish --seconds 200 "${cyclone[@]}" --quiet > "$work/scaling.out" 2>&1 &
pids+=($!)
"$bin/msk-fibres" "${fastdds[@]}" --model-subject phantom --seconds 180 > "$work/fibres.out" 2>&1 &
fibres=$!
pids+=("$fibres")
"$bin/msk-wrapping" "${cyclone[@]}" --model-subject phantom --frames "$frames" --seconds 150 > "$work/wrapping.out" 2>&1 &
wrapping=$!
pids+=("$wrapping")
# A volatile reader loses what is written before it has matched the writer: fusion waits for
# its two readers of motion/regions (wrapping, the recorder), and the source settles 3 s after
# fusion matched it, so every reader of every stage has matched before the first frame.
"$bin/msk-fusion" "${fastdds[@]}" --model-subject phantom --frames "$frames" --seconds 150 --wait-subscribers 2 \
  > "$work/fusion.out" 2>&1 &
fusion=$!
pids+=("$fusion")
wait_for grep -q "msk-wrapping: following" "$work/wrapping.out" || fail "msk-wrapping did not get the model"
wait_for grep -q "msk-fibres: following" "$work/fibres.out" || fail "msk-fibres did not get the model"
"$bin/msk-motion-source" "${cyclone[@]}" --phantom --fast --wait-subscribers 1 --wait-timeout 60 --settle 3 \
  > "$work/source.out" 2>&1 || fail "the source failed"
wait "$fusion" || fail "msk-fusion exited $?"
wait "$wrapping" || fail "msk-wrapping exited $?"
# msk-fibres runs until told: it is done once its fibre sets are all in the recording.
muscles="$(sed -n 's/.*msk-wrapping: following .* of \([0-9]*\) muscles.*/\1/p' "$work/wrapping.out" | head -1)"
[ -n "$muscles" ] || fail "msk-wrapping did not say how many muscles it follows"
kill -INT "$fibres"
wait "$fibres" || fail "msk-fibres exited $?"
kill -INT "$recorder"
wait "$recorder" || fail "msk-bag record exited $?"
grep -q "done: $frames frames fused, 0 dropped" "$work/fusion.out" || fail "fusion did not fuse every frame"
grep -q "0 dropped" "$work/wrapping.out" || fail "msk-wrapping dropped frames"
"$bin/msk-bag" frames --json "$work/run.mcap" > "$work/frames.json" || fail "msk-bag frames failed"
python3 - "$work/frames.json" "$frames" "$muscles" <<'PY' || fail "frames missing: $(head -c 2000 "$work/frames.json")"
import json, sys
rows, frames, muscles = [json.loads(l) for l in open(sys.argv[1]) if l.strip()], int(sys.argv[2]), int(sys.argv[3])
by_topic = {}
for r in rows:
    by_topic.setdefault(r["topic"], []).append(r)
for topic, instances in (("motion/regions", 1), ("muscle/lines", muscles), ("muscle/mesh", muscles), ("muscle/fibres", muscles)):
    got = by_topic.get(topic, [])
    assert len(got) == instances, (topic, len(got))
    for r in got:
        assert r["first"] == 0 and r["last"] == frames - 1 and r["frames"] == frames and r["missing"] == 0, (topic, r)
print("lossless_pipeline: %d frames x %d muscles: every line set, surface and fibre set recorded" % (frames, muscles))
PY
echo "$test_name: ok"
